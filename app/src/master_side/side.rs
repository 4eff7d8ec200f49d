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

/// One recognition cycle and what it sent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MasterCycle {
    /// What HandyMan and the master made of the cycle.
    pub report: CycleReport,
    /// The command sent.
    pub command: TaskCommand,
    /// Payload bytes on the link (0: the send failed).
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
        })
    }

    /// Feeds one glove sample at `now` (the master's clock, s): every recognition cycle it
    /// completes sends its command to `to` (and the same command to `mirror`, whose acks are
    /// ignored — a local hand that mirrors a remote one), then the acks that arrived go to the
    /// master. Returns the cycles run. A bad sample is an error and changes nothing.
    pub fn push(
        &mut self,
        sample: &GloveSample,
        now: f64,
        to: &mut dyn SlaveEndpoint,
        mut mirror: Option<&mut dyn SlaveEndpoint>,
    ) -> Result<&[MasterCycle]> {
        self.cycles.clear();
        self.reports.clear();
        self.pipeline.push(sample, &mut self.reports)?;
        for i in 0..self.reports.len() {
            let report = self.reports[i];
            let dx = report.output.active_dx();
            let command = self.pipeline.master_mut().command(dx);
            self.last_dx = dx;
            self.commands += 1;
            let bytes = to.send(command, now);
            if let Some(m) = mirror.as_deref_mut() {
                m.send(command, now);
                let mut ignored = Vec::new();
                m.acks(now, &mut ignored);
            }
            self.take_acks(now, to);
            self.cycles.push(MasterCycle {
                report,
                command,
                bytes,
            });
        }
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
