//! [`Recorder`]: one session's MCAP recording (`--record FILE.mcap`, the trainer's Record
//! button), handed to the loops that already exist — the master side
//! ([`crate::master_side::MasterSide::set_recorder`]) and the slave side
//! ([`crate::slave_side::SlaveSide::set_recorder`]) — which write what passes through them.
//! The format is the `recording` crate's.
//!
//! A recorder is a cheap handle (clones write to the same file), so an in-process session's
//! master and slave sides record into one file on one clock. A write error stops the
//! recording (the session goes on) and is returned by [`Recorder::finish`].

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, MutexGuard};

use handyman::GloveSample;
use handyman::recognizer::CycleReport;
use handyman::training::AttemptMetrics;
use recording::{
    Contact, CycleMsg, Direction, GloveMsg, LinkStatsMsg, ObjectMsg, PhaseMsg, StateMsg,
    TaskInputMsg, Topic, TrainingMsg, WireFrame, Writer,
};
use tasklib::adapter::TaskInput;
use tasklib::link::MasterLinkStats;
use tasklib::slave::Slave;
use workcell::Workcell;

use crate::slave_side::SlaveSide;

mod foxglove;
pub mod replay;

use foxglove::object_messages;

/// Link statistics are written once per this many seconds of the session's clock.
const STATS_PERIOD_S: f64 = 1.0;

/// The hand's contacts are read again after this many seconds (the engine's contact query
/// walks every contact pair: at 100 Hz it was most of the recording's cost).
const CONTACTS_PERIOD_S: f64 = 0.1;

/// Nominal size of the recorded object's shape in Foxglove's scene (m): the built-in hand's
/// 5 cm cube or sphere (the pose is measured; the size is only for the picture).
const OBJECT_SIZE_M: f64 = 0.05;

/// A shared handle on one session's recording.
#[derive(Debug, Clone)]
pub struct Recorder {
    inner: Arc<Mutex<Inner>>,
}

#[derive(Debug)]
struct Inner {
    writer: Option<Writer>,
    path: PathBuf,
    error: Option<recording::Error>,
    master_state: Option<String>,
    slave_state: Option<(String, bool)>,
    task_input: Option<TaskInput>,
    phase: Option<(String, u8, u8, bool)>,
    next_master_stats: f64,
    next_slave_stats: f64,
    /// The object's shape as last written (held, dropped) and when it is due again.
    scene: Option<(bool, bool)>,
    next_scene: f64,
    /// The joints' names (read once per hand), the links in contact and when they are due.
    joint_names: Vec<String>,
    contacts: Vec<Contact>,
    next_contacts: f64,
    messages: u64,
    bytes: u64,
}

impl Inner {
    fn write<M: serde::Serialize>(&mut self, topic: Topic, t: f64, message: &M) {
        let Some(w) = self.writer.as_mut() else {
            return;
        };
        if let Err(e) = w.write(topic, t, message) {
            self.error = Some(e);
            self.close();
        }
    }

    /// The slave's state at `t`, written when it changed.
    fn slave_state(&mut self, t: f64, label: String, hold: bool) {
        let state = (label, hold);
        if self.slave_state.as_ref() != Some(&state) {
            let m = StateMsg {
                t,
                state: state.0.clone(),
                hold: state.1,
            };
            self.slave_state = Some(state);
            self.write(Topic::SlaveState, t, &m);
        }
    }

    /// The task input the workcell executes at `t`, written when it changed.
    fn task_input(&mut self, t: f64, input: &TaskInput) {
        if self.task_input.as_ref() == Some(input) {
            return;
        }
        self.task_input = Some(*input);
        let m = TaskInputMsg {
            t,
            state: input.state.label(),
            targets: input.targets,
        };
        self.write(Topic::TaskInput, t, &m);
    }

    fn cell_cycle(&mut self, t: f64, cell: &Workcell) {
        let joints = cell.joint_info();
        if self.joint_names.len() != joints.len()
            || self
                .joint_names
                .iter()
                .zip(joints)
                .any(|(n, j)| *n != j.name)
        {
            self.joint_names = joints.iter().map(|j| j.name.clone()).collect();
        }
        // Out of the lock's state while the messages borrow them.
        let names = std::mem::take(&mut self.joint_names);
        let commands = cell.joint_commands();
        if !commands.is_empty() {
            let pos: Vec<f32> = commands.iter().map(|c| c.position).collect();
            let stiff: Vec<f32> = commands.iter().map(|c| c.stiffness).collect();
            let targets = JointStateRef {
                t,
                name: &names,
                position: &pos,
                velocity: &[],
                effort: &stiff,
            };
            self.write(Topic::JointTargets, t, &targets);
        }
        if let Ok(states) = cell.measured_joints() {
            let (p, v, e): (Vec<f32>, Vec<f32>, Vec<f32>) = (
                states.iter().map(|s| s.position).collect(),
                states.iter().map(|s| s.velocity).collect(),
                states.iter().map(|s| s.effort).collect(),
            );
            let m = JointStateRef {
                t,
                name: &names,
                position: &p,
                velocity: &v,
                effort: &e,
            };
            self.write(Topic::JointStates, t, &m);
        }
        self.joint_names = names;
        if let (Some(sim), Some(o), Some(pose)) = (cell.sim(), cell.object(), cell.object_pose()) {
            if t >= self.next_contacts {
                self.next_contacts = t + CONTACTS_PERIOD_S;
                self.contacts = sim
                    .link_contacts()
                    .into_iter()
                    .filter(|c| c.in_contact)
                    .map(|c| Contact {
                        link: c.link,
                        in_contact: c.in_contact,
                        normal_force: c.normal_force,
                    })
                    .collect();
            }
            let contacts = self.contacts.clone();
            let m = ObjectMsg {
                t,
                position_mm: o.position_mm,
                displacement: o.displacement,
                held: o.held,
                dropped: o.dropped,
                in_reach: o.in_reach,
                contacts,
            };
            self.write(Topic::Object, t, &m);
            let (tf, scene) = object_messages(t, &pose, &m, cell.object_kind());
            self.write(Topic::ObjectPose, t, &tf);
            // The shape follows the pose's frame: written when its colour changes and once a
            // second (for a player that seeks).
            let key = (m.held, m.dropped);
            if self.scene != Some(key) || t >= self.next_scene {
                self.scene = Some(key);
                self.next_scene = t + STATS_PERIOD_S;
                self.write(Topic::ObjectScene, t, &scene);
            }
        }
        if let Some(r) = cell.report() {
            let phase = (
                r.phase.to_string(),
                r.assigned,
                r.in_contact,
                r.at_workspace_limit,
            );
            if self.phase.as_ref() != Some(&phase) {
                let m = PhaseMsg {
                    t,
                    phase: phase.0.clone(),
                    assigned: phase.1,
                    in_contact: phase.2,
                    at_workspace_limit: phase.3,
                };
                self.phase = Some(phase);
                self.write(Topic::Phase, t, &m);
            }
        }
    }

    fn close(&mut self) {
        if let Some(w) = self.writer.take() {
            self.messages = w.messages();
            self.bytes = w.payload_bytes();
            if let Err(e) = w.finish()
                && self.error.is_none()
            {
                self.error = Some(e);
            }
        }
    }
}

/// What a recording of `cell` says in its metadata about who measured what: `joint_states`
/// (the simulation, or a real hand's driver) and `object` (simulated, or none for a real hand:
/// no object pose is recorded, never a made-up one).
pub fn cell_metadata(cell: &Workcell) -> [(&'static str, String); 2] {
    let m = cell.measurement();
    [
        ("joint_states", m.joints().to_string()),
        ("object", m.object().to_string()),
    ]
}

/// The Unix time now, in nanoseconds: the epoch of a live session's recording.
pub fn unix_now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| u64::try_from(d.as_nanos()).unwrap_or(u64::MAX))
}

impl Recorder {
    /// Starts recording to `path`: times `t` of the session's clock are logged at
    /// `epoch_ns + t` (see [`recording::Writer::create`]); `metadata` describes the session.
    pub fn create(
        path: &Path,
        epoch_ns: u64,
        metadata: &[(&str, String)],
    ) -> recording::Result<Self> {
        let mut meta = vec![("tool", format!("taskman {}", env!("CARGO_PKG_VERSION")))];
        meta.extend(metadata.iter().cloned());
        let writer = Writer::create(path, epoch_ns, &meta)?;
        Ok(Self {
            inner: Arc::new(Mutex::new(Inner {
                writer: Some(writer),
                path: path.to_path_buf(),
                error: None,
                master_state: None,
                slave_state: None,
                task_input: None,
                phase: None,
                next_master_stats: 0.0,
                next_slave_stats: 0.0,
                scene: None,
                next_scene: 0.0,
                joint_names: Vec::new(),
                contacts: Vec::new(),
                next_contacts: 0.0,
                messages: 0,
                bytes: 0,
            })),
        })
    }

    fn lock(&self) -> MutexGuard<'_, Inner> {
        // A panic while holding the lock leaves a recording whose state is still consistent
        // (each write is whole or not at all).
        self.inner
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// The file.
    pub fn path(&self) -> PathBuf {
        self.lock().path.clone()
    }

    /// Messages written so far, and their payload bytes.
    pub fn written(&self) -> (u64, u64) {
        let g = self.lock();
        match &g.writer {
            Some(w) => (w.messages(), w.payload_bytes()),
            None => (g.messages, g.bytes),
        }
    }

    /// Whether the recording is still being written (no error, not finished).
    pub fn is_recording(&self) -> bool {
        self.lock().writer.is_some()
    }

    /// One glove sample as HandyMan received it at `at` (the loop's clock; the message keeps
    /// the sample's own time), calibrated, and the `raw` bytes it was calibrated from where
    /// the source had them.
    pub fn glove(&self, sample: &GloveSample, at: f64, raw: Option<&[u8]>) {
        let m = GloveMsg {
            t: sample.t,
            calibrated: sample.values.to_vec(),
            raw: raw.map(|b| b.iter().map(|&v| f32::from(v)).collect()),
        };
        self.lock().write(Topic::Glove, at, &m);
    }

    /// One recognition cycle completed at `at` (the loop's clock), and the master's state
    /// when it changed.
    pub fn cycle(&self, report: &CycleReport, at: f64) {
        let o = &report.output;
        let m = CycleMsg {
            t: o.t,
            rates: o.rates.to_vec(),
            f_w: o.scores.to_vec(),
            gesture: o.gesture.map_or_else(|| "NONE".into(), |g| g.to_string()),
            dx: o.active_dx(),
            state: report.state.label(),
            rejected: report.rejection.map(|r| r.to_string()),
            released: report.released,
        };
        let mut g = self.lock();
        g.write(Topic::Cycle, at, &m);
        if g.master_state.as_deref() != Some(m.state.as_str()) {
            g.master_state = Some(m.state.clone());
            let s = StateMsg {
                t: o.t,
                state: m.state,
                hold: false,
            };
            g.write(Topic::MasterState, at, &s);
        }
    }

    /// A link datagram at `t`; its direction and sequence number are read from its header.
    pub fn wire(&self, t: f64, bytes: &[u8]) {
        let (direction, seq) = frame_header(bytes);
        let m = WireFrame {
            t,
            direction,
            seq,
            bytes: bytes.to_vec(),
        };
        self.lock().write(Topic::Wire, t, &m);
    }

    /// The master end's link statistics at `t`, from `stats` (called only once a second).
    pub fn master_stats(&self, t: f64, stats: impl FnOnce() -> MasterLinkStats) {
        let mut g = self.lock();
        if t < g.next_master_stats {
            return;
        }
        g.next_master_stats = t + STATS_PERIOD_S;
        let s = stats();
        let m = LinkStatsMsg {
            t,
            side: "master".into(),
            sent: s.sent,
            received: s.acks,
            dropped: s.dropped.total(),
            loss: Some(s.loss),
            rtt_p50_ms: s.rtt_p50.map(|r| r * 1e3),
            in_session: s.in_session,
        };
        g.write(Topic::LinkStats, t, &m);
    }

    /// A training prompt (`score` None) or an attempt's score with its operator `metrics`.
    pub fn training(
        &self,
        t: f64,
        lesson: &str,
        gesture: &str,
        score: Option<(f32, &AttemptMetrics)>,
        text: &str,
    ) {
        let m = TrainingMsg {
            t,
            kind: if score.is_some() { "score" } else { "prompt" }.into(),
            lesson: lesson.into(),
            gesture: gesture.into(),
            score: score.map(|s| s.0),
            text: text.into(),
            metrics: score.map(|s| *s.1),
        };
        self.lock().write(Topic::Training, t, &m);
    }

    /// What the slave side did in its control cycle at `t`: its state (when it changed), its
    /// task input (task space, when it changed), the hand and the object
    /// ([`Self::cell_cycle`]) and, once a second, the link's statistics.
    pub fn slave_cycle(&self, t: f64, side: &SlaveSide) {
        let link = side.link();
        let mut g = self.lock();
        g.slave_state(t, link.state().label(), link.hold());
        if !link.joint() {
            g.task_input(t, &TaskInput::from_slave(link.slave()));
        }
        g.cell_cycle(t, side.cell());
        if t >= g.next_slave_stats {
            g.next_slave_stats = t + STATS_PERIOD_S;
            let c = link.counters();
            let m = LinkStatsMsg {
                t,
                side: "slave".into(),
                sent: 0,
                received: c.accepted,
                dropped: c.dropped.total(),
                loss: None,
                rtt_p50_ms: None,
                in_session: link.in_session(),
            };
            g.write(Topic::LinkStats, t, &m);
        }
    }

    /// A control cycle at `t` of a slave driven with no link (`scenario --tasks`): the slave's
    /// state (when it changed), the task `input` it gave the workcell (when it changed), the
    /// hand and the object ([`Self::cell_cycle`]). There is no link: no wire, no link stats.
    pub fn direct_cycle(&self, t: f64, slave: &Slave, cell: &Workcell) {
        let mut g = self.lock();
        g.slave_state(t, slave.state().label(), false);
        g.task_input(t, &TaskInput::from_slave(slave));
        g.cell_cycle(t, cell);
    }

    /// What a workcell did in its control cycle at `t`, for any hand: the joint targets it
    /// commanded, the joint states the hand measured (none for a cycle the hand reported no
    /// fresh state in, see [`Workcell::measured_joints`]), the object where it is measured
    /// (the simulation; a real hand's object is not, and nothing is written for it) and the
    /// adapter's phase (when it changed).
    pub fn cell_cycle(&self, t: f64, cell: &Workcell) {
        self.lock().cell_cycle(t, cell);
    }

    /// Flushes when due (a loop that may stop writing calls this each iteration).
    pub fn tick(&self) {
        let mut g = self.lock();
        if let Some(w) = g.writer.as_mut()
            && let Err(e) = w.flush_if_due()
        {
            g.error = Some(e);
            g.close();
        }
    }

    /// Finishes the file (summary and index); returns the first error the recording met.
    /// Later writes through any clone are ignored.
    pub fn finish(&self) -> recording::Result<()> {
        let mut g = self.lock();
        g.close();
        match g.error.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// [`recording::JointStateMsg`] borrowing its fields (the names are the same every cycle).
#[derive(serde::Serialize)]
struct JointStateRef<'a> {
    t: f64,
    name: &'a [String],
    position: &'a [f32],
    velocity: &'a [f32],
    effort: &'a [f32],
}

/// A datagram's direction (header bit 0) and sequence number: a command's (joint frame's,
/// control request's) own, an ack's (control ack's) last accepted one, 0 for the handshake (see `tasklib::link::datagram`).
fn frame_header(bytes: &[u8]) -> (Direction, u64) {
    let Some(&h) = bytes.first() else {
        return (Direction::MasterToSlave, 0);
    };
    let up = h & 1 != 0;
    let direction = if up {
        Direction::SlaveToMaster
    } else {
        Direction::MasterToSlave
    };
    let at = if up { 2 } else { 1 };
    let seq = match (h >> 4, bytes.get(at..at + 4)) {
        (
            tasklib::link::datagram::MAGIC
            | tasklib::link::datagram::MAGIC_JOINT
            | tasklib::link::datagram::MAGIC_CONTROL,
            Some(&[a, b, c, d]),
        ) => u32::from_le_bytes([a, b, c, d]),
        _ => 0,
    };
    (direction, u64::from(seq))
}

#[cfg(test)]
#[path = "recorder/tests.rs"]
mod tests;
