//! Scoring recognition against ground truth: per-gesture accuracy on active cycles, missed
//! static gestures, false manipulations while still, and a confusion matrix.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::ops::Range;

use serde::Serialize;

use crate::error::Result;
use crate::glove::Trace;
use crate::operator::{Population, Truth};
use crate::recognizer::{CycleReport, HandymanConfig, Pipeline};
use tasklib::gesture::{FingerMode, Gesture};
use tasklib::state::MasterState;

/// Ground truth of each report's cycle, looked up in a labelled trace (the label of the last
/// sample at or before the cycle time).
pub fn truths_at(reports: &[CycleReport], times: &[f64], labels: &[String]) -> Vec<Truth> {
    reports
        .iter()
        .map(|r| {
            let i = times.partition_point(|t| *t <= r.output.t);
            labels
                .get(i.saturating_sub(1))
                .map_or(Truth::DontCare, |l| Truth::from_label(l))
        })
        .collect()
}

/// Scores `cfg` on members `members` of `pop`, each performing every manipulation `mode`
/// allows `cycles` times out and back (see [`Population::gesture_trace`]): one evaluation per
/// member, in order.
pub fn population_mode(
    pop: &Population,
    members: Range<u64>,
    mode: FingerMode,
    cycles: u32,
    cfg: &HandymanConfig,
) -> Result<Vec<Evaluation>> {
    members
        .map(|i| {
            let mut e = Evaluation::default();
            for manip in Population::manipulations(mode) {
                let (trace, start) =
                    pop.gesture_trace(i, Gesture::Manipulate { mode, manip }, cycles)?;
                e.add_trace(cfg, &trace, start)?;
            }
            Ok(e)
        })
        .collect()
}

/// Recognition scores of one or more traces.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Evaluation {
    /// Motion gestures: (correct, total) active cycles, by gesture code.
    pub active: BTreeMap<String, (u32, u32)>,
    /// Active cycles of a motion gesture in which another gesture was recognized.
    pub active_wrong: u32,
    /// Event gestures (static poses, trigger): (recognized, performed) occurrences, by code.
    pub events: BTreeMap<String, (u32, u32)>,
    /// Cycles with the hand still.
    pub still_cycles: u32,
    /// Still cycles in which a manipulation was recognized.
    pub still_false: u32,
    /// Truth → recognized → count, over scored cycles (`-` = nothing recognized).
    pub confusion: BTreeMap<String, BTreeMap<String, u32>>,
}

impl Evaluation {
    /// Adds one trace's reports with their per-cycle truth.
    pub fn add(&mut self, reports: &[CycleReport], truths: &[Truth]) {
        let mut run: Option<(Gesture, bool)> = None;
        // Gestures recognized in the unscored stretch just before a run: a pose reached on the
        // slow end of a move, or a trigger caught on a stroke's onset, counts for that run.
        let mut lead_in: Vec<Gesture> = Vec::new();
        for (r, truth) in reports.iter().zip(truths) {
            let got = r.output.gesture;
            if *truth == Truth::DontCare {
                lead_in.extend(got);
            }
            let got_code = got.map_or_else(|| "-".to_string(), |g| g.code());
            // Close an event run when the truth changes.
            let this_event = match truth {
                Truth::Gesture(g) if !matches!(g, Gesture::Manipulate { .. }) => Some(*g),
                _ => None,
            };
            if let Some((g, hit)) = run
                && this_event != Some(g)
            {
                let e = self.events.entry(g.code()).or_default();
                e.0 += u32::from(hit);
                e.1 += 1;
                run = None;
            }
            match truth {
                Truth::DontCare => {}
                Truth::Still => {
                    self.still_cycles += 1;
                    if got.is_some_and(|g| g.manipulation().is_some()) {
                        self.still_false += 1;
                    }
                    *self
                        .confusion
                        .entry("still".into())
                        .or_default()
                        .entry(got_code)
                        .or_default() += 1;
                }
                Truth::Gesture(g) => {
                    let code = g.code();
                    if g.manipulation().is_some() {
                        let e = self.active.entry(code.clone()).or_default();
                        e.0 += u32::from(got == Some(*g));
                        e.1 += 1;
                        self.active_wrong += u32::from(got.is_some_and(|x| x != *g));
                    } else {
                        let hit = got == Some(*g);
                        run = Some(match run {
                            Some((rg, h)) if rg == *g => (rg, h || hit),
                            _ => (*g, hit || lead_in.contains(g)),
                        });
                        if !matches!(g, Gesture::Trigger(_)) {
                            // A held pose is also a still hand.
                            self.still_cycles += 1;
                            if got.is_some_and(|x| x.manipulation().is_some()) {
                                self.still_false += 1;
                            }
                        }
                    }
                    *self
                        .confusion
                        .entry(code)
                        .or_default()
                        .entry(got_code)
                        .or_default() += 1;
                }
            }
            if *truth != Truth::DontCare {
                lead_in.clear();
            }
        }
        if let Some((g, hit)) = run {
            let e = self.events.entry(g.code()).or_default();
            e.0 += u32::from(hit);
            e.1 += 1;
        }
    }

    /// Runs `cfg`'s recognizer and master from `start` over a labelled trace and adds it.
    pub fn add_trace(
        &mut self,
        cfg: &HandymanConfig,
        trace: &Trace,
        start: MasterState,
    ) -> Result<()> {
        let mut p = Pipeline::new(cfg.clone(), start)?;
        let reports = p.run(&trace.samples)?;
        let times: Vec<f64> = trace.samples.iter().map(|s| s.t).collect();
        let labels = trace.labels.as_deref().unwrap_or_default();
        self.add(&reports, &truths_at(&reports, &times, labels));
        Ok(())
    }

    /// Folds another evaluation into this one.
    pub fn merge(&mut self, other: &Evaluation) {
        for (k, (c, n)) in &other.active {
            let e = self.active.entry(k.clone()).or_default();
            e.0 += c;
            e.1 += n;
        }
        for (k, (h, n)) in &other.events {
            let e = self.events.entry(k.clone()).or_default();
            e.0 += h;
            e.1 += n;
        }
        self.active_wrong += other.active_wrong;
        self.still_cycles += other.still_cycles;
        self.still_false += other.still_false;
        for (truth, row) in &other.confusion {
            let mine = self.confusion.entry(truth.clone()).or_default();
            for (got, n) in row {
                *mine.entry(got.clone()).or_default() += n;
            }
        }
    }

    /// Fraction of all active cycles of motion gestures recognized correctly (1.0 when none).
    pub fn accuracy(&self) -> f64 {
        let (c, n) = self.active.values().fold((0u64, 0u64), |(c, n), (x, y)| {
            (c + u64::from(*x), n + u64::from(*y))
        });
        if n == 0 { 1.0 } else { c as f64 / n as f64 }
    }

    /// Fraction of all active cycles of motion gestures in which another gesture was
    /// recognized (the rest of the misses recognized nothing).
    pub fn wrong_fraction(&self) -> f64 {
        let n: u64 = self.active.values().map(|(_, n)| u64::from(*n)).sum();
        f64::from(self.active_wrong) / n.max(1) as f64
    }

    /// Fraction of still cycles in which a manipulation was recognized (a false move).
    pub fn false_move_fraction(&self) -> f64 {
        1.0 - self.still_quiet()
    }

    /// Worst per-gesture accuracy over active cycles (1.0 when none).
    pub fn worst_active(&self) -> (String, f64) {
        self.active
            .iter()
            .map(|(k, (c, n))| (k.clone(), f64::from(*c) / f64::from((*n).max(1))))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or_else(|| ("-".into(), 1.0))
    }

    /// Event gestures performed but never recognized.
    pub fn missed_events(&self) -> u32 {
        self.events.values().map(|(h, n)| n - h).sum()
    }

    /// Fraction of still cycles with no manipulation recognized.
    pub fn still_quiet(&self) -> f64 {
        1.0 - f64::from(self.still_false) / f64::from(self.still_cycles.max(1))
    }

    /// A text table: per-gesture accuracy, events, stillness and the confusion matrix rows.
    pub fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "{:<12} {:>8} {:>8} {:>8}",
            "gesture", "correct", "cycles", "acc"
        );
        for (k, (c, n)) in &self.active {
            let acc = 100.0 * f64::from(*c) / f64::from((*n).max(1));
            let _ = writeln!(s, "{k:<12} {c:>8} {n:>8} {acc:>7.1}%");
        }
        for (k, (h, n)) in &self.events {
            let _ = writeln!(
                s,
                "{k:<12} {h:>8} {n:>8} {:>7} (recognized / performed)",
                ""
            );
        }
        let _ = writeln!(
            s,
            "still: {} cycles, {} with a false manipulation ({:.1}% quiet)",
            self.still_cycles,
            self.still_false,
            100.0 * self.still_quiet()
        );
        let _ = writeln!(s, "confusion (truth: recognized×cycles):");
        for (truth, row) in &self.confusion {
            let mut cells: Vec<_> = row.iter().collect();
            cells.sort_by(|a, b| b.1.cmp(a.1));
            let cells: Vec<String> = cells.iter().map(|(g, n)| format!("{g}×{n}")).collect();
            let _ = writeln!(s, "  {truth:<12} {}", cells.join(" "));
        }
        s
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::recognizer::CycleOutput;

    fn report(gesture: Option<&str>) -> CycleReport {
        CycleReport {
            output: CycleOutput {
                t: 0.0,
                gesture: gesture.map(|g| g.parse().unwrap()),
                scores: [0.0; 12],
                threshold: 0.3,
                rates: [0.0; 10],
                dx: [0.0; 6],
                active: None,
                still: false,
            },
            state: MasterState::Standby,
            rejection: None,
            released: false,
        }
    }

    #[test]
    fn accuracy_wrong_gestures_and_false_moves_are_fractions_of_their_cycles() {
        let xtp = Truth::Gesture("3:XTP".parse().unwrap());
        let got = [
            Some("3:XTP"),
            Some("3:XTP"),
            None,
            Some("3:YRN"),
            Some("3:ZTP"),
            None,
        ];
        let truths = [xtp, xtp, xtp, xtp, Truth::Still, Truth::Still];
        let reports: Vec<CycleReport> = got.iter().map(|g| report(*g)).collect();
        let mut e = Evaluation::default();
        e.add(&reports, &truths);
        assert_eq!(e.accuracy(), 0.5);
        assert_eq!(e.wrong_fraction(), 0.25);
        assert_eq!(e.false_move_fraction(), 0.5);
        // Merging two runs adds their cycles.
        let mut twice = e.clone();
        twice.merge(&e);
        assert_eq!(twice.active["3:XTP"], (4, 8));
        assert_eq!(
            (twice.active_wrong, twice.still_cycles, twice.still_false),
            (2, 4, 2)
        );
        assert_eq!(twice.accuracy(), 0.5);
        assert_eq!(twice.confusion["still"]["3:ZTP"], 2);
    }
}
