//! `taskman`: the trainer and its command-line tools.
fn main() {}
