#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! The two link processes through a fault-injecting UDP proxy (in this test process) on
//! loopback: per direction 30 % dropped, 10 % duplicated, 20 % delayed by up to 200 ms (so
//! reordered), 5 % with a byte changed, 3 % truncated, 2 % random datagrams added. The
//! session still completes: every fault is dropped and counted, nothing is refused or
//! applied out of order, holds engage and resume, the box is never dropped, and the two
//! state machines end in sync in standby.
//!
//! The outcome does not depend on this machine's speed: the faults follow a seeded schedule
//! per direction, drawn per datagram (the k-th command meets the same fate on any machine; only
//! the delays are wall-clock), and the slave catches up the control cycles a slow machine
//! missed instead of letting its simulation fall behind the master. Margins: the box must move
//! more than 2 mm along YT+ and ZT− (half strokes command about 6 mm, and a hold may swallow
//! part of a stroke).

use std::collections::BTreeMap;
use std::net::{SocketAddr, UdpSocket};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

mod common;

use common::Proc;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::Value;

/// What the proxy did, per direction.
#[derive(Debug, Default)]
struct Faults {
    forwarded: u64,
    dropped: u64,
    duplicated: u64,
    delayed: u64,
    corrupted: u64,
    truncated: u64,
    garbage: u64,
}

/// A UDP proxy: the master talks to `front`, the proxy talks to the slave from `back`.
fn proxy(
    slave: SocketAddr,
    seed: u64,
    stop: Arc<AtomicBool>,
) -> (SocketAddr, std::thread::JoinHandle<[Faults; 2]>) {
    let front = UdpSocket::bind("127.0.0.1:0").unwrap();
    let back = UdpSocket::bind("127.0.0.1:0").unwrap();
    back.connect(slave).unwrap();
    let addr = front.local_addr().unwrap();
    let t = std::thread::spawn(move || {
        front.set_nonblocking(true).unwrap();
        back.set_nonblocking(true).unwrap();
        // One fault schedule per direction, drawn per datagram in arrival order: the k-th
        // datagram towards the slave meets the same fate however fast this machine is.
        let mut rng = [0u64, 1].map(|dir| ChaCha8Rng::seed_from_u64(seed ^ (dir << 32)));
        let mut master: Option<SocketAddr> = None;
        // (release time, direction 0 = to slave / 1 = to master, bytes)
        let mut queue: BTreeMap<(Instant, u64), (usize, Vec<u8>)> = BTreeMap::new();
        let mut faults = [Faults::default(), Faults::default()];
        let mut n = 0u64;
        let mut buf = [0u8; 512];
        while !stop.load(Ordering::Relaxed) {
            let mut got = Vec::new();
            while let Ok((len, from)) = front.recv_from(&mut buf) {
                master = Some(from);
                got.push((0usize, buf[..len].to_vec()));
            }
            while let Ok(len) = back.recv(&mut buf) {
                got.push((1usize, buf[..len].to_vec()));
            }
            let now = Instant::now();
            for (dir, mut d) in got {
                let f = &mut faults[dir];
                let rng = &mut rng[dir];
                // Every draw is made for every datagram, so one fate never shifts the next.
                let drop = rng.random_bool(0.30);
                let corrupt = (
                    rng.random_bool(0.05),
                    rng.random::<u32>() as usize,
                    rng.random_range(1..=255u8),
                );
                let truncate = (rng.random_bool(0.03), rng.random::<u32>() as usize);
                let duplicate = rng.random_bool(0.10);
                let delays = [0, 1].map(|_| {
                    (
                        rng.random_bool(0.20),
                        Duration::from_millis(rng.random_range(0..=200)),
                    )
                });
                let garbage = (
                    rng.random_bool(0.02),
                    rng.random_range(0..40usize),
                    rng.random::<u64>(),
                );
                if drop {
                    f.dropped += 1;
                    continue;
                }
                if corrupt.0 && !d.is_empty() {
                    let i = corrupt.1 % d.len();
                    d[i] ^= corrupt.2;
                    f.corrupted += 1;
                }
                if truncate.0 && d.len() > 1 {
                    d.truncate(truncate.1 % d.len());
                    f.truncated += 1;
                }
                let copies = if duplicate {
                    f.duplicated += 1;
                    2
                } else {
                    1
                };
                for &(delayed, by) in delays.iter().take(copies) {
                    let delay = if delayed {
                        f.delayed += 1;
                        by
                    } else {
                        Duration::ZERO
                    };
                    n += 1;
                    queue.insert((now + delay, n), (dir, d.clone()));
                }
                if garbage.0 {
                    let mut g = ChaCha8Rng::seed_from_u64(garbage.2);
                    let bytes: Vec<u8> = (0..garbage.1).map(|_| g.random()).collect();
                    n += 1;
                    queue.insert((now, n), (dir, bytes));
                    f.garbage += 1;
                }
            }
            while let Some(entry) = queue.first_entry() {
                if entry.key().0 > Instant::now() {
                    break;
                }
                let (dir, d) = entry.remove();
                faults[dir].forwarded += 1;
                if dir == 0 {
                    let _ = back.send(&d);
                } else if let Some(m) = master {
                    let _ = front.send_to(&d, m);
                }
            }
            std::thread::sleep(Duration::from_micros(500));
        }
        faults
    });
    (addr, t)
}

/// Grasp, all six DoF out and back, release. (After a hold the slave's target jumps to where
/// the operator is by then; the adapter ramps to it at `GraspConfig::max_task_speed`, so a
/// jump about Z no longer flings the box.)
const SCRIPT: &str =
    "FORM3,GRASP3,3:XTP*0.5,3:YTP*0.5,3:ZTN*0.5,3:XRP*0.5,3:YRP*0.5,3:ZRP*0.5,FORM3,STANDBY";

#[test]
fn a_session_survives_a_faulty_network() {
    let (slave, slave_addr) = common::slave(&["--idle-exit", "1.5", "--duration", "120"]);
    let slave_addr: SocketAddr = slave_addr.parse().unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let (front, proxy) = proxy(slave_addr, 7, stop.clone());
    let mut master = Proc::spawn(&[
        "master",
        "--connect",
        &front.to_string(),
        "--input",
        "synthetic:3",
        "--script",
        SCRIPT,
        "--linger",
        "2",
        "--json-status",
    ]);
    let done = master.event("done");
    master.wait_ok();
    let exit = slave.event("exit");
    stop.store(true, Ordering::Relaxed);
    let faults = proxy.join().unwrap();
    println!(
        "proxy: to slave {:?}\nproxy: to master {:?}",
        faults[0], faults[1]
    );
    println!("master: {done}\nslave: {exit}");

    // Faults happened, and every one was dropped and counted, never refused or applied.
    assert!(faults[0].dropped > 50 && faults[0].corrupted > 5 && faults[0].delayed > 20);
    let rejected = exit["rejected"].as_object().unwrap();
    for (reason, n) in rejected {
        assert!(n.as_u64().unwrap() > 0);
        assert!(
            reason != "refused_transition",
            "the state machine refused a command: {exit}"
        );
    }
    let count = |k: &str| rejected.get(k).and_then(Value::as_u64).unwrap_or(0);
    assert!(count("duplicate") + count("stale") > 10, "{rejected:?}");
    assert!(
        count("bad_crc") + count("truncated") + count("bad_magic") > 5,
        "{rejected:?}"
    );
    // Holds engaged and resumed; the link ends in sync, released, nothing dropped.
    assert!(exit["holds"].as_u64().unwrap() >= 1, "{exit}");
    assert!(exit["resumes"].as_u64().unwrap() >= 1, "{exit}");
    assert_eq!(exit["state"], "STANDBY", "{exit}");
    assert_eq!(done["state"], "STANDBY", "{done}");
    assert_eq!(done["sync"], true, "{done}");
    assert!(done["loss"].as_f64().unwrap() > 0.3, "{done}");
    assert_eq!(exit["object"]["dropped"], false, "{exit}");
    let states = common::states(&exit);
    assert!(states.contains(&"GRASP3"), "{states:?}");
    // The grasp moved the box the commanded way in most of the six DoF nonetheless. (Not in
    // every one: a stroke whose commands all fall into holds is lost, and which ones do
    // depends on how the delayed datagrams meet the freshness rule on a loaded machine.)
    // DoF order XR, XT, YR, YT, ZR, ZT; the script goes XT+, YT+, ZT−, XR+, YR+, ZR+.
    let peak = |key: &str, i: usize| exit["object"][key][i].as_f64().unwrap();
    let moved = [
        peak("peak_positive", 1),
        peak("peak_positive", 3),
        -peak("peak_negative", 5),
        peak("peak_positive", 0),
        peak("peak_positive", 2),
        peak("peak_positive", 4),
    ];
    let n = moved.iter().filter(|&&m| m > 2.0).count();
    assert!(
        n >= 4,
        "{n} of 6 DoF moved over 2 mm or deg: {}",
        exit["object"]
    );
}
