//! Master ⇄ slave synchronization.
//!
//! Each cycle the master sends one [`TaskCommand`] and the slave answers with its state (the
//! ack). The master compares the ack with its own slave-relevant projection
//! ([`SyncStatus`]) and, when the slave is behind, **leads** it one legal step at a time
//! ([`lead`]) instead of sending a command the slave would have to reject:
//!
//! 1. a release the slave has not yet acknowledged comes first: while the master has released
//!    since the slave last acked a non-grasping state and the ack still shows a grasp, send
//!    standby (so a release + re-grasp lost in transit still re-grasps on the robot, with
//!    fresh displacement targets);
//! 2. if the slave can go straight to the projection ([`crate::slave::check`]), send it;
//! 3. otherwise, from standby send the first step towards it (`Grasp(mode)` before a
//!    manipulation, the released pistol before a squeeze), and from any other state send
//!    standby (release before a different grasp).
//!
//! Every path is at most three commands (e.g. Grasp(2) → Standby → Grasp(3) → 3:XTP). The
//! master assumes the slave starts in standby, as both machines do. When delivery is
//! lossless and acks return within the cycle, the command is always the projection itself
//! and the slave never sees an illegal transition; after losses, the first fresh ack puts
//! the master back on a legal path. Reordered datagrams are out of scope here (the UDP link
//! adds sequence numbers).
//!
//! **Inherited grasps.** A slave may hold an object this master never told it to grasp (the
//! master was restarted, or connected to a slave another session left holding). The master
//! then keeps the slave holding — it sends the slave's own grasp back — until the operator
//! releases it explicitly (a standby or formation gesture, [`Master::apply`]); it never opens
//! that hand just because its own state machine starts in standby.
//!
//! **Sync is what the slave acknowledged.** [`Master::sync`] is in sync only when the last
//! ack matched; after [`LOST_AFTER`] commands without an ack it is [`SyncStatus::NoSlave`]
//! (nothing ever answered) or [`SyncStatus::Lost`] (a slave answered, then stopped).

use serde::{Deserialize, Serialize};

use super::Master;
use crate::slave;
use crate::state::{SlaveState, TriggerState};
use crate::wire::TaskCommand;

/// Commands without an ack after which the slave counts as absent ([`SyncStatus::NoSlave`],
/// [`SyncStatus::Lost`]).
pub const LOST_AFTER: u32 = 3;

/// What the master knows of the slave, from its acknowledgements.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SyncStatus {
    /// The last ack equals the master's slave-relevant projection.
    InSync,
    /// The last ack differs.
    OutOfSync {
        /// Consecutive acks that differed (0 before the first ack).
        cycles: u32,
    },
    /// No slave has ever acknowledged a command (after [`LOST_AFTER`] commands, or before
    /// the first).
    NoSlave,
    /// A slave acknowledged, then stopped: no ack for [`LOST_AFTER`] commands or more.
    Lost {
        /// Commands sent since the last ack.
        cycles: u32,
    },
}

impl SyncStatus {
    /// Whether in sync.
    pub const fn is_in_sync(self) -> bool {
        matches!(self, SyncStatus::InSync)
    }

    /// Whether a slave is answering (in sync or not).
    pub const fn is_answering(self) -> bool {
        matches!(self, SyncStatus::InSync | SyncStatus::OutOfSync { .. })
    }
}

impl std::fmt::Display for SyncStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SyncStatus::InSync => f.write_str("in sync"),
            SyncStatus::OutOfSync { cycles } => write!(f, "out of sync ({cycles} acks)"),
            SyncStatus::NoSlave => f.write_str("no slave"),
            SyncStatus::Lost { cycles } => write!(f, "slave lost ({cycles} cycles without an ack)"),
        }
    }
}

/// The command that moves a slave acknowledged in `ack` one legal step towards `target`
/// (see the module doc). `release_pending`: the master released since the slave last acked
/// a non-grasping state.
pub fn lead(ack: SlaveState, target: SlaveState, release_pending: bool) -> SlaveState {
    if release_pending && ack.is_grasping() {
        return SlaveState::Standby;
    }
    if slave::check(ack, target).is_ok() {
        return target;
    }
    match (ack, target) {
        (SlaveState::Standby, SlaveState::Grasp(m) | SlaveState::Manipulate { mode: m, .. }) => {
            SlaveState::Grasp(m)
        }
        (SlaveState::Standby, SlaveState::Pistol(_)) => SlaveState::Pistol(TriggerState::Released),
        _ => SlaveState::Standby,
    }
}

/// The master's view of the slave (embedded in [`Master`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(super) struct Tracker {
    last_ack: SlaveState,
    status: SyncStatus,
    out_of_sync: u32,
    release_pending: bool,
    cycles_since_ack: u32,
    /// Whether any ack arrived.
    acked: bool,
    /// Whether this master sent a grasp since the slave last acked a state without one.
    sent_grasp: bool,
    /// A grasp the slave holds that this master never commanded (kept until released).
    inherited: Option<SlaveState>,
    held_dx: [f32; 6],
    nonfinite_dx: u64,
}

/// The command that keeps a slave in `held` holding as it is.
const fn keep(held: SlaveState) -> SlaveState {
    match held {
        SlaveState::Manipulate { mode, .. } => SlaveState::Grasp(mode),
        other => other,
    }
}

impl Tracker {
    pub(super) const fn new() -> Self {
        Self {
            last_ack: SlaveState::Standby,
            status: SyncStatus::InSync,
            out_of_sync: 0,
            release_pending: false,
            cycles_since_ack: 0,
            acked: false,
            sent_grasp: false,
            inherited: None,
            held_dx: [0.0; 6],
            nonfinite_dx: 0,
        }
    }

    /// The operator released explicitly: an inherited grasp may open now.
    pub(super) fn on_explicit_release(&mut self) {
        if self.inherited.take().is_some() {
            self.release_pending = true;
        }
    }

    pub(super) fn reset_status(&mut self, projection: SlaveState) {
        self.out_of_sync = 0;
        self.status = if projection == self.last_ack {
            SyncStatus::InSync
        } else {
            SyncStatus::OutOfSync { cycles: 0 }
        };
    }

    pub(super) fn on_release(&mut self) {
        self.release_pending = true;
        self.held_dx = [0.0; 6];
    }
}

impl Master {
    /// The command to send this cycle: the slave-relevant projection, or — when the last
    /// ack shows the slave behind — the next legal step towards it ([`lead`]).
    ///
    /// `dx` is the active DoF's absolute displacement since the grasp (Eq. 2, mm or degrees).
    /// It is sent with manipulations (and the pistol, as trigger travel) and is 0 otherwise.
    /// A non-finite `dx` is never sent: the DoF's last sent value is repeated instead.
    pub fn command(&mut self, dx: f32) -> TaskCommand {
        let t = &mut self.sync;
        t.cycles_since_ack = t.cycles_since_ack.saturating_add(1);
        if let Some(held) = t.inherited {
            return TaskCommand::new(keep(held));
        }
        let state = lead(t.last_ack, self.state.slave_projection(), t.release_pending);
        t.sent_grasp |= state.is_grasping();
        let dx = match state {
            SlaveState::Manipulate { manip, .. } => {
                let held = &mut t.held_dx[manip.dof.index()];
                if dx.is_finite() {
                    *held = dx;
                } else {
                    t.nonfinite_dx = t.nonfinite_dx.saturating_add(1);
                }
                *held
            }
            SlaveState::Pistol(_) if dx.is_finite() => dx,
            _ => 0.0,
        };
        TaskCommand { state, dx }
    }

    /// Records the slave's acknowledged state and returns the resulting sync status.
    pub fn on_ack(&mut self, ack: SlaveState) -> SyncStatus {
        let projection = self.state.slave_projection();
        let t = &mut self.sync;
        t.last_ack = ack;
        t.cycles_since_ack = 0;
        t.acked = true;
        if !ack.is_grasping() {
            t.release_pending = false;
            t.sent_grasp = false;
            t.inherited = None;
        } else if !t.sent_grasp
            && !t.release_pending
            && t.inherited.is_none()
            && !projection.is_grasping()
        {
            // The slave holds something this master never asked it to grasp, and the master
            // is not grasping itself.
            t.inherited = Some(ack);
        }
        t.status = if ack == projection {
            t.out_of_sync = 0;
            SyncStatus::InSync
        } else {
            t.out_of_sync = t.out_of_sync.saturating_add(1);
            SyncStatus::OutOfSync {
                cycles: t.out_of_sync,
            }
        };
        t.status
    }

    /// What the master knows of the slave: in or out of sync as of the last ack, or no slave
    /// / lost when [`LOST_AFTER`] commands went unanswered.
    pub const fn sync(&self) -> SyncStatus {
        let t = &self.sync;
        if !t.acked {
            SyncStatus::NoSlave
        } else if t.cycles_since_ack >= LOST_AFTER {
            SyncStatus::Lost {
                cycles: t.cycles_since_ack,
            }
        } else {
            t.status
        }
    }

    /// A grasp the slave holds that this master never commanded, kept until the operator
    /// releases it (see the module docs).
    pub const fn inherited_grasp(&self) -> Option<SlaveState> {
        self.sync.inherited
    }

    /// The slave state last acknowledged (standby before any ack).
    pub const fn last_ack(&self) -> SlaveState {
        self.sync.last_ack
    }

    /// Commands sent since the last ack arrived (link health; 0 right after an ack).
    pub const fn cycles_since_ack(&self) -> u32 {
        self.sync.cycles_since_ack
    }

    /// Whether a release still waits for the slave's acknowledgement.
    pub const fn release_pending(&self) -> bool {
        self.sync.release_pending
    }

    /// Non-finite `dx` values replaced by the last sent value in [`Master::command`].
    pub const fn nonfinite_dx(&self) -> u64 {
        self.sync.nonfinite_dx
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::gesture::{Dof, FingerMode, Gesture, Manipulation};
    use crate::slave::Slave;
    use crate::state::MasterState;

    fn g(code: &str) -> Gesture {
        code.parse().unwrap()
    }

    fn manip(mode: FingerMode, code: &str) -> SlaveState {
        SlaveState::Manipulate {
            mode,
            manip: code.parse::<Manipulation>().unwrap(),
        }
    }

    /// One cycle; `deliver` false drops the command (and so the ack).
    fn cycle(m: &mut Master, s: &mut Slave, gesture: Option<&str>, dx: f32, deliver: bool) {
        let _ = m.step(gesture.map(g));
        let cmd = m.command(dx);
        if deliver {
            let frame = cmd.encode();
            let _ = s.receive_frame(&frame);
            m.on_ack(s.ack());
        }
    }

    #[test]
    fn lossless_cycles_stay_in_sync() {
        let (mut m, mut s) = (Master::new(), Slave::new());
        for (code, dx) in [
            ("FORM3", 0.0),
            ("GRASP3", 0.0),
            ("3:XTP", 4.0),
            ("3:XTP", 8.0),
        ] {
            cycle(&mut m, &mut s, Some(code), dx, true);
            assert_eq!(m.sync(), SyncStatus::InSync, "{code}");
            assert_eq!(s.state(), m.slave_projection());
        }
        assert_eq!(s.target(Dof::XT), 8.0);
        cycle(&mut m, &mut s, None, 0.0, true);
        assert_eq!(s.state(), SlaveState::Grasp(FingerMode::Three));
        assert_eq!(s.rejections().total(), 0);
    }

    #[test]
    fn missed_grasp_is_sent_before_the_manipulation() {
        let (mut m, mut s) = (Master::new(), Slave::new());
        cycle(&mut m, &mut s, Some("GRASP5"), 0.0, false); // lost
        let _ = m.apply(g("5:YTP"));
        let cmd = m.command(3.0);
        assert_eq!(
            cmd.state,
            SlaveState::Grasp(FingerMode::Five),
            "last ack: standby"
        );
        assert_eq!(cmd.dx, 0.0);
        s.receive(cmd).unwrap();
        let st = m.on_ack(s.ack());
        assert_eq!(st, SyncStatus::OutOfSync { cycles: 1 });
        cycle(&mut m, &mut s, Some("5:YTP"), 3.5, true);
        assert_eq!(s.state(), manip(FingerMode::Five, "YTP"));
        assert_eq!(s.target(Dof::YT), 3.5);
        assert!(m.sync().is_in_sync());
        assert_eq!(s.rejections().total(), 0);
    }

    #[test]
    fn lost_release_and_regrasp_still_releases_the_robot() {
        let (mut m, mut s) = (Master::new(), Slave::new());
        for code in ["FORM3", "GRASP3", "3:XTP"] {
            cycle(&mut m, &mut s, Some(code), 20.0, true);
        }
        assert_eq!(s.target(Dof::XT), 20.0);
        cycle(&mut m, &mut s, Some("FORM3"), 0.0, false); // release lost
        cycle(&mut m, &mut s, Some("GRASP3"), 0.0, false); // re-grasp lost
        assert!(m.release_pending());
        let _ = m.apply(g("3:XTP"));
        let cmd = m.command(1.0);
        assert_eq!(cmd.state, SlaveState::Standby, "release first");
        s.receive(cmd).unwrap();
        m.on_ack(s.ack());
        assert_eq!(s.targets(), [0.0; 6], "fresh targets");
        assert!(!m.release_pending());
        cycle(&mut m, &mut s, Some("3:XTP"), 1.5, true);
        assert_eq!(s.state(), SlaveState::Grasp(FingerMode::Three));
        cycle(&mut m, &mut s, Some("3:XTP"), 2.0, true);
        assert_eq!(s.state(), manip(FingerMode::Three, "XTP"));
        assert_eq!(s.target(Dof::XT), 2.0);
        assert_eq!(s.rejections().total(), 0);
    }

    #[test]
    fn lead_paths() {
        let two = SlaveState::Grasp(FingerMode::Two);
        let three_xtp = manip(FingerMode::Three, "XTP");
        assert_eq!(lead(two, three_xtp, false), SlaveState::Standby);
        assert_eq!(
            lead(SlaveState::Standby, three_xtp, false),
            SlaveState::Grasp(FingerMode::Three)
        );
        let sq = SlaveState::Pistol(TriggerState::Squeezed);
        assert_eq!(
            lead(SlaveState::Standby, sq, false),
            SlaveState::Pistol(TriggerState::Released)
        );
        assert_eq!(lead(sq, two, false), SlaveState::Standby);
        assert_eq!(lead(two, two, true), SlaveState::Standby);
        assert_eq!(
            lead(two, manip(FingerMode::Two, "XTP"), false),
            manip(FingerMode::Two, "XTP")
        );
        // From every state towards every target, every step is legal and arrives in ≤ 3.
        let mut all = vec![
            SlaveState::Standby,
            SlaveState::Pistol(TriggerState::Released),
            sq,
        ];
        all.extend(FingerMode::ALL.map(SlaveState::Grasp));
        all.extend(Gesture::ALL.iter().filter_map(|g| match *g {
            Gesture::Manipulate { mode, manip } => Some(SlaveState::Manipulate { mode, manip }),
            _ => None,
        }));
        for &from in &all {
            for &to in &all {
                let mut at = from;
                let mut steps = 0;
                while at != to {
                    let next = lead(at, to, false);
                    assert_eq!(slave::check(at, next), Ok(()), "{at} → {next}");
                    at = next;
                    steps += 1;
                    assert!(steps <= 3, "{from} → {to}");
                }
            }
        }
    }

    #[test]
    fn master_started_grasped_leads_the_slave() {
        let mut m = Master::with_state(MasterState::Manipulate {
            mode: FingerMode::Three,
            manip: "ZRP".parse().unwrap(),
        })
        .unwrap();
        assert_eq!(m.sync(), SyncStatus::NoSlave, "nothing answered yet");
        let mut s = Slave::new();
        cycle(&mut m, &mut s, Some("3:ZRP"), 5.0, true);
        cycle(&mut m, &mut s, Some("3:ZRP"), 6.0, true);
        assert_eq!(s.target(Dof::ZR), 6.0);
        assert!(m.sync().is_in_sync());
    }

    #[test]
    fn non_finite_dx_repeats_the_last_value() {
        let mut m = Master::with_state(MasterState::Grasp(FingerMode::Five)).unwrap();
        m.on_ack(SlaveState::Grasp(FingerMode::Five));
        let _ = m.apply(g("5:XRP"));
        assert_eq!(m.command(7.0).dx, 7.0);
        assert_eq!(m.command(f32::NAN).dx, 7.0);
        assert_eq!(m.command(f32::INFINITY).dx, 7.0);
        assert_eq!(m.nonfinite_dx(), 2);
        assert_eq!(m.cycles_since_ack(), 3);
        let _ = m.apply(g("STANDBY"));
        assert_eq!(m.command(9.0), TaskCommand::new(SlaveState::Standby));
    }

    #[test]
    fn out_of_sync_counts_consecutive_acks() {
        let mut m = Master::new();
        let _ = m.apply(g("GRASP5"));
        assert_eq!(
            m.on_ack(SlaveState::Standby),
            SyncStatus::OutOfSync { cycles: 1 }
        );
        assert_eq!(
            m.on_ack(SlaveState::Standby),
            SyncStatus::OutOfSync { cycles: 2 }
        );
        assert_eq!(
            m.on_ack(SlaveState::Grasp(FingerMode::Five)),
            SyncStatus::InSync
        );
        assert_eq!(m.sync(), SyncStatus::InSync);
        assert_eq!(m.last_ack(), SlaveState::Grasp(FingerMode::Five));
    }

    #[test]
    fn sync_is_what_the_slave_acknowledged() {
        let mut m = Master::new();
        assert_eq!(m.sync(), SyncStatus::NoSlave);
        for _ in 0..5 {
            m.command(0.0);
        }
        assert_eq!(m.sync(), SyncStatus::NoSlave, "never answered");
        m.on_ack(SlaveState::Standby);
        assert_eq!(m.sync(), SyncStatus::InSync);
        m.command(0.0);
        m.command(0.0);
        assert_eq!(
            m.sync(),
            SyncStatus::InSync,
            "two cycles late is still in sync"
        );
        m.command(0.0);
        assert_eq!(m.sync(), SyncStatus::Lost { cycles: LOST_AFTER });
        assert!(!m.sync().is_answering());
        assert_eq!(m.sync().to_string(), "slave lost (3 cycles without an ack)");
        m.on_ack(SlaveState::Standby);
        assert!(m.sync().is_in_sync(), "back");
    }

    #[test]
    fn a_restarted_master_keeps_the_slave_holding_until_an_explicit_release() {
        // A slave left holding by an earlier session.
        let mut s = Slave::new();
        s.receive(TaskCommand::new(SlaveState::Grasp(FingerMode::Three)))
            .unwrap();
        s.receive(TaskCommand {
            state: manip(FingerMode::Three, "XTP"),
            dx: 8.0,
        })
        .unwrap();
        let mut m = Master::new();
        // Its first command is lost (or dropped as stale); then the slave's ack arrives.
        let _ = m.command(0.0);
        m.on_ack(s.ack());
        assert_eq!(m.inherited_grasp(), Some(manip(FingerMode::Three, "XTP")));
        for _ in 0..10 {
            cycle(&mut m, &mut s, None, 0.0, true);
        }
        assert_eq!(
            s.state(),
            SlaveState::Grasp(FingerMode::Three),
            "held, not released"
        );
        assert_eq!(s.target(Dof::XT), 8.0, "where the object was left");
        assert!(
            !m.sync().is_in_sync(),
            "the master is in standby, the slave holds"
        );
        // A grasp of another kind does not open it either.
        cycle(&mut m, &mut s, Some("GRASP5"), 0.0, true);
        assert_eq!(s.state(), SlaveState::Grasp(FingerMode::Three));
        // The operator's standby does.
        cycle(&mut m, &mut s, Some("STANDBY"), 0.0, true);
        assert_eq!(s.state(), SlaveState::Standby);
        assert_eq!(m.inherited_grasp(), None);
        cycle(&mut m, &mut s, Some("GRASP5"), 0.0, true);
        assert_eq!(
            s.state(),
            SlaveState::Grasp(FingerMode::Five),
            "a fresh grasp"
        );
        assert_eq!(s.rejections().total(), 0);
    }
}
