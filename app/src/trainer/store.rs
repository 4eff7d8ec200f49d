//! The training history in SQLite (not to be confused with `history`, the panels' bounded
//! buffer of recognition cycles): operators, their sessions (one lesson run each) and every
//! scored attempt.
//!
//! The database runs in WAL mode with `synchronous = FULL`; each attempt is written in its
//! own transaction (with its session's running score), so a crash loses nothing already
//! scored. The schema is versioned with `PRAGMA user_version`; a database from a newer
//! TaskMan is refused rather than misread. CSV export writes a temporary file beside the
//! target and renames it over, so a reader never sees half a file.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use handyman::training::{AttemptMetrics, AttemptScore, LessonMetrics};
use rusqlite::{Connection, OptionalExtension, params};

use crate::error::{Error, Result};

/// The schema version this code writes and reads.
pub const SCHEMA_VERSION: i64 = 2;

const SCHEMA_V1: &str = "
CREATE TABLE operators (
    id INTEGER PRIMARY KEY,
    name TEXT NOT NULL UNIQUE,
    created REAL NOT NULL
);
CREATE TABLE sessions (
    id INTEGER PRIMARY KEY,
    operator_id INTEGER NOT NULL REFERENCES operators(id),
    lesson TEXT NOT NULL,
    source TEXT NOT NULL,
    started REAL NOT NULL,
    finished REAL,
    attempts INTEGER NOT NULL DEFAULT 0,
    score REAL
);
CREATE INDEX sessions_by_operator ON sessions(operator_id, started);
CREATE TABLE attempts (
    id INTEGER PRIMARY KEY,
    session_id INTEGER NOT NULL REFERENCES sessions(id),
    prompt INTEGER NOT NULL,
    target TEXT NOT NULL,
    recognized INTEGER NOT NULL,
    time_s REAL,
    false_detections INTEGER NOT NULL,
    false_gestures TEXT NOT NULL,
    drift REAL NOT NULL,
    steadiness REAL NOT NULL,
    score REAL NOT NULL,
    feedback TEXT NOT NULL,
    at REAL NOT NULL
);
CREATE INDEX attempts_by_session ON attempts(session_id, prompt);
";

/// Version 2: the operator metrics of each attempt (NULL where not measured, and in attempts
/// stored by version 1).
const SCHEMA_V2: &str = "
ALTER TABLE attempts ADD COLUMN completion_s REAL;
ALTER TABLE attempts ADD COLUMN glove_path REAL;
ALTER TABLE attempts ADD COLUMN object_path REAL;
ALTER TABLE attempts ADD COLUMN range REAL;
ALTER TABLE attempts ADD COLUMN drops INTEGER;
ALTER TABLE attempts ADD COLUMN peak_force_n REAL;
ALTER TABLE attempts ADD COLUMN excessive_force_s REAL;
ALTER TABLE attempts ADD COLUMN smoothness REAL;
";

/// The metric columns of `attempts`, in [`AttemptMetrics`] order.
const METRIC_COLUMNS: &str = "completion_s, glove_path, object_path, range, drops, peak_force_n, excessive_force_s, smoothness";

/// An operator (trainee).
#[derive(Debug, Clone, PartialEq)]
pub struct Operator {
    /// Row id.
    pub id: i64,
    /// Unique name.
    pub name: String,
}

/// One session (a lesson run) as the progress chart needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionSummary {
    /// Row id.
    pub id: i64,
    /// The lesson's identifier.
    pub lesson: String,
    /// The input source ("synthetic", "replay …", "CyberGlove …").
    pub source: String,
    /// Start time (Unix seconds).
    pub started: f64,
    /// Attempts scored.
    pub attempts: i64,
    /// Mean attempt score so far (`None` before the first attempt).
    pub score: Option<f64>,
    /// The session's operator metrics (its attempts' means; the score as `score`).
    pub metrics: LessonMetrics,
}

/// One stored attempt.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredAttempt {
    /// Prompt index in the lesson.
    pub prompt: i64,
    /// The target gesture's code.
    pub target: String,
    /// Whether it was recognized.
    pub recognized: bool,
    /// Time to recognition (s).
    pub time_s: Option<f64>,
    /// False detections.
    pub false_detections: i64,
    /// Score 0..=100.
    pub score: f64,
    /// Feedback lines joined with " | ".
    pub feedback: String,
}

fn now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The training history database.
#[derive(Debug)]
pub struct Store {
    conn: Connection,
    path: PathBuf,
}

impl Store {
    /// Opens (creating if needed) the database at `path`, in WAL mode, migrated to
    /// [`SCHEMA_VERSION`].
    pub fn open(path: &Path) -> Result<Self> {
        let conn = Connection::open(path)?;
        conn.busy_timeout(std::time::Duration::from_secs(5))?;
        let mode: String = conn.query_row("PRAGMA journal_mode = WAL", [], |r| r.get(0))?;
        if !mode.eq_ignore_ascii_case("wal") {
            return Err(Error::Invalid(format!(
                "{}: SQLite refused WAL mode (journal mode {mode})",
                path.display()
            )));
        }
        conn.execute_batch("PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON;")?;
        let mut store = Self {
            conn,
            path: path.to_path_buf(),
        };
        store.migrate()?;
        Ok(store)
    }

    /// The database file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The schema version of the open database.
    pub fn schema_version(&self) -> Result<i64> {
        Ok(self
            .conn
            .query_row("PRAGMA user_version", [], |r| r.get(0))?)
    }

    fn migrate(&mut self) -> Result<()> {
        let v = self.schema_version()?;
        if v > SCHEMA_VERSION {
            return Err(Error::Invalid(format!(
                "{}: training history schema {v} is newer than this TaskMan's ({SCHEMA_VERSION})",
                self.path.display()
            )));
        }
        if v < 1 {
            let tx = self.conn.transaction()?;
            tx.execute_batch(SCHEMA_V1)?;
            tx.pragma_update(None, "user_version", 1)?;
            tx.commit()?;
        }
        if v < 2 {
            let tx = self.conn.transaction()?;
            tx.execute_batch(SCHEMA_V2)?;
            tx.pragma_update(None, "user_version", 2)?;
            tx.commit()?;
        }
        Ok(())
    }

    /// The operator called `name` (trimmed, not empty), created if new.
    pub fn operator(&mut self, name: &str) -> Result<Operator> {
        let name = name.trim();
        if name.is_empty() {
            return Err(Error::Invalid("an operator needs a name".into()));
        }
        self.conn.execute(
            "INSERT OR IGNORE INTO operators (name, created) VALUES (?1, ?2)",
            params![name, now()],
        )?;
        let id = self.conn.query_row(
            "SELECT id FROM operators WHERE name = ?1",
            params![name],
            |r| r.get(0),
        )?;
        Ok(Operator {
            id,
            name: name.to_string(),
        })
    }

    /// Every operator, by name.
    pub fn operators(&self) -> Result<Vec<Operator>> {
        let mut st = self
            .conn
            .prepare("SELECT id, name FROM operators ORDER BY name")?;
        let rows = st.query_map([], |r| {
            Ok(Operator {
                id: r.get(0)?,
                name: r.get(1)?,
            })
        })?;
        Ok(rows.collect::<rusqlite::Result<Vec<_>>>()?)
    }

    /// Starts a session of `lesson` for operator `operator_id` with input `source`.
    pub fn start_session(&mut self, operator_id: i64, lesson: &str, source: &str) -> Result<i64> {
        self.conn.execute(
            "INSERT INTO sessions (operator_id, lesson, source, started) VALUES (?1, ?2, ?3, ?4)",
            params![operator_id, lesson, source, now()],
        )?;
        Ok(self.conn.last_insert_rowid())
    }

    /// Stores one scored attempt of prompt `prompt` in `session`, and the session's running
    /// score, in one transaction.
    pub fn record_attempt(&mut self, session: i64, prompt: usize, a: &AttemptScore) -> Result<()> {
        let tx = self.conn.transaction()?;
        let false_gestures: Vec<String> = a.false_gestures.iter().map(|g| g.code()).collect();
        let m = &a.metrics;
        tx.execute(
            &format!(
                "INSERT INTO attempts (session_id, prompt, target, recognized, time_s,
                     false_detections, false_gestures, drift, steadiness, score, feedback, at,
                     {METRIC_COLUMNS})
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12,
                     ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20)"
            ),
            params![
                session,
                prompt as i64,
                a.target.code(),
                a.recognized,
                a.time_to_recognition_s,
                i64::from(a.false_detections),
                false_gestures.join(" "),
                f64::from(a.drift),
                f64::from(a.steadiness),
                f64::from(a.score),
                a.feedback.join(" | "),
                now(),
                m.completion_s,
                f64::from(m.glove_path),
                m.object_path_mm_deg.map(f64::from),
                m.range.map(f64::from),
                m.drops,
                m.peak_force_n.map(f64::from),
                m.excessive_force_s,
                m.smoothness.map(f64::from),
            ],
        )?;
        let changed = tx.execute(
            "UPDATE sessions SET
                 attempts = (SELECT COUNT(*) FROM attempts WHERE session_id = ?1),
                 score = (SELECT AVG(score) FROM attempts WHERE session_id = ?1)
             WHERE id = ?1",
            params![session],
        )?;
        if changed != 1 {
            return Err(Error::Invalid(format!("no training session {session}")));
        }
        tx.commit()?;
        Ok(())
    }

    /// Marks `session` finished.
    pub fn finish_session(&mut self, session: i64) -> Result<()> {
        self.conn.execute(
            "UPDATE sessions SET finished = ?2 WHERE id = ?1",
            params![session, now()],
        )?;
        Ok(())
    }

    /// The sessions of `operator_id`, oldest first (the progress chart).
    pub fn progress(&self, operator_id: i64) -> Result<Vec<SessionSummary>> {
        let mut st = self.conn.prepare(
            "SELECT id, lesson, source, started, attempts, score FROM sessions
             WHERE operator_id = ?1 ORDER BY started, id",
        )?;
        let rows = st.query_map(params![operator_id], |r| {
            Ok(SessionSummary {
                id: r.get(0)?,
                lesson: r.get(1)?,
                source: r.get(2)?,
                started: r.get(3)?,
                attempts: r.get(4)?,
                score: r.get(5)?,
                metrics: LessonMetrics::default(),
            })
        })?;
        let mut out = rows.collect::<rusqlite::Result<Vec<_>>>()?;
        for s in &mut out {
            let attempts = self.metrics(s.id)?;
            s.metrics = LessonMetrics {
                score: s.score.map(|v| v as f32),
                ..LessonMetrics::of(&attempts)
            };
        }
        Ok(out)
    }

    /// The operator metrics of `session`'s attempts, in prompt order (attempts stored before
    /// the metrics were have none: they are left out).
    pub fn metrics(&self, session: i64) -> Result<Vec<AttemptMetrics>> {
        let mut st = self.conn.prepare(&format!(
            "SELECT {METRIC_COLUMNS} FROM attempts
             WHERE session_id = ?1 AND glove_path IS NOT NULL ORDER BY prompt, id"
        ))?;
        let f32_at = |r: &rusqlite::Row<'_>, i| -> rusqlite::Result<Option<f32>> {
            Ok(r.get::<_, Option<f64>>(i)?.map(|v| v as f32))
        };
        let rows = st.query_map(params![session], |r| {
            Ok(AttemptMetrics {
                completion_s: r.get(0)?,
                glove_path: f32_at(r, 1)?.unwrap_or(0.0),
                object_path_mm_deg: f32_at(r, 2)?,
                range: f32_at(r, 3)?,
                drops: r.get(4)?,
                peak_force_n: f32_at(r, 5)?,
                excessive_force_s: r.get(6)?,
                smoothness: f32_at(r, 7)?,
            })
        })?;
        Ok(rows.collect::<rusqlite::Result<Vec<_>>>()?)
    }

    /// The attempts of `session`, in prompt order.
    pub fn attempts(&self, session: i64) -> Result<Vec<StoredAttempt>> {
        let mut st = self.conn.prepare(
            "SELECT prompt, target, recognized, time_s, false_detections, score, feedback
             FROM attempts WHERE session_id = ?1 ORDER BY prompt, id",
        )?;
        let rows = st.query_map(params![session], |r| {
            Ok(StoredAttempt {
                prompt: r.get(0)?,
                target: r.get(1)?,
                recognized: r.get(2)?,
                time_s: r.get(3)?,
                false_detections: r.get(4)?,
                score: r.get(5)?,
                feedback: r.get(6)?,
            })
        })?;
        Ok(rows.collect::<rusqlite::Result<Vec<_>>>()?)
    }

    /// The session's operator, if the session exists.
    pub fn session_operator(&self, session: i64) -> Result<Option<i64>> {
        Ok(self
            .conn
            .query_row(
                "SELECT operator_id FROM sessions WHERE id = ?1",
                params![session],
                |r| r.get(0),
            )
            .optional()?)
    }

    /// Writes every attempt (of `operator_id`, or of everyone) as CSV to `path`, atomically.
    /// Returns the number of attempts written.
    pub fn export_csv(&self, operator_id: Option<i64>, path: &Path) -> Result<usize> {
        let mut st = self.conn.prepare(
            "SELECT o.name, s.id, s.lesson, s.source, s.started, a.prompt, a.target,
                    a.recognized, a.time_s, a.false_detections, a.false_gestures, a.drift,
                    a.steadiness, a.score, a.feedback, a.completion_s, a.glove_path,
                    a.object_path, a.range, a.drops, a.peak_force_n, a.excessive_force_s,
                    a.smoothness
             FROM attempts a JOIN sessions s ON a.session_id = s.id
                 JOIN operators o ON s.operator_id = o.id
             WHERE ?1 IS NULL OR o.id = ?1
             ORDER BY o.name, s.started, s.id, a.prompt, a.id",
        )?;
        let mut out = String::from(
            "operator,session,lesson,source,started_unix,prompt,target,recognized,\
             time_to_recognition_s,false_detections,false_gestures,drift,steadiness,score,\
             feedback,completion_s,glove_path,object_path_mm_deg,range,drops,peak_force_n,\
             excessive_force_s,smoothness\n",
        );
        let mut n = 0;
        let mut rows = st.query(params![operator_id])?;
        while let Some(r) = rows.next()? {
            let time: Option<f64> = r.get(8)?;
            let fields = [
                csv_field(&r.get::<_, String>(0)?),
                r.get::<_, i64>(1)?.to_string(),
                csv_field(&r.get::<_, String>(2)?),
                csv_field(&r.get::<_, String>(3)?),
                format!("{:.3}", r.get::<_, f64>(4)?),
                r.get::<_, i64>(5)?.to_string(),
                csv_field(&r.get::<_, String>(6)?),
                u8::from(r.get::<_, bool>(7)?).to_string(),
                time.map_or(String::new(), |t| format!("{t:.3}")),
                r.get::<_, i64>(9)?.to_string(),
                csv_field(&r.get::<_, String>(10)?),
                format!("{:.3}", r.get::<_, f64>(11)?),
                format!("{:.3}", r.get::<_, f64>(12)?),
                format!("{:.2}", r.get::<_, f64>(13)?),
                csv_field(&r.get::<_, String>(14)?),
                optional(r.get(15)?),
                optional(r.get(16)?),
                optional(r.get(17)?),
                optional(r.get(18)?),
                r.get::<_, Option<i64>>(19)?
                    .map_or(String::new(), |v| v.to_string()),
                optional(r.get(20)?),
                optional(r.get(21)?),
                optional(r.get(22)?),
            ];
            out.push_str(&fields.join(","));
            out.push('\n');
            n += 1;
        }
        write_atomic(path, out.as_bytes())?;
        Ok(n)
    }
}

/// A measured value with three decimals, empty where it was not measured.
fn optional(v: Option<f64>) -> String {
    v.map_or(String::new(), |v| format!("{v:.3}"))
}

/// Quotes a CSV field when it needs it (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes `bytes` to a temporary file beside `path`, syncs it and renames it over `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let name = path
        .file_name()
        .ok_or_else(|| Error::Invalid(format!("{}: not a file name", path.display())))?;
    let mut tmp_name = std::ffi::OsString::from(".");
    tmp_name.push(name);
    tmp_name.push(format!(".tmp{}", std::process::id()));
    let tmp = path.with_file_name(tmp_name);
    let write = || -> std::io::Result<()> {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

#[cfg(test)]
#[path = "store_tests.rs"]
mod tests;
