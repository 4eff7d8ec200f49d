//! The trainer's logic, with no drawing: a seeded synthetic operator streams its session in
//! simulated time into HandyMan + the master TaskMan; each cycle's 3-byte frame goes through the
//! wire codec to a slave TaskMan, whose acknowledgement returns to the master; an engine
//! simulation of the built-in DLR/HIT Hand II with a 5 cm box advances in step.
//!
//! Until the adapters land, slave tasks are not executed: the hand holds its default pose under
//! the engine's joint impedance control ([`Trainer::ADAPTER_NOTE`]).
//!
//! [`Trainer::step`] is the only thing that advances anything; the window calls it from its
//! logic step (never from drawing code), tests call it with fixed `dt`.

pub mod hand;
mod history;
pub mod input;
mod live;
pub mod store;
pub mod training;

use std::time::Instant;

use engine::debug_draw::DebugDraw;
use engine::{HandModel, ObjectId, ObjectSpec, Pose, Sim};
use handyman::GloveSample;
use handyman::operator::SyntheticOperator;
use handyman::recognizer::{CycleReport, HandymanConfig, Pipeline};
use tasklib::master::SyncStatus;
use tasklib::slave::Slave;
use tasklib::state::{MasterState, SlaveState};
use tasklib::wire::TaskCommand;

pub use history::{CyclePoint, History, LinkStats};
pub use input::{InputGuard, InputLoss, LiveInput};
pub use training::{ReferenceHand, Training};

use crate::error::{Error, Result};
pub use hand::SlaveHand;

/// The object placed in front of the hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObjectKind {
    /// No object.
    None,
    /// A 5 cm box.
    Box,
    /// A 5 cm sphere.
    Sphere,
    /// A cylinder of 5 cm diameter, 8 cm long.
    Cylinder,
}

impl std::str::FromStr for ObjectKind {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "none" => Ok(Self::None),
            "box" => Ok(Self::Box),
            "sphere" => Ok(Self::Sphere),
            "cylinder" => Ok(Self::Cylinder),
            other => Err(Error::Invalid(format!(
                "unknown object {other:?} (expected box, sphere, cylinder or none)"
            ))),
        }
    }
}

/// Box centre in the palm frame (m) for the built-in hand: where its thumb, index and middle
/// close on it ([`engine::builtin::DLR_BOX_GRASP`]; other hands place it at their grasp site).
pub const OBJECT_POSITION: [f32; 3] = engine::builtin::DLR_BOX_GRASP.centre;

/// Settings of a [`Trainer`].
#[derive(Debug, Clone)]
pub struct TrainerConfig {
    /// Synthetic operator seed.
    pub seed: u64,
    /// Glove sample rate (Hz).
    pub rate_hz: f64,
    /// Physics time step (s).
    pub sim_dt: f32,
    /// Seconds of recognition history kept for the traces.
    pub history_s: f64,
    /// The object in front of the hand.
    pub object: ObjectKind,
    /// Most physics steps one [`Trainer::step`] runs; simulated time beyond is skipped (so a
    /// stalled window cannot make the simulation spiral behind).
    pub max_sim_steps: usize,
}

impl Default for TrainerConfig {
    fn default() -> Self {
        Self {
            seed: 1,
            rate_hz: 100.0,
            sim_dt: 0.001,
            history_s: 10.0,
            object: ObjectKind::Box,
            max_sim_steps: 200,
        }
    }
}

/// The object's engine spec for `kind` at `pose`, `width` across between thumb and fingers
/// (0.1 kg), or `None`.
pub fn object_spec(kind: ObjectKind, pose: Pose, width: f32) -> Option<ObjectSpec> {
    let mut spec = ObjectSpec::cube("box", width, 0.1, pose);
    spec.shape = match kind {
        ObjectKind::None => return None,
        ObjectKind::Box => spec.shape,
        ObjectKind::Sphere => engine::ObjectShape::Sphere {
            radius: width / 2.0,
        },
        ObjectKind::Cylinder => engine::ObjectShape::Cylinder {
            radius: width / 2.0,
            length: width,
        },
    };
    spec.name = match kind {
        ObjectKind::Sphere => "sphere",
        ObjectKind::Cylinder => "cylinder",
        _ => "box",
    }
    .into();
    Some(spec)
}

/// A simulation of `model` with the object of `kind` where the hand's adapter grasps it, in
/// zero gravity (nothing holds the object until the adapter grasps it).
pub fn build_sim(model: &HandModel, kind: ObjectKind) -> Result<(Sim, Option<ObjectId>)> {
    Ok(SlaveHand::new(model, kind)?.into_sim())
}

/// The trainer: operator → HandyMan → master → wire → slave, plus the simulated hand.
pub struct Trainer {
    cfg: TrainerConfig,
    operator: SyntheticOperator,
    samples: Vec<GloveSample>,
    labels: Vec<String>,
    next: usize,
    /// Simulated time at which the current session started.
    session_start: f64,
    sessions: u32,
    pipeline: Pipeline,
    slave: Slave,
    hand: SlaveHand,
    /// What the generic adapter's analysis found in the hand (fingers, thumb, tasks).
    findings: Option<generic_urdf::HandAnalysis>,
    time: f64,
    sim_skipped: f64,
    reports: Vec<CycleReport>,
    last: Option<CycleReport>,
    sync: SyncStatus,
    history: History,
    link: LinkStats,
    truth: String,
    cycles: u64,
    visited: Vec<MasterState>,
    /// A live input replacing the looping demo session (`None`: the demo session).
    input: Option<LiveInput>,
    guard: InputGuard,
    loss: Option<InputLoss>,
    training: Option<Training>,
    /// Trainer time minus the live input's sample time, from its first sample.
    src_offset: Option<f64>,
    /// A remote slave the commands also cross to over UDP (the local hand then mirrors them
    /// and the master's sync follows the remote one).
    remote: Option<crate::remote::RemoteSlave>,
    /// Wall-clock origin of the link's times.
    link_epoch: Instant,
}

impl std::fmt::Debug for Trainer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Trainer")
            .field("time", &self.time)
            .field("state", &self.master_state())
            .field("cycles", &self.cycles)
            .finish_non_exhaustive()
    }
}

impl Trainer {
    /// Sends every command also to the remote slave at `addr` (`taskman slave --listen …`,
    /// beside a real hand), with the link key if given: the master's sync then follows that
    /// slave's acknowledgements and the local hand mirrors the same commands. `None`
    /// switches back to the local hand only.
    pub fn set_remote(&mut self, addr: Option<std::net::SocketAddr>) -> Result<()> {
        self.remote = match addr {
            Some(a) => Some(crate::remote::RemoteSlave::connect(a, None)?),
            None => None,
        };
        Ok(())
    }

    /// The remote slave's link, when the output goes there too.
    pub fn remote(&self) -> Option<&crate::remote::RemoteSlave> {
        self.remote.as_ref()
    }

    /// Replaces the hand with `spec` (`builtin:dlr_hit_hand` or a URDF path): its adapter (the
    /// DLR/HIT one or the generic one), a fresh object at its grasp site, the slave back in
    /// standby (the master resynchronises), and the analysis `taskman check-urdf` prints. On
    /// error the current hand stays.
    pub fn open_hand(&mut self, spec: &str) -> Result<()> {
        let model = engine::builtin::load_hand(spec, &Default::default())?;
        let findings = generic_urdf::analyse_with_toml(&model, None)
            .map_err(|e| Error::Invalid(format!("{spec}: {e}")))?;
        let mut hand = SlaveHand::new(&model, self.cfg.object)?;
        // Start the new simulation at the trainer's clock, so it is not run to catch up.
        hand.skip_to(self.time - self.sim_skipped);
        self.hand = hand;
        self.findings = Some(findings);
        self.slave = Slave::new();
        Ok(())
    }

    /// The hand's analysis (fingers, thumb, supported and refused tasks), as `taskman
    /// check-urdf` reports it.
    pub fn hand_findings(&self) -> Option<&generic_urdf::HandAnalysis> {
        self.findings.as_ref()
    }

    /// One line on the slave's adapter for the window: its phase and contacts, or why it
    /// refused the task.
    pub fn adapter_status(&self) -> String {
        let name = self.hand.adapter_name();
        if let Some(e) = self.hand.error() {
            return format!("{name} adapter: {e}");
        }
        match self.hand.report() {
            Some(r) if r.assigned > 0 => format!(
                "{name} adapter: {:?}, {}/{} fingers touching",
                r.phase, r.in_contact, r.assigned
            ),
            Some(r) => format!("{name} adapter: {:?}", r.phase),
            None => format!("{name} adapter: starting"),
        }
    }

    /// A trainer on the built-in DLR/HIT Hand II.
    pub fn new(cfg: TrainerConfig) -> Result<Self> {
        let model = engine::builtin::dlr_hit_hand()?;
        Self::with_model(&model, cfg)
    }

    /// A trainer on `model`.
    pub fn with_model(model: &HandModel, cfg: TrainerConfig) -> Result<Self> {
        if !(cfg.sim_dt.is_finite() && cfg.sim_dt > 0.0 && cfg.sim_dt <= 0.01) {
            return Err(Error::Invalid(format!(
                "physics step {} s outside (0, 0.01]",
                cfg.sim_dt
            )));
        }
        let hcfg = HandymanConfig::default();
        let capacity = (cfg.history_s.max(0.04) / hcfg.cycle_s).ceil() as usize;
        let pipeline = Pipeline::new(hcfg, MasterState::Standby)?;
        let hand = SlaveHand::new(model, cfg.object)?;
        let mut operator = SyntheticOperator::new(cfg.seed);
        let (samples, labels) = render_session(&mut operator, cfg.rate_hz, 0.0)?;
        Ok(Self {
            cfg,
            operator,
            samples,
            labels,
            next: 0,
            session_start: 0.0,
            sessions: 1,
            pipeline,
            slave: Slave::new(),
            hand,
            findings: generic_urdf::analyse_with_toml(model, None).ok(),
            time: 0.0,
            sim_skipped: 0.0,
            reports: Vec::new(),
            last: None,
            sync: SyncStatus::InSync,
            history: History::new(capacity),
            link: LinkStats::default(),
            truth: String::new(),
            cycles: 0,
            visited: vec![MasterState::Standby],
            input: None,
            guard: InputGuard::default(),
            loss: None,
            training: None,
            src_offset: None,
            remote: None,
            link_epoch: Instant::now(),
        })
    }

    /// Advances simulated time by `dt` seconds: feeds the glove samples up to the new time,
    /// runs every completed recognition cycle through master, wire and slave, and steps the
    /// physics. `dt` must be finite and in `[0, 1]`.
    pub fn step(&mut self, dt: f64) -> Result<()> {
        if !(dt.is_finite() && (0.0..=1.0).contains(&dt)) {
            return Err(Error::Invalid(format!("step of {dt} s outside [0, 1]")));
        }
        self.time += dt;
        let now = self.source_now();
        if let Some(tr) = &mut self.training {
            tr.animate(dt);
            if let Some(now) = now
                && let Some(target) = tr.begin_if_due(now, self.pipeline.master().state())?
                && tr.demonstrate
                && let Some(LiveInput::Synthetic(op)) = &mut self.input
            {
                op.perform(target)?;
            }
        }
        if self.input.is_some() {
            self.step_live(dt)?;
            self.step_sim();
            self.tick_training();
            return Ok(());
        }
        loop {
            if self.next >= self.samples.len() {
                self.start_next_session()?;
            }
            let Some(s) = self.samples.get(self.next).copied() else {
                break;
            };
            if s.t > self.time {
                break;
            }
            self.next += 1;
            if let Some(l) = self.labels.get(self.next - 1) {
                self.truth.clone_from(l);
            }
            self.feed(&s)?;
        }
        self.step_sim();
        self.tick_training();
        Ok(())
    }

    /// The input's clock now (live sources keep their own time base; `None` until the first
    /// sample of a live source says where it is).
    fn source_now(&self) -> Option<f64> {
        match self.input {
            None => Some(self.time),
            Some(_) => self.src_offset.map(|o| self.time - o),
        }
    }

    fn tick_training(&mut self) {
        let now = self.source_now();
        if let (Some(tr), Some(now)) = (&mut self.training, now) {
            tr.tick(now);
        }
    }

    fn feed(&mut self, s: &GloveSample) -> Result<()> {
        let started = Instant::now();
        self.reports.clear();
        self.pipeline.push(s, &mut self.reports)?;
        for r in std::mem::take(&mut self.reports) {
            let dx = r.output.active_dx();
            let cmd = if let Some(remote) = &mut self.remote {
                // The command crosses the link; the local slave mirrors the same one.
                let mirror = self.pipeline.master().clone().command(dx);
                let now = self.link_epoch.elapsed().as_secs_f64();
                remote.send(self.pipeline.master_mut(), dx, now);
                mirror
            } else {
                self.pipeline.master_mut().command(dx)
            };
            let frame = cmd.encode();
            match TaskCommand::decode(&frame) {
                Ok(decoded) => {
                    if self.slave.receive(decoded).is_err() {
                        self.link.slave_rejections += 1;
                    }
                }
                Err(_) => self.link.decode_errors += 1,
            }
            if let Some(remote) = &mut self.remote {
                let now = self.link_epoch.elapsed().as_secs_f64();
                remote.poll(self.pipeline.master_mut(), now);
                self.sync = remote.stats().sync;
            } else {
                self.sync = self.pipeline.master_mut().on_ack(self.slave.ack());
            }
            self.link.record(r.output.t, frame);
            self.link.cycle_compute_s = started.elapsed().as_secs_f64();
            self.history.push(CyclePoint::from(&r));
            if let Some(tr) = &mut self.training {
                tr.observe(&r);
            }
            if !self.visited.contains(&r.state) {
                self.visited.push(r.state);
            }
            self.cycles += 1;
            self.last = Some(r);
        }
        Ok(())
    }

    fn start_next_session(&mut self) -> Result<()> {
        let end = self.samples.last().map_or(self.time, |s| s.t);
        let start = end + 1.0 / self.cfg.rate_hz;
        let (samples, labels) = render_session(&mut self.operator, self.cfg.rate_hz, start)?;
        self.samples = samples;
        self.labels = labels;
        self.next = 0;
        self.session_start = start;
        self.sessions += 1;
        Ok(())
    }

    fn step_sim(&mut self) {
        let dt = f64::from(self.cfg.sim_dt);
        let behind = self.time - self.sim_skipped - self.hand.time();
        let needed = (behind / dt).floor().max(0.0) as usize;
        let n = needed.min(self.cfg.max_sim_steps);
        if needed > n {
            self.sim_skipped += (needed - n) as f64 * dt;
        }
        let input = tasklib::adapter::TaskInput::from_slave(&self.slave);
        self.hand.advance(&input, n, self.cfg.sim_dt);
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Simulated physics time (s); behind [`Self::time`] by at most one physics step plus
    /// whatever was skipped (see [`TrainerConfig::max_sim_steps`]).
    pub fn sim_time(&self) -> f64 {
        self.hand.time()
    }

    /// Simulated time skipped because a step asked for more than `max_sim_steps` (s).
    pub fn sim_skipped(&self) -> f64 {
        self.sim_skipped
    }

    /// The settings.
    pub fn config(&self) -> &TrainerConfig {
        &self.cfg
    }

    /// The last recognition cycle.
    pub fn last_cycle(&self) -> Option<&CycleReport> {
        self.last.as_ref()
    }

    /// Recognition cycles run so far.
    pub fn cycles(&self) -> u64 {
        self.cycles
    }

    /// Recent recognition cycles (rates, scores, threshold, Δx).
    pub fn history(&self) -> &History {
        &self.history
    }

    /// The recognizer's settings (threshold, zero band).
    pub fn handyman_config(&self) -> &HandymanConfig {
        self.pipeline.recognizer().config()
    }

    /// The master's state.
    pub fn master_state(&self) -> MasterState {
        self.pipeline.master().state()
    }

    /// The slave's state.
    pub fn slave_state(&self) -> SlaveState {
        self.slave.state()
    }

    /// Whether the slave's last acknowledgement matched the master.
    pub fn sync(&self) -> SyncStatus {
        self.sync
    }

    /// Link statistics.
    pub fn link(&self) -> &LinkStats {
        &self.link
    }

    /// What the synthetic operator is doing now (the trace's ground-truth label; empty between
    /// gestures).
    pub fn operator_truth(&self) -> &str {
        &self.truth
    }

    /// Which session of the operator is playing (1-based; sessions repeat with fresh noise).
    pub fn session(&self) -> u32 {
        self.sessions
    }

    /// Seconds into the current session.
    pub fn session_time(&self) -> f64 {
        (self.time - self.session_start).max(0.0)
    }

    /// Length of the current session (s).
    pub fn session_length(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t) - self.session_start
    }

    /// Every master state reached so far, in order of first visit.
    pub fn visited_states(&self) -> &[MasterState] {
        &self.visited
    }

    /// The simulation.
    pub fn sim(&self) -> &Sim {
        self.hand.sim()
    }

    /// The object, if any.
    pub fn object(&self) -> Option<ObjectId> {
        self.hand.object()
    }

    /// The task frame in the world: the adapter's, once a grasp latched it, else where the
    /// object was placed.
    pub fn task_frame(&self) -> Option<Pose> {
        self.hand.task_frame()
    }

    /// Draws the hand and the object (through the engine's drawing interface).
    pub fn draw(&self, d: &mut dyn DebugDraw) {
        self.hand.sim().debug_draw(d);
    }
}

/// One session of `op` at `rate_hz`, its sample times shifted by `start`.
fn render_session(
    op: &mut SyntheticOperator,
    rate_hz: f64,
    start: f64,
) -> Result<(Vec<GloveSample>, Vec<String>)> {
    let script = op.session_script();
    let trace = op.render(&script, rate_hz)?;
    let mut samples = trace.samples;
    for s in &mut samples {
        s.t += start;
    }
    let labels = trace.labels.unwrap_or_default();
    Ok((samples, labels))
}

#[cfg(test)]
mod tests;
