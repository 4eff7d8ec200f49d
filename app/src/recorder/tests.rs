#![allow(clippy::unwrap_used, clippy::expect_used)]

use recording::{JointStateMsg, Reader, Topic, WireFrame};
use workcell::{Workcell, WorkcellConfig};

use super::replay::Replay;
use super::*;
use crate::cli::session::{ACCEPTANCE_SCRIPT, session_trace};
use crate::master_side::InProcess;

#[test]
fn datagram_headers_give_direction_and_sequence() {
    // A command: header 0xAA (task, v1, keyed), seq 7.
    let cmd = [0xAA, 7, 0, 0, 0, 1, 2, 3];
    assert_eq!(frame_header(&cmd), (Direction::MasterToSlave, 7));
    // An ack: direction bit set, state byte, last seq 9.
    let ack = [0xAB, 4, 9, 0, 0, 0];
    assert_eq!(frame_header(&ack), (Direction::SlaveToMaster, 9));
    // A joint-space frame (class 0xC) carries its sequence where a command does.
    assert_eq!(
        frame_header(&[0xCA, 5, 1, 0, 0, 9]),
        (Direction::MasterToSlave, 261)
    );
    // A hello: handshake class, no sequence.
    assert_eq!(
        frame_header(&[0xBA, 1, 2, 3, 4, 5]),
        (Direction::MasterToSlave, 0)
    );
    assert_eq!(frame_header(&[]), (Direction::MasterToSlave, 0));
}

/// An in-process session recorded through the scenario loop: every channel the two sides
/// write is there, and the glove channel replays into the same recognizer output.
#[test]
fn an_in_process_session_records_every_channel_and_replays_the_same_cycles() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.mcap");
    let trace = session_trace("FORM3,GRASP3,3:XTP,FORM3,STANDBY", 2, 100.0).unwrap();
    let mut side = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
    let recorder = Recorder::create(&path, 0, &[("hand", "builtin".into())]).unwrap();
    side.set_recorder(Some(recorder.clone()));
    crate::scenario::run_trace(&mut side, &trace).unwrap();
    recorder.finish().unwrap();

    let r = Reader::open(&path).unwrap();
    assert!(r.damage().is_none());
    for topic in [
        Topic::Glove,
        Topic::Cycle,
        Topic::MasterState,
        Topic::SlaveState,
        Topic::Wire,
        Topic::LinkStats,
        Topic::JointTargets,
        Topic::JointStates,
        Topic::Phase,
        Topic::Object,
        Topic::ObjectPose,
        Topic::ObjectScene,
    ] {
        assert!(r.count(topic) > 0, "{} is empty", topic.name());
    }
    assert_eq!(r.count(Topic::Glove), trace.samples.len());
    let wire: Vec<(u64, WireFrame)> = r.decode(Topic::Wire).unwrap();
    let up = wire
        .iter()
        .filter(|(_, w)| w.direction == Direction::SlaveToMaster)
        .count();
    assert!(
        up > 0 && up < wire.len(),
        "both directions: {up} of {}",
        wire.len()
    );
    let seqs: Vec<u64> = wire
        .iter()
        .filter(|(_, w)| w.direction == Direction::MasterToSlave && w.seq > 0)
        .map(|(_, w)| w.seq)
        .collect();
    assert!(seqs.windows(2).all(|p| p[1] > p[0]), "commands in sequence");
    let joints: Vec<(u64, JointStateMsg)> = r.decode(Topic::JointStates).unwrap();
    let j = &joints[joints.len() / 2].1;
    assert!(!j.name.is_empty() && j.name.len() == j.position.len());
    assert_eq!(j.velocity.len(), j.effort.len());

    // Replay: the glove channel is the trace, bit for bit, and HandyMan makes the same cycles.
    let replay = Replay::open(&path).unwrap();
    assert_eq!(replay.trace.samples, trace.samples);
    let mut p = handyman::Pipeline::new(
        handyman::HandymanConfig::default(),
        tasklib::state::MasterState::Standby,
    )
    .unwrap();
    let again = p.run(&replay.trace.samples).unwrap();
    assert_eq!(again.len(), replay.cycles.len());
    for (a, (_, c)) in again.iter().zip(&replay.cycles) {
        assert_eq!(
            a.output
                .gesture
                .map_or_else(|| "NONE".into(), |g| g.to_string()),
            c.gesture
        );
        assert_eq!(a.state.label(), c.state);
        assert_eq!(a.output.active_dx(), c.dx);
    }
    let (cycle, object) = replay.recorded_at(1e9);
    assert_eq!(cycle.map(|c| c.state.as_str()), Some("STANDBY"));
    assert!(object.is_some());
    assert!(
        replay
            .describe_at(1e9)
            .starts_with("Recorded: master STANDBY")
    );
    assert_eq!(replay.recorded_at(-1.0), (None, None));
}

#[test]
fn a_write_error_stops_the_recording_and_is_returned_at_the_end() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("e.mcap");
    let recorder = Recorder::create(&path, 0, &[]).unwrap();
    let sample = GloveSample {
        t: 0.0,
        values: [f32::NAN; 22],
    };
    // NaN has no JSON number: serde_json writes `null`, which decodes as no sample.
    recorder.glove(&sample, 0.0, None);
    assert!(recorder.is_recording());
    recorder.finish().unwrap();
    let e = Replay::open(&path).unwrap_err().to_string();
    assert!(e.contains("e.mcap") && e.contains("/glove"), "{e}");
}

#[test]
fn acceptance_session_replays_from_its_recording() {
    // The whole 43-gesture session: the replay's recognizer output equals the original's.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("a.mcap");
    let trace = session_trace(ACCEPTANCE_SCRIPT, 5, 100.0).unwrap();
    let mut side = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
    let recorder = Recorder::create(&path, 0, &[]).unwrap();
    side.set_recorder(Some(recorder.clone()));
    let before = crate::scenario::run_trace(&mut side, &trace).unwrap();
    recorder.finish().unwrap();
    let replay = Replay::open(&path).unwrap();
    let mut again_side = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
    let after = crate::scenario::run_trace(&mut again_side, &replay.trace).unwrap();
    assert_eq!(before.len(), after.len());
    for (b, a) in before.iter().zip(&after) {
        assert_eq!(b.task, a.task);
        assert_eq!(b.success, a.success, "{}", b.task);
    }
}

/// The master side records each sample's raw reading beside it, in task and in joint space;
/// samples without one (past the end of the readings, or `None`) are recorded without.
#[test]
fn the_master_side_records_raw_readings_with_their_samples() {
    use crate::master_side::MasterSide;
    use handyman::recognizer::HandymanConfig;
    let dir = tempfile::tempdir().unwrap();
    let trace = session_trace("FORM3,GRASP3", 1, 100.0).unwrap();
    let batch = &trace.samples[..3];
    let raw = [Some(vec![1u8; 22]), None];
    for control in [workcell::Control::Task, workcell::Control::Joint] {
        let path = dir.path().join(format!("{control:?}.mcap"));
        let recorder = Recorder::create(&path, 0, &[]).unwrap();
        let mut side = MasterSide::new(HandymanConfig::default()).unwrap();
        side.set_control(control);
        side.set_recorder(Some(recorder.clone()));
        let mut slave = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
        side.push_batch_raw(batch, &raw, 0.0, &mut slave, None)
            .unwrap();
        side.push_batch(&trace.samples[3..4], 0.0, &mut slave, None)
            .unwrap();
        recorder.finish().unwrap();
        let glove: Vec<(u64, recording::GloveMsg)> =
            Reader::open(&path).unwrap().decode(Topic::Glove).unwrap();
        let raws: Vec<_> = glove.into_iter().map(|(_, g)| g.raw).collect();
        assert_eq!(raws, [Some(vec![1.0; 22]), None, None, None], "{control:?}");
    }
}
