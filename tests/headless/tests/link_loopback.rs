//! The link over real loopback UDP sockets (issue 6, section 3).
//!
//! Master and slave endpoints ([`tasklib::link`]) exchange datagrams through a
//! fault-injecting UDP proxy on 127.0.0.1 (ephemeral ports) that drops 30 %, duplicates,
//! reorders and delays (up to 200 ms), corrupts, truncates, pads and injects random
//! datagrams, seeded. One thread drives everything on a simulated clock; every receive is
//! a blocking read with a timeout for a datagram known to be on its way (readiness, never a
//! sleep). `link_realtime.rs` runs the slave in its own thread on the real clock.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::collections::HashMap;
use std::net::{SocketAddr, UdpSocket};
use std::time::Duration;

use headless::MasterEnd;
use tasklib::Gesture;
use tasklib::link::{
    CommandDatagram, DropReason, LinkKey, MasterLinkConfig, Nonces, SlaveEvent, SlaveLink,
    SlaveLinkConfig, encode_command, encode_hello,
};
use tasklib::state::SlaveState;
use tasklib::wire::TaskCommand;

/// Simulated cycle (10 ms; the paper's 40 ms works the same, only slower to test).
const DT: f64 = 0.010;
/// Simulated one-way latency of the proxy.
const LATENCY: f64 = 0.001;
/// How long a read waits for a datagram that was sent (a lost one fails the test).
const READ_TIMEOUT: Duration = Duration::from_secs(2);

#[path = "link_loopback/faults.rs"]
mod faults;

use faults::{Faults, HARSH, Pipe};

fn bind() -> UdpSocket {
    let s = UdpSocket::bind("127.0.0.1:0").unwrap();
    s.set_read_timeout(Some(READ_TIMEOUT)).unwrap();
    s
}

fn recv(s: &UdpSocket) -> (Vec<u8>, SocketAddr) {
    let mut buf = [0u8; 512];
    let (n, from) = s.recv_from(&mut buf).expect("a datagram that was sent");
    (buf[..n].to_vec(), from)
}

fn addr(s: &UdpSocket) -> SocketAddr {
    s.local_addr().unwrap()
}

fn g(code: &str) -> Gesture {
    code.parse().unwrap()
}

/// The operator: a repeating session (3-finger grasp, two DoF, release through the
/// formation, re-grasp, a third DoF, 5-finger Z-rotate, pistol) with absolute Eq. 2
/// displacements.
fn script(k: u64) -> (Option<Gesture>, f32) {
    let c = k % 300;
    let ramp = |from: u64, step: f32| (c - from) as f32 * step;
    match c {
        0 => (Some(g("STANDBY")), 0.0),
        2 => (Some(g("FORM3")), 0.0),
        5 => (Some(g("GRASP3")), 0.0),
        10..70 => (Some(g("3:XTP")), ramp(10, 0.25)),
        75..130 => (Some(g("3:YRN")), ramp(75, 0.2)),
        130 => (Some(g("FORM3")), 0.0),
        135 => (Some(g("GRASP3")), 0.0),
        140..200 => (Some(g("3:ZTP")), ramp(140, 0.3)),
        200 => (Some(g("STANDBY")), 0.0),
        205 => (Some(g("GRASP5")), 0.0),
        210..250 => (Some(g("5:ZRP")), ramp(210, 0.5)),
        250 => (Some(g("STANDBY")), 0.0),
        255 => (Some(g("GRASPPISTOL")), 0.0),
        260..270 => (Some(g("TRIGSQ")), 1.0),
        270 => (Some(g("TRIGREL")), 0.0),
        280 => (Some(g("STANDBY")), 0.0),
        _ => (None, 0.0),
    }
}

/// Master, proxy and slave on four loopback sockets, with the checks of every receipt.
struct Sim {
    master_sock: UdpSocket,
    proxy_m: UdpSocket,
    proxy_s: UdpSocket,
    slave_sock: UdpSocket,
    fwd: Pipe,
    back: Pipe,
    m: MasterEnd,
    s: SlaveLink,
    t: f64,
    k: u64,
    /// What the master sent, by (its session number, sequence number).
    sent: HashMap<(u64, u32), (TaskCommand, bool)>,
    /// The master session the slave's running session is, and the slave's session count then.
    slave_session: (u64, u64),
    last_seq: u32,
    hold_engaged: Vec<(f64, f64)>,
    command_bytes: u64,
    ack_bytes: u64,
    genuine: Vec<Vec<u8>>,
}

impl Sim {
    fn new(key: Option<LinkKey>, seed: u64) -> Self {
        Self {
            master_sock: bind(),
            proxy_m: bind(),
            proxy_s: bind(),
            slave_sock: bind(),
            fwd: Pipe::new(seed),
            back: Pipe::new(seed ^ 0xABCD),
            m: MasterEnd::new(MasterLinkConfig {
                key: key.clone(),
                nonces: Nonces::seeded(seed),
            }),
            s: SlaveLink::new(SlaveLinkConfig {
                key,
                // This simulation cycles every 10 ms: the rate limit is half of that.
                min_interval: DT / 2.0,
                nonces: Nonces::seeded(seed ^ 1),
                ..SlaveLinkConfig::default()
            }),
            t: 0.0,
            k: 0,
            sent: HashMap::new(),
            slave_session: (0, 0),
            last_seq: 0,
            hold_engaged: Vec::new(),
            command_bytes: 0,
            ack_bytes: 0,
            genuine: Vec::new(),
        }
    }

    fn poll(&mut self, now: f64) {
        let was = self.s.hold();
        if self.s.poll(now) && !was {
            let heard = self.s.last_heard().unwrap();
            self.hold_engaged.push((now, heard));
        }
    }

    /// The master session of an applied command `(seq, command)`: the slave's session is the
    /// earliest master session, from the one it ran before, that sent exactly this.
    fn master_session(&mut self, seq: u32, command: TaskCommand) -> Option<(TaskCommand, bool)> {
        let slave_sessions = self.s.counters().sessions;
        if slave_sessions != self.slave_session.1 {
            let from = self.slave_session.0 + 1;
            let to = self.m.stats().sessions;
            let found = (from..=to).find(|k| {
                self.sent
                    .get(&(*k, seq))
                    .is_some_and(|(c, _)| *c == command)
            })?;
            self.slave_session = (found, slave_sessions);
            self.last_seq = 0;
        }
        self.sent.get(&(self.slave_session.0, seq)).copied()
    }

    /// Hands one datagram to the slave and checks what it did; returns the reply.
    fn slave_receive(&mut self, bytes: &[u8], now: f64) -> Option<tasklib::link::Datagram> {
        self.poll(now);
        let (state, targets, hold) = (self.s.state(), self.s.targets(), self.s.hold());
        let r = self.s.receive(bytes, now);
        let unchanged = |s: &SlaveLink| {
            assert_eq!(s.state(), state, "uncommanded state change: {r:?}");
            assert_eq!(s.targets(), targets, "uncommanded motion: {r:?}");
        };
        match r.event {
            SlaveEvent::Applied {
                seq,
                command,
                transition,
            } => {
                let (sent, resume) = self
                    .master_session(seq, command)
                    .expect("applied something the master did not send");
                assert!(
                    seq > self.last_seq,
                    "applied out of order: {seq} after {}",
                    self.last_seq
                );
                self.last_seq = seq;
                assert_eq!(command, sent, "applied something the master did not send");
                assert!(!hold || resume, "resumed without RESUME");
                let mut want = if transition.released {
                    [0.0; 6]
                } else {
                    targets
                };
                if let SlaveState::Manipulate { manip, .. } = command.state {
                    want[manip.dof.index()] = command.dx;
                }
                assert_eq!(self.s.targets(), want, "targets other than commanded");
            }
            SlaveEvent::Refused { seq, .. }
            | SlaveEvent::Held { seq }
            | SlaveEvent::Deferred { seq } => {
                if self.s.counters().sessions == self.slave_session.1 {
                    assert!(seq > self.last_seq, "accepted out of order");
                }
                self.last_seq = seq;
                assert!(!matches!(r.event, SlaveEvent::Held { .. }) || hold);
                unchanged(&self.s);
            }
            SlaveEvent::Dropped(_)
            | SlaveEvent::Handshake { .. }
            | SlaveEvent::JointApplied { .. }
            | SlaveEvent::Control { .. } => unchanged(&self.s),
        }
        r.reply
    }

    /// Records the master's last command (just sealed) under its session.
    fn record(&mut self) {
        let (seq, cmd) = self.m.last_command().unwrap();
        let session = self.m.stats().sessions;
        self.sent
            .insert((session, seq), (cmd.quantized(), self.m.resuming()));
    }

    /// One cycle: master → proxy → slave → proxy → master, all over the sockets.
    fn cycle(&mut self, gesture: Option<Gesture>, dx: f32) {
        let _ = self.m.master_mut().step(gesture);
        let out = self.m.command(dx, self.t);
        if let Some(d) = out.command() {
            self.record();
            self.command_bytes += d.len() as u64;
            if self.genuine.len() < 20 {
                self.genuine.push(d.to_vec());
            }
        }
        for d in out.iter() {
            self.master_sock.send_to(d, addr(&self.proxy_m)).unwrap();
            let (bytes, _) = recv(&self.proxy_m);
            self.fwd.push(&bytes, self.t);
        }
        let arrive = self.t + LATENCY;
        let out = self.fwd.due(arrive);
        for b in &out {
            self.proxy_s.send_to(b, addr(&self.slave_sock)).unwrap();
        }
        let mut replies = 0;
        for _ in 0..out.len() {
            let (b, from) = recv(&self.slave_sock);
            if let Some(reply) = self.slave_receive(&b, arrive) {
                self.ack_bytes += reply.len() as u64;
                self.slave_sock.send_to(&reply, from).unwrap();
                replies += 1;
            }
        }
        self.poll(arrive);
        for _ in 0..replies {
            let (b, _) = recv(&self.proxy_s);
            self.back.push(&b, arrive);
        }
        let back = self.back.due(arrive + LATENCY);
        for b in &back {
            self.proxy_m.send_to(b, addr(&self.master_sock)).unwrap();
        }
        for _ in 0..back.len() {
            let (b, _) = recv(&self.master_sock);
            let _ = self.m.receive(&b, arrive + LATENCY);
        }
        self.t += DT;
        self.k += 1;
    }

    fn scripted(&mut self, n: u64) {
        for _ in 0..n {
            let (gesture, dx) = script(self.k);
            self.cycle(gesture, dx);
        }
    }

    fn converged(&self) -> bool {
        let mut ok = self.m.stats().sync.is_in_sync()
            && self.s.state() == self.m.master().slave_projection()
            && !self.s.hold();
        if let (SlaveState::Manipulate { manip, .. }, Some((_, cmd))) =
            (self.s.state(), self.m.last_command())
        {
            ok &= self.s.targets()[manip.dof.index()] == cmd.quantized().dx;
        }
        ok
    }

    fn set_faults(&mut self, f: Faults) {
        self.fwd.faults = f;
        self.back.faults = f;
    }
}

fn run_scenario(key: Option<LinkKey>, seed: u64) {
    let keyed = key.is_some();
    let label = if keyed { "keyed" } else { "unkeyed" };
    let mut sim = Sim::new(key, seed);

    // A. Clean: lossless, the slave follows every cycle.
    sim.scripted(300);
    assert!(sim.converged(), "clean link in sync");
    assert_eq!(sim.s.counters().dropped.total(), 0);
    // The first cycle opens the session (a hello, no command); every other sends one command.
    let per_cycle = sim.command_bytes as f64 / (sim.k - 1) as f64;
    let ack_per_cycle = sim.ack_bytes as f64 / sim.k as f64;
    assert_eq!(
        per_cycle, 16.0,
        "one 16-byte command per cycle, keyed or not"
    );

    // B. Harsh faults both ways for 3000 cycles (every receipt is checked in `Sim`).
    sim.set_faults(HARSH);
    sim.scripted(3000);
    let holds_under_faults = sim.s.counters().holds;

    // C. Clean again: re-converges within a few cycles and stays converged.
    sim.set_faults(Faults::default());
    let mut settle = None;
    for i in 0..400 {
        sim.scripted(1);
        if settle.is_none() && sim.converged() {
            settle = Some(i + 1);
        } else if settle.is_some() {
            assert!(sim.converged(), "diverged again at clean cycle {i}");
        }
    }
    let settle = settle.expect("re-converges after the faults");
    assert!(settle <= 30, "re-converged after {settle} cycles");

    // D. Outage while manipulating; the operator releases during it.
    while !matches!(sim.s.state(), SlaveState::Manipulate { .. }) {
        sim.scripted(1);
    }
    let (held_state, held_targets) = (sim.s.state(), sim.s.targets());
    let holds_before = sim.s.counters().holds;
    let resumes_before = sim.s.counters().resumes;
    sim.fwd.outage = true;
    sim.back.outage = true;
    for i in 0..35 {
        let gesture = if i == 5 { Some(g("STANDBY")) } else { None };
        sim.cycle(gesture, 0.0);
        assert_eq!((sim.s.state(), sim.s.targets()), (held_state, held_targets));
    }
    assert!(sim.s.hold(), "hold engaged during the outage");
    assert_eq!(sim.s.counters().holds, holds_before + 1);
    let &(at, heard) = sim.hold_engaged.last().unwrap();
    let reaction = at - heard;
    assert!(
        (0.1 - tasklib::link::HOLD_EARLY - 1e-9..=0.1 + 1e-9).contains(&reaction),
        "hold after {reaction} s of silence"
    );
    sim.fwd.outage = false;
    sim.back.outage = false;
    let mut cycles_to_release = 0;
    while sim.s.state() != SlaveState::Standby {
        assert_eq!(
            sim.s.targets(),
            held_targets,
            "the pose is kept until the release"
        );
        sim.cycle(None, 0.0);
        cycles_to_release += 1;
        assert!(cycles_to_release <= 5, "resumes within a few cycles");
    }
    assert!(!sim.s.hold());
    assert_eq!(sim.s.counters().resumes, resumes_before + 1);
    assert_eq!(
        sim.s.targets(),
        [0.0; 6],
        "released by the master's explicit standby"
    );
    assert!(
        cycles_to_release >= 2,
        "the first datagram after the outage is held"
    );

    // E. Strangers and replays.
    let before = (sim.s.state(), sim.s.targets(), sim.s.counters().applied);
    let rogue_key = LinkKey::from_bytes(&[0x5A; 32]).unwrap();
    let rogue_sock = bind();
    let n_rogue = 50;
    for i in 0..n_rogue {
        // A stranger's hellos and commands, tagged with another key.
        let d = if i % 2 == 0 {
            encode_hello(&[i as u8; 16], &rogue_key)
        } else {
            let command = TaskCommand::new(SlaveState::Standby);
            let c = CommandDatagram {
                seq: 1_000_000 + i as u32,
                resume: true,
                command,
            };
            encode_command(&c, &rogue_key)
        };
        rogue_sock.send_to(&d, addr(&sim.slave_sock)).unwrap();
        let (b, _) = recv(&sim.slave_sock);
        assert!(
            sim.slave_receive(&b, sim.t + LATENCY).is_none(),
            "no reply to a stranger"
        );
    }
    let dropped_before = sim.s.counters().dropped.clone();
    for old in sim.genuine.clone() {
        rogue_sock.send_to(&old, addr(&sim.slave_sock)).unwrap();
        let (b, _) = recv(&sim.slave_sock);
        assert!(
            sim.slave_receive(&b, sim.t + LATENCY).is_none(),
            "no ack to a replay"
        );
    }
    assert_eq!(
        (sim.s.state(), sim.s.targets(), sim.s.counters().applied),
        before
    );
    let c = sim.s.counters().clone();
    let foreign = if keyed {
        DropReason::BadTag
    } else {
        DropReason::Keyed
    };
    assert!(
        c.dropped.get(foreign) >= n_rogue as u64,
        "{:?}",
        c.dropped.by_name()
    );
    let replayed = [DropReason::Stale, DropReason::Duplicate, DropReason::BadTag]
        .iter()
        .map(|r| c.dropped.get(*r) - dropped_before.get(*r))
        .sum::<u64>();
    assert_eq!(
        replayed, 20,
        "every replay is dropped: stale, or of an old session"
    );

    // The faults were all seen, and all counted.
    let integrity = DropReason::BadTag;
    for r in [
        DropReason::Truncated,
        DropReason::Oversize,
        DropReason::Duplicate,
        DropReason::Stale,
        integrity,
    ] {
        assert!(
            c.dropped.get(r) > 0,
            "{label}: no {r} counted: {:?}",
            c.dropped.by_name()
        );
    }
    let st = sim.m.stats();
    let bytes_per_s = per_cycle / DT;
    println!(
        "{label}: command payload {per_cycle} B/cycle = {bytes_per_s:.0} B/s at {:.0} Hz \
         ({:.0} B/s at the paper's 25 Hz; 15 joint angles as f32: 60 B/cycle = 1500 B/s); \
         ack {ack_per_cycle:.1} B/cycle",
        1.0 / DT,
        per_cycle * 25.0,
    );
    println!(
        "{label}: proxy fwd [drop dup corrupt trunc pad delay garbage] = {:?}, back = {:?}",
        sim.fwd.injected, sim.back.injected
    );
    println!(
        "{label}: slave received {} accepted {} applied {} refused {} held {} holds {} \
         (under faults {holds_under_faults}) resumes {}; dropped {:?}",
        c.received,
        c.accepted,
        c.applied,
        c.refused,
        c.held,
        c.holds,
        c.resumes,
        c.dropped.by_name()
    );
    println!(
        "{label}: master sent {} acks {} loss {:.1} % rtt p50 {:.1} ms p99 {:.1} ms (simulated \
         clock) sessions {}; re-converged {settle} cycles after the faults; hold after \
         {:.0} ms of silence; released {cycles_to_release} cycles after the outage",
        st.sent,
        st.acks,
        st.loss * 100.0,
        st.rtt_p50.unwrap() * 1e3,
        st.rtt_p99.unwrap() * 1e3,
        st.sessions,
        reaction * 1e3,
    );
}

#[test]
fn faults_on_loopback_unkeyed() {
    run_scenario(None, 0x1234_5678);
}

#[test]
fn faults_on_loopback_keyed() {
    run_scenario(Some(LinkKey::from_bytes(&[0x42; 32]).unwrap()), 0x8765_4321);
}
