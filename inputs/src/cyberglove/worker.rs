//! The driver's background thread: open, configure, read, decode, calibrate, reconnect.

use std::io::{ErrorKind, Read, Write};
use std::sync::mpsc::{SyncSender, TrySendError};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use handyman::glove::sample::GloveSample;
use serialport::{ClearBuffer, DataBits, FlowControl, Parity, SerialPort, StopBits};

use crate::cyberglove::config::{CyberGloveConfig, GloveMode};
use crate::cyberglove::{GloveLink, GloveStatus};
use crate::protocol::{self, BAUD, Command, Decoder, ErrorReply, Frame, NUL};

/// State shared between the driver handle and its thread.
#[derive(Debug, Default)]
pub(crate) struct Shared {
    pub(crate) status: GloveStatus,
    pub(crate) stop: bool,
}

/// The shared state and the condition variable signalled on every change.
pub(crate) type SharedRef = Arc<(Mutex<Shared>, Condvar)>;

/// Locks the shared state (a poisoned lock still holds consistent counters).
pub(crate) fn lock(shared: &SharedRef) -> MutexGuard<'_, Shared> {
    shared.0.lock().unwrap_or_else(|e| e.into_inner())
}

fn update(shared: &SharedRef, f: impl FnOnce(&mut GloveStatus)) {
    f(&mut lock(shared).status);
    shared.1.notify_all();
}

fn stopped(shared: &SharedRef) -> bool {
    lock(shared).stop
}

/// Waits up to `d` for a stop request; true when stopping.
fn wait_stop(shared: &SharedRef, d: Duration) -> bool {
    let deadline = Instant::now() + d;
    let mut g = lock(shared);
    while !g.stop {
        let now = Instant::now();
        if now >= deadline {
            return false;
        }
        g = shared
            .1
            .wait_timeout(g, deadline - now)
            .map(|(g, _)| g)
            .unwrap_or_else(|e| e.into_inner().0);
    }
    true
}

/// A calibrated sample with the record bytes it came from, as the driver thread hands it over.
pub(crate) type Reading = (GloveSample, Vec<u8>);

/// Runs until a stop request: opens the port, runs a session, and after a loss waits with
/// exponential backoff before re-opening.
pub(crate) fn run(
    cfg: &CyberGloveConfig,
    shared: &SharedRef,
    tx: &SyncSender<Reading>,
    start: Instant,
) {
    let mut backoff = cfg.backoff_min;
    let mut ever_connected = false;
    let mut last_t = f64::NEG_INFINITY;
    loop {
        if stopped(shared) {
            return;
        }
        // While retrying after a loss the status keeps saying why it was lost.
        update(shared, |s| {
            if !matches!(s.link, GloveLink::Disconnected(_)) {
                s.link = GloveLink::Connecting;
            }
        });
        let timeout =
            Duration::from_secs_f64(cfg.period_s.min(0.010)).max(Duration::from_millis(1));
        let opened = serialport::new(cfg.path.to_string_lossy(), BAUD)
            .data_bits(DataBits::Eight)
            .parity(Parity::None)
            .stop_bits(StopBits::One)
            .flow_control(FlowControl::None)
            .timeout(timeout)
            .open();
        match opened {
            Ok(port) => {
                if ever_connected {
                    update(shared, |s| s.reconnects += 1);
                }
                ever_connected = true;
                backoff = cfg.backoff_min;
                let mut session = Session {
                    cfg,
                    port,
                    decoder: Decoder::new(cfg.record_format()),
                    shared,
                    tx,
                    start,
                    last_t: &mut last_t,
                    frames: Vec::new(),
                    outstanding: None,
                    garbage_base: lock(shared).status.garbage_bytes,
                    malformed_seen: 0,
                };
                match session.run() {
                    None => return,
                    Some(reason) => update(shared, |s| {
                        s.read_errors += 1;
                        s.last_error = Some(reason.clone());
                        s.link = GloveLink::Disconnected(reason);
                    }),
                }
            }
            Err(e) => update(shared, |s| {
                s.open_failures += 1;
                s.link =
                    GloveLink::Disconnected(format!("cannot open {}: {e}", cfg.path.display()));
            }),
        }
        if wait_stop(shared, backoff) {
            return;
        }
        backoff = (backoff * 2).min(cfg.backoff_max);
    }
}

/// One open port.
struct Session<'a> {
    cfg: &'a CyberGloveConfig,
    port: Box<dyn SerialPort>,
    decoder: Decoder,
    shared: &'a SharedRef,
    tx: &'a SyncSender<Reading>,
    start: Instant,
    last_t: &'a mut f64,
    frames: Vec<Frame>,
    /// Poll mode: when the outstanding `G` was sent.
    outstanding: Option<Instant>,
    garbage_base: u64,
    /// Malformed records of this session's decoder already counted.
    malformed_seen: u64,
}

impl Session<'_> {
    /// Runs until a stop request (`None`) or the glove is lost (`Some(reason)`).
    fn run(&mut self) -> Option<String> {
        if let Err(reason) = self.configure() {
            return Some(reason);
        }
        let running = match self.cfg.mode {
            GloveMode::Stream => GloveLink::Streaming,
            GloveMode::Poll => GloveLink::Connected,
        };
        if self.cfg.mode == GloveMode::Stream
            && let Err(reason) = self.send(Command::Stream)
        {
            return Some(reason);
        }
        update(self.shared, |s| s.link = running.clone());
        let period = Duration::from_secs_f64(self.cfg.period_s);
        let mut next_poll = Instant::now();
        let mut last_rx = Instant::now();
        let mut buf = [0u8; 512];
        loop {
            if stopped(self.shared) {
                let _ = self.port.write_all(&Command::Stop.encode());
                return None;
            }
            let now = Instant::now();
            if self.cfg.mode == GloveMode::Poll {
                if let Some(sent) = self.outstanding
                    && now - sent > self.cfg.reply_timeout
                {
                    self.outstanding = None;
                    update(self.shared, |s| s.poll_timeouts += 1);
                }
                if self.outstanding.is_none() && now >= next_poll {
                    if let Err(reason) = self.send(Command::Poll) {
                        return Some(reason);
                    }
                    self.outstanding = Some(now);
                    next_poll = (next_poll + period).max(now);
                }
            }
            match self.port.read(&mut buf) {
                Ok(0) => return Some("the serial port was closed".into()),
                Ok(n) => {
                    last_rx = Instant::now();
                    self.handle(&buf[..n], &running);
                }
                Err(e) if e.kind() == ErrorKind::TimedOut || e.kind() == ErrorKind::Interrupted => {
                    if last_rx.elapsed() > self.cfg.silence_timeout {
                        return Some(format!(
                            "no data from the glove for {:.1} s",
                            last_rx.elapsed().as_secs_f64()
                        ));
                    }
                }
                Err(e) => return Some(format!("read error (glove unplugged?): {e}")),
            }
        }
    }

    fn send(&mut self, c: Command) -> Result<(), String> {
        self.port
            .write_all(&c.encode())
            .and_then(|()| self.port.flush())
            .map_err(|e| format!("write error (glove unplugged?): {e}"))
    }

    /// Stops any stream, discards stale input, then sets timestamp, status byte and period.
    fn configure(&mut self) -> Result<(), String> {
        self.send(Command::Stop)?;
        let _ = self.port.clear(ClearBuffer::Input);
        let (w1, w2) = protocol::period_words(self.cfg.period_s).map_err(|e| e.to_string())?;
        for c in [
            Command::Timestamp(self.cfg.timestamp),
            Command::StatusByte(self.cfg.status_byte),
            Command::Period(w1, w2),
        ] {
            self.send(c)?;
            self.await_reply(c)?;
        }
        Ok(())
    }

    /// Reads a command's reply up to its 0x00; an error reply or a silent glove is noted but
    /// not fatal (the record stream decides whether the glove is there).
    fn await_reply(&mut self, c: Command) -> Result<(), String> {
        let deadline = Instant::now() + self.cfg.reply_timeout;
        let mut reply = Vec::new();
        let mut b = [0u8; 64];
        while Instant::now() < deadline {
            match self.port.read(&mut b) {
                Ok(0) => return Err("the serial port was closed".into()),
                Ok(n) => {
                    reply.extend_from_slice(&b[..n]);
                    if let Some(e) = reply
                        .windows(2)
                        .find_map(|w| (w[0] == b'e').then_some(w[1]))
                        .and_then(|code| match code {
                            b's' => Some(ErrorReply::Sampling),
                            b'g' => Some(ErrorReply::GloveUnplugged),
                            _ => None,
                        })
                    {
                        update(self.shared, |s| {
                            s.error_replies += 1;
                            s.last_error = Some(format!("reply to {c}: {}", e.describe()));
                        });
                        return Ok(());
                    }
                    if reply.contains(&NUL) {
                        return Ok(());
                    }
                }
                Err(e) if e.kind() == ErrorKind::TimedOut || e.kind() == ErrorKind::Interrupted => {
                }
                Err(e) => return Err(format!("read error (glove unplugged?): {e}")),
            }
        }
        update(self.shared, |s| {
            s.last_error = Some(format!(
                "no reply to {c} within {} ms",
                self.cfg.reply_timeout.as_millis()
            ));
        });
        Ok(())
    }

    fn handle(&mut self, bytes: &[u8], running: &GloveLink) {
        self.frames.clear();
        self.decoder.push(bytes, &mut self.frames);
        let now = self.start.elapsed().as_secs_f64();
        let records = self
            .frames
            .iter()
            .filter(|f| matches!(f, Frame::Record(_)))
            .count();
        let mut k = 0;
        let mut g = lock(self.shared);
        let s = &mut g.status;
        s.garbage_bytes = self.garbage_base + self.decoder.garbage();
        let malformed = self.decoder.malformed();
        if malformed > self.malformed_seen {
            s.bad_records += malformed - self.malformed_seen;
            self.malformed_seen = malformed;
            s.last_error = self.decoder.last_malformed().map(str::to_string);
        }
        for f in &self.frames {
            self.outstanding = None;
            match f {
                Frame::Record(r) => {
                    // Records that arrived together were sent one period apart.
                    let back = (records - 1 - k) as f64 * self.cfg.period_s;
                    k += 1;
                    let t = (now - back).max(*self.last_t + 1e-6);
                    match self.cfg.calibration.apply_bytes(t, &r.raw) {
                        Ok(sample) => {
                            *self.last_t = t;
                            s.records += 1;
                            s.last_status_byte = r.status;
                            s.last_timestamp = r.timestamp;
                            if matches!(s.link, GloveLink::Disconnected(_)) {
                                s.link = running.clone();
                            }
                            match self.tx.try_send((sample, r.raw.clone())) {
                                Ok(()) => {}
                                Err(TrySendError::Full(_)) => s.dropped += 1,
                                Err(TrySendError::Disconnected(_)) => {}
                            }
                        }
                        Err(e) => {
                            s.bad_records += 1;
                            s.last_error = Some(e.to_string());
                        }
                    }
                }
                Frame::Error(e) => {
                    s.error_replies += 1;
                    s.last_error = Some(e.describe().to_string());
                    if *e == ErrorReply::GloveUnplugged {
                        s.link = GloveLink::Disconnected(e.describe().to_string());
                    }
                }
            }
        }
        drop(g);
        self.shared.1.notify_all();
    }
}
