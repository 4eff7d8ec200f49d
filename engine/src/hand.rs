//! Building a [`HandModel`] into Rapier.
//!
//! - Links joined by fixed (or locked, or unsupported-type) joints are merged into one rigid
//!   body; their colliders and mass properties are combined.
//! - Every chain hanging off the palm becomes its own multibody, rooted at a collider-less
//!   "mount" body that sits on the palm (fixed, or kinematic so an arm can move the hand).
//!   Chains coupled by a mimic joint share one multibody, since a DoF coupling only exists
//!   within a multibody.
//! - Mimic joints are Rapier multibody DoF couplings (`q_f = m·q_l + o`, exact). A follower
//!   that its coupling drives past its own limits somewhere in its leader's range
//!   ([`Coupling::stops_inside_leader_range`]) also gets its limits in Rapier, and where its
//!   leader is beyond [`Coupling::leader_range`] its coupling becomes `q_f = limit` (its
//!   coefficient 0): it rests on its stop while the leader goes on (switched before each
//!   step; see [`crate::kinematics`] on why the leader is not stopped). Hinges are 1-DoF
//!   joints, so a 2-DoF base is two hinges.
//! - Collision: primitives stay primitives, meshes become convex hulls; the hand never
//!   collides with itself.

use std::collections::HashMap;

use rapier3d::parry::mass_properties::MassProperties;
use rapier3d::prelude::*;

use crate::control::Impedance;
use crate::error::{Error, Result};
use crate::kinematics::Coupling;
use crate::model::{Geometry, HandModel, Link, Shape};
use crate::world::{TAG_HAND, World, hand_groups};

/// Fallback density for links without inertia (kg/m³): water.
pub const FALLBACK_DENSITY: f32 = 1000.0;
/// Most movable joints in one multibody (a chain hanging off the palm, with the chains it is
/// mimic-coupled to). A finger has 3–5, an arm carrying a hand some 30; Rapier keeps a
/// Jacobian per link over all joints of its multibody, so memory grows with the square of this
/// number and a longer chain is refused ([`Error::ChainTooLong`]).
pub const MAX_MULTIBODY_DOFS: usize = 128;
/// Smallest mass any link gets (kg).
pub const MIN_LINK_MASS: f32 = 0.001;

/// Default torsional friction length of fingertip contacts (m): 0, Rapier's point contacts.
/// 1–2 mm (a firm rubber pad's ~1.5–3 mm patch) cut the built-in hand's pinched box's turn
/// as the pinch closes from 14–17° to 1–6° (`sessions::soft_fingertips_…`), but flipped
/// chaotic suite outcomes both ways (Table III's 3:ZRP 100 → 90 % at 2 mm; a cylinder's
/// 3:XTP at 1 mm), so it is opt-in until those are understood.
pub const TORSIONAL_FRICTION: f32 = 0.0;

/// Options for building the hand.
#[derive(Debug, Clone)]
pub struct HandOptions {
    /// Palm pose in the world.
    pub mount: Pose,
    /// Palm on a kinematic mount (movable by [`crate::Sim::set_mount_pose`]) instead of fixed.
    pub kinematic_mount: bool,
    /// Friction coefficient of the hand's colliders.
    pub friction: f32,
    /// Soft-finger contact: each contact with an object resists spin about its normal with a
    /// torque of up to this length (m) times its normal force; 0 gives Rapier's point contacts.
    pub torsional_friction: f32,
    /// Reflected rotor inertia added to every joint (kg·m² or kg); stabilises light links.
    pub armature: f32,
    /// Let fingers that are at rest and touch no awake object sleep (Rapier islands); a finger
    /// wakes when its command changes, when the mount moves, or when something touches it.
    /// Objects never sleep, so a finger holding an object is always simulated.
    pub allow_sleep: bool,
    /// The hand's own weight is compensated, as a real hand's joint controllers do: its links
    /// feel no gravity (objects still do).
    pub gravity_compensated: bool,
    /// The DoF values (model order, [`HandModel::dof_joints`]) the hand starts at and holds
    /// until commanded, clamped into the joint limits; empty: each at 0 clamped into its
    /// limits. An adapter's open pose, so an object placed for a grasp is not inside a finger
    /// that starts closed (a parallel gripper's jaws).
    pub start: Vec<f32>,
}

impl Default for HandOptions {
    fn default() -> Self {
        Self {
            mount: Pose::IDENTITY,
            kinematic_mount: false,
            friction: 1.0,
            torsional_friction: TORSIONAL_FRICTION,
            armature: 2e-5,
            allow_sleep: true,
            gravity_compensated: false,
            start: Vec::new(),
        }
    }
}

/// One movable joint of the simulated hand (independent or mimic follower).
#[derive(Debug, Clone)]
pub(crate) struct HandJoint {
    /// Index into the model's joints.
    pub model_joint: usize,
    /// The multibody link that the joint moves.
    pub handle: MultibodyJointHandle,
    /// Spatial axis of the generalized coordinate: 0 (prismatic) or 3 (revolute).
    pub axis: usize,
    /// `(leader index in SimHand::joints, law)` for mimic followers.
    pub coupling: Option<(usize, Coupling)>,
    /// The joint's limits in Rapier, if it has any (switched on only while they act:
    /// [`crate::joint_limits`]).
    pub limits: Option<[f32; 2]>,
}

/// The hand inside a simulation.
#[derive(Debug, Clone)]
pub(crate) struct SimHand {
    pub model: HandModel,
    pub palm: RigidBodyHandle,
    pub mounts: Vec<RigidBodyHandle>,
    pub mount_pose: Pose,
    pub joints: Vec<HandJoint>,
    /// Indices into `joints` of the independent DoF, in command order.
    pub dofs: Vec<usize>,
    pub control: Vec<Impedance>,
    /// The commands last written into the multibody springs (to detect changes and wake).
    pub applied: Vec<Option<Impedance>>,
    pub link_body: Vec<RigidBodyHandle>,
    pub link_in_body: Vec<Pose>,
    /// Links that own at least one collider (the contact-sensing links).
    pub sensing_links: Vec<usize>,
    pub num_multibodies: usize,
}

pub(crate) fn shape_for(geometry: &Geometry) -> Option<(SharedShape, Pose)> {
    Some(match geometry {
        Geometry::Box { half_extents: h } => (SharedShape::cuboid(h.x, h.y, h.z), Pose::IDENTITY),
        // Parry's cylinder runs along y, URDF's along z.
        Geometry::Cylinder { radius, length } => (
            SharedShape::cylinder(length * 0.5, *radius),
            Pose::from_rotation(Rotation::from_rotation_x(std::f32::consts::FRAC_PI_2)),
        ),
        Geometry::Capsule { radius, length } => (
            SharedShape::capsule_z(length * 0.5, *radius),
            Pose::IDENTITY,
        ),
        Geometry::Sphere { radius } => (SharedShape::ball(*radius), Pose::IDENTITY),
        Geometry::Mesh(m) => {
            let pts: Vec<Vector> = m.all_vertices().collect();
            if pts.is_empty() {
                return None;
            }
            match SharedShape::convex_hull(&pts) {
                Some(s) => (s, Pose::IDENTITY),
                None => {
                    // Degenerate (flat) mesh: its bounding box.
                    let (lo, hi) = pts.iter().fold(
                        (Vector::splat(f32::MAX), Vector::splat(f32::MIN)),
                        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
                    );
                    let h = ((hi - lo) * 0.5).max(Vector::splat(1e-4));
                    (
                        SharedShape::cuboid(h.x, h.y, h.z),
                        Pose::from_translation((lo + hi) * 0.5),
                    )
                }
            }
        }
    })
}

/// Mass properties of a link in its own frame, with the documented fallback.
pub(crate) fn link_mass(link: &Link) -> MassProperties {
    if let Some(i) = &link.inertial {
        let [ixx, ixy, ixz, iyy, iyz, izz] = i.inertia;
        let m = Mat3::from_cols(
            Vector::new(ixx, ixy, ixz),
            Vector::new(ixy, iyy, iyz),
            Vector::new(ixz, iyz, izz),
        );
        let r = Mat3::from_quat(i.origin.rotation);
        let world = r * m * r.transpose();
        let mp = MassProperties::with_inertia_matrix(i.origin.translation, i.mass, world);
        return floor_inertia(mp);
    }
    let from = |shapes: &[Shape]| -> MassProperties {
        shapes
            .iter()
            .filter_map(|s| {
                shape_for(&s.geometry).map(|(sh, extra)| {
                    sh.mass_properties(FALLBACK_DENSITY)
                        .transform_by(&(s.origin * extra))
                })
            })
            .sum()
    };
    let mut mp = from(&link.collisions);
    if mp.mass() <= 0.0 {
        mp = from(&link.visuals);
    }
    if mp.mass() <= 0.0 {
        let r = 0.01f32;
        return MassProperties::new(
            Vector::ZERO,
            MIN_LINK_MASS,
            Vector::splat(0.4 * MIN_LINK_MASS * r * r),
        );
    }
    if mp.mass() < MIN_LINK_MASS {
        mp.set_mass(MIN_LINK_MASS, true);
    }
    floor_inertia(mp)
}

/// Keeps principal inertias above a tiny floor so the multibody mass matrix stays well posed.
fn floor_inertia(mut mp: MassProperties) -> MassProperties {
    let floor = 1e-9f32.max(mp.mass() * 1e-6);
    let pi = mp.principal_inertia();
    if pi.min_element() < floor {
        mp = MassProperties::with_principal_inertia_frame(
            mp.local_com,
            mp.mass(),
            pi.max(Vector::splat(floor)),
            mp.principal_inertia_local_frame,
        );
    }
    mp
}

/// Builds `model` into `world`.
pub(crate) fn build_hand(
    world: &mut World,
    model: &HandModel,
    opts: &HandOptions,
) -> Result<SimHand> {
    let nl = model.links.len();
    let order = model.links_topological();
    // Initial joint positions: 0 clamped into the limits; followers from their leader.
    let mut q0 = vec![0.0f32; model.joints.len()];
    for (j, joint) in model.joints.iter().enumerate() {
        if joint.is_movable() {
            q0[j] = if joint.locked {
                joint.lower
            } else {
                0.0f32.clamp(joint.lower, joint.upper)
            };
        } else if joint.locked {
            q0[j] = joint.lower;
        }
    }
    for (&j, &v) in model.dof_joints().iter().zip(&opts.start) {
        let joint = &model.joints[j];
        if joint.is_movable() && !joint.locked && v.is_finite() {
            q0[j] = v.clamp(joint.lower, joint.upper);
        }
    }
    for j in 0..model.joints.len() {
        if let Some(c) = Coupling::of(model, j) {
            q0[j] = c.position(q0[c.leader]);
        }
    }
    // A joint is a real multibody joint when it moves and (for followers) its leader moves.
    let is_articulated = |j: usize| -> bool {
        let joint = &model.joints[j];
        joint.is_movable()
            && model
                .resolved_mimic(j)
                .is_none_or(|(l, _, _)| model.joints[l].is_movable())
    };
    // Link → (body-owner link, pose in that body) with rigid joints merged.
    let mut owner = vec![usize::MAX; nl];
    let mut in_body = vec![Pose::IDENTITY; nl];
    let mut world_pose = vec![Pose::IDENTITY; nl];
    for &l in &order {
        match model.links[l].parent_joint {
            None => {
                owner[l] = l;
                world_pose[l] = opts.mount;
            }
            Some(j) => {
                let joint = &model.joints[j];
                let p = joint.parent;
                world_pose[l] = world_pose[p] * joint.child_pose(q0[j]);
                if is_articulated(j) {
                    owner[l] = l;
                } else {
                    owner[l] = owner[p];
                    in_body[l] = in_body[p] * joint.child_pose(q0[j]);
                }
            }
        }
    }
    // Bodies.
    let root = model.root;
    let fixed_type = if opts.kinematic_mount {
        RigidBodyType::KinematicPositionBased
    } else {
        RigidBodyType::Fixed
    };
    let mut body_of: HashMap<usize, RigidBodyHandle> = HashMap::new();
    // The links of each body in link order (one pass: linear in the links, where filtering
    // all links per body is quadratic); summed as before, so the result is bit-identical.
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); nl];
    for (k, &o) in owner.iter().enumerate() {
        if let Some(m) = members.get_mut(o) {
            m.push(k);
        }
    }
    for &l in &order {
        if owner[l] != l {
            continue;
        }
        let mass: MassProperties = members[l]
            .iter()
            .map(|&k| link_mass(&model.links[k]).transform_by(&in_body[k]))
            .sum();
        let builder = if l == root {
            RigidBodyBuilder::new(fixed_type)
        } else {
            RigidBodyBuilder::dynamic()
                .additional_mass_properties(mass)
                .gravity_scale(if opts.gravity_compensated { 0.0 } else { 1.0 })
        };
        let h = world.bodies.insert(
            builder
                .pose(world_pose[l])
                .can_sleep(opts.allow_sleep)
                .user_data(TAG_HAND | l as u128),
        );
        body_of.insert(l, h);
    }
    let link_body: Vec<RigidBodyHandle> = owner.iter().map(|o| body_of[o]).collect();
    // Colliders.
    let mut sensing_links = Vec::new();
    for (l, link) in model.links.iter().enumerate() {
        let mut any = false;
        for s in &link.collisions {
            let Some((shape, extra)) = shape_for(&s.geometry) else {
                continue;
            };
            let c = ColliderBuilder::new(shape)
                .position(in_body[l] * s.origin * extra)
                .density(0.0)
                .friction(opts.friction)
                .collision_groups(hand_groups())
                .user_data(TAG_HAND | l as u128);
            world
                .colliders
                .insert_with_parent(c, link_body[l], &mut world.bodies);
            any = true;
        }
        if any {
            sensing_links.push(l);
        }
    }
    // Group palm chains: chain id = the palm-child link at the top of each body's chain,
    // computed parents first (linear, where walking up from every link is quadratic).
    let mut chain = vec![usize::MAX; nl];
    for &l in &order {
        chain[l] = match model.links[l].parent_joint {
            None => l,
            Some(j) => {
                let p = model.joints[j].parent;
                if owner[p] == root { owner[l] } else { chain[p] }
            }
        };
    }
    let chain_of = |l: usize| -> usize { chain[l] };
    let mut group: HashMap<usize, usize> = HashMap::new(); // chain → representative chain
    fn find(g: &mut HashMap<usize, usize>, x: usize) -> usize {
        let mut r = x;
        while let Some(&p) = g.get(&r) {
            if p == r {
                break;
            }
            r = p;
        }
        g.insert(x, r);
        r
    }
    for j in 0..model.joints.len() {
        if !is_articulated(j) {
            continue;
        }
        let c = chain_of(model.joints[j].child);
        group.entry(c).or_insert(c);
        if let Some((l, _, _)) = model.resolved_mimic(j) {
            let cl = chain_of(model.joints[l].child);
            group.entry(cl).or_insert(cl);
            let (a, b) = (find(&mut group, c), find(&mut group, cl));
            if a != b {
                group.insert(a.max(b), a.min(b));
            }
        }
    }
    // Rapier's multibody memory grows with the square of its joints: bound each group.
    let mut dofs: HashMap<usize, usize> = HashMap::new();
    for &l in &order {
        let Some(j) = model.links[l].parent_joint else {
            continue;
        };
        if !is_articulated(j) {
            continue;
        }
        let g = find(&mut group, chain_of(l));
        let n = dofs.entry(g).or_insert(0);
        *n += 1;
        if *n > MAX_MULTIBODY_DOFS {
            return Err(Error::ChainTooLong {
                path: model.source.clone(),
                link: model.links[l].name.clone(),
                dofs: *n,
                limit: MAX_MULTIBODY_DOFS,
            });
        }
    }
    // One mount body per group.
    let mut mount_of_group: HashMap<usize, RigidBodyHandle> = HashMap::new();
    let mut mounts = Vec::new();
    // Insert joints parent-first.
    let mut joints = Vec::new();
    let mut joint_slot = vec![usize::MAX; model.joints.len()];
    for &l in &order {
        let Some(j) = model.links[l].parent_joint else {
            continue;
        };
        if !is_articulated(j) {
            continue;
        }
        let joint = &model.joints[j];
        let p = joint.parent;
        let parent_body = if owner[p] == root {
            let g = find(&mut group, chain_of(l));
            *mount_of_group.entry(g).or_insert_with(|| {
                let h = world.bodies.insert(
                    RigidBodyBuilder::new(fixed_type)
                        .pose(opts.mount)
                        .can_sleep(false),
                );
                mounts.push(h);
                h
            })
        } else {
            link_body[p]
        };
        let align = Pose::from_rotation(Rotation::from_rotation_arc(Vector::X, joint.axis));
        let (locked, axis, jaxis) = if joint.is_prismatic() {
            (JointAxesMask::LOCKED_PRISMATIC_AXES, 0, JointAxis::LinX)
        } else {
            (JointAxesMask::LOCKED_REVOLUTE_AXES, 3, JointAxis::AngX)
        };
        let mut data = GenericJointBuilder::new(locked)
            .local_frame1(in_body[p] * joint.origin * align)
            .local_frame2(align)
            .contacts_enabled(false)
            .build();
        // A follower that its coupling keeps inside its limits needs none (and a redundant
        // limit next to the exact coupling would only load the solver).
        let limited = Coupling::of(model, j).is_none_or(|c| c.stops_inside_leader_range())
            && joint.lower.is_finite()
            && joint.upper.is_finite();
        if limited {
            data.set_limits(jaxis, [joint.lower, joint.upper]);
        }
        let handle = world
            .multibody_joints
            .insert(parent_body, link_body[l], data, true)
            .ok_or_else(|| Error::Invalid(format!("joint \"{}\" closes a loop", joint.name)))?;
        joint_slot[j] = joints.len();
        joints.push(HandJoint {
            model_joint: j,
            handle,
            axis,
            coupling: None,
            limits: limited.then_some([joint.lower, joint.upper]),
        });
    }
    for hj in &mut joints {
        if let Some(c) = Coupling::of(model, hj.model_joint) {
            hj.coupling = Some((joint_slot[c.leader], c));
        }
    }
    // Couplings, initial coordinates, damping and armature.
    for hj in &joints {
        let Some((li, c)) = hj.coupling else {
            continue;
        };
        let leader = &joints[li];
        let Some(lid) = world.multibody_joints.get(leader.handle).map(|(_, id)| id) else {
            continue;
        };
        let Some((mb, fid)) = world.multibody_joints.get_mut(hj.handle) else {
            continue;
        };
        let (coeff, offset) = crate::mimic_stops::rapier_law(&c, q0[c.leader]);
        mb.add_dof_coupling(MultibodyDofCoupling {
            link1: lid,
            dof1: 0,
            axis1: leader.axis,
            link2: fid,
            dof2: 0,
            axis2: hj.axis,
            coeff,
            offset,
        });
    }
    let mut touched = Vec::new();
    for hj in &joints {
        let j = &model.joints[hj.model_joint];
        let Some((mb, id)) = world.multibody_joints.get_mut(hj.handle) else {
            continue;
        };
        let Some(link) = mb.link(id) else { continue };
        let a = link.assembly_id();
        let mut disp = vec![0.0; mb.ndofs()];
        if let Some(d) = disp.get_mut(a) {
            *d = q0[hj.model_joint];
        }
        mb.apply_displacements(&disp);
        mb.damping_mut()[a] = j.damping;
        mb.armature_mut()[a] = opts.armature;
        mb.set_self_contacts_enabled(false);
        if let Some(li) = world.multibody_joints.rigid_body_link(link_body[j.child])
            && !touched.contains(&li.multibody)
        {
            touched.push(li.multibody);
        }
    }
    for m in &touched {
        if let Some(mb) = world.multibody_joints.get_multibody_mut(*m) {
            mb.forward_kinematics(&world.bodies, true);
            mb.update_rigid_bodies(&mut world.bodies, false);
        }
    }
    let dofs: Vec<usize> = (0..joints.len())
        .filter(|&i| joints[i].coupling.is_none())
        .collect();
    let control: Vec<Impedance> = dofs
        .iter()
        .map(|&i| {
            let j = &model.joints[joints[i].model_joint];
            Impedance::hold(q0[joints[i].model_joint], j.effort)
        })
        .collect();
    Ok(SimHand {
        model: model.clone(),
        palm: link_body[root],
        mounts,
        mount_pose: opts.mount,
        num_multibodies: touched.len(),
        joints,
        dofs,
        applied: vec![None; control.len()],
        control,
        link_body,
        link_in_body: in_body,
        sensing_links,
    })
}

#[cfg(test)]
#[path = "hand_tests.rs"]
mod tests;
