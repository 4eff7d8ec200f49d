//! Arguments every subcommand that takes a hand shares, defined once: the hand and its
//! overrides ([`HandArgs`]: `--hand`, `--hand-toml`) and the object in front of it
//! ([`ObjectArgs`]: `--object`, the workcell's one vocabulary), and `--record`
//! ([`RecordArgs`]: the session's MCAP recording).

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

/// `--record FILE.mcap`.
#[derive(Debug, Clone, Default, PartialEq, Eq, clap::Args)]
pub struct RecordArgs {
    /// Record the session to this MCAP file (glove, HandyMan cycles, states, every wire
    /// frame, joints, object, link stats; see docs/recording.md), flushed every 250 ms.
    #[arg(long, value_name = "FILE.mcap")]
    pub record: Option<PathBuf>,
}

impl RecordArgs {
    /// Starts the recording, if one was asked for: times of the session's clock are logged
    /// at `epoch_ns + t` (the Unix time of `t = 0` for a live session, 0 for simulated time).
    pub fn start(
        &self,
        epoch_ns: u64,
        metadata: &[(&str, String)],
    ) -> anyhow::Result<Option<crate::recorder::Recorder>> {
        let Some(path) = &self.record else {
            return Ok(None);
        };
        let r = crate::recorder::Recorder::create(path, epoch_ns, metadata)
            .map_err(|e| anyhow::anyhow!("--record: {e}"))?;
        Ok(Some(r))
    }
}

/// Finishes `recorder` (if any) and says on stderr what it wrote.
pub fn finish_recording(recorder: Option<&crate::recorder::Recorder>) -> anyhow::Result<()> {
    let Some(r) = recorder else {
        return Ok(());
    };
    r.finish().map_err(|e| anyhow::anyhow!("--record: {e}"))?;
    let (messages, bytes) = r.written();
    eprintln!(
        "recorded {messages} messages ({}) to {}",
        tasklib::file::human_bytes(bytes),
        r.path().display()
    );
    Ok(())
}
