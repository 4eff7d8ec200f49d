//! A sans-IO emulator of a Dynamixel Protocol 2.0 servo bus, for tests and dry runs.
//!
//! [`ServoBus::handle`] takes the bytes a host wrote and returns the bytes the servos answer:
//! it frames instruction packets (header `FF FF FD 00`, id, length, instruction, byte-stuffed
//! parameters, CRC-16), checks the CRC, and answers PING, READ, WRITE, SYNC_READ and
//! SYNC_WRITE with status packets from a 256-byte control table per servo. Position follows
//! Goal Position at once while torque is on. Every write is logged ([`Write`]) so that a test
//! can check what the host sent. Packets with a bad CRC are dropped and counted, as a servo
//! would.

use std::collections::BTreeMap;

use super::addr;

/// PING.
pub const PING: u8 = 0x01;
/// READ.
pub const READ: u8 = 0x02;
/// WRITE.
pub const WRITE: u8 = 0x03;
/// SYNC_READ.
pub const SYNC_READ: u8 = 0x82;
/// SYNC_WRITE.
pub const SYNC_WRITE: u8 = 0x83;
/// Status packet.
pub const STATUS: u8 = 0x55;
/// The broadcast id.
pub const BROADCAST: u8 = 0xFE;
const HEADER: [u8; 4] = [0xFF, 0xFF, 0xFD, 0x00];
const PRESENT_POSITION: usize = 132;

/// The Protocol 2.0 CRC-16 (poly 0x8005, init 0, not reflected).
pub fn crc16(data: &[u8]) -> u16 {
    let mut crc: u16 = 0;
    for &b in data {
        crc ^= u16::from(b) << 8;
        for _ in 0..8 {
            crc = if crc & 0x8000 != 0 {
                (crc << 1) ^ 0x8005
            } else {
                crc << 1
            };
        }
    }
    crc
}

/// One logged write to a servo's control table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Write {
    /// Servo id.
    pub id: u8,
    /// Start address.
    pub address: u16,
    /// Bytes written.
    pub data: Vec<u8>,
}

impl Write {
    /// The data as a little-endian u32 (for 4-byte writes such as Goal Position).
    pub fn as_i32(&self) -> Option<i32> {
        let b: [u8; 4] = self.data.as_slice().try_into().ok()?;
        Some(i32::from_le_bytes(b))
    }
}

/// The emulated bus.
#[derive(Debug, Clone, Default)]
pub struct ServoBus {
    servos: BTreeMap<u8, [u8; 256]>,
    input: Vec<u8>,
    /// Every write, in order.
    pub writes: Vec<Write>,
    /// Packets dropped for a bad CRC or a malformed body.
    pub bad_packets: u64,
    /// Instruction packets handled.
    pub packets: u64,
}

impl ServoBus {
    /// A bus with servos `ids`, each at position `initial` ticks, torque off.
    pub fn new(ids: &[u8], initial: i32) -> Self {
        let mut servos = BTreeMap::new();
        for &id in ids {
            let mut t = [0u8; 256];
            t[0..2].copy_from_slice(&1060u16.to_le_bytes()); // model: XL330-M288
            t[7] = id;
            t[PRESENT_POSITION..PRESENT_POSITION + 4].copy_from_slice(&initial.to_le_bytes());
            t[addr::GOAL_POSITION as usize..addr::GOAL_POSITION as usize + 4]
                .copy_from_slice(&initial.to_le_bytes());
            t[addr::PRESENT_CURRENT as usize..addr::PRESENT_CURRENT as usize + 2]
                .copy_from_slice(&10i16.to_le_bytes());
            servos.insert(id, t);
        }
        Self {
            servos,
            ..Self::default()
        }
    }

    /// A servo's control table.
    pub fn table(&self, id: u8) -> Option<&[u8; 256]> {
        self.servos.get(&id)
    }

    /// A servo's byte at `address`.
    pub fn byte(&self, id: u8, address: u16) -> Option<u8> {
        self.servos.get(&id).map(|t| t[usize::from(address)])
    }

    /// A servo's present position (ticks).
    pub fn position(&self, id: u8) -> Option<i32> {
        let t = self.servos.get(&id)?;
        let b: [u8; 4] = t[PRESENT_POSITION..PRESENT_POSITION + 4].try_into().ok()?;
        Some(i32::from_le_bytes(b))
    }

    /// Feeds bytes written by the host; returns the servos' answer bytes.
    pub fn handle(&mut self, bytes: &[u8]) -> Vec<u8> {
        self.input.extend_from_slice(bytes);
        let mut out = Vec::new();
        loop {
            let Some(start) = self.input.windows(4).position(|w| w == HEADER) else {
                // Keep a possible partial header.
                let keep = self.input.len().min(3);
                self.input.drain(..self.input.len() - keep);
                break;
            };
            self.input.drain(..start);
            if self.input.len() < 7 {
                break;
            }
            let len = usize::from(u16::from_le_bytes([self.input[5], self.input[6]]));
            let total = 7 + len;
            if len < 3 {
                self.bad_packets += 1;
                self.input.drain(..4);
                continue;
            }
            if self.input.len() < total {
                break;
            }
            let packet: Vec<u8> = self.input.drain(..total).collect();
            let crc = u16::from_le_bytes([packet[total - 2], packet[total - 1]]);
            if crc16(&packet[..total - 2]) != crc {
                self.bad_packets += 1;
                continue;
            }
            self.packets += 1;
            let id = packet[4];
            let instruction = packet[7];
            let params = unstuff(&packet[8..total - 2]);
            self.execute(id, instruction, &params, &mut out);
        }
        out
    }

    fn execute(&mut self, id: u8, instruction: u8, p: &[u8], out: &mut Vec<u8>) {
        let u16_at = |i: usize| p.get(i..i + 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
        match instruction {
            PING => {
                let ids: Vec<u8> = if id == BROADCAST {
                    self.servos.keys().copied().collect()
                } else {
                    vec![id]
                };
                for i in ids {
                    if let Some(t) = self.servos.get(&i) {
                        let body = [t[0], t[1], 52];
                        status(i, &body, out);
                    }
                }
            }
            READ => {
                let (Some(a), Some(n)) = (u16_at(0), u16_at(2)) else {
                    self.bad_packets += 1;
                    return;
                };
                if let Some(body) = self.read(id, a, n) {
                    status(id, &body, out);
                }
            }
            WRITE => {
                let Some(a) = u16_at(0) else {
                    self.bad_packets += 1;
                    return;
                };
                let data = p[2..].to_vec();
                if self.write(id, a, data) && id != BROADCAST {
                    status(id, &[], out);
                }
            }
            SYNC_READ => {
                let (Some(a), Some(n)) = (u16_at(0), u16_at(2)) else {
                    self.bad_packets += 1;
                    return;
                };
                for &i in &p[4..] {
                    if let Some(body) = self.read(i, a, n) {
                        status(i, &body, out);
                    }
                }
            }
            SYNC_WRITE => {
                let (Some(a), Some(n)) = (u16_at(0), u16_at(2)) else {
                    self.bad_packets += 1;
                    return;
                };
                let stride = 1 + usize::from(n);
                let rest = &p[4..];
                if n == 0 || !rest.len().is_multiple_of(stride) {
                    self.bad_packets += 1;
                    return;
                }
                for chunk in rest.chunks(stride) {
                    self.write(chunk[0], a, chunk[1..].to_vec());
                }
            }
            _ => {
                // Instruction error (0x02) from an addressed servo.
                if self.servos.contains_key(&id) {
                    status_err(id, 0x02, &[], out);
                }
            }
        }
    }

    fn read(&self, id: u8, address: u16, n: u16) -> Option<Vec<u8>> {
        let t = self.servos.get(&id)?;
        let (a, n) = (usize::from(address), usize::from(n));
        t.get(a..a + n).map(<[u8]>::to_vec)
    }

    fn write(&mut self, id: u8, address: u16, data: Vec<u8>) -> bool {
        let Some(t) = self.servos.get_mut(&id) else {
            return false;
        };
        let a = usize::from(address);
        let Some(dst) = t.get_mut(a..a + data.len()) else {
            return false;
        };
        dst.copy_from_slice(&data);
        if t[addr::TORQUE_ENABLE as usize] == 1 {
            let g = addr::GOAL_POSITION as usize;
            let goal: [u8; 4] = [t[g], t[g + 1], t[g + 2], t[g + 3]];
            t[PRESENT_POSITION..PRESENT_POSITION + 4].copy_from_slice(&goal);
        }
        self.writes.push(Write { id, address, data });
        true
    }
}

/// Removes Protocol 2.0 byte stuffing (`FF FF FD FD` → `FF FF FD`).
pub fn unstuff(body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(body.len());
    let mut i = 0;
    while i < body.len() {
        out.push(body[i]);
        if out.ends_with(&[0xFF, 0xFF, 0xFD]) && body.get(i + 1) == Some(&0xFD) {
            i += 1;
        }
        i += 1;
    }
    out
}

/// Adds Protocol 2.0 byte stuffing (`FF FF FD` → `FF FF FD FD`).
pub fn stuff(body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(body.len() + 4);
    for &b in body {
        out.push(b);
        if out.ends_with(&[0xFF, 0xFF, 0xFD]) {
            out.push(0xFD);
        }
    }
    out
}

fn status(id: u8, params: &[u8], out: &mut Vec<u8>) {
    status_err(id, 0, params, out);
}

fn status_err(id: u8, error: u8, params: &[u8], out: &mut Vec<u8>) {
    let mut body = vec![error];
    body.extend_from_slice(params);
    let body = stuff(&body);
    let start = out.len();
    out.extend_from_slice(&HEADER);
    out.push(id);
    out.extend_from_slice(&((body.len() + 3) as u16).to_le_bytes());
    out.push(STATUS);
    out.extend_from_slice(&body);
    let crc = crc16(&out[start..]);
    out.extend_from_slice(&crc.to_le_bytes());
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    fn packet(id: u8, instruction: u8, params: &[u8]) -> Vec<u8> {
        let body = stuff(params);
        let mut p = HEADER.to_vec();
        p.push(id);
        p.extend_from_slice(&((body.len() + 3) as u16).to_le_bytes());
        p.push(instruction);
        p.extend_from_slice(&body);
        let crc = crc16(&p);
        p.extend_from_slice(&crc.to_le_bytes());
        p
    }

    #[test]
    fn manual_example_crc_and_stuffing() {
        // The e-manual's PING example for id 1: FF FF FD 00 01 03 00 01 19 4E.
        assert_eq!(
            packet(1, PING, &[]),
            [0xFF, 0xFF, 0xFD, 0, 1, 3, 0, 1, 0x19, 0x4E]
        );
        let raw = [1, 0xFF, 0xFF, 0xFD, 2];
        assert_eq!(stuff(&raw), [1, 0xFF, 0xFF, 0xFD, 0xFD, 2]);
        assert_eq!(unstuff(&stuff(&raw)), raw);
    }

    #[test]
    fn answers_ping_read_write_and_drops_bad_crc() {
        let mut bus = ServoBus::new(&[1, 2], 2048);
        let out = bus.handle(&packet(2, PING, &[]));
        assert_eq!(out[4], 2);
        assert_eq!(out[7], STATUS);
        let mut bad = packet(1, WRITE, &[64, 0, 1]);
        bad[9] ^= 1;
        assert!(bus.handle(&bad).is_empty());
        assert_eq!(bus.bad_packets, 1);
        // A write split over two reads still parses.
        let w = packet(1, WRITE, &[64, 0, 1]);
        assert!(bus.handle(&w[..5]).is_empty());
        assert!(!bus.handle(&w[5..]).is_empty());
        assert_eq!(bus.byte(1, 64), Some(1));
        let out = bus.handle(&packet(1, READ, &[132, 0, 4, 0]));
        assert_eq!(&out[9..13], &2048i32.to_le_bytes());
    }
}
