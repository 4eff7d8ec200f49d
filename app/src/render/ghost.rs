//! The "ghost": a recording's hand and object drawn translucent over the live scene while the
//! window replays a session recording — the hand posed by the recorded joint states (forward
//! kinematics of the live hand's model, at the live hand's base), the object at its recorded
//! pose. Translucent instances are drawn after the opaque ones, blended
//! ([`super::SceneRenderer`]).

use engine::debug_draw::DebugDraw;
use engine::{HandModel, Pose, Vec3};

use super::scene::{Frame, MeshRef, Prim};

/// The ghost's colour: a pale blue at 35 % opacity (sRGB RGBA).
pub const GHOST_COLOR: [f32; 4] = [0.45, 0.75, 1.0, 0.35];

/// The ghost object's nominal edge (m): the recording's scene shape size (5 cm).
const GHOST_OBJECT_SIZE: f32 = 0.05;

/// What a recording holds at one instant for the ghost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GhostPose<'a> {
    /// The recorded joint names (the hand's commanded joints).
    pub names: &'a [String],
    /// Their recorded positions (rad or m), one per name.
    pub positions: &'a [f32],
    /// The recorded object pose and whether it is a sphere (else a box), if one was recorded.
    pub object: Option<(Pose, bool)>,
}

impl Frame {
    /// [`Self::ghost`] for the live simulation's hand, at its root link's pose.
    pub fn ghost_over(&mut self, sim: &engine::Sim, ghost: &GhostPose<'_>) -> usize {
        let model = sim.model();
        let Some(base) = model
            .links
            .iter()
            .position(|l| l.parent_joint.is_none())
            .and_then(|root| sim.link_poses().get(root).copied())
        else {
            return 0;
        };
        self.ghost(model, base, ghost)
    }

    /// Adds the ghost of `ghost` for the hand `model` whose root is at `base`: every visual of
    /// every link at the pose the recorded joint positions give it (a joint the recording does
    /// not name stays at 0; mimic followers follow their leaders), and the object, all in
    /// [`GHOST_COLOR`]. Returns how many instances it added. The ghost is no part of the
    /// subject the camera frames.
    pub fn ghost(&mut self, model: &HandModel, base: Pose, ghost: &GhostPose<'_>) -> usize {
        let before = self.items.len();
        let dofs: Vec<f32> = model
            .dof_joints()
            .into_iter()
            .map(|j| {
                let name = &model.joints[j].name;
                ghost
                    .names
                    .iter()
                    .position(|n| n == name)
                    .and_then(|i| ghost.positions.get(i))
                    .copied()
                    .filter(|p| p.is_finite())
                    .unwrap_or(0.0)
            })
            .collect();
        let q = engine::kinematics::expand_dofs(model, &dofs);
        let poses = engine::kinematics::forward_kinematics(model, &q, base);
        for (link, pose) in model.links.iter().zip(&poses) {
            for s in &link.visuals {
                self.shape(&link.name, *pose * s.origin, s, GHOST_COLOR);
            }
        }
        if let Some((pose, sphere)) = ghost.object {
            let prim = if sphere { Prim::Sphere } else { Prim::Box };
            self.push(
                MeshRef::Prim(prim),
                pose,
                Vec3::splat(GHOST_OBJECT_SIZE),
                GHOST_COLOR,
            );
        }
        // Mesh parts keep their own colour in `shape`: the ghost is one colour throughout.
        for it in &mut self.items[before..] {
            it.instance.color = GHOST_COLOR;
        }
        self.items.len() - before
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn the_ghost_hand_follows_the_recorded_joints_in_one_translucent_colour() {
        let model =
            engine::builtin::load_hand(engine::builtin::DEFAULT_HAND, &Default::default()).unwrap();
        let names: Vec<String> = model
            .dof_joints()
            .into_iter()
            .map(|j| model.joints[j].name.clone())
            .collect();
        let base = Pose::from_translation(Vec3::new(0.0, 0.0, 0.1));
        let open = vec![0.0; names.len()];
        let mut bent = open.clone();
        bent[1] = 0.8;
        let draw = |positions: &[f32]| {
            let mut f = Frame::default();
            let n = f.ghost(
                &model,
                base,
                &GhostPose {
                    names: &names,
                    positions,
                    object: Some((Pose::from_translation(Vec3::ZERO), false)),
                },
            );
            assert_eq!(n, f.items.len());
            f
        };
        let (a, b) = (draw(&open), draw(&bent));
        let visuals: usize = model.links.iter().map(|l| l.visuals.len()).sum();
        assert!(a.items.len() > visuals, "every visual and the object");
        assert!(a.items.iter().all(|i| i.instance.color == GHOST_COLOR));
        let moved = a
            .items
            .iter()
            .zip(&b.items)
            .filter(|(x, y)| x.instance.translation != y.instance.translation)
            .count();
        assert!(moved > 0, "a recorded joint moves its links");
        assert!(moved < a.items.len(), "the others stay");
    }
}
