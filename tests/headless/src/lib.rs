//! Shared helpers for the end-to-end tests in `tests/headless/tests/`.

use std::path::{Path, PathBuf};

use engine::{HandModel, ObjectId, ObjectSpec, Sim, SimConfig, Vec3};

pub mod spans;

/// The shared URDF hand corpus from `TASKMAN_HAND_CORPUS`, if set. A relative value is relative
/// to the workspace root (cargo runs integration tests in the crate's own directory).
pub fn corpus_dir() -> Option<PathBuf> {
    let p = PathBuf::from(std::env::var_os("TASKMAN_HAND_CORPUS")?);
    if p.is_absolute() {
        return Some(p);
    }
    Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(p))
}

/// The corpus hand at `rel` (a path inside the corpus), or `None` — saying why — when the
/// corpus is not set or lacks it.
pub fn corpus_hand(rel: &str) -> Option<String> {
    let Some(dir) = corpus_dir() else {
        println!("skipped: TASKMAN_HAND_CORPUS is not set");
        return None;
    };
    let p = dir.join(rel);
    if !p.exists() {
        println!("skipped: {} is missing", p.display());
        return None;
    }
    Some(p.to_string_lossy().into_owned())
}

/// The built-in DLR/HIT hand in zero gravity with the 5 cm, 0.1 kg box where `mode`'s grasp
/// closes on it ([`dlr_hit_hand::site::BoxGrasp::for_mode`]): the scene the adapter tests
/// grasp in.
pub fn builtin_box_scene(mode: tasklib::FingerMode) -> engine::Result<(HandModel, Sim, ObjectId)> {
    let model = engine::builtin::dlr_hit_hand()?;
    let config = SimConfig {
        gravity: Vec3::ZERO,
        ..SimConfig::default()
    };
    let mut sim = Sim::new(&model, &config)?;
    let grasp = dlr_hit_hand::site::BoxGrasp::for_mode(mode);
    let object = sim.add_object(&ObjectSpec::cube("box", grasp.size, 0.1, grasp.pose()));
    Ok((model, sim, object))
}

/// A master with its link end, as a master process holds them: the master builds each
/// command, the link wraps it, fresh acks go back to the master.
pub struct MasterEnd {
    master: tasklib::master::Master,
    link: tasklib::link::MasterLink,
}

impl MasterEnd {
    /// A master in standby behind a link configured by `config`.
    pub fn new(config: tasklib::link::MasterLinkConfig) -> Self {
        Self {
            master: tasklib::master::Master::new(),
            link: tasklib::link::MasterLink::new(config),
        }
    }

    /// The master state machine.
    pub fn master(&self) -> &tasklib::master::Master {
        &self.master
    }

    /// The master state machine, to apply gestures.
    pub fn master_mut(&mut self) -> &mut tasklib::master::Master {
        &mut self.master
    }

    /// This cycle's datagrams: the master's command with `dx`, sent at `now` (before a
    /// session, a hello instead).
    pub fn command(&mut self, dx: f32, now: f64) -> tasklib::link::Outgoing {
        let c = self.master.command(dx);
        self.link.command(c, now)
    }

    /// One received datagram at `now`: a fresh ack's state goes to the master, and so does a
    /// challenge's (which opens the session).
    pub fn receive(
        &mut self,
        bytes: &[u8],
        now: f64,
    ) -> Result<tasklib::link::MasterEvent, tasklib::link::DropReason> {
        let e = self.link.receive(bytes, now)?;
        match e {
            tasklib::link::MasterEvent::Ack(a) => {
                self.master.on_ack(a.state);
            }
            tasklib::link::MasterEvent::Session { state, .. } => {
                self.master.on_ack(state);
            }
            // This master asks for no switch of control.
            tasklib::link::MasterEvent::Control { .. } => {}
        }
        Ok(e)
    }

    /// The master's link end.
    pub fn link(&self) -> &tasklib::link::MasterLink {
        &self.link
    }

    /// The link's health with the master's sync.
    pub fn stats(&self) -> tasklib::link::MasterLinkStats {
        self.link.stats(&self.master)
    }

    /// The last command sent and its sequence number.
    pub fn last_command(&self) -> Option<(u32, tasklib::wire::TaskCommand)> {
        self.link.last_command()
    }

    /// Whether commands carry RESUME.
    pub fn resuming(&self) -> bool {
        self.link.resuming()
    }
}

/// The slave driven directly (no master, no link) in front of `hand`'s workcell, with
/// `object` placed for a `mode` grasp.
///
/// # Panics
///
/// When the workcell cannot be built (a test failure).
#[allow(clippy::expect_used)] // test helper: a panic is the failure report
pub fn direct(
    hand: &str,
    object: workcell::ObjectKind,
    mode: tasklib::FingerMode,
) -> taskman::scenario::DirectSlave {
    taskman::scenario::DirectSlave::new(
        workcell::Workcell::new(workcell::WorkcellConfig {
            hand: hand.into(),
            object,
            mode,
            ..workcell::WorkcellConfig::default()
        })
        .expect("a workcell for the test"),
    )
}
