//! The lab's key expressions, in one place.
//!
//! Data: `taskman/<lab>/<cell>/cmd` (master → slave datagrams), `…/ack` (slave → master),
//! `…/status/slave` and `…/status/master` (JSON, ~5 Hz), `…/joints` (the hand's joint state
//! as CDR `sensor_msgs/msg/JointState`); `…/record` is reserved for recordings. For ROS 2
//! (`zenoh-bridge-ros2dds` maps the ROS topic `/<cell>/joint_states` to the key
//! `<cell>/joint_states`): `<cell>/joint_states` and `<cell>/object_pose`.
//!
//! Liveliness tokens: `taskman/<lab>/<cell>/slave` while the cell's slave runs;
//! `taskman/<lab>/<cell>/master/<operator>/<session id>` while a master commands it.

use crate::{Error, Result};

/// Checks that `name` can be one chunk of a key expression (`what`: lab, cell, operator).
pub fn check_name(what: &'static str, name: &str) -> Result<()> {
    let ok = !name.is_empty()
        && name.len() <= 64
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        && name != "."
        && name != "..";
    if ok {
        Ok(())
    } else {
        Err(Error::BadName {
            what,
            name: name.to_string(),
        })
    }
}

/// The keys of one cell of one lab.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CellKeys {
    /// The lab.
    pub lab: String,
    /// The cell.
    pub cell: String,
}

impl CellKeys {
    /// The keys of `cell` in `lab` (both checked with [`check_name`]).
    pub fn new(lab: &str, cell: &str) -> Result<Self> {
        check_name("lab", lab)?;
        check_name("cell", cell)?;
        Ok(Self {
            lab: lab.to_string(),
            cell: cell.to_string(),
        })
    }

    fn key(&self, leaf: &str) -> String {
        format!("taskman/{}/{}/{leaf}", self.lab, self.cell)
    }

    /// Master → slave link datagrams.
    pub fn cmd(&self) -> String {
        self.key("cmd")
    }

    /// Slave → master link datagrams (acks, challenges, heartbeats).
    pub fn ack(&self) -> String {
        self.key("ack")
    }

    /// The slave's JSON status.
    pub fn slave_status(&self) -> String {
        self.key("status/slave")
    }

    /// The master's JSON status.
    pub fn master_status(&self) -> String {
        self.key("status/master")
    }

    /// The hand's joint state (CDR `sensor_msgs/msg/JointState`).
    pub fn joints(&self) -> String {
        self.key("joints")
    }

    /// Reserved for a cell's recording.
    pub fn record(&self) -> String {
        self.key("record")
    }

    /// The slave's liveliness token.
    pub fn slave_token(&self) -> String {
        self.key("slave")
    }

    /// Every master's liveliness token of this cell.
    pub fn masters(&self) -> String {
        self.key("master/**")
    }

    /// The master commanding the cell as its slave sees it: the slave puts the newest master
    /// token it sees (empty: none) whenever that changes, and answers a query with every one
    /// it sees, newest last. In peer mode the masters may reach only the slave, not one
    /// another; the slave relays who commands so the one-master rule holds there too.
    pub fn owner(&self) -> String {
        self.key("owner")
    }

    /// The liveliness token of the master run by `operator` in session `zid`.
    pub fn master_token(&self, operator: &str, zid: &str) -> String {
        self.key(&format!("master/{operator}/{zid}"))
    }

    /// The ROS 2 joint state key (`/<cell>/joint_states` through the bridge).
    pub fn ros_joint_states(&self) -> String {
        format!("{}/joint_states", self.cell)
    }

    /// The ROS 2 object pose key (`/<cell>/object_pose` through the bridge).
    pub fn ros_object_pose(&self) -> String {
        format!("{}/object_pose", self.cell)
    }
}

/// What a key of `lab` names: `(cell, leaf)` for `taskman/<lab>/<cell>/<leaf…>`.
pub fn split<'k>(lab: &str, key: &'k str) -> Option<(&'k str, &'k str)> {
    let rest = key
        .strip_prefix("taskman/")?
        .strip_prefix(lab)?
        .strip_prefix('/')?;
    rest.split_once('/')
}

/// The operator a master token `taskman/<lab>/<cell>/master/<operator>/<zid>` names.
pub fn master_operator(key: &str) -> Option<&str> {
    let (_, rest) = key.split_once("/master/")?;
    rest.split('/').next()
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn names_are_single_chunks() {
        for good in ["default", "cell-1", "glove_2", "a.b"] {
            check_name("cell", good).unwrap();
        }
        for bad in [
            "",
            "a/b",
            "*",
            "**",
            "a$b",
            "a?b",
            "a#b",
            "..",
            &"x".repeat(65),
        ] {
            let e = check_name("cell", bad).unwrap_err();
            assert!(matches!(e, Error::BadName { what: "cell", .. }), "{bad}");
        }
    }

    #[test]
    fn keys_name_the_cell() {
        let k = CellKeys::new("lab1", "c2").unwrap();
        assert_eq!(k.cmd(), "taskman/lab1/c2/cmd");
        assert_eq!(k.ack(), "taskman/lab1/c2/ack");
        assert_eq!(k.slave_status(), "taskman/lab1/c2/status/slave");
        assert_eq!(k.joints(), "taskman/lab1/c2/joints");
        assert_eq!(k.record(), "taskman/lab1/c2/record");
        assert_eq!(k.ros_joint_states(), "c2/joint_states");
        let t = k.master_token("ann", "abc");
        assert_eq!(t, "taskman/lab1/c2/master/ann/abc");
        assert_eq!(master_operator(&t), Some("ann"));
        assert_eq!(
            split("lab1", &k.slave_status()),
            Some(("c2", "status/slave"))
        );
        assert_eq!(split("lab2", &k.slave_status()), None);
    }
}
