//! A CyberGlove emulator on a pseudo-terminal: what the driver's tests run against, and what
//! `taskman glove-emulator` can serve.
//!
//! [`GloveEmulator::start`] opens a pty, puts it in raw mode and points a symlink
//! ([`EmulatorConfig::link`]) at its slave device (`/dev/pts/N`); a driver opens the symlink.
//! A thread answers the protocol of [`crate::protocol`]: `G` with one record, `S` by streaming
//! at the sample period until 0x03, `D`/`U`/`t` by switching timestamp, status byte and period
//! (each acknowledged with the command letter and 0x00). Records replay
//! [`EmulatorConfig::frames`] in a loop (18-sensor gloves drop the DIP bytes); the status byte
//! is 1, the timestamp the record counter.
//!
//! Faults on demand: [`GloveEmulator::inject`] writes arbitrary bytes (garbage) or an error
//! reply between records, [`GloveEmulator::unplug`] closes the pty and removes the symlink (the
//! driver's reads fail), [`GloveEmulator::replug`] opens a fresh pty and repoints the symlink,
//! [`GloveEmulator::set_muted`] makes the glove ignore everything (a hung unit).
//! Every control call returns once the emulator thread has carried it out.

pub mod frames;
mod pty;

pub use frames::{RawFrame, raw_from_sample, raw_from_trace, synthetic_session, test_pattern};
use pty::{Pty, open_pty};

use std::io::{ErrorKind, Read, Write};
use std::os::fd::AsFd;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use handyman::glove::sample::Sensor;
use nix::poll::{PollFd, PollFlags, poll};

use crate::error::{Error, Result};
use crate::protocol::{
    Command, CommandDecoder, ErrorReply, NUL, RecordFormat, SensorCount, encode_record,
    period_seconds,
};

/// What the emulated glove is and sends.
#[derive(Debug, Clone, PartialEq)]
pub struct EmulatorConfig {
    /// The symlink the emulator keeps pointing at its current pty.
    pub link: PathBuf,
    /// Sensors of the emulated glove.
    pub sensors: SensorCount,
    /// Raw frames (22-sensor order), replayed in a loop; at least one.
    pub frames: Vec<RawFrame>,
    /// Sample period (s) until the host sends `t W1 W2`.
    pub period_s: f64,
    /// Records logged in [`EmulatorStats::sent`]; later ones are only counted, so a
    /// long-running emulator does not grow.
    pub log_limit: usize,
}

impl EmulatorConfig {
    /// A 22-sensor glove at `link` replaying `frames` every 10 ms.
    pub fn new(link: impl Into<PathBuf>, frames: Vec<RawFrame>) -> Self {
        Self {
            link: link.into(),
            sensors: SensorCount::TwentyTwo,
            frames,
            period_s: 0.010,
            log_limit: 100_000,
        }
    }
}

/// What the emulator has seen and done.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EmulatorStats {
    /// Whether a pty is open (not unplugged).
    pub plugged: bool,
    /// The current pty's slave device.
    pub device: Option<PathBuf>,
    /// How many ptys have been opened (1 + replugs).
    pub plugs: u32,
    /// Whether it is streaming.
    pub streaming: bool,
    /// Whether the glove is attached to its interface unit (else records are `e g`).
    pub attached: bool,
    /// Whether the glove is muted (ignores commands, sends nothing).
    pub muted: bool,
    /// Whether records carry a timestamp (`D`).
    pub timestamp: bool,
    /// Whether records carry a status byte (`U`).
    pub status_byte: bool,
    /// The sample period in force (s).
    pub period_s: f64,
    /// `G` commands answered.
    pub polls: u64,
    /// Configuration and stream commands received, in order (`D 1`, `U 0`, `t 1152 1`, `S`,
    /// `^C`); polls are only counted.
    pub commands: Vec<String>,
    /// Records sent.
    pub records_sent: u64,
    /// The sensor bytes of the records sent, in order (18 or 22 each; the first
    /// [`EmulatorConfig::log_limit`]).
    pub sent: Vec<Vec<u8>>,
}

enum Control {
    Inject(Vec<u8>),
    GloveAttached(bool),
    Mute(bool),
    Unplug,
    Replug,
    Shutdown,
}

struct Shared {
    stats: EmulatorStats,
    acked: u64,
    failure: Option<String>,
}

type SharedRef = Arc<(Mutex<Shared>, Condvar)>;

fn lock(shared: &SharedRef) -> MutexGuard<'_, Shared> {
    shared.0.lock().unwrap_or_else(|e| e.into_inner())
}

/// A running glove emulator (see the module doc). Dropping it stops it and removes the link.
#[derive(Debug)]
pub struct GloveEmulator {
    link: PathBuf,
    shared: SharedRef,
    ctl: Sender<Control>,
    sent_controls: u64,
    thread: Option<JoinHandle<()>>,
}

impl std::fmt::Debug for Shared {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Shared")
            .field("acked", &self.acked)
            .finish()
    }
}

impl GloveEmulator {
    /// Opens the first pty, points the link at it and starts answering.
    pub fn start(cfg: EmulatorConfig) -> Result<Self> {
        if cfg.frames.is_empty() {
            return Err(Error::invalid(
                "frames",
                "the emulator needs at least one frame",
            ));
        }
        if !(cfg.period_s.is_finite() && (0.0005..=10.0).contains(&cfg.period_s)) {
            return Err(Error::invalid(
                "period_s",
                format!("{} s is outside 0.0005..=10", cfg.period_s),
            ));
        }
        let (pty, device) = open_pty(&cfg.link)?;
        let shared: SharedRef = Arc::new((
            Mutex::new(Shared {
                stats: EmulatorStats {
                    plugged: true,
                    device: Some(device),
                    plugs: 1,
                    attached: true,
                    period_s: cfg.period_s,
                    ..EmulatorStats::default()
                },
                acked: 0,
                failure: None,
            }),
            Condvar::new(),
        ));
        let (ctl, rx) = mpsc::channel();
        let link = cfg.link.clone();
        let thread = {
            let shared = Arc::clone(&shared);
            std::thread::Builder::new()
                .name("glove-emulator".into())
                .spawn(move || Worker::new(cfg, shared, rx, pty).run())
                .map_err(|e| Error::io("starting the emulator thread", e))?
        };
        Ok(Self {
            link,
            shared,
            ctl,
            sent_controls: 0,
            thread: Some(thread),
        })
    }

    /// The path a driver should open (the symlink).
    pub fn path(&self) -> &Path {
        &self.link
    }

    /// A snapshot of what the emulator has seen and sent.
    pub fn stats(&self) -> EmulatorStats {
        lock(&self.shared).stats.clone()
    }

    /// Waits up to `timeout` until `pred` holds for the stats; returns them then, or `None`.
    pub fn wait_stats(
        &self,
        timeout: Duration,
        mut pred: impl FnMut(&EmulatorStats) -> bool,
    ) -> Option<EmulatorStats> {
        let deadline = Instant::now() + timeout;
        let mut g = lock(&self.shared);
        loop {
            if pred(&g.stats) {
                return Some(g.stats.clone());
            }
            let now = Instant::now();
            if now >= deadline {
                return None;
            }
            g = self
                .shared
                .1
                .wait_timeout(g, deadline - now)
                .map(|(g, _)| g)
                .unwrap_or_else(|e| e.into_inner().0);
        }
    }

    fn control(&mut self, c: Control) -> Result<()> {
        let gone = || Error::invalid("emulator", "its thread has stopped");
        self.ctl.send(c).map_err(|_| gone())?;
        self.sent_controls += 1;
        let want = self.sent_controls;
        let deadline = Instant::now() + Duration::from_secs(5);
        let mut g = lock(&self.shared);
        while g.acked < want {
            let now = Instant::now();
            if now >= deadline {
                return Err(gone());
            }
            g = self
                .shared
                .1
                .wait_timeout(g, deadline - now)
                .map(|(g, _)| g)
                .unwrap_or_else(|e| e.into_inner().0);
        }
        match g.failure.take() {
            Some(f) => Err(Error::invalid("emulator", f)),
            None => Ok(()),
        }
    }

    /// Writes `bytes` to the host as they are (garbage between records).
    pub fn inject(&mut self, bytes: &[u8]) -> Result<()> {
        self.control(Control::Inject(bytes.to_vec()))
    }

    /// Sends an error reply (`e s` / `e g`).
    pub fn inject_error(&mut self, e: ErrorReply) -> Result<()> {
        self.inject(&e.bytes())
    }

    /// Detaches the glove from its (still connected) interface unit, or re-attaches it: while
    /// detached, every `G` and every stream period is answered with `e g` instead of a record.
    pub fn set_glove_attached(&mut self, attached: bool) -> Result<()> {
        self.control(Control::GloveAttached(attached))
    }

    /// Mutes the glove (it ignores every command and sends nothing, streaming stops) or
    /// unmutes it: a hung unit whose port is still there.
    pub fn set_muted(&mut self, muted: bool) -> Result<()> {
        self.control(Control::Mute(muted))
    }

    /// "Unplugs" the glove: closes the pty (the host's reads fail) and removes the link.
    pub fn unplug(&mut self) -> Result<()> {
        self.control(Control::Unplug)
    }

    /// "Plugs" the glove back in: a fresh pty, the link repointed at it, streaming off.
    pub fn replug(&mut self) -> Result<()> {
        self.control(Control::Replug)
    }
}

impl Drop for GloveEmulator {
    fn drop(&mut self) {
        let _ = self.ctl.send(Control::Shutdown);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
        let _ = std::fs::remove_file(&self.link);
    }
}

/// The emulator thread's state.
struct Worker {
    cfg: EmulatorConfig,
    shared: SharedRef,
    rx: Receiver<Control>,
    pty: Option<Pty>,
    decoder: CommandDecoder,
    format: RecordFormat,
    next_frame: usize,
    records: u64,
    next_stream: Option<Instant>,
    period: Duration,
    attached: bool,
    muted: bool,
}

impl Worker {
    fn new(cfg: EmulatorConfig, shared: SharedRef, rx: Receiver<Control>, pty: Pty) -> Self {
        let format = RecordFormat {
            sensors: cfg.sensors,
            timestamp: false,
            status: false,
        };
        let period = Duration::from_secs_f64(cfg.period_s);
        Self {
            cfg,
            shared,
            rx,
            pty: Some(pty),
            decoder: CommandDecoder::new(),
            format,
            next_frame: 0,
            records: 0,
            next_stream: None,
            period,
            attached: true,
            muted: false,
        }
    }

    fn stats(&self, f: impl FnOnce(&mut EmulatorStats)) {
        f(&mut lock(&self.shared).stats);
        self.shared.1.notify_all();
    }

    fn ack(&self, failure: Option<String>) {
        let mut g = lock(&self.shared);
        g.acked += 1;
        if failure.is_some() {
            g.failure = failure;
        }
        drop(g);
        self.shared.1.notify_all();
    }

    fn run(mut self) {
        let mut buf = [0u8; 256];
        let mut cmds = Vec::new();
        loop {
            // Control requests first; while unplugged, block on them.
            loop {
                let c = if self.pty.is_none() {
                    match self.rx.recv_timeout(Duration::from_secs(3600)) {
                        Ok(c) => c,
                        Err(RecvTimeoutError::Timeout) => continue,
                        Err(RecvTimeoutError::Disconnected) => return,
                    }
                } else {
                    match self.rx.try_recv() {
                        Ok(c) => c,
                        Err(mpsc::TryRecvError::Empty) => break,
                        Err(mpsc::TryRecvError::Disconnected) => return,
                    }
                };
                if !self.control(c) {
                    return;
                }
            }
            let Some(pty) = &self.pty else { continue };
            // Wait for host bytes until the next streamed record is due (at most 5 ms, so
            // control requests are served promptly).
            let wait = self
                .next_stream
                .map_or(Duration::from_millis(5), |t| {
                    t.saturating_duration_since(Instant::now())
                })
                .min(Duration::from_millis(5));
            // Rounded up: a record is at most 1 ms late, and the thread never spins.
            let ms = u16::try_from(wait.as_micros().div_ceil(1000)).unwrap_or(5);
            let mut fds = [PollFd::new(pty.master.as_fd(), PollFlags::POLLIN)];
            let readable = poll(&mut fds, ms).is_ok_and(|n| n > 0)
                && fds[0]
                    .revents()
                    .is_some_and(|r| r.contains(PollFlags::POLLIN));
            if readable {
                let n = self.pty.as_mut().map_or(Ok(0), |p| p.master.read(&mut buf));
                match n {
                    Ok(n) if n > 0 => {
                        cmds.clear();
                        self.decoder.push(&buf[..n], &mut cmds);
                        for c in cmds.drain(..) {
                            self.command(c);
                        }
                    }
                    _ => {}
                }
            }
            if let Some(due) = self.next_stream {
                let now = Instant::now();
                if now >= due {
                    self.send_record(b'S');
                    let next = due + self.period;
                    self.next_stream = Some(if next < now { now + self.period } else { next });
                }
            }
        }
    }

    /// Carries out a control request; false to stop the thread.
    fn control(&mut self, c: Control) -> bool {
        match c {
            Control::Inject(bytes) => {
                self.write(&bytes);
                self.ack(None);
            }
            Control::Mute(on) => {
                self.muted = on;
                if on {
                    self.next_stream = None;
                }
                self.stats(|s| {
                    s.muted = on;
                    if on {
                        s.streaming = false;
                    }
                });
                self.ack(None);
            }
            Control::GloveAttached(on) => {
                self.attached = on;
                self.stats(|s| s.attached = on);
                self.ack(None);
            }
            Control::Unplug => {
                self.pty = None;
                self.next_stream = None;
                let _ = std::fs::remove_file(&self.cfg.link);
                self.stats(|s| {
                    s.plugged = false;
                    s.streaming = false;
                    s.device = None;
                });
                self.ack(None);
            }
            Control::Replug => {
                self.pty = None;
                self.next_stream = None;
                self.decoder = CommandDecoder::new();
                match open_pty(&self.cfg.link) {
                    Ok((pty, device)) => {
                        self.pty = Some(pty);
                        self.stats(|s| {
                            s.plugged = true;
                            s.streaming = false;
                            s.device = Some(device);
                            s.plugs += 1;
                        });
                        self.ack(None);
                    }
                    Err(e) => self.ack(Some(e.to_string())),
                }
            }
            Control::Shutdown => return false,
        }
        true
    }

    fn command(&mut self, c: Command) {
        if self.muted {
            return;
        }
        match c {
            Command::Poll => {
                self.stats(|s| s.polls += 1);
                self.send_record(b'G');
                return;
            }
            Command::Stream => {
                self.next_stream = Some(Instant::now());
                self.stats(|s| {
                    s.streaming = true;
                    s.commands.push("S".into());
                });
                return;
            }
            Command::Stop => {
                self.next_stream = None;
                self.stats(|s| {
                    s.streaming = false;
                    s.commands.push("^C".into());
                });
                return;
            }
            Command::Timestamp(on) => {
                self.format.timestamp = on;
                self.stats(|s| {
                    s.timestamp = on;
                    s.commands.push(format!("D {}", u8::from(on)));
                });
            }
            Command::StatusByte(on) => {
                self.format.status = on;
                self.stats(|s| {
                    s.status_byte = on;
                    s.commands.push(format!("U {}", u8::from(on)));
                });
            }
            Command::Period(w1, w2) => {
                let p = period_seconds(w1, w2).max(0.0005);
                self.period = Duration::from_secs_f64(p);
                self.stats(|s| {
                    s.period_s = p;
                    s.commands.push(format!("t {w1} {w2}"));
                });
            }
        }
        // Configuration commands are acknowledged with their letter and 0x00.
        let letter = c.encode().first().copied().unwrap_or(b'?');
        self.write(&[letter, NUL]);
    }

    fn send_record(&mut self, lead: u8) {
        if !self.attached {
            self.write(&ErrorReply::GloveUnplugged.bytes());
            return;
        }
        let frame = self.cfg.frames[self.next_frame % self.cfg.frames.len()];
        self.next_frame += 1;
        let raw: Vec<u8> = match self.cfg.sensors {
            SensorCount::TwentyTwo => frame.to_vec(),
            SensorCount::Eighteen => Sensor::eighteen().map(|s| frame[s.index()]).collect(),
        };
        let Ok(bytes) = encode_record(&self.format, lead, &raw, self.records, 1) else {
            return;
        };
        self.records += 1;
        // Logged before writing, so a host that has a record always finds it in the log.
        let logged: Vec<u8> = raw.iter().map(|b| (*b).clamp(1, 254)).collect();
        let limit = self.cfg.log_limit;
        self.stats(|s| {
            s.records_sent += 1;
            if s.sent.len() < limit {
                s.sent.push(logged);
            }
        });
        self.write(&bytes);
    }

    /// Writes to the host; bytes the pty cannot take right now (nobody reading) are dropped.
    fn write(&mut self, bytes: &[u8]) {
        if let Some(p) = self.pty.as_mut() {
            match p.master.write(bytes) {
                Ok(_) => {}
                Err(e) if e.kind() == ErrorKind::WouldBlock => {}
                Err(_) => {}
            }
        }
    }
}
