//! The messages of a recording, one type per kind of channel. Every message is JSON on the
//! wire; times are the session's clock in seconds (`t`), the MCAP log time the same in
//! nanoseconds (plus the recording's epoch offset, see [`crate::Writer::create`]).
//!
//! The object's pose and its shape use Foxglove's well-known schemas
//! (`foxglove.FrameTransform`, `foxglove.SceneUpdate`) so that Foxglove's 3D panel shows
//! them; the joint states follow ROS's `sensor_msgs/JointState` (name, position, velocity,
//! effort), which Foxglove plots by field.

use serde::{Deserialize, Serialize};

/// One glove sample: the 22 sensors in canonical radians after calibration, and the raw
/// readings where the source had them (a CyberGlove's bytes; a trace file is already
/// calibrated).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GloveMsg {
    /// Sample time (s).
    pub t: f64,
    /// The 22 calibrated sensors (rad).
    pub calibrated: Vec<f32>,
    /// The raw readings the sample was calibrated from, if the source had them: a CyberGlove's
    /// record bytes (0–255) as it sent them, 22 in glove order or 18 without the DIP sensors.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub raw: Option<Vec<f32>>,
}

/// One HandyMan recognition cycle: rates, f_w scores, the gesture, Δx and the master state
/// after it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleMsg {
    /// Cycle time (s).
    pub t: f64,
    /// The joint-angle rates the recognizer saw (rad/s).
    pub rates: Vec<f32>,
    /// The f_w score of each gesture window.
    pub f_w: Vec<f32>,
    /// The recognized gesture's code (`GRASP3`, `3:XTP`, `NONE`).
    pub gesture: String,
    /// The active DoF's displacement this cycle (mm or deg).
    pub dx: f32,
    /// The master's state after the cycle.
    pub state: String,
    /// Why the master refused the gesture, if it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejected: Option<String>,
    /// Whether the object or tool was released this cycle.
    pub released: bool,
}

/// A state machine's state, written when it changes (`/master/state`, `/slave/state`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StateMsg {
    /// Time of the change (s).
    pub t: f64,
    /// The state's label.
    pub state: String,
    /// Whether the slave's fail-safe hold is engaged (false on the master).
    pub hold: bool,
}

/// Which way a wire frame went.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// A command (or hello) from the master.
    MasterToSlave,
    /// An ack (or challenge) from the slave.
    SlaveToMaster,
}

/// One link datagram as it was on the wire.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WireFrame {
    /// Time it was sent or received (s).
    pub t: f64,
    /// Which way it went.
    pub direction: Direction,
    /// Its sequence number (0 for a handshake datagram that carries none).
    pub seq: u64,
    /// Its bytes.
    pub bytes: Vec<u8>,
}

/// Joint positions, velocities and efforts by name (`sensor_msgs/JointState`'s shape), for
/// the targets the adapter commanded and the state the hand reported.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointStateMsg {
    /// Time (s).
    pub t: f64,
    /// Joint names as in the URDF.
    pub name: Vec<String>,
    /// Positions (rad or m).
    pub position: Vec<f32>,
    /// Velocities (rad/s or m/s); empty for targets.
    pub velocity: Vec<f32>,
    /// Effort: the torque/force estimate (N·m or N), or the target's stiffness for targets.
    pub effort: Vec<f32>,
}

/// Seconds and nanoseconds (Foxglove's `time`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Time {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds.
    pub nsec: u32,
}

impl Time {
    /// `t` seconds (negative or non-finite: 0).
    pub fn from_secs(t: f64) -> Self {
        let ns = crate::secs_to_ns(t);
        Self {
            sec: u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX),
            nsec: (ns % 1_000_000_000) as u32,
        }
    }

    /// As seconds.
    pub fn secs(self) -> f64 {
        f64::from(self.sec) + f64::from(self.nsec) * 1e-9
    }
}

/// A 3-vector (m).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Vector3 {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
}

/// A unit quaternion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

/// Foxglove's `FrameTransform`: the object's frame in the hand's root frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrameTransform {
    /// When.
    pub timestamp: Time,
    /// The hand's root frame (`hand`).
    pub parent_frame_id: String,
    /// The object's frame (`object`).
    pub child_frame_id: String,
    /// Origin (m).
    pub translation: Vector3,
    /// Orientation.
    pub rotation: Quaternion,
}

/// A pose (Foxglove's `Pose`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Position (m).
    pub position: Vector3,
    /// Orientation.
    pub orientation: Quaternion,
}

/// An RGBA colour in 0..1 (Foxglove's `Color`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Color {
    /// Red.
    pub r: f64,
    /// Green.
    pub g: f64,
    /// Blue.
    pub b: f64,
    /// Opacity.
    pub a: f64,
}

/// A box or a sphere (Foxglove's `CubePrimitive` / `SpherePrimitive`: pose, size, colour).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Primitive {
    /// Its pose in the entity's frame.
    pub pose: Pose,
    /// Its extent along x, y, z (m; a sphere's diameters).
    pub size: Vector3,
    /// Its colour.
    pub color: Color,
}

/// Key–value metadata of an entity (Foxglove's `KeyValuePair`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct KeyValue {
    /// Key.
    pub key: String,
    /// Value.
    pub value: String,
}

/// One scene entity (Foxglove's `SceneEntity`, with the primitives we use; the others are
/// written empty).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneEntity {
    /// When.
    pub timestamp: Time,
    /// The frame it is drawn in.
    pub frame_id: String,
    /// Its id (`object`).
    pub id: String,
    /// How long it stays without an update (0: until replaced).
    pub lifetime: Time,
    /// Whether it moves with its frame.
    pub frame_locked: bool,
    /// Held, dropped, in reach.
    pub metadata: Vec<KeyValue>,
    /// Boxes.
    pub cubes: Vec<Primitive>,
    /// Spheres.
    pub spheres: Vec<Primitive>,
    /// Unused kinds, written empty so that every field Foxglove's schema names is there.
    #[serde(default)]
    pub arrows: Vec<serde_json::Value>,
    /// Unused.
    #[serde(default)]
    pub cylinders: Vec<serde_json::Value>,
    /// Unused.
    #[serde(default)]
    pub lines: Vec<serde_json::Value>,
    /// Unused.
    #[serde(default)]
    pub triangles: Vec<serde_json::Value>,
    /// Unused.
    #[serde(default)]
    pub texts: Vec<serde_json::Value>,
    /// Unused.
    #[serde(default)]
    pub models: Vec<serde_json::Value>,
}

/// Foxglove's `SceneUpdate`: the object as a shape.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SceneUpdate {
    /// Entities removed (none).
    pub deletions: Vec<serde_json::Value>,
    /// Entities added or replaced.
    pub entities: Vec<SceneEntity>,
}

/// One link's contact readout.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// Link name as in the URDF.
    pub link: String,
    /// Whether it touches anything but the hand.
    pub in_contact: bool,
    /// Total normal force (N).
    pub normal_force: f32,
}

/// The object's state and the hand's contacts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ObjectMsg {
    /// Time (s).
    pub t: f64,
    /// Position in the hand's root frame (mm).
    pub position_mm: [f32; 3],
    /// Displacement since the grasp latched (XR, XT, YR, YT, ZR, ZT: deg and mm).
    pub displacement: [f32; 6],
    /// Whether the hand holds it.
    pub held: bool,
    /// Whether it is lost.
    pub dropped: bool,
    /// Whether it is within the grasp's reach.
    pub in_reach: bool,
    /// Links in contact (those touching, with their force).
    pub contacts: Vec<Contact>,
}

/// The adapter's phase and the grasp's fingers, written when they change.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PhaseMsg {
    /// Time (s).
    pub t: f64,
    /// The phase's name.
    pub phase: String,
    /// Fingers assigned to the grasp.
    pub assigned: u8,
    /// Assigned fingers in contact.
    pub in_contact: u8,
    /// Whether the target lay beyond the grasp's workspace.
    pub at_workspace_limit: bool,
}

/// What the slave side gave its adapter (the task in force and its targets), written when it
/// changes: the input a direct task list drives, and what a slave's link made of its commands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskInputMsg {
    /// Time (s).
    pub t: f64,
    /// The slave state's label (the task in force).
    pub state: String,
    /// Commanded object displacement per DoF since the grasp, in the paper's table order XR,
    /// XT, YR, YT, ZR, ZT (mm or degrees).
    pub targets: [f32; 6],
}

/// One side's link health, once a second.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkStatsMsg {
    /// Time (s).
    pub t: f64,
    /// `master` or `slave`.
    pub side: String,
    /// Datagrams sent.
    pub sent: u64,
    /// Datagrams received and accepted.
    pub received: u64,
    /// Datagrams dropped (stale, duplicate, corrupt, unauthenticated).
    pub dropped: u64,
    /// Round-trip loss (master only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loss: Option<f64>,
    /// Median round-trip time (ms; master only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtt_p50_ms: Option<f64>,
    /// Whether a session is running.
    pub in_session: bool,
}

/// A training prompt or the score of an attempt.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainingMsg {
    /// Time (s).
    pub t: f64,
    /// `prompt` or `score`.
    pub kind: String,
    /// The lesson's name.
    pub lesson: String,
    /// The gesture asked for.
    pub gesture: String,
    /// The attempt's score (0–100), for a score.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub score: Option<f32>,
    /// The text shown.
    pub text: String,
    /// The attempt's operator metrics, for a score.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub metrics: Option<handyman::training::AttemptMetrics>,
}
