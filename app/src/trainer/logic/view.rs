//! What the panels read from the [`Trainer`]: times, the recognizer's last cycle and log, the
//! master's and slave's states, sync, the demo session, the workcell and its object.

use engine::debug_draw::DebugDraw;
use engine::{ObjectId, Pose, Sim};
use handyman::recognizer::{CycleReport, HandymanConfig};
use tasklib::adapter::Phase;
use tasklib::master::SyncStatus;
use tasklib::state::{MasterState, SlaveState};
use workcell::{ObjectStatus, Workcell};

use super::{Trainer, TrainerConfig};
use crate::trainer::cycle_log::{CycleLog, LinkStats};

impl Trainer {
    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Simulated physics time (s); behind [`Self::time`] by at most one control period plus
    /// whatever was skipped (see [`TrainerConfig::max_sim_steps`]).
    pub fn sim_time(&self) -> f64 {
        self.workcell().time()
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
        self.panels.last.as_ref()
    }

    /// Recognition cycles run so far.
    pub fn cycles(&self) -> u64 {
        self.panels.cycles
    }

    /// Recent recognition cycles (rates, scores, threshold, Δx) for the traces.
    pub fn cycle_log(&self) -> &CycleLog {
        &self.panels.log
    }

    /// The recognizer's settings (threshold, zero band).
    pub fn handyman_config(&self) -> &HandymanConfig {
        self.master.pipeline().recognizer().config()
    }

    /// The master's state.
    pub fn master_state(&self) -> MasterState {
        self.master.master().state()
    }

    /// The local slave's state.
    pub fn slave_state(&self) -> SlaveState {
        self.output.local().slave().state()
    }

    /// What the master knows of the slave it follows: in sync, out of sync, no slave, lost.
    pub fn sync(&self) -> SyncStatus {
        self.master.sync()
    }

    /// A grasp the slave holds from another session, kept until the operator releases it.
    pub fn inherited_grasp(&self) -> Option<SlaveState> {
        self.master.master().inherited_grasp()
    }

    /// Link statistics as the master sends.
    pub fn link(&self) -> &LinkStats {
        &self.panels.link
    }

    /// What the synthetic operator is doing now (its ground-truth label; empty between
    /// gestures or for another source).
    pub fn operator_truth(&self) -> &str {
        self.source.truth()
    }

    /// Which demo session is playing (1-based; sessions repeat with fresh noise); 0 with a
    /// live input.
    pub fn session(&self) -> u32 {
        self.source.demo_session().map_or(0, |s| s.0)
    }

    /// Seconds into the demo session.
    pub fn session_time(&self) -> f64 {
        self.source.demo_session().map_or(0.0, |s| s.1)
    }

    /// Length of the demo session (s).
    pub fn session_length(&self) -> f64 {
        self.source.demo_session().map_or(0.0, |s| s.2)
    }

    /// Every master state reached so far, in order of first visit.
    pub fn visited_states(&self) -> &[MasterState] {
        &self.panels.visited
    }

    /// The local workcell (hand, adapter, object, tracker).
    pub fn workcell(&self) -> &Workcell {
        self.output.local().cell()
    }

    /// The simulation (the trainer's workcell is always simulated).
    pub fn sim(&self) -> Option<&Sim> {
        self.workcell().sim()
    }

    /// The object, if any.
    pub fn object(&self) -> Option<ObjectId> {
        self.workcell().object_id()
    }

    /// The object's measured state, if there is one.
    pub fn object_status(&self) -> Option<&ObjectStatus> {
        self.workcell().object()
    }

    /// The task frame in the world: the adapter's, once a grasp latched it, else where the
    /// object belongs.
    pub fn task_frame(&self) -> Option<Pose> {
        self.workcell()
            .task_frame()
            .map(|f| f.pose())
            .or_else(|| self.workcell().site())
    }

    /// Whether the adapter holds the object (its hold or a manipulation).
    pub fn holding(&self) -> bool {
        self.workcell()
            .report()
            .is_some_and(|r| matches!(r.phase, Phase::Hold | Phase::Manipulate))
    }

    /// Draws the hand, the object and the tray (through the engine's drawing interface).
    pub fn draw(&self, d: &mut dyn DebugDraw) {
        if let Some(sim) = self.sim() {
            sim.debug_draw(d);
        }
    }
}
