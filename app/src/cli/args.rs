//! Arguments every subcommand that takes a hand shares, defined once: the hand and its
//! overrides ([`HandArgs`]: `--hand`, `--hand-toml`) and the object in front of it
//! ([`ObjectArgs`]: `--object`, the workcell's one vocabulary).

use std::path::PathBuf;

use workcell::{ObjectKind, WorkcellConfig};

/// `--hand` and `--hand-toml`.
#[derive(Debug, Clone, PartialEq, Eq, clap::Args)]
pub struct HandArgs {
    /// The hand: `builtin:dlr_hit_hand` (its own adapter) or a URDF file (the generic
    /// adapter).
    #[arg(long, value_name = "HAND", default_value = engine::builtin::DEFAULT_HAND)]
    pub hand: String,
    /// TOML overriding the generic adapter's analysis of a URDF hand (finger chains, tips,
    /// thumb, palm frame; see docs/new-hand.md).
    #[arg(long, value_name = "FILE")]
    pub hand_toml: Option<PathBuf>,
}

impl Default for HandArgs {
    fn default() -> Self {
        Self {
            hand: engine::builtin::DEFAULT_HAND.into(),
            hand_toml: None,
        }
    }
}

impl HandArgs {
    /// A workcell configuration for this hand (everything else at its defaults).
    pub fn workcell(&self) -> WorkcellConfig {
        WorkcellConfig {
            hand: self.hand.clone(),
            hand_toml: self.hand_toml.clone(),
            ..WorkcellConfig::default()
        }
    }

    /// Whether this is the built-in hand (the default camera suits it).
    pub fn is_builtin(&self) -> bool {
        self.hand == engine::builtin::DEFAULT_HAND
    }

    /// The option as the user wrote it, for error context (`--hand FILE`).
    pub fn context(&self) -> String {
        match &self.hand_toml {
            Some(t) => format!("--hand {} --hand-toml {}", self.hand, t.display()),
            None => format!("--hand {}", self.hand),
        }
    }
}

/// `--object`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::Args)]
pub struct ObjectArgs {
    /// The object in front of the hand, on its tray at the hand's grasp site (`auto`: a box,
    /// or a sphere where the hand's grasp site is round).
    #[arg(long, value_enum, default_value_t = ObjectKind::Auto)]
    pub object: ObjectKind,
}

impl Default for ObjectArgs {
    fn default() -> Self {
        Self {
            object: ObjectKind::Auto,
        }
    }
}
