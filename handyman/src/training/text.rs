//! What a trainee reads for each gesture: one table of short descriptions, condensed from
//! `docs/gestures.md` (§2 static gestures, §3 Table I, §4 trigger), and the names of the
//! sensors a–j used in feedback.

use tasklib::gesture::{Dof, FingerMode, Gesture, Manipulation};

/// One row per distinct gesture text: a static-gesture or trigger code, or a bare Table I
/// manipulation code (the same text serves the 2-, 3- and 5-finger modes).
const TEXT: [(&str, &str); 21] = [
    (
        "STANDBY",
        "Fully open hand, thumb spread. Starts TaskMan; from a grasp or the pistol it releases.",
    ),
    (
        "FORM2",
        "Thumb and index out; middle, ring and little retracted into the palm. Hold it still.",
    ),
    (
        "FORM3",
        "Thumb, index and middle out; ring and little retracted. Hold it still.",
    ),
    (
        "GRASP2",
        "From FORM2: the thumb opposes and the index tip touches the thumb tip. Hold it still.",
    ),
    (
        "GRASP3",
        "From FORM3: thumb, index and middle tips meet. Hold it still.",
    ),
    (
        "GRASP5",
        "From the open hand: all five fingertips close on the object. Hold it still.",
    ),
    (
        "GRASPPISTOL",
        "From the open hand: wrap middle, ring and little round the handle, thumb across, \
         index resting on the trigger.",
    ),
    (
        "XRN",
        "X-rotate -: move the thumb across (a, b, c +), thumb–index abduction closes (h -); \
         fingers still.",
    ),
    (
        "XRP",
        "X-rotate +: move the thumb back out (a, b, c -), abduction opens (h +); fingers still.",
    ),
    (
        "XTN",
        "X-translate -: thumb and fingers together from the first instant — thumb bends \
         (b, c +), index and middle straighten at the knuckle (d, f -) and bend at the PIP \
         (e, g +).",
    ),
    (
        "XTP",
        "X-translate +: thumb and fingers together — thumb straightens (b, c -) and rotates \
         across (a +, h -), index and middle flex at the knuckle (d, f +) and straighten at \
         the PIP (e, g -).",
    ),
    (
        "YRN",
        "Y-rotate -: thumb and fingers against each other — thumb a +, b, c -; fingers d, f -, \
         e, g +; keep the thumb–index abduction (h) still.",
    ),
    (
        "YRP",
        "Y-rotate +: thumb a -, b, c +; fingers d, f +, e, g -; keep the thumb–index \
         abduction (h) still.",
    ),
    (
        "YTN",
        "Y-translate -: wrist abduction towards the thumb (radial); fingers still.",
    ),
    (
        "YTP",
        "Y-translate +: wrist abduction away from the thumb (ulnar); fingers still.",
    ),
    (
        "ZRN",
        "Z-rotate -: straighten the middle finger's PIP (g -) alone.",
    ),
    (
        "ZRP",
        "Z-rotate +: bend the middle finger's knuckle (f +) alone.",
    ),
    ("ZTN", "Z-translate -: extend the wrist; fingers still."),
    (
        "ZTP",
        "Z-translate +: flex the wrist palm-ward; fingers still.",
    ),
    (
        "TRIGSQ",
        "Squeeze the trigger: flex the index finger briskly (> 0.5 rad/s on the index PIP); \
         keep the other fingers wrapped.",
    ),
    (
        "TRIGREL",
        "Release the trigger: extend the index finger briskly; keep the other fingers wrapped.",
    ),
];

fn lookup(code: &str) -> &'static str {
    TEXT.iter().find(|(c, _)| *c == code).map_or("", |(_, t)| t)
}

/// The trainee's description of `g` (from `docs/gestures.md`); manipulations name their
/// finger mode, and 5-finger ones remind that ring and little follow the middle finger.
pub fn describe(g: Gesture) -> String {
    match g {
        Gesture::Manipulate { mode, manip } => {
            let base = lookup(manip.code());
            let extra = match mode {
                FingerMode::Five => " Ring and little move with the middle finger.",
                _ => "",
            };
            format!("In {mode}-finger mode. {base}{extra}")
        }
        other => lookup(&other.code()).to_string(),
    }
}

/// A readable name of a manipulation: "X-translate +".
pub fn manipulation_name(m: Manipulation) -> String {
    format!(
        "{} {}",
        dof_name(m.dof),
        if m.dir.sign() > 0.0 { "+" } else { "-" }
    )
}

/// A readable name of a DoF: "X-translate", "Z-rotate".
pub fn dof_name(d: Dof) -> &'static str {
    [
        "X-rotate",
        "X-translate",
        "Y-rotate",
        "Y-translate",
        "Z-rotate",
        "Z-translate",
    ][d.index()]
}

/// Names of the paper sensors a–j, as a trainee would say them.
pub const SENSOR_NAMES: [&str; 10] = [
    "thumb rotation",
    "thumb knuckle",
    "thumb tip joint",
    "index knuckle",
    "index finger's middle joint",
    "middle knuckle",
    "middle finger's middle joint",
    "thumb–index spread",
    "wrist flexion",
    "wrist abduction",
];

/// A readable name of any gesture: "X-translate + (3:XTP)", "3-finger grasp (GRASP3)".
pub fn gesture_name(g: Gesture) -> String {
    let name = match g {
        Gesture::Standby => "standby".to_string(),
        Gesture::Formation(_) => "formation".to_string(),
        Gesture::Grasp(_) => "grasp".to_string(),
        Gesture::Manipulate { manip, .. } => manipulation_name(manip),
        Gesture::Trigger(_) => "trigger".to_string(),
    };
    format!("{name} ({})", g.code())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_gesture_has_a_description() {
        for g in Gesture::ALL {
            let d = describe(g);
            assert!(d.len() > 20, "{g}: {d:?}");
        }
        assert!(describe("5:ZRP".parse().unwrap_or(Gesture::Standby)).contains("Ring"));
    }

    #[test]
    fn names_read_well() {
        let g: Gesture = "3:XTP".parse().unwrap_or(Gesture::Standby);
        assert_eq!(gesture_name(g), "X-translate + (3:XTP)");
    }
}
