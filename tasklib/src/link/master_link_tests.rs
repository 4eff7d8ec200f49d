#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use crate::gesture::{Dof, FingerMode, Gesture};
use crate::link::{SlaveEvent, SlaveLink, SlaveLinkConfig};
use crate::state::SlaveState;

fn g(code: &str) -> Gesture {
    code.parse().unwrap()
}

/// A master with its link end, as a master process holds them.
struct End {
    master: Master,
    link: MasterLink,
}

impl End {
    fn new(key: Option<LinkKey>, seed: u64) -> Self {
        Self {
            master: Master::new(),
            link: MasterLink::new(MasterLinkConfig {
                key,
                nonces: Nonces::seeded(seed),
            }),
        }
    }

    fn master_mut(&mut self) -> &mut Master {
        &mut self.master
    }

    fn command(&mut self, dx: f32, now: f64) -> Outgoing {
        let c = self.master.command(dx);
        self.link.command(c, now)
    }

    /// Takes in one datagram: an ack's or a challenge's state goes to the master.
    fn receive(&mut self, bytes: &[u8], now: f64) -> Result<MasterEvent, DropReason> {
        let e = self.link.receive(bytes, now)?;
        match e {
            MasterEvent::Ack(a) => {
                self.master.on_ack(a.state);
            }
            MasterEvent::Session { state, .. } => {
                self.master.on_ack(state);
            }
            MasterEvent::Control { .. } => {}
        }
        Ok(e)
    }

    fn stats(&self) -> MasterLinkStats {
        self.link.stats(&self.master)
    }
}

fn slave(key: Option<LinkKey>) -> SlaveLink {
    SlaveLink::new(SlaveLinkConfig {
        key,
        nonces: Nonces::seeded(77),
        ..SlaveLinkConfig::default()
    })
}

fn key() -> LinkKey {
    LinkKey::from_bytes(&[9; 32]).unwrap()
}

/// One cycle on a perfect link: what the master sends at `t` arrives `one_way` later on a
/// slave clock `offset` ahead; every reply comes back after another `one_way`.
fn cycle(m: &mut End, s: &mut SlaveLink, t: f64, dx: f32, one_way: f64, offset: f64) {
    let out = m.command(dx, t);
    for d in out.iter() {
        let r = s.receive(d, t + one_way + offset);
        if let Some(reply) = r.reply {
            m.receive(&reply, t + 2.0 * one_way).unwrap();
        }
    }
}

#[test]
fn the_first_cycle_opens_a_session_and_sends_its_command() {
    for key in [None, Some(key())] {
        let mut m = End::new(key.clone(), 1);
        let mut s = slave(key);
        m.master_mut().apply(g("GRASP5")).unwrap();
        let first = m.command(0.0, 0.0);
        assert!(first.command().is_none() && first.hello().is_some());
        assert_eq!(first.len(), crate::link::HELLO_LEN);
        let r = s.receive(first.hello().unwrap(), 0.001);
        let e = m.receive(&r.reply.unwrap(), 0.002).unwrap();
        assert_eq!(
            e,
            MasterEvent::Session {
                state: SlaveState::Standby,
                hold: false
            }
        );
        assert!(m.link.in_session());
        // The command of that first cycle was not sent; the next one is, built knowing the
        // slave's state.
        let out = m.command(0.0, 0.04);
        assert!(out.hello().is_none());
        let r = s.receive(out.command().unwrap(), 0.003);
        assert!(matches!(r.event, SlaveEvent::Applied { seq: 1, .. }));
        m.receive(&r.reply.unwrap(), 0.004).unwrap();
        assert_eq!(s.state(), SlaveState::Grasp(FingerMode::Five));
        let st = m.stats();
        assert!(st.sync.is_in_sync() && st.in_session);
        assert_eq!((st.sent, st.acks, st.sessions, st.hellos), (1, 1, 1, 1));
        // A challenge to no waiting hello (here: to a replay of the hello) changes nothing.
        let again = s.receive(first.hello().unwrap(), 0.005).reply.unwrap();
        assert_eq!(
            m.receive(&again, 0.006).unwrap_err(),
            DropReason::UnknownNonce
        );
        assert!(m.stats().sync.is_in_sync());
    }
}

#[test]
fn in_sync_with_rtt_and_clock_offset() {
    for key in [None, Some(key())] {
        let mut m = End::new(key.clone(), 2);
        let mut s = slave(key);
        m.master_mut().apply(g("GRASP5")).unwrap();
        let mut t = 100.0;
        for i in 0..50 {
            if i == 10 {
                m.master_mut().apply(g("5:YTP")).unwrap();
            }
            cycle(&mut m, &mut s, t, i as f32 * 0.5, 0.003, 5.0);
            t += 0.04;
        }
        let st = m.stats();
        assert!(st.sync.is_in_sync());
        assert_eq!(
            (st.sent, st.acks, st.confirmed),
            (49, 49, 49),
            "the first cycle opened the session"
        );
        assert!(st.loss.abs() < 1e-12);
        assert!((st.rtt_p50.unwrap() - 0.006).abs() < 1e-9, "{st:?}");
        assert!((st.rtt_p99.unwrap() - 0.006).abs() < 1e-9);
        assert!((st.clock_offset.unwrap() - 5.0).abs() < 1e-5, "{st:?}");
        assert!((st.clock_offset_error.unwrap() - 0.003).abs() < 1e-9);
        assert_eq!(s.slave().target(Dof::YT), 24.5);
        assert_eq!(s.counters().applied, 49);
        assert_eq!(st.hellos, 1, "one hello, answered at once");
    }
}

#[test]
fn stale_acks_are_dropped_and_hold_is_resumed() {
    let mut m = End::new(None, 3);
    let mut s = slave(None);
    m.master_mut().apply(g("GRASP5")).unwrap();
    cycle(&mut m, &mut s, -0.04, 0.0, 0.001, 0.0); // opens the session
    cycle(&mut m, &mut s, 0.0, 0.0, 0.001, 0.0);
    let old = s.ack(0.001).unwrap();
    m.master_mut().apply(g("5:XTP")).unwrap();
    cycle(&mut m, &mut s, 0.04, 2.0, 0.001, 0.0);
    assert_eq!(m.receive(&old, 0.05).unwrap_err(), DropReason::Stale);
    let newest = s.ack(0.041).unwrap();
    assert_eq!(
        m.receive(&newest, 0.05).unwrap_err(),
        DropReason::Duplicate,
        "same seq, same time"
    );
    // Outage: three commands lost; the slave holds.
    for i in 0..3 {
        let _ = m.command(3.0 + i as f32, 0.08 + i as f64 * 0.04);
    }
    assert!(s.poll(0.142));
    // The link comes back: the first command is held (no RESUME yet), its ack says HOLD...
    let out = m.command(9.0, 0.20);
    assert!(!m.link.resuming());
    let r = s.receive(out.command().unwrap(), 0.201);
    assert!(matches!(r.event, SlaveEvent::Held { .. }));
    m.receive(&r.reply.unwrap(), 0.202).unwrap();
    assert!(m.stats().slave_hold && m.link.resuming());
    assert_eq!(s.slave().target(Dof::XT), 2.0, "held pose");
    // ...so the next one carries RESUME and applies.
    cycle(&mut m, &mut s, 0.24, 10.0, 0.001, 0.0);
    assert!(!s.hold() && !m.link.resuming() && !m.stats().slave_hold);
    assert_eq!(s.slave().target(Dof::XT), 10.0);
    let st = m.stats();
    assert_eq!(st.sent, 7);
    assert_eq!(st.confirmed, 4);
    assert!((st.loss - 3.0 / 7.0).abs() < 1e-12);
    assert_eq!(st.dropped.total(), 2);
    assert_eq!(
        st.sessions, 1,
        "an outage shorter than REKEY_AFTER keeps the session"
    );
}

#[test]
fn a_restarted_slave_is_found_again_by_a_new_session() {
    let k = key();
    let mut m = End::new(Some(k.clone()), 4);
    let mut s = slave(Some(k.clone()));
    m.master_mut().apply(g("GRASP5")).unwrap();
    let mut t = 0.0;
    for _ in 0..10 {
        cycle(&mut m, &mut s, t, 0.0, 0.001, 0.0);
        t += 0.04;
    }
    // The slave process restarts: it knows no session and drops every command.
    let mut s = SlaveLink::new(SlaveLinkConfig {
        nonces: Nonces::seeded(78),
        ..SlaveLinkConfig::keyed(k)
    });
    let mut cycles = 0;
    while s.state() != SlaveState::Grasp(FingerMode::Five) {
        cycle(&mut m, &mut s, t, 0.0, 0.001, 0.0);
        t += 0.04;
        cycles += 1;
        assert!(cycles < 40, "never found again: {:?}", s.counters());
    }
    let st = m.stats();
    assert_eq!(st.sessions, 2);
    assert!(st.sync.is_in_sync());
    assert!(s.counters().dropped.get(DropReason::NoSession) >= 1);
    // Found within the rekey time and a cycle, not more.
    assert!(
        f64::from(cycles) * 0.04 <= REKEY_AFTER + 0.08,
        "{cycles} cycles"
    );
}

#[test]
fn a_restarted_master_opens_its_own_session_and_releases_nothing() {
    let mut s = slave(None);
    let mut m = End::new(None, 5);
    m.master_mut().apply(g("GRASP5")).unwrap();
    let mut t = 0.0;
    for _ in 0..10 {
        cycle(&mut m, &mut s, t, 0.0, 0.001, 0.0);
        t += 0.04;
    }
    assert_eq!(s.state(), SlaveState::Grasp(FingerMode::Five));
    // A new master in standby: it learns from the challenge what the hand holds, so its
    // first commands keep the grasp instead of releasing it.
    let mut m = End::new(None, 6);
    for _ in 0..5 {
        cycle(&mut m, &mut s, t, 0.0, 0.001, 0.0);
        t += 0.04;
    }
    assert_eq!(
        s.state(),
        SlaveState::Grasp(FingerMode::Five),
        "nothing released"
    );
    assert_eq!(s.counters().sessions, 2);
    // Its operator's explicit standby releases.
    m.master_mut().apply(g("STANDBY")).unwrap();
    for _ in 0..3 {
        cycle(&mut m, &mut s, t, 0.0, 0.001, 0.0);
        t += 0.04;
    }
    assert_eq!(s.state(), SlaveState::Standby);
}

#[test]
fn without_a_slave_hellos_repeat_at_their_retry_time() {
    let mut m = End::new(None, 7);
    let mut hellos = 0;
    for i in 0..25 {
        let out = m.command(0.0, f64::from(i) * 0.04);
        assert!(out.command().is_none());
        hellos += usize::from(out.hello().is_some());
    }
    // 1 s of cycles: a hello at 0, 0.2, 0.4, 0.6, 0.8 (and not every cycle).
    assert_eq!(hellos, 5);
    assert_eq!(m.stats().sent, 0);
}
