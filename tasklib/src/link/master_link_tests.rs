#![allow(clippy::unwrap_used, clippy::expect_used)]

use super::*;
use crate::gesture::{Dof, Gesture};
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
    fn new(config: MasterLinkConfig) -> Self {
        Self {
            master: Master::new(),
            link: MasterLink::new(config),
        }
    }

    fn master_mut(&mut self) -> &mut Master {
        &mut self.master
    }

    fn command(&mut self, dx: f32, now: f64) -> Datagram {
        let c = self.master.command(dx);
        self.link.command(c, now)
    }

    fn receive_ack(&mut self, bytes: &[u8], now: f64) -> Result<AckDatagram, DropReason> {
        let a = self.link.receive_ack(bytes, now)?;
        self.master.on_ack(a.state);
        Ok(a)
    }

    fn stats(&self) -> MasterLinkStats {
        self.link.stats(&self.master)
    }

    fn resuming(&self) -> bool {
        self.link.resuming()
    }
}

fn key() -> LinkKey {
    LinkKey::from_bytes(&[9; 32]).unwrap()
}

/// One cycle on a perfect link: command out at `t`, arriving `one_way` later on a slave
/// clock `offset` ahead, ack back after another `one_way`.
fn cycle(m: &mut End, s: &mut SlaveLink, t: f64, dx: f32, one_way: f64, offset: f64) {
    let d = m.command(dx, t);
    let r = s.receive(&d, t + one_way + offset);
    assert!(r.reply);
    let a = s.ack(t + one_way + offset);
    m.receive_ack(&a, t + 2.0 * one_way).unwrap();
}

#[test]
fn in_sync_with_rtt_and_clock_offset() {
    for key in [None, Some(key())] {
        let mut m = End::new(MasterLinkConfig {
            key: key.clone(),
            first_seq: 1,
        });
        let mut s = SlaveLink::new(SlaveLinkConfig {
            key,
            hold_after: HOLD,
        });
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
        assert_eq!((st.sent, st.acks, st.confirmed), (50, 50, 50));
        assert!(st.loss.abs() < 1e-12);
        assert!((st.rtt_p50.unwrap() - 0.006).abs() < 1e-9, "{st:?}");
        assert!((st.rtt_p99.unwrap() - 0.006).abs() < 1e-9);
        assert!((st.clock_offset.unwrap() - 5.0).abs() < 1e-5, "{st:?}");
        assert!((st.clock_offset_error.unwrap() - 0.003).abs() < 1e-9);
        assert_eq!(s.slave().target(Dof::YT), 24.5);
        assert_eq!(s.counters().applied, 50);
    }
}

const HOLD: f64 = crate::link::HOLD_AFTER;

#[test]
fn stale_acks_are_dropped_and_hold_is_resumed() {
    let mut m = End::new(MasterLinkConfig::default());
    let mut s = SlaveLink::new(SlaveLinkConfig::default());
    m.master_mut().apply(g("GRASP5")).unwrap();
    cycle(&mut m, &mut s, 0.0, 0.0, 0.001, 0.0);
    let old = s.ack(0.001);
    m.master_mut().apply(g("5:XTP")).unwrap();
    cycle(&mut m, &mut s, 0.04, 2.0, 0.001, 0.0);
    assert_eq!(m.receive_ack(&old, 0.05).unwrap_err(), DropReason::Stale);
    let newest = s.ack(0.041);
    assert_eq!(
        m.receive_ack(&newest, 0.05).unwrap_err(),
        DropReason::Duplicate,
        "same seq, same time"
    );
    // Outage: three commands lost; the slave holds.
    for i in 0..3 {
        let _ = m.command(3.0 + i as f32, 0.08 + i as f64 * 0.04);
    }
    assert!(s.poll(0.142));
    // The link comes back: the first command is held (no RESUME yet), its ack says HOLD...
    let d = m.command(9.0, 0.20);
    assert!(!m.resuming());
    let r = s.receive(&d, 0.201);
    assert!(matches!(r.event, SlaveEvent::Held { .. }));
    m.receive_ack(&s.ack(0.201), 0.202).unwrap();
    assert!(m.stats().slave_hold && m.resuming());
    assert_eq!(s.slave().target(Dof::XT), 2.0, "held pose");
    // ...so the next one carries RESUME and applies.
    cycle(&mut m, &mut s, 0.24, 10.0, 0.001, 0.0);
    assert!(!s.hold() && !m.resuming() && !m.stats().slave_hold);
    assert_eq!(s.slave().target(Dof::XT), 10.0);
    let st = m.stats();
    assert_eq!(st.sent, 7);
    assert_eq!(st.confirmed, 4);
    assert!((st.loss - 3.0 / 7.0).abs() < 1e-12);
    assert_eq!(st.dropped.total(), 2);
}

#[test]
fn a_restarted_master_catches_up() {
    for key in [None, Some(key())] {
        let mut s = SlaveLink::new(SlaveLinkConfig {
            key: key.clone(),
            hold_after: HOLD,
        });
        let mut m = End::new(MasterLinkConfig {
            key: key.clone(),
            first_seq: 1,
        });
        let mut t = 0.0;
        for _ in 0..10 {
            cycle(&mut m, &mut s, t, 0.0, 0.001, 0.0);
            t += 0.04;
        }
        // An old master's sequence far ahead (e.g. 30 000 cycles), then a restart at 1.
        let mut old = End::new(MasterLinkConfig {
            key: key.clone(),
            first_seq: 30_000,
        });
        cycle(&mut old, &mut s, t, 0.0, 0.001, 0.0);
        t += 0.04;
        let mut m = End::new(MasterLinkConfig {
            key: key.clone(),
            first_seq: 1,
        });
        m.master_mut().apply(g("GRASP5")).unwrap();
        for _ in 0..3 {
            let d = m.command(0.0, t);
            let r = s.receive(&d, t + 0.001);
            if r.reply {
                let _ = m.receive_ack(&s.ack(t + 0.001), t + 0.002);
            }
            t += 0.04;
        }
        assert_eq!(
            s.state(),
            SlaveState::Grasp(crate::gesture::FingerMode::Five),
            "{key:?}"
        );
        assert!(m.stats().resyncs >= 1);
        assert!(m.stats().sync.is_in_sync());
    }
}

#[test]
fn unkeyed_link_recovers_after_more_than_half_the_sequence_space() {
    let mut m = End::new(MasterLinkConfig::default());
    let mut s = SlaveLink::new(SlaveLinkConfig::default());
    m.master_mut().apply(g("GRASP5")).unwrap();
    let mut t = 0.0;
    for _ in 0..70_000 {
        cycle(&mut m, &mut s, t, 0.0, 0.0001, 0.0);
        t += 0.001;
    }
    assert_eq!(s.last_seq(), 70_000);
    for _ in 0..40_000 {
        let _ = m.command(0.0, t); // all lost
        t += 0.001;
    }
    m.master_mut().apply(g("5:ZRP")).unwrap();
    let mut applied = false;
    for _ in 0..4 {
        let d = m.command(4.0, t);
        let r = s.receive(&d, t);
        applied |= matches!(r.event, SlaveEvent::Applied { .. });
        if r.reply {
            m.receive_ack(&s.ack(t), t + 0.001).unwrap();
        }
        t += 0.01;
    }
    assert!(applied, "{:?}", s.counters());
    assert_eq!(
        s.counters().dropped.get(DropReason::Stale),
        1,
        "the first read as stale"
    );
    assert_eq!(s.slave().target(Dof::ZR), 4.0);
    assert!(m.stats().resyncs >= 1);
}
