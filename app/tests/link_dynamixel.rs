#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! `taskman slave --output dynamixel:PTY`: the master's session drives the DLR/HIT adapter,
//! whose joint targets go to 15 emulated Dynamixel servos ([`ServoBus`] on the master side of
//! a pseudo-terminal, the slave process opening its slave side as the serial port). Checks
//! that torque is on, every goal position written lies within the map's limits, the output
//! stays connected while the bus answers, and that pulling the plug is reported.

use std::ffi::OsStr;
use std::fs::File;
use std::io::{Read, Write};
use std::os::unix::ffi::OsStrExt;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

mod common;

use common::Proc;
use hand_io::dynamixel::addr;
use hand_io::dynamixel::emulator::ServoBus;
use rustix::event::{PollFd, PollFlags, Timespec, poll};
use rustix::pty::{OpenptFlags, grantpt, openpt, ptsname, unlockpt};

/// The emulated bus on the master side of a pty; `unplug` closes it.
fn pty_bus(
    ids: &[u8],
) -> (
    PathBuf,
    Arc<Mutex<ServoBus>>,
    Arc<AtomicBool>,
    std::thread::JoinHandle<()>,
) {
    let master = openpt(OpenptFlags::RDWR | OpenptFlags::NOCTTY | OpenptFlags::CLOEXEC).unwrap();
    grantpt(&master).unwrap();
    unlockpt(&master).unwrap();
    let name = ptsname(&master, Vec::new()).unwrap();
    let path = PathBuf::from(OsStr::from_bytes(name.as_bytes()));
    let bus = Arc::new(Mutex::new(ServoBus::new(ids, 2048)));
    let stop = Arc::new(AtomicBool::new(false));
    let (b, s) = (bus.clone(), stop.clone());
    let thread = std::thread::spawn(move || {
        let mut file = File::from(master);
        let mut buf = [0u8; 4096];
        while !s.load(Ordering::Relaxed) {
            let mut fds = [PollFd::new(&file, PollFlags::IN)];
            let timeout = Timespec {
                tv_sec: 0,
                tv_nsec: 10_000_000,
            };
            if poll(&mut fds, Some(&timeout)).unwrap_or(0) == 0 {
                continue;
            }
            if !fds[0].revents().contains(PollFlags::IN) {
                // Nobody has the slave side open (yet): POLLHUP; wait for the next poll.
                std::thread::sleep(Duration::from_millis(2));
                continue;
            }
            let Ok(n) = file.read(&mut buf) else { continue };
            let answer = b.lock().unwrap().handle(&buf[..n]);
            if !answer.is_empty() {
                let _ = file.write_all(&answer);
            }
        }
    });
    (path, bus, stop, thread)
}

#[test]
fn the_slave_drives_emulated_dynamixel_servos_within_limits() {
    // The map: the built-in hand's 15 commanded joints, servo ids 1..=15, the URDF's limits.
    let model = engine::builtin::dlr_hit_hand().unwrap();
    let sim = engine::Sim::new(&model, &engine::SimConfig::default()).unwrap();
    let joints = sim.dof_info().to_vec();
    let mut map = String::from("baud = 1000000\n");
    for (i, j) in joints.iter().enumerate() {
        map += &format!(
            "[[joint]]\nname = \"{}\"\nid = {}\nlower = {}\nupper = {}\ncurrent_limit = 300\nmax_effort = {}\n",
            j.name,
            i + 1,
            j.lower,
            j.upper,
            j.max_effort.max(0.1)
        );
    }
    let dir = tempfile::tempdir().unwrap();
    let map_path = dir.path().join("servos.toml");
    std::fs::write(&map_path, map).unwrap();
    let ids: Vec<u8> = (1..=joints.len() as u8).collect();
    let (pty, bus, stop, thread) = pty_bus(&ids);

    let output = format!("dynamixel:{}", pty.display());
    let recording = dir.path().join("servos.mcap");
    let (mut slave, addr) = common::slave(&[
        "--output",
        &output,
        "--dynamixel-map",
        map_path.to_str().unwrap(),
        "--duration",
        "120",
        "--record",
        recording.to_str().unwrap(),
    ]);
    let mut master = Proc::spawn(&[
        "master",
        "--connect",
        &addr,
        "--input",
        "synthetic:3",
        "--script",
        "FORM3,GRASP3,3:YTP*0.5,FORM3,STANDBY",
        "--json-status",
    ]);
    let done = master.event("done");
    master.wait_ok();
    assert_eq!(done["sync"], true, "{done}");
    let s = slave.until(|v| v["state"] == "STANDBY" && v["applied"].as_u64() > Some(100));
    let s = s.last().unwrap();
    println!("slave: {s}");
    assert_eq!(s["output"], "dynamixel");
    assert_eq!(s["output_health"]["connected"], true, "{s}");
    assert!(s["output_health"]["sent"].as_u64().unwrap() > 200, "{s}");
    assert_eq!(s["adapter_errors"], 0, "{s}");
    {
        let bus = bus.lock().unwrap();
        for &id in &ids {
            assert_eq!(bus.byte(id, addr::TORQUE_ENABLE), Some(1), "servo {id}");
        }
        let cfg = hand_io::DynamixelConfig::load(&map_path).unwrap();
        let mut goals = 0;
        for w in bus
            .writes
            .iter()
            .filter(|w| w.address == addr::GOAL_POSITION)
        {
            let j = cfg.joints.iter().find(|j| j.id == w.id).unwrap();
            let (lo, hi) = j.tick_range();
            let t = i64::from(w.as_i32().unwrap());
            assert!(
                (lo..=hi).contains(&t),
                "servo {} goal {t} outside {lo}..{hi}",
                w.id
            );
            goals += 1;
        }
        assert!(goals > 200 * ids.len(), "{goals} goal writes");
        assert_eq!(bus.bad_packets, 0);
        // The grasp closed the fingers: goals of several servos went well away from rest.
        let moved = ids
            .iter()
            .filter(|&&id| {
                bus.writes
                    .iter()
                    .filter(|w| w.id == id && w.address == addr::GOAL_POSITION)
                    .any(|w| (w.as_i32().unwrap() - 2048).abs() > 100)
            })
            .count();
        assert!(moved >= 3, "{moved} servos moved");
    }
    // Pull the plug: the slave reports it and keeps running.
    stop.store(true, Ordering::Relaxed);
    thread.join().unwrap();
    let lost = slave
        .until(|v| v["output_health"]["connected"] == false)
        .pop()
        .unwrap();
    let err = lost["output_health"]["last_error"].as_str().unwrap_or("");
    println!("lost: {err}");
    assert!(
        lost["output_health"]["losses"].as_u64().unwrap() >= 1,
        "{lost}"
    );
    // The recording holds the servos' read-back as joint states while the bus answered, none
    // after it was lost (targets only), and no object: nothing measures one beside servos.
    let t_lost = lost["t"].as_f64().unwrap();
    slave.until(|v| v["event"] == "status" && v["t"].as_f64().unwrap() >= t_lost + 1.0);
    slave.child.kill().unwrap();
    slave.child.wait().unwrap();
    let r = recording::Reader::open(&recording).unwrap();
    assert!(
        r.metadata()["object"].starts_with("none"),
        "{:?}",
        r.metadata()
    );
    assert!(!r.channels().contains("/object") && !r.channels().contains("/tf"));
    let states: Vec<(u64, recording::JointStateMsg)> =
        r.decode(recording::Topic::JointStates).unwrap();
    let targets: Vec<(u64, recording::JointStateMsg)> =
        r.decode(recording::Topic::JointTargets).unwrap();
    assert!(states.len() > 200, "{} joint states", states.len());
    for (_, s) in &states {
        for (p, j) in s.position.iter().zip(&joints) {
            assert!(
                (j.lower - 1e-3..=j.upper + 1e-3).contains(p),
                "{} at {p}",
                j.name
            );
        }
    }
    let spread = (0..joints.len())
        .map(|k| {
            let (lo, hi) = states
                .iter()
                .fold((f32::MAX, f32::MIN), |(lo, hi), (_, s)| {
                    (lo.min(s.position[k]), hi.max(s.position[k]))
                });
            hi - lo
        })
        .fold(0.0f32, f32::max);
    assert!(
        spread > 0.1,
        "the read-back follows the grasp: {spread} rad"
    );
    let last_state = states.last().unwrap().0;
    let after = targets.iter().filter(|(t, _)| *t > last_state).count();
    assert!(
        after >= 20,
        "{after} cycles after the loss record no joint state"
    );
}
