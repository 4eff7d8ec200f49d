//! What `taskman lab` shows: every cell the lab network carries, from the statuses its
//! slaves and masters publish and their liveliness tokens.

use std::collections::BTreeMap;
use std::time::Instant;

use serde::Serialize;
use zenoh::Wait;
use zenoh::handlers::{RingChannel, RingChannelHandler};
use zenoh::pubsub::Subscriber;
use zenoh::sample::{Sample, SampleKind};

use crate::cell::{declare_error, query_error};
use crate::keys::{master_operator, split};
use crate::{Lab, QUEUE, Result};

/// One cell as the lab sees it.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CellView {
    /// The cell's name.
    pub cell: String,
    /// The slave's hand.
    pub hand: Option<String>,
    /// The operator of the master commanding it.
    pub operator: Option<String>,
    /// The slave's task state.
    pub state: Option<String>,
    /// Whether the master is in sync with the slave's acks.
    pub sync: Option<bool>,
    /// The master's round-trip time, median, ms.
    pub rtt_ms: Option<f64>,
    /// The master's command loss (0 to 1).
    pub loss: Option<f64>,
    /// Fail-safe holds the slave engaged.
    pub holds: Option<u64>,
    /// Whether the slave holds now.
    pub hold: Option<bool>,
    /// Whether the slave's token is there.
    pub slave_alive: bool,
    /// Whether a master's token is there.
    pub master_alive: bool,
}

type Queue = Subscriber<RingChannelHandler<Sample>>;

/// How long opening a watch waits for the tokens already declared.
const TOKEN_QUERY: std::time::Duration = std::time::Duration::from_millis(500);

/// Watches every cell of a lab.
#[derive(Debug)]
pub struct LabWatch {
    lab: String,
    status: Queue,
    tokens: Queue,
    owners: Queue,
    cells: BTreeMap<String, CellView>,
}

impl LabWatch {
    /// Starts watching `lab`'s cells.
    pub fn open(lab: &Lab) -> Result<Self> {
        let status_key = format!("taskman/{}/*/status/*", lab.lab);
        let token_key = format!("taskman/{}/**", lab.lab);
        let status = lab
            .session
            .declare_subscriber(status_key.clone())
            .with(RingChannel::new(QUEUE))
            .wait()
            .map_err(|e| declare_error("subscriber", status_key, &e))?;
        let tokens = lab
            .session
            .liveliness()
            .declare_subscriber(token_key.clone())
            // Not `history(true)`: through a router, a subscriber with history never heard a
            // client slave's token go (the tokens already there come from the query below).
            .history(false)
            .with(RingChannel::new(QUEUE))
            .wait()
            .map_err(|e| declare_error("liveliness subscriber", token_key.clone(), &e))?;
        let owner_key = format!("taskman/{}/*/owner", lab.lab);
        let owners = lab
            .session
            .declare_subscriber(owner_key.clone())
            .with(RingChannel::new(QUEUE))
            .wait()
            .map_err(|e| declare_error("subscriber", owner_key.clone(), &e))?;
        let mut watch = Self {
            lab: lab.lab.clone(),
            status,
            tokens,
            owners,
            cells: BTreeMap::new(),
        };
        // The tokens declared before this watch: one liveliness query (the subscriber above
        // reports what changes from now on).
        let replies = lab
            .session
            .liveliness()
            .get(token_key.clone())
            .timeout(TOKEN_QUERY)
            .wait()
            .map_err(|e| query_error(token_key, &e))?;
        let mut changed = Vec::new();
        while let Ok(reply) = replies.recv() {
            if let Ok(sample) = reply.result() {
                watch.token_sample(sample, &mut changed);
            }
        }
        // Who each slave says commands its cell (in peer mode the masters may reach only it).
        let replies = lab
            .session
            .get(owner_key.clone())
            .timeout(TOKEN_QUERY)
            .wait()
            .map_err(|e| query_error(owner_key, &e))?;
        while let Ok(reply) = replies.recv() {
            if let Ok(sample) = reply.result() {
                watch.owner_sample(sample, &mut changed);
            }
        }
        Ok(watch)
    }

    /// Takes in what arrived (waiting until `deadline` for the first, if given); returns the
    /// names of the cells that changed.
    pub fn poll(&mut self, deadline: Option<Instant>) -> Vec<String> {
        let mut changed = Vec::new();
        self.drain(&mut changed);
        if changed.is_empty()
            && let Some(d) = deadline
            && let Ok(Some(s)) = self.status.handler().recv_deadline(d)
        {
            self.status_sample(&s, &mut changed);
            self.drain(&mut changed);
        }
        changed
    }

    fn drain(&mut self, changed: &mut Vec<String>) {
        while let Ok(Some(s)) = self.tokens.handler().try_recv() {
            self.token_sample(&s, changed);
        }
        while let Ok(Some(s)) = self.status.handler().try_recv() {
            self.status_sample(&s, changed);
        }
        while let Ok(Some(s)) = self.owners.handler().try_recv() {
            self.owner_sample(&s, changed);
        }
    }

    /// A slave's word on its cell's master: the newest token it sees last in the payload
    /// (empty: none).
    fn owner_sample(&mut self, s: &Sample, changed: &mut Vec<String>) {
        let lab = self.lab.clone();
        let key = s.key_expr().as_str().to_string();
        let Some((cell, "owner")) = split(&lab, &key) else {
            return;
        };
        let payload = String::from_utf8_lossy(&s.payload().to_bytes()).into_owned();
        let newest = payload.lines().rfind(|l| !l.is_empty());
        let v = self.entry(cell, changed);
        v.master_alive = newest.is_some();
        v.operator = newest.and_then(master_operator).map(str::to_string);
    }

    fn entry(&mut self, cell: &str, changed: &mut Vec<String>) -> &mut CellView {
        if !changed.iter().any(|c| c == cell) {
            changed.push(cell.to_string());
        }
        self.cells
            .entry(cell.to_string())
            .or_insert_with(|| CellView {
                cell: cell.to_string(),
                ..CellView::default()
            })
    }

    fn token_sample(&mut self, s: &Sample, changed: &mut Vec<String>) {
        let lab = self.lab.clone();
        let key = s.key_expr().as_str();
        let Some((cell, leaf)) = split(&lab, key) else {
            return;
        };
        let alive = s.kind() == SampleKind::Put;
        let operator = master_operator(key).map(str::to_string);
        let v = self.entry(cell, changed);
        if leaf == "slave" {
            v.slave_alive = alive;
        } else if leaf.starts_with("master/") {
            v.master_alive = alive;
            if alive {
                v.operator = operator;
            }
        }
    }

    fn status_sample(&mut self, s: &Sample, changed: &mut Vec<String>) {
        let lab = self.lab.clone();
        let key = s.key_expr().as_str().to_string();
        let Some((cell, leaf)) = split(&lab, &key) else {
            return;
        };
        let Ok(j) = serde_json::from_slice::<serde_json::Value>(&s.payload().to_bytes()) else {
            return;
        };
        let str_of = |k: &str| j.get(k).and_then(|v| v.as_str()).map(str::to_string);
        let v = self.entry(cell, changed);
        match leaf {
            "status/slave" => {
                v.hand = str_of("hand").or(v.hand.take());
                v.state = str_of("state");
                v.holds = j.get("holds").and_then(serde_json::Value::as_u64);
                v.hold = j.get("hold").and_then(serde_json::Value::as_bool);
                v.slave_alive = true;
            }
            "status/master" => {
                v.operator = str_of("operator").or(v.operator.take());
                v.sync = j.get("sync").and_then(serde_json::Value::as_bool);
                v.rtt_ms = j.get("rtt_p50_ms").and_then(serde_json::Value::as_f64);
                v.loss = j.get("loss").and_then(serde_json::Value::as_f64);
                v.master_alive = true;
            }
            _ => {}
        }
    }

    /// The cells seen so far, by name.
    pub const fn cells(&self) -> &BTreeMap<String, CellView> {
        &self.cells
    }
}
