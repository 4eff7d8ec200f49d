//! [`Trainer`]: the window's logic step, a composition of five parts — the guarded source
//! (the looping demo or a live input), the master side (HandyMan + master), the output (the
//! local slave side with its workcell, and optionally a remote slave), the lesson in progress,
//! and what the panels show (the cycle log). [`Trainer::step`] is the only thing that advances
//! anything; the window calls it from its logic step (never from drawing code), tests call it
//! with fixed `dt`.

use std::net::SocketAddr;
use std::time::Instant;

use handyman::GloveSample;
use handyman::recognizer::{CycleReport, HandymanConfig};
use handyman::training::ObjectOutcome;
use tasklib::state::MasterState;
use workcell::{ObjectKind, ObjectStatus, Workcell, WorkcellConfig};

use super::cycle_log::{CycleLog, CyclePoint, LinkStats};
use super::input::{InputLoss, LiveInput};
use super::output::Output;
use super::source::{GuardedSource, Next};
use super::training::Training;
use crate::error::{Error, Result};
use crate::master_side::{MasterSide, UdpSlave};

mod control;
mod recording;
mod view;

/// Settings of a [`Trainer`].
#[derive(Debug, Clone)]
pub struct TrainerConfig {
    /// Synthetic operator seed (the demo).
    pub seed: u64,
    /// Glove sample rate of the synthetic operator (Hz).
    pub rate_hz: f64,
    /// Physics time step (s); the 10 ms control period is a whole number of them.
    pub sim_dt: f32,
    /// Seconds of recognition cycles the panels' traces keep.
    pub log_s: f64,
    /// The object in front of the hand.
    pub object: ObjectKind,
    /// TOML overriding the generic adapter's analysis of a URDF hand (`--hand-toml`).
    pub hand_toml: Option<std::path::PathBuf>,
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
            log_s: 10.0,
            object: ObjectKind::Auto,
            hand_toml: None,
            max_sim_steps: 200,
        }
    }
}

/// What the panels show of the recognition cycles.
#[derive(Debug)]
struct Panels {
    log: CycleLog,
    link: LinkStats,
    last: Option<CycleReport>,
    cycles: u64,
    visited: Vec<MasterState>,
}

impl Panels {
    fn new(cfg: &TrainerConfig) -> Self {
        let capacity = (cfg.log_s.max(0.04) / HandymanConfig::default().cycle_s).ceil() as usize;
        Self {
            log: CycleLog::new(capacity),
            link: LinkStats::default(),
            last: None,
            cycles: 0,
            visited: vec![MasterState::Standby],
        }
    }
}

/// The trainer (see the module docs).
pub struct Trainer {
    cfg: TrainerConfig,
    time: f64,
    source: GuardedSource,
    master: MasterSide,
    output: Output,
    training: Option<Training>,
    panels: Panels,
    /// What the generic adapter's analysis found in the hand (fingers, thumb, tasks).
    findings: Option<generic_urdf::HandAnalysis>,
    /// The hand spec the local workcell runs.
    hand: String,
    sim_skipped: f64,
    /// Trainer time of the last command sent.
    last_sent: f64,
    /// The object the trainer put back after a lesson that needed the pistol-grip tool.
    before_tool: Option<ObjectKind>,
}

impl std::fmt::Debug for Trainer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Trainer")
            .field("time", &self.time)
            .field("state", &self.master_state())
            .field("cycles", &self.panels.cycles)
            .finish_non_exhaustive()
    }
}

impl Trainer {
    /// A trainer on the built-in DLR/HIT Hand II.
    pub fn new(cfg: TrainerConfig) -> Result<Self> {
        Self::with_hand(engine::builtin::DEFAULT_HAND, cfg)
    }

    /// A trainer on the hand `spec` names (`builtin:dlr_hit_hand` or a URDF path).
    pub fn with_hand(spec: &str, cfg: TrainerConfig) -> Result<Self> {
        let (cell, findings) = workcell_for(spec, &cfg)?;
        Ok(Self {
            source: GuardedSource::demo(cfg.seed, cfg.rate_hz, 0.0)?,
            master: MasterSide::new(HandymanConfig::default())?,
            output: Output::new(cell),
            training: None,
            panels: Panels::new(&cfg),
            findings,
            hand: spec.to_string(),
            sim_skipped: 0.0,
            last_sent: 0.0,
            before_tool: None,
            time: 0.0,
            cfg,
        })
    }

    /// Advances simulated time by `dt` seconds: feeds the source's samples up to the new time
    /// through the master side (the local workcell stepped up to each sample first), then runs
    /// the workcell up to now. `dt` must be finite and in `[0, 1]`.
    pub fn step(&mut self, dt: f64) -> Result<()> {
        if !(dt.is_finite() && (0.0..=1.0).contains(&dt)) {
            return Err(Error::Invalid(format!("step of {dt} s outside [0, 1]")));
        }
        self.time += dt;
        let budget = self.cycle_budget();
        let mut spent = 0;
        self.begin_attempt(dt)?;
        self.source.advance(dt)?;
        loop {
            match self.source.next(self.time) {
                Next::Sample(s, at) => {
                    let raw = self.source.last_raw().map(<[u8]>::to_vec);
                    spent += self.advance_hand(at, budget.saturating_sub(spent));
                    if let Err(e) = self.feed(&s, std::slice::from_ref(&raw), at) {
                        self.lose(&format!("bad sample: {e}"));
                    }
                }
                Next::Lost(why) => self.lose(&why),
                Next::Pending => break,
            }
        }
        if let Some(why) = self.source.check_idle(self.time) {
            self.lose(&why);
        }
        self.keep_link_alive(budget.saturating_sub(spent));
        self.advance_hand(self.time, budget.saturating_sub(spent));
        self.catch_up(self.time);
        let now = self.source_now();
        if let (Some(tr), Some(now)) = (&mut self.training, now) {
            tr.tick(now);
        }
        Ok(())
    }

    /// While no sample completes a recognition cycle (the input is lost or paused), the
    /// master repeats its command every cycle period, so the slave hears what the master
    /// holds — and an operator's release gets through without a glove.
    fn keep_link_alive(&mut self, budget: usize) {
        let period = HandymanConfig::default().cycle_s;
        let mut spent = 0;
        while self.time - self.last_sent >= period {
            let at = self.last_sent + period;
            spent += self.advance_hand(at, budget.saturating_sub(spent));
            let (to, mirror) = self.output.endpoints();
            self.master.resend(at, to, mirror);
            self.last_sent = at;
        }
    }

    /// Workcell control cycles one step may run.
    fn cycle_budget(&self) -> usize {
        let steps = self.output.local().cell().steps_per_cycle().max(1);
        (self.cfg.max_sim_steps / steps).max(1)
    }

    /// Runs the local workcell up to trainer time `t` (at most `budget` cycles).
    fn advance_hand(&mut self, t: f64, budget: usize) -> usize {
        self.output
            .local_mut()
            .advance_to(t - self.sim_skipped, budget)
    }

    /// Skips the simulated time a stalled step could not run.
    fn catch_up(&mut self, t: f64) {
        let cell_t = self.output.local().cell().time();
        let behind = t - self.sim_skipped - cell_t;
        if behind > workcell::CONTROL_PERIOD {
            let skip = behind - behind % workcell::CONTROL_PERIOD;
            self.sim_skipped += skip;
        }
    }

    /// The lesson in progress: its reference animation, and the next attempt when it is due
    /// (the synthetic operator, when it is the source and demonstrating, performs it).
    fn begin_attempt(&mut self, dt: f64) -> Result<()> {
        let now = self.source_now();
        let state = self.master.master().state();
        let Some(tr) = &mut self.training else {
            return Ok(());
        };
        tr.animate(dt);
        let prompt = match now {
            Some(now) => tr.begin_if_due(now, state)?,
            None => None,
        };
        if let (Some(r), Some(target)) = (self.output.recorder(), prompt) {
            let lesson = tr.run().lesson().id;
            r.training(self.time, lesson, &target.to_string(), None, "prompt");
        }
        if let Some(target) = prompt
            && tr.demonstrate
            && let Some(op) = self.source.operator_mut()
        {
            op.perform(target)?;
        }
        Ok(())
    }

    /// The source's clock now (`None` until its first sample says where it is).
    fn source_now(&self) -> Option<f64> {
        self.source.offset().map(|o| self.time - o)
    }

    fn lose(&mut self, _why: &str) {
        // The loss (and why) is kept by the source; the master holds, it releases nothing.
        self.master.input_lost();
    }

    /// One glove sample at trainer time `at` (with its raw reading, for the recording) through
    /// the master side.
    fn feed(&mut self, s: &GloveSample, raw: &[Option<Vec<u8>>], at: f64) -> Result<()> {
        let started = Instant::now();
        let remote = self.output.remote().is_some();
        let (to, mirror) = self.output.endpoints();
        let s = std::slice::from_ref(s);
        let cycles = self.master.push_batch_raw(s, raw, at, to, mirror)?.to_vec();
        if !cycles.is_empty() {
            self.last_sent = at;
        }
        let compute = started.elapsed().as_secs_f64();
        // With a remote slave the physical outcome is not measured here: the local hand only
        // mirrors it.
        let outcome = if remote {
            None
        } else {
            self.output.local().cell().object().map(outcome_of)
        };
        let counters = self.output.local().slave().link().counters();
        let (refused, dropped) = (counters.refused, counters.dropped.total());
        for c in cycles {
            let r = c.report;
            let p = &mut self.panels;
            if let Some(command) = c.command {
                p.link.record(r.output.t, command.encode(), c.bytes);
            }
            p.link.cycle_compute_s = compute;
            if !remote {
                p.link.slave_rejections = refused;
                p.link.decode_errors = dropped;
            }
            p.log.push(CyclePoint::from(&r));
            if !p.visited.contains(&r.state) {
                p.visited.push(r.state);
            }
            p.cycles += 1;
            p.last = Some(r);
            if let Some(tr) = &mut self.training {
                tr.observe(&r, outcome.as_ref());
            }
        }
        Ok(())
    }

    // ----- the hand -----

    /// Replaces the hand with `spec` (`builtin:dlr_hit_hand` or a URDF path): its adapter,
    /// the object at its grasp site, a fresh slave (the master resynchronises), and the
    /// analysis `taskman check-urdf` prints. On error the current hand stays. The
    /// `--hand-toml` overrides belong to the hand they were given for: another hand opens
    /// without them.
    pub fn open_hand(&mut self, spec: &str) -> Result<()> {
        let mut cfg = self.cfg.clone();
        if spec != self.hand {
            cfg.hand_toml = None;
        }
        let (mut cell, findings) = workcell_for(spec, &cfg)?;
        self.cfg = cfg;
        // Start the new simulation at the trainer's clock, so it is not run to catch up.
        cell.skip_to(self.time - self.sim_skipped);
        self.output.replace_local(cell);
        self.findings = findings;
        self.hand = spec.to_string();
        Ok(())
    }

    /// Puts another object in front of the hand (the simulation starts over, on the same
    /// clock).
    pub fn set_object(&mut self, kind: ObjectKind) -> Result<()> {
        self.output.local_mut().cell_mut().replace_object(kind)?;
        self.cfg.object = kind;
        Ok(())
    }

    /// Re-places the object at its grasp site now (the window's "Re-place object").
    pub fn replace_object(&mut self) -> Result<()> {
        Ok(self.output.local_mut().cell_mut().replace()?)
    }

    /// The hand spec the trainer runs.
    pub fn hand(&self) -> &str {
        &self.hand
    }

    /// The hand's analysis (fingers, thumb, supported and refused tasks), as `taskman
    /// check-urdf` reports it.
    pub fn hand_findings(&self) -> Option<&generic_urdf::HandAnalysis> {
        self.findings.as_ref()
    }

    /// One line on the slave's adapter for the window: its phase and contacts, or why it
    /// refused the task.
    pub fn adapter_status(&self) -> String {
        let cell = self.workcell();
        let name = cell.adapter().name();
        if let Some(e) = cell.error() {
            return format!("{name} adapter: {e}");
        }
        match cell.report() {
            Some(r) if r.assigned > 0 => format!(
                "{name} adapter: {}, {} of {} fingers touching",
                r.phase, r.in_contact, r.assigned
            ),
            Some(r) => format!("{name} adapter: {}", r.phase),
            None => format!("{name} adapter: starting"),
        }
    }

    /// One line on the object for the window: held, on its tray, dropped — as measured.
    pub fn object_line(&self) -> String {
        let Some(o) = self.object_status() else {
            return "no object".into();
        };
        let now = if o.held {
            "held by the hand"
        } else if o.on_support {
            "on its tray"
        } else if o.in_reach {
            "moving"
        } else {
            "out of reach"
        };
        format!(
            "{}: {now}{}; dropped {} ×, re-placed {} ×, re-grasped {} ×",
            self.workcell().object_kind(),
            if o.dropped { " (dropped)" } else { "" },
            o.drops,
            o.replaced,
            o.regrasps
        )
    }

    // ----- the output -----

    /// Sends every command also to the remote slave at `addr` (`taskman slave --listen …`,
    /// beside a real hand): the master's sync then follows that slave's acknowledgements and
    /// the local hand mirrors the same commands. The remote slave is asked to execute the
    /// window's control ([`Self::set_control`]). `None` switches back to the local hand only.
    pub fn set_remote(&mut self, addr: Option<SocketAddr>) -> Result<()> {
        self.output.set_remote(addr)?;
        if addr.is_some() {
            // The remote slave executes what the window does: asked over the link.
            self.master.request_control(self.master.control());
        }
        Ok(())
    }

    /// [`Self::set_remote`] for the slave behind `carrier` (a cell of the lab network, or
    /// UDP): the same link, keyed the same, the same control asked.
    pub fn set_remote_over(&mut self, carrier: Box<dyn crate::carrier::Carrier>) -> Result<()> {
        self.output.set_remote_over(carrier)?;
        self.master.request_control(self.master.control());
        Ok(())
    }

    /// The remote slave's link, mutably (its carrier: a take-over, the slave's liveliness).
    pub fn remote_mut(&mut self) -> Option<&mut UdpSlave> {
        self.output.remote_mut()
    }

    /// The pairing key for remote slaves connected from now on (`None`: `--insecure`);
    /// without it, the default key file (see `taskman pair`).
    pub fn set_link_key(&mut self, key: Option<tasklib::link::LinkKey>) {
        self.output.set_key(key);
    }

    /// The remote slave's link, when the output goes there too.
    pub fn remote(&self) -> Option<&UdpSlave> {
        self.output.remote()
    }

    /// The link's health as the master sees it (RTT, loss, the slave's hold).
    pub fn link_stats(&self) -> tasklib::link::MasterLinkStats {
        self.output.endpoint().stats(self.master.master())
    }

    // ----- the input -----

    /// Replaces the input: `Some` a live source, `None` the looping demo. The recognizer and
    /// the panels start over (a new source has its own clock); the master keeps its state and
    /// holds — a grasp stays held until the operator releases it.
    pub fn set_input(&mut self, input: Option<LiveInput>) -> Result<()> {
        self.source = match input {
            Some(i) => GuardedSource::live(i, self.time),
            None => GuardedSource::demo(self.cfg.seed, self.cfg.rate_hz, self.time)?,
        };
        self.master.input_lost();
        self.panels = Panels::new(&self.cfg);
        if let Some(t) = &mut self.training {
            t.restart_attempt();
        }
        Ok(())
    }

    /// The live input, if one replaces the demo.
    pub fn input(&self) -> Option<&LiveInput> {
        self.source.live_input()
    }

    /// The live input, mutably (gesture picker, replay controls).
    pub fn input_mut(&mut self) -> Option<&mut LiveInput> {
        self.source.live_input_mut()
    }

    /// Why the input was last declared lost (the master then holds), if it was.
    pub fn input_loss(&self) -> Option<&InputLoss> {
        self.source.loss()
    }

    /// Whether the input is lost right now (no good sample since the loss).
    pub fn input_lost_now(&self) -> bool {
        self.source.is_lost()
    }

    /// Operator-commanded standby/release (the Esc key): the master goes to standby at once,
    /// releasing any object (also one the slave holds from another session), and tells the
    /// slave now. Returns whether something was released.
    pub fn standby(&mut self) -> bool {
        let released = self.master.standby();
        let (to, mirror) = self.output.endpoints();
        self.master.resend(self.time, to, mirror);
        self.last_sent = self.time;
        released
    }

    // ----- training -----

    /// Starts training `lesson` (replacing any lesson in progress).
    pub fn start_training(
        &mut self,
        lesson: handyman::training::Lesson,
        demonstrate: bool,
    ) -> Result<()> {
        self.tool_for(&lesson)?;
        let cfg = handyman::training::AttemptConfig::default();
        self.training = Some(Training::new(lesson, cfg, demonstrate)?);
        Ok(())
    }

    /// A lesson that pulls the pistol's trigger gets the pistol-grip tool in front of the
    /// hand (where the hand's adapter has a place for it), and the next lesson without the
    /// trigger gets back the object it replaced.
    fn tool_for(&mut self, lesson: &handyman::training::Lesson) -> Result<()> {
        let triggers = lesson
            .prompts
            .iter()
            .any(|p| matches!(p.target, tasklib::Gesture::Trigger(_)));
        let placed = self.workcell().adapter().tool_site().is_some();
        if triggers && placed && self.cfg.object != ObjectKind::Pistol {
            self.before_tool = Some(self.cfg.object);
            self.set_object(ObjectKind::Pistol)?;
        } else if !triggers && let Some(kind) = self.before_tool.take() {
            self.set_object(kind)?;
        }
        Ok(())
    }

    /// Stops training.
    pub fn stop_training(&mut self) {
        self.training = None;
    }

    /// The lesson in progress.
    pub fn training(&self) -> Option<&Training> {
        self.training.as_ref()
    }

    /// The lesson in progress, mutably.
    pub fn training_mut(&mut self) -> Option<&mut Training> {
        self.training.as_mut()
    }
}

/// The training outcome of one cycle from the tracker's status.
fn outcome_of(o: &ObjectStatus) -> ObjectOutcome {
    ObjectOutcome {
        held: o.held,
        displacement: o.displacement,
        dropped: o.dropped,
        grip_force_n: Some(o.grip_force_n),
    }
}

/// The simulated workcell for hand `spec` with `cfg`'s object and physics step, and the hand's
/// analysis.
fn workcell_for(
    spec: &str,
    cfg: &TrainerConfig,
) -> Result<(Workcell, Option<generic_urdf::HandAnalysis>)> {
    let model = engine::builtin::load_hand(spec, &Default::default())?;
    let findings = generic_urdf::analyse_with_toml(&model, cfg.hand_toml.as_deref()).ok();
    let cell = Workcell::with_model(
        model,
        WorkcellConfig {
            hand: spec.to_string(),
            hand_toml: cfg.hand_toml.clone(),
            object: cfg.object,
            physics_dt: cfg.sim_dt,
            ..WorkcellConfig::default()
        },
    )?;
    Ok((cell, findings))
}
