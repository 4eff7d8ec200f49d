#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The pistol grip under gravity on the built-in DLR/HIT Hand II, through the workcell: the
//! hand grips the tool out of its cradle, the index squeezes and releases its trigger for 30 s
//! of simulated time, the hand lets go and the cradle carries the tool back — three sessions in
//! a row in one workcell. The tool must stay held (slip measured against where it settled in
//! the hand), the trigger must reach full travel against a power tool's spring with the index
//! pressing ≥ 5 N and come back, and the released tool must rest at its place again.

use tasklib::adapter::{Phase, TaskInput};
use tasklib::state::{SlaveState, TriggerState};
use workcell::{CONTROL_PERIOD, ObjectKind, Workcell, WorkcellConfig};

/// Seconds of trigger cycles per session.
const CYCLING_S: f64 = 30.0;
/// One squeeze, then one release, each this long (s).
const HALF_CYCLE_S: f64 = 1.0;
/// The share of the trigger's travel that counts as pulled all the way.
const FULL: f32 = 0.95;

fn cycles(s: f64) -> usize {
    (s / CONTROL_PERIOD).round() as usize
}

fn pistol(t: TriggerState) -> TaskInput {
    TaskInput {
        state: SlaveState::Pistol(t),
        targets: [0.0; 6],
    }
}

/// The index finger's normal force on what it touches (N).
fn index_force(cell: &Workcell) -> f32 {
    cell.sim()
        .unwrap()
        .link_contacts()
        .iter()
        .filter(|c| c.link.starts_with("index_"))
        .map(|c| c.normal_force)
        .sum()
}

/// What one session measured.
#[derive(Debug, Default)]
struct Session {
    grip_s: f64,
    slip: f32,
    /// Per squeeze: the furthest travel (m) and the index's largest force at full travel (N).
    squeezes: Vec<(f32, f32)>,
    /// Per release: the travel it ends at (m).
    releases: Vec<f32>,
    grip_mean: f32,
    grip_peak: f32,
}

/// Grips the tool, cycles its trigger for [`CYCLING_S`] and measures.
fn grip_and_cycle(cell: &mut Workcell, session: usize) -> Session {
    let mut s = Session::default();
    // Grip: until the grip holds, then on to 3 s, the tray gone.
    let mut held_at = None;
    for i in 0..cycles(3.0) {
        let r = cell.cycle(&pistol(TriggerState::Released)).unwrap();
        if r.phase == Phase::Hold && held_at.is_none() {
            held_at = Some(i);
        }
    }
    s.grip_s = held_at.expect("the grip holds") as f64 * CONTROL_PERIOD;
    let o = cell.object().unwrap();
    assert!(o.held && !o.on_support, "session {session}: {o:?}");
    let settled = cell.object_pose().unwrap();
    let (mut sum, mut n) = (0.0f32, 0);
    let half = cycles(HALF_CYCLE_S);
    for k in 0..(cycles(CYCLING_S) / half) {
        let t = if k % 2 == 0 {
            TriggerState::Squeezed
        } else {
            TriggerState::Released
        };
        let (mut furthest, mut force, mut travel) = (0.0f32, 0.0f32, 0.0f32);
        for _ in 0..half {
            let r = cell.cycle(&pistol(t)).unwrap();
            assert_eq!(r.phase, Phase::Hold, "session {session}, cycle {k}");
            let o = cell.object().unwrap();
            assert!(o.held && !o.dropped, "session {session}, cycle {k}: {o:?}");
            let p = cell.object_pose().unwrap();
            s.slip = s.slip.max((p.translation - settled.translation).length());
            s.grip_peak = s.grip_peak.max(o.grip_force_n);
            sum += o.grip_force_n;
            n += 1;
            travel = cell.trigger_travel().unwrap();
            furthest = furthest.max(travel);
            if t == TriggerState::Squeezed && travel >= FULL * full_travel() {
                force = force.max(index_force(cell));
            }
        }
        if t == TriggerState::Squeezed {
            s.squeezes.push((furthest, force));
        } else {
            s.releases.push(travel);
        }
    }
    s.grip_mean = sum / n.max(1) as f32;
    s
}

fn full_travel() -> f32 {
    workcell::object::pistol_spec(engine::Pose::IDENTITY).travel
}

#[test]
fn builtin_hand_holds_the_pistol_under_gravity_through_30_s_of_trigger_cycles() {
    let mut cell = Workcell::new(WorkcellConfig {
        object: ObjectKind::Pistol,
        mode: tasklib::FingerMode::Five,
        ..WorkcellConfig::default()
    })
    .unwrap();
    let spec = workcell::object::pistol_spec(engine::Pose::IDENTITY);
    let spring = spec.full_travel_force();
    assert!(spring >= 5.0, "a power tool's trigger: {spring} N");
    let site = cell.site().unwrap();
    for session in 0..3 {
        let s = grip_and_cycle(&mut cell, session);
        // Let go: the cradle comes up under the tool and carries it back.
        for _ in 0..cycles(3.0) {
            cell.cycle(&TaskInput::STANDBY).unwrap();
        }
        let o = cell.object().unwrap().clone();
        let back = (cell.object_pose().unwrap().translation - site.translation).length();
        let least = s.squeezes.iter().map(|q| q.0).fold(f32::MAX, f32::min);
        let weakest = s.squeezes.iter().map(|q| q.1).fold(f32::MAX, f32::min);
        let most_back = s.releases.iter().copied().fold(0.0f32, f32::max);
        println!(
            "session {session}: held after {:.2} s; {CYCLING_S} s of trigger cycles: slip {:.2} \
             mm; every squeeze reached {:.2} mm or more of {:.1} mm (spring {spring:.1} N \
             there), the index pressing {weakest:.1} N or more at full travel; released to \
             {:.2} mm at most; grip force {:.1} N mean, {:.1} N peak; let go: in its cradle {}, \
             {:.1} mm from its place",
            s.grip_s,
            s.slip * 1e3,
            least * 1e3,
            spec.travel * 1e3,
            most_back * 1e3,
            s.grip_mean,
            s.grip_peak,
            o.on_support,
            back * 1e3
        );
        assert!(s.slip < 0.003, "session {session}: slipped {} m", s.slip);
        assert!(least >= FULL * spec.travel, "session {session}: {s:?}");
        assert!(weakest >= 5.0, "session {session}: {s:?}");
        assert!(most_back <= 0.05 * spec.travel, "session {session}: {s:?}");
        assert!(s.grip_peak >= 10.0, "session {session}: {s:?}");
        assert!(o.on_support && !o.dropped, "session {session}: {o:?}");
        assert!(back < 0.008, "session {session}: {back} m from its place");
    }
}

/// The trainer's pistol lesson, as the window runs it: the lesson puts the tool in front of
/// the hand, and good synthetic operators grip it under gravity through the whole chain (glove
/// → HandyMan → master → link → workcell), squeeze and release its trigger without dropping
/// it; the next lesson gets its object back.
#[test]
fn the_trainers_pistol_lesson_grips_the_tool_under_gravity() {
    use handyman::training::lessons;
    use handyman::training::metrics::LessonMetrics;
    use taskman::trainer::{Trainer, TrainerConfig, panel};
    let lesson = lessons::by_id("pistol").unwrap();
    for seed in [1, 2] {
        let op = handyman::operator::SyntheticOperator::new(seed);
        let attempts = panel::run_lesson(engine::builtin::DEFAULT_HAND, None, &lesson, op).unwrap();
        let m = LessonMetrics::of_attempts(&attempts);
        println!("operator {seed}: {m:?}");
        assert!(m.score.is_some_and(|s| s >= 90.0), "{m:?}");
        assert_eq!(m.drops, Some(0), "{m:?}");
        assert!(m.peak_force_n.is_some_and(|f| f >= 10.0), "{m:?}");
    }
    let mut tr = Trainer::new(TrainerConfig::default()).unwrap();
    let before = tr.workcell().object_kind();
    tr.start_training(lesson, true).unwrap();
    assert_eq!(tr.workcell().object_kind(), ObjectKind::Pistol);
    tr.start_training(lessons::by_id("grasps").unwrap(), true)
        .unwrap();
    assert_eq!(tr.workcell().object_kind(), before);
}
