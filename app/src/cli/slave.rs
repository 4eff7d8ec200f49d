//! `taskman slave`: the hand's side of the link as a process. Command datagrams arrive over
//! UDP or the lab's Zenoh network (`--transport zenoh`: one cell, its status, joint state and
//! object pose published for the lab and ROS 2) → the slave side ([`SlaveSide`]: the sans-IO
//! slave link — freshness, authentication, fail-safe hold — and the slave TaskMan state
//! machine) → the workcell at 100 Hz: the hand's
//! adapter and the output end effector (the simulated hand with its object on its tray,
//! `udp-joints`, or Dynamixel servos), behind the limits. Each intact datagram is
//! acknowledged; while a master is known and nothing arrives, an ack goes out every 100 ms as
//! a heartbeat.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use serde::Serialize;
use tasklib::effector::EndEffector;
use tasklib::link::SlaveLinkConfig;
use workcell::{CONTROL_PERIOD, Gravity, ObjectStatus, Workcell, WorkcellConfig};

use super::args::{HandArgs, ObjectArgs, RecordArgs, finish_recording};
use super::net::{self, r3};
use super::pair::KeyArgs;
use super::transport::{Transport, TransportArgs};
use crate::carrier::{Carrier, Peer, UdpCarrier};
use crate::slave_side::SlaveSide;

/// Arguments of `taskman slave`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Address to receive commands on (`127.0.0.1:0` picks a free port; the first line
    /// printed says which), for `--transport udp`.
    #[arg(long, required_if_eq("transport", "udp"))]
    pub listen: Option<String>,
    /// UDP or the lab network, and the cell.
    #[command(flatten)]
    pub net: TransportArgs,
    /// The hand.
    #[command(flatten)]
    pub hand: HandArgs,
    /// The object (in the simulated output).
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Where joint commands go: `sim`, `udp-joints:ADDR:PORT` or `dynamixel:/dev/PORT`.
    #[arg(long, default_value = "sim")]
    pub output: String,
    /// Joint ↔ servo map (TOML) for `--output dynamixel:…`.
    #[arg(long)]
    pub dynamixel_map: Option<PathBuf>,
    /// The pairing key, or `--insecure`.
    #[command(flatten)]
    pub link_key: KeyArgs,
    /// Print one JSON status line per second (else a short text line).
    #[arg(long)]
    pub json_status: bool,
    /// Stop after this many seconds.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Stop once a master was heard and then nothing arrived for this many seconds.
    #[arg(long)]
    pub idle_exit: Option<f64>,
    /// Gravity on the simulated object: `on` (it weighs and rests on its tray between grasps;
    /// `on-grasp` is the same) or `off` (zero gravity throughout).
    #[arg(long, value_enum, default_value_t = Gravity::On)]
    pub gravity: Gravity,
    /// Fail-safe hold after this many milliseconds without a fresh command (10 to 10 000).
    #[arg(long, default_value_t = 100.0)]
    pub hold_ms: f64,
    /// Grasps run open loop, as the paper's hand did: the fingertips follow the targets
    /// without correcting for where the simulated object really is (by default they do).
    #[arg(long)]
    pub open_loop: bool,
    /// What the slave executes at first: `task` (TaskMan's task commands) or `joint` (the
    /// glove's joint angles from `taskman master --control joint`, mapped directly onto the
    /// hand — the paper's baseline). Frames of the other control are dropped and counted as
    /// `wrong_control`; a master's control request (the window's Output panel) switches it.
    #[arg(long, value_enum, default_value_t = workcell::Control::Task)]
    pub control: workcell::Control,
    /// The MCAP recording of this side: every wire frame in and out, slave states, joint
    /// targets and states, the object and its contacts, the adapter's phase, link stats.
    #[command(flatten)]
    pub record: RecordArgs,
}

/// One status line.
#[derive(Debug, Serialize)]
struct Status<'a> {
    event: &'a str,
    t: f64,
    state: String,
    received: u64,
    accepted: u64,
    applied: u64,
    /// Dropped datagrams by reason, plus commands the state machine refused
    /// (`refused_transition`) and fresh commands not applied in hold (`held`).
    rejected: BTreeMap<&'static str, u64>,
    hold: bool,
    holds: u64,
    resumes: u64,
    /// The longest time from the last fresh command to the hold engaging, ms.
    hold_latency_max_ms: Option<f64>,
    /// Whether the link is keyed (`false`: `--insecure`).
    keyed: bool,
    /// What the slave executes: `task` or `joint` (`--control`).
    control: String,
    /// Control requests from the master that switched `control`.
    control_switches: u64,
    /// Whether a session with a master runs.
    in_session: bool,
    /// Sessions begun (handshakes a command proved).
    sessions: u64,
    /// Fresh commands that waited for the rate limit, and those a newer one replaced.
    deferred: u64,
    coalesced: u64,
    peer: Option<String>,
    /// The operator of the cell's master (the lab network).
    #[serde(skip_serializing_if = "Option::is_none")]
    operator: Option<String>,
    /// The slave's hand.
    hand: &'a str,
    /// The cell (the lab network).
    #[serde(skip_serializing_if = "Option::is_none")]
    cell: Option<&'a str>,
    /// Round-trip time as seen here: the slave has no clock of the master's in its 8-byte
    /// commands, so `null`; the master measures and prints it.
    rtt_ms: Option<f64>,
    /// Age of the last fresh command.
    last_heard_ms: Option<f64>,
    acks_sent: u64,
    cycles: u64,
    overruns: u64,
    /// Datagrams not taken in while the hand output was lost.
    ignored_output_lost: u64,
    phase: Option<String>,
    in_contact: Option<u8>,
    adapter_errors: u64,
    last_error: Option<&'a str>,
    output: &'a str,
    output_health: hand_io::OutputHealth,
    clamped: u64,
    object: Option<&'a ObjectStatus>,
    /// On exit: the slave states entered, in order.
    #[serde(skip_serializing_if = "Option::is_none")]
    states: Option<&'a [String]>,
}

/// The workcell `--output` names: the simulation, or a real hand's driver.
fn workcell(args: &Args) -> anyhow::Result<Workcell> {
    let config = WorkcellConfig {
        object: args.object.object,
        gravity: args.gravity,
        object_feedback: !args.open_loop,
        control: args.control,
        ..args.hand.workcell()
    };
    let o = args.output.as_str();
    if o == "sim" {
        return Workcell::new(config).with_context(|| args.hand.context());
    }
    let model = engine::builtin::load_hand(&args.hand.hand, &Default::default())
        .with_context(|| args.hand.context())?;
    // The hand's commanded joints, in the order the adapter sends them.
    let sim = engine::Sim::new(&model, &engine::SimConfig::default())?;
    let joints = sim.dof_info().to_vec();
    let effector: Box<dyn EndEffector> = if let Some(addr) = o.strip_prefix("udp-joints:") {
        let remote = net::resolve(addr, "--output udp-joints")?;
        let config = hand_io::UdpJointsConfig {
            // The model's contact-sensing links, in the order the engine lists them.
            contact_links: sim.link_contacts().into_iter().map(|c| c.link).collect(),
            ..hand_io::UdpJointsConfig::new(remote)
        };
        Box::new(hand_io::UdpJoints::connect(config, joints)?)
    } else if let Some(port) = o.strip_prefix("dynamixel:") {
        let Some(map) = &args.dynamixel_map else {
            bail!("--output dynamixel:{port} needs --dynamixel-map FILE (the joint ↔ servo map)");
        };
        let config = hand_io::DynamixelConfig::load(map)?;
        let names: Vec<&str> = joints.iter().map(|j| j.name.as_str()).collect();
        let mapped: Vec<&str> = config.joints.iter().map(|j| j.name.as_str()).collect();
        if names != mapped {
            bail!(
                "--dynamixel-map {}: the map lists the joints {}, but the hand's commanded joints are, in order, {}",
                map.display(),
                mapped.join(", "),
                names.join(", ")
            );
        }
        Box::new(hand_io::DynamixelHand::open(
            std::path::Path::new(port),
            config,
        )?)
    } else {
        bail!("--output `{o}`: expected sim, udp-joints:ADDR:PORT or dynamixel:/dev/PORT")
    };
    Ok(Workcell::with_effector(config, effector)?)
}

/// Control cycles a slave that fell behind runs back to back before it skips (0.1 s).
const CATCH_UP: u32 = 10;

/// The slave's status to the lab every 200 ms (5 Hz).
const LAB_PERIOD: Duration = Duration::from_millis(200);

/// The joint state and object pose to the lab every 4 control cycles (25 Hz).
const ROS_EVERY: u64 = 4;

/// Where commands arrive: a UDP socket on `--listen`, or the cell on the lab network; with
/// what the `listening` line says.
fn carrier(args: &Args) -> anyhow::Result<(Box<dyn Carrier>, String)> {
    match args.net.transport {
        Transport::Udp => {
            let Some(listen) = &args.listen else {
                bail!("--transport udp needs --listen ADDR:PORT");
            };
            let listen = net::resolve(listen, "--listen")?;
            let c = UdpCarrier::listen(listen).with_context(|| format!("--listen {listen}"))?;
            let local = c.local_addr()?.to_string();
            Ok((Box::new(c), local))
        }
        Transport::Zenoh => zenoh_carrier(args),
    }
}

#[cfg(feature = "zenoh")]
fn zenoh_carrier(args: &Args) -> anyhow::Result<(Box<dyn Carrier>, String)> {
    let c = args.net.slave()?;
    let at = c.describe();
    Ok((Box::new(c), at))
}

#[cfg(not(feature = "zenoh"))]
fn zenoh_carrier(_args: &Args) -> anyhow::Result<(Box<dyn Carrier>, String)> {
    Err(super::transport::no_zenoh())
}

/// The hand's joint state and the object's pose, as CDR ROS 2 messages, to the lab (frame:
/// the hand's name; stamps in unix time).
#[cfg(feature = "zenoh")]
fn publish_ros(carrier: &dyn Carrier, cell: &Workcell, frame: &str) {
    use lab::cdr::{Stamp, joint_state, pose_stamped};
    let Ok(joints) = cell.measured_joints() else {
        return;
    };
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64());
    let stamp = Stamp::from_secs(now);
    let names: Vec<&str> = cell.joint_info().iter().map(|j| j.name.as_str()).collect();
    let f = |g: fn(&tasklib::effector::JointState) -> f32| -> Vec<f64> {
        joints.iter().map(|j| f64::from(g(j))).collect()
    };
    let js = joint_state(
        stamp,
        frame,
        &names,
        &f(|j| j.position),
        &f(|j| j.velocity),
        &f(|j| j.effort),
    );
    let pose = cell.object_pose().map(|p| {
        let (t, q) = (p.translation, p.rotation);
        pose_stamped(
            stamp,
            frame,
            [f64::from(t.x), f64::from(t.y), f64::from(t.z)],
            [
                f64::from(q.x),
                f64::from(q.y),
                f64::from(q.z),
                f64::from(q.w),
            ],
        )
    });
    carrier.publish_ros(&js, pose.as_deref());
}

/// Without the lab network, nothing to publish.
#[cfg(not(feature = "zenoh"))]
fn publish_ros(_carrier: &dyn Carrier, _cell: &Workcell, _frame: &str) {}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let link_config = SlaveLinkConfig {
        key: None,
        hold_after: args.hold_ms * 1e-3,
        ..SlaveLinkConfig::default()
    };
    if let Err(e) = link_config.check() {
        bail!("--hold-ms {}: {e}", args.hold_ms);
    }
    let key = args.link_key.resolve()?;
    let keyed = key.is_some();
    let cell = workcell(args)?;
    let output_kind = args.output.split(':').next().unwrap_or("sim").to_string();
    let mut carrier = carrier(args)?;
    let cell_name = (args.net.transport == Transport::Zenoh).then_some(args.net.cell.as_str());
    net::json_line(&serde_json::json!({
        "event": "listening", "addr": carrier.1, "keyed": keyed,
        "hand": args.hand.hand, "output": args.output, "cell": cell_name,
    }))?;
    let carrier = &mut carrier.0;
    let mut side = SlaveSide::new(cell, SlaveLinkConfig { key, ..link_config });
    let start = Instant::now();
    let mut meta = vec![
        ("command", "slave".to_string()),
        ("hand", args.hand.hand.clone()),
        ("output", args.output.clone()),
        ("clock", "unix time".into()),
    ];
    meta.extend(crate::recorder::cell_metadata(side.cell()));
    let recorder = args.record.start(crate::recorder::unix_now_ns(), &meta)?;
    side.set_recorder(recorder.clone());
    let secs = |i: Instant| i.duration_since(start).as_secs_f64();
    let period = Duration::from_secs_f64(CONTROL_PERIOD);
    let mut next_tick = start + period;
    let mut next_status = start + Duration::from_secs(1);
    let mut peer: Option<Peer> = None;
    let mut next_lab = start;
    let lab = carrier.is_lab();
    let mut lab_cycles = 0u64;
    let mut last_ack = start;
    let (mut acks_sent, mut overruns, mut ignored) = (0u64, 0u64, 0u64);
    let mut buf = [0u8; 2048];
    let status = |event: &str,
                  side: &SlaveSide,
                  extra: (Option<&Peer>, u64, u64, u64, Option<String>),
                  states: Option<&[String]>,
                  now: Instant| {
        let link = side.link();
        let cell = side.cell();
        let c = link.counters();
        let mut rejected = c.dropped.by_name();
        if c.refused > 0 {
            rejected.insert("refused_transition", c.refused);
        }
        if c.held > 0 {
            rejected.insert("held", c.held);
        }
        let report = cell.report();
        let s = Status {
            event,
            t: r3(secs(now)),
            state: link.state().label(),
            received: c.received,
            accepted: c.accepted,
            applied: c.applied,
            rejected,
            hold: link.hold(),
            holds: c.holds,
            resumes: c.resumes,
            hold_latency_max_ms: (c.holds > 0).then(|| r3(c.hold_latency_max_us as f64 * 1e-3)),
            keyed,
            control: cell.control().to_string(),
            control_switches: c.switches,
            in_session: link.in_session(),
            sessions: c.sessions,
            deferred: c.deferred,
            coalesced: c.coalesced,
            peer: extra.0.map(ToString::to_string),
            operator: extra.4,
            hand: &args.hand.hand,
            cell: cell_name,
            rtt_ms: None,
            last_heard_ms: link.last_heard().map(|t| r3((secs(now) - t) * 1e3)),
            acks_sent: extra.1,
            cycles: cell.cycles(),
            overruns: extra.2,
            ignored_output_lost: extra.3,
            phase: report.map(|r| r.phase.to_string()),
            in_contact: report.map(|r| r.in_contact),
            adapter_errors: cell.errors(),
            last_error: cell.error(),
            output: &output_kind,
            output_health: cell.health(),
            clamped: cell.clamped(),
            object: cell.object(),
            states,
        };
        if event == "lab" {
            return serde_json::to_vec(&s).map_err(anyhow::Error::from);
        }
        if args.json_status {
            net::json_line(&s).map(|()| Vec::new())
        } else {
            net::text_line(&format!(
                "t {:.1} s  state {}  received {} applied {} rejected {}  fail-safe hold {}  peer {}  phase {}  output {}",
                s.t,
                s.state,
                s.received,
                s.applied,
                if s.rejected.is_empty() {
                    "none".to_string()
                } else {
                    s.rejected
                        .iter()
                        .map(|(k, n)| format!("{k} {n}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                },
                if s.hold { "on" } else { "off" },
                s.peer.as_deref().unwrap_or("-"),
                s.phase.as_deref().unwrap_or("-"),
                if s.output_health.connected {
                    "ok"
                } else {
                    "LOST"
                },
            ))
            .map(|()| Vec::new())
        }
    };
    loop {
        let now = Instant::now();
        let t = secs(now);
        if args.duration.is_some_and(|d| t >= d) {
            break;
        }
        if let (Some(idle), Some(heard)) = (args.idle_exit, side.link().last_heard())
            && t - heard >= idle
        {
            break;
        }
        // A hand output that lost its hardware puts the link in hold too (reported to the
        // master in every ack): nothing is applied until the hand is back and a fresh
        // RESUME command arrives.
        let output_ok = side.cell().health().connected;
        if now >= next_tick {
            // An adapter error is kept by the workcell (and shown in the status).
            let _ = side.control(if output_ok { t } else { f64::NAN });
            lab_cycles += 1;
            if lab && lab_cycles.is_multiple_of(ROS_EVERY) {
                publish_ros(carrier.as_ref(), side.cell(), &args.hand.hand);
            }
            if let Some(p) = &peer
                && now.duration_since(last_ack) >= Duration::from_millis(100)
                && let Some(ack) = side.ack(t)
            {
                // Heartbeat: the master sees the hold even when its commands are lost.
                if carrier.send(&ack, Some(p)).is_ok() {
                    acks_sent += 1;
                }
                last_ack = now;
            }
            next_tick += period;
            // A cycle or a few missed (a slow machine, a busy moment) are caught up at once, so
            // the simulation keeps up with the master's clock; further behind, the missed
            // cycles are skipped (counted), staying on the grid.
            if next_tick + period * CATCH_UP <= Instant::now() {
                overruns += 1;
                while next_tick <= Instant::now() {
                    next_tick += period;
                }
            }
            continue;
        }
        if now >= next_status {
            let op = carrier.operator();
            status(
                "status",
                &side,
                (peer.as_ref(), acks_sent, overruns, ignored, op),
                None,
                now,
            )?;
            next_status += Duration::from_secs(1);
        }
        if lab && now >= next_lab {
            let op = carrier.operator();
            let json = status(
                "lab",
                &side,
                (peer.as_ref(), acks_sent, overruns, ignored, op),
                None,
                now,
            )?;
            carrier.publish_status(&json);
            next_lab += LAB_PERIOD;
        }
        // The link's own deadline (the fail-safe hold, a command waiting for its turn) is kept
        // to the microsecond, not to the next control tick.
        let link_due = side
            .link()
            .next_deadline()
            .map(|d| start + Duration::from_secs_f64(d.max(0.0)));
        if let Some(due) = link_due
            && now >= due
        {
            let held = side.link().hold();
            if side.poll(t)
                && !held
                && let (Some(p), Some(ack)) = (&peer, side.ack(t))
            {
                // The hold engaged: tell the master at once.
                if carrier.send(&ack, Some(p)).is_ok() {
                    acks_sent += 1;
                }
                last_ack = Instant::now();
            }
            continue;
        }
        let mut wake = link_due
            .map_or(next_tick, |d| d.min(next_tick))
            .min(next_status);
        if lab {
            wake = wake.min(next_lab);
        }
        match carrier.recv(&mut buf, Some(wake)) {
            Ok(Some(_)) if !output_ok => {
                // Not even taken in (the master learns of the hold from the heartbeat).
                ignored += 1;
            }
            Ok(Some((n, from))) => {
                let t = secs(Instant::now());
                let receipt = side.receive(&buf[..n], t);
                // Only a fresh command of the running session names the master: a replayed
                // or forged datagram never redirects the heartbeats.
                if receipt.fresh() {
                    peer = Some(from.clone());
                }
                if let Some(reply) = receipt.reply {
                    if carrier.send(&reply, Some(&from)).is_ok() {
                        acks_sent += 1;
                    }
                    last_ack = Instant::now();
                }
            }
            Ok(None) => {}
            // ICMP errors from an earlier send (the master went away): nothing arrived.
            Err(_) => {}
        }
    }
    let op = carrier.operator();
    status(
        "exit",
        &side,
        (peer.as_ref(), acks_sent, overruns, ignored, op),
        Some(side.states()),
        Instant::now(),
    )?;
    finish_recording(recorder.as_ref())
}
