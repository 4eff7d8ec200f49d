//! The channels of a recording: topic names, schema names and their JSON schemas.

use serde_json::{Value, json};

/// One channel of a recording (see the crate docs for what each holds).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Topic {
    /// `/glove`: [`crate::GloveMsg`].
    Glove,
    /// `/handyman/cycle`: [`crate::CycleMsg`].
    Cycle,
    /// `/master/state`: [`crate::StateMsg`].
    MasterState,
    /// `/slave/state`: [`crate::StateMsg`].
    SlaveState,
    /// `/link/wire`: [`crate::WireFrame`].
    Wire,
    /// `/link/stats`: [`crate::LinkStatsMsg`].
    LinkStats,
    /// `/slave/joint_targets`: [`crate::JointStateMsg`].
    JointTargets,
    /// `/slave/joint_states`: [`crate::JointStateMsg`].
    JointStates,
    /// `/slave/adapter_phase`: [`crate::PhaseMsg`].
    Phase,
    /// `/slave/task_input`: [`crate::TaskInputMsg`].
    TaskInput,
    /// `/object`: [`crate::ObjectMsg`] (state and contacts).
    Object,
    /// `/tf`: [`crate::FrameTransform`] (the object's pose).
    ObjectPose,
    /// `/object/scene`: [`crate::SceneUpdate`] (the object's shape).
    ObjectScene,
    /// `/training`: [`crate::TrainingMsg`].
    Training,
}

impl Topic {
    /// Every topic, in channel-id order.
    pub const ALL: [Topic; 14] = [
        Topic::Glove,
        Topic::Cycle,
        Topic::MasterState,
        Topic::SlaveState,
        Topic::Wire,
        Topic::LinkStats,
        Topic::JointTargets,
        Topic::JointStates,
        Topic::Phase,
        Topic::TaskInput,
        Topic::Object,
        Topic::ObjectPose,
        Topic::ObjectScene,
        Topic::Training,
    ];

    /// The MCAP topic name.
    pub const fn name(self) -> &'static str {
        match self {
            Topic::Glove => "/glove",
            Topic::Cycle => "/handyman/cycle",
            Topic::MasterState => "/master/state",
            Topic::SlaveState => "/slave/state",
            Topic::Wire => "/link/wire",
            Topic::LinkStats => "/link/stats",
            Topic::JointTargets => "/slave/joint_targets",
            Topic::JointStates => "/slave/joint_states",
            Topic::Phase => "/slave/adapter_phase",
            Topic::TaskInput => "/slave/task_input",
            Topic::Object => "/object",
            Topic::ObjectPose => "/tf",
            Topic::ObjectScene => "/object/scene",
            Topic::Training => "/training",
        }
    }

    /// The topic named `name`, if it is one of ours.
    pub fn from_name(name: &str) -> Option<Topic> {
        Topic::ALL.into_iter().find(|t| t.name() == name)
    }

    /// The schema's name: Foxglove's well-known names for the pose and the scene, ours
    /// (`taskman.*`) for the rest.
    pub const fn schema_name(self) -> &'static str {
        match self {
            Topic::Glove => "taskman.GloveSample",
            Topic::Cycle => "taskman.HandymanCycle",
            Topic::MasterState | Topic::SlaveState => "taskman.State",
            Topic::Wire => "taskman.WireFrame",
            Topic::LinkStats => "taskman.LinkStats",
            Topic::JointTargets | Topic::JointStates => "taskman.JointState",
            Topic::Phase => "taskman.AdapterPhase",
            Topic::TaskInput => "taskman.TaskInput",
            Topic::Object => "taskman.ObjectState",
            Topic::ObjectPose => "foxglove.FrameTransform",
            Topic::ObjectScene => "foxglove.SceneUpdate",
            Topic::Training => "taskman.Training",
        }
    }

    /// The JSON schema of its messages.
    pub fn schema(self) -> Value {
        match self {
            Topic::Glove => object(&[
                ("t", num()),
                ("calibrated", array(num())),
                ("raw", array(num())),
            ]),
            Topic::Cycle => object(&[
                ("t", num()),
                ("rates", array(num())),
                ("f_w", array(num())),
                ("gesture", string()),
                ("dx", num()),
                ("state", string()),
                ("rejected", string()),
                ("released", boolean()),
            ]),
            Topic::MasterState | Topic::SlaveState => {
                object(&[("t", num()), ("state", string()), ("hold", boolean())])
            }
            Topic::Wire => object(&[
                ("t", num()),
                (
                    "direction",
                    json!({"type": "string", "enum": ["master_to_slave", "slave_to_master"]}),
                ),
                ("seq", int()),
                ("bytes", array(int())),
            ]),
            Topic::LinkStats => object(&[
                ("t", num()),
                ("side", string()),
                ("sent", int()),
                ("received", int()),
                ("dropped", int()),
                ("loss", num()),
                ("rtt_p50_ms", num()),
                ("in_session", boolean()),
            ]),
            Topic::JointTargets | Topic::JointStates => object(&[
                ("t", num()),
                ("name", array(string())),
                ("position", array(num())),
                ("velocity", array(num())),
                ("effort", array(num())),
            ]),
            Topic::TaskInput => {
                object(&[("t", num()), ("state", string()), ("targets", array(num()))])
            }
            Topic::Phase => object(&[
                ("t", num()),
                ("phase", string()),
                ("assigned", int()),
                ("in_contact", int()),
                ("at_workspace_limit", boolean()),
            ]),
            Topic::Object => object(&[
                ("t", num()),
                ("position_mm", array(num())),
                ("displacement", array(num())),
                ("held", boolean()),
                ("dropped", boolean()),
                ("in_reach", boolean()),
                (
                    "contacts",
                    array(object(&[
                        ("link", string()),
                        ("in_contact", boolean()),
                        ("normal_force", num()),
                    ])),
                ),
            ]),
            Topic::ObjectPose => object(&[
                ("timestamp", time()),
                ("parent_frame_id", string()),
                ("child_frame_id", string()),
                ("translation", vector3()),
                ("rotation", quaternion()),
            ]),
            Topic::ObjectScene => scene_update(),
            Topic::Training => object(&[
                ("t", num()),
                ("kind", string()),
                ("lesson", string()),
                ("gesture", string()),
                ("score", num()),
                ("text", string()),
                (
                    "metrics",
                    object(&[
                        ("completion_s", maybe_num()),
                        ("glove_path", num()),
                        ("object_path_mm_deg", maybe_num()),
                        ("range", maybe_num()),
                        ("drops", json!({"type": ["integer", "null"]})),
                        ("peak_force_n", maybe_num()),
                        ("excessive_force_s", maybe_num()),
                        ("smoothness", maybe_num()),
                    ]),
                ),
            ]),
        }
    }
}

fn object(props: &[(&str, Value)]) -> Value {
    let properties: serde_json::Map<String, Value> = props
        .iter()
        .map(|(k, v)| ((*k).to_string(), v.clone()))
        .collect();
    json!({"type": "object", "properties": properties})
}

fn num() -> Value {
    json!({"type": "number"})
}

/// A number, or null where it was not measured.
fn maybe_num() -> Value {
    json!({"type": ["number", "null"]})
}

fn int() -> Value {
    json!({"type": "integer"})
}

fn string() -> Value {
    json!({"type": "string"})
}

fn boolean() -> Value {
    json!({"type": "boolean"})
}

fn array(items: Value) -> Value {
    let mut m = serde_json::Map::new();
    m.insert("type".into(), "array".into());
    m.insert("items".into(), items);
    Value::Object(m)
}

fn time() -> Value {
    object(&[("sec", int()), ("nsec", int())])
}

fn vector3() -> Value {
    object(&[("x", num()), ("y", num()), ("z", num())])
}

fn quaternion() -> Value {
    object(&[("x", num()), ("y", num()), ("z", num()), ("w", num())])
}

fn scene_update() -> Value {
    let pose = object(&[("position", vector3()), ("orientation", quaternion())]);
    let color = object(&[("r", num()), ("g", num()), ("b", num()), ("a", num())]);
    let primitive = object(&[("pose", pose), ("size", vector3()), ("color", color)]);
    let entity = object(&[
        ("timestamp", time()),
        ("frame_id", string()),
        ("id", string()),
        ("lifetime", time()),
        ("frame_locked", boolean()),
        (
            "metadata",
            array(object(&[("key", string()), ("value", string())])),
        ),
        ("arrows", array(json!({"type": "object"}))),
        ("cubes", array(primitive.clone())),
        ("spheres", array(primitive)),
        ("cylinders", array(json!({"type": "object"}))),
        ("lines", array(json!({"type": "object"}))),
        ("triangles", array(json!({"type": "object"}))),
        ("texts", array(json!({"type": "object"}))),
        ("models", array(json!({"type": "object"}))),
    ]);
    object(&[
        (
            "deletions",
            array(object(&[
                ("timestamp", time()),
                ("type", int()),
                ("id", string()),
            ])),
        ),
        ("entities", array(entity)),
    ])
}
