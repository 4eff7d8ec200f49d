#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! The link as an attacker meets it, through the real processes on loopback: a recording of a
//! keyed session played to the restarted slave (same key) moves nothing and gets no ack; a
//! master stopped with SIGSTOP and resumed sends no burst of commands. The datagrams pass a
//! recording relay in this test process; readiness comes from the processes' JSON lines
//! (timeouts are failure guards only).

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

mod common;

use common::Proc;

/// Datagrams master → slave as the relay saw them: when, and the bytes.
type Recording = Arc<Mutex<Vec<(Instant, Vec<u8>)>>>;

/// A relay: the master talks to the returned address, the relay to `slave`; every datagram
/// towards the slave is recorded.
fn relay(slave: SocketAddr, stop: Arc<AtomicBool>) -> (SocketAddr, Recording) {
    let front = UdpSocket::bind("127.0.0.1:0").unwrap();
    let back = UdpSocket::bind("127.0.0.1:0").unwrap();
    back.connect(slave).unwrap();
    let addr = front.local_addr().unwrap();
    let rec: Recording = Arc::default();
    let out = Arc::clone(&rec);
    std::thread::spawn(move || {
        front.set_nonblocking(true).unwrap();
        back.set_nonblocking(true).unwrap();
        let mut master = None;
        let mut buf = [0u8; 256];
        while !stop.load(Ordering::Relaxed) {
            let mut fds = [
                rustix::event::PollFd::new(&front, rustix::event::PollFlags::IN),
                rustix::event::PollFd::new(&back, rustix::event::PollFlags::IN),
            ];
            let wait = rustix::event::Timespec {
                tv_sec: 0,
                tv_nsec: 20_000_000,
            };
            let _ = rustix::event::poll(&mut fds, Some(&wait));
            while let Ok((n, from)) = front.recv_from(&mut buf) {
                master = Some(from);
                out.lock()
                    .unwrap()
                    .push((Instant::now(), buf[..n].to_vec()));
                let _ = back.send(&buf[..n]);
            }
            while let Ok(n) = back.recv(&mut buf) {
                if let Some(m) = master {
                    let _ = front.send_to(&buf[..n], m);
                }
            }
        }
    });
    (addr, rec)
}

fn master(addr: &str, script: &str, duration: &str) -> Proc {
    Proc::spawn(&common::master_args(
        addr,
        script,
        &["--duration", duration],
    ))
}

#[test]
fn a_restarted_slave_applies_nothing_of_a_recorded_session() {
    let stop = Arc::new(AtomicBool::new(false));
    let (mut first, addr) = common::slave(&["--duration", "60"]);
    let (front, rec) = relay(addr.parse().unwrap(), Arc::clone(&stop));
    let mut m = master(&front.to_string(), "FORM3,GRASP3,3:XTP*0.5,3:ZRP*0.5", "5");
    m.until(|v| v["event"] == "done");
    m.wait_ok();
    let grasped = first
        .until(|v| v["state"].as_str().is_some_and(|s| s.starts_with("3:")))
        .pop()
        .unwrap();
    assert!(grasped["applied"].as_u64().unwrap() > 50, "{grasped}");
    first.child.kill().unwrap();
    first.child.wait().unwrap();
    stop.store(true, Ordering::Relaxed);
    let recording: Vec<Vec<u8>> = rec.lock().unwrap().iter().map(|(_, b)| b.clone()).collect();
    let hellos = recording.iter().filter(|d| d[0] >> 4 == 0xB).count();
    assert!(
        hellos >= 1 && recording.len() > 100,
        "{} datagrams",
        recording.len()
    );

    // The same key (the default file of this test binary), a new process: play it all back.
    let (second, addr) = common::slave(&["--duration", "60"]);
    let attacker = UdpSocket::bind("127.0.0.1:0").unwrap();
    for d in &recording {
        attacker.send_to(d, &addr).unwrap();
    }
    let seen = second
        .until(|v| v["received"].as_u64() == Some(recording.len() as u64))
        .pop()
        .unwrap();
    println!(
        "replayed {} datagrams ({hellos} hellos): {seen}",
        recording.len()
    );
    assert_eq!(
        (seen["applied"].as_u64(), seen["accepted"].as_u64()),
        (Some(0), Some(0)),
        "{seen}"
    );
    assert_eq!(seen["state"], "STANDBY", "{seen}");
    assert_eq!(seen["sessions"], 0, "{seen}");
    assert_eq!(
        seen["peer"],
        serde_json::Value::Null,
        "heartbeats go nowhere: {seen}"
    );
    // What went back to the replayer: a challenge per hello (no key in it), never an ack.
    assert_eq!(seen["acks_sent"].as_u64(), Some(hellos as u64), "{seen}");
    attacker
        .set_read_timeout(Some(Duration::from_secs(5)))
        .unwrap();
    let mut buf = [0u8; 256];
    for _ in 0..hellos {
        attacker.recv(&mut buf).unwrap();
        assert_eq!(buf[0] >> 4, 0xB, "a challenge, not an ack");
    }
    let rejected = &seen["rejected"];
    let dropped: u64 = ["bad_tag", "no_session"]
        .iter()
        .filter_map(|k| rejected[*k].as_u64())
        .sum();
    assert_eq!(dropped as usize, recording.len() - hellos, "{rejected}");
}

#[test]
fn a_stopped_and_resumed_master_sends_no_burst() {
    let stop = Arc::new(AtomicBool::new(false));
    let (slave, addr) = common::slave(&["--duration", "60"]);
    let (front, rec) = relay(addr.parse().unwrap(), Arc::clone(&stop));
    let mut m = master(
        &front.to_string(),
        "FORM3,GRASP3,3:ZTP,3:XRP,FORM3,STANDBY",
        "7",
    );
    // Stall it while it grasps and manipulates, three times, as `kill -STOP` / `-CONT` do.
    m.until(|v| v["t"].as_f64() >= Some(1.5));
    let pid = m.child.id().to_string();
    for _ in 0..3 {
        let signal = |s: &str| {
            let ok = std::process::Command::new("kill")
                .args([s, &pid])
                .status()
                .unwrap()
                .success();
            assert!(ok, "kill {s}");
        };
        signal("-STOP");
        // The stall itself (fault injection, not synchronisation).
        std::thread::sleep(Duration::from_millis(150));
        signal("-CONT");
        m.next();
    }
    m.until(|v| v["event"] == "done");
    m.wait_ok();
    stop.store(true, Ordering::Relaxed);
    let total = rec.lock().unwrap().len() as u64;
    let exit = slave
        .until(|v| v["received"].as_u64() == Some(total))
        .pop()
        .unwrap();
    // Commands (not the handshake) the relay passed within any 25 ms.
    let times: Vec<Instant> = rec
        .lock()
        .unwrap()
        .iter()
        .filter(|(_, d)| d[0] >> 4 == 0xA)
        .map(|(t, _)| *t)
        .collect();
    let window = Duration::from_millis(25);
    let most = (0..times.len())
        .map(|i| {
            times[i..]
                .iter()
                .take_while(|t| **t - times[i] < window)
                .count()
        })
        .max()
        .unwrap();
    println!(
        "{} commands; at most {most} within 25 ms; slave: {exit}",
        times.len()
    );
    // A master that caught up after a 150 ms stall would send ~15 commands at once. The relay
    // and the slave time what they receive, so on a loaded machine their own scheduling can
    // bunch two or three of the 100 Hz commands together; a burst is more than that.
    assert!(most <= 3, "a burst of {most} commands within 25 ms");
    assert!(
        exit["coalesced"].as_u64().is_some_and(|c| c <= 2),
        "nothing came in a burst: {exit}"
    );
    assert!(
        exit["holds"].as_u64() >= Some(3),
        "each stall held the slave: {exit}"
    );
    assert_eq!(exit["state"], "STANDBY", "{exit}");
}

/// `taskman ARGS` with the config directory `config`; (success, stdout + stderr).
fn run(args: &[&str], config: &std::path::Path) -> (bool, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_taskman"))
        .args(args)
        .env("XDG_CONFIG_HOME", config)
        .output()
        .expect("run taskman");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.success(), text)
}

#[test]
fn pairing_keys_are_made_private_and_bad_link_options_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let key = dir.path().join("lab.key");
    let k = key.to_str().unwrap();
    let (ok, text) = run(&["pair", "--out", k], dir.path());
    assert!(
        ok && text.contains("lab.key") && text.contains("--key"),
        "{text}"
    );
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(&key).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o600);
    }
    let before = std::fs::read(&key).unwrap();
    let (ok, text) = run(&["pair", "--out", k], dir.path());
    assert!(!ok && text.contains("exists already"), "{text}");
    assert_eq!(std::fs::read(&key).unwrap(), before, "never overwritten");
    // The default key file, made by `pair` without --out.
    let (ok, text) = run(&["pair"], dir.path());
    assert!(ok, "{text}");
    assert!(dir.path().join("taskman/link.key").exists(), "{text}");
    for (args, says) in [
        (
            vec!["slave", "--listen", "127.0.0.1:0", "--hold-ms", "1e12"],
            "10 to 10000 ms",
        ),
        (
            vec!["slave", "--listen", "127.0.0.1:0", "--hold-ms", "0"],
            "10 to 10000 ms",
        ),
        (
            vec![
                "slave",
                "--listen",
                "127.0.0.1:0",
                "--key",
                "/nonexistent/k.key",
            ],
            "taskman pair --out",
        ),
        (
            vec!["slave", "--listen", "127.0.0.1:0", "--key", "/dev/zero"],
            "larger than",
        ),
        (
            vec![
                "master",
                "--connect",
                "127.0.0.1:9",
                "--key",
                k,
                "--insecure",
            ],
            "cannot be used with",
        ),
    ] {
        let (ok, text) = run(&args, dir.path());
        assert!(!ok, "{args:?} succeeded: {text}");
        assert!(text.contains(says), "{args:?}: {text}");
    }
    // A key file others can read, of one repeated byte: used, with warnings that say why.
    let weak = dir.path().join("weak.key");
    std::fs::write(&weak, "00".repeat(32)).unwrap();
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        std::fs::set_permissions(&weak, std::fs::Permissions::from_mode(0o644)).unwrap();
    }
    let w = weak.to_str().unwrap();
    let (_, text) = run(
        &[
            "slave",
            "--listen",
            "127.0.0.1:0",
            "--key",
            w,
            "--duration",
            "0.1",
        ],
        dir.path(),
    );
    assert!(text.contains("one byte repeated"), "{text}");
    #[cfg(unix)]
    assert!(text.contains("chmod 600"), "{text}");
}
