//! # dlr_hit_hand — the DLR/HIT Hand II adapter
//!
//! Will own the hand's preshapes and task tables: 2-, 3- and 5-finger grasp and manipulation
//! and the pistol grip, executed through [`tasklib::effector::EndEffector`].
