//! URDF loading: parsing and validation ([`load`]), mesh URI resolution ([`resolve`]) and mesh
//! files ([`mesh`], OBJ in [`obj`]).
//!
//! Mass fallback: a link whose `<inertial>` is missing, has zero mass or an all-zero inertia
//! tensor gets its mass properties from its collision shapes (else its visual shapes) at the
//! density of water, 1000 kg/m³, with a floor of 1 g; a link with no shapes at all gets 1 g
//! and the inertia of a 1 cm sphere. Such links are listed in
//! [`crate::model::HandModel::mass_fallbacks`].

pub mod load;
pub mod mesh;
mod mimic;
pub mod obj;
pub mod resolve;
mod xml;

pub use load::{LoadOptions, load_file, load_str};
