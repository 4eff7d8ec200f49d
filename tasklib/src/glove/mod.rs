//! Glove input: samples, calibration, file formats and the [`source::GloveSource`] trait.

pub mod calibration;
pub mod csv;
pub mod sample;
pub mod source;
pub mod virtualhand;
