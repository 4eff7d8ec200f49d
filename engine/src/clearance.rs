//! Which links of a hand overlap a box, found kinematically (no simulation): the grasp search
//! uses it to keep an object clear of the palm and of phalanges that should not touch it.

use rapier3d::parry::query;
use rapier3d::parry::shape::{Ball, Cuboid, Shape, SharedShape};

use crate::hand::shape_for;
use crate::model::HandModel;
use crate::{Pose, Vec3};

/// A hand's collision shapes, built once ([`HandShapes::new`]) and placed at any link poses.
#[derive(Clone)]
pub struct HandShapes {
    /// (link, shape, pose in the link frame).
    shapes: Vec<(usize, SharedShape, Pose)>,
}

impl std::fmt::Debug for HandShapes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("HandShapes")
            .field("shapes", &self.shapes.len())
            .finish()
    }
}

impl HandShapes {
    /// The collision shapes of every link of `model`, as the simulation builds them (meshes as
    /// convex hulls).
    pub fn new(model: &HandModel) -> Self {
        let shapes = model
            .links
            .iter()
            .enumerate()
            .flat_map(|(l, link)| {
                link.collisions.iter().filter_map(move |s| {
                    shape_for(&s.geometry).map(|(shape, extra)| (l, shape, s.origin * extra))
                })
            })
            .collect();
        Self { shapes }
    }

    /// The links, other than those in `skip`, with a shape that overlaps the box of half
    /// extents `half` at `pose` grown by `margin` on every side; `poses` are the links' poses
    /// (as [`crate::kinematics::forward_kinematics`] gives them), in the box's frame of
    /// reference. Each link is named once, in model order.
    pub fn overlapping(
        &self,
        poses: &[Pose],
        pose: Pose,
        half: Vec3,
        margin: f32,
        skip: &[usize],
    ) -> Vec<usize> {
        let cuboid = Cuboid::new((half + Vec3::splat(margin)).max(Vec3::ZERO));
        self.overlapping_shape(poses, pose, &cuboid, skip)
    }

    /// The links (other than `skip`) whose shapes overlap a ball of `radius` at `centre`
    /// grown by `margin`, with the links at `poses`; in link order.
    pub fn overlapping_ball(
        &self,
        poses: &[Pose],
        centre: Vec3,
        radius: f32,
        margin: f32,
        skip: &[usize],
    ) -> Vec<usize> {
        let ball = Ball::new((radius + margin).max(0.0));
        self.overlapping_shape(poses, Pose::from_translation(centre), &ball, skip)
    }

    fn overlapping_shape(
        &self,
        poses: &[Pose],
        pose: Pose,
        probe: &dyn Shape,
        skip: &[usize],
    ) -> Vec<usize> {
        let mut hit: Vec<usize> = Vec::new();
        for (l, shape, local) in &self.shapes {
            if skip.contains(l) || hit.last() == Some(l) {
                continue;
            }
            let Some(link) = poses.get(*l) else {
                continue;
            };
            let at = *link * *local;
            let overlaps = query::intersection_test(&pose, probe, &at, shape.as_ref())
                .is_ok_and(|i| i.intersecting);
            if overlaps {
                hit.push(*l);
            }
        }
        hit
    }

    /// The distance (m) from `point` to the nearest shape of `links` placed at `poses` (0
    /// inside one); `None` when those links have no shapes.
    pub fn distance_to(&self, poses: &[Pose], point: Vec3, links: &[usize]) -> Option<f32> {
        self.shapes
            .iter()
            .filter(|(l, _, _)| links.contains(l))
            .filter_map(|(l, shape, local)| {
                let at = *poses.get(*l)? * *local;
                Some(shape.distance_to_point(&at, point, true))
            })
            .reduce(f32::min)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::{expand_dofs, forward_kinematics};

    const TWO_LINKS: &str = r#"<robot name="two">
      <link name="palm"><collision><geometry><box size="0.04 0.04 0.01"/></geometry></collision></link>
      <link name="finger"><collision><origin xyz="0 0 0.03"/><geometry><box size="0.01 0.01 0.06"/></geometry></collision></link>
      <joint name="j" type="revolute"><parent link="palm"/><child link="finger"/>
        <origin xyz="0 0 0.005"/><axis xyz="1 0 0"/><limit lower="-1.6" upper="1.6" effort="1" velocity="1"/></joint>
    </robot>"#;

    fn model() -> HandModel {
        crate::urdf::load::load_test_str(TWO_LINKS, "two.urdf")
            .unwrap_or_else(|e| panic!("the test URDF loads: {e}"))
    }

    #[test]
    fn a_box_beside_a_finger_overlaps_it_only_when_the_finger_turns_into_it() {
        let model = model();
        let shapes = HandShapes::new(&model);
        // A 2 cm box 4 cm up and 3 cm to the side (+y) of the upright finger.
        let pose = Pose::from_translation(Vec3::new(0.0, 0.03, 0.04));
        let half = Vec3::splat(0.01);
        let upright = forward_kinematics(&model, &expand_dofs(&model, &[0.0]), Pose::IDENTITY);
        assert!(
            shapes
                .overlapping(&upright, pose, half, 0.0, &[])
                .is_empty()
        );
        // Within a 1.5 cm margin the finger (0.5 cm thick, 3 cm off) is near.
        let finger = model.link_index("finger").unwrap_or(usize::MAX);
        assert_eq!(
            shapes.overlapping(&upright, pose, half, 0.016, &[]),
            vec![finger]
        );
        // Turned about x by −0.9 rad the finger leans towards +y, through the box.
        let turned = forward_kinematics(&model, &expand_dofs(&model, &[-0.9]), Pose::IDENTITY);
        assert_eq!(
            shapes.overlapping(&turned, pose, half, 0.0, &[]),
            vec![finger]
        );
        assert!(
            shapes
                .overlapping(&turned, pose, half, 0.0, &[finger])
                .is_empty()
        );
        // The finger's box is 2.5 cm to the side of the point 3 cm to the side of its axis.
        let d = shapes
            .distance_to(&upright, Vec3::new(0.0, 0.03, 0.04), &[finger])
            .unwrap_or(f32::NAN);
        assert!((d - 0.025).abs() < 1e-5, "{d}");
        assert_eq!(shapes.distance_to(&upright, Vec3::ZERO, &[]), None);
        // A box resting on the palm overlaps it.
        let on_palm = Pose::from_translation(Vec3::new(0.0, 0.0, -0.004));
        let palm = model.link_index("palm").unwrap_or(usize::MAX);
        assert_eq!(
            shapes.overlapping(&upright, on_palm, Vec3::splat(0.005), 0.0, &[finger]),
            vec![palm]
        );
    }
}
