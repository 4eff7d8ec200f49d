//! The emulator's pseudo-terminal: opened in raw mode, non-blocking, with a symlink the driver
//! opens pointed at its slave device.

use std::fs::File;
use std::os::fd::{AsFd, OwnedFd};
use std::path::{Path, PathBuf};

use nix::fcntl::{FcntlArg, OFlag, fcntl};
use nix::sys::termios::{SetArg, cfmakeraw, tcgetattr, tcsetattr};

use crate::error::{Error, Result};

/// One open pseudo-terminal: the master side the emulator talks through, and its own handle
/// on the slave (kept open so the line stays up between driver sessions).
pub(super) struct Pty {
    pub(super) master: File,
    _slave: OwnedFd,
}

fn pty_err(what: &'static str) -> impl FnOnce(nix::Error) -> Error {
    move |source| Error::Pty { what, source }
}

/// Opens a raw-mode pty and atomically points `link` at its slave device.
pub(super) fn open_pty(link: &Path) -> Result<(Pty, PathBuf)> {
    let r = nix::pty::openpty(None, None).map_err(pty_err("openpty"))?;
    let mut t = tcgetattr(&r.slave).map_err(pty_err("tcgetattr"))?;
    cfmakeraw(&mut t);
    tcsetattr(&r.slave, SetArg::TCSANOW, &t).map_err(pty_err("tcsetattr"))?;
    fcntl(r.master.as_fd(), FcntlArg::F_SETFL(OFlag::O_NONBLOCK))
        .map_err(pty_err("fcntl O_NONBLOCK"))?;
    let device = nix::unistd::ttyname(&r.slave).map_err(pty_err("ttyname"))?;
    let tmp = link.with_extension("relink");
    let _ = std::fs::remove_file(&tmp);
    std::os::unix::fs::symlink(&device, &tmp)
        .and_then(|()| std::fs::rename(&tmp, link))
        .map_err(|e| {
            Error::io(
                format!("pointing {} at {}", link.display(), device.display()),
                e,
            )
        })?;
    Ok((
        Pty {
            master: File::from(r.master),
            _slave: r.slave,
        },
        device,
    ))
}
