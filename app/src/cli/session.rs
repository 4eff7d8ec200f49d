//! The synthetic operator's scripted sessions for the link processes and tests, and the
//! in-process reference run that the two-process tests compare against.

use anyhow::Context;
use handyman::glove::Trace;
use handyman::operator::{Builder, Script, SyntheticOperator, Truth};
use handyman::recognizer::HandymanConfig;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;
use tasklib::Gesture;
use tasklib::state::MasterState;
use workcell::ObjectStatus;

use crate::master_side::{InProcess, MasterSide};

/// A synthetic operator's session: the whole standard session (`session`), or a
/// comma-separated list of gesture codes (`FORM3,GRASP3,3:YTP,3:ZTN,FORM3,STANDBY`): static
/// gestures are posed and held until recognized, manipulations are performed out and back,
/// by the operator's full stroke or by a fraction of it written after `*` (`3:YTP*0.5`).
/// Returns the script, the operator who renders it and the master state it starts in.
pub fn session_script(spec: &str, seed: u64) -> anyhow::Result<(Script, SyntheticOperator)> {
    let mut op = SyntheticOperator::new(seed);
    if spec == "session" {
        let script = op.session_script();
        return Ok((script, op));
    }
    let profile = op.profile.clone();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5C21_9700);
    let mut b = Builder::new(&profile, &mut rng, MasterState::Standby);
    for step in spec.split(',').map(str::trim).filter(|c| !c.is_empty()) {
        let (code, fraction) = match step.split_once('*') {
            Some((c, f)) => {
                let f: f32 = f
                    .parse()
                    .ok()
                    .filter(|f: &f32| *f > 0.0 && *f <= 2.0)
                    .with_context(|| {
                        format!(
                            "--script: step `{step}`: the amplitude after `*` must be in (0, 2]"
                        )
                    })?;
                (c, f)
            }
            None => (step, 1.0),
        };
        let g: Gesture = code
            .parse()
            .with_context(|| format!("--script: step `{step}`"))?;
        match g {
            Gesture::Manipulate { mode, manip } => {
                // Out by `fraction` of the operator's full stroke, and back.
                let start = b.script.current();
                b.manipulate(mode, manip, fraction);
                b.pause(Truth::Still);
                if manip.dof == tasklib::gesture::Dof::ZR {
                    // Table I does not mirror Z-rotate: an unscored move back.
                    b.script.move_to(start, f64::from(profile.stroke_time));
                } else {
                    b.manipulate(mode, manip.opposite(), fraction);
                }
                b.pause(Truth::Still);
            }
            Gesture::Trigger(t) => {
                b.trigger(t);
                b.pause(Truth::Still);
            }
            other => b.pose(other),
        }
    }
    Ok((b.script, op))
}

/// The glove trace of [`session_script`] at `rate_hz`.
pub fn session_trace(spec: &str, seed: u64, rate_hz: f64) -> anyhow::Result<Trace> {
    let (script, mut op) = session_script(spec, seed)?;
    Ok(op.render(&script, rate_hz)?)
}

/// The script the two-process acceptance test performs: a 3-finger grasp, the six DoF out
/// and back, and the release.
pub const ACCEPTANCE_SCRIPT: &str =
    "FORM3,GRASP3,3:XTP*0.5,3:YTP*0.5,3:ZTN*0.5,3:XRP*0.5,3:YRP*0.5,3:ZRP*0.5,FORM3,STANDBY";

/// What the in-process reference run ends with.
#[derive(Debug, Clone, Serialize)]
pub struct ReferenceRun {
    /// Slave states in the order they were entered.
    pub states: Vec<String>,
    /// The object at the end.
    pub object: Option<ObjectStatus>,
    /// Commands sent (one per 40 ms recognition cycle).
    pub commands: u64,
}

/// Runs `trace` in one process, in simulated time — the same master side and slave side as
/// the two processes, the link datagrams passed in memory — then 1 s more of the last
/// command.
pub fn run_in_process(trace: &Trace, side: &mut InProcess) -> anyhow::Result<ReferenceRun> {
    let mut master = MasterSide::new(HandymanConfig::default())?;
    for s in &trace.samples {
        master.push(s, s.t, side, None)?;
        side.advance_to(s.t, usize::MAX);
    }
    let end = trace.samples.last().map_or(0.0, |s| s.t);
    let period = HandymanConfig::default().cycle_s;
    let mut t = end;
    while t < end + 1.0 {
        t += period;
        master.resend(t, side, None);
        side.advance_to(t, usize::MAX);
    }
    Ok(ReferenceRun {
        states: side.slave().states().to_vec(),
        object: side.cell().object().cloned(),
        commands: master.commands(),
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn scripts_parse_with_errors_naming_the_step() {
        let (s, _) = session_script("FORM3,GRASP3,3:YTP*0.5,3:ZRP,FORM3,STANDBY", 1).unwrap();
        let (full, _) = session_script("FORM3,GRASP3,3:YTP,3:ZRP,FORM3,STANDBY", 1).unwrap();
        assert!(s.duration() > 5.0 && full.duration() > 5.0);
        let e = session_script("FORM3,GRASP9", 1).unwrap_err();
        assert!(format!("{e:#}").contains("GRASP9"), "{e:#}");
        for bad in ["3:YTP*0", "3:YTP*3", "3:YTP*x"] {
            let e = session_script(bad, 1).unwrap_err();
            assert!(format!("{e:#}").contains("amplitude"), "{bad}: {e:#}");
        }
        assert!(session_script("session", 2).unwrap().0.duration() > 60.0);
    }
}
