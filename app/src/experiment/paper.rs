//! The paper's numbers (Sec. V, Tables III and IV, Fig. 12), printed beside the measured ones.

use tasklib::Dof;

use super::Space;

/// Table III: `[success, no movement, false movement, drop]` in %, per DoF (XR, XT, YR, YT,
/// ZR, ZT) and space.
pub fn table3(space: Space, dof: Dof) -> [f32; 4] {
    const TASK: [[f32; 4]; 6] = [
        [100.0, 0.0, 0.0, 0.0],
        [95.0, 0.0, 5.0, 0.0],
        [90.0, 0.0, 10.0, 0.0],
        [100.0, 0.0, 0.0, 0.0],
        [85.0, 0.0, 15.0, 0.0],
        [100.0, 0.0, 0.0, 0.0],
    ];
    const JOINT: [[f32; 4]; 6] = [
        [15.0, 10.0, 25.0, 50.0],
        [25.0, 5.0, 70.0, 0.0],
        [40.0, 30.0, 30.0, 0.0],
        [0.0, 100.0, 0.0, 0.0],
        [80.0, 0.0, 20.0, 0.0],
        [35.0, 0.0, 50.0, 15.0],
    ];
    match space {
        Space::Task => TASK[dof.index()],
        Space::Joint => JOINT[dof.index()],
    }
}

/// Table IV: the maximum attained range of motion (deg or mm) per DoF and space.
pub fn table4_range(space: Space, dof: Dof) -> f32 {
    const TASK: [f32; 6] = [20.0, 17.0, 15.0, 26.0, 31.0, 26.0];
    const JOINT: [f32; 6] = [3.0, 14.0, 11.0, 0.0, 36.0, 22.0];
    match space {
        Space::Task => TASK[dof.index()],
        Space::Joint => JOINT[dof.index()],
    }
}

/// Table IV: the operator's subjective difficulty (not measured here).
pub fn table4_difficulty(space: Space, dof: Dof) -> &'static str {
    const JOINT: [&str; 6] = [
        "Difficult",
        "Difficult",
        "Moderate",
        "Impossible",
        "Moderate",
        "Difficult",
    ];
    match space {
        Space::Task => "Easy",
        Space::Joint => JOINT[dof.index()],
    }
}

/// Fig. 12 in words: what the paper saw with its recognizer.
pub const FIG12: &str = "in the worst case (X-translate), the Y-rotate command drifts fully \
    out of range after 10 full-range cycles (100 % of its range)";

/// The paper's Fig. 12 drift for its recognizer, as a share of the range (%).
pub const FIG12_PAPER_DRIFT_PCT: f32 = 100.0;
