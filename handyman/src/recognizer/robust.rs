//! The default, drift-free manipulation classifier.
//!
//! Why the paper's scheme drifts: Eq. 1 rewards every sensor of a pattern that moves but does
//! not penalize pattern sensors that stay still, so a brief phase of a stroke in which only the
//! thumb (or only the fingers) moves scores as a *different* DoF — XT strokes read as YR bursts
//! (Table I: XTP's thumb half equals YRN's, its finger half YRP's). Each burst integrates into
//! Y-rotate and the error accumulates (Fig. 12).
//!
//! What this classifier does instead:
//! 1. **shape, not sum**: cosine similarity between the normalized rate vector and each
//!    pattern, so a subset of a pattern no longer scores like the pattern (separates all 12);
//! 2. **rate threshold** on the rate projected onto the pattern;
//! 3. **margin** over the runner-up: ambiguous cycles command nothing;
//! 4. **temporal confirmation**: a new DoF whose evidence is not unambiguous (a margin below
//!    `instant_margin`) must win `confirm_cycles` cycles in a row; its
//!    displacement over those cycles is then credited, so nothing is lost, while ambiguous
//!    isolated bursts never reach the output;
//! 5. **hysteresis** keeps a confirmed manipulation through dips: while it stays the best
//!    match it only needs `hysteresis` × the thresholds;
//! 6. **noise is not evidence**: unambiguous evidence skips confirmation only at
//!    `instant_rate` × the rate threshold (8-bit quantization steps, tremor and sensor noise
//!    make brief one-sensor rate pulses just over the threshold that match Y/Z-translate and
//!    Z-rotate perfectly);
//! 7. **release on the decay**: a manipulation ends once its rate falls below
//!    `release_fraction` × its stroke's peak, and that decaying tail does not restart it
//!    (the rate window lags a fast stroke's end into the still hand that follows);
//! 8. only the recognized DoF integrates (see the recognizer).

use crate::recognizer::config::HandymanConfig;
use crate::recognizer::table::TABLE_I;
use tasklib::gesture::Manipulation;

/// Per-pattern match of one cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Match {
    /// Cosine similarity between rates and pattern (−1..1).
    pub cosine: [f32; 12],
    /// Rate along the pattern's unit vector (normalized units).
    pub projection: [f32; 12],
}

/// Soft dead band: shrinks every rate towards 0 by `band`, so sensor noise on the sensors that
/// should not move no longer spoils the cosine of single-sensor patterns.
pub fn dead_band(rates: &[f32; 10], band: f32) -> [f32; 10] {
    rates.map(|x| x.signum() * (x.abs() - band).max(0.0))
}

/// Computes, for every Table I row, the cosine of the dead-banded rates (shape) and the
/// projection of the raw rates (speed along the pattern).
pub fn matches(rates: &[f32; 10], band: f32) -> Match {
    let shaped = dead_band(rates, band);
    let norm = shaped.iter().map(|x| x * x).sum::<f32>().sqrt();
    let mut cosine = [0.0; 12];
    let mut projection = [0.0; 12];
    for (w, row) in TABLE_I.iter().enumerate() {
        let (mut dot, mut raw, mut n) = (0.0, 0.0, 0.0);
        for ((p, x), y) in row.iter().zip(&shaped).zip(rates) {
            let p = f32::from(*p);
            dot += p * x;
            raw += p * y;
            n += p * p;
        }
        let pn = n.sqrt();
        projection[w] = raw / pn;
        cosine[w] = if norm > 1e-9 { dot / (pn * norm) } else { 0.0 };
    }
    Match { cosine, projection }
}

/// Stateful robust classifier (temporal confirmation and hysteresis).
#[derive(Debug, Clone, Default)]
pub struct Robust {
    active: Option<Manipulation>,
    pending: Option<(Manipulation, u32)>,
    /// Highest projected rate of the active manipulation's stroke so far.
    peak: f32,
    /// A manipulation ended on its stroke's decay, and the rate it would have to regain to
    /// start again (so the decaying tail does not restart it).
    released: Option<(Manipulation, f32)>,
}

/// Decision of one cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Decision {
    /// Nothing is commanded this cycle.
    None,
    /// A candidate is waiting for confirmation (its motion is being buffered).
    Pending(Manipulation),
    /// A manipulation is commanded; `newly` when it was confirmed this cycle.
    Emit {
        /// The manipulation.
        manip: Manipulation,
        /// Whether this cycle confirmed it (credit the buffered motion).
        newly: bool,
    },
}

impl Robust {
    /// Forgets the active and pending manipulation.
    pub fn reset(&mut self) {
        self.active = None;
        self.pending = None;
        self.released = None;
    }

    /// The manipulation currently being commanded.
    pub fn active(&self) -> Option<Manipulation> {
        self.active
    }

    /// Classifies one cycle among `allowed` manipulations.
    pub fn step(&mut self, m: &Match, allowed: &[Manipulation], cfg: &HandymanConfig) -> Decision {
        let mut best: Option<(Manipulation, f32)> = None;
        let mut second = -1.0f32;
        for &w in allowed {
            let c = m.cosine[w.index()];
            match best {
                Some((_, bc)) if c <= bc => second = second.max(c),
                Some((_, bc)) => {
                    second = second.max(bc);
                    best = Some((w, c));
                }
                None => best = Some((w, c)),
            }
        }
        // A candidate must have the right shape and a clear margin. Its rate must clear the
        // threshold to be emitted; half of it already starts the confirmation count, so the
        // confirmation delay falls on the stroke's slow onset, not on its core.
        let candidate = best.and_then(|(w, c)| {
            // A continuing manipulation only has to stay the best match, above lowered
            // thresholds; a new one needs the full margin.
            let continuing = self.active == Some(w);
            let h = if continuing { cfg.hysteresis } else { 1.0 };
            let margin = if continuing { 0.0 } else { cfg.margin };
            let shape = c > cfg.min_cosine * h && c - second >= margin;
            let proj = m.projection[w.index()];
            let strong = proj > cfg.rate_threshold * h;
            // Unambiguous evidence needs no confirmation: a wide margin over every other type
            // and a rate well clear of the noise.
            let clear =
                c - second >= cfg.instant_margin && proj > cfg.rate_threshold * cfg.instant_rate;
            (shape && proj > 0.5 * cfg.rate_threshold * h).then_some((w, strong, clear))
        });
        let Some((w, strong, clear)) = candidate else {
            self.active = None;
            self.pending = None;
            self.released = None;
            return Decision::None;
        };
        let proj = m.projection[w.index()];
        if self.active == Some(w) && strong {
            if proj >= cfg.release_fraction * self.peak {
                self.peak = self.peak.max(proj);
                return Decision::Emit {
                    manip: w,
                    newly: false,
                };
            }
            self.released = Some((w, cfg.release_fraction * self.peak));
        }
        self.active = None;
        match self.released {
            Some((r, level)) if r == w && proj < level => {
                self.pending = None;
                return Decision::None;
            }
            _ => self.released = None,
        }
        let count = match self.pending {
            Some((p, n)) if p == w => n + 1,
            _ => 1,
        };
        if strong && (clear || count >= cfg.confirm_cycles.max(1)) {
            self.pending = None;
            self.active = Some(w);
            self.peak = proj;
            Decision::Emit {
                manip: w,
                newly: true,
            }
        } else {
            self.pending = Some((w, count));
            Decision::Pending(w)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(code: &str) -> Manipulation {
        code.parse().unwrap()
    }

    #[test]
    fn separates_a_pattern_from_its_superset() {
        let mut r = [0.0; 10];
        r[6] = -1.0; // pure middle-PIP extension
        let x = matches(&r, 0.0);
        assert!(x.cosine[m("ZRN").index()] > 0.99);
        assert!(x.cosine[m("XTP").index()] < 0.4);
    }

    #[test]
    fn needs_confirmation_then_holds() {
        let cfg = HandymanConfig::default();
        // An ambiguous shape (thumb partly still) needs confirmation.
        let mut r = TABLE_I[m("XTP").index()].map(|p| f32::from(p) * 1.5);
        r[0] = 0.0;
        r[1] = 0.0;
        let x = matches(&r, 0.0);
        assert!(x.cosine[m("XTP").index()] - x.cosine[m("YRP").index()] < cfg.instant_margin);
        let mut c = Robust::default();
        assert_eq!(
            c.step(&x, &Manipulation::ALL, &cfg),
            Decision::Pending(m("XTP"))
        );
        assert_eq!(
            c.step(&x, &Manipulation::ALL, &cfg),
            Decision::Emit {
                manip: m("XTP"),
                newly: true
            }
        );
        assert_eq!(
            c.step(&x, &Manipulation::ALL, &cfg),
            Decision::Emit {
                manip: m("XTP"),
                newly: false
            }
        );
        let still = matches(&[0.0; 10], 0.0);
        assert_eq!(c.step(&still, &Manipulation::ALL, &cfg), Decision::None);
    }

    #[test]
    fn unambiguous_motion_is_emitted_at_once() {
        let cfg = HandymanConfig::default();
        let r = TABLE_I[m("ZTP").index()].map(|p| f32::from(p) * 1.5);
        let mut c = Robust::default();
        let d = c.step(&matches(&r, 0.0), &Manipulation::ALL, &cfg);
        assert_eq!(
            d,
            Decision::Emit {
                manip: m("ZTP"),
                newly: true
            }
        );
    }

    #[test]
    fn weak_one_sensor_pulses_wait_for_confirmation() {
        // A quantization step on the wrist: a perfect YTP shape, at a rate just over the
        // threshold — not clear enough to be emitted at once.
        let cfg = HandymanConfig::default();
        let mut r = [0.0; 10];
        r[9] = -1.2 * cfg.rate_threshold;
        let weak = matches(&r, 0.0);
        let mut c = Robust::default();
        assert_eq!(
            c.step(&weak, &Manipulation::ALL, &cfg),
            Decision::Pending(m("YTP"))
        );
        assert_eq!(
            c.step(&matches(&[0.0; 10], 0.0), &Manipulation::ALL, &cfg),
            Decision::None
        );
        // The same shape at a stroke's rate is emitted at once.
        r[9] = -2.0 * cfg.instant_rate * cfg.rate_threshold;
        assert!(matches!(
            c.step(&matches(&r, 0.0), &Manipulation::ALL, &cfg),
            Decision::Emit { newly: true, .. }
        ));
    }

    #[test]
    fn a_stroke_ends_when_its_rate_falls_well_below_its_peak() {
        let cfg = HandymanConfig::default();
        let at = |k: f32| matches(&TABLE_I[m("ZTP").index()].map(|p| f32::from(p) * k), 0.0);
        let mut c = Robust::default();
        let all = &Manipulation::ALL;
        assert!(matches!(c.step(&at(2.0), all, &cfg), Decision::Emit { .. }));
        assert!(matches!(c.step(&at(4.0), all, &cfg), Decision::Emit { .. }));
        // Above the (lowered) threshold, but under release_fraction × the peak: over.
        let tail = 0.9 * cfg.release_fraction * 4.0;
        assert!(tail > cfg.rate_threshold * cfg.hysteresis);
        assert_eq!(c.active(), Some(m("ZTP")));
        assert_eq!(c.step(&at(tail), all, &cfg), Decision::None);
        assert_eq!(c.step(&at(0.9 * tail), all, &cfg), Decision::None);
        // A new stroke of the same manipulation starts it again.
        assert!(matches!(
            c.step(&at(4.0), all, &cfg),
            Decision::Emit { newly: true, .. }
        ));
    }

    #[test]
    fn a_single_cycle_burst_never_reaches_the_output() {
        // Confirmation in isolation: no evidence counts as unambiguous.
        let cfg = HandymanConfig {
            instant_margin: 1.99,
            ..HandymanConfig::default()
        };
        let mut c = Robust::default();
        let mut a = TABLE_I[m("YRN").index()].map(|p| f32::from(p) * 1.5);
        a[3] = 0.0;
        a[4] = 0.0;
        let mut b = TABLE_I[m("XTP").index()].map(|p| f32::from(p) * 1.5);
        b[0] = 0.0;
        b[1] = 0.0;
        let yr = matches(&a, 0.0);
        let xt = matches(&b, 0.0);
        assert_eq!(
            c.step(&yr, &Manipulation::ALL, &cfg),
            Decision::Pending(m("YRN"))
        );
        assert_eq!(
            c.step(&xt, &Manipulation::ALL, &cfg),
            Decision::Pending(m("XTP"))
        );
        assert!(matches!(
            c.step(&xt, &Manipulation::ALL, &cfg),
            Decision::Emit { .. }
        ));
    }
}
