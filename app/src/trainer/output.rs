//! Where the trainer's commands go: the local slave and its simulated hand (always), and
//! optionally a remote slave over UDP or a cell of the lab's Zenoh network (`taskman slave`
//! beside a real hand) — then the remote one acknowledges and the local hand mirrors the same
//! commands.

use std::net::SocketAddr;

use tasklib::link::LinkKey;
use workcell::Workcell;

use crate::carrier::{Carrier, UdpCarrier};
use crate::error::{Error, Result};
use crate::master_side::{InProcess, SlaveEndpoint, UdpSlave};
use crate::recorder::Recorder;

/// The local slave side and an optional remote slave.
#[derive(Debug)]
pub struct Output {
    local: InProcess,
    remote: Option<UdpSlave>,
    /// The pairing key for remote slaves: `None` until set (then the default key file);
    /// `Some(None)` for `--insecure`.
    key: Option<Option<LinkKey>>,
    /// The session's recording, handed to every slave side made while it runs.
    recorder: Option<Recorder>,
}

impl Output {
    /// Commands go to `cell`'s slave in this process.
    pub fn new(cell: Workcell) -> Self {
        Self {
            local: InProcess::new(cell),
            remote: None,
            key: None,
            recorder: None,
        }
    }

    /// Records the local slave side (and a remote link's datagrams) into `recorder`, also
    /// after the hand or the remote slave changes (`None`: stop).
    pub fn set_recorder(&mut self, recorder: Option<Recorder>) {
        self.local.set_recorder(recorder.clone());
        if let Some(r) = &mut self.remote {
            r.set_recorder(recorder.clone());
        }
        self.recorder = recorder;
    }

    /// The recording, if one runs.
    pub const fn recorder(&self) -> Option<&Recorder> {
        self.recorder.as_ref()
    }

    /// The endpoint whose acks the master follows, and the mirror (the local hand while a
    /// remote slave is connected).
    pub fn endpoints(&mut self) -> (&mut dyn SlaveEndpoint, Option<&mut dyn SlaveEndpoint>) {
        match &mut self.remote {
            Some(r) => (r, Some(&mut self.local)),
            None => (&mut self.local, None),
        }
    }

    /// The endpoint the master follows.
    pub fn endpoint(&self) -> &dyn SlaveEndpoint {
        match &self.remote {
            Some(r) => r,
            None => &self.local,
        }
    }

    /// Sends every command also to the remote slave at `addr`, or (`None`) to the local hand
    /// only ([`Self::set_remote_over`] with a UDP carrier).
    pub fn set_remote(&mut self, addr: Option<SocketAddr>) -> Result<()> {
        let Some(a) = addr else {
            self.remote = None;
            return Ok(());
        };
        let carrier =
            UdpCarrier::connect(a).map_err(|e| Error::Invalid(format!("link to {a}: {e}")))?;
        self.set_remote_over(Box::new(carrier))
    }

    /// Sends every command also to the remote slave behind `carrier` (UDP, or a cell of the
    /// lab network). The link is keyed with the key of [`Self::set_key`], else with the
    /// default pairing key file, as `taskman slave` without `--key` is (made on first use;
    /// see `taskman pair`).
    pub fn set_remote_over(&mut self, carrier: Box<dyn Carrier>) -> Result<()> {
        let key = match &self.key {
            Some(k) => k.clone(),
            None => crate::cli::pair::KeyArgs::default()
                .resolve()
                .map_err(|e| Error::Invalid(format!("the pairing key: {e:#}")))?,
        };
        let mut remote = UdpSlave::over(carrier, key);
        remote.set_recorder(self.recorder.clone());
        self.remote = Some(remote);
        Ok(())
    }

    /// The pairing key for remote slaves connected from now on (`None`: `--insecure`).
    pub fn set_key(&mut self, key: Option<LinkKey>) {
        self.key = Some(key);
    }

    /// The remote slave, when commands go there too.
    pub const fn remote(&self) -> Option<&UdpSlave> {
        self.remote.as_ref()
    }

    /// The remote slave, mutably (its carrier: a take-over, the slave's liveliness).
    pub fn remote_mut(&mut self) -> Option<&mut UdpSlave> {
        self.remote.as_mut()
    }

    /// The local slave side.
    pub const fn local(&self) -> &InProcess {
        &self.local
    }

    /// The local slave side, mutably.
    pub fn local_mut(&mut self) -> &mut InProcess {
        &mut self.local
    }

    /// Replaces the local hand's workcell (a fresh slave too); the remote slave stays.
    pub fn replace_local(&mut self, cell: Workcell) {
        self.local = InProcess::new(cell);
        self.local.set_recorder(self.recorder.clone());
    }
}
