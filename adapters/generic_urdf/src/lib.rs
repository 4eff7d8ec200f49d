//! # generic_urdf — the adapter for any URDF hand
//!
//! Will detect finger chains, tips and the opposing thumb of any URDF hand (or read a small
//! TOML), declare which tasks the hand supports, and execute them.
