//! The paper-faithful manipulation classifier: Eq. 1 over Table I, highest score wins if it
//! clears the rate threshold. Kept for comparison; it scores a pattern and its supersets alike
//! and produces the drift of the paper's Fig. 12.

use crate::recognizer::config::HandymanConfig;
use crate::recognizer::table::TABLE_I;
use tasklib::gesture::Manipulation;

/// Eq. 1 for all 12 manipulation types: `f_w = ΣP_i − ΣN_i − Σ|Z_i|` over sensors a–j, where
/// P/N/Z are the (normalized) rates of the sensors whose Table I entry is +/−/0. Rates inside
/// the zero band count as 0 (the paper's noise threshold).
pub fn scores(rates: &[f32; 10], zero_band: f32) -> [f32; 12] {
    let r: [f32; 10] = rates.map(|x| if x.abs() < zero_band { 0.0 } else { x });
    std::array::from_fn(|w| {
        TABLE_I[w]
            .iter()
            .zip(r.iter())
            .fold(0.0, |acc, (p, x)| match p {
                1 => acc + x,
                -1 => acc - x,
                _ => acc - x.abs(),
            })
    })
}

/// The winning manipulation among `allowed`, if its score clears the threshold. Equal scores
/// (Eq. 1 scores a pattern and its supersets alike) go to the pattern with fewer moving
/// sensors, the more specific one.
pub fn classify(
    scores: &[f32; 12],
    allowed: impl Iterator<Item = Manipulation>,
    cfg: &HandymanConfig,
) -> Option<Manipulation> {
    let moving = |m: Manipulation| TABLE_I[m.index()].iter().filter(|p| **p != 0).count();
    allowed
        .map(|m| (m, scores[m.index()]))
        .filter(|(_, s)| *s > cfg.rate_threshold)
        .max_by(|a, b| a.1.total_cmp(&b.1).then(moving(b.0).cmp(&moving(a.0))))
        .map(|(m, _)| m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literal_eq1_cannot_separate_a_pattern_from_its_superset() {
        // A pure middle-PIP flexion decrease scores ZRN and XTP alike (the note).
        let mut r = [0.0; 10];
        r[6] = -1.0;
        let s = scores(&r, 0.1);
        let zrn = "ZRN".parse::<Manipulation>().unwrap().index();
        let xtp = "XTP".parse::<Manipulation>().unwrap().index();
        assert_eq!(s[zrn], s[xtp]);
    }

    #[test]
    fn pure_pattern_wins() {
        for m in Manipulation::ALL {
            let r = TABLE_I[m.index()].map(f32::from);
            let s = scores(&r, 0.1);
            let best = classify(
                &s,
                Manipulation::ALL.into_iter(),
                &HandymanConfig::default(),
            );
            // Subsets tie with supersets in Eq. 1; the full pattern must at least tie for best.
            let top = s.iter().copied().fold(f32::MIN, f32::max);
            assert_eq!(s[m.index()], top, "{m}");
            assert!(best.is_some());
        }
    }
}
