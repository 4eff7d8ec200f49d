//! A cell's two ends on loopback (`tcp/127.0.0.1`, no scouting): payloads both ways, the
//! slave's token lost when its session closes, the take-over rule, the lab's view.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)]

use std::time::{Duration, Instant};

use lab::{Error, Lab, LabConfig, LabWatch, MasterCarrier, Mode, PeerState, SlaveCarrier};

/// A free loopback port (bound, then released for Zenoh to listen on).
fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

fn listening(lab: &str, port: u16, mode: Mode) -> Lab {
    Lab::open(&LabConfig {
        mode,
        listen: vec![format!("tcp/127.0.0.1:{port}")],
        ..LabConfig::new(lab)
    })
    .unwrap()
}

fn connected(lab: &str, port: u16, mode: Mode) -> Lab {
    Lab::open(&LabConfig {
        mode,
        connect: vec![format!("tcp/127.0.0.1:{port}")],
        ..LabConfig::new(lab)
    })
    .unwrap()
}

const ASK: Duration = Duration::from_millis(300);

fn until(what: &str, mut f: impl FnMut() -> bool) {
    let end = Instant::now() + Duration::from_secs(5);
    while !f() {
        assert!(Instant::now() < end, "timed out waiting for {what}");
        std::thread::sleep(Duration::from_millis(1));
    }
}

#[test]
fn payloads_cross_both_ways_and_a_closed_slave_is_lost_at_once() {
    let port = free_port();
    let slave_lab = listening("t1", port, Mode::Peer);
    let mut slave = SlaveCarrier::open(&slave_lab, "c1").unwrap();
    let master_lab = connected("t1", port, Mode::Peer);
    let mut master = MasterCarrier::open(&master_lab, "c1", "ann", false, ASK).unwrap();
    until("the slave's token", || master.slave() == PeerState::Alive);
    until("the master's token", || slave.master() == Some("ann"));
    // Subscriptions propagate asynchronously: send until the first one arrives.
    let mut got = None;
    until("a command", || {
        master.send(&[1, 2, 3, 4, 5, 6, 7, 8]).unwrap();
        got = slave.recv(Some(Instant::now() + Duration::from_millis(20)));
        got.is_some()
    });
    assert_eq!(got.unwrap(), vec![1, 2, 3, 4, 5, 6, 7, 8]);
    slave.send(&[9; 16]).unwrap();
    let ack = master.recv(Some(Instant::now() + Duration::from_secs(2)));
    assert_eq!(ack, Some(vec![9; 16]));
    // The slave goes: its master sees it lost well within 100 ms.
    drop(slave);
    let gone = Instant::now();
    slave_lab.close();
    until("the slave lost", || {
        matches!(master.slave(), PeerState::Lost(_))
    });
    let PeerState::Lost(at) = master.slave() else {
        unreachable!()
    };
    let after = at.duration_since(gone);
    assert!(after < Duration::from_millis(100), "lost after {after:?}");
}

#[test]
fn a_second_master_is_refused_unless_it_takes_over() {
    let port = free_port();
    let router = listening("t2", port, Mode::Router);
    let slave_lab = connected("t2", port, Mode::Client);
    let _slave = SlaveCarrier::open(&slave_lab, "c1").unwrap();
    let a_lab = connected("t2", port, Mode::Client);
    let mut a = MasterCarrier::open(&a_lab, "c1", "ann", false, ASK).unwrap();
    let b_lab = connected("t2", port, Mode::Client);
    // The token of a reaches b through the router: wait until b's question sees it. Until
    // then b's open succeeds and its carrier is dropped at once; the token that one declared
    // can still be seen by the next question (its undeclaration travels too), and refuses b
    // in b's own name: not the refusal this waits for.
    let mut refused = None;
    until("the refusal", || {
        match MasterCarrier::open(&b_lab, "c1", "bob", false, ASK) {
            Err(Error::CellHasMaster { operator, .. }) if operator == "bob" => {}
            Err(e) => refused = Some(e),
            Ok(_) => {}
        }
        refused.is_some()
    });
    match refused.unwrap() {
        Error::CellHasMaster { cell, operator } => {
            assert_eq!((cell.as_str(), operator.as_str()), ("c1", "ann"));
        }
        e => panic!("{e}"),
    }
    assert_eq!(a.taken_over(), None, "a refused master takes nothing over");
    a.send(&[0; 8]).unwrap();
    // Another cell is free for bob.
    let _other = MasterCarrier::open(&b_lab, "c2", "bob", false, ASK).unwrap();
    let mut b = MasterCarrier::open(&b_lab, "c1", "bob", true, ASK).unwrap();
    until("ann sees the take-over", || a.taken_over() == Some("bob"));
    assert!(matches!(a.send(&[0; 8]), Err(Error::TakenOver { .. })));
    assert_eq!(
        b.taken_over(),
        None,
        "the new master is not taken over by the old"
    );
    b.send(&[0; 8]).unwrap();
    drop(router);
}

/// Peer mode as docs/lab.md's one-machine example has it: the slave listens, the masters and
/// the lab view only connect to it, so they reach the slave and not one another. The slave
/// relays who commands: a second master is refused, a take-over is seen by the master it
/// replaces, and the lab view names the operator.
#[test]
fn in_peer_mode_the_slave_relays_the_one_master_rule_to_masters_that_reach_only_it() {
    let port = free_port();
    let slave_lab = listening("t5", port, Mode::Peer);
    let mut slave = SlaveCarrier::open(&slave_lab, "c1").unwrap();
    let a_lab = connected("t5", port, Mode::Peer);
    let mut a = MasterCarrier::open(&a_lab, "c1", "ann", false, ASK).unwrap();
    until("the slave sees ann", || slave.master() == Some("ann"));
    let b_lab = connected("t5", port, Mode::Peer);
    match MasterCarrier::open(&b_lab, "c1", "bob", false, ASK) {
        Err(Error::CellHasMaster { cell, operator }) => {
            assert_eq!((cell.as_str(), operator.as_str()), ("c1", "ann"));
        }
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("a second master was let in beside ann"),
    }
    assert_eq!(a.taken_over(), None, "a refused master takes nothing over");
    let watch_lab = connected("t5", port, Mode::Peer);
    let mut watch = LabWatch::open(&watch_lab).unwrap();
    until("the lab view names ann", || {
        watch.poll(None);
        watch.cells().get("c1").and_then(|c| c.operator.as_deref()) == Some("ann")
    });
    let mut b = MasterCarrier::open(&b_lab, "c1", "bob", true, ASK).unwrap();
    until("ann sees the take-over", || {
        slave.master();
        a.taken_over() == Some("bob")
    });
    assert!(matches!(a.send(&[0; 8]), Err(Error::TakenOver { .. })));
    assert_eq!(b.taken_over(), None, "the new master is not taken over");
    b.send(&[0; 8]).unwrap();
    until("the lab view names bob", || {
        watch.poll(None);
        watch.cells().get("c1").and_then(|c| c.operator.as_deref()) == Some("bob")
    });
}

#[test]
fn the_lab_watch_sees_cells_and_their_status() {
    let port = free_port();
    let router = listening("t3", port, Mode::Router);
    let s_lab = connected("t3", port, Mode::Client);
    let slave = SlaveCarrier::open(&s_lab, "west").unwrap();
    let w_lab = connected("t3", port, Mode::Client);
    let mut watch = LabWatch::open(&w_lab).unwrap();
    until("the cell's status", || {
        slave
            .publish_status(br#"{"hand":"dlr","state":"STANDBY","holds":2,"hold":false}"#)
            .unwrap();
        watch.poll(Some(Instant::now() + Duration::from_millis(20)));
        watch.cells().get("west").is_some_and(|c| c.state.is_some())
    });
    let c = &watch.cells()["west"];
    assert_eq!(c.hand.as_deref(), Some("dlr"));
    assert_eq!(c.holds, Some(2));
    assert!(c.slave_alive);
    drop(router);
}

/// Through a router, the lab's view sees a client slave go when it closes its session (a
/// liveliness subscriber with `history(true)` never did: CI, 2026-12-21, 5 of 5 runs).
#[test]
fn the_lab_watch_through_a_router_sees_a_slave_go() {
    let port = free_port();
    let router = listening("t4", port, Mode::Router);
    let s_lab = connected("t4", port, Mode::Client);
    let slave = SlaveCarrier::open(&s_lab, "west").unwrap();
    let w_lab = connected("t4", port, Mode::Client);
    let mut watch = LabWatch::open(&w_lab).unwrap();
    until("the slave's token", || {
        watch.poll(Some(Instant::now() + Duration::from_millis(20)));
        watch.cells().get("west").is_some_and(|c| c.slave_alive)
    });
    drop(slave);
    s_lab.close();
    until("the slave gone", || {
        watch.poll(None);
        !watch.cells()["west"].slave_alive
    });
    drop(router);
}
