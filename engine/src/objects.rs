//! Objects to grasp: plain shapes, a pistol-grip tool with a spring-loaded trigger, a
//! SpaceMouse-like puck on 6-DoF springs, and a table.

use rapier3d::prelude::*;

use crate::world::{ENV_GROUP, OBJECT_GROUP, TAG_ENV, TAG_OBJECT, World, object_groups};

/// Identifies an object in a [`crate::Sim`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ObjectId(pub usize);

/// Shape of a plain object (full sizes, metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ObjectShape {
    /// A box with full edge lengths.
    Box {
        /// Edge lengths along x, y, z.
        size: Vec3,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius.
        radius: f32,
        /// Full length.
        length: f32,
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f32,
    },
}

impl ObjectShape {
    pub(crate) fn collider(&self) -> ColliderBuilder {
        match *self {
            ObjectShape::Box { size } => {
                ColliderBuilder::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0)
            }
            ObjectShape::Cylinder { radius, length } => {
                ColliderBuilder::cylinder(length / 2.0, radius)
                    .rotation(Vec3::X * std::f32::consts::FRAC_PI_2)
            }
            ObjectShape::Sphere { radius } => ColliderBuilder::ball(radius),
        }
    }
}

/// A plain rigid object.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectSpec {
    /// Name, for reports.
    pub name: String,
    /// Shape.
    pub shape: ObjectShape,
    /// Mass (kg).
    pub mass: f32,
    /// Friction coefficient.
    pub friction: f32,
    /// Initial pose in the world.
    pub pose: Pose,
}

impl ObjectSpec {
    /// A box of edge `size` metres, `mass` kg, friction 1, at `pose`.
    pub fn cube(name: &str, size: f32, mass: f32, pose: Pose) -> Self {
        Self {
            name: name.into(),
            shape: ObjectShape::Box {
                size: Vec3::splat(size),
            },
            mass,
            friction: 1.0,
            pose,
        }
    }
}

/// A pistol-grip tool: a grip with a barrel and a spring-loaded trigger sliding into the grip.
///
/// Tool frame: grip along z (centred at the origin), the barrel (a drill's motor housing) on
/// top along x, over the grip and reaching back behind it, trigger in front of the grip on the
/// +x side; squeezing pushes the trigger along −x. The parts' sizes are [`PISTOL_PARTS`].
#[derive(Debug, Clone, PartialEq)]
pub struct PistolSpec {
    /// Name.
    pub name: String,
    /// Initial pose.
    pub pose: Pose,
    /// Total mass of grip and barrel (kg).
    pub mass: f32,
    /// Friction coefficient.
    pub friction: f32,
    /// Full trigger travel (m).
    pub travel: f32,
    /// Trigger spring stiffness (N/m).
    pub spring: f32,
    /// Spring preload (N) holding the released trigger at zero travel.
    pub preload: f32,
}

impl PistolSpec {
    /// The force it takes to hold the trigger at full travel (N): preload plus spring.
    pub fn full_travel_force(&self) -> f32 {
        self.preload.max(0.0) + self.spring.max(0.0) * self.travel.max(0.0)
    }
}

/// The pistol's parts in its tool frame, `(centre, half extents)` (m): grip, the grip's
/// fuller front below the trigger (where the fingers wrap), barrel, and the trigger at zero
/// travel (near the grip's upper edge, tool −y).
pub const PISTOL_PARTS: [(Vec3, Vec3); 4] = [
    (Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.015, 0.015, 0.05)),
    (
        Vec3::new(0.021, 0.0, -0.021),
        Vec3::new(0.006, 0.015, 0.029),
    ),
    (
        Vec3::new(-0.02, 0.0, 0.0675),
        Vec3::new(0.06, 0.015, 0.0175),
    ),
    (
        Vec3::new(0.035, -0.01, 0.025),
        Vec3::new(0.005, 0.007, 0.012),
    ),
];

/// Friction of the trigger's smooth plastic (the tool's own friction where that is lower): a
/// finger resting on it does not hold it in against its spring.
pub const TRIGGER_FRICTION: f32 = 0.3;

impl Default for PistolSpec {
    /// A light power tool with a power tool's trigger switch: 0.3 kg, 3 N preload and
    /// 400 N/m over 8 mm (6.2 N at full travel).
    fn default() -> Self {
        Self {
            name: "pistol".into(),
            pose: Pose::IDENTITY,
            mass: 0.3,
            friction: 1.0,
            travel: 0.008,
            spring: 400.0,
            preload: 3.0,
        }
    }
}

/// A SpaceMouse-like puck held to the world by springs in all six DoF.
#[derive(Debug, Clone, PartialEq)]
pub struct PuckSpec {
    /// Name.
    pub name: String,
    /// Rest pose (the puck's axis is its local z).
    pub pose: Pose,
    /// Radius (m).
    pub radius: f32,
    /// Height (m).
    pub height: f32,
    /// Mass (kg).
    pub mass: f32,
    /// Friction coefficient.
    pub friction: f32,
    /// Translational spring stiffness (N/m).
    pub linear_stiffness: f32,
    /// Rotational spring stiffness (N·m/rad).
    pub angular_stiffness: f32,
    /// Damping on every axis (N·s/m or N·m·s/rad).
    pub damping: f32,
}

impl Default for PuckSpec {
    fn default() -> Self {
        Self {
            name: "puck".into(),
            pose: Pose::IDENTITY,
            radius: 0.04,
            height: 0.05,
            mass: 0.1,
            friction: 1.0,
            linear_stiffness: 800.0,
            angular_stiffness: 2.0,
            damping: 0.5,
        }
    }
}

/// A table: a fixed box whose top face centre is at `top`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableSpec {
    /// Centre of the top face in the world.
    pub top: Vec3,
    /// Edge lengths.
    pub size: Vec3,
    /// Friction coefficient.
    pub friction: f32,
}

/// What kind of object, with its extra handles.
#[derive(Debug, Clone)]
pub(crate) enum ObjectKind {
    Plain,
    Pistol { trigger: MultibodyJointHandle },
    Puck { rest: Pose },
}

/// An object inside the simulation.
#[derive(Debug, Clone)]
pub(crate) struct SimObject {
    pub name: String,
    pub body: RigidBodyHandle,
    pub kind: ObjectKind,
}

fn object_collider(c: ColliderBuilder, friction: f32, index: usize) -> ColliderBuilder {
    c.friction(friction)
        .collision_groups(object_groups(OBJECT_GROUP))
        .user_data(TAG_OBJECT | index as u128)
}

pub(crate) fn add_plain(world: &mut World, spec: &ObjectSpec, index: usize) -> SimObject {
    let body = world
        .bodies
        .insert(RigidBodyBuilder::dynamic().pose(spec.pose).can_sleep(false));
    let c = object_collider(spec.shape.collider(), spec.friction, index).mass(spec.mass.max(1e-4));
    world
        .colliders
        .insert_with_parent(c, body, &mut world.bodies);
    SimObject {
        name: spec.name.clone(),
        body,
        kind: ObjectKind::Plain,
    }
}

pub(crate) fn add_pistol(world: &mut World, spec: &PistolSpec, index: usize) -> Option<SimObject> {
    let body = world
        .bodies
        .insert(RigidBodyBuilder::dynamic().pose(spec.pose).can_sleep(false));
    let m = spec.mass.max(1e-3);
    let [grip, front, barrel, (trigger_at, trigger_half)] = PISTOL_PARTS;
    for ((at, h), share) in [(grip, 0.5), (front, 0.1), (barrel, 0.4)] {
        let c = object_collider(ColliderBuilder::cuboid(h.x, h.y, h.z), spec.friction, index)
            .translation(at)
            .mass(m * share);
        world
            .colliders
            .insert_with_parent(c, body, &mut world.bodies);
    }
    // Trigger: slides along −x into the grip, starting 15 mm in front of it.
    let start = trigger_at;
    let trigger = world.bodies.insert(
        RigidBodyBuilder::dynamic()
            .pose(spec.pose * Pose::from_translation(start))
            .can_sleep(false),
    );
    let tc = object_collider(
        ColliderBuilder::cuboid(trigger_half.x, trigger_half.y, trigger_half.z),
        TRIGGER_FRICTION.min(spec.friction),
        index,
    )
    .mass(0.005);
    world
        .colliders
        .insert_with_parent(tc, trigger, &mut world.bodies);
    let align = Pose::from_rotation(Rotation::from_rotation_arc(Vec3::X, -Vec3::X));
    let data = GenericJointBuilder::new(JointAxesMask::LOCKED_PRISMATIC_AXES)
        .local_frame1(Pose::from_translation(start) * align)
        .local_frame2(align)
        .limits(JointAxis::LinX, [0.0, spec.travel.max(1e-4)])
        .contacts_enabled(false)
        .build();
    let trigger_joint = world.multibody_joints.insert(body, trigger, data, true)?;
    let (mb, id) = world.multibody_joints.get_mut(trigger_joint)?;
    let k = spec.spring.max(0.0);
    let rest = if k > 0.0 {
        -spec.preload.max(0.0) / k
    } else {
        0.0
    };
    let link = mb.link_mut(id)?;
    link.joint.set_spring(0, k, rest);
    Some(SimObject {
        name: spec.name.clone(),
        body,
        kind: ObjectKind::Pistol {
            trigger: trigger_joint,
        },
    })
}

pub(crate) fn add_puck(world: &mut World, spec: &PuckSpec, index: usize) -> Option<SimObject> {
    let anchor = world
        .bodies
        .insert(RigidBodyBuilder::fixed().pose(spec.pose));
    let body = world
        .bodies
        .insert(RigidBodyBuilder::dynamic().pose(spec.pose).can_sleep(false));
    let c = object_collider(
        ColliderBuilder::cylinder(spec.height / 2.0, spec.radius)
            .rotation(Vec3::X * std::f32::consts::FRAC_PI_2),
        spec.friction,
        index,
    )
    .mass(spec.mass.max(1e-3));
    world
        .colliders
        .insert_with_parent(c, body, &mut world.bodies);
    let data = GenericJointBuilder::new(JointAxesMask::empty())
        .contacts_enabled(false)
        .build();
    let joint = world.multibody_joints.insert(anchor, body, data, true)?;
    let (mb, id) = world.multibody_joints.get_mut(joint)?;
    let a = mb.link(id)?.assembly_id();
    for i in 0..6 {
        mb.damping_mut()[a + i] = spec.damping.max(0.0);
    }
    let link = mb.link_mut(id)?;
    for i in 0..3 {
        link.joint
            .set_spring(i, spec.linear_stiffness.max(0.0), 0.0);
        link.joint
            .set_spring(i + 3, spec.angular_stiffness.max(0.0), 0.0);
    }
    Some(SimObject {
        name: spec.name.clone(),
        body,
        kind: ObjectKind::Puck { rest: spec.pose },
    })
}

pub(crate) fn add_table(world: &mut World, spec: &TableSpec) {
    let h = spec.size * 0.5;
    let c = ColliderBuilder::cuboid(h.x, h.y, h.z)
        .translation(spec.top - Vec3::Z * h.z)
        .friction(spec.friction)
        .collision_groups(object_groups(ENV_GROUP))
        .user_data(TAG_ENV);
    world.colliders.insert(c);
}
