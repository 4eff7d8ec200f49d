//! Reading a session recording back: the glove channel as a [`Trace`] (what
//! `recognize --input R.mcap`, `scenario --glove R.mcap` and the trainer's replay feed to
//! HandyMan), and what the slave side recorded beside it (the object, the master's cycles).

use std::path::Path;

use anyhow::bail;
use handyman::GloveSample;
use handyman::glove::sample::SENSORS;
use handyman::glove::{MAX_TRACE_SAMPLES, MIN_SAMPLE_STEP_S, Trace};
use recording::{CycleMsg, GloveMsg, ObjectMsg, Reader, Topic};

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
    /// The master side's recognition cycles (empty when only a slave was recorded).
    pub cycles: Vec<CycleMsg>,
    /// The object as the slave side measured it, by time (s).
    pub objects: Vec<ObjectMsg>,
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
            match &damage {
                Some(d) => bail!("{d}; no glove sample was read before it"),
                None => bail!(
                    "{}: the recording has no glove samples (/glove): it was recorded where \
                     no glove was (a slave's recording holds the link and the hand only)",
                    path.display()
                ),
            }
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
        let cycles = reader
            .decode::<CycleMsg>(Topic::Cycle)?
            .into_iter()
            .map(|(_, m)| m)
            .collect();
        let objects = reader
            .decode::<ObjectMsg>(Topic::Object)?
            .into_iter()
            .map(|(_, m)| m)
            .collect();
        Ok(Self {
            trace: Trace {
                samples,
                labels: None,
            },
            cycles,
            objects,
            damage,
        })
    }

    /// The recorded object at `t` (the last one at or before it).
    pub fn object_at(&self, t: f64) -> Option<&ObjectMsg> {
        let i = self.objects.partition_point(|o| o.t <= t);
        i.checked_sub(1).and_then(|i| self.objects.get(i))
    }
}
