#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The Dynamixel output against an emulated servo bus on a pseudo-terminal: `dynamixel2`
//! opens the pty's slave side as a serial port; a thread answers on the master side with
//! [`ServoBus`]. Checks torque enable, goal positions within limits, read-back, refusal of
//! out-of-limit targets, and that unplugging (closing the pty master) is reported.

use std::ffi::OsStr;
use std::fs::File;
use std::io::{Read, Write};
use std::os::unix::ffi::OsStrExt;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use hand_io::dynamixel::addr;
use hand_io::dynamixel::emulator::ServoBus;
use hand_io::{DynamixelConfig, DynamixelHand};
use rustix::event::{PollFd, PollFlags, poll};
use rustix::pty::{OpenptFlags, grantpt, openpt, ptsname, unlockpt};
use tasklib::effector::{EffectorLimits, EndEffector, JointCommand, JointState, LimitedEffector};

const MAP: &str = r#"
baud = 1000000
[[joint]]
name = "index_mcp"
id = 1
lower = -0.5
upper = 1.5
current_limit = 300
[[joint]]
name = "index_pip"
id = 2
sign = -1
zero = 1500
lower = 0.0
upper = 1.2
current_limit = 200
[[joint]]
name = "thumb_cmc"
id = 7
lower = -1.0
upper = 1.0
current_limit = 350
"#;

/// The emulated bus on the master side of a pty.
struct PtyBus {
    path: PathBuf,
    bus: Arc<Mutex<ServoBus>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl PtyBus {
    fn start(ids: &[u8]) -> Self {
        let master =
            openpt(OpenptFlags::RDWR | OpenptFlags::NOCTTY | OpenptFlags::CLOEXEC).unwrap();
        grantpt(&master).unwrap();
        unlockpt(&master).unwrap();
        let name = ptsname(&master, Vec::new()).unwrap();
        let path = PathBuf::from(OsStr::from_bytes(name.as_bytes()));
        let bus = Arc::new(Mutex::new(ServoBus::new(ids, 2048)));
        let stop = Arc::new(AtomicBool::new(false));
        let (b, s) = (bus.clone(), stop.clone());
        let thread = std::thread::spawn(move || {
            let mut file = File::from(master);
            let mut buf = [0u8; 1024];
            while !s.load(Ordering::Relaxed) {
                let mut fds = [PollFd::new(&file, PollFlags::IN)];
                let timeout = rustix::event::Timespec {
                    tv_sec: 0,
                    tv_nsec: 10_000_000,
                };
                if poll(&mut fds, Some(&timeout)).unwrap_or(0) == 0 {
                    continue;
                }
                if !fds[0].revents().contains(PollFlags::IN) {
                    // The slave side is not open (yet / any more): POLLHUP.
                    std::thread::sleep(std::time::Duration::from_millis(2));
                    continue;
                }
                let n = match file.read(&mut buf) {
                    Ok(n) => n,
                    Err(_) => continue,
                };
                let answer = b.lock().unwrap().handle(&buf[..n]);
                if !answer.is_empty() {
                    let _ = file.write_all(&answer);
                }
            }
            // Dropping `file` closes the master: the cable is pulled.
        });
        Self {
            path,
            bus,
            stop,
            thread: Some(thread),
        }
    }

    fn unplug(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            t.join().unwrap();
        }
    }
}

impl Drop for PtyBus {
    fn drop(&mut self) {
        self.unplug();
    }
}

fn config() -> DynamixelConfig {
    DynamixelConfig::parse(MAP, std::path::Path::new("map.toml")).unwrap()
}

fn cmd(position: f32) -> JointCommand {
    JointCommand {
        position,
        stiffness: 2.0,
        damping: 0.05,
    }
}

#[test]
fn drives_servos_within_limits_reads_back_and_reports_unplugging() {
    let cfg = config();
    let mut pty = PtyBus::start(&[1, 2, 7]);
    let hand = DynamixelHand::open(&pty.path, cfg.clone()).unwrap();
    assert!(hand.torque());
    {
        let bus = pty.bus.lock().unwrap();
        for (id, limit) in [(1u8, 300u16), (2, 200), (7, 350)] {
            assert_eq!(
                bus.byte(id, addr::TORQUE_ENABLE),
                Some(1),
                "servo {id} torque"
            );
            assert_eq!(
                bus.byte(id, addr::OPERATING_MODE),
                Some(5),
                "servo {id} mode"
            );
            let t = bus.table(id).unwrap();
            let g = addr::GOAL_CURRENT as usize;
            assert_eq!(
                u16::from_le_bytes([t[g], t[g + 1]]),
                limit,
                "servo {id} current"
            );
        }
    }
    // Position limits only (the effort cap is the limit wrapper's own business).
    let limits = EffectorLimits {
        effort_fraction: None,
        ..EffectorLimits::default()
    };
    let mut hand = LimitedEffector::new(hand, limits);

    // In-range targets arrive as ticks and read back as radians.
    hand.command(&[cmd(0.5), cmd(0.6), cmd(-0.25)]).unwrap();
    let mut s = [JointState::default(); 3];
    hand.read_state(&mut s).unwrap();
    for (got, want) in s.iter().zip([0.5, 0.6, -0.25]) {
        assert!((got.position - want).abs() < 3e-3, "{s:?}");
    }
    {
        let bus = pty.bus.lock().unwrap();
        assert_eq!(bus.position(1), Some(2048 + 326));
        assert_eq!(bus.position(2), Some(1500 - 391));
    }
    // Far outside the limits: the limit wrapper clamps; the servo never sees more.
    hand.command(&[cmd(9.0), cmd(-9.0), cmd(f32::MAX)]).unwrap();
    hand.read_state(&mut s).unwrap();
    assert!((s[0].position - 1.5).abs() < 3e-3, "{s:?}");
    assert!(s[1].position.abs() < 3e-3, "{s:?}");
    assert!((s[2].position - 1.0).abs() < 3e-3, "{s:?}");
    // The bare hand refuses out-of-limit and non-finite targets and sends nothing.
    let before = pty.bus.lock().unwrap().writes.len();
    let e = hand
        .inner_mut()
        .command(&[cmd(2.0), cmd(0.1), cmd(0.0)])
        .unwrap_err()
        .to_string();
    assert!(e.contains("index_mcp") && e.contains("outside"), "{e}");
    assert!(
        hand.inner_mut()
            .command(&[cmd(f32::NAN), cmd(0.1), cmd(0.0)])
            .is_err()
    );
    assert_eq!(pty.bus.lock().unwrap().writes.len(), before);
    // Relax (all stiffness 0) switches torque off; a stiff command switches it on again.
    let relax = JointCommand {
        stiffness: 0.0,
        ..cmd(0.2)
    };
    hand.command(&[relax; 3]).unwrap();
    assert_eq!(
        pty.bus.lock().unwrap().byte(1, addr::TORQUE_ENABLE),
        Some(0)
    );
    hand.command(&[cmd(0.2); 3]).unwrap();
    assert_eq!(
        pty.bus.lock().unwrap().byte(1, addr::TORQUE_ENABLE),
        Some(1)
    );

    // Every goal position ever written lies within its joint's tick range.
    {
        let bus = pty.bus.lock().unwrap();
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
        assert!(goals >= 12, "{goals} goal writes");
        assert_eq!(bus.bad_packets, 0);
    }

    // Unplug: the next command fails, naming the loss, and health says so.
    pty.unplug();
    let e = hand.command(&[cmd(0.3); 3]).unwrap_err().to_string();
    assert!(
        e.contains("connection lost") && e.contains("dynamixel"),
        "{e}"
    );
    let h = hand.inner().health();
    assert!(!h.connected && h.losses == 1, "{h:?}");
    assert!(hand.command(&[cmd(0.3); 3]).is_err());
    assert_eq!(
        hand.inner().health().losses,
        1,
        "one loss, not one per cycle"
    );
}

#[test]
fn a_missing_servo_is_named() {
    let pty = PtyBus::start(&[1, 2]);
    let e = DynamixelHand::open(&pty.path, config())
        .unwrap_err()
        .to_string();
    assert!(e.contains("servo 7") && e.contains("PING"), "{e}");
}

#[test]
fn a_missing_port_is_named() {
    let e = DynamixelHand::open(std::path::Path::new("/dev/nonexistent-tty"), config())
        .unwrap_err()
        .to_string();
    assert!(e.contains("/dev/nonexistent-tty"), "{e}");
}

#[test]
fn the_effort_cap_never_pushes_a_target_outside_the_limits() {
    // Servo 2 powers up at 2048 ticks = −0.84 rad, outside its joint's 0..1.2: the limit
    // wrapper's effort cap around that measurement must still send a target within 0..1.2.
    let pty = PtyBus::start(&[1, 2, 7]);
    let hand = DynamixelHand::open(&pty.path, config()).unwrap();
    let mut hand = LimitedEffector::new(hand, EffectorLimits::default());
    hand.command(&[cmd(0.5), cmd(0.6), cmd(-0.25)]).unwrap();
    let mut s = [JointState::default(); 3];
    hand.read_state(&mut s).unwrap();
    assert!((0.0..=1.2).contains(&s[1].position), "{s:?}");
}
