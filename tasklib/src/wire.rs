//! The single-channel wire codec between the master and slave TaskMan (paper Sec. II, Fig. 1).
//!
//! Per cycle the master sends a [`TaskCommand`]: **one task byte** naming the slave-relevant
//! task state (formations never cross the link) and **one displacement value** for the active
//! DoF, a saturating fixed-point `i16`. The 3-byte frame is `[task byte, dx lo, dx hi]`
//! (little-endian). The full table lives in `docs/protocol.md`; in short:
//!
//! ```text
//!  bit  7 6 | 5 4   | 3 2 1 0
//!       ver | group | code
//!  ver   00 = protocol version 0 (this one); 01, 10, 11 are unknown versions (rejected)
//!  group 00 = control: 0x01 STANDBY, 0x02 PISTOL (released), 0x03 PISTOL:SQ; 0x00, 0x04–0x0F reserved
//!        01 = 2-finger, 10 = 3-finger, 11 = 5-finger:
//!             code 0 = GRASP (hold), 1..=12 = manipulation Table-I row + 1 (XRN … ZTP),
//!             13..=15 reserved; 2-finger ZRN/ZRP (0x19, 0x1A) are invalid combinations
//! ```
//!
//! 40 of the 256 byte values are tasks; every other value is rejected with a [`WireError`]
//! naming the byte and why. `0x00` is reserved so that a zero-filled buffer never reads as a
//! task.
//!
//! Displacement: 0.1 mm per step for translations, 0.1° for rotations (and 0.1 units for the
//! DoF-less states, e.g. pistol trigger travel); the range is ±3276.7, saturating — never
//! wrapping. NaN encodes as 0 (see [`encode_dx`]); the master never puts NaN on the wire
//! ([`crate::master::Master::command`] holds the last finite value instead).

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::gesture::{Dof, FingerMode, Manipulation};
use crate::state::{SlaveState, TriggerState};

/// Protocol version carried in bits 7–6 of the task byte.
pub const PROTOCOL_VERSION: u8 = 0;

/// Length of an encoded [`TaskCommand`] frame: the task byte and an `i16` little-endian.
pub const FRAME_LEN: usize = 3;

/// Task byte of [`SlaveState::Standby`].
pub const BYTE_STANDBY: u8 = 0x01;
/// Task byte of `SlaveState::Pistol(TriggerState::Released)`.
pub const BYTE_PISTOL_RELEASED: u8 = 0x02;
/// Task byte of `SlaveState::Pistol(TriggerState::Squeezed)`.
pub const BYTE_PISTOL_SQUEEZED: u8 = 0x03;

/// Displacement resolution: one `i16` step is 0.1 mm (translations) or 0.1° (rotations).
pub const DX_RESOLUTION: f32 = 0.1;
/// Steps per unit (the inverse of [`DX_RESOLUTION`]).
const DX_STEPS_PER_UNIT: f32 = 10.0;
/// Largest magnitude on the wire, in steps; the range is symmetric (`i16::MIN` is never sent).
pub const DX_MAX_RAW: i16 = i16::MAX;
/// Largest displacement magnitude: 3276.7 mm or degrees.
pub const DX_MAX: f32 = DX_MAX_RAW as f32 / DX_STEPS_PER_UNIT;

const GROUP_CONTROL: u8 = 0;
const CODE_GRASP: u8 = 0;
const CODE_MANIP_FIRST: u8 = 1;
const CODE_MANIP_LAST: u8 = 12;

/// Why a byte or frame does not decode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum WireErrorKind {
    /// The version field (bits 7–6) is not [`PROTOCOL_VERSION`].
    UnknownVersion(u8),
    /// A value the table reserves (no task is assigned to it).
    Reserved,
    /// A mode × manipulation pair that does not exist (2-finger Z-rotate).
    InvalidCombination,
    /// A frame of the wrong length (the length received).
    BadLength(usize),
}

/// A task byte or frame that does not decode: the offending byte and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct WireError {
    /// The task byte (the first byte for a frame of the wrong length, 0 if empty).
    pub byte: u8,
    /// What is wrong with it.
    pub kind: WireErrorKind,
}

impl fmt::Display for WireError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = self.byte;
        match self.kind {
            WireErrorKind::UnknownVersion(v) => {
                write!(
                    f,
                    "task byte 0x{b:02X}: unknown protocol version {v} (expected 0)"
                )
            }
            WireErrorKind::Reserved => write!(f, "task byte 0x{b:02X}: reserved value"),
            WireErrorKind::InvalidCombination => write!(
                f,
                "task byte 0x{b:02X}: invalid combination (2-finger Z-rotate does not exist)"
            ),
            WireErrorKind::BadLength(n) => {
                write!(f, "frame of {n} bytes (expected {FRAME_LEN})")
            }
        }
    }
}

impl std::error::Error for WireError {}

impl From<WireError> for Error {
    fn from(e: WireError) -> Self {
        Error::Wire(e.to_string())
    }
}

const fn group_of(mode: FingerMode) -> u8 {
    match mode {
        FingerMode::Two => 1,
        FingerMode::Three => 2,
        FingerMode::Five => 3,
    }
}

const fn byte(group: u8, code: u8) -> u8 {
    (PROTOCOL_VERSION << 6) | (group << 4) | code
}

/// Encodes a slave task state as its task byte.
///
/// Every valid state has exactly one byte. The one invalid state a `SlaveState` can spell,
/// a 2-finger Z-rotate (no state machine ever enters it), encodes to its slot `0x19`/`0x1A`,
/// which [`decode_state`] rejects as an invalid combination.
pub const fn encode_state(state: SlaveState) -> u8 {
    match state {
        SlaveState::Standby => BYTE_STANDBY,
        SlaveState::Pistol(TriggerState::Released) => BYTE_PISTOL_RELEASED,
        SlaveState::Pistol(TriggerState::Squeezed) => BYTE_PISTOL_SQUEEZED,
        SlaveState::Grasp(mode) => byte(group_of(mode), CODE_GRASP),
        SlaveState::Manipulate { mode, manip } => {
            byte(group_of(mode), CODE_MANIP_FIRST + manip.index() as u8)
        }
    }
}

/// Decodes a task byte, with the structured reason on failure (see [`decode_state`]).
pub fn decode_byte(b: u8) -> Result<SlaveState, WireError> {
    let err = |kind| WireError { byte: b, kind };
    let version = b >> 6;
    if version != PROTOCOL_VERSION {
        return Err(err(WireErrorKind::UnknownVersion(version)));
    }
    let group = (b >> 4) & 0b11;
    let code = b & 0x0F;
    let mode = match group {
        GROUP_CONTROL => {
            return match b {
                BYTE_STANDBY => Ok(SlaveState::Standby),
                BYTE_PISTOL_RELEASED => Ok(SlaveState::Pistol(TriggerState::Released)),
                BYTE_PISTOL_SQUEEZED => Ok(SlaveState::Pistol(TriggerState::Squeezed)),
                _ => Err(err(WireErrorKind::Reserved)),
            };
        }
        1 => FingerMode::Two,
        2 => FingerMode::Three,
        _ => FingerMode::Five,
    };
    match code {
        CODE_GRASP => Ok(SlaveState::Grasp(mode)),
        CODE_MANIP_FIRST..=CODE_MANIP_LAST => {
            let manip = Manipulation::ALL[usize::from(code - CODE_MANIP_FIRST)];
            if mode.allows(manip.dof) {
                Ok(SlaveState::Manipulate { mode, manip })
            } else {
                Err(err(WireErrorKind::InvalidCombination))
            }
        }
        _ => Err(err(WireErrorKind::Reserved)),
    }
}

/// Decodes a task byte; every byte is either exactly one task or an [`Error::Wire`] naming
/// the byte and why (reserved, unknown version, invalid combination).
pub fn decode_state(b: u8) -> Result<SlaveState> {
    Ok(decode_byte(b)?)
}

/// The unit of a displacement on the wire for a DoF: `"0.1 mm"`, `"0.1 deg"`, or
/// `"0.1 units"` when no DoF is active (pistol trigger travel; ignored otherwise).
pub const fn dx_unit(dof: Option<Dof>) -> &'static str {
    match dof {
        Some(d) if d.is_rotation() => "0.1 deg",
        Some(_) => "0.1 mm",
        None => "0.1 units",
    }
}

/// Encodes a displacement (mm for translations, degrees for rotations) as fixed point in
/// [`DX_RESOLUTION`] steps, rounded to nearest and saturated to ±[`DX_MAX_RAW`] (±∞
/// saturates). NaN encodes as 0. Every DoF (and `None`) uses the same 0.1 resolution; the
/// `dof` names the unit (see [`dx_unit`]).
pub fn encode_dx(dof: Option<Dof>, value: f32) -> i16 {
    let _ = dof; // Same resolution for every DoF; kept so units can differ in a later version.
    if value.is_nan() {
        return 0;
    }
    let steps = (value * DX_STEPS_PER_UNIT).round();
    let max = f32::from(DX_MAX_RAW);
    // In range after the clamp, so the cast is exact (and `as` saturates anyway).
    steps.clamp(-max, max) as i16
}

/// Decodes a fixed-point displacement to mm or degrees. `i16::MIN`, never sent, reads as
/// the negative limit −[`DX_MAX`] so the decoded range stays symmetric.
pub fn decode_dx(dof: Option<Dof>, raw: i16) -> f32 {
    let _ = dof;
    f32::from(raw.max(-DX_MAX_RAW)) / DX_STEPS_PER_UNIT
}

/// One cycle's command from the master to the slave: the task state and the displacement.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TaskCommand {
    /// The slave-relevant task state the slave should be in.
    pub state: SlaveState,
    /// Absolute commanded displacement of the active DoF since the grasp (Eq. 2), mm or
    /// degrees; only meaningful in [`SlaveState::Manipulate`] (and, optionally, pistol
    /// trigger travel).
    pub dx: f32,
}

impl TaskCommand {
    /// A command with no displacement.
    pub const fn new(state: SlaveState) -> Self {
        Self { state, dx: 0.0 }
    }

    /// The DoF whose displacement `dx` carries, if the state is a manipulation.
    pub const fn dof(&self) -> Option<Dof> {
        match self.state {
            SlaveState::Manipulate { manip, .. } => Some(manip.dof),
            _ => None,
        }
    }

    /// Encodes the 3-byte frame `[task byte, dx lo, dx hi]` (`dx` as in [`encode_dx`]).
    pub fn encode(&self) -> [u8; FRAME_LEN] {
        let [lo, hi] = encode_dx(self.dof(), self.dx).to_le_bytes();
        [encode_state(self.state), lo, hi]
    }

    /// Decodes a 3-byte frame; a wrong length or a bad task byte is an [`Error::Wire`].
    pub fn decode(frame: &[u8]) -> Result<Self> {
        Ok(Self::decode_frame(frame)?)
    }

    /// Decodes a frame, with the structured reason on failure.
    pub fn decode_frame(frame: &[u8]) -> Result<Self, WireError> {
        let &[b, lo, hi] = frame else {
            return Err(WireError {
                byte: frame.first().copied().unwrap_or(0),
                kind: WireErrorKind::BadLength(frame.len()),
            });
        };
        let state = decode_byte(b)?;
        let cmd = TaskCommand { state, dx: 0.0 };
        Ok(TaskCommand {
            state,
            dx: decode_dx(cmd.dof(), i16::from_le_bytes([lo, hi])),
        })
    }

    /// This command as it arrives after a round trip through the wire (dx quantized).
    pub fn quantized(&self) -> Self {
        let dx = decode_dx(self.dof(), encode_dx(self.dof(), self.dx));
        TaskCommand {
            state: self.state,
            dx,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;
    use crate::gesture::Gesture;
    use std::collections::HashSet;

    /// Every valid slave task, derived from the gesture vocabulary.
    fn all_tasks() -> Vec<SlaveState> {
        let mut v = vec![
            SlaveState::Standby,
            SlaveState::Pistol(TriggerState::Released),
            SlaveState::Pistol(TriggerState::Squeezed),
        ];
        v.extend(FingerMode::ALL.map(SlaveState::Grasp));
        v.extend(Gesture::ALL.iter().filter_map(|g| match *g {
            Gesture::Manipulate { mode, manip } => Some(SlaveState::Manipulate { mode, manip }),
            _ => None,
        }));
        v
    }

    #[test]
    fn every_byte_decodes_to_one_task_or_is_rejected() {
        let mut decoded = HashSet::new();
        for b in 0..=u8::MAX {
            match decode_byte(b) {
                Ok(s) => {
                    assert_eq!(encode_state(s), b, "0x{b:02X} → {s} re-encodes differently");
                    assert!(decoded.insert(s), "two bytes decode to {s}");
                    assert_eq!(decode_state(b).unwrap(), s);
                }
                Err(e) => {
                    assert_eq!(e.byte, b);
                    let msg = decode_state(b).unwrap_err().to_string();
                    assert!(msg.contains(&format!("0x{b:02X}")), "{msg}");
                    let expected = if b >> 6 != 0 {
                        WireErrorKind::UnknownVersion(b >> 6)
                    } else if b == 0x19 || b == 0x1A {
                        WireErrorKind::InvalidCombination
                    } else {
                        WireErrorKind::Reserved
                    };
                    assert_eq!(e.kind, expected, "0x{b:02X}");
                }
            }
        }
        let all: HashSet<_> = all_tasks().into_iter().collect();
        assert_eq!(
            all.len(),
            40,
            "standby + 3 grasps + 34 manipulations + 2 pistol"
        );
        assert_eq!(decoded, all, "exactly the 40 tasks are on the wire");
    }

    #[test]
    fn table_spot_checks() {
        let m = |s: &str| s.parse::<Manipulation>().unwrap();
        assert_eq!(decode_byte(0x00).unwrap_err().kind, WireErrorKind::Reserved);
        assert_eq!(encode_state(SlaveState::Standby), 0x01);
        assert_eq!(encode_state(SlaveState::Grasp(FingerMode::Two)), 0x10);
        assert_eq!(encode_state(SlaveState::Grasp(FingerMode::Three)), 0x20);
        assert_eq!(encode_state(SlaveState::Grasp(FingerMode::Five)), 0x30);
        let three_xtp = SlaveState::Manipulate {
            mode: FingerMode::Three,
            manip: m("XTP"),
        };
        assert_eq!(encode_state(three_xtp), 0x24);
        let five_ztp = SlaveState::Manipulate {
            mode: FingerMode::Five,
            manip: m("ZTP"),
        };
        assert_eq!(encode_state(five_ztp), 0x3C);
        let two_zrn = SlaveState::Manipulate {
            mode: FingerMode::Two,
            manip: m("ZRN"),
        };
        assert_eq!(encode_state(two_zrn), 0x19);
        assert_eq!(
            decode_byte(0x19).unwrap_err().kind,
            WireErrorKind::InvalidCombination
        );
        assert_eq!(
            decode_byte(0xFF).unwrap_err().kind,
            WireErrorKind::UnknownVersion(3)
        );
        assert_eq!(decode_byte(0x2D).unwrap_err().kind, WireErrorKind::Reserved);
    }

    #[test]
    fn whole_i16_range_round_trips() {
        for dof in [None, Some(Dof::XT), Some(Dof::ZR)] {
            for raw in i16::MIN..=i16::MAX {
                let v = decode_dx(dof, raw);
                assert!(v.abs() <= DX_MAX, "{raw}");
                let expect = if raw == i16::MIN { -DX_MAX_RAW } else { raw };
                assert_eq!(encode_dx(dof, v), expect, "raw {raw} → {v}");
                assert!((v - f32::from(expect) * 0.1).abs() < 1e-3, "{raw} → {v}");
            }
        }
    }

    #[test]
    fn displacement_saturates_and_rounds() {
        let d = Some(Dof::XT);
        assert_eq!(encode_dx(d, 0.0), 0);
        assert_eq!(encode_dx(d, 12.34), 123);
        assert_eq!(encode_dx(d, -12.36), -124);
        assert_eq!(encode_dx(d, 0.04), 0);
        assert_eq!(encode_dx(d, 3276.7), 32767);
        assert_eq!(encode_dx(d, 3276.76), 32767);
        assert_eq!(encode_dx(d, 1e9), DX_MAX_RAW);
        assert_eq!(encode_dx(d, -1e9), -DX_MAX_RAW);
        assert_eq!(encode_dx(d, f32::INFINITY), DX_MAX_RAW);
        assert_eq!(encode_dx(d, f32::NEG_INFINITY), -DX_MAX_RAW);
        assert_eq!(encode_dx(d, f32::MAX), DX_MAX_RAW);
        assert_eq!(encode_dx(d, f32::NAN), 0);
        assert_eq!(decode_dx(d, i16::MIN), -DX_MAX);
        // Just beyond the limit, at every step: monotone, no wrap-around.
        let mut last = i16::MIN;
        let mut v = -3300.0_f32;
        while v < 3300.0 {
            let raw = encode_dx(d, v);
            assert!(raw >= last, "{v}: {raw} < {last}");
            last = raw;
            v += 0.37;
        }
        assert_eq!(dx_unit(Some(Dof::YR)), "0.1 deg");
        assert_eq!(dx_unit(Some(Dof::YT)), "0.1 mm");
    }

    #[test]
    fn frames_round_trip_and_reject_bad_input() {
        for state in all_tasks() {
            for dx in [0.0, 1.25, -42.0, 5000.0] {
                let cmd = TaskCommand { state, dx };
                let frame = cmd.encode();
                assert_eq!(frame[0], encode_state(state));
                let back = TaskCommand::decode(&frame).unwrap();
                assert_eq!(back, cmd.quantized());
                assert_eq!(back.encode(), frame);
            }
        }
        let cmd = TaskCommand {
            state: SlaveState::Manipulate {
                mode: FingerMode::Three,
                manip: "YRN".parse().unwrap(),
            },
            dx: -12.3,
        };
        assert_eq!(cmd.encode(), [0x25, 0x85, 0xFF]); // -123 = 0xFF85
        let e = TaskCommand::decode(&[0x01, 0]).unwrap_err().to_string();
        assert!(e.contains("2 bytes"), "{e}");
        assert!(TaskCommand::decode(&[]).is_err());
        assert!(TaskCommand::decode(&[0x01, 0, 0, 0]).is_err());
        let e = TaskCommand::decode(&[0x40, 0, 0]).unwrap_err().to_string();
        assert!(e.contains("0x40") && e.contains("version"), "{e}");
    }

    #[test]
    fn commands_serialize_to_json() {
        let cmd = TaskCommand::new(SlaveState::Grasp(FingerMode::Five));
        let json = serde_json::to_string(&cmd).unwrap();
        let back: TaskCommand = serde_json::from_str(&json).unwrap();
        assert_eq!(back, cmd);
    }
}
