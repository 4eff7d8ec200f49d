//! The object in Foxglove's well-known shapes: its pose as a `FrameTransform`, its shape as a
//! `SceneUpdate` entity (what Foxglove's 3D panel draws).

use recording::messages::{
    Color, KeyValue, Pose as FoxPose, Primitive, Quaternion, SceneEntity, Time, Vector3,
};
use recording::{FrameTransform, ObjectMsg, SceneUpdate};

use super::OBJECT_SIZE_M;

/// The object's pose as Foxglove's transform and its shape as a scene entity.
pub(super) fn object_messages(
    t: f64,
    pose: &engine::Pose,
    o: &ObjectMsg,
    kind: workcell::ObjectKind,
) -> (FrameTransform, SceneUpdate) {
    let p = pose.translation;
    let q = pose.rotation;
    let translation = Vector3 {
        x: f64::from(p.x),
        y: f64::from(p.y),
        z: f64::from(p.z),
    };
    let rotation = Quaternion {
        x: f64::from(q.x),
        y: f64::from(q.y),
        z: f64::from(q.z),
        w: f64::from(q.w),
    };
    let timestamp = Time::from_secs(t);
    let tf = FrameTransform {
        timestamp,
        parent_frame_id: "hand".into(),
        child_frame_id: "object".into(),
        translation,
        rotation,
    };
    let (r, gr, b) = if o.dropped {
        (0.9, 0.2, 0.2)
    } else if o.held {
        (0.2, 0.8, 0.3)
    } else {
        (0.8, 0.7, 0.3)
    };
    let shape = Primitive {
        pose: FoxPose {
            position: Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.0,
            },
            orientation: Quaternion {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                w: 1.0,
            },
        },
        size: Vector3 {
            x: OBJECT_SIZE_M,
            y: OBJECT_SIZE_M,
            z: OBJECT_SIZE_M,
        },
        color: Color {
            r,
            g: gr,
            b,
            a: 1.0,
        },
    };
    let sphere = kind == workcell::ObjectKind::Sphere;
    let flag = |b: bool| if b { "yes" } else { "no" }.to_string();
    let entity = SceneEntity {
        timestamp,
        frame_id: "object".into(),
        id: "object".into(),
        lifetime: Time { sec: 0, nsec: 0 },
        frame_locked: true,
        metadata: vec![
            KeyValue {
                key: "held".into(),
                value: flag(o.held),
            },
            KeyValue {
                key: "dropped".into(),
                value: flag(o.dropped),
            },
        ],
        cubes: if sphere { Vec::new() } else { vec![shape] },
        spheres: if sphere { vec![shape] } else { Vec::new() },
        arrows: Vec::new(),
        cylinders: Vec::new(),
        lines: Vec::new(),
        triangles: Vec::new(),
        texts: Vec::new(),
        models: Vec::new(),
    };
    (
        tf,
        SceneUpdate {
            deletions: Vec::new(),
            entities: vec![entity],
        },
    )
}
