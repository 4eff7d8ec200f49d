//! The cloneable physics state (everything a snapshot must capture) and collision groups.

use rapier3d::prelude::*;

use crate::support::SimSupport;

/// Collision group of hand colliders.
pub const HAND_GROUP: Group = Group::GROUP_1;
/// Collision group of free objects.
pub const OBJECT_GROUP: Group = Group::GROUP_2;
/// Collision group of the environment (table).
pub const ENV_GROUP: Group = Group::GROUP_3;
/// Collision group of supports: they carry objects and let hands pass.
pub const SUPPORT_GROUP: Group = Group::GROUP_4;

/// Collider `user_data` tag of hand links (low 32 bits: link index).
pub const TAG_HAND: u128 = 1 << 32;
/// Collider `user_data` tag of objects (low 32 bits: object index).
pub const TAG_OBJECT: u128 = 2 << 32;
/// Collider `user_data` tag of the environment.
pub const TAG_ENV: u128 = 3 << 32;
/// Collider `user_data` tag of supports (low 32 bits: support index).
pub const TAG_SUPPORT: u128 = 4 << 32;
/// The tag part of a collider's `user_data` (the low 32 bits are an index).
pub const TAG_MASK: u128 = !0xffff_ffff;

/// Interaction groups for hand colliders: the hand never collides with itself.
pub fn hand_groups() -> InteractionGroups {
    InteractionGroups::new(
        HAND_GROUP,
        OBJECT_GROUP | ENV_GROUP,
        InteractionTestMode::And,
    )
}

/// Interaction groups for objects and the environment: collide with everything.
pub fn object_groups(member: Group) -> InteractionGroups {
    InteractionGroups::new(member, Group::ALL, InteractionTestMode::And)
}

/// All of Rapier's state sets; cloning this is a snapshot.
#[derive(Clone, Default)]
pub(crate) struct World {
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub impulse_joints: ImpulseJointSet,
    pub multibody_joints: MultibodyJointSet,
    pub islands: IslandManager,
    pub broad_phase: BroadPhaseBvh,
    pub narrow_phase: NarrowPhase,
    pub ccd: CCDSolver,
    pub soft_bodies: SoftBodySet,
    /// The supports and where they head (moved every step).
    pub supports: Vec<SimSupport>,
}
