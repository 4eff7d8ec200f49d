//! The paper's Table I (sensor trend per manipulation type) and Table II (sensor per DoF for
//! the displacement), as data — the one place they are written down.

use crate::glove::sample::PaperSensor;
use tasklib::gesture::{Dof, Manipulation};

/// Trend of one sensor in a manipulation gesture: −1, 0 or +1.
pub type Trend = i8;

/// Table I: rows XRN … ZTP (in [`Manipulation::ALL`] order), columns sensors a–j.
pub const TABLE_I: [[Trend; 10]; 12] = [
    //  a   b   c   d   e   f   g   h   i   j
    [1, 1, 1, 0, 0, 0, 0, -1, 0, 0],     // XRN
    [-1, -1, -1, 0, 0, 0, 0, 1, 0, 0],   // XRP
    [-1, 1, 1, -1, 1, -1, 1, 1, 0, 0],   // XTN
    [1, -1, -1, 1, -1, 1, -1, -1, 0, 0], // XTP
    [1, -1, -1, -1, 1, -1, 1, 0, 0, 0],  // YRN
    [-1, 1, 1, 1, -1, 1, -1, 0, 0, 0],   // YRP
    [0, 0, 0, 0, 0, 0, 0, 0, 0, 1],      // YTN
    [0, 0, 0, 0, 0, 0, 0, 0, 0, -1],     // YTP
    [0, 0, 0, 0, 0, 0, -1, 0, 0, 0],     // ZRN
    [0, 0, 0, 0, 0, 1, 0, 0, 0, 0],      // ZRP
    [0, 0, 0, 0, 0, 0, 0, 0, -1, 0],     // ZTN
    [0, 0, 0, 0, 0, 0, 0, 0, 1, 0],      // ZTP
];

/// Table I row of a manipulation.
pub const fn pattern(m: Manipulation) -> &'static [Trend; 10] {
    &TABLE_I[m.index()]
}

/// Table II: the CyberGlove sensor whose change gives the displacement of each DoF.
pub const fn table_ii_sensor(dof: Dof) -> PaperSensor {
    match dof.index() {
        0 => PaperSensor::B, // X-rotate: thumb MCP
        1 => PaperSensor::C, // X-translate: thumb IP
        2 => PaperSensor::C, // Y-rotate: thumb IP
        3 => PaperSensor::J, // Y-translate: wrist abduction
        4 => PaperSensor::G, // Z-rotate: middle PIP
        _ => PaperSensor::I, // Z-translate: wrist flexion
    }
}

/// Sign that turns the Table II sensor's change into a displacement that is positive for the
/// positive-direction gesture (e.g. the thumb IP *decreases* in XTP, so X-translate uses −1).
/// Z-rotate's sensor (middle PIP) only moves in ZRN, where it decreases: +1.
pub const fn table_ii_sign(dof: Dof) -> f32 {
    let s = table_ii_sensor(dof).index();
    let pos = TABLE_I[dof.index() * 2 + 1][s];
    let neg = TABLE_I[dof.index() * 2][s];
    if pos > 0 || neg < 0 { 1.0 } else { -1.0 }
}

/// The DoF's motion direction in sensor space: `(pattern(P) − pattern(N)) / 2`. For all DoF but
/// Z-rotate this equals the positive pattern; for Z-rotate (ZRP = f+, ZRN = g−) it is
/// `f: ½, g: ½`, so both strokes project onto one axis.
pub fn dof_axis(dof: Dof) -> [f32; 10] {
    let p = &TABLE_I[dof.index() * 2 + 1];
    let n = &TABLE_I[dof.index() * 2];
    std::array::from_fn(|i| (f32::from(p[i]) - f32::from(n[i])) / 2.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposite_directions_mirror_except_z_rotate() {
        for dof in Dof::ALL {
            let n = &TABLE_I[dof.index() * 2];
            let p = &TABLE_I[dof.index() * 2 + 1];
            let mirrored = n.iter().zip(p).all(|(a, b)| *a == -*b);
            assert_eq!(mirrored, dof != Dof::ZR, "{dof}");
        }
    }

    #[test]
    fn table_two_signs() {
        assert_eq!(table_ii_sign(Dof::XR), -1.0);
        assert_eq!(table_ii_sign(Dof::XT), -1.0);
        assert_eq!(table_ii_sign(Dof::YR), 1.0);
        assert_eq!(table_ii_sign(Dof::YT), -1.0);
        assert_eq!(table_ii_sign(Dof::ZR), 1.0);
        assert_eq!(table_ii_sign(Dof::ZT), 1.0);
        assert_eq!(dof_axis(Dof::ZR)[5], 0.5);
        assert_eq!(dof_axis(Dof::ZR)[6], 0.5);
    }

    #[test]
    fn rows_are_distinct() {
        for (i, a) in TABLE_I.iter().enumerate() {
            for b in &TABLE_I[i + 1..] {
                assert_ne!(a, b);
            }
        }
    }
}
