//! A slave state machine driven directly by task commands (no master, no link) in front of a
//! workcell: what `taskman scenario --tasks` and the conformance suite run.

use tasklib::adapter::{CycleReport, TaskInput};
use tasklib::slave::Slave;
use tasklib::wire::TaskCommand;
use workcell::Workcell;

use crate::error::{Error, Result};
use crate::recorder::Recorder;

/// Slave + workcell, one control cycle at a time.
#[derive(Debug)]
pub struct DirectSlave {
    slave: Slave,
    cell: Workcell,
    recorder: Option<Recorder>,
}

impl DirectSlave {
    /// A slave in standby in front of `cell`.
    pub fn new(cell: Workcell) -> Self {
        Self {
            slave: Slave::new(),
            cell,
            recorder: None,
        }
    }

    /// Records each control cycle from now on into `recorder` (`None`: stop): the slave's
    /// states, the task inputs, the joints, the object and the adapter's phase
    /// ([`Recorder::direct_cycle`]); there is no glove, master or link to record.
    pub fn set_recorder(&mut self, recorder: Option<Recorder>) {
        self.recorder = recorder;
    }

    /// One control cycle: the slave takes `cmd` (a refused transition is an error and changes
    /// nothing), the workcell executes the task for one control period.
    pub fn cycle(&mut self, cmd: TaskCommand) -> Result<CycleReport> {
        self.slave
            .receive(cmd)
            .map_err(|e| Error::Invalid(e.to_string()))?;
        self.run_cycle()
    }

    /// One control cycle with the slave as it is.
    pub fn run_cycle(&mut self) -> Result<CycleReport> {
        let report = self.cell.cycle(&TaskInput::from_slave(&self.slave));
        if let Some(r) = &self.recorder {
            r.direct_cycle(self.cell.time(), &self.slave, &self.cell);
            r.tick();
        }
        Ok(report?)
    }

    /// The slave state machine.
    pub const fn slave(&self) -> &Slave {
        &self.slave
    }

    /// The workcell.
    pub const fn cell(&self) -> &Workcell {
        &self.cell
    }

    /// The workcell, mutably.
    pub fn cell_mut(&mut self) -> &mut Workcell {
        &mut self.cell
    }
}
