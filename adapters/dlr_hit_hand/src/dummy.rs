//! A [`DummyEffector`] shaped like the DLR/HIT Hand II, for tests and benchmarks without
//! physics: the hand's 15 joints with their limits, and scripted contacts where a 3-finger
//! grasp of the 5 cm box would meet it.

use tasklib::effector::{DummyEffector, JointInfo, ScriptedContact};

use crate::config::{FINGERS, JOINTS};

/// Joint limits `(lower, upper, max effort)` of abduction, MCP and PIP (rad, N·m).
const LIMITS: [(f32, f32, f32); 3] = [
    (-0.2618, 0.2618, 1.15),
    (0.0, 1.4835, 1.15),
    (0.0, 1.1345, 0.6),
];

const C: [[f32; 3]; 3] = crate::site::BOX_GRASP.contact;
/// Where the thumb, index and middle flexion joints meet the box (MCP, PIP; rad): the
/// contact pose of [`crate::site::BOX_GRASP`].
pub const BOX_CONTACT: [[f32; 2]; 3] = [[C[0][1], C[0][2]], [C[1][1], C[1][2]], [C[2][1], C[2][2]]];

/// The hand's joints in command order, as the simulated hand reports them.
pub fn joints() -> Vec<JointInfo> {
    FINGERS
        .iter()
        .flat_map(|f| {
            JOINTS
                .iter()
                .zip(LIMITS)
                .map(move |(j, (lower, upper, max_effort))| JointInfo {
                    name: format!("{f}_{j}"),
                    lower,
                    upper,
                    max_effort,
                    max_velocity: 3.0,
                })
        })
        .collect()
}

/// A dummy hand whose thumb, index and middle are blocked at [`BOX_CONTACT`], each contact
/// reported on the finger's distal link.
pub fn hand_with_box() -> DummyEffector {
    let mut hand = DummyEffector::new(joints());
    for (f, contact) in BOX_CONTACT.iter().enumerate() {
        for (j, &at) in contact.iter().enumerate() {
            hand = hand.with_contact(ScriptedContact {
                joint: f * 3 + 1 + j,
                at,
                link: format!("{}_distal", FINGERS[f]),
                lever: 0.1,
            });
        }
    }
    hand
}
