//! The gamepad → glove mapping: a pure, deterministic function of the pad's state over time
//! that produces the 22 glove sensor values HandyMan reads, so a person without a glove can
//! perform all 43 gestures. The full table is in `docs/gamepad.md`.
//!
//! - **Buttons select static poses** ([`handyman::poses`]): the hand moves there in
//!   [`MapperConfig::move_time_s`] (minimum-jerk) and is then held still, which is what the
//!   static triggers recognize. East = standby (open hand, also releases), West = 3-finger
//!   formation, North = 2-finger formation, South = grasp (GRASP2 from the 2-finger
//!   formation, GRASP3 from the 3-finger one, GRASP5 from the open hand), left shoulder =
//!   pistol grip.
//! - **Sticks, d-pad and triggers drive sensor rates** while a grasp is held: each control
//!   moves the paper sensors a–j along its manipulation's Table I pattern
//!   ([`handyman::recognizer::table`]) at up to [`MapperConfig::rate`] rad/s per sensor, so the
//!   recognizer sees exactly that manipulation. Right stick X = X-translate, right stick Y =
//!   X-rotate, d-pad left/right = Y-rotate, left stick X = Y-translate, left trigger /
//!   right trigger = Z-rotate − / + (3- and 5-finger grasps), left stick Y = Z-translate;
//!   right and up are positive. Offsets from the grasp pose are limited to
//!   ±[`MapperConfig::range`] rad, like a real finger's range.
//! - **Pistol trigger**: in the pistol grip the right trigger flexes the index finger (PIP)
//!   by up to [`MapperConfig::trigger_flex`] rad: pulling squeezes, letting go releases.

use handyman::glove::sample::{GloveSample, PaperSensor, Sensor};
use handyman::poses::{self, Pose};
use handyman::recognizer::table;
use tasklib::gesture::{Direction, Dof, Formation, Gesture, GraspKind, Manipulation};

/// Digital buttons, by position (Xbox letters: South = A, East = B, West = X, North = Y).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Buttons {
    /// South face button (A / Cross): grasp.
    pub south: bool,
    /// East face button (B / Circle): standby.
    pub east: bool,
    /// West face button (X / Square): 3-finger formation.
    pub west: bool,
    /// North face button (Y / Triangle): 2-finger formation.
    pub north: bool,
    /// Left shoulder (LB / L1): pistol grip.
    pub left_shoulder: bool,
    /// D-pad left: Y-rotate negative.
    pub dpad_left: bool,
    /// D-pad right: Y-rotate positive.
    pub dpad_right: bool,
}

/// A gamepad's state at one instant. Axes are −1..1 with right and up positive; triggers 0..1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PadState {
    /// Left stick, horizontal: Y-translate.
    pub left_x: f32,
    /// Left stick, vertical: Z-translate.
    pub left_y: f32,
    /// Right stick, horizontal: X-translate.
    pub right_x: f32,
    /// Right stick, vertical: X-rotate.
    pub right_y: f32,
    /// Left trigger: Z-rotate negative.
    pub left_trigger: f32,
    /// Right trigger: Z-rotate positive; the pistol trigger in the pistol grip.
    pub right_trigger: f32,
    /// The buttons.
    pub buttons: Buttons,
}

/// Tuning of the mapping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapperConfig {
    /// Sensor rate (rad/s) at full deflection.
    pub rate: f32,
    /// Largest offset of a sensor from the grasp pose (rad).
    pub range: f32,
    /// Stick and trigger dead zone (fraction of full deflection).
    pub dead_zone: f32,
    /// Time to move between static poses (s).
    pub move_time_s: f64,
    /// Index PIP flexion at a fully pulled pistol trigger (rad).
    pub trigger_flex: f32,
    /// Fastest index PIP motion for the pistol trigger (rad/s).
    pub trigger_rate: f32,
}

impl Default for MapperConfig {
    /// 0.6 rad/s at full deflection, ±0.5 rad, 15 % dead zone, 0.5 s pose moves, trigger
    /// 0.6 rad at up to 3 rad/s.
    fn default() -> Self {
        Self {
            rate: 0.6,
            range: 0.5,
            dead_zone: 0.15,
            move_time_s: 0.5,
            trigger_flex: 0.6,
            trigger_rate: 3.0,
        }
    }
}

/// The static pose the mapper holds (or moves to).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PadPose {
    /// The open hand.
    Standby,
    /// A formation.
    Formation(Formation),
    /// A grasp (pistol grip included).
    Grasp(GraspKind),
}

impl PadPose {
    /// The gesture this pose performs.
    pub fn gesture(self) -> Gesture {
        match self {
            PadPose::Standby => Gesture::Standby,
            PadPose::Formation(f) => Gesture::Formation(f),
            PadPose::Grasp(k) => Gesture::Grasp(k),
        }
    }

    fn pose(self) -> Pose {
        poses::pose_of(self.gesture()).unwrap_or_else(poses::open_hand)
    }
}

/// Each analog control and the manipulation its positive and negative deflection performs.
fn controls(pad: &PadState) -> [(f32, Manipulation, Manipulation); 6] {
    let m = |dof: Dof, dir: Direction| Manipulation { dof, dir };
    let pair = |v: f32, dof: Dof| (v, m(dof, Direction::Positive), m(dof, Direction::Negative));
    let dpad =
        f32::from(u8::from(pad.buttons.dpad_right)) - f32::from(u8::from(pad.buttons.dpad_left));
    [
        pair(pad.right_y, Dof::XR),
        pair(pad.right_x, Dof::XT),
        pair(dpad, Dof::YR),
        pair(pad.left_x, Dof::YT),
        pair(pad.right_trigger - pad.left_trigger, Dof::ZR),
        pair(pad.left_y, Dof::ZT),
    ]
}

/// Turns pad states into glove samples (see the module doc).
#[derive(Debug, Clone)]
pub struct GamepadMapper {
    cfg: MapperConfig,
    t: f64,
    pose: PadPose,
    /// A pose move in progress: from, elapsed (s).
    moving: Option<(Pose, f64)>,
    /// Offsets of the paper sensors a–j from the pose (manipulation strokes).
    offset: [f32; 10],
    /// Pistol trigger flexion (rad).
    trigger: f32,
    previous: Buttons,
}

impl Default for GamepadMapper {
    fn default() -> Self {
        Self::new(MapperConfig::default())
    }
}

impl GamepadMapper {
    /// A mapper holding the open hand at t = 0.
    pub fn new(cfg: MapperConfig) -> Self {
        Self {
            cfg,
            t: 0.0,
            pose: PadPose::Standby,
            moving: None,
            offset: [0.0; 10],
            trigger: 0.0,
            previous: Buttons::default(),
        }
    }

    /// The pose selected last.
    pub fn pose(&self) -> PadPose {
        self.pose
    }

    /// Time of the last sample (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// The current hand without advancing time.
    pub fn sample(&self) -> GloveSample {
        let target = self.pose.pose();
        let mut v = match self.moving {
            Some((from, elapsed)) => {
                let x = (elapsed / self.cfg.move_time_s.max(1e-6)).clamp(0.0, 1.0) as f32;
                let s = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
                std::array::from_fn(|i| from[i] + (target[i] - from[i]) * s)
            }
            None => target,
        };
        for p in PaperSensor::ALL {
            v[p.sensor().index()] += self.offset[p.index()];
        }
        v[Sensor::IndexPip.index()] += self.trigger;
        GloveSample {
            t: self.t,
            values: v,
        }
    }

    /// Which pose a newly pressed button selects, if any.
    fn selected(&self, b: &Buttons) -> Option<PadPose> {
        let pressed = |now: bool, before: bool| now && !before;
        let p = &self.previous;
        if pressed(b.east, p.east) {
            return Some(PadPose::Standby);
        }
        if pressed(b.west, p.west) {
            return Some(PadPose::Formation(Formation::Three));
        }
        if pressed(b.north, p.north) {
            return Some(PadPose::Formation(Formation::Two));
        }
        if pressed(b.left_shoulder, p.left_shoulder) {
            return Some(PadPose::Grasp(GraspKind::Pistol));
        }
        if pressed(b.south, p.south) {
            return match self.pose {
                PadPose::Standby => Some(PadPose::Grasp(GraspKind::Five)),
                PadPose::Formation(Formation::Two) => Some(PadPose::Grasp(GraspKind::Two)),
                PadPose::Formation(Formation::Three) => Some(PadPose::Grasp(GraspKind::Three)),
                PadPose::Grasp(_) => None,
            };
        }
        None
    }

    fn dead(&self, v: f32) -> f32 {
        let v = if v.is_finite() {
            v.clamp(-1.0, 1.0)
        } else {
            0.0
        };
        let dz = self.cfg.dead_zone.clamp(0.0, 0.95);
        if v.abs() <= dz {
            0.0
        } else {
            v.signum() * (v.abs() - dz) / (1.0 - dz)
        }
    }

    /// Advances by `dt` seconds under `pad` and returns the glove sample at the new time.
    pub fn step(&mut self, pad: &PadState, dt: f64) -> GloveSample {
        let dt = if dt.is_finite() { dt.max(0.0) } else { 0.0 };
        self.t += dt;
        if let Some(next) = self.selected(&pad.buttons)
            && next != self.pose
        {
            self.moving = Some((self.sample().values, 0.0));
            self.pose = next;
            self.offset = [0.0; 10];
            self.trigger = 0.0;
        }
        self.previous = pad.buttons;
        if let Some((from, elapsed)) = self.moving {
            let elapsed = elapsed + dt;
            self.moving = (elapsed < self.cfg.move_time_s).then_some((from, elapsed));
            return self.sample();
        }
        let dtf = dt as f32;
        match self.pose {
            PadPose::Grasp(GraspKind::Pistol) => {
                let target = self.dead(pad.right_trigger).max(0.0) * self.cfg.trigger_flex;
                let step = self.cfg.trigger_rate * dtf;
                self.trigger += (target - self.trigger).clamp(-step, step);
            }
            PadPose::Grasp(kind) => {
                let zr_allowed = kind != GraspKind::Two;
                for (v, pos, neg) in controls(pad) {
                    let v = self.dead(v);
                    if v == 0.0 || (pos.dof == Dof::ZR && !zr_allowed) {
                        continue;
                    }
                    let (m, amount) = if v > 0.0 { (pos, v) } else { (neg, -v) };
                    let pattern = table::pattern(m);
                    for (o, p) in self.offset.iter_mut().zip(pattern) {
                        let r = self.cfg.range;
                        *o = (*o + f32::from(*p) * amount * self.cfg.rate * dtf).clamp(-r, r);
                    }
                }
            }
            PadPose::Standby | PadPose::Formation(_) => {}
        }
        self.sample()
    }
}

/// Sensors a–j that a control moves, for the documentation table: `(control, manipulation,
/// sensors with their trend)`.
pub fn mapping_table() -> Vec<(&'static str, Manipulation, String)> {
    let names = [
        "right stick Y",
        "right stick X",
        "d-pad right/left",
        "left stick X",
        "right/left trigger",
        "left stick Y",
    ];
    let pad = PadState::default();
    let mut out = Vec::new();
    for (name, (_, pos, neg)) in names.iter().zip(controls(&pad)) {
        for m in [pos, neg] {
            let trend: Vec<String> = table::pattern(m)
                .iter()
                .zip(PaperSensor::ALL)
                .filter(|(t, _)| **t != 0)
                .map(|(t, p)| format!("{}{}", p.letter(), if *t > 0 { '+' } else { '−' }))
                .collect();
            out.push((*name, m, trend.join(" ")));
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn press(m: &mut GamepadMapper, f: impl FnOnce(&mut Buttons)) {
        let mut p = PadState::default();
        f(&mut p.buttons);
        m.step(&p, 0.01);
        m.step(&PadState::default(), 1.0);
    }

    #[test]
    fn grasp_button_depends_on_the_formation() {
        let mut m = GamepadMapper::default();
        press(&mut m, |b| b.south = true);
        assert_eq!(m.pose(), PadPose::Grasp(GraspKind::Five));
        press(&mut m, |b| b.south = true);
        assert_eq!(
            m.pose(),
            PadPose::Grasp(GraspKind::Five),
            "no grasp from a grasp"
        );
        for (f, k) in [
            (Formation::Two, GraspKind::Two),
            (Formation::Three, GraspKind::Three),
        ] {
            press(&mut m, |b| b.east = true);
            press(&mut m, |b| match f {
                Formation::Two => b.north = true,
                Formation::Three => b.west = true,
            });
            assert_eq!(m.pose(), PadPose::Formation(f));
            press(&mut m, |b| b.south = true);
            assert_eq!(m.pose(), PadPose::Grasp(k));
        }
        press(&mut m, |b| b.left_shoulder = true);
        assert_eq!(m.pose(), PadPose::Grasp(GraspKind::Pistol));
    }

    #[test]
    fn held_button_selects_once_and_poses_are_reached() {
        let mut m = GamepadMapper::default();
        let mut p = PadState::default();
        p.buttons.west = true;
        for _ in 0..100 {
            m.step(&p, 0.01);
        }
        let want = poses::pose_of(Gesture::Formation(Formation::Three)).unwrap();
        assert_eq!(m.sample().values, want);
        assert!((m.time() - 1.0).abs() < 1e-9);
    }

    #[test]
    fn sticks_follow_table_one_within_range_and_dead_zone() {
        let mut m = GamepadMapper::default();
        press(&mut m, |b| b.south = true);
        let base = m.sample().values;
        let idle = PadState {
            right_x: 0.1,
            left_y: f32::NAN,
            ..PadState::default()
        };
        assert_eq!(
            m.step(&idle, 0.5).values,
            base,
            "dead zone and NaN do nothing"
        );
        let push = PadState {
            right_x: 1.0,
            ..PadState::default()
        };
        let s = m.step(&push, 0.1).values;
        let xtp = table::pattern(Manipulation {
            dof: Dof::XT,
            dir: Direction::Positive,
        });
        for p in PaperSensor::ALL {
            let d = s[p.sensor().index()] - base[p.sensor().index()];
            assert!(
                (d - f32::from(xtp[p.index()]) * 0.06).abs() < 1e-5,
                "{p:?} {d}"
            );
        }
        let s = m.step(&push, 100.0).values;
        let a = Sensor::ThumbRotate.index();
        assert!((s[a] - base[a] - 0.5).abs() < 1e-5, "clamped to the range");
        assert_eq!(mapping_table().len(), 12);
        assert!(
            mapping_table()[2].2.contains("a+"),
            "{:?}",
            mapping_table()[2]
        );
    }

    #[test]
    fn pistol_trigger_flexes_the_index() {
        let mut m = GamepadMapper::default();
        press(&mut m, |b| b.left_shoulder = true);
        let base = m.sample().get(Sensor::IndexPip);
        let pull = PadState {
            right_trigger: 1.0,
            ..PadState::default()
        };
        let s = m.step(&pull, 0.1);
        assert!((s.get(Sensor::IndexPip) - base - 0.3).abs() < 1e-5);
        let s = m.step(&pull, 1.0);
        assert!((s.get(Sensor::IndexPip) - base - 0.6).abs() < 1e-5);
    }
}
