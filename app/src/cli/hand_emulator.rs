//! `taskman hand-emulator`: a reference receiver of the `udp-joints` stream. It simulates
//! the hand (and the object) with the engine, applies each command datagram's impedance
//! targets, steps the physics at 1 kHz in real time and answers every 10 ms with the joint
//! state (positions, velocities, torques) to whoever commanded it last. A command flagged
//! HOLD keeps the previous targets. Used by the tests of `--output udp-joints`.

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use anyhow::Context;
use hand_io::udp_joints::wire::{self, FLAG_HOLD, FLAG_RELAX, Frame, Kind};
use serde::Serialize;
use tasklib::effector::{EndEffector, JointCommand, JointState};
use workcell::{CONTROL_PERIOD, Gravity, Workcell, WorkcellConfig};

use super::args::{HandArgs, ObjectArgs};
use super::net::{self, r3};

/// Arguments of `taskman hand-emulator`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Address to receive `udp-joints` commands on (`127.0.0.1:0`: a free port, printed).
    #[arg(long)]
    pub udp: String,
    /// The hand.
    #[command(flatten)]
    pub hand: HandArgs,
    /// The object, where the hand's adapter grasps it (in zero gravity here).
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Stop after this many seconds.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Stop once commanded and then nothing arrived for this many seconds.
    #[arg(long)]
    pub idle_exit: Option<f64>,
}

#[derive(Debug, Serialize)]
struct Status {
    event: &'static str,
    t: f64,
    received: u64,
    applied: u64,
    held: u64,
    dropped: u64,
    last_error: Option<String>,
    peer: Option<SocketAddr>,
    states_sent: u64,
    object_mm: Option<[f32; 3]>,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    // The workcell's scene (the hand, the object at its grasp site), in zero gravity: this
    // process is the hand, so the commands come from outside instead of the adapter.
    let mut cell = Workcell::new(WorkcellConfig {
        object: args.object.object,
        gravity: Gravity::Off,
        ..args.hand.workcell()
    })
    .with_context(|| args.hand.context())?;
    let object = cell.object_id();
    let steps = cell.steps_per_cycle();
    let Some(sim) = cell.sim_mut() else {
        anyhow::bail!("{}: no simulation", args.hand.context());
    };
    let n = sim.dof_info().len();
    let links = sim.link_contacts().len();
    let listen = net::resolve(&args.udp, "--udp")?;
    let socket = UdpSocket::bind(listen).with_context(|| format!("--udp {listen}"))?;
    net::json_line(&serde_json::json!({
        "event": "listening", "addr": socket.local_addr()?.to_string(), "joints": n, "contact_links": links,
        "hand": args.hand.hand,
    }))?;
    let start = Instant::now();
    let secs = |i: Instant| i.duration_since(start).as_secs_f64();
    let period = Duration::from_secs_f64(CONTROL_PERIOD);
    let mut next_tick = start + period;
    let mut next_status = start + Duration::from_secs(1);
    let mut peer: Option<SocketAddr> = None;
    let mut last_heard: Option<Instant> = None;
    let mut last_cmd_seq = 0u32;
    let mut seq = 0u32;
    let mut st = Status {
        event: "status",
        t: 0.0,
        received: 0,
        applied: 0,
        held: 0,
        dropped: 0,
        last_error: None,
        peer: None,
        states_sent: 0,
        object_mm: None,
    };
    let mut buf = vec![0u8; wire::MAX_DATAGRAM + 1];
    let mut out = Vec::with_capacity(wire::MAX_DATAGRAM);
    let mut state = vec![JointState::default(); n];
    loop {
        let now = Instant::now();
        if args.duration.is_some_and(|d| secs(now) >= d) {
            break;
        }
        if let (Some(idle), Some(h)) = (args.idle_exit, last_heard)
            && now.duration_since(h).as_secs_f64() >= idle
        {
            break;
        }
        if now >= next_tick {
            sim.step_n(steps, (CONTROL_PERIOD / steps as f64) as f32);
            if let Some(p) = peer {
                sim.read_state(&mut state)?;
                seq = seq.wrapping_add(1);
                let frame = Frame {
                    kind: Kind::State,
                    seq,
                    ack: last_cmd_seq,
                    flags: 0,
                    joints: state
                        .iter()
                        .map(|s| [s.position, s.velocity, s.effort])
                        .collect(),
                    contacts: sim
                        .link_contacts()
                        .iter()
                        .map(|c| {
                            if c.in_contact {
                                c.normal_force.max(0.0)
                            } else {
                                wire::NO_CONTACT
                            }
                        })
                        .collect(),
                };
                wire::encode(&frame, &mut out)?;
                if socket.send_to(&out, p).is_ok() {
                    st.states_sent += 1;
                }
            }
            next_tick += period;
            if next_tick <= Instant::now() {
                // Skip the missed ticks but stay on the grid (a fixed phase).
                while next_tick <= Instant::now() {
                    next_tick += period;
                }
            }
            continue;
        }
        if now >= next_status {
            st.t = r3(secs(now));
            st.peer = peer;
            st.object_mm = object
                .and_then(|o| sim.object_pose(o).ok())
                .map(|p| (p.translation * 1e3).to_array());
            net::json_line(&st)?;
            next_status += Duration::from_secs(1);
        }
        let Ok(Some((len, from))) = net::recv_until(&socket, &mut buf, next_tick.min(next_status))
        else {
            continue;
        };
        st.received += 1;
        let frame = match wire::decode(&buf[..len]) {
            Ok(f) if f.kind == Kind::Command && f.joints.len() == n => f,
            Ok(f) => {
                st.dropped += 1;
                st.last_error = Some(format!(
                    "{} with {} joints (this hand has {n})",
                    f.kind,
                    f.joints.len()
                ));
                continue;
            }
            Err(e) => {
                st.dropped += 1;
                st.last_error = Some(e.to_string());
                continue;
            }
        };
        if peer.is_some_and(|p| p == from) && frame.seq <= last_cmd_seq {
            st.dropped += 1;
            st.last_error = Some(format!("stale command seq {}", frame.seq));
            continue;
        }
        peer = Some(from);
        last_heard = Some(Instant::now());
        last_cmd_seq = frame.seq;
        if frame.flags & FLAG_HOLD != 0 {
            st.held += 1;
            continue;
        }
        let relax = frame.flags & FLAG_RELAX != 0;
        let cmds: Vec<JointCommand> = frame
            .joints
            .iter()
            .map(|j| JointCommand {
                position: j[0],
                stiffness: if relax { 0.0 } else { j[1] },
                damping: j[2],
            })
            .collect();
        match sim.command(&cmds) {
            Ok(()) => st.applied += 1,
            Err(e) => {
                st.dropped += 1;
                st.last_error = Some(e.to_string());
            }
        }
    }
    st.event = "exit";
    st.t = r3(secs(Instant::now()));
    st.peer = peer;
    st.object_mm = object
        .and_then(|o| sim.object_pose(o).ok())
        .map(|p| (p.translation * 1e3).to_array());
    net::json_line(&st)
}
