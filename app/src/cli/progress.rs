//! Progress of long work on standard error, one helper for every command that runs for a
//! while (`check-urdf --verify`, `master`, `bench link`, `scenario --glove/--synthetic`): a
//! bar when standard error is a terminal, else a plain line at every tenth of the work, so
//! a log or a CI run sees the work advance without a line per step. Standard output (tables,
//! JSON) is never touched.

use std::io::{IsTerminal, Write};

/// What the work is counted in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unit {
    /// Items (`3 of 10`).
    Count,
    /// Seconds of a session (`21.0 of 70.0 s`); positions are given in seconds.
    Seconds,
}

enum Out {
    Bar(indicatif::ProgressBar),
    /// Plain lines: the last tenth printed (0 before the first line).
    Lines {
        printed: u64,
    },
}

/// Progress of one piece of work (see the module doc).
pub struct Progress {
    what: String,
    unit: Unit,
    /// Total work, in thousandths of a second for [`Unit::Seconds`].
    total: u64,
    done: u64,
    out: Out,
}

/// Positions of [`Unit::Seconds`] work are kept in milliseconds.
fn scaled(unit: Unit, x: f64) -> u64 {
    let x = if x.is_finite() { x.max(0.0) } else { 0.0 };
    match unit {
        Unit::Count => x.round() as u64,
        Unit::Seconds => (x * 1e3).round() as u64,
    }
}

/// The tenth of the work (1..=10) reached at `done` of `total`, if it is later than
/// `printed`: when a plain progress line is due.
pub fn tenth_due(printed: u64, done: u64, total: u64) -> Option<u64> {
    if total == 0 {
        return None;
    }
    let tenth = (done.min(total) * 10 / total).min(10);
    (tenth > printed).then_some(tenth)
}

impl Progress {
    /// Progress of `what` (a few words: "verifying tasks", "master session") over `total`
    /// units: a bar if standard error is a terminal, else plain lines.
    pub fn new(what: &str, total: f64, unit: Unit) -> Self {
        if std::io::stderr().is_terminal() {
            Self::bar(what, total, unit)
        } else {
            Self::lines(what, total, unit)
        }
    }

    /// Plain lines at every tenth, whatever standard error is.
    pub fn lines(what: &str, total: f64, unit: Unit) -> Self {
        Self {
            what: what.to_string(),
            unit,
            total: scaled(unit, total),
            done: 0,
            out: Out::Lines { printed: 0 },
        }
    }

    fn bar(what: &str, total: f64, unit: Unit) -> Self {
        let total = scaled(unit, total);
        let b = indicatif::ProgressBar::new(total);
        let template = match unit {
            Unit::Count => "{prefix} {bar:30} {pos}/{len} {msg}",
            Unit::Seconds => "{prefix} {bar:30} {msg}",
        };
        b.set_style(
            indicatif::ProgressStyle::with_template(template)
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b.set_prefix(what.to_string());
        Self {
            what: what.to_string(),
            unit,
            total,
            done: 0,
            out: Out::Bar(b),
        }
    }

    /// Changes the total (work whose size is known only once it started).
    pub fn set_total(&mut self, total: f64) {
        self.total = scaled(self.unit, total);
        if let Out::Bar(b) = &self.out {
            b.set_length(self.total);
        }
    }

    /// `done` units are done; `note` says what is being done now (may be empty).
    pub fn update(&mut self, done: f64, note: &str) {
        self.done = scaled(self.unit, done).min(self.total);
        let amount = self.amount();
        match &mut self.out {
            Out::Bar(b) => {
                b.set_position(self.done);
                match self.unit {
                    Unit::Count => b.set_message(note.to_string()),
                    Unit::Seconds if note.is_empty() => b.set_message(amount),
                    Unit::Seconds => b.set_message(format!("{amount} {note}")),
                }
            }
            Out::Lines { printed } => {
                if let Some(tenth) = tenth_due(*printed, self.done, self.total) {
                    *printed = tenth;
                    let note = if note.is_empty() {
                        String::new()
                    } else {
                        format!(", {note}")
                    };
                    // A closed standard error is no reason to stop the work.
                    let _ = writeln!(
                        std::io::stderr(),
                        "{}: {} % ({amount}{note})",
                        self.what,
                        tenth * 10
                    );
                }
            }
        }
    }

    /// How much is done, in words: `3 of 10` or `21.0 of 70.0 s`.
    fn amount(&self) -> String {
        match self.unit {
            Unit::Count => format!("{} of {}", self.done, self.total),
            Unit::Seconds => format!(
                "{:.1} of {:.1} s",
                self.done as f64 / 1e3,
                self.total as f64 / 1e3
            ),
        }
    }

    /// Runs `f` (which prints a line of the command's own) with the bar out of its way.
    pub fn suspend<R>(&self, f: impl FnOnce() -> R) -> R {
        match &self.out {
            Out::Bar(b) => b.suspend(f),
            Out::Lines { .. } => f(),
        }
    }

    /// The work is over: a bar is cleared (the command's own output follows); plain lines
    /// are left as they are.
    pub fn finish(self) {
        if let Out::Bar(b) = self.out {
            b.finish_and_clear();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_is_due_at_each_tenth_once() {
        let total = 700;
        let mut printed = 0;
        let mut lines = Vec::new();
        for done in 0..=total {
            if let Some(t) = tenth_due(printed, done, total) {
                printed = t;
                lines.push(t);
            }
        }
        assert_eq!(lines, (1..=10).collect::<Vec<_>>());
    }

    #[test]
    fn a_jump_prints_one_line_and_no_total_prints_none() {
        assert_eq!(tenth_due(1, 650, 1000), Some(6));
        assert_eq!(tenth_due(6, 699, 1000), None);
        assert_eq!(tenth_due(0, 5000, 1000), Some(10));
        assert_eq!(tenth_due(0, 10, 0), None);
    }

    #[test]
    fn seconds_are_kept_in_milliseconds_and_bad_values_are_zero() {
        assert_eq!(scaled(Unit::Seconds, 70.0), 70_000);
        assert_eq!(scaled(Unit::Count, 3.4), 3);
        assert_eq!(scaled(Unit::Seconds, f64::NAN), 0);
        assert_eq!(scaled(Unit::Seconds, -1.0), 0);
    }
}
