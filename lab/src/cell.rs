//! A cell's two ends: the master's ([`MasterCarrier`]) and the slave's ([`SlaveCarrier`]).
//! Each publishes on one key and queues what arrives on the other in a bounded ring channel
//! (the oldest payload dropped when full) that its loop polls without blocking, or waits on
//! until a deadline.

use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use zenoh::Wait;
use zenoh::handlers::{RingChannel, RingChannelHandler};
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::query::Queryable;
use zenoh::sample::{Sample, SampleKind};

use crate::keys::{CellKeys, check_name, master_operator};
use crate::{Error, Lab, QUEUE, Result};

type Queue = Subscriber<RingChannelHandler<Sample>>;

/// What one end knows of the other's liveliness token.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PeerState {
    /// Never seen.
    Never,
    /// Its token is there.
    Alive,
    /// Seen, then its token went (the process ended, its session closed or its network
    /// went away) at this instant.
    Lost(Instant),
}

/// What Zenoh answered a declaration of `what` on `key` with, as this crate's error.
pub(crate) fn declare_error(what: &'static str, key: String, e: &zenoh::Error) -> Error {
    Error::Declare {
        what,
        key,
        reason: e.to_string(),
    }
}

/// What Zenoh answered a query on `key` with, as this crate's error.
pub(crate) fn query_error(key: String, e: &zenoh::Error) -> Error {
    Error::Query {
        key,
        reason: e.to_string(),
    }
}

fn publisher(lab: &Lab, key: String) -> Result<Publisher<'static>> {
    lab.session
        .declare_publisher(key.clone())
        .wait()
        .map_err(|e| declare_error("publisher", key, &e))
}

fn queue(lab: &Lab, key: String) -> Result<Queue> {
    lab.session
        .declare_subscriber(key.clone())
        .with(RingChannel::new(QUEUE))
        .wait()
        .map_err(|e| declare_error("subscriber", key, &e))
}

fn token(lab: &Lab, key: String) -> Result<LivelinessToken> {
    lab.session
        .liveliness()
        .declare_token(key.clone())
        .wait()
        .map_err(|e| declare_error("liveliness token", key, &e))
}

fn watch(lab: &Lab, key: String) -> Result<Queue> {
    lab.session
        .liveliness()
        .declare_subscriber(key.clone())
        .history(true)
        .with(RingChannel::new(QUEUE))
        .wait()
        .map_err(|e| declare_error("liveliness subscriber", key, &e))
}

fn put(publisher: &Publisher<'static>, bytes: &[u8]) -> Result<()> {
    publisher.put(bytes).wait().map_err(|e| Error::Publish {
        key: publisher.key_expr().to_string(),
        reason: e.to_string(),
    })
}

/// Takes one payload from `q`: at once, or waiting until `deadline`.
fn take(q: &Queue, deadline: Option<Instant>) -> Option<Vec<u8>> {
    let s = match deadline {
        Some(d) => q.handler().recv_deadline(d).ok().flatten(),
        None => q.handler().try_recv().ok().flatten(),
    }?;
    Some(s.payload().to_bytes().into_owned())
}

/// The master's end of a cell: link datagrams out on `cmd`, in on `ack`; the cell's master
/// token, the slave's token watched, and the cell's other masters watched (a take-over).
#[derive(Debug)]
pub struct MasterCarrier {
    _lab: Lab,
    keys: CellKeys,
    cmd: Publisher<'static>,
    status: Publisher<'static>,
    acks: Queue,
    slave: Queue,
    masters: Queue,
    /// The slave's word on who commands ([`CellKeys::owner`]).
    owner: Queue,
    own: String,
    before: Vec<String>,
    _token: LivelinessToken,
    slave_state: PeerState,
    taken_over: Option<String>,
}

impl MasterCarrier {
    /// Binds this master to `cell` for `operator`. A cell with a master already refuses it
    /// ([`Error::CellHasMaster`]) unless `take_over`: then the current master sees this one
    /// and stops commanding. `ask` bounds the wait for the lab's answer to "who commands?".
    pub fn open(
        lab: &Lab,
        cell: &str,
        operator: &str,
        take_over: bool,
        ask: Duration,
    ) -> Result<Self> {
        check_name("operator", operator)?;
        let keys = lab.cell(cell)?;
        // The masters there now: refused, or taken over (and not mistaken for a newer one).
        let before = current_masters(lab, &keys, ask)?;
        if !take_over && let Some(current) = before.first() {
            return Err(Error::CellHasMaster {
                cell: cell.to_string(),
                operator: master_operator(current).unwrap_or("?").to_string(),
            });
        }
        let own = keys.master_token(operator, &lab.id());
        let masters = watch(lab, keys.masters())?;
        let slave = watch(lab, keys.slave_token())?;
        let owner = queue(lab, keys.owner())?;
        let token = token(lab, own.clone())?;
        Ok(Self {
            cmd: publisher(lab, keys.cmd())?,
            status: publisher(lab, keys.master_status())?,
            acks: queue(lab, keys.ack())?,
            slave,
            masters,
            owner,
            own,
            before,
            _token: token,
            slave_state: PeerState::Never,
            taken_over: None,
            keys,
            _lab: lab.clone(),
        })
    }

    /// The cell's keys.
    pub const fn keys(&self) -> &CellKeys {
        &self.keys
    }

    /// Sends one link datagram to the cell's slave; refused once the cell was taken over.
    pub fn send(&mut self, bytes: &[u8]) -> Result<()> {
        self.update();
        if let Some(operator) = &self.taken_over {
            return Err(Error::TakenOver {
                cell: self.keys.cell.clone(),
                operator: operator.clone(),
            });
        }
        put(&self.cmd, bytes)
    }

    /// Publishes this master's JSON status (for `taskman lab`).
    pub fn publish_status(&self, json: &[u8]) -> Result<()> {
        put(&self.status, json)
    }

    /// One datagram from the slave: at once (`None`), or waiting until `deadline`.
    pub fn recv(&mut self, deadline: Option<Instant>) -> Option<Vec<u8>> {
        self.update();
        take(&self.acks, deadline)
    }

    /// Takes in the liveliness changes that arrived.
    fn update(&mut self) {
        while let Ok(Some(s)) = self.slave.handler().try_recv() {
            self.slave_state = match s.kind() {
                SampleKind::Put => PeerState::Alive,
                SampleKind::Delete => PeerState::Lost(Instant::now()),
            };
        }
        let mut newer = Vec::new();
        while let Ok(Some(s)) = self.masters.handler().try_recv() {
            if s.kind() == SampleKind::Put {
                newer.push(s.key_expr().as_str().to_string());
            }
        }
        while let Ok(Some(s)) = self.owner.handler().try_recv() {
            newer.push(String::from_utf8_lossy(&s.payload().to_bytes()).into_owned());
        }
        for key in newer {
            if !key.is_empty()
                && key != self.own
                && !self.before.contains(&key)
                && self.taken_over.is_none()
            {
                self.taken_over = Some(master_operator(&key).unwrap_or("?").to_string());
            }
        }
    }

    /// What this master knows of the cell's slave.
    pub fn slave(&mut self) -> PeerState {
        self.update();
        self.slave_state
    }

    /// The operator who took the cell over, if one did.
    pub fn taken_over(&mut self) -> Option<&str> {
        self.update();
        self.taken_over.as_deref()
    }
}

/// The tokens of the masters that command the cell `keys` names now.
fn current_masters(lab: &Lab, keys: &CellKeys, ask: Duration) -> Result<Vec<String>> {
    let key = keys.masters();
    let replies = lab
        .session
        .liveliness()
        .get(key.clone())
        .timeout(ask)
        .wait()
        .map_err(|e| query_error(key.clone(), &e))?;
    let mut found = Vec::new();
    while let Ok(reply) = replies.recv() {
        if let Ok(s) = reply.result() {
            found.push(s.key_expr().as_str().to_string());
        }
    }
    // The masters the slave sees (in peer mode they may reach only the slave).
    let key = keys.owner();
    let replies = lab
        .session
        .get(key.clone())
        .timeout(ask)
        .wait()
        .map_err(|e| query_error(key.clone(), &e))?;
    while let Ok(reply) = replies.recv() {
        if let Ok(s) = reply.result() {
            let seen = String::from_utf8_lossy(&s.payload().to_bytes()).into_owned();
            for token in seen.lines().filter(|t| !t.is_empty()) {
                if !found.iter().any(|f| f == token) {
                    found.push(token.to_string());
                }
            }
        }
    }
    Ok(found)
}

/// The master tokens a slave sees alive, in the order they came (newest last).
type Seen = Arc<Mutex<Vec<String>>>;

fn seen_lock(seen: &Seen) -> std::sync::MutexGuard<'_, Vec<String>> {
    seen.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The slave's end of a cell: link datagrams in on `cmd`, out on `ack`; status, joint state
/// and object pose published; the slave's token declared, the cell's masters watched.
#[derive(Debug)]
pub struct SlaveCarrier {
    _lab: Lab,
    keys: CellKeys,
    ack: Publisher<'static>,
    status: Publisher<'static>,
    joints: Publisher<'static>,
    ros_joints: Publisher<'static>,
    ros_pose: Publisher<'static>,
    cmds: Queue,
    /// The master tokens seen alive, kept by the liveliness subscriber's callback.
    seen: Seen,
    _masters: Subscriber<()>,
    owner: Publisher<'static>,
    /// The newest master token last put on [`CellKeys::owner`] (`None` inside: none yet).
    owner_sent: Mutex<Option<Option<String>>>,
    _who: Queryable<()>,
    master: Option<String>,
    _token: LivelinessToken,
}

impl SlaveCarrier {
    /// The slave of `cell`: declares its token (a second slave of the same cell is the
    /// operator's mistake; both would answer).
    pub fn open(lab: &Lab, cell: &str) -> Result<Self> {
        let keys = lab.cell(cell)?;
        let cmds = queue(lab, keys.cmd())?;
        let seen: Seen = Arc::default();
        let masters = {
            let seen = seen.clone();
            let key = keys.masters();
            lab.session
                .liveliness()
                .declare_subscriber(key.clone())
                .history(true)
                .callback(move |s| {
                    let token = s.key_expr().as_str().to_string();
                    let mut seen = seen_lock(&seen);
                    seen.retain(|t| *t != token);
                    if s.kind() == SampleKind::Put {
                        seen.push(token);
                    }
                })
                .wait()
                .map_err(|e| declare_error("liveliness subscriber", key, &e))?
        };
        let who = {
            let seen = seen.clone();
            let key = keys.owner();
            let reply_key = key.clone();
            lab.session
                .declare_queryable(key.clone())
                .callback(move |q| {
                    let list = seen_lock(&seen).join("\n");
                    // A master that asked and went meanwhile: nothing to tell.
                    let _ = q.reply(reply_key.clone(), list).wait();
                })
                .wait()
                .map_err(|e| declare_error("queryable", key, &e))?
        };
        Ok(Self {
            owner: publisher(lab, keys.owner())?,
            owner_sent: Mutex::new(None),
            _who: who,
            seen,
            _masters: masters,
            ack: publisher(lab, keys.ack())?,
            status: publisher(lab, keys.slave_status())?,
            joints: publisher(lab, keys.joints())?,
            ros_joints: publisher(lab, keys.ros_joint_states())?,
            ros_pose: publisher(lab, keys.ros_object_pose())?,
            _token: token(lab, keys.slave_token())?,
            cmds,
            master: None,
            keys,
            _lab: lab.clone(),
        })
    }

    /// The cell's keys.
    pub const fn keys(&self) -> &CellKeys {
        &self.keys
    }

    /// Sends one link datagram (an ack, a challenge) to the cell's master.
    pub fn send(&self, bytes: &[u8]) -> Result<()> {
        put(&self.ack, bytes)
    }

    /// One datagram from the master: at once (`None`), or waiting until `deadline`.
    pub fn recv(&mut self, deadline: Option<Instant>) -> Option<Vec<u8>> {
        take(&self.cmds, deadline)
    }

    /// The operator of the cell's newest master, while one is there. A change is relayed on
    /// [`CellKeys::owner`] (so is one found by [`Self::publish_status`]).
    pub fn master(&mut self) -> Option<&str> {
        let newest = self.relay();
        self.master = newest
            .as_deref()
            .and_then(master_operator)
            .map(str::to_string);
        self.master.as_deref()
    }

    /// The newest master the liveliness callback saw; when it changed, it is put on the owner
    /// key: the masters that reach only this slave learn of a take-over from it.
    fn relay(&self) -> Option<String> {
        let newest = seen_lock(&self.seen).last().cloned();
        let mut sent = self
            .owner_sent
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        if sent.as_ref() != Some(&newest)
            && put(&self.owner, newest.as_deref().unwrap_or("").as_bytes()).is_ok()
        {
            *sent = Some(newest.clone());
        }
        newest
    }

    /// Publishes the slave's JSON status (for `taskman lab`), and relays a change of master.
    pub fn publish_status(&self, json: &[u8]) -> Result<()> {
        self.relay();
        put(&self.status, json)
    }

    /// Publishes the hand's joint state, CDR `sensor_msgs/msg/JointState`, on the cell's
    /// `joints` key and its ROS 2 key `<cell>/joint_states`.
    pub fn publish_joints(&self, cdr: &[u8]) -> Result<()> {
        put(&self.joints, cdr)?;
        put(&self.ros_joints, cdr)
    }

    /// Publishes the object's pose, CDR `geometry_msgs/msg/PoseStamped`, on `<cell>/object_pose`.
    pub fn publish_pose(&self, cdr: &[u8]) -> Result<()> {
        put(&self.ros_pose, cdr)
    }
}

/// Payloads on any key expression of the lab network (a ROS 2 topic's key, a cell's status),
/// queued for the caller to poll.
#[derive(Debug)]
pub struct Subscription {
    _lab: Lab,
    queue: Queue,
}

impl Subscription {
    /// Subscribes to `key` (any key expression, `*` and `**` included).
    pub fn open(lab: &Lab, key: &str) -> Result<Self> {
        Ok(Self {
            _lab: lab.clone(),
            queue: queue(lab, key.to_string())?,
        })
    }

    /// One payload with its key: at once (`None`), or waiting until `deadline`.
    pub fn recv(&self, deadline: Option<Instant>) -> Option<(String, Vec<u8>)> {
        let s = match deadline {
            Some(d) => self.queue.handler().recv_deadline(d).ok().flatten(),
            None => self.queue.handler().try_recv().ok().flatten(),
        }?;
        Some((
            s.key_expr().as_str().to_string(),
            s.payload().to_bytes().into_owned(),
        ))
    }
}
