//! Small helpers the link processes share: address parsing, waiting for a datagram until a
//! deadline (no busy-spinning), JSON lines on stdout.

use std::io::Write;
use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};
use std::time::Instant;

use anyhow::Context;

/// Resolves `ADDR:PORT` (`--option` names the flag in errors).
pub fn resolve(s: &str, option: &str) -> anyhow::Result<SocketAddr> {
    s.to_socket_addrs()
        .with_context(|| format!("{option} `{s}`: expected ADDR:PORT"))?
        .next()
        .with_context(|| format!("{option} `{s}`: resolves to no address"))
}

/// Waits for one datagram until `deadline`; `None` when it passed first. Errors other than
/// a timeout (an ICMP "port unreachable" surfacing as `ConnectionRefused`, …) are returned.
///
/// Waits with `poll(2)` on a non-blocking socket: its timeout is precise to the
/// microsecond, where a socket read timeout (`SO_RCVTIMEO`) runs on the kernel's tick and
/// wakes up to ~10 ms late — too coarse for a 100 Hz loop.
pub fn recv_until(
    socket: &UdpSocket,
    buf: &mut [u8],
    deadline: Instant,
) -> std::io::Result<Option<(usize, SocketAddr)>> {
    use rustix::event::{PollFd, PollFlags, Timespec, poll};
    socket.set_nonblocking(true)?;
    loop {
        match socket.recv_from(buf) {
            Ok(r) => return Ok(Some(r)),
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        }
        let now = Instant::now();
        if now >= deadline {
            return Ok(None);
        }
        let wait = deadline - now;
        let timeout = Timespec {
            tv_sec: wait.as_secs().try_into().unwrap_or(i64::MAX),
            tv_nsec: wait.subsec_nanos().into(),
        };
        let mut fds = [PollFd::new(socket, PollFlags::IN)];
        match poll(&mut fds, Some(&timeout)) {
            Ok(0) => return Ok(None),
            Ok(_) | Err(rustix::io::Errno::INTR) => {}
            Err(e) => return Err(e.into()),
        }
    }
}

/// Waits until `socket` is readable or `deadline` passed (`poll(2)`, precise timeout);
/// returns whether it is readable.
pub fn wait_readable(socket: &UdpSocket, deadline: Instant) -> std::io::Result<bool> {
    use rustix::event::{PollFd, PollFlags, Timespec, poll};
    loop {
        let now = Instant::now();
        if now >= deadline {
            return Ok(false);
        }
        let wait = deadline - now;
        let timeout = Timespec {
            tv_sec: wait.as_secs().try_into().unwrap_or(i64::MAX),
            tv_nsec: wait.subsec_nanos().into(),
        };
        let mut fds = [PollFd::new(socket, PollFlags::IN)];
        match poll(&mut fds, Some(&timeout)) {
            Ok(0) => return Ok(false),
            Ok(_) => return Ok(true),
            Err(rustix::io::Errno::INTR) => {}
            Err(e) => return Err(e.into()),
        }
    }
}

/// Prints one JSON value as a line and flushes (readers wait for whole lines).
pub fn json_line(value: &impl serde::Serialize) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer(&mut out, value)?;
    out.write_all(b"\n")?;
    Ok(out.flush()?)
}

/// Prints one text line and flushes.
pub fn text_line(text: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")?;
    Ok(out.flush()?)
}

/// Rounds to 3 decimals (for status lines).
pub fn r3(x: f64) -> f64 {
    (x * 1e3).round() / 1e3
}
