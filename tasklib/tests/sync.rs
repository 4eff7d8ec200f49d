//! Property tests of master ⇄ slave synchronization over the wire codec.
//!
//! Each cycle: master `step` → `command(dx)` → `encode` → (maybe lost) → `decode` → slave
//! `receive` → `ack` → (maybe lost) → master `on_ack`.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use proptest::prelude::*;
use tasklib::Gesture;
use tasklib::master::{Master, SyncStatus, next_state};
use tasklib::slave::Slave;
use tasklib::state::SlaveState;
use tasklib::wire::TaskCommand;

/// What the operator does in one cycle.
#[derive(Debug, Clone, Copy)]
enum Input {
    /// No recognized gesture.
    Idle,
    /// Any of the 43 gestures (most are illegal in most states).
    Any(usize),
    /// The n-th (mod count) gesture that is legal in the master's current state, so streams
    /// reach deep states (grasps, manipulations, the pistol) often.
    Legal(usize),
}

fn input() -> impl Strategy<Value = Input> {
    prop_oneof![
        1 => Just(Input::Idle),
        2 => (0..Gesture::COUNT).prop_map(Input::Any),
        4 => any::<usize>().prop_map(Input::Legal),
    ]
}

fn cycles(max: usize) -> impl Strategy<Value = Vec<(Input, f32)>> {
    prop::collection::vec((input(), -400.0f32..400.0), 0..max)
}

fn gesture(m: &Master, input: Input) -> Option<Gesture> {
    match input {
        Input::Idle => None,
        Input::Any(i) => Some(Gesture::ALL[i]),
        Input::Legal(n) => {
            let legal: Vec<_> = Gesture::ALL
                .into_iter()
                .filter(|g| next_state(m.state(), *g).is_ok())
                .collect();
            Some(legal[n % legal.len()])
        }
    }
}

/// Whether master and slave agree, including on which grasp the slave holds.
fn converged(m: &Master, s: &Slave) -> bool {
    s.state() == m.slave_projection() && !m.release_pending()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// Lossless delivery: every cycle the command is the master's projection, the slave
    /// accepts it (never an illegal transition), acks in sync, and holds the quantized
    /// displacement; after the stream the slave equals the projection.
    #[test]
    fn lossless_streams_keep_the_slave_on_the_projection(stream in cycles(300)) {
        let (mut m, mut s) = (Master::new(), Slave::new());
        for (input, dx) in stream {
            let step = m.step(gesture(&m, input));
            let cmd = m.command(dx);
            prop_assert_eq!(cmd.state, m.slave_projection());
            let frame = cmd.encode();
            let got = TaskCommand::decode(&frame).unwrap();
            prop_assert_eq!(got, cmd.quantized());
            let t = s.receive(got);
            prop_assert!(t.is_ok(), "slave refused {:?}: {:?}", got, t);
            if let (Ok(mt), Ok(st)) = (step, t) {
                prop_assert_eq!(mt.released, st.released, "{:?} vs {:?}", mt, st);
            }
            prop_assert_eq!(m.on_ack(s.ack()), SyncStatus::InSync);
            if let SlaveState::Manipulate { manip, .. } = s.state() {
                prop_assert_eq!(s.target(manip.dof), got.dx);
            }
            if !s.state().is_grasping() {
                prop_assert_eq!(s.targets(), [0.0; 6]);
            }
        }
        prop_assert_eq!(s.state(), m.slave_projection());
        prop_assert_eq!(s.rejections().total(), 0);
        prop_assert!(!m.release_pending());
    }

    /// Random loss of commands and acks for a while, then a lossless tail: within a few
    /// cycles after the last loss the slave is back on the master's projection (holding the
    /// same grasp), stays there, and sees no illegal transition from then on.
    #[test]
    fn lossy_streams_reconverge_after_the_losses_stop(
        lossy in prop::collection::vec(((input(), -400.0f32..400.0), any::<bool>(), any::<bool>()), 1..200),
        tail in prop::collection::vec((input(), -400.0f32..400.0), 8..40),
    ) {
        const WITHIN: usize = 4;
        let (mut m, mut s) = (Master::new(), Slave::new());
        for ((input, dx), cmd_ok, ack_ok) in lossy {
            let _ = m.step(gesture(&m, input));
            let frame = m.command(dx).encode();
            if cmd_ok {
                let _ = s.receive_frame(&frame);
                if ack_ok {
                    m.on_ack(s.ack());
                }
            }
        }
        let mut synced_at = None;
        let mut rejections_at_sync = 0;
        for (i, (input, dx)) in tail.into_iter().enumerate() {
            let _ = m.step(gesture(&m, input));
            let frame = m.command(dx).encode();
            let _ = s.receive_frame(&frame);
            m.on_ack(s.ack());
            match synced_at {
                None if converged(&m, &s) => {
                    synced_at = Some(i);
                    rejections_at_sync = s.rejections().total();
                }
                None => prop_assert!(i + 1 < WITHIN, "not converged {} cycles after the losses", i + 1),
                Some(_) => {
                    prop_assert!(converged(&m, &s), "lost sync again at tail cycle {}", i);
                    prop_assert!(m.sync().is_in_sync());
                }
            }
        }
        prop_assert!(synced_at.is_some());
        prop_assert_eq!(s.state(), m.slave_projection());
        prop_assert_eq!(s.rejections().total(), rejections_at_sync, "illegal command after sync");
    }
}
