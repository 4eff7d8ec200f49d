//! The control switch over the link: a control request is taken only if authentic and fresh,
//! under the hold and rate rules, and answered with a control ack of the control in force;
//! a master link learns the slave's control from it.

use super::*;
use crate::link::control_frame::{ControlDatagram, decode_control_ack, encode_control};
use crate::link::{MasterEvent, MasterLink, MasterLinkConfig, Outgoing};

fn request(seq: u32, joint: bool, resume: bool, keys: &SessionKeys) -> Datagram {
    encode_control(&ControlDatagram { seq, resume, joint }, &keys.command)
}

#[test]
fn a_fresh_request_switches_and_is_acked_with_the_control_in_force() {
    let mut s = SlaveLink::new(config(Some(key())));
    let keys = handshake(&mut s, &key(), 11, 0.0);
    assert!(!s.joint());
    let r = s.receive(&request(1, true, false, &keys), 0.0);
    assert_eq!(
        r.event,
        SlaveEvent::Control {
            seq: 1,
            joint: true,
            switched: true
        }
    );
    assert!(r.fresh() && s.joint());
    let a = decode_control_ack(&r.reply.unwrap(), &keys.ack).unwrap();
    assert!(a.joint && !a.hold && a.last_seq == 1);
    // A replay of it, and an older one, are dropped unanswered.
    let r = s.receive(&request(1, false, false, &keys), 0.03);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Duplicate));
    assert!(r.reply.is_none() && s.joint());
    s.receive(&dgram(2, grasp5(), false, &keys), 0.03);
    assert_eq!(
        s.counters().dropped.get(DropReason::WrongControl),
        1,
        "task commands are now the other control"
    );
    // Back to task space, and asking again for what is in force changes nothing.
    let r = s.receive(&request(3, false, false, &keys), 0.06);
    assert!(matches!(r.event, SlaveEvent::Control { switched: true, .. }) && !s.joint());
    let r = s.receive(&request(4, false, false, &keys), 0.09);
    assert!(matches!(
        r.event,
        SlaveEvent::Control {
            switched: false,
            ..
        }
    ));
    assert_eq!(s.counters().switches, 2);
    // Forged (another session's keys, or no key at all) requests do nothing.
    let other = session::derive(&key(), &[9; NONCE_LEN], &[9; NONCE_LEN]).unwrap();
    let r = s.receive(&request(9, true, false, &other), 0.12);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::BadTag));
    let open = encode_control(
        &ControlDatagram {
            seq: 10,
            resume: false,
            joint: true,
        },
        &LinkKey::insecure(),
    );
    let r = s.receive(&open, 0.12);
    assert_eq!(r.event, SlaveEvent::Dropped(DropReason::Insecure));
    assert!(!s.joint() && s.counters().switches == 2);
}

#[test]
fn a_request_waits_for_the_rate_limit_and_the_hold_keeps_the_control() {
    let mut s = SlaveLink::new(config(Some(key())));
    let keys = handshake(&mut s, &key(), 12, 0.0);
    s.receive(&dgram(1, grasp5(), false, &keys), 0.0);
    let r = s.receive(&request(2, true, false, &keys), 0.005);
    assert_eq!(r.event, SlaveEvent::Deferred { seq: 2 });
    let a = decode_control_ack(&r.reply.unwrap(), &keys.ack).unwrap();
    assert!(
        !a.joint,
        "the ack reports the control in force, not the one asked for"
    );
    assert_eq!(s.next_deadline(), Some(0.02));
    s.poll(0.021);
    assert!(s.joint(), "applied once the interval passed");
    assert!(s.poll(0.2), "the hold");
    let r = s.receive(&request(3, false, false, &keys), 0.21);
    assert_eq!(r.event, SlaveEvent::Held { seq: 3 });
    let a = decode_control_ack(&r.reply.unwrap(), &keys.ack).unwrap();
    assert!(a.joint && a.hold && s.joint());
    let r = s.receive(&request(4, false, true, &keys), 0.25);
    assert!(matches!(
        r.event,
        SlaveEvent::Control { switched: true, .. }
    ));
    assert!(!s.hold() && !s.joint());
}

#[test]
fn a_master_link_learns_the_slave_control_from_its_acks() {
    let mut s = SlaveLink::new(config(Some(key())));
    let mut m = MasterLink::new(MasterLinkConfig {
        nonces: Nonces::seeded(5),
        ..MasterLinkConfig::keyed(key())
    });
    let exchange = |m: &mut MasterLink, s: &mut SlaveLink, out: Outgoing, t: f64| {
        let mut events = Vec::new();
        for d in out.iter() {
            if let Some(reply) = s.receive(d, t).reply {
                events.push(m.receive(&reply, t + 0.001));
            }
        }
        events
    };
    // Before a session a request is a hello; the challenge opens it.
    let out = m.control(true, 0.0);
    assert!(out.command().is_none() && out.hello().is_some());
    exchange(&mut m, &mut s, out, 0.0);
    assert_eq!(m.slave_control(), None, "not reported yet");
    for (i, joint) in [true, false].into_iter().enumerate() {
        let t = 0.04 * (i + 1) as f64;
        let out = m.control(joint, t);
        let events = exchange(&mut m, &mut s, out, t);
        assert_eq!(events, [Ok(MasterEvent::Control { joint, hold: false })]);
        assert_eq!((m.slave_control(), s.joint()), (Some(joint), joint));
    }
    let stats = m.stats(&crate::master::Master::new());
    assert_eq!((stats.acks, stats.confirmed), (2, 2));
}
