//! The trainer's session recording (the window's Record button): one MCAP file at a time,
//! written by the master side and the slave sides the trainer already runs.

use std::path::Path;

use super::Trainer;
use crate::error::{Error, Result};
use crate::recorder::{Recorder, unix_now_ns};

impl Trainer {
    /// Starts recording the session to `path` (an MCAP file, replaced if it exists), logged
    /// on the wall clock; a recording already running is finished first.
    pub fn start_recording(&mut self, path: &Path) -> Result<()> {
        self.stop_recording()?;
        let epoch = unix_now_ns().saturating_sub(recording::secs_to_ns(self.time));
        let r = Recorder::create(
            path,
            epoch,
            &[
                ("command", "window".into()),
                ("hand", self.hand.clone()),
                ("clock", "unix time".into()),
            ],
        )
        .map_err(|e| Error::Invalid(e.to_string()))?;
        self.master.set_recorder(Some(r.clone()));
        self.output.set_recorder(Some(r));
        Ok(())
    }

    /// Finishes the recording, if one runs; its first write error, if any.
    pub fn stop_recording(&mut self) -> Result<()> {
        let Some(r) = self.output.recorder().cloned() else {
            return Ok(());
        };
        self.master.set_recorder(None);
        self.output.set_recorder(None);
        r.finish().map_err(|e| Error::Invalid(e.to_string()))
    }

    /// The recording, if one runs.
    pub fn recorder(&self) -> Option<&Recorder> {
        self.output.recorder()
    }
}
