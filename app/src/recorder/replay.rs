//! Reading a session recording back: the glove channel as a [`Trace`] (what
//! `recognize --input R.mcap`, `scenario --glove R.mcap` and the trainer's replay feed to
//! HandyMan), and what the slave side recorded beside it (the object, the master's cycles).

use std::path::Path;

use anyhow::bail;
use handyman::GloveSample;
use handyman::glove::sample::SENSORS;
use handyman::glove::{MAX_TRACE_SAMPLES, MIN_SAMPLE_STEP_S, Trace};
use recording::{
    CycleMsg, FrameTransform, GloveMsg, JointStateMsg, ObjectMsg, Reader, SceneUpdate, Topic,
};

use crate::render::ghost::GhostPose;

/// Whether `path` names an MCAP recording (by its extension, case-insensitive).
pub fn is_recording(path: &Path) -> bool {
    path.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
}

/// A recording read back for replay.
#[derive(Debug, Clone, Default)]
pub struct Replay {
    /// The glove samples, as HandyMan received them.
    pub trace: Trace,
    /// Each sample's log time (ns): the recording's one clock, which the cycles and the
    /// object share.
    pub glove_log: Vec<u64>,
    /// The master side's recognition cycles with their log times (empty when only a slave
    /// was recorded).
    pub cycles: Vec<(u64, CycleMsg)>,
    /// The object as the slave side measured it, with its log times.
    pub objects: Vec<(u64, ObjectMsg)>,
    /// The hand's measured joint states, with their log times (the ghost's pose).
    pub joints: Vec<(u64, JointStateMsg)>,
    /// The object's recorded pose (`/tf`), with its log times.
    pub object_poses: Vec<(u64, FrameTransform)>,
    /// Whether the recorded object is a sphere (its scene shape), else a box.
    pub object_sphere: bool,
    /// What is wrong with a file cut short or damaged (the rest was read).
    pub damage: Option<String>,
}

impl Replay {
    /// Reads `path`; it needs a glove channel whose samples have 22 sensors and strictly
    /// increasing times (what a recorder writes).
    pub fn open(path: &Path) -> anyhow::Result<Self> {
        let reader = Reader::open(path)?;
        let damage = reader.damage().map(ToString::to_string);
        let glove: Vec<(u64, GloveMsg)> = reader.decode(Topic::Glove)?;
        if glove.is_empty() {
            bail!(
                "{}: the recording has no glove samples (/glove): it was recorded where no \
                 glove was (a slave's recording holds the link and the hand only, a `scenario \
                 --tasks` recording the task list's inputs and the hand){}",
                path.display(),
                damage.map_or_else(String::new, |d| format!("; also, {d}"))
            );
        }
        if glove.len() > MAX_TRACE_SAMPLES {
            bail!(
                "{}: {} glove samples, more than a trace may hold ({MAX_TRACE_SAMPLES})",
                path.display(),
                glove.len()
            );
        }
        let mut samples = Vec::with_capacity(glove.len());
        let mut last = f64::NEG_INFINITY;
        for (i, (_, m)) in glove.iter().enumerate() {
            let Ok(values) = <[f32; SENSORS]>::try_from(m.calibrated.as_slice()) else {
                bail!(
                    "{}: glove sample {i} (t {:.3} s) has {} sensors, not {SENSORS}",
                    path.display(),
                    m.t,
                    m.calibrated.len()
                );
            };
            if !m.t.is_finite() || m.t < last + MIN_SAMPLE_STEP_S {
                bail!(
                    "{}: glove sample {i} is at t {:.6} s, not after the one before ({:.6} s)",
                    path.display(),
                    m.t,
                    last
                );
            }
            last = m.t;
            samples.push(GloveSample { t: m.t, values });
        }
        let cycles = reader.decode::<CycleMsg>(Topic::Cycle)?;
        let objects = reader.decode::<ObjectMsg>(Topic::Object)?;
        let joints = reader.decode::<JointStateMsg>(Topic::JointStates)?;
        let object_poses = reader.decode::<FrameTransform>(Topic::ObjectPose)?;
        let object_sphere = reader
            .decode::<SceneUpdate>(Topic::ObjectScene)?
            .first()
            .and_then(|(_, s)| s.entities.first())
            .is_some_and(|e| !e.spheres.is_empty());
        let glove_log = glove.iter().map(|(log, _)| *log).collect();
        Ok(Self {
            trace: Trace {
                samples,
                labels: None,
            },
            glove_log,
            cycles,
            objects,
            joints,
            object_poses,
            object_sphere,
            damage,
        })
    }

    /// What was recorded beside the glove sample at (or last before) sample time `t`: the
    /// master's last cycle and the object's last state by then.
    pub fn recorded_at(&self, t: f64) -> (Option<&CycleMsg>, Option<&ObjectMsg>) {
        let i = self.trace.samples.partition_point(|s| s.t <= t);
        let Some(&log) = i.checked_sub(1).and_then(|i| self.glove_log.get(i)) else {
            return (None, None);
        };
        let last = |n: usize| n.checked_sub(1);
        let c = last(self.cycles.partition_point(|(l, _)| *l <= log));
        let o = last(self.objects.partition_point(|(l, _)| *l <= log));
        (
            c.and_then(|c| self.cycles.get(c)).map(|(_, m)| m),
            o.and_then(|o| self.objects.get(o)).map(|(_, m)| m),
        )
    }

    /// The recorded hand and object at (or last before) sample time `t`, for the ghost the
    /// window draws over the live scene; `None` when the recording has no joint states by then
    /// (a master's recording, or a real hand before its first report).
    pub fn ghost_at(&self, t: f64) -> Option<GhostPose<'_>> {
        let i = self.trace.samples.partition_point(|s| s.t <= t);
        let &log = self.glove_log.get(i.checked_sub(1)?)?;
        let j = self
            .joints
            .partition_point(|(l, _)| *l <= log)
            .checked_sub(1)?;
        let (_, joints) = self.joints.get(j)?;
        let object = self
            .object_poses
            .partition_point(|(l, _)| *l <= log)
            .checked_sub(1)
            .and_then(|k| self.object_poses.get(k))
            .map(|(_, tf)| {
                let (p, q) = (tf.translation, tf.rotation);
                let pose = engine::Pose::from_parts(
                    engine::Vec3::new(p.x as f32, p.y as f32, p.z as f32),
                    rapier3d::math::glamx::Quat::from_xyzw(
                        q.x as f32, q.y as f32, q.z as f32, q.w as f32,
                    )
                    .normalize(),
                );
                (pose, self.object_sphere)
            });
        Some(GhostPose {
            names: &joints.name,
            positions: &joints.position,
            object,
        })
    }

    /// [`Self::recorded_at`] in words, for the Input panel.
    pub fn describe_at(&self, t: f64) -> String {
        let (cycle, object) = self.recorded_at(t);
        let master = cycle.map_or_else(
            || "no master cycles recorded".to_string(),
            |c| {
                format!(
                    "master {} (recognized {}, Δx {:.1})",
                    c.state, c.gesture, c.dx
                )
            },
        );
        let object = object.map_or_else(
            || "no object recorded".to_string(),
            |o| {
                let p = o.position_mm;
                let what = if o.dropped {
                    "dropped"
                } else if o.held {
                    "held"
                } else {
                    "not held"
                };
                format!(
                    "object {what} at ({:.0}, {:.0}, {:.0}) mm, {} links touching",
                    p[0],
                    p[1],
                    p[2],
                    o.contacts.len()
                )
            },
        );
        format!("Recorded: {master}; {object}")
    }
}
