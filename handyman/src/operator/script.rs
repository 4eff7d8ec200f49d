//! Scripts: what the synthetic operator does, step by step, as a continuous trajectory of
//! intended joint angles with ground-truth labels.

use rand::Rng;
use rand_chacha::ChaCha8Rng;

use crate::glove::sample::{PaperSensor, SENSORS, Sensor};
use crate::operator::profile::OperatorProfile;
use crate::poses::{self, Pose};
use crate::recognizer::table;
use tasklib::gesture::{Direction, FingerMode, Gesture, Manipulation, Trigger};
use tasklib::state::MasterState;

/// Ground truth for a stretch of a trace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Truth {
    /// Transitions and stroke edges: not scored.
    DontCare,
    /// The hand is held still: no manipulation should be recognized.
    Still,
    /// This gesture is being performed: a stroke's core (speed ≥ ½ peak) for motion gestures,
    /// the hold of the reached pose for static ones.
    Gesture(Gesture),
}

impl Truth {
    /// The label written to CSV files: `""`, `still`, or the gesture code.
    pub fn label(self) -> String {
        match self {
            Truth::DontCare => String::new(),
            Truth::Still => "still".into(),
            Truth::Gesture(g) => g.code(),
        }
    }

    /// Parses a CSV label back (`""` and unknown text are [`Truth::DontCare`]).
    pub fn from_label(s: &str) -> Truth {
        match s.trim() {
            "still" => Truth::Still,
            other => other.parse().map(Truth::Gesture).unwrap_or(Truth::DontCare),
        }
    }
}

#[derive(Debug, Clone)]
struct Segment {
    start: f64,
    secs: f64,
    from: Pose,
    to: Pose,
    /// Fraction by which thumb sensors lead (0 = in sync).
    lead: f32,
    kind: SegmentKind,
}

#[derive(Debug, Clone, Copy)]
enum SegmentKind {
    Move,
    Hold(Truth),
    Stroke(Gesture),
}

/// A scripted performance: a piecewise trajectory of intended sensor values.
#[derive(Debug, Clone)]
pub struct Script {
    segments: Vec<Segment>,
    current: Pose,
    t: f64,
}

const THUMB: [Sensor; 4] = [
    Sensor::ThumbRotate,
    Sensor::ThumbMcp,
    Sensor::ThumbIp,
    Sensor::ThumbIndexAbd,
];

/// Minimum-jerk position profile on 0..1.
fn min_jerk(x: f32) -> f32 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 + x * (-15.0 + 6.0 * x))
}

/// Speed of the minimum-jerk profile relative to its peak.
fn speed_ratio(x: f64) -> f64 {
    if (0.0..=1.0).contains(&x) {
        16.0 * x * x * (1.0 - x) * (1.0 - x)
    } else {
        0.0
    }
}

impl Script {
    /// An empty script starting (and held) at `pose`.
    pub fn new(pose: Pose) -> Self {
        Self {
            segments: Vec::new(),
            current: pose,
            t: 0.0,
        }
    }

    /// Total duration (s).
    pub fn duration(&self) -> f64 {
        self.t
    }

    /// The pose reached at the end so far.
    pub fn current(&self) -> Pose {
        self.current
    }

    fn push(&mut self, secs: f64, to: Pose, lead: f32, kind: SegmentKind) {
        let secs = secs.max(1e-3);
        self.segments.push(Segment {
            start: self.t,
            secs,
            from: self.current,
            to,
            lead,
            kind,
        });
        self.current = to;
        self.t += secs;
    }

    /// Holds the current pose.
    pub fn hold(&mut self, secs: f64, truth: Truth) {
        self.push(secs, self.current, 0.0, SegmentKind::Hold(truth));
    }

    /// Moves to `to` (unscored transition).
    pub fn move_to(&mut self, to: Pose, secs: f64) {
        self.push(secs, to, 0.0, SegmentKind::Move);
    }

    /// Moves along `delta` as a scored motion gesture.
    pub fn stroke(&mut self, delta: &Pose, secs: f64, lead: f32, gesture: Gesture) {
        let mut to = self.current;
        for (t, d) in to.iter_mut().zip(delta) {
            *t += d;
        }
        self.push(secs, to, lead, SegmentKind::Stroke(gesture));
    }

    /// The intended pose and ground truth at time `t`.
    pub fn at(&self, t: f64) -> (Pose, Truth) {
        let i = self.segments.partition_point(|s| s.start + s.secs <= t);
        let Some(seg) = self.segments.get(i) else {
            return (self.current, Truth::Still);
        };
        let x = ((t - seg.start) / seg.secs).clamp(0.0, 1.0);
        let mut pose = seg.from;
        let lead = f64::from(seg.lead);
        // The fingers start `lead` late; the thumb starts at once and both finish together.
        let main = min_jerk(((x - lead) / (1.0 - lead)) as f32);
        let thumb = min_jerk(x as f32);
        for (k, p) in pose.iter_mut().enumerate() {
            let is_thumb = THUMB.iter().any(|s| s.index() == k);
            let s = if is_thumb { thumb } else { main };
            *p += s * (seg.to[k] - seg.from[k]);
        }
        let truth = match seg.kind {
            SegmentKind::Move => Truth::DontCare,
            SegmentKind::Hold(truth) => truth,
            SegmentKind::Stroke(g) => {
                let xm = ((x - lead) / (1.0 - lead)).clamp(-1.0, 2.0);
                if speed_ratio(xm) >= 0.5 {
                    Truth::Gesture(g)
                } else {
                    Truth::DontCare
                }
            }
        };
        (pose, truth)
    }
}

/// Builds scripts for one operator (profile + seeded per-stroke variation).
pub struct Builder<'a> {
    /// The script being built.
    pub script: Script,
    profile: &'a OperatorProfile,
    rng: &'a mut ChaCha8Rng,
}

impl<'a> Builder<'a> {
    /// Starts at the pose of `state`, held briefly.
    pub fn new(profile: &'a OperatorProfile, rng: &'a mut ChaCha8Rng, state: MasterState) -> Self {
        let mut b = Self {
            script: Script::new(poses::pose_of_state(state)),
            profile,
            rng,
        };
        b.pause(Truth::Still);
        b
    }

    fn vary(&mut self, x: f64, spread: f64) -> f64 {
        x * self.rng.random_range(1.0 - spread..1.0 + spread)
    }

    /// A pause between gestures.
    pub fn pause(&mut self, truth: Truth) {
        let secs = self.vary(f64::from(self.profile.pause_time), 0.2);
        self.script.hold(secs, truth);
    }

    /// Performs a static gesture: move to its pose, hold it (labelled) until recognized.
    pub fn pose(&mut self, g: Gesture) {
        let Some(target) = poses::pose_of(g) else {
            return;
        };
        let secs = self.vary(f64::from(self.profile.move_time), 0.15);
        self.script.move_to(target, secs);
        let hold = self.vary(0.5, 0.1);
        self.script.hold(hold, Truth::Gesture(g));
    }

    /// Performs a manipulation and returns to where it started: by the opposite gesture where
    /// Table I mirrors (all DoF but Z-rotate), else by an unscored repositioning move (ZRN
    /// extends the middle PIP, ZRP flexes the middle MCP: neither undoes the other).
    pub fn out_and_back(&mut self, mode: FingerMode, manip: Manipulation) {
        let start = self.script.current();
        self.manipulate(mode, manip, 1.0);
        self.pause(Truth::Still);
        if manip.dof == tasklib::gesture::Dof::ZR {
            let secs = self.vary(f64::from(self.profile.stroke_time), 0.15);
            self.script.move_to(start, secs);
        } else {
            self.manipulate(mode, manip.opposite(), 1.0);
        }
        self.pause(Truth::Still);
    }

    /// Performs one manipulation stroke of `fraction` × the full amplitude.
    pub fn manipulate(&mut self, mode: FingerMode, manip: Manipulation, fraction: f32) {
        let amp = self.profile.stroke_amplitude * fraction;
        let mut d = [0.0f32; SENSORS];
        for (i, p) in table::pattern(manip).iter().enumerate() {
            let v = self.rng.random_range(0.85f32..1.15);
            d[PaperSensor::ALL[i].sensor().index()] =
                f32::from(*p) * amp * self.profile.stroke_gain[i] * v;
        }
        if mode == FingerMode::Five {
            // Ring and little fingers follow the middle finger.
            for (from, to) in [
                (Sensor::MiddleMcp, Sensor::RingMcp),
                (Sensor::MiddleMcp, Sensor::PinkieMcp),
                (Sensor::MiddlePip, Sensor::RingPip),
                (Sensor::MiddlePip, Sensor::PinkiePip),
            ] {
                d[to.index()] = d[from.index()];
            }
        }
        let lead = if manip.dir == Direction::Positive {
            self.profile.thumb_lead
        } else {
            0.0
        };
        let secs = self.vary(f64::from(self.profile.stroke_time), 0.15);
        self.finish_stroke(d, secs, lead, Gesture::Manipulate { mode, manip });
    }

    /// Squeezes or releases the pistol trigger (index PIP, Table II).
    pub fn trigger(&mut self, t: Trigger) {
        let mut d = [0.0f32; SENSORS];
        let sign = if t == Trigger::Squeeze { 1.0 } else { -1.0 };
        d[Sensor::IndexPip.index()] = sign * 0.45 * self.rng.random_range(0.85f32..1.15);
        let secs = self.vary(f64::from(self.profile.stroke_time), 0.15);
        self.finish_stroke(d, secs, 0.0, Gesture::Trigger(t));
    }

    fn finish_stroke(&mut self, mut d: Pose, secs: f64, lead: f32, g: Gesture) {
        // Distal joints follow the proximal interphalangeal joints (human coupling ≈ 2/3).
        for (pip, dip) in [
            (Sensor::IndexPip, Sensor::IndexDip),
            (Sensor::MiddlePip, Sensor::MiddleDip),
            (Sensor::RingPip, Sensor::RingDip),
            (Sensor::PinkiePip, Sensor::PinkieDip),
        ] {
            d[dip.index()] += d[pip.index()] * (2.0 / 3.0);
        }
        let d = leak(&d, self.profile.leakage);
        self.script.stroke(&d, secs, lead, g);
    }
}

/// Cross-finger leakage: a fraction of each finger joint's motion shows on the same joint of
/// the neighbouring fingers; thumb MCP↔IP and wrist pitch↔yaw couple at half that.
fn leak(d: &Pose, k: f32) -> Pose {
    use Sensor::*;
    let fingers = [
        [IndexMcp, IndexPip, IndexDip],
        [MiddleMcp, MiddlePip, MiddleDip],
        [RingMcp, RingPip, RingDip],
        [PinkieMcp, PinkiePip, PinkieDip],
    ];
    let mut out = *d;
    for f in 0..4 {
        for j in 0..3 {
            let v = d[fingers[f][j].index()];
            if f > 0 {
                out[fingers[f - 1][j].index()] += k * v;
            }
            if f < 3 {
                out[fingers[f + 1][j].index()] += k * v;
            }
        }
    }
    for (a, b) in [(ThumbMcp, ThumbIp), (WristPitch, WristYaw)] {
        out[a.index()] += 0.5 * k * d[b.index()];
        out[b.index()] += 0.5 * k * d[a.index()];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn stroke_core_is_labelled_and_edges_are_not() {
        let profile = OperatorProfile::ideal();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let mut b = Builder::new(&profile, &mut rng, MasterState::Grasp(FingerMode::Three));
        let start = b.script.duration();
        let m: Manipulation = "XTP".parse().unwrap();
        b.manipulate(FingerMode::Three, m, 1.0);
        let end = b.script.duration();
        let g = Gesture::Manipulate {
            mode: FingerMode::Three,
            manip: m,
        };
        assert_eq!(b.script.at(start + 0.01).1, Truth::DontCare);
        assert_eq!(b.script.at(0.5 * (start + end)).1, Truth::Gesture(g));
        assert_eq!(b.script.at(end - 0.01).1, Truth::DontCare);
        // The stroke moves the thumb IP the way Table I says (XTP: c −).
        let c0 = b.script.at(start).0[Sensor::ThumbIp.index()];
        let c1 = b.script.at(end).0[Sensor::ThumbIp.index()];
        assert!(c1 < c0 - 0.2);
    }

    #[test]
    fn leakage_shows_on_the_neighbouring_fingers() {
        let mut d = [0.0f32; SENSORS];
        d[Sensor::MiddlePip.index()] = 1.0;
        d[Sensor::WristPitch.index()] = 1.0;
        let out = leak(&d, 0.4);
        assert_eq!(out[Sensor::MiddlePip.index()], 1.0);
        assert!((out[Sensor::IndexPip.index()] - 0.4).abs() < 1e-6);
        assert!((out[Sensor::RingPip.index()] - 0.4).abs() < 1e-6);
        assert_eq!(out[Sensor::PinkiePip.index()], 0.0, "only the neighbours");
        assert_eq!(out[Sensor::MiddleMcp.index()], 0.0, "the same joint only");
        assert!((out[Sensor::WristYaw.index()] - 0.2).abs() < 1e-6);
        // Through a stroke: a leaky operator's ZRN (middle PIP alone) moves the index PIP.
        let mut profile = OperatorProfile::ideal();
        profile.leakage = 0.4;
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let mut b = Builder::new(&profile, &mut rng, MasterState::Grasp(FingerMode::Three));
        let start = b.script.current();
        b.manipulate(FingerMode::Three, "ZRN".parse().unwrap(), 1.0);
        let end = b.script.current();
        let moved = |s: Sensor| end[s.index()] - start[s.index()];
        let ratio = moved(Sensor::IndexPip) / moved(Sensor::MiddlePip);
        assert!((ratio - 0.4).abs() < 1e-3, "{ratio}");
    }

    #[test]
    fn labels_round_trip() {
        for t in [
            Truth::DontCare,
            Truth::Still,
            Truth::Gesture(Gesture::Standby),
        ] {
            assert_eq!(Truth::from_label(&t.label()), t);
        }
    }
}
