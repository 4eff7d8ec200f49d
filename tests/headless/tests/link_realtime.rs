//! The link on the real clock over loopback UDP (issue 6): the slave in its own thread, the
//! master ping-ponging commands; round-trip times, clock offset and the hold's reaction time.
//! Readiness is by blocking reads with timeouts — nothing sleeps.

#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report

use std::net::UdpSocket;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use tasklib::Gesture;
use tasklib::link::{
    HOLD_AFTER, HOLD_EARLY, LinkKey, MasterEvent, MasterLink, MasterLinkConfig, SlaveLink,
    SlaveLinkConfig,
};

fn g(code: &str) -> Gesture {
    code.parse().unwrap()
}

/// The slave in its own thread on the real clock: a read timeout of 2 ms is its poll, and
/// when the hold engages it sends a heartbeat ack to its peer.
#[test]
fn real_time_round_trips_and_hold_reaction() {
    let key = LinkKey::from_bytes(&[0x17; 32]).unwrap();
    let epoch = Instant::now();
    let slave_sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    slave_sock
        .set_read_timeout(Some(Duration::from_millis(2)))
        .unwrap();
    let slave_addr = slave_sock.local_addr().unwrap();
    let stop = Arc::new(AtomicBool::new(false));
    let slave_thread = {
        let stop = Arc::clone(&stop);
        let key = key.clone();
        std::thread::spawn(move || {
            // The rate limit off: this test ping-pongs as fast as loopback goes.
            let mut s = SlaveLink::new(SlaveLinkConfig {
                min_interval: 0.0,
                ..SlaveLinkConfig::keyed(key)
            });
            let mut peer = None;
            let mut buf = [0u8; 512];
            while !stop.load(Ordering::Relaxed) {
                let got = slave_sock.recv_from(&mut buf);
                let now = epoch.elapsed().as_secs_f64();
                match got {
                    Ok((n, from)) => {
                        let r = s.receive(&buf[..n], now);
                        if r.fresh() {
                            peer = Some(from);
                        }
                        if let Some(reply) = r.reply {
                            let _ = slave_sock.send_to(&reply, from);
                        }
                    }
                    Err(_) => {
                        let was = s.hold();
                        if s.poll(now)
                            && !was
                            && let (Some(p), Some(ack)) = (peer, s.ack(now))
                        {
                            let _ = slave_sock.send_to(&ack, p);
                        }
                    }
                }
            }
            s
        })
    };
    let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    sock.set_read_timeout(Some(Duration::from_millis(500)))
        .unwrap();
    let mut m = headless::MasterEnd::new(MasterLinkConfig::keyed(key));
    m.master_mut().apply(g("GRASP5")).unwrap();
    let mut buf = [0u8; 512];
    // The handshake: a hello out, its challenge back.
    let hello = m.command(0.0, epoch.elapsed().as_secs_f64());
    sock.send_to(hello.hello().unwrap(), slave_addr).unwrap();
    let (len, _) = sock.recv_from(&mut buf).expect("challenge");
    let e = m.receive(&buf[..len], epoch.elapsed().as_secs_f64());
    assert!(matches!(e, Ok(MasterEvent::Session { .. })), "{e:?}");
    let n = 3000;
    let mut last_sent = 0.0;
    for i in 0..n {
        if i >= 10 {
            m.master_mut().apply(g("5:XTP")).unwrap();
        }
        let out = m.command(i as f32 * 0.01, epoch.elapsed().as_secs_f64());
        last_sent = epoch.elapsed().as_secs_f64();
        sock.send_to(out.command().unwrap(), slave_addr).unwrap();
        let (len, _) = sock.recv_from(&mut buf).expect("ack");
        m.receive(&buf[..len], epoch.elapsed().as_secs_f64())
            .unwrap();
    }
    let st = m.stats();
    assert!(st.sync.is_in_sync());
    assert_eq!(st.confirmed, n);
    let offset = st.clock_offset.unwrap();
    assert!(offset.abs() < 1e-3, "one clock: offset {offset}");
    // Outage: the master goes silent; the slave's heartbeat reports the hold. Timed from the
    // last command's send (the slave got it after that), so the hold cannot be reported
    // sooner than it engages, however late the threads run.
    let (len, _) = sock.recv_from(&mut buf).expect("hold heartbeat");
    let reported = epoch.elapsed().as_secs_f64() - last_sent;
    let mut probe: MasterLink = m.link().clone();
    let Ok(MasterEvent::Ack(ack)) = probe.receive(&buf[..len], epoch.elapsed().as_secs_f64())
    else {
        panic!("the heartbeat is an ack of the session");
    };
    assert!(ack.hold, "{ack:?}");
    assert!(
        (HOLD_AFTER - HOLD_EARLY..0.250).contains(&reported),
        "hold reported {reported} s after the last command was sent"
    );
    stop.store(true, Ordering::Relaxed);
    let s = slave_thread.join().unwrap();
    assert_eq!(s.counters().applied, n);
    assert!(s.hold() && s.state() == m.master().slave_projection());
    println!(
        "real time, keyed, loopback: {n} ping-pong cycles; rtt p50 {:.1} µs p99 {:.1} µs; \
         clock offset {:.1} µs ± {:.1} µs; hold reported {:.1} ms after the last command",
        st.rtt_p50.unwrap() * 1e6,
        st.rtt_p99.unwrap() * 1e6,
        offset * 1e6,
        st.clock_offset_error.unwrap() * 1e6,
        reported * 1e3
    );
}
