//! `taskman bench link`: the link's cost and latency on loopback, measured in one process
//! with two threads and real UDP sockets in real time. The master thread releases the
//! synthetic operator's glove samples at their sample times into HandyMan + the master and
//! sends each cycle's command datagram; the slave thread runs the slave link, the DLR/HIT
//! adapter and the simulated hand at 100 Hz. Latency is measured from the glove sample that
//! completed a recognition cycle to the slave's first joint targets built from that cycle's
//! command (one clock: both threads share it).
//!
//! `--transport zenoh` carries the same datagrams over two Zenoh sessions on loopback TCP
//! (the slave's listening, the master's connected; feature `zenoh`), `--transport both` runs
//! UDP then Zenoh in one run; `--zenoh-relay` passes Zenoh's TCP stream through a relay here
//! that counts its bytes (Zenoh's framing, TCP payload), at the cost of one more hop.

use std::collections::HashMap;
use std::sync::mpsc;
use std::time::{Duration, Instant};

use anyhow::Context;
use handyman::recognizer::HandymanConfig;
use serde::Serialize;
use tasklib::link::{LinkKey, SlaveEvent, SlaveLinkConfig};
use workcell::{CONTROL_PERIOD, Workcell, WorkcellConfig};

use super::net::{self, r3};
use super::progress::{Progress, Unit};
use super::session;
use crate::carrier::{Carrier, UdpCarrier};
use crate::master_side::{MasterSide, RemoteSlave, SlaveEndpoint};
use crate::slave_side::SlaveSide;

/// IPv4 + UDP header bytes per datagram.
const IP_UDP: u64 = 28;

/// Arguments of `taskman bench link`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// What the synthetic operator performs (see `taskman master --script`).
    #[arg(long, default_value = session::ACCEPTANCE_SCRIPT)]
    pub script: String,
    /// Operator seed.
    #[arg(long, default_value_t = 3)]
    pub seed: u64,
    /// Use a pairing key (a fresh random one) instead of the `--insecure` public key; the
    /// datagrams are the same size either way.
    #[arg(long)]
    pub keyed: bool,
    /// Offset of the slave's 10 ms control ticks from the glove's sample instants (ms): the
    /// wait for the next tick is most of the latency; 5 is the average phase, ~0 the best
    /// and ~10 the worst.
    #[arg(long, default_value_t = 5.0)]
    pub phase_ms: f64,
    /// Print one JSON object (one per transport).
    #[arg(long)]
    pub json: bool,
    /// The carrier: `udp`, `zenoh` (feature `zenoh`) or `both` (UDP, then Zenoh).
    #[arg(long, value_enum, default_value_t = BenchTransport::Udp)]
    pub transport: BenchTransport,
    /// Pass Zenoh's TCP stream through a counting relay (its bytes on the wire, one more hop).
    #[arg(long)]
    pub zenoh_relay: bool,
}

/// What `taskman bench link` carries the datagrams over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BenchTransport {
    /// UDP on loopback.
    Udp,
    /// Two Zenoh sessions on loopback TCP.
    Zenoh,
    /// UDP, then Zenoh.
    Both,
}

#[derive(Debug, Serialize)]
struct Report {
    transport: &'static str,
    /// Zenoh's TCP payload bytes both ways per command (framing, keep-alives and declarations
    /// included), counted by the relay (`--zenoh-relay`).
    zenoh_tcp_bytes_per_command: Option<f64>,
    keyed: bool,
    phase_ms: f64,
    seconds: f64,
    commands: u64,
    command_payload_bytes: u64,
    ack_payload_bytes: u64,
    command_payload_bytes_per_s: f64,
    ack_payload_bytes_per_s: f64,
    /// Both directions with IPv4 + UDP headers (28 bytes per datagram).
    wire_bytes_per_s: f64,
    /// 15 joint angles as f32 at the same command rate, payload only.
    joint_stream_bytes_per_s: f64,
    latency_samples: usize,
    latency_p50_ms: Option<f64>,
    latency_p99_ms: Option<f64>,
    latency_max_ms: Option<f64>,
    /// Glove sample → the command applied by the slave's state machine (before the wait for
    /// the next control tick).
    applied_p50_ms: Option<f64>,
    applied_p99_ms: Option<f64>,
    rtt_p50_ms: Option<f64>,
    rtt_p99_ms: Option<f64>,
    slave_overruns: u64,
    /// Wall time of one slave control cycle (adapter + 10 ms of physics).
    slave_cycle_p50_ms: Option<f64>,
    slave_cycle_p99_ms: Option<f64>,
}

fn quantile(v: &mut [f64], p: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let rank = (p * v.len() as f64).ceil() as usize;
    Some(v[rank.saturating_sub(1).min(v.len() - 1)])
}

/// Runs the benchmark.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let runs: &[&'static str] = match args.transport {
        BenchTransport::Udp => &["udp"],
        BenchTransport::Zenoh => &["zenoh"],
        BenchTransport::Both => &["udp", "zenoh"],
    };
    for &t in runs {
        let (master, slave, counted) = carriers(t, args.zenoh_relay)?;
        let mut report = run_once(args, master, slave)?;
        report.transport = t;
        if let Some(c) = counted {
            report.zenoh_tcp_bytes_per_command =
                Some(r3(c.load(std::sync::atomic::Ordering::Relaxed) as f64
                    / report.commands.max(1) as f64));
        }
        if args.json {
            net::json_line(&report)?;
        } else {
            net::text_line(&report.text())?;
        }
    }
    Ok(())
}

type Counter = std::sync::Arc<std::sync::atomic::AtomicU64>;

/// The master's carrier, the slave's, and the relay's byte count.
type Carriers = (Box<dyn Carrier>, Box<dyn Carrier>, Option<Counter>);

/// The master's and the slave's carriers of transport `t`, and the relay's byte count.
fn carriers(t: &str, relay: bool) -> anyhow::Result<Carriers> {
    if t == "udp" {
        let slave = UdpCarrier::listen(([127, 0, 0, 1], 0).into())?;
        let master = UdpCarrier::connect(slave.local_addr()?)?;
        return Ok((Box::new(master), Box::new(slave), None));
    }
    zenoh_carriers(relay)
}

#[cfg(not(feature = "zenoh"))]
fn zenoh_carriers(_relay: bool) -> anyhow::Result<Carriers> {
    Err(super::transport::no_zenoh())
}

#[cfg(feature = "zenoh")]
fn zenoh_carriers(relay: bool) -> anyhow::Result<Carriers> {
    use crate::carrier::zenoh::{ZenohMaster, ZenohSlave};
    let port = free_port()?;
    let listen = format!("tcp/127.0.0.1:{port}");
    let slave_lab = lab::Lab::open(&lab::LabConfig {
        listen: vec![listen],
        ..lab::LabConfig::new("bench")
    })?;
    let slave = lab::SlaveCarrier::open(&slave_lab, "bench")?;
    let (connect, counted) = if relay {
        let (p, c) = super::bench_relay::start(port)?;
        (p, Some(c))
    } else {
        (port, None)
    };
    let master_lab = lab::Lab::open(&lab::LabConfig {
        connect: vec![format!("tcp/127.0.0.1:{connect}")],
        ..lab::LabConfig::new("bench")
    })?;
    let master =
        lab::MasterCarrier::open(&master_lab, "bench", "bench", false, super::transport::ASK)?;
    // The slave's subscription reaches the master's session before the run starts.
    let until = Instant::now() + Duration::from_secs(5);
    let mut master = ZenohMaster::new(master);
    while master.peer_alive() != Some(true) && Instant::now() < until {
        std::thread::sleep(Duration::from_millis(5));
    }
    Ok((Box::new(master), Box::new(ZenohSlave::new(slave)), counted))
}

/// A free loopback TCP port.
#[cfg(feature = "zenoh")]
fn free_port() -> std::io::Result<u16> {
    Ok(std::net::TcpListener::bind("127.0.0.1:0")?
        .local_addr()?
        .port())
}

/// One run over the carriers given.
fn run_once(
    args: &Args,
    master_carrier: Box<dyn Carrier>,
    mut slave_carrier: Box<dyn Carrier>,
) -> anyhow::Result<Report> {
    let trace = session::session_trace(&args.script, args.seed, 100.0)?;
    let key = args.keyed.then(LinkKey::generate).transpose()?;
    let end = trace.samples.last().map_or(0.0, |s| s.t) + 1.0;
    let (tx_lat, rx_lat) = mpsc::channel::<(u64, Instant)>();
    let (tx_rx, rx_rx) = mpsc::channel::<(u64, Instant)>();
    let start = Instant::now();
    let secs = move |i: Instant| i.duration_since(start).as_secs_f64();
    let slave_key = key.clone();
    if !(args.phase_ms.is_finite() && (0.0..10.0).contains(&args.phase_ms)) {
        anyhow::bail!("--phase-ms {}: must be in [0, 10)", args.phase_ms);
    }
    let phase = Duration::from_secs_f64(args.phase_ms * 1e-3);
    let slave = std::thread::spawn(move || -> anyhow::Result<(u64, u64, Vec<f64>)> {
        let mut side = SlaveSide::new(
            Workcell::new(WorkcellConfig::default())?,
            SlaveLinkConfig {
                key: slave_key,
                ..SlaveLinkConfig::default()
            },
        );
        let period = Duration::from_secs_f64(CONTROL_PERIOD);
        let mut next_tick = start + period + phase;
        let mut pending: Vec<u64> = Vec::new();
        let mut cycle_ms: Vec<f64> = Vec::new();
        let (mut ack_bytes, mut overruns) = (0u64, 0u64);
        let mut buf = [0u8; 256];
        while secs(Instant::now()) < end + 0.5 {
            if Instant::now() >= next_tick {
                let began = Instant::now();
                // An adapter error is kept by the workcell; the joint targets went out either way.
                let _ = side.control(secs(began));
                let at = Instant::now();
                cycle_ms.push(at.duration_since(began).as_secs_f64() * 1e3);
                for seq in pending.drain(..) {
                    let _ = tx_lat.send((seq, at));
                }
                next_tick += period;
                if next_tick <= Instant::now() {
                    overruns += 1;
                    // Skip the missed ticks but stay on the grid (a fixed phase).
                    while next_tick <= Instant::now() {
                        next_tick += period;
                    }
                }
                continue;
            }
            if let Some((n, from)) = slave_carrier.recv(&mut buf, Some(next_tick))? {
                let t = secs(Instant::now());
                let r = side.receive(&buf[..n], t);
                if let SlaveEvent::Applied { seq, .. } = r.event {
                    pending.push(u64::from(seq));
                    let _ = tx_rx.send((u64::from(seq), Instant::now()));
                }
                if let Some(reply) = r.reply {
                    slave_carrier.send(&reply, Some(&from))?;
                    ack_bytes += reply.len() as u64;
                }
            }
        }
        Ok((ack_bytes, overruns, cycle_ms))
    });

    let mut side = MasterSide::new(HandymanConfig::default())?;
    let mut remote = RemoteSlave::over(master_carrier, key);
    let mut sample_at: HashMap<u64, Instant> = HashMap::new();
    let mut progress = Progress::new("bench link", end, Unit::Seconds);
    for s in &trace.samples {
        progress.update(s.t, "");
        let due = start + Duration::from_secs_f64(s.t);
        // Take acks until the sample is due.
        while remote.wait(due)? {
            side.poll(secs(Instant::now()), &mut remote);
        }
        let sampled = Instant::now();
        let first = u64::from(remote.next_seq());
        let sent = side.push(s, secs(sampled), &mut remote, None)?.len() as u64;
        for seq in first..first + sent {
            sample_at.insert(seq, sampled);
        }
    }
    progress.update(end, "");
    progress.finish();
    let commands = side.commands();
    let bytes = remote.bytes_sent();
    let (ack_bytes, overruns, mut cycle_ms) = slave
        .join()
        .map_err(|_| anyhow::anyhow!("the slave thread panicked"))?
        .context("slave thread")?;
    let since_sample = |(seq, at): (u64, Instant)| {
        sample_at
            .get(&seq)
            .map(|s| at.saturating_duration_since(*s).as_secs_f64() * 1e3)
    };
    let mut lat: Vec<f64> = rx_lat.try_iter().filter_map(since_sample).collect();
    let mut transport: Vec<f64> = rx_rx.try_iter().filter_map(since_sample).collect();
    let secs_run = trace.samples.last().map_or(1.0, |s| s.t).max(1e-9);
    let stats = remote.stats(side.master());
    let report = Report {
        transport: "udp",
        zenoh_tcp_bytes_per_command: None,
        keyed: args.keyed,
        phase_ms: args.phase_ms,
        seconds: r3(secs_run),
        commands,
        command_payload_bytes: bytes / commands.max(1),
        ack_payload_bytes: ack_bytes / commands.max(1),
        command_payload_bytes_per_s: r3(bytes as f64 / secs_run),
        ack_payload_bytes_per_s: r3(ack_bytes as f64 / secs_run),
        wire_bytes_per_s: r3((bytes + ack_bytes + 2 * IP_UDP * commands) as f64 / secs_run),
        joint_stream_bytes_per_s: r3(commands as f64 * 60.0 / secs_run),
        latency_samples: lat.len(),
        latency_p50_ms: quantile(&mut lat, 0.5).map(r3),
        latency_p99_ms: quantile(&mut lat, 0.99).map(r3),
        latency_max_ms: quantile(&mut lat, 1.0).map(r3),
        applied_p50_ms: quantile(&mut transport, 0.5).map(r3),
        applied_p99_ms: quantile(&mut transport, 0.99).map(r3),
        rtt_p50_ms: stats.rtt_p50.map(|x| r3(x * 1e3)),
        rtt_p99_ms: stats.rtt_p99.map(|x| r3(x * 1e3)),
        slave_overruns: overruns,
        slave_cycle_p50_ms: quantile(&mut cycle_ms, 0.5).map(r3),
        slave_cycle_p99_ms: quantile(&mut cycle_ms, 0.99).map(r3),
    };
    Ok(report)
}

impl Report {
    /// The report in sentences (what `bench link` prints without `--json`).
    fn text(&self) -> String {
        let ms = |v: Option<f64>| v.map_or_else(|| "-".to_string(), |x| format!("{x:.2} ms"));
        [
            format!(
                "{}: {} commands in {:.1} s over loopback ({}; slave ticks {:.1} ms after the \
                 glove samples){}",
                self.transport,
                self.commands,
                self.seconds,
                if self.keyed { "keyed" } else { "unkeyed" },
                self.phase_ms,
                self.zenoh_tcp_bytes_per_command
                    .map_or_else(String::new, |b| format!(
                        "; Zenoh's TCP stream: {b:.1} bytes per command both ways, framing included"
                    ))
            ),
            format!(
                "payload: {} bytes per command, {} per ack; {:.0} B/s of commands, {:.0} B/s of \
                 acks, {:.0} B/s on the wire with IPv4 + UDP headers (15 joint angles as f32 \
                 would be {:.0} B/s)",
                self.command_payload_bytes,
                self.ack_payload_bytes,
                self.command_payload_bytes_per_s,
                self.ack_payload_bytes_per_s,
                self.wire_bytes_per_s,
                self.joint_stream_bytes_per_s
            ),
            format!(
                "glove sample to slave joint targets ({} commands measured): p50 {}, p99 {}, \
                 max {}; to the command applied: p50 {}, p99 {}",
                self.latency_samples,
                ms(self.latency_p50_ms),
                ms(self.latency_p99_ms),
                ms(self.latency_max_ms),
                ms(self.applied_p50_ms),
                ms(self.applied_p99_ms)
            ),
            format!(
                "round trip: p50 {}, p99 {}; slave control cycle: p50 {}, p99 {}, {} overruns",
                ms(self.rtt_p50_ms),
                ms(self.rtt_p99_ms),
                ms(self.slave_cycle_p50_ms),
                ms(self.slave_cycle_p99_ms),
                self.slave_overruns
            ),
        ]
        .join("\n")
    }
}
