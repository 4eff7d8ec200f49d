//! [`MasterSide`]: glove samples → HandyMan → master → a slave endpoint, every recognition
//! cycle; the endpoint's acknowledgements go back to the master.

use handyman::GloveSample;
use handyman::recognizer::{CycleReport, HandymanConfig, Pipeline};
use tasklib::link::AckDatagram;
use tasklib::master::{Master, SyncStatus};
use tasklib::state::MasterState;
use tasklib::wire::TaskCommand;

use super::SlaveEndpoint;
use crate::error::Result;
use crate::recorder::Recorder;

/// One recognition cycle and what it sent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MasterCycle {
    /// What HandyMan and the master made of the cycle.
    pub report: CycleReport,
    /// The command sent after this cycle; `None` for a cycle that a later one in the same
    /// batch superseded ([`MasterSide::push_batch`]).
    pub command: Option<TaskCommand>,
    /// Payload bytes on the link (0: the send failed, or nothing was sent).
    pub bytes: usize,
}

/// The recognizer and the master, feeding one endpoint (see the module docs).
#[derive(Debug)]
pub struct MasterSide {
    pipeline: Pipeline,
    reports: Vec<CycleReport>,
    acks: Vec<AckDatagram>,
    cycles: Vec<MasterCycle>,
    /// The active DoF's displacement of the last cycle (repeated when resending).
    last_dx: f32,
    commands: u64,
    recorder: Option<Recorder>,
    /// What the master sends: task commands, or the glove's angles in joint frames.
    control: workcell::Control,
    /// The last glove sample's angles (repeated when resending in joint space).
    last_angles: Option<[f32; tasklib::link::JOINT_ANGLES]>,
    /// The control asked of the slave behind the endpoint, until its control ack reports it
    /// ([`Self::request_control`]).
    pub(super) switching: Option<workcell::Control>,
}

impl MasterSide {
    /// A master side in standby with HandyMan configured by `cfg`.
    pub fn new(cfg: HandymanConfig) -> Result<Self> {
        Ok(Self {
            pipeline: Pipeline::new(cfg, MasterState::Standby)?,
            reports: Vec::new(),
            acks: Vec::new(),
            cycles: Vec::new(),
            last_dx: 0.0,
            commands: 0,
            recorder: None,
            control: workcell::Control::Task,
            last_angles: None,
            switching: None,
        })
    }

    /// Records the glove samples, recognition cycles, master states and link statistics that
    /// pass through from now on into `recorder` (`None`: stop recording).
    pub fn set_recorder(&mut self, recorder: Option<Recorder>) {
        self.recorder = recorder;
    }

    /// The recorder, if recording.
    pub const fn recorder(&self) -> Option<&Recorder> {
        self.recorder.as_ref()
    }

    /// Switches what the master sends: in [`workcell::Control::Joint`] each batch of samples
    /// sends the newest one's angles in a joint frame and nothing is recognized (the master
    /// keeps its state); in task space, HandyMan's commands as before.
    pub fn set_control(&mut self, control: workcell::Control) {
        self.control = control;
    }

    /// What the master sends.
    pub const fn control(&self) -> workcell::Control {
        self.control
    }

    /// Joint space: the newest of `samples` goes out as a joint frame to `to` (and `mirror`).
    fn push_joint(
        &mut self,
        samples: &[GloveSample],
        now: f64,
        to: &mut dyn SlaveEndpoint,
        mirror: Option<&mut dyn SlaveEndpoint>,
    ) -> Result<&[MasterCycle]> {
        self.cycles.clear();
        if let Some(s) = samples.last() {
            self.last_angles = Some(s.values);
            to.send_joint(&s.values, now);
            if let Some(m) = mirror {
                m.send_joint(&s.values, now);
                let mut ignored = Vec::new();
                m.acks(now, &mut ignored);
            }
        }
        self.take_acks(now, to);
        Ok(&self.cycles)
    }

    /// Feeds one glove sample at `now` (the master's clock, s) — see [`Self::push_batch`].
    pub fn push(
        &mut self,
        sample: &GloveSample,
        now: f64,
        to: &mut dyn SlaveEndpoint,
        mirror: Option<&mut dyn SlaveEndpoint>,
    ) -> Result<&[MasterCycle]> {
        self.push_batch(std::slice::from_ref(sample), now, to, mirror)
    }

    /// Feeds glove samples that are due at once at `now` (the master's clock, s): one per call
    /// when the loop keeps up; a backlog after a stall or a busy moment. When they complete
    /// recognition cycles, **one** command goes to `to` (and the same to `mirror`, whose acks
    /// are ignored — a local hand that mirrors a remote one): the master's current state with
    /// the last cycle's displacement, never a burst of commands built from passed cycles. Then
    /// the acks that arrived go to the master. Returns the cycles run; only the last carries
    /// the command. A bad sample is an error: the samples before it are taken, it and those
    /// after are not.
    pub fn push_batch(
        &mut self,
        samples: &[GloveSample],
        now: f64,
        to: &mut dyn SlaveEndpoint,
        mirror: Option<&mut dyn SlaveEndpoint>,
    ) -> Result<&[MasterCycle]> {
        self.push_batch_raw(samples, &[], now, to, mirror)
    }

    /// [`Self::push_batch`] with the raw readings the samples were calibrated from
    /// ([`handyman::glove::source::GloveSource::last_raw`]): `raw[i]` goes with `samples[i]`
    /// into the recording; a sample without one (`None`, or past the end of `raw`) is recorded
    /// without.
    pub fn push_batch_raw(
        &mut self,
        samples: &[GloveSample],
        raw: &[Option<Vec<u8>>],
        now: f64,
        to: &mut dyn SlaveEndpoint,
        mirror: Option<&mut dyn SlaveEndpoint>,
    ) -> Result<&[MasterCycle]> {
        let raw_of = |i: usize| raw.get(i).and_then(Option::as_deref);
        let mut requesting = None;
        let to = self.endpoint(to, &mut requesting);
        if self.control == workcell::Control::Joint {
            if let Some(r) = &self.recorder {
                samples
                    .iter()
                    .enumerate()
                    .for_each(|(i, s)| r.glove(s, now, raw_of(i)));
            }
            return self.push_joint(samples, now, to, mirror);
        }
        self.cycles.clear();
        self.reports.clear();
        let mut fed = Ok(());
        for (i, sample) in samples.iter().enumerate() {
            fed = self.pipeline.push(sample, &mut self.reports);
            if fed.is_err() {
                break;
            }
            if let Some(r) = &self.recorder {
                r.glove(sample, now, raw_of(i));
            }
        }
        if let Some(r) = &self.recorder {
            self.reports.iter().for_each(|c| r.cycle(c, now));
        }
        if let Some(last) = self.reports.last() {
            let dx = last.output.active_dx();
            let command = self.pipeline.master_mut().command(dx);
            self.last_dx = dx;
            self.commands += 1;
            let bytes = to.send(command, now);
            if let Some(m) = mirror {
                m.send(command, now);
                let mut ignored = Vec::new();
                m.acks(now, &mut ignored);
            }
            let n = self.reports.len();
            self.cycles
                .extend(self.reports.iter().enumerate().map(|(i, &report)| {
                    let sent = i + 1 == n;
                    MasterCycle {
                        report,
                        command: sent.then_some(command),
                        bytes: if sent { bytes } else { 0 },
                    }
                }));
        }
        self.take_acks(now, to);
        fed?;
        Ok(&self.cycles)
    }

    /// Sends the current command again at `now` (a cycle with no glove sample: the input ended
    /// or paused) to `to` and `mirror`.
    pub fn resend(
        &mut self,
        now: f64,
        to: &mut dyn SlaveEndpoint,
        mirror: Option<&mut dyn SlaveEndpoint>,
    ) -> usize {
        let mut requesting = None;
        let to = self.endpoint(to, &mut requesting);
        if self.control == workcell::Control::Joint {
            let Some(a) = self.last_angles else {
                return 0;
            };
            let bytes = to.send_joint(&a, now);
            if let Some(m) = mirror {
                m.send_joint(&a, now);
                let mut ignored = Vec::new();
                m.acks(now, &mut ignored);
            }
            self.take_acks(now, to);
            return bytes;
        }
        let command = self.pipeline.master_mut().command(self.last_dx);
        self.commands += 1;
        let bytes = to.send(command, now);
        if let Some(m) = mirror {
            m.send(command, now);
            let mut ignored = Vec::new();
            m.acks(now, &mut ignored);
        }
        self.take_acks(now, to);
        bytes
    }

    /// Takes in the acks that arrived at `to` by `now` (between cycles); returns how many.
    pub fn poll(&mut self, now: f64, to: &mut dyn SlaveEndpoint) -> usize {
        self.take_acks(now, to)
    }

    fn take_acks(&mut self, now: f64, to: &mut dyn SlaveEndpoint) -> usize {
        self.acks.clear();
        to.acks(now, &mut self.acks);
        for a in &self.acks {
            self.pipeline.master_mut().on_ack(a.state);
        }
        if let Some(r) = &self.recorder {
            r.master_stats(now, || to.stats(self.pipeline.master()));
            r.tick();
        }
        self.acks.len()
    }

    /// The glove stopped sending or sent garbage: a manipulation stops and the grasp holds
    /// (nothing is released). Returns whether a manipulation stopped.
    pub fn input_lost(&mut self) -> bool {
        self.pipeline.input_lost()
    }

    /// The operator's explicit standby: releases any object. Returns whether something was
    /// released.
    pub fn standby(&mut self) -> bool {
        self.pipeline.standby()
    }

    /// The master state machine.
    pub fn master(&self) -> &Master {
        self.pipeline.master()
    }

    /// The recognizer and master.
    pub const fn pipeline(&self) -> &Pipeline {
        &self.pipeline
    }

    /// What the master knows of the slave (see [`Master::sync`]).
    pub fn sync(&self) -> SyncStatus {
        self.pipeline.master().sync()
    }

    /// Commands sent so far.
    pub const fn commands(&self) -> u64 {
        self.commands
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use std::collections::HashMap;

    use workcell::{Workcell, WorkcellConfig};

    use super::*;
    use crate::cli::session::{ACCEPTANCE_SCRIPT, session_trace};
    use crate::master_side::InProcess;

    /// The commands a master side sends for a session fed `batch` samples at a time, by the
    /// time of the cycle they were built after.
    fn commands(batch: usize) -> (HashMap<u64, TaskCommand>, u64, u64) {
        let trace = session_trace(ACCEPTANCE_SCRIPT, 3, 100.0).unwrap();
        let mut side = MasterSide::new(HandymanConfig::default()).unwrap();
        let mut slave = InProcess::new(Workcell::new(WorkcellConfig::default()).unwrap());
        let mut sent = HashMap::new();
        let mut cycles = 0;
        for chunk in trace.samples.chunks(batch) {
            let now = chunk[chunk.len() - 1].t;
            for c in side.push_batch(chunk, now, &mut slave, None).unwrap() {
                cycles += 1;
                if let Some(command) = c.command {
                    sent.insert(
                        (c.report.output.t * 1e3).round() as u64,
                        command.quantized(),
                    );
                }
            }
            slave.advance_to(now, usize::MAX);
        }
        let received = slave.slave().link().counters().received;
        (sent, cycles, received)
    }

    #[test]
    fn a_backlog_sends_one_command_built_from_its_last_cycle() {
        let (live, cycles, _) = commands(1);
        assert_eq!(
            live.len() as u64,
            cycles,
            "one command per cycle when keeping up"
        );
        // 250 ms of samples at once, as after a stall: one command per batch, and it is the
        // one the master would have sent at that cycle (state and displacement of the same
        // DoF), never one built from a cycle that passed.
        let (batched, batch_cycles, received) = commands(25);
        assert_eq!(batch_cycles, cycles, "every cycle is still recognized");
        assert!(
            batched.len() < live.len() / 5,
            "{} of {}",
            batched.len(),
            live.len()
        );
        assert_eq!(
            received,
            batched.len() as u64,
            "one datagram per batch (the first a hello, which opens the session)"
        );
        for (t, command) in &batched {
            assert_eq!(Some(command), live.get(t), "at {t} ms");
        }
    }
}
