//! The trainer's slave side: the hand's adapter executes the slave's task on the simulated
//! hand (behind the effector limits) at the control rate, with the object placed where the
//! adapter's grasp closes.

use engine::{HandModel, ObjectId, Pose, Sim, SimConfig, Vec3};
use tasklib::FingerMode;
use tasklib::adapter::{Adapter, CycleReport, Phase, TaskInput};
use tasklib::effector::{EffectorLimits, LimitedEffector};

use super::ObjectKind;
use crate::error::Result;
use crate::scenario::rig::{ObjectSite, adapter_for};

/// Control period of the adapter (s): 100 Hz, as on the slave process.
pub const CONTROL_PERIOD: f64 = 0.01;

/// Adapter + simulated hand + object.
pub struct SlaveHand {
    adapter: Box<dyn Adapter>,
    hand: LimitedEffector<Sim>,
    object: Option<ObjectId>,
    site: Option<ObjectSite>,
    gravity_on: bool,
    /// Simulated time not yet covered by an adapter cycle (s).
    pending: f64,
    last: Option<CycleReport>,
    error: Option<String>,
    /// Trainer time at which this simulation started (s).
    offset: f64,
}

impl std::fmt::Debug for SlaveHand {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SlaveHand")
            .field("adapter", &self.adapter.name())
            .field("last", &self.last)
            .finish_non_exhaustive()
    }
}

/// Whether `model` is the built-in DLR/HIT Hand II (its adapter needs its joints).
fn is_builtin(model: &HandModel) -> bool {
    let names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
    dlr_hit_hand::config::FINGERS.iter().all(|f| {
        dlr_hit_hand::config::JOINTS
            .iter()
            .all(|j| names.contains(&format!("{f}_{j}").as_str()))
    }) && model.name == "dlr_hit_hand"
}

impl SlaveHand {
    /// The hand of `model` with an object of `kind` where its 3-finger grasp closes (a hand
    /// without one gets no object), in zero gravity until the first hold.
    pub fn new(model: &HandModel, kind: ObjectKind) -> Result<Self> {
        let (adapter, site) = adapter_for(model, is_builtin(model), None, FingerMode::Three)?;
        let mut sim = Sim::new(
            model,
            &SimConfig {
                gravity: Vec3::ZERO,
                ..SimConfig::default()
            },
        )?;
        let object = match site {
            Some(s) => super::object_spec(kind, s.pose, s.width).map(|spec| sim.add_object(&spec)),
            None => None,
        };
        Ok(Self {
            adapter,
            hand: LimitedEffector::new(sim, EffectorLimits::default()),
            object,
            site,
            gravity_on: false,
            pending: 0.0,
            last: None,
            error: None,
            offset: 0.0,
        })
    }

    /// Runs `steps` physics steps of `dt`, with an adapter cycle of the slave's `input` every
    /// [`CONTROL_PERIOD`]. An adapter error (an unsupported task) is kept for the window; the
    /// hand then holds its last commands.
    pub fn advance(&mut self, input: &TaskInput, steps: usize, dt: f32) {
        for _ in 0..steps {
            if self.pending <= 0.0 {
                self.control(input);
            }
            self.hand.inner_mut().step(dt);
            self.pending += f64::from(dt);
            if self.pending >= CONTROL_PERIOD - 0.5 * f64::from(dt) {
                self.pending = 0.0;
            }
        }
    }

    fn control(&mut self, input: &TaskInput) {
        match self.adapter.cycle(input, &mut self.hand) {
            Ok(r) => {
                if r.phase == Phase::Hold && !self.gravity_on {
                    self.hand
                        .inner_mut()
                        .set_gravity(Vec3::new(0.0, 0.0, -9.81));
                    self.gravity_on = true;
                }
                self.last = Some(r);
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Counts `t` seconds as already simulated (a hand opened mid-session starts at the
    /// trainer's clock instead of catching up).
    pub fn skip_to(&mut self, t: f64) {
        self.offset = t - self.hand.inner().time();
    }

    /// Simulated time, on the trainer's clock (s).
    pub fn time(&self) -> f64 {
        self.hand.inner().time() + self.offset
    }

    /// The simulation and its object, without the adapter (for still renders).
    pub fn into_sim(self) -> (Sim, Option<ObjectId>) {
        (self.hand.into_inner(), self.object)
    }

    /// The simulated hand.
    pub fn sim(&self) -> &Sim {
        self.hand.inner()
    }

    /// The object, if any.
    pub const fn object(&self) -> Option<ObjectId> {
        self.object
    }

    /// The adapter's name.
    pub fn adapter_name(&self) -> &str {
        self.adapter.name()
    }

    /// The last adapter cycle's report.
    pub const fn report(&self) -> Option<CycleReport> {
        self.last
    }

    /// Why the last adapter cycle failed, if it did.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// The latched task frame, else where the object was placed.
    pub fn task_frame(&self) -> Option<Pose> {
        if let Some(f) = self.adapter.task_frame_pose() {
            return Some(Pose::from_parts(
                Vec3::from_array(f.origin),
                engine::Rotation::from_array(f.rotation),
            ));
        }
        self.object.and(self.site).map(|s| s.pose)
    }
}
