//! The support under the grasp site: a tray the object rests in between grasps.
//!
//! The tray is a socket fitted to the object: a floor under the object's lowest face and four
//! low walls around it, [`CLEARANCE`] away (a round object rests on the walls' top edges
//! instead, which centres it). Its surfaces are fairly slippery (friction 0.5), so an object set down
//! in it slides into place; on a tilted floor it comes to rest against the downhill wall, a
//! backstop too high to topple over. The hand passes through the tray (it collides with
//! objects only).
//!
//! A hand is fixed in the world, so the tray moves instead of the hand: it stays **up** (the
//! object at the grasp site) while the hand is open and closing, drops **down** by
//! [`DROP`] or more once the grasp holds — so manipulating the object never pushes it into
//! the tray —
//! comes up under the object when the hand is told to let go (the workcell keeps the grasp
//! until the object rests on it), and rises back, carrying the object to the grasp site.

use engine::{Pose, Rotation, SupportPart, SupportSpec, Vec3};

use crate::object::ObjectKind;

/// How far the tray drops while the hand holds the object, at least (m): more than a
/// manipulation carries the object down (strokes reach 30 mm, and a 5 cm cube turned about
/// an axis lowers its corner by up to 18 mm; at 40 mm the built-in hand's pinch pushed the box
/// into the waiting tray and let go), and more where its walls rise higher, so that they
/// always end [`DROP_MARGIN`] below the object's lowest point at the grasp site.
pub const DROP: f32 = 0.065;
/// The same for the pistol's cradle (m): the tool is gripped, not carried about in task
/// space.
pub const CRADLE_DROP: f32 = 0.04;
/// How far below the object the tray's highest wall ends while it waits (m).
pub const DROP_MARGIN: f32 = 0.02;
/// How fast it drops (m/s).
pub const DROP_SPEED: f32 = 0.5;
/// How fast it rises (m/s).
pub const RISE_SPEED: f32 = 0.1;
/// How fast it comes up under an object the hand is about to let go of (m/s).
pub const PLACE_SPEED: f32 = 0.2;
/// Clearance between the object and the walls of its socket (m).
pub const CLEARANCE: f32 = 0.002;
/// Friction of the tray's surfaces (the object gets the smaller of its own and this): enough
/// that a finger touching the object first does not slide it away before the others arrive,
/// low enough that an object set down off-centre slides into its socket.
pub const FRICTION: f32 = 0.5;
/// Wall and floor thickness (m).
const THICKNESS: f32 = 0.004;
/// Where a round object's walls touch it: their inner faces this share of its radius from
/// its centre.
const EDGE_SHARE: f32 = 0.7;

/// The tray for one object at one site.
#[derive(Debug, Clone, PartialEq)]
pub struct Tray {
    /// What the engine builds (at the up pose).
    pub spec: SupportSpec,
    /// Where it holds the object at the grasp site.
    pub up: Pose,
    /// Where it waits while the hand holds the object.
    pub down: Pose,
}

/// The socket in the tray's own frame (z up, origin at the object's centre).
struct Socket {
    /// Inner half extents along x and y (m).
    inner: [f32; 2],
    /// Height of the floor's top face (m, negative: below the centre).
    floor: f32,
    /// Height of the walls' top edges (m).
    top: f32,
    /// Where the socket is centred in x and y (m).
    offset: [f32; 2],
    /// The downhill direction in the tray's plane (unit, or zero on a level floor): the wall
    /// facing it is a backstop, [`BACKSTOP`] high, so an object sliding down cannot topple
    /// over it; it gets no lip.
    downhill: Vec3,
    /// The backstop's top (m, tray frame).
    backstop: f32,
}

/// The backstop's height above the floor, as a share of the object's height.
const BACKSTOP: f32 = 0.7;

/// The three object-frame axes, and their negations, as candidate face normals.
const FACES: [Vec3; 6] = [
    Vec3::X,
    Vec3::NEG_X,
    Vec3::Y,
    Vec3::NEG_Y,
    Vec3::Z,
    Vec3::NEG_Z,
];

/// A right-handed frame whose z axis is `z` and whose x axis is as near `x_hint` as allows.
fn frame(z: Vec3, x_hint: Vec3) -> Rotation {
    let z = z.normalize_or(Vec3::Z);
    let mut x = x_hint - z * x_hint.dot(z);
    if x.length() < 1e-3 {
        x = z.any_orthonormal_vector();
    }
    let x = x.normalize();
    let y = z.cross(x);
    Rotation::from_mat3(&engine::Matrix3::from_cols(x, y, z)).normalize()
}

/// The tray for an object of `kind`, `width` across, at `site` (world), with gravity along
/// `down` (a unit vector); `None` for objects that do not rest on a support.
pub fn tray(kind: ObjectKind, site: Pose, width: f32, down: Vec3) -> Option<Tray> {
    if !kind.rests_on_support() {
        return None;
    }
    let down = down.normalize_or(Vec3::NEG_Z);
    // Gravity in the object's frame.
    let g = site.rotation.inverse() * down;
    let r = width / 2.0;
    let round_top = (r * r - (EDGE_SHARE * r).powi(2)).sqrt();
    let (rotation, socket) = match kind {
        ObjectKind::Box => flat(g, width / 2.0, r),
        ObjectKind::Pistol => pistol(g),
        ObjectKind::Cylinder => {
            // The cylinder runs along the object's z axis.
            let along = g.dot(Vec3::Z);
            if along.abs() >= std::f32::consts::FRAC_1_SQRT_2 {
                // Standing on an end face: a square socket around it.
                let n = Vec3::Z * along.signum();
                let rot = frame(-n, Vec3::X);
                (rot, fitted(&rot, g, [r, r], -width / 2.0))
            } else {
                // Lying: the two long walls cradle it, the end walls keep it in place.
                let up = -(g - Vec3::Z * along).normalize_or(Vec3::NEG_Y);
                let rot = frame(up, Vec3::Z.cross(up));
                let socket = Socket {
                    inner: [EDGE_SHARE * r, width / 2.0 + CLEARANCE],
                    floor: -r - CLEARANCE,
                    top: -round_top,
                    offset: [0.0, 0.0],
                    downhill: Vec3::ZERO,
                    backstop: -round_top,
                };
                (rot, socket)
            }
        }
        _ => {
            // A sphere rests on the four walls' top edges.
            let rot = frame(-g, Vec3::X);
            let socket = Socket {
                inner: [EDGE_SHARE * r; 2],
                floor: -r - CLEARANCE,
                top: -round_top,
                offset: [0.0, 0.0],
                downhill: Vec3::ZERO,
                backstop: -round_top,
            };
            (rot, socket)
        }
    };
    let up = Pose::from_parts(site.translation, site.rotation * rotation);
    // The highest wall rises this far above the floor, which the object rests on.
    let wall = socket.backstop.max(socket.top) - socket.floor;
    let least = if kind == ObjectKind::Pistol {
        CRADLE_DROP
    } else {
        DROP
    };
    let drop = least.max(wall + DROP_MARGIN);
    let down_pose = Pose::from_parts(site.translation + down * drop, up.rotation);
    Some(Tray {
        spec: SupportSpec {
            name: "tray".into(),
            pose: up,
            parts: parts(&socket),
            friction: FRICTION,
        },
        up,
        down: down_pose,
    })
}

/// A flat-faced object (half size `half`, clearance as [`CLEARANCE`]): the socket under the
/// face that looks most downwards.
fn flat(g: Vec3, half: f32, _r: f32) -> (Rotation, Socket) {
    let n = FACES
        .into_iter()
        .max_by(|a, b| a.dot(g).total_cmp(&b.dot(g)))
        .unwrap_or(Vec3::NEG_Z);
    // The tray's x axis along another of the object's axes.
    let hint = if n.x.abs() > 0.5 { Vec3::Y } else { Vec3::X };
    let rot = frame(-n, hint);
    let socket = fitted(&rot, g, [half, half], -half);
    (rot, socket)
}

/// The pistol's cradle: a socket under the tool's face that looks most downwards, fitted
/// around all of its parts ([`engine::objects::PISTOL_PARTS`]) with walls a centimetre high;
/// its floor touches the tool's lowest face, so the tool rests where the hand grips it.
fn pistol(g: Vec3) -> (Rotation, Socket) {
    let n = FACES
        .into_iter()
        .max_by(|a, b| a.dot(g).total_cmp(&b.dot(g)))
        .unwrap_or(Vec3::NEG_Z);
    let hint = if n.x.abs() > 0.5 { Vec3::Y } else { Vec3::X };
    let rot = frame(-n, hint);
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for (centre, h) in engine::objects::PISTOL_PARTS {
        for corner in [-1.0f32, 1.0] {
            for side in [-1.0f32, 1.0] {
                for end in [-1.0f32, 1.0] {
                    let p = rot.inverse() * (centre + h * Vec3::new(corner, side, end));
                    lo = lo.min(p);
                    hi = hi.max(p);
                }
            }
        }
    }
    let half = (hi - lo) * 0.5;
    let mid = (hi + lo) * 0.5;
    let mut socket = fitted(&rot, g, [half.x, half.y], lo.z);
    socket.offset = [mid.x, mid.y];
    socket.top = socket.floor + PISTOL_WALL;
    socket.backstop = socket.backstop.min(socket.floor + 2.0 * PISTOL_WALL);
    (rot, socket)
}

/// How high the pistol cradle's walls rise above its floor (m).
const PISTOL_WALL: f32 = 0.01;

/// A socket for a flat face of half extents `half` with its floor at `floor`: walls
/// [`CLEARANCE`] from the face all round, the downhill one (where the floor is tilted) a
/// backstop.
fn fitted(rot: &Rotation, g: Vec3, half: [f32; 2], floor: f32) -> Socket {
    // Gravity in the tray's frame: its in-plane part is the downhill direction.
    let gt = rot.inverse() * g;
    let slope = Vec3::new(gt.x, gt.y, 0.0);
    let height = 0.6 * half[0].min(half[1]);
    let tilted = slope.length() > 0.05;
    Socket {
        inner: [half[0] + CLEARANCE, half[1] + CLEARANCE],
        floor,
        top: floor + height,
        offset: [0.0, 0.0],
        downhill: if tilted {
            slope.normalize()
        } else {
            Vec3::ZERO
        },
        backstop: if tilted {
            floor + BACKSTOP * 2.0 * half[0].min(half[1])
        } else {
            floor + height
        },
    }
}

/// A box of half extents `h` at `centre` with its axes `x`, `y` (`z` = `x × y`).
fn part(centre: Vec3, x: Vec3, y: Vec3, h: Vec3) -> SupportPart {
    let rot = Rotation::from_mat3(&engine::Matrix3::from_cols(x, y, x.cross(y))).normalize();
    SupportPart {
        pose: Pose::from_parts(centre, rot),
        half_extents: h,
    }
}

/// The floor plate and the four walls of `s`.
fn parts(s: &Socket) -> Vec<SupportPart> {
    let t = THICKNESS;
    let [a, b] = s.inner;
    let [ox, oy] = s.offset;
    let o = Vec3::new(ox, oy, 0.0);
    let bottom = s.floor - t;
    let mut out = vec![part(
        o + Vec3::new(0.0, 0.0, s.floor - t / 2.0),
        Vec3::X,
        Vec3::Y,
        Vec3::new(a + t, b + t, t / 2.0),
    )];
    // Each wall: its outward normal, its inner half width, and the half span along it.
    for (out_dir, inner, span, along) in [
        (Vec3::X, a, b + t, Vec3::Y),
        (Vec3::NEG_X, a, b + t, Vec3::NEG_Y),
        (Vec3::Y, b, a, Vec3::NEG_X),
        (Vec3::NEG_Y, b, a, Vec3::X),
    ] {
        let downhill = out_dir.dot(s.downhill) > 0.2;
        let top = if downhill { s.backstop } else { s.top };
        let wall_h = (top - bottom).max(t);
        out.push(part(
            o + out_dir * (inner + t / 2.0) + Vec3::Z * (bottom + wall_h / 2.0),
            out_dir,
            along,
            Vec3::new(t / 2.0, span, wall_h / 2.0),
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The walls' inner faces (their distance from the object's centre along their normal)
    /// and top heights, in the tray frame.
    fn walls(t: &Tray) -> Vec<(f32, f32)> {
        t.spec.parts[1..]
            .iter()
            .map(|w| {
                let normal = w.pose.rotation * Vec3::X;
                let inner = w.pose.translation.dot(normal) - w.half_extents.x;
                (inner, w.pose.translation.z + w.half_extents.z)
            })
            .collect()
    }

    #[test]
    fn a_level_box_sits_on_the_floor_of_a_socket_with_low_walls() {
        let t = tray(ObjectKind::Box, Pose::IDENTITY, 0.05, Vec3::NEG_Z).unwrap();
        let floor = t.spec.parts[0].pose.translation;
        assert!(
            (floor.z + 0.025 + THICKNESS / 2.0).abs() < 1e-6,
            "{floor:?}"
        );
        assert_eq!((floor.x, floor.y), (0.0, 0.0));
        let wall = 0.6 * 0.025;
        assert!((t.down.translation.z + DROP.max(wall + DROP_MARGIN)).abs() < 1e-6);
        assert_eq!(t.spec.parts.len(), 5, "floor and four walls");
        for (inner, top) in walls(&t) {
            assert!((inner - 0.025 - CLEARANCE).abs() < 1e-6, "{inner}");
            assert!((top - (-0.025 + 0.6 * 0.025)).abs() < 1e-6, "{top}");
        }
    }

    #[test]
    fn a_tilted_box_gets_a_backstop_on_its_downhill_side() {
        // Pitched 27° about y, as the built-in hand's box is.
        let site = Pose::from_rotation(Rotation::from_rotation_y(0.47));
        let t = tray(ObjectKind::Box, site, 0.05, Vec3::NEG_Z).unwrap();
        let tops: Vec<f32> = walls(&t).into_iter().map(|w| w.1).collect();
        let high = tops.iter().filter(|&&z| z > 0.0).count();
        assert_eq!(high, 1, "one backstop above the box's middle: {tops:?}");
        // The floor's normal is the box face's: tilted like the box.
        let up = t.up.rotation * Vec3::Z;
        assert!((up.dot(Vec3::Z) - 0.47f32.cos()).abs() < 1e-3, "{up}");
    }

    #[test]
    fn round_objects_rest_on_edges_and_the_pistol_in_its_cradle() {
        let s = tray(ObjectKind::Sphere, Pose::IDENTITY, 0.04, Vec3::NEG_Z).unwrap();
        let wall = &s.spec.parts[1];
        let top = wall.pose.translation.z + wall.half_extents.z;
        let inner = wall.pose.translation.x - wall.half_extents.x;
        // The edge (inner, top) lies on the sphere.
        assert!(((inner * inner + top * top).sqrt() - 0.02).abs() < 1e-5);
        let c = tray(ObjectKind::Cylinder, Pose::IDENTITY, 0.04, Vec3::NEG_Y).unwrap();
        assert_eq!(c.spec.parts.len(), 5);
        // The pistol lies in a cradle under its lowest face, fitted around all its parts.
        let p = tray(ObjectKind::Pistol, Pose::IDENTITY, 0.05, Vec3::NEG_Z).unwrap();
        let floor = &p.spec.parts[0];
        let lowest = engine::objects::PISTOL_PARTS
            .iter()
            .map(|(c, h)| c.z - h.z)
            .fold(f32::MAX, f32::min);
        let top = floor.pose.translation.z + floor.half_extents.z;
        assert!((top - lowest).abs() < 1e-6, "{top} {lowest}");
        assert!(tray(ObjectKind::Spacemouse, Pose::IDENTITY, 0.05, Vec3::NEG_Z).is_none());
    }
}
