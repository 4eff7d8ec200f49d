//! The joint-space baseline: the conventional direct mapping of glove joint angles to robot
//! joints that the paper compares TaskMan against (Sec. V-B, its ref. \[3\]).
//!
//! Each robot joint takes `gain · Σ sensors + offset` from the calibrated glove (radians; 0 is
//! the flat open hand, flexion and spreading positive), clamped into the joint's limits. The
//! default map is one-to-one for flexion (the robot's DIP follows its PIP, so the glove's DIP
//! sensors are unused) and splits the glove's between-finger spread over the robot's
//! abduction joints, whose positive direction turns a finger towards the little-finger side.

use handyman::glove::sample::{GloveSample, Sensor};

use crate::config::FingerPose;

/// The source of one robot joint: `gain · (Σ sensors) + offset`, clamped to `[lower, upper]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSource {
    /// Glove sensors summed (up to two; `None` for unused slots).
    pub sensors: [Option<Sensor>; 2],
    /// Gain applied to the sum.
    pub gain: f32,
    /// Offset added after the gain (rad).
    pub offset: f32,
    /// Lower limit (rad).
    pub lower: f32,
    /// Upper limit (rad).
    pub upper: f32,
}

const ABD: (f32, f32) = (-0.2618, 0.2618);
const MCP: (f32, f32) = (0.0, 1.4835);
const PIP: (f32, f32) = (0.0, 1.1345);

const fn src(sensors: [Option<Sensor>; 2], gain: f32, limits: (f32, f32)) -> JointSource {
    JointSource {
        sensors,
        gain,
        offset: 0.0,
        lower: limits.0,
        upper: limits.1,
    }
}

const fn one(s: Sensor, gain: f32, limits: (f32, f32)) -> JointSource {
    src([Some(s), None], gain, limits)
}

/// A glove-to-robot joint map: one source per finger joint (abduction, MCP, PIP).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointMap {
    /// Sources, `[finger][joint]` in [`crate::config::FINGERS`] order.
    pub sources: [[JointSource; 3]; 5],
}

impl Default for JointMap {
    /// The direct map of the DLR/HIT Hand II (see the module docs).
    fn default() -> Self {
        use Sensor as S;
        Self {
            sources: [
                [
                    one(S::ThumbRotate, 1.0, ABD),
                    one(S::ThumbMcp, 1.0, MCP),
                    one(S::ThumbIp, 1.0, PIP),
                ],
                [
                    one(S::MiddleIndexAbd, -0.5, ABD),
                    one(S::IndexMcp, 1.0, MCP),
                    one(S::IndexPip, 1.0, PIP),
                ],
                [
                    src([None, None], 0.0, ABD),
                    one(S::MiddleMcp, 1.0, MCP),
                    one(S::MiddlePip, 1.0, PIP),
                ],
                [
                    one(S::RingMiddleAbd, 0.5, ABD),
                    one(S::RingMcp, 1.0, MCP),
                    one(S::RingPip, 1.0, PIP),
                ],
                [
                    src([Some(S::RingMiddleAbd), Some(S::PinkieRingAbd)], 0.5, ABD),
                    one(S::PinkieMcp, 1.0, MCP),
                    one(S::PinkiePip, 1.0, PIP),
                ],
            ],
        }
    }
}

impl JointMap {
    /// Robot joint targets for a glove sample; non-finite sensor values count as 0.
    pub fn targets(&self, sample: &GloveSample) -> [FingerPose; 5] {
        self.sources.map(|finger| {
            finger.map(|s| {
                let sum: f32 = s
                    .sensors
                    .iter()
                    .flatten()
                    .map(|&x| sample.get(x))
                    .filter(|v| v.is_finite())
                    .sum();
                let v = s.gain * sum + s.offset;
                if s.lower <= s.upper {
                    v.clamp(s.lower, s.upper)
                } else {
                    v
                }
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flexion_maps_one_to_one_and_spread_splits() {
        let mut s = GloveSample::uniform(0.0, 0.0);
        s.set(Sensor::IndexMcp, 0.7);
        s.set(Sensor::IndexPip, 0.4);
        s.set(Sensor::IndexDip, 0.9);
        s.set(Sensor::MiddleIndexAbd, 0.2);
        s.set(Sensor::RingMiddleAbd, 0.1);
        s.set(Sensor::PinkieRingAbd, 0.2);
        s.set(Sensor::ThumbMcp, 3.0);
        let t = JointMap::default().targets(&s);
        assert_eq!(
            t[1],
            [-0.1, 0.7, 0.4],
            "index spreads away from the middle finger"
        );
        assert_eq!(t[2][0], 0.0);
        assert!((t[3][0] - 0.05).abs() < 1e-6 && (t[4][0] - 0.15).abs() < 1e-6);
        assert_eq!(t[0][1], 1.4835, "clamped to the thumb MCP's range");
        let mut bad = GloveSample::uniform(0.0, f32::NAN);
        bad.set(Sensor::MiddleMcp, 0.3);
        let t = JointMap::default().targets(&bad);
        assert_eq!(t[2], [0.0, 0.3, 0.0]);
    }
}
