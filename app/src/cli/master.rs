//! `taskman master`: the operator's side of the link as a process. Glove samples (the
//! synthetic operator in real time, a recorded trace, a CyberGlove or a gamepad) → the master
//! side ([`MasterSide`]: HandyMan → the master TaskMan state machine) → one command datagram
//! per 40 ms recognition cycle over UDP or the lab's Zenoh network ([`RemoteSlave`], the
//! same bytes either way); acks come back with the slave's state, hold and clock, from which
//! sync, round-trip time, loss and the clock offset are shown.
//!
//! On the lab network the master is bound to one cell: a cell with a master refuses a second
//! unless it takes over (`--take-over`), and the master taken over stops; the slave's
//! liveliness token going is reported at once (`"event": "slave_lost"`).
//!
//! Sync is what the slave acknowledged: with no ack for three cycles the status says "no
//! slave" (nothing ever answered) or "lost" (a slave answered, then stopped). The command
//! fails (non-zero exit) when the session ends with no slave ever answering, or lost.

use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use handyman::glove::Trace;
use handyman::glove::source::{GloveSource, SourcePoll};
use handyman::recognizer::HandymanConfig;
use serde::Serialize;
use tasklib::link::MasterLinkStats;
use tasklib::master::SyncStatus;

use super::args::{RecordArgs, finish_recording};
use super::net::{self, r3};
use super::pair::KeyArgs;
use super::progress::{Progress, Unit};
use super::session::session_trace;
use super::transport::{Transport, TransportArgs};
use crate::master_side::{MasterSide, RemoteSlave, SlaveEndpoint};

/// Arguments of `taskman master`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The slave's address (`--transport udp`).
    #[arg(long, required_if_eq("transport", "udp"))]
    pub connect: Option<String>,
    /// UDP or the lab network, and the cell.
    #[command(flatten)]
    pub net: TransportArgs,
    /// The operator's name, shown to the lab (`taskman lab`) with the cell.
    #[arg(long, default_value = "operator")]
    pub operator: String,
    /// Take the cell over from the master commanding it (that master sees it and stops).
    #[arg(long)]
    pub take_over: bool,
    /// Glove input: `synthetic[:SEED]`, a trace FILE (CSV or VirtualHand),
    /// `cyberglove:/dev/PORT[,option…]` (the `inputs` crate's driver) or `gamepad` (builds
    /// with the `gamepad` feature).
    #[arg(long, default_value = "synthetic")]
    pub input: String,
    /// What the synthetic operator performs: `session` (all 43 gestures) or gesture codes,
    /// comma-separated (`FORM3,GRASP3,3:YTP,3:ZTN,FORM3,STANDBY`).
    #[arg(long, default_value = "session")]
    pub script: String,
    /// The pairing key, or `--insecure`.
    #[command(flatten)]
    pub link_key: KeyArgs,
    /// Glove sample rate of the synthetic operator (Hz).
    #[arg(long, default_value_t = 100.0)]
    pub rate: f64,
    /// Stop after this many seconds (default: when the input ends, plus `--linger`).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Seconds to keep sending the last command after the input ended.
    #[arg(long, default_value_t = 1.0)]
    pub linger: f64,
    /// Print one JSON status line per second and a JSON summary (else text lines).
    #[arg(long)]
    pub json_status: bool,
    /// What the master sends: `task` (the task commands HandyMan and the master recognize)
    /// or `joint` (the glove's calibrated joint angles, one joint frame per tick, for a
    /// `taskman slave --control joint` — the paper's baseline; nothing is recognized).
    #[arg(long, value_enum, default_value_t = workcell::Control::Task)]
    pub control: workcell::Control,
    /// The MCAP recording of this side: glove, HandyMan cycles, master states, the wire
    /// frames sent and received, link stats.
    #[command(flatten)]
    pub record: RecordArgs,
}

#[derive(Debug, Serialize)]
struct Status<'a> {
    event: &'a str,
    t: f64,
    /// Where the slave is (`udp ADDR`, `zenoh LAB/CELL`).
    slave_at: &'a str,
    /// The operator (`--operator`).
    operator: &'a str,
    state: String,
    /// In sync with the slave's last ack.
    sync: bool,
    /// What the master knows of the slave: `in sync`, `out of sync`, `no slave` (nothing
    /// ever answered) or `lost` (answered, then stopped).
    slave: &'static str,
    rtt_p50_ms: Option<f64>,
    rtt_p99_ms: Option<f64>,
    loss: f64,
    clock_offset_ms: Option<f64>,
    clock_offset_error_ms: Option<f64>,
    /// Payload bytes sent per second (UDP payload; add 28 bytes per datagram for IPv4+UDP
    /// headers).
    bytes_per_s: f64,
    bytes_sent: u64,
    /// A live glove's health (`connection: detail`), if the input is one.
    input: Option<String>,
    link: &'a MasterLinkStats,
}

/// Where glove samples come from.
pub enum Input {
    /// A trace (synthetic or a file), released in real time at its sample times.
    Trace(Trace),
    /// A live device on its own clock (seconds since the master started).
    Live(Box<dyn GloveSource>),
}

/// The glove input `input` names; a live one's sample times count from `epoch`.
pub fn open_input(input: &str, script: &str, rate: f64, epoch: Instant) -> anyhow::Result<Input> {
    if let Some(spec) = input.strip_prefix("cyberglove:") {
        let cfg =
            inputs::CyberGloveConfig::parse(spec).with_context(|| format!("--input {input}"))?;
        // The driver re-opens a port that goes away; one that is not there at the start is
        // a wrong path, not a glove to wait for.
        if let Err(e) = std::fs::metadata(&cfg.path) {
            bail!(
                "--input {input}: no serial port at {}: {e} (is the glove plugged in? \
                 `taskman glove-emulator` serves an emulated one)",
                cfg.path.display()
            );
        }
        let glove =
            inputs::CyberGlove::open_at(cfg, epoch).with_context(|| format!("--input {input}"))?;
        return Ok(Input::Live(Box::new(glove)));
    }
    if input == "gamepad" {
        return open_gamepad(rate);
    }
    input_trace(input, script, rate).map(Input::Trace)
}

/// The gamepad, sampled at `rate` Hz through the `inputs` crate's glove mapping.
#[cfg(feature = "gamepad")]
fn open_gamepad(rate: f64) -> anyhow::Result<Input> {
    let pad = inputs::gamepad::GamepadSource::open(inputs::gamepad::MapperConfig::default(), rate)
        .context("--input gamepad")?;
    Ok(Input::Live(Box::new(pad)))
}

/// Without the `gamepad` feature: a clear error.
#[cfg(not(feature = "gamepad"))]
fn open_gamepad(_rate: f64) -> anyhow::Result<Input> {
    bail!(
        "--input gamepad: this taskman was built without the `gamepad` feature \
         (cargo build --features gamepad; needs libudev-dev)"
    )
}

/// The glove trace `input` names.
pub fn input_trace(input: &str, script: &str, rate: f64) -> anyhow::Result<Trace> {
    if input == "synthetic" || input.starts_with("synthetic:") {
        let seed = match input.strip_prefix("synthetic:") {
            Some(s) => s
                .parse()
                .with_context(|| format!("--input {input}: the seed must be an integer"))?,
            None => 1,
        };
        return session_trace(script, seed, rate);
    }
    if input == "gamepad" || input.starts_with("cyberglove:") {
        bail!("--input {input}: a live glove input, not a trace (see `taskman master --help`)");
    }
    super::recognize::load_trace_arg(Path::new(input), None)
        .with_context(|| format!("--input {input}"))
}

/// The one-word status of the slave for status lines and JSON.
fn slave_word(s: SyncStatus) -> &'static str {
    match s {
        SyncStatus::InSync => "in sync",
        SyncStatus::OutOfSync { .. } => "out of sync",
        SyncStatus::NoSlave => "no slave",
        SyncStatus::Lost { .. } => "lost",
    }
}

/// Runs the subcommand; fails when no slave ever answered, or the slave was lost at the end.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let mut input = open_input(&args.input, &args.script, args.rate, start)?;
    let key = args.link_key.resolve()?;
    let mut remote = remote_slave(args, key)?;
    let addr = remote.describe();
    let mut side = MasterSide::new(HandymanConfig::default())?;
    let recorder = args.record.start(
        crate::recorder::unix_now_ns().saturating_sub(start.elapsed().as_nanos() as u64),
        &[
            ("command", "master".into()),
            ("input", args.input.clone()),
            ("clock", "unix time".into()),
        ],
    )?;
    side.set_recorder(recorder.clone());
    remote.set_recorder(recorder.clone());
    let end = match &input {
        Input::Trace(t) => t.samples.last().map_or(0.0, |s| s.t) + args.linger.max(0.0),
        Input::Live(_) => f64::INFINITY,
    };
    let mut stop_at = args.duration.unwrap_or(end);
    let mut progress = stop_at
        .is_finite()
        .then(|| Progress::new("master session", stop_at, Unit::Seconds));
    let mut input_done = false;
    let joint = args.control == workcell::Control::Joint;
    let mut last_joint: Option<[f32; tasklib::link::JOINT_ANGLES]> = None;
    let cycle = Duration::from_secs_f64(HandymanConfig::default().cycle_s);
    let tick = Duration::from_secs_f64(1.0 / args.rate.clamp(1.0, 1000.0));
    let secs = |i: Instant| i.duration_since(start).as_secs_f64();
    let mut next = 0usize;
    let mut live = Vec::new();
    // The raw reading of each of `live`, where the source has them (a CyberGlove's bytes).
    let mut live_raw = Vec::new();
    let mut next_tick = start;
    let mut next_status = start + Duration::from_secs(1);
    let mut last_send = start;
    let mut next_lab = start;
    let mut slave_seen = false;
    let mut slave_lost_at: Option<f64> = None;
    let print = |event: &str, remote: &RemoteSlave, side: &MasterSide, t: f64, input: &Input| {
        let stats = remote.stats(side.master());
        let bytes = remote.bytes_sent();
        let s = Status {
            event,
            t: r3(t),
            slave_at: &addr,
            operator: &args.operator,
            state: side.master().state().label(),
            sync: stats.sync.is_in_sync(),
            slave: slave_word(stats.sync),
            rtt_p50_ms: stats.rtt_p50.map(|x| r3(x * 1e3)),
            rtt_p99_ms: stats.rtt_p99.map(|x| r3(x * 1e3)),
            loss: r3(stats.loss),
            clock_offset_ms: stats.clock_offset.map(|x| r3(x * 1e3)),
            clock_offset_error_ms: stats.clock_offset_error.map(|x| r3(x * 1e3)),
            bytes_per_s: r3(bytes as f64 / t.max(1e-9)),
            bytes_sent: bytes,
            input: match input {
                Input::Live(src) => {
                    let h = src.health();
                    Some(format!("{}: {}", h.connection, h.detail))
                }
                Input::Trace(_) => None,
            },
            link: &stats,
        };
        if event == "lab" {
            if let Ok(j) = serde_json::to_vec(&s) {
                remote.publish_status(&j);
            }
            return Ok(());
        }
        if args.json_status {
            net::json_line(&s)
        } else {
            net::text_line(&format!(
                "t {:.1} s  {}  slave: {}  rtt p50 {} ms p99 {} ms  loss {:.1} %  offset {} ms  {:.0} B/s{}",
                s.t,
                s.state,
                stats.sync,
                s.rtt_p50_ms
                    .map_or_else(|| "-".into(), |x| format!("{x:.2}")),
                s.rtt_p99_ms
                    .map_or_else(|| "-".into(), |x| format!("{x:.2}")),
                s.loss * 100.0,
                s.clock_offset_ms
                    .map_or_else(|| "-".into(), |x| format!("{x:.2}")),
                s.bytes_per_s,
                if stats.slave_hold {
                    "  SLAVE HOLDS"
                } else {
                    ""
                },
            ))
        }
    };
    loop {
        let now = Instant::now();
        let t = secs(now);
        if t >= stop_at {
            break;
        }
        if now >= next_tick {
            // Glove samples due by now, in real time.
            let mut sent = false;
            match &mut input {
                // Every sample due goes in, but one command goes out for them: after a stall
                // (the process stopped, a busy machine) the master sends where it is now,
                // never a backlog.
                // Joint space: the newest sample due goes out as this tick's joint frame, the
                // last one again once the trace ended (the slave holds without frames).
                Input::Trace(trace) if joint => {
                    let due = trace.samples[next..].partition_point(|s| s.t <= t);
                    if let Some(r) = &recorder {
                        let at = secs(Instant::now());
                        trace.samples[next..next + due]
                            .iter()
                            .for_each(|s| r.glove(s, at, None));
                    }
                    next += due;
                    if let Some(s) = trace.samples[..next].last() {
                        sent |= remote.send_joint(&s.values, t) > 0;
                    }
                    input_done = next >= trace.samples.len();
                }
                Input::Trace(trace) => {
                    let due = trace.samples[next..].partition_point(|s| s.t <= t);
                    if due > 0 {
                        let batch = &trace.samples[next..next + due];
                        sent |= !side
                            .push_batch(batch, secs(Instant::now()), &mut remote, None)?
                            .is_empty();
                        next += due;
                    }
                    input_done = next >= trace.samples.len();
                }
                Input::Live(src) => loop {
                    match src.poll() {
                        Ok(SourcePoll::Sample(s)) => {
                            live.push(s);
                            live_raw.push(src.last_raw().map(<[u8]>::to_vec));
                        }
                        Ok(SourcePoll::Pending) => break,
                        Ok(SourcePoll::Finished) => {
                            if !input_done {
                                input_done = true;
                                stop_at = stop_at.min(t + args.linger.max(0.0));
                            }
                            break;
                        }
                        // The driver reconnects by itself; meanwhile the glove is gone: the
                        // master holds (a lost glove releases nothing).
                        Err(_) => {
                            side.input_lost();
                            break;
                        }
                    }
                },
            }
            if joint {
                // Nothing is recognized in joint space; the recording keeps the glove.
                if let Some(r) = &recorder {
                    let at = secs(Instant::now());
                    for (s, raw) in live.iter().zip(&live_raw) {
                        r.glove(s, at, raw.as_deref());
                    }
                }
                if let Some(s) = live.last() {
                    last_joint = Some(s.values);
                }
                live.clear();
                live_raw.clear();
                if let Some(a) = &last_joint {
                    sent |= remote.send_joint(a, t) > 0;
                }
            }
            if !live.is_empty() {
                // A bad sample (time going back after a reconnect) ends the batch; the rest of
                // this tick's samples are skipped.
                let at = secs(Instant::now());
                if let Ok(c) = side.push_batch_raw(&live, &live_raw, at, &mut remote, None) {
                    sent |= !c.is_empty();
                }
                live.clear();
                live_raw.clear();
            }
            if sent {
                last_send = Instant::now();
            }
            // After the input ended: keep the last command flowing at the cycle rate.
            if !joint && input_done && now.duration_since(last_send) >= cycle {
                side.resend(t, &mut remote, None);
                last_send = now;
            }
            next_tick += tick;
            if next_tick <= Instant::now() {
                // Skip the missed ticks but stay on the grid (a fixed phase).
                while next_tick <= Instant::now() {
                    next_tick += tick;
                }
            }
            continue;
        }
        if now >= next_status {
            match &mut progress {
                Some(p) => {
                    p.update(t, "");
                    p.suspend(|| print("status", &remote, &side, t, &input))?;
                }
                None => print("status", &remote, &side, t, &input)?,
            }
            next_status += Duration::from_secs(1);
        }
        if remote.wait(next_tick.min(next_status))? {
            side.poll(secs(Instant::now()), &mut remote);
        }
        // The lab network: the slave's token, a take-over, the status for `taskman lab`.
        match remote.carrier().peer_alive() {
            Some(true) => slave_seen = true,
            Some(false) if slave_seen && slave_lost_at.is_none() => {
                let t = secs(Instant::now());
                slave_lost_at = Some(t);
                let line = serde_json::json!({"event": "slave_lost", "t": r3(t), "slave_at": addr});
                if args.json_status {
                    net::json_line(&line)?;
                } else {
                    net::text_line(&format!(
                        "t {t:.3} s  the slave of {addr} is gone (its liveliness token was withdrawn)"
                    ))?;
                }
            }
            _ => {}
        }
        if let Some(by) = remote.carrier().taken_over() {
            let t = secs(Instant::now());
            if args.json_status {
                net::json_line(&serde_json::json!({"event": "taken_over", "t": r3(t), "by": by}))?;
            }
            finish_recording(recorder.as_ref())?;
            bail!("{addr} was taken over by operator {by}: this master stopped commanding");
        }
        if args.net.transport == Transport::Zenoh && now >= next_lab {
            print("lab", &remote, &side, t, &input)?;
            next_lab += Duration::from_millis(200);
        }
    }
    side.poll(secs(Instant::now()), &mut remote);
    if let Some(mut p) = progress {
        p.update(stop_at, "");
        p.finish();
    }
    print("done", &remote, &side, secs(Instant::now()), &input)?;
    finish_recording(recorder.as_ref())?;
    // A live glove that is not there at the end (never connected, or lost) made the master
    // hold: the session did not do what it was run for.
    if let Input::Live(src) = &input {
        let h = src.health();
        if h.connection != handyman::glove::source::Connection::Connected {
            bail!(
                "--input {}: the glove was {} at the end of the session, so the master held \
                 ({})",
                args.input,
                h.connection,
                h.detail
            );
        }
    }
    if joint {
        // Joint frames bypass the master state machine: the link's own counts tell.
        let stats = remote.stats(side.master());
        if stats.acks == 0 {
            bail!(
                "the slave at {addr} acknowledged none of the {} joint frames sent: is it running \
                 `taskman slave --control joint`, with the same pairing key? (a task-space slave \
                 drops joint frames as wrong_control)",
                stats.sent
            );
        }
    }
    match side.sync() {
        SyncStatus::NoSlave if args.net.transport == Transport::Zenoh => bail!(
            "no slave answered in {addr}: is `taskman slave --transport zenoh --lab {} --cell {}` running on the same lab network, with the same pairing key (--key) or both --insecure?",
            args.net.lab.lab,
            args.net.cell
        ),
        SyncStatus::NoSlave => bail!(
            "no slave answered at {addr}: is `taskman slave --listen {}` running, with the same pairing key (--key) or both --insecure?",
            args.connect.as_deref().unwrap_or("ADDR")
        ),
        _ if slave_lost_at.is_some() => bail!(
            "the slave of {addr} went during the session (its liveliness token was withdrawn at t {:.3} s)",
            slave_lost_at.unwrap_or_default()
        ),
        SyncStatus::Lost { cycles } => bail!(
            "the slave at {addr} stopped answering ({cycles} commands without an ack at the end)"
        ),
        _ => Ok(()),
    }
}

/// The master's end of the link: UDP to `--connect`, or the cell on the lab network.
fn remote_slave(args: &Args, key: Option<tasklib::link::LinkKey>) -> anyhow::Result<RemoteSlave> {
    match args.net.transport {
        Transport::Udp => {
            let Some(connect) = &args.connect else {
                bail!("--transport udp needs --connect ADDR:PORT (the slave's address)");
            };
            let addr = net::resolve(connect, "--connect")?;
            RemoteSlave::connect(addr, key).context("--connect")
        }
        Transport::Zenoh => zenoh_slave(args, key),
    }
}

#[cfg(feature = "zenoh")]
fn zenoh_slave(args: &Args, key: Option<tasklib::link::LinkKey>) -> anyhow::Result<RemoteSlave> {
    let carrier = args.net.master(&args.operator, args.take_over)?;
    Ok(RemoteSlave::over(Box::new(carrier), key))
}

#[cfg(not(feature = "zenoh"))]
fn zenoh_slave(_args: &Args, _key: Option<tasklib::link::LinkKey>) -> anyhow::Result<RemoteSlave> {
    Err(super::transport::no_zenoh())
}
