//! `taskman`: the trainer and its command-line tools. Thin: parsing here, work in `cli/`.

mod cli;

use clap::Parser;

fn main() -> std::process::ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("taskman: error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
