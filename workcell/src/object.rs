//! The objects a workcell can hold, one vocabulary for every command, and how each one is
//! built at a grasp site.

use std::fmt;

use engine::{Matrix3, ObjectShape, ObjectSpec, PistolSpec, Pose, PuckSpec, Rotation, Vec3};

/// Mass of the plain objects (kg).
pub const OBJECT_MASS: f32 = 0.1;

/// The object in front of the hand (`--object`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ObjectKind {
    /// The shape the hand's grasp site is made for: a box, or a sphere where the fingertips
    /// press at it from around (a claw's three equal fingers cannot hold a cube square).
    Auto,
    /// No object: the hand closes on air.
    None,
    /// A cube as wide as the grasp site (5 cm for the built-in hand).
    Box,
    /// A cylinder across the grasp, as long as it is wide.
    Cylinder,
    /// A sphere as wide as the grasp site.
    Sphere,
    /// The pistol-grip tool with its spring-loaded trigger.
    Pistol,
    /// A SpaceMouse-like puck held to the world by springs.
    Spacemouse,
}

impl ObjectKind {
    /// Every kind, in the order `--help` lists them.
    pub const ALL: [ObjectKind; 7] = [
        ObjectKind::Auto,
        ObjectKind::None,
        ObjectKind::Box,
        ObjectKind::Cylinder,
        ObjectKind::Sphere,
        ObjectKind::Pistol,
        ObjectKind::Spacemouse,
    ];

    /// The name on the command line.
    pub const fn name(self) -> &'static str {
        match self {
            ObjectKind::Auto => "auto",
            ObjectKind::None => "none",
            ObjectKind::Box => "box",
            ObjectKind::Cylinder => "cylinder",
            ObjectKind::Sphere => "sphere",
            ObjectKind::Pistol => "pistol",
            ObjectKind::Spacemouse => "spacemouse",
        }
    }

    /// The kind to place at a grasp site that is `round` or not: [`ObjectKind::Auto`]
    /// resolved (a sphere for a round site, else a box); any other kind as it is.
    pub const fn for_site(self, round: bool) -> ObjectKind {
        match self {
            ObjectKind::Auto if round => ObjectKind::Sphere,
            ObjectKind::Auto => ObjectKind::Box,
            kind => kind,
        }
    }

    /// Whether it is a plain object (box, cylinder, sphere, or the shape the site asks for).
    pub const fn is_plain(self) -> bool {
        matches!(
            self,
            ObjectKind::Auto | ObjectKind::Box | ObjectKind::Cylinder | ObjectKind::Sphere
        )
    }

    /// Whether it rests on a support under the grasp site: a tray, or the pistol's cradle
    /// (the puck hangs on its springs).
    pub const fn rests_on_support(self) -> bool {
        self.is_plain() || matches!(self, ObjectKind::Pistol)
    }

    /// How far `to` is turned from `from` (rad), counting orientations in which the object
    /// looks the same as none: a cube's 24, a cylinder's spin about and flip of its axis, any
    /// sphere's.
    pub fn turned(self, from: Rotation, to: Rotation) -> f32 {
        from.angle_between(self.looks_like(to, from))
    }

    /// Of the orientations in which the object looks as it does turned `actual`, the one
    /// nearest `reference` (see [`Self::turned`]): `actual` itself for an object without
    /// symmetries.
    pub fn looks_like(self, actual: Rotation, reference: Rotation) -> Rotation {
        match self {
            ObjectKind::Sphere => reference,
            ObjectKind::Cylinder => {
                let r = reference * Vec3::Z;
                let a = actual * Vec3::Z;
                let a = if a.dot(r) < 0.0 { -a } else { a };
                Rotation::from_rotation_arc(r, a) * reference
            }
            ObjectKind::Box => cube_rotations()
                .map(|s| actual * s)
                .min_by(|x, y| {
                    reference
                        .angle_between(*x)
                        .total_cmp(&reference.angle_between(*y))
                })
                .unwrap_or(actual),
            _ => actual,
        }
    }

    /// Its shape when it is a plain object `width` across.
    pub fn shape(self, width: f32) -> Option<ObjectShape> {
        let r = width / 2.0;
        match self {
            ObjectKind::Box => Some(ObjectShape::Box {
                size: engine::Vec3::splat(width),
            }),
            ObjectKind::Cylinder => Some(ObjectShape::Cylinder {
                radius: r,
                length: width,
            }),
            ObjectKind::Sphere => Some(ObjectShape::Sphere { radius: r }),
            _ => None,
        }
    }
}

impl fmt::Display for ObjectKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for ObjectKind {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        ObjectKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                format!(
                    "unknown object `{s}`: expected {}",
                    ObjectKind::ALL.map(ObjectKind::name).join(", ")
                )
            })
    }
}

/// The 24 rotations that map a cube onto itself.
fn cube_rotations() -> impl Iterator<Item = Rotation> {
    const AXES: [Vec3; 6] = [
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ];
    AXES.into_iter().flat_map(|x| {
        AXES.into_iter()
            .filter(move |y| x.dot(*y).abs() < 0.5)
            .map(move |y| Rotation::from_mat3(&Matrix3::from_cols(x, y, x.cross(y))))
    })
}

/// The plain object of `kind`, `width` across, at `pose` (0.1 kg, friction 1).
pub fn plain_spec(kind: ObjectKind, pose: Pose, width: f32) -> Option<ObjectSpec> {
    Some(ObjectSpec {
        name: kind.name().into(),
        shape: kind.shape(width)?,
        mass: OBJECT_MASS,
        friction: 1.0,
        pose,
    })
}

/// The puck at `pose`, `width` across and as high.
pub fn puck_spec(pose: Pose, width: f32) -> PuckSpec {
    PuckSpec {
        name: ObjectKind::Spacemouse.name().into(),
        pose,
        radius: width / 2.0,
        height: width,
        ..PuckSpec::default()
    }
}

/// The pistol-grip tool at `pose`: 0.3 kg, with a power tool's trigger switch (3 N preload,
/// 400 N/m over 8 mm: 6.2 N at full travel, [`PistolSpec::default`]); it weighs like any
/// object and rests in its cradle between grips.
pub fn pistol_spec(pose: Pose) -> PistolSpec {
    PistolSpec {
        name: ObjectKind::Pistol.name().into(),
        pose,
        ..PistolSpec::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cube_turned_a_quarter_is_where_it_was() {
        let q = Rotation::from_rotation_z(std::f32::consts::FRAC_PI_2);
        assert!(ObjectKind::Box.turned(Rotation::IDENTITY, q) < 1e-3);
        assert_eq!(ObjectKind::Auto.for_site(true), ObjectKind::Sphere);
        assert_eq!(ObjectKind::Auto.for_site(false), ObjectKind::Box);
        assert_eq!(
            ObjectKind::Cylinder.for_site(true),
            ObjectKind::Cylinder,
            "as asked"
        );
        let tilt = Rotation::from_rotation_x(0.3);
        assert!((ObjectKind::Box.turned(Rotation::IDENTITY, tilt) - 0.3).abs() < 1e-3);
        assert!(
            (ObjectKind::Pistol.turned(Rotation::IDENTITY, q) - std::f32::consts::FRAC_PI_2).abs()
                < 1e-3
        );
        assert_eq!(cube_rotations().count(), 24);
        let flip = Rotation::from_rotation_x(std::f32::consts::PI);
        assert!(ObjectKind::Cylinder.turned(Rotation::IDENTITY, flip) < 1e-3);
        assert_eq!("box".parse::<ObjectKind>(), Ok(ObjectKind::Box));
        // A cube turned 160° about a skew axis looks like one turned much less.
        let skew = Rotation::from_axis_angle(Vec3::new(1.0, 0.3, 0.2).normalize(), 2.8);
        let look = ObjectKind::Box.looks_like(skew, Rotation::IDENTITY);
        assert!(look.angle_between(Rotation::IDENTITY) < 1.1);
        assert!(ObjectKind::Box.turned(Rotation::IDENTITY, skew) < 1.1);
        // It is the same cube: the look differs from the turn by one of the cube's rotations.
        let s = look.inverse() * skew;
        for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
            let v = (s * axis).abs();
            assert!(v.max_element() > 1.0 - 1e-4, "{v}");
        }
        // A cube tilted 0.2 rad after a quarter turn about its own z looks tilted 0.2 rad.
        let tilt = Rotation::from_rotation_x(0.2);
        let quarter = tilt * Rotation::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let look = ObjectKind::Box.looks_like(quarter, Rotation::IDENTITY);
        assert!(look.angle_between(tilt) < 1e-3);
        // A cylinder keeps its axis, flipped towards the reference's.
        let over = Rotation::from_rotation_x(std::f32::consts::PI - 0.3);
        let look = ObjectKind::Cylinder.looks_like(over, Rotation::IDENTITY);
        assert!(((look * Vec3::Z).angle_between(Vec3::Z) - 0.3).abs() < 1e-3);
        assert!((look * Vec3::Z).cross(over * Vec3::Z).length() < 1e-3);
        assert!(
            ObjectKind::Pistol
                .looks_like(skew, Rotation::IDENTITY)
                .angle_between(skew)
                < 1e-6
        );
        assert!(
            "cube"
                .parse::<ObjectKind>()
                .unwrap_err()
                .contains("expected auto, none, box")
        );
    }
}
