//! The lessons: all 43 gestures in teaching order — standby → formations → grasps → each
//! manipulation DoF and direction per finger mode → mixed sequences → the pistol tool.

use crate::training::text;
use tasklib::gesture::{FingerMode, Formation, Gesture, GraspKind, Manipulation, Trigger};

/// One prompt: the gesture to perform and what the trainee reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Prompt {
    /// The gesture the attempt is scored against.
    pub target: Gesture,
    /// The gesture's description (`docs/gestures.md`).
    pub text: String,
}

impl Prompt {
    /// A prompt for `target` with its description.
    pub fn new(target: Gesture) -> Self {
        Self {
            target,
            text: text::describe(target),
        }
    }
}

/// A lesson: a titled list of prompts.
#[derive(Debug, Clone, PartialEq)]
pub struct Lesson {
    /// Stable identifier (stored in the history).
    pub id: &'static str,
    /// Title shown to the trainee.
    pub title: &'static str,
    /// The prompts, in order.
    pub prompts: Vec<Prompt>,
}

fn manipulations(mode: FingerMode) -> Vec<Gesture> {
    Manipulation::ALL
        .into_iter()
        .filter_map(|m| Gesture::manipulate(mode, m))
        .collect()
}

fn lesson(id: &'static str, title: &'static str, gestures: Vec<Gesture>) -> Lesson {
    Lesson {
        id,
        title,
        prompts: gestures.into_iter().map(Prompt::new).collect(),
    }
}

fn manip(mode: FingerMode, code: &str) -> Option<Gesture> {
    code.parse::<Manipulation>()
        .ok()
        .and_then(|m| Gesture::manipulate(mode, m))
}

/// Every lesson, in teaching order. Together they cover all 43 gestures.
pub fn all() -> Vec<Lesson> {
    let mixed: Vec<Gesture> = [
        (FingerMode::Three, "XTP"),
        (FingerMode::Three, "YRN"),
        (FingerMode::Three, "ZRP"),
        (FingerMode::Three, "XTN"),
        (FingerMode::Two, "XRP"),
        (FingerMode::Two, "ZTP"),
        (FingerMode::Five, "YTN"),
        (FingerMode::Five, "ZRN"),
    ]
    .into_iter()
    .filter_map(|(m, c)| manip(m, c))
    .collect();
    vec![
        lesson("standby", "Standby: the open hand", vec![Gesture::Standby]),
        lesson(
            "formations",
            "Formations",
            vec![
                Gesture::Formation(Formation::Two),
                Gesture::Formation(Formation::Three),
            ],
        ),
        lesson(
            "grasps",
            "Grasps",
            vec![
                Gesture::Grasp(GraspKind::Two),
                Gesture::Grasp(GraspKind::Three),
                Gesture::Grasp(GraspKind::Five),
                Gesture::Grasp(GraspKind::Pistol),
            ],
        ),
        lesson(
            "manip3",
            "Manipulations, 3-finger mode",
            manipulations(FingerMode::Three),
        ),
        lesson(
            "manip2",
            "Manipulations, 2-finger mode",
            manipulations(FingerMode::Two),
        ),
        lesson(
            "manip5",
            "Manipulations, 5-finger mode",
            manipulations(FingerMode::Five),
        ),
        lesson("mixed", "Mixed sequences", mixed),
        lesson(
            "pistol",
            "The pistol tool",
            vec![
                Gesture::Trigger(Trigger::Squeeze),
                Gesture::Trigger(Trigger::Release),
            ],
        ),
    ]
}

/// The lesson with identifier `id`.
pub fn by_id(id: &str) -> Option<Lesson> {
    all().into_iter().find(|l| l.id == id)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn lessons_cover_all_43_gestures_in_teaching_order() {
        let ls = all();
        let covered: HashSet<Gesture> = ls
            .iter()
            .flat_map(|l| l.prompts.iter().map(|p| p.target))
            .collect();
        assert_eq!(covered.len(), Gesture::COUNT);
        let ids: Vec<&str> = ls.iter().map(|l| l.id).collect();
        assert_eq!(
            ids,
            [
                "standby",
                "formations",
                "grasps",
                "manip3",
                "manip2",
                "manip5",
                "mixed",
                "pistol"
            ]
        );
        assert_eq!(ls[3].prompts.len(), 12);
        assert_eq!(ls[4].prompts.len(), 10);
        assert!(
            ls.iter()
                .all(|l| l.prompts.iter().all(|p| !p.text.is_empty()))
        );
        assert!(by_id("mixed").is_some_and(|l| l.prompts.len() == 8));
    }
}
