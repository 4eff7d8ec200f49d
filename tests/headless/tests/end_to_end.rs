#![allow(clippy::unwrap_used, clippy::expect_used)]
//! End to end with the synthetic operator, as in the paper's experiments (Table III): 20
//! attempts per manipulation direction in 3-finger mode. Each attempt is a fresh box and a
//! glove trace of one operator forming, grasping, performing the direction once (half a full
//! stroke) and holding still; it runs the whole chain — HandyMan recognition → master TaskMan →
//! link datagrams → slave → workcell (DLR/HIT adapter, simulation) — and is classified like
//! the paper (`taskman::experiment::classify`, which `taskman experiment table3` uses too):
//! success, no movement, false movement (another manipulation recognized and moving the box,
//! or unintended motion over 10 %), or drop. Every direction must succeed ≥ 95 %.

use handyman::operator::SyntheticOperator;
use tasklib::gesture::Manipulation;
use tasklib::{FingerMode, Gesture};
use taskman::experiment::task::attempt;
use taskman::experiment::{Outcome, classify};

const ATTEMPTS: u64 = 20;

#[test]
fn twenty_attempts_per_direction_succeed_95_percent() {
    let mut op = SyntheticOperator::new(11);
    println!("TABLE III (synthetic operator, task space, 3 fingers, {ATTEMPTS} attempts each)");
    println!("DoF  dir  success  no movement  false movement  drop");
    let mut failures = Vec::new();
    // `E2E_ONLY=3:ZRP,…` runs only those directions (for investigating one).
    let only = std::env::var("E2E_ONLY").ok();
    for manip in Manipulation::ALL {
        let code = Gesture::Manipulate {
            mode: FingerMode::Three,
            manip,
        }
        .code();
        if only
            .as_ref()
            .is_some_and(|o| !o.split(',').any(|c| c == code))
        {
            continue;
        }
        let mut counts = [0u32; 4];
        for a in 0..ATTEMPTS {
            let results = attempt(&mut op, manip, 1000 * manip_index(manip) + a).unwrap();
            let outcome = classify(&code, &results);
            counts[outcome.index()] += 1;
            if outcome != Outcome::Success {
                let brief: Vec<String> = results
                    .iter()
                    .filter(|r| r.task.contains(':') || r.dropped || !r.success)
                    .map(|r| {
                        format!(
                            "{} {:+.1}/{:+.1}{} u{:.1} o{:.1}{}",
                            r.task,
                            r.achieved,
                            r.commanded,
                            r.unit,
                            r.unintended,
                            r.unintended_other,
                            r.note
                                .as_deref()
                                .map_or(String::new(), |n| format!(" ({n})"))
                        )
                    })
                    .collect();
                println!("  {code} attempt {a}: {outcome:?}: {}", brief.join("; "));
            }
        }
        let pct = |n: u32| 100.0 * f64::from(n) / ATTEMPTS as f64;
        println!(
            "{}  {}    {:>6.0} %  {:>9.0} %  {:>12.0} %  {:>3.0} %",
            manip.dof,
            if manip.dir.sign() > 0.0 { '+' } else { '-' },
            pct(counts[0]),
            pct(counts[1]),
            pct(counts[2]),
            pct(counts[3])
        );
        if pct(counts[0]) < 95.0 {
            failures.push(format!("{code}: {:.0} % success", pct(counts[0])));
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

fn manip_index(m: Manipulation) -> u64 {
    Manipulation::ALL.iter().position(|x| *x == m).unwrap_or(0) as u64
}
