//! A slave state machine driven directly by task commands (no master, no link) in front of a
//! workcell: what `taskman scenario --tasks` and the conformance suite run.

use tasklib::adapter::{CycleReport, TaskInput};
use tasklib::slave::Slave;
use tasklib::wire::TaskCommand;
use workcell::Workcell;

use crate::error::{Error, Result};

/// Slave + workcell, one control cycle at a time.
#[derive(Debug)]
pub struct DirectSlave {
    slave: Slave,
    cell: Workcell,
}

impl DirectSlave {
    /// A slave in standby in front of `cell`.
    pub fn new(cell: Workcell) -> Self {
        Self {
            slave: Slave::new(),
            cell,
        }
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
        Ok(self.cell.cycle(&TaskInput::from_slave(&self.slave))?)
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
