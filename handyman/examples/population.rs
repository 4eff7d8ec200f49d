//! Recognition on the widened operator population (`handyman::operator::population`), per
//! finger mode: accuracy over active cycles (all operators, and the worst operator), the
//! worst gesture, wrong gestures and false moves on a still hand.
//!
//! `cargo run --release -p handyman --example population -- [OPERATORS] [SEED] [RECOGNIZER]`
//! (defaults: 12 operators per mode, population 1, `robust`; `paper` is Eq. 1, and
//! `robust-before` the robust recognizer as it was before issue #14: no `instant_rate`, no
//! `release_fraction`). `POPULATION_VERBOSE=1` adds the tables and every operator's figures.

#![allow(clippy::print_stdout)]

use handyman::operator::Population;
use handyman::recognizer::eval::{Evaluation, population_mode};
use handyman::recognizer::{HandymanConfig, RecognizerKind};
use tasklib::FingerMode;

fn main() -> Result<(), handyman::Error> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let operators: u64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(12);
    let seed: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut cfg = HandymanConfig::default();
    match args.get(2).map(String::as_str) {
        Some("paper") => cfg.recognizer = RecognizerKind::Paper,
        Some("robust-before") => {
            cfg.instant_rate = 1.0;
            cfg.release_fraction = 0.0;
        }
        _ => {}
    }
    let verbose = std::env::var_os("POPULATION_VERBOSE").is_some();
    let pop = Population::new(seed);
    println!(
        "population {seed}, {operators} operators per mode, {} recognizer",
        args.get(2).map_or("robust", String::as_str)
    );
    println!("mode  accuracy  worst-operator  worst-gesture        wrong   false-moves");
    for mode in [FingerMode::Two, FingerMode::Three, FingerMode::Five] {
        let per = population_mode(&pop, 0..operators, mode, 3, &cfg)?;
        let mut all = Evaluation::default();
        for e in &per {
            all.merge(e);
        }
        let (wi, wacc) = per
            .iter()
            .enumerate()
            .map(|(i, e)| (i, e.accuracy()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 1.0));
        let (g, gacc) = all.worst_active();
        println!(
            "{}     {:.3}     {:.3} (#{wi})     {g:<8} {:.3}     {:.2} %  {:.2} %",
            mode.fingers(),
            all.accuracy(),
            wacc,
            gacc,
            100.0 * all.wrong_fraction(),
            100.0 * all.false_move_fraction()
        );
        if verbose {
            println!("{}", all.table());
            for (i, e) in per.iter().enumerate() {
                let m = pop.member(i as u64);
                let (g, a) = e.worst_active();
                println!(
                    "  #{i}: acc {:.3} worst {g} {a:.2} wrong {:.3} false {:.3} | {:.0} Hz speed {:.2} leak {:.2} drift {:.3} drop {:.3} tremor {:.4}",
                    e.accuracy(),
                    e.wrong_fraction(),
                    e.false_move_fraction(),
                    m.rate_hz,
                    m.speed,
                    m.profile.leakage,
                    m.profile.glove_drift.0,
                    m.profile.dropout.0,
                    m.profile.tremor.0
                );
            }
        }
    }
    Ok(())
}
