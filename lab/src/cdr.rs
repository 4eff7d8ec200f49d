//! ROS 2 messages as CDR (the little-endian encapsulation ROS 2's DDS layers use, XCDR1:
//! header `00 01 00 00`, each primitive aligned to its size from the end of the header,
//! strings as a `u32` length with the NUL, sequences as a `u32` count), written and read by
//! hand so nothing is built against ROS.

use crate::{Error, Result};

/// A ROS 2 `builtin_interfaces/msg/Time`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stamp {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds, below 10⁹.
    pub nanosec: u32,
}

impl Stamp {
    /// The stamp of `t` seconds (unix time, or any clock the receivers agree on).
    pub fn from_secs(t: f64) -> Self {
        let t = if t.is_finite() { t.max(0.0) } else { 0.0 };
        let sec = t.floor();
        Self {
            sec: sec.min(f64::from(i32::MAX)) as i32,
            nanosec: (((t - sec) * 1e9) as u32).min(999_999_999),
        }
    }
}

/// A CDR writer: the encapsulation header, then aligned little-endian values.
#[derive(Debug)]
pub struct Writer {
    buf: Vec<u8>,
}

impl Default for Writer {
    fn default() -> Self {
        Self::new()
    }
}

impl Writer {
    /// A writer holding the little-endian CDR encapsulation header.
    pub fn new() -> Self {
        Self {
            buf: vec![0x00, 0x01, 0x00, 0x00],
        }
    }

    fn align(&mut self, n: usize) {
        // Alignment counts from the end of the 4-byte header.
        while !(self.buf.len() - 4).is_multiple_of(n) {
            self.buf.push(0);
        }
    }

    /// A `uint32`.
    pub fn u32(&mut self, v: u32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// An `int32`.
    pub fn i32(&mut self, v: i32) {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
    }

    /// A `string`: its length with the NUL, its bytes, the NUL.
    pub fn string(&mut self, s: &str) {
        self.u32(u32::try_from(s.len() + 1).unwrap_or(u32::MAX));
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }

    /// A sequence's length.
    pub fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }

    /// A `std_msgs/msg/Header`.
    pub fn header(&mut self, stamp: Stamp, frame_id: &str) {
        self.i32(stamp.sec);
        self.u32(stamp.nanosec);
        self.string(frame_id);
    }

    /// A `float64[]`.
    pub fn f64s(&mut self, v: &[f64]) {
        self.len(v.len());
        v.iter().for_each(|x| self.f64(*x));
    }

    /// The bytes written.
    pub fn finish(self) -> Vec<u8> {
        self.buf
    }
}

/// `sensor_msgs/msg/JointState`: `names[i]` at `position[i]` (rad or m), with `velocity`
/// and `effort` where known (empty otherwise, as ROS allows).
pub fn joint_state(
    stamp: Stamp,
    frame_id: &str,
    names: &[&str],
    position: &[f64],
    velocity: &[f64],
    effort: &[f64],
) -> Vec<u8> {
    let mut w = Writer::new();
    w.header(stamp, frame_id);
    w.len(names.len());
    names.iter().for_each(|n| w.string(n));
    w.f64s(position);
    w.f64s(velocity);
    w.f64s(effort);
    w.finish()
}

/// `geometry_msgs/msg/PoseStamped`: a position (m) and an orientation quaternion
/// `[x, y, z, w]` in `frame_id`.
pub fn pose_stamped(
    stamp: Stamp,
    frame_id: &str,
    position: [f64; 3],
    orientation: [f64; 4],
) -> Vec<u8> {
    let mut w = Writer::new();
    w.header(stamp, frame_id);
    position.iter().for_each(|x| w.f64(*x));
    orientation.iter().for_each(|x| w.f64(*x));
    w.finish()
}

/// A `sensor_msgs/msg/JointState` as read back: what a lab observer mirrors.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointStateMsg {
    /// The stamp.
    pub stamp: Stamp,
    /// The header's frame (the slave's hand).
    pub frame_id: String,
    /// The joints' names.
    pub name: Vec<String>,
    /// Their positions (rad or m), one per name.
    pub position: Vec<f64>,
    /// Their velocities, where known.
    pub velocity: Vec<f64>,
    /// Their efforts, where known.
    pub effort: Vec<f64>,
}

/// A `geometry_msgs/msg/PoseStamped` as read back.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PoseMsg {
    /// The stamp.
    pub stamp: Stamp,
    /// The position (m).
    pub position: [f64; 3],
    /// The orientation quaternion `[x, y, z, w]`.
    pub orientation: [f64; 4],
}

/// Elements a sequence may claim before the message is refused (a hand has tens of joints).
const MAX_SEQUENCE: usize = 4096;

/// A CDR reader of the little-endian encapsulation [`Writer`] writes.
#[derive(Debug)]
pub struct Reader<'a> {
    buf: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    /// A reader of `buf`, after checking its little-endian encapsulation header.
    pub fn new(buf: &'a [u8]) -> Result<Self> {
        if buf.get(..4) != Some(&[0x00, 0x01, 0x00, 0x00][..]) {
            return Err(Error::Cdr {
                what: "the little-endian encapsulation header",
                at: 0,
            });
        }
        Ok(Self { buf, at: 4 })
    }

    fn bytes(&mut self, n: usize, align: usize, what: &'static str) -> Result<&'a [u8]> {
        while !(self.at - 4).is_multiple_of(align) {
            self.at += 1;
        }
        let end = self.at.checked_add(n).filter(|e| *e <= self.buf.len());
        let Some(end) = end else {
            return Err(Error::Cdr { what, at: self.at });
        };
        let b = &self.buf[self.at..end];
        self.at = end;
        Ok(b)
    }

    /// A `uint32`.
    pub fn u32(&mut self, what: &'static str) -> Result<u32> {
        let b = self.bytes(4, 4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// A `float64`.
    pub fn f64(&mut self, what: &'static str) -> Result<f64> {
        let b = self.bytes(8, 8, what)?;
        let mut a = [0; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }

    /// A `string` (its length with the NUL, its bytes, the NUL).
    pub fn string(&mut self, what: &'static str) -> Result<String> {
        let n = self.u32(what)? as usize;
        let at = self.at;
        let b = self.bytes(n, 1, what)?;
        match b.split_last() {
            Some((0, text)) => {
                String::from_utf8(text.to_vec()).map_err(|_| Error::Cdr { what, at })
            }
            _ => Err(Error::Cdr { what, at }),
        }
    }

    /// A sequence's length, bounded.
    pub fn len(&mut self, what: &'static str) -> Result<usize> {
        let at = self.at;
        let n = self.u32(what)? as usize;
        if n > MAX_SEQUENCE {
            return Err(Error::Cdr { what, at });
        }
        Ok(n)
    }

    /// A `std_msgs/msg/Header`.
    pub fn header(&mut self) -> Result<(Stamp, String)> {
        let sec = self.u32("the header's seconds")?;
        let nanosec = self.u32("the header's nanoseconds")?;
        let frame = self.string("the header's frame")?;
        Ok((
            Stamp {
                sec: i32::from_le_bytes(sec.to_le_bytes()),
                nanosec,
            },
            frame,
        ))
    }

    /// A `float64[]`.
    pub fn f64s(&mut self, what: &'static str) -> Result<Vec<f64>> {
        let n = self.len(what)?;
        (0..n).map(|_| self.f64(what)).collect()
    }
}

/// Reads a `sensor_msgs/msg/JointState` that [`joint_state`] (or any ROS 2 node) wrote.
pub fn read_joint_state(bytes: &[u8]) -> Result<JointStateMsg> {
    let mut r = Reader::new(bytes)?;
    let (stamp, frame_id) = r.header()?;
    let n = r.len("the joint names")?;
    let name = (0..n)
        .map(|_| r.string("a joint name"))
        .collect::<Result<Vec<_>>>()?;
    Ok(JointStateMsg {
        stamp,
        frame_id,
        name,
        position: r.f64s("the joint positions")?,
        velocity: r.f64s("the joint velocities")?,
        effort: r.f64s("the joint efforts")?,
    })
}

/// Reads a `geometry_msgs/msg/PoseStamped` that [`pose_stamped`] wrote.
pub fn read_pose_stamped(bytes: &[u8]) -> Result<PoseMsg> {
    let mut r = Reader::new(bytes)?;
    let (stamp, _) = r.header()?;
    let mut v = [0.0; 7];
    for x in &mut v {
        *x = r.f64("the pose")?;
    }
    Ok(PoseMsg {
        stamp,
        position: [v[0], v[1], v[2]],
        orientation: [v[3], v[4], v[5], v[6]],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layout_is_aligned_after_the_header() {
        let b = joint_state(
            Stamp { sec: 1, nanosec: 2 },
            "hand",
            &["j1"],
            &[0.5],
            &[],
            &[],
        );
        // header, sec, nanosec, "hand\0" (len 5), pad to 4, 1 name, "j1\0", pad to 8, ...
        assert_eq!(&b[..4], &[0, 1, 0, 0]);
        assert_eq!(&b[4..8], &1i32.to_le_bytes());
        assert_eq!(&b[8..12], &2u32.to_le_bytes());
        assert_eq!(&b[12..16], &5u32.to_le_bytes());
        assert_eq!(&b[16..21], b"hand\0");
        assert_eq!(&b[24..28], &1u32.to_le_bytes());
        assert_eq!(&b[28..32], &3u32.to_le_bytes());
        assert_eq!(&b[32..35], b"j1\0");
        assert_eq!(&b[36..40], &1u32.to_le_bytes());
        // The double is aligned to 8 from the end of the header: offset 40 → 4 + 40 = 44.
        assert_eq!(&b[44..52], &0.5f64.to_le_bytes());
        assert_eq!(b.len(), 52 + 8);
    }

    /// The `cdr` crate (an independent decoder) reads both messages back field by field.
    #[test]
    #[allow(clippy::unwrap_used)]
    fn an_independent_decoder_reads_them_back() {
        #[derive(serde::Deserialize, Debug, PartialEq)]
        struct Header {
            sec: i32,
            nanosec: u32,
            frame_id: String,
        }
        #[derive(serde::Deserialize, Debug, PartialEq)]
        struct JointState {
            header: Header,
            name: Vec<String>,
            position: Vec<f64>,
            velocity: Vec<f64>,
            effort: Vec<f64>,
        }
        #[derive(serde::Deserialize, Debug, PartialEq)]
        struct PoseStamped {
            header: Header,
            position: [f64; 3],
            orientation: [f64; 4],
        }
        let stamp = Stamp {
            sec: 1_766_000_000,
            nanosec: 123_456_789,
        };
        let b = joint_state(
            stamp,
            "hand",
            &["thumb_j1", "index_j22"],
            &[0.25, -1.5],
            &[0.0, 2.0],
            &[],
        );
        let js: JointState = cdr::deserialize(&b).unwrap();
        assert_eq!(
            js,
            JointState {
                header: Header {
                    sec: 1_766_000_000,
                    nanosec: 123_456_789,
                    frame_id: "hand".into()
                },
                name: vec!["thumb_j1".into(), "index_j22".into()],
                position: vec![0.25, -1.5],
                velocity: vec![0.0, 2.0],
                effort: vec![],
            }
        );
        let b = pose_stamped(stamp, "palm", [0.1, 0.2, 0.3], [0.0, 0.0, 0.6, 0.8]);
        let p: PoseStamped = cdr::deserialize(&b).unwrap();
        assert_eq!(p.header.frame_id, "palm");
        assert_eq!(p.position, [0.1, 0.2, 0.3]);
        assert_eq!(p.orientation, [0.0, 0.0, 0.6, 0.8]);
    }

    #[test]
    #[allow(clippy::unwrap_used)]
    fn what_is_written_reads_back_and_a_cut_message_is_refused() {
        let stamp = Stamp { sec: 7, nanosec: 9 };
        let b = joint_state(stamp, "hand", &["a", "bb"], &[0.5, -1.0], &[], &[2.0, 3.0]);
        let js = read_joint_state(&b).unwrap();
        assert_eq!(js.stamp, stamp);
        assert_eq!(js.frame_id, "hand");
        assert_eq!(js.name, vec!["a".to_string(), "bb".to_string()]);
        assert_eq!(js.position, vec![0.5, -1.0]);
        assert!(js.velocity.is_empty());
        assert_eq!(js.effort, vec![2.0, 3.0]);
        for cut in [0, 3, 10, b.len() - 1] {
            assert!(
                matches!(read_joint_state(&b[..cut]), Err(Error::Cdr { .. })),
                "cut at {cut}"
            );
        }
        let p = pose_stamped(stamp, "palm", [0.1, 0.2, 0.3], [0.0, 0.0, 0.6, 0.8]);
        let p = read_pose_stamped(&p).unwrap();
        assert_eq!(p.position, [0.1, 0.2, 0.3]);
        assert_eq!(p.orientation, [0.0, 0.0, 0.6, 0.8]);
        let e = read_joint_state(&[1, 2, 3, 4, 5]).unwrap_err().to_string();
        assert!(e.contains("encapsulation header"), "{e}");
    }

    #[test]
    fn stamps_split_seconds() {
        let s = Stamp::from_secs(12.25);
        assert_eq!((s.sec, s.nanosec), (12, 250_000_000));
        assert_eq!(Stamp::from_secs(f64::NAN), Stamp::default());
    }
}
