//! `taskman pair` and the pairing key every link command uses: `--key FILE`, the default key
//! file (made on first start), or `--insecure`.
//!
//! Master and slave authenticate every datagram with session keys derived from one shared
//! pairing key (`tasklib::link`). On one machine both find the same default file; across
//! machines, copy the file (it is private: mode 0600).

use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use tasklib::link::LinkKey;

/// Arguments of `taskman pair`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:
  taskman pair                      # a new key at the default place (~/.config/taskman/link.key)
  taskman pair --out lab-hand.key   # a new key in lab-hand.key; then, on both machines:
  taskman slave --listen 0.0.0.0:7700 --key lab-hand.key")]
pub struct Args {
    /// Where to write the new key (default: the default key file, see `taskman pair --help`).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// The link options every command that talks over UDP takes.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct KeyArgs {
    /// Pairing key file shared by master and slave (default: `$XDG_CONFIG_HOME/taskman/link.key`
    /// or `~/.config/taskman/link.key`, made on first start; `taskman pair` makes others).
    #[arg(long, conflicts_with = "insecure")]
    pub key: Option<PathBuf>,
    /// No pairing key: datagrams are checked against corruption (a 64-bit tag) but not
    /// authenticated, so anyone who can reach the port can command the hand.
    #[arg(long)]
    pub insecure: bool,
}

/// Where the default key file lives: `$XDG_CONFIG_HOME/taskman/link.key`, else
/// `$HOME/.config/taskman/link.key`.
pub fn default_key_path() -> anyhow::Result<PathBuf> {
    let base = match std::env::var_os("XDG_CONFIG_HOME").filter(|v| !v.is_empty()) {
        Some(x) => PathBuf::from(x),
        None => match std::env::var_os("HOME").filter(|v| !v.is_empty()) {
            Some(h) => PathBuf::from(h).join(".config"),
            None => {
                bail!("neither XDG_CONFIG_HOME nor HOME is set: pass --key FILE (or --insecure)")
            }
        },
    };
    Ok(base.join("taskman").join("link.key"))
}

/// Loads `path`, printing what makes it weak to stderr.
fn load(path: &Path) -> anyhow::Result<LinkKey> {
    let (key, warnings) = LinkKey::load_checked(path)?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(key)
}

impl KeyArgs {
    /// The pairing key these options name (`None`: `--insecure`). Without `--key`, the default
    /// key file is read, or made (0600) and announced on stderr if there is none yet.
    pub fn resolve(&self) -> anyhow::Result<Option<LinkKey>> {
        if self.insecure {
            eprintln!(
                "warning: --insecure: datagrams are checked against corruption but not \
                 authenticated; anyone who can reach the port can command the hand"
            );
            return Ok(None);
        }
        if let Some(path) = &self.key {
            if !path.exists() {
                bail!(
                    "--key {}: no such file (make one with `taskman pair --out {}`)",
                    path.display(),
                    path.display()
                );
            }
            return load(path).map(Some).context("--key");
        }
        let path = default_key_path()?;
        if path.exists() {
            return load(&path).map(Some);
        }
        let key = LinkKey::generate()?;
        match key.write_new(&path) {
            Ok(()) => {
                eprintln!(
                    "made a new pairing key at {} (mode 0600); the other end of the link needs \
                     the same file: copy it there, or pass --key FILE to both",
                    path.display()
                );
                Ok(Some(key))
            }
            // The other end made it at the same moment: use theirs.
            Err(tasklib::Error::KeyFileExists { .. }) => load(&path).map(Some),
            Err(e) => Err(e).with_context(|| format!("making the default key {}", path.display())),
        }
    }
}

/// Runs `taskman pair`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let path = match &args.out {
        Some(p) => p.clone(),
        None => default_key_path()?,
    };
    LinkKey::generate()?.write_new(&path)?;
    println!(
        "wrote a new pairing key to {} (mode 0600). Give the same file to both ends: \
         taskman slave … --key {p} and taskman master … --key {p}",
        path.display(),
        p = path.display()
    );
    Ok(())
}
