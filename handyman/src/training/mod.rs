//! Training mode, pure (no IO): lessons that cover all 43 gestures in teaching order
//! ([`lessons`]), the trainee's gesture texts ([`text`], from `docs/gestures.md`), scoring of
//! each attempt from the recognizer/master outputs with feedback on what went wrong
//! ([`score`]) and, where the slave side measures the object, on the physical outcome
//! ([`outcome`]), and running a lesson attempt by attempt ([`runner`]).
//!
//! The app stores the scores (SQLite) and draws the prompts; a headless test runs whole
//! lessons with synthetic operators.

pub mod lessons;
pub mod metrics;
pub mod outcome;
pub mod runner;
pub mod score;
pub mod text;

pub use lessons::{Lesson, Prompt};
pub use metrics::{AttemptMetrics, LessonMetrics, Mark, Metric, PassMarks};
pub use outcome::{ObjectOutcome, OutcomeVerdict};
pub use runner::{AttemptConfig, LessonRun, overall_score};
pub use score::{AttemptScore, ScoreConfig, mean_score, score_attempt, score_attempt_with};
