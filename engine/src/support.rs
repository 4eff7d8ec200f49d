//! Supports: kinematic trays that carry objects — a table top under a grasp site that its
//! owner lowers and raises — and that hands pass through (they collide with objects only).
//!
//! A tray is a rigid set of boxes ([`SupportPart`]) in its own frame (z up, out of the tray).
//! [`crate::Sim::move_support`] sets where it goes and how fast; every step moves it along a
//! straight line towards there, so what it carries rides along smoothly.

use rapier3d::prelude::*;

use crate::world::{OBJECT_GROUP, SUPPORT_GROUP, TAG_SUPPORT, World};

/// Identifies a support in a [`crate::Sim`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct SupportId(pub usize);

/// One box of a support, in the support's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPart {
    /// The box's pose (m).
    pub pose: Pose,
    /// Its half extents (m).
    pub half_extents: Vec3,
}

/// A support: its parts, where it starts and its surface friction.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportSpec {
    /// Name, for reports and drawing.
    pub name: String,
    /// Its frame in the world at the start.
    pub pose: Pose,
    /// The boxes it is made of.
    pub parts: Vec<SupportPart>,
    /// Friction coefficient of its surfaces; an object on it gets the smaller of its own and
    /// this one.
    pub friction: f32,
}

/// A support inside the world: its body and where it is heading.
#[derive(Debug, Clone)]
pub(crate) struct SimSupport {
    pub name: String,
    pub body: RigidBodyHandle,
    /// Where it heads and how fast (m/s).
    pub target: Pose,
    pub speed: f32,
}

pub(crate) fn add_support(world: &mut World, spec: &SupportSpec, index: usize) -> SimSupport {
    let body = world
        .bodies
        .insert(RigidBodyBuilder::kinematic_position_based().pose(spec.pose));
    for part in &spec.parts {
        let h = part.half_extents.max(Vec3::splat(1e-4));
        let c = ColliderBuilder::cuboid(h.x, h.y, h.z)
            .position(part.pose)
            .friction(spec.friction.max(0.0))
            .friction_combine_rule(CoefficientCombineRule::Min)
            .collision_groups(InteractionGroups::new(
                SUPPORT_GROUP,
                OBJECT_GROUP,
                InteractionTestMode::And,
            ))
            .user_data(TAG_SUPPORT | index as u128);
        world
            .colliders
            .insert_with_parent(c, body, &mut world.bodies);
    }
    SimSupport {
        name: spec.name.clone(),
        body,
        target: spec.pose,
        speed: 0.0,
    }
}

/// How far (m) a moving support travels per radian it turns on its way.
const TRAVEL_PER_RADIAN: f32 = 0.05;

/// Moves every support one step of `dt` towards its target: the translation along a straight
/// line at its speed, the rotation turning with it ([`TRAVEL_PER_RADIAN`]), so whatever
/// rests on it is carried, not flung.
pub(crate) fn move_supports(world: &mut World, dt: f32) {
    for s in &world.supports {
        let Some(b) = world.bodies.get_mut(s.body) else {
            continue;
        };
        let at = *b.position();
        let to = s.target.translation - at.translation;
        let step = s.speed.max(0.0) * dt;
        let d = to.length();
        let next = if d <= step || d == 0.0 {
            s.target.translation
        } else {
            at.translation + to * (step / d)
        };
        // The target's quaternion on the same side as the current one: q and −q are the
        // same rotation, but a kinematic body told to go from q to −q turns a full turn in
        // one step, flinging whatever rests on it.
        let target = if at.rotation.dot(s.target.rotation) < 0.0 {
            -s.target.rotation
        } else {
            s.target.rotation
        };
        let turn = at.rotation.angle_between(target);
        let max_turn = step / TRAVEL_PER_RADIAN;
        let rotation = if turn <= max_turn || !turn.is_finite() {
            target
        } else {
            at.rotation.slerp(target, max_turn / turn)
        };
        if next != at.translation || at.rotation != rotation {
            b.set_next_kinematic_position(Pose::from_parts(next, rotation));
        }
    }
}
