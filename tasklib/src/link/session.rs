//! Sessions: each end contributes a fresh nonce in a handshake, and the session's keys are
//! derived from the pairing key and both nonces (HKDF-SHA256, RFC 5869), so datagrams of an
//! earlier session — a recording played to a restarted slave — fail authentication.
//!
//! ```text
//! master                                   slave
//!   hello      nonce_m, tag(pairing key) ──▶  new nonce_s; keys pending
//!   ◀── challenge  nonce_m, nonce_s, tag(pairing key)
//!   keys = HKDF(salt = nonce_m ‖ nonce_s, ikm = pairing key, info = "taskman link v1 …")
//!   command    tag(keys.command) ──────────▶  verifies with the pending keys: session starts
//!   ◀── ack    tag(keys.ack)
//! ```
//!
//! A slave keeps its running session until a command proves the new one, so a replayed hello
//! costs one challenge datagram and changes nothing.

use hkdf::Hkdf;
use sha2::{Digest, Sha256};

use super::key::LinkKey;
use crate::error::{Error, Result};

/// Length of a handshake nonce, bytes.
pub const NONCE_LEN: usize = 16;

/// A handshake nonce.
pub type Nonce = [u8; NONCE_LEN];

/// The HKDF `info` of session keys (names the protocol and its version).
const INFO: &[u8] = b"taskman link v1 session keys: command, ack";

/// Where an end's nonces come from.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Nonces {
    /// The operating system's random number generator (every real link).
    #[default]
    Os,
    /// A deterministic sequence from a seed (tests and simulations that must repeat). Never
    /// use it on a real link: its nonces are predictable.
    Seeded {
        /// The seed.
        seed: u64,
        /// Nonces drawn so far.
        drawn: u64,
    },
}

impl Nonces {
    /// A deterministic sequence from `seed` (see [`Nonces::Seeded`]).
    pub const fn seeded(seed: u64) -> Self {
        Self::Seeded { seed, drawn: 0 }
    }

    /// The next nonce.
    pub fn draw(&mut self) -> Result<Nonce> {
        let mut n = [0u8; NONCE_LEN];
        match self {
            Nonces::Os => {
                getrandom::fill(&mut n).map_err(|e| Error::NoRandomness(e.to_string()))?;
            }
            Nonces::Seeded { seed, drawn } => {
                let mut h = Sha256::new();
                h.update(b"taskman seeded nonce");
                h.update(seed.to_le_bytes());
                h.update(drawn.to_le_bytes());
                n.copy_from_slice(&h.finalize()[..NONCE_LEN]);
                *drawn = drawn.wrapping_add(1);
            }
        }
        Ok(n)
    }
}

/// One session's keys: commands (master → slave) and acks (slave → master) are tagged with
/// different keys.
#[derive(Debug, Clone)]
pub(crate) struct SessionKeys {
    /// Tags commands.
    pub command: LinkKey,
    /// Tags acks.
    pub ack: LinkKey,
}

/// The keys of the session that the nonces `master` and `slave` open under `pairing`.
pub(crate) fn derive(pairing: &LinkKey, master: &Nonce, slave: &Nonce) -> Result<SessionKeys> {
    let mut salt = [0u8; 2 * NONCE_LEN];
    salt[..NONCE_LEN].copy_from_slice(master);
    salt[NONCE_LEN..].copy_from_slice(slave);
    let hk = Hkdf::<Sha256>::new(Some(&salt), pairing.bytes());
    let mut okm = [0u8; 64];
    hk.expand(INFO, &mut okm)
        .map_err(|_| Error::KeyLength { len: okm.len() })?;
    Ok(SessionKeys {
        command: LinkKey::session(&okm[..32], pairing.is_insecure())?,
        ack: LinkKey::session(&okm[32..], pairing.is_insecure())?,
    })
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn sessions_differ_by_either_nonce_and_by_key() {
        let k = LinkKey::from_bytes(&[7; 32]).unwrap();
        let other = LinkKey::from_bytes(&[8; 32]).unwrap();
        let (a, b) = ([1; NONCE_LEN], [2; NONCE_LEN]);
        let base = derive(&k, &a, &b).unwrap();
        let msg = b"seq 1 grasp";
        let tag = base.command.tag(msg);
        assert_eq!(derive(&k, &a, &b).unwrap().command.tag(msg), tag);
        assert_ne!(base.ack.tag(msg), tag, "directions have their own keys");
        for keys in [
            derive(&k, &a, &[3; NONCE_LEN]).unwrap(),
            derive(&k, &[3; NONCE_LEN], &b).unwrap(),
            derive(&k, &b, &a).unwrap(),
            derive(&other, &a, &b).unwrap(),
        ] {
            assert!(!keys.command.verify(msg, &tag));
        }
        let insecure = derive(&LinkKey::insecure(), &a, &b).unwrap();
        assert!(insecure.command.is_insecure() && !base.command.is_insecure());
    }

    #[test]
    fn seeded_nonces_repeat_and_os_nonces_do_not() {
        let mut s = Nonces::seeded(5);
        let mut t = Nonces::seeded(5);
        let first = s.draw().unwrap();
        assert_eq!(first, t.draw().unwrap());
        assert_ne!(first, s.draw().unwrap());
        assert_ne!(first, Nonces::seeded(6).draw().unwrap());
        let mut os = Nonces::Os;
        assert_ne!(os.draw().unwrap(), os.draw().unwrap());
    }
}
