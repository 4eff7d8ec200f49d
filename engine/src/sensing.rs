//! Per-link contact sensing: contact flag and total normal force from the solver's impulses.

use tasklib::effector::LinkContact;

use crate::sim::Sim;
use crate::world::{TAG_HAND, TAG_MASK, TAG_OBJECT};

/// A link touches when its deepest contact is within this distance (m)…
pub const CONTACT_DIST: f32 = 1e-4;
/// …or when it carries more than this normal force (N).
pub const MIN_CONTACT_FORCE: f32 = 1e-3;

/// One contact point between a hand link and anything that is not the hand (world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactPoint {
    /// The hand link's name.
    pub link: String,
    /// Where it touches (m, on the link's surface).
    pub point: rapier3d::math::Vec3,
    /// Unit contact normal, pointing from the other body into the link.
    pub normal: rapier3d::math::Vec3,
    /// Normal force at this point over the last step (N).
    pub force: f32,
}

impl Sim {
    /// The active contact pairs between a hand link and anything but the hand: each pair,
    /// the link's index, and whether the link is the pair's second collider.
    pub(crate) fn hand_contact_pairs(
        &self,
    ) -> impl Iterator<Item = (&rapier3d::geometry::ContactPair, usize, bool)> + '_ {
        let tag = |h| {
            self.world
                .colliders
                .get(h)
                .map(|c| c.user_data)
                .unwrap_or(0)
        };
        self.world
            .narrow_phase
            .contact_pairs()
            .filter(|pair| pair.has_any_active_contact())
            .filter_map(move |pair| {
                let (a, b) = (tag(pair.collider1), tag(pair.collider2));
                let (link, second) = match (a & TAG_MASK == TAG_HAND, b & TAG_MASK == TAG_HAND) {
                    (true, false) => (a, false),
                    (false, true) => (b, true),
                    _ => return None,
                };
                Some((pair, (link & 0xffff_ffff) as usize, second))
            })
    }

    /// Every active contact point of a hand link, with its normal and force (for drawing
    /// contacts; [`Sim::link_contacts`] is the per-link readout the adapters use).
    pub fn contact_points(&self) -> Vec<ContactPoint> {
        let model = &self.hand.model;
        let inv_dt = 1.0 / self.last_dt.max(1e-6);
        let mut out = Vec::new();
        for (pair, link, second) in self.hand_contact_pairs() {
            let sign = if second { 1.0 } else { -1.0 };
            let Some(name) = model.links.get(link).map(|l| &l.name) else {
                continue;
            };
            let Some(c1) = self.world.colliders.get(pair.collider1) else {
                continue;
            };
            let pose1 = *c1.position();
            for m in pair.manifolds() {
                let normal = m.data.normal * sign;
                for p in m.points.iter().filter(|p| p.dist <= CONTACT_DIST) {
                    out.push(ContactPoint {
                        link: name.clone(),
                        point: pose1.transform_point(p.local_p1),
                        normal,
                        force: p.data.impulse * inv_dt,
                    });
                }
            }
        }
        out
    }

    /// Contact readouts of every hand link that has collision shapes: whether it touches
    /// anything but the hand, and the total normal force on it (N) over the last step.
    pub fn link_contacts(&self) -> Vec<LinkContact> {
        let model = &self.hand.model;
        let mut force = vec![0.0f32; model.links.len()];
        let mut touching = vec![false; model.links.len()];
        let inv_dt = 1.0 / self.last_dt.max(1e-6);
        for (pair, l, _) in self.hand_contact_pairs() {
            let f_pair = pair.total_impulse_magnitude() * inv_dt;
            // Speculative contacts within the prediction distance do not count as touching.
            let penetrating = pair
                .find_deepest_contact()
                .is_some_and(|(_, c)| c.dist <= CONTACT_DIST);
            if let (Some(t), Some(f)) = (touching.get_mut(l), force.get_mut(l)) {
                *t |= penetrating || f_pair > MIN_CONTACT_FORCE;
                *f += f_pair;
            }
        }
        self.hand
            .sensing_links
            .iter()
            .map(|&l| LinkContact {
                link: model.links[l].name.clone(),
                in_contact: touching[l],
                normal_force: force[l],
            })
            .collect()
    }

    /// Total normal force (N) between hand links and object `object` (0 when not touching).
    pub fn hand_object_force(&self, object: crate::objects::ObjectId) -> f32 {
        let inv_dt = 1.0 / self.last_dt.max(1e-6);
        let want = TAG_OBJECT | object.0 as u128;
        let mut total = 0.0;
        for pair in self.world.narrow_phase.contact_pairs() {
            let tag = |h| {
                self.world
                    .colliders
                    .get(h)
                    .map(|c| c.user_data)
                    .unwrap_or(0)
            };
            let (a, b) = (tag(pair.collider1), tag(pair.collider2));
            let hand_obj =
                (a & TAG_MASK == TAG_HAND && b == want) || (b & TAG_MASK == TAG_HAND && a == want);
            if hand_obj && pair.has_any_active_contact() {
                total += pair.total_impulse_magnitude() * inv_dt;
            }
        }
        total
    }
}
