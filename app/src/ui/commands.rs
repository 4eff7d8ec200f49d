//! What the panels ask for. Drawing code only queues [`UiCommand`]s; the logic step applies
//! them ([`apply`]) before it advances the trainer, so nothing changes inside drawing code.

use std::path::PathBuf;

use handyman::glove::replay::ReplaySource;
use handyman::operator::live::LiveOperator;
use tasklib::Gesture;

use crate::trainer::store::{SessionSummary, Store};
use crate::trainer::{LiveInput, Trainer};

/// A request from the panels.
#[derive(Debug, Clone, PartialEq)]
pub enum UiCommand {
    /// Back to the looping demo session.
    UseDemo,
    /// Open another hand (`builtin:dlr_hit_hand` or a URDF path) with its adapter.
    OpenHand(String),
    /// Send the commands also to the remote slave at `ADDR:PORT`.
    ConnectRemote(String),
    /// Send the commands also to a cell's slave on the lab network (feature `zenoh`; the
    /// Output panel's Zenoh choice and the Lab panel's "Command").
    ConnectCell(crate::carrier::CellTarget),
    /// Back to the local simulated hand only.
    LocalOnly,
    /// Execute task space (TaskMan) or joint space (the glove's angles mapped directly).
    SetControl(workcell::Control),
    /// The synthetic operator on request (gesture picker), seeded.
    UseSynthetic(u64),
    /// Replay a trace file (any supported format) or a session recording (`.mcap`: its glove
    /// channel).
    OpenReplay(PathBuf),
    /// Record the session to an MCAP file.
    StartRecording(PathBuf),
    /// Finish the recording.
    StopRecording,
    /// A CyberGlove from an option string (`/dev/ttyUSB0,sensors=18,mode=poll,cal=FILE`).
    OpenGlove(String),
    /// A gamepad (the `gamepad` feature).
    OpenGamepad,
    /// The synthetic operator performs a gesture (with its prerequisites).
    Perform(Gesture),
    /// The synthetic operator performs its scripted demo session.
    Demo,
    /// Replay: play or pause.
    ReplayToggle,
    /// Replay: seek to a time (s from the start).
    ReplaySeek(f64),
    /// Replay: playback speed.
    ReplaySpeed(f64),
    /// Standby/release now (Esc).
    Standby,
    /// Put the object back on its tray at the grasp site.
    ReplaceObject,
    /// Start a lesson for an operator.
    StartLesson {
        /// The lesson's identifier.
        lesson: String,
        /// The operator's name.
        operator: String,
        /// Whether the synthetic operator demonstrates each prompt.
        demonstrate: bool,
    },
    /// Stop the lesson.
    StopLesson,
    /// Restart the current attempt.
    RestartAttempt,
    /// Skip the current prompt.
    SkipPrompt,
    /// Show an operator's progress.
    SelectOperator(String),
    /// Export the operator's (or everyone's, when empty) history as CSV.
    ExportCsv {
        /// The file.
        path: PathBuf,
        /// The operator, or everyone when `None`.
        operator: Option<String>,
    },
}

/// The training history as the panels see it; the database opens on first use.
#[derive(Debug)]
pub struct HistoryState {
    /// The database file.
    pub path: PathBuf,
    store: Option<Store>,
    /// The operator whose progress is shown.
    pub operator: Option<(i64, String)>,
    /// That operator's sessions, oldest first.
    pub progress: Vec<SessionSummary>,
    /// The session being recorded.
    pub session: Option<i64>,
    /// The last message (export done, database error …).
    pub message: Option<String>,
}

impl HistoryState {
    /// History in `path` (opened on first use).
    pub fn new(path: PathBuf) -> Self {
        Self {
            path,
            store: None,
            operator: None,
            progress: Vec::new(),
            session: None,
            message: None,
        }
    }

    /// The default database: `$TASKMAN_HISTORY`, else `$XDG_DATA_HOME/taskman/history.sqlite`,
    /// else `~/.local/share/taskman/history.sqlite`, else `./taskman-history.sqlite`.
    pub fn default_path() -> PathBuf {
        if let Some(p) = std::env::var_os("TASKMAN_HISTORY").filter(|p| !p.is_empty()) {
            return PathBuf::from(p);
        }
        let base = std::env::var_os("XDG_DATA_HOME")
            .filter(|p| !p.is_empty())
            .map(PathBuf::from)
            .or_else(|| std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local/share")));
        base.map_or_else(
            || PathBuf::from("taskman-history.sqlite"),
            |b| b.join("taskman").join("history.sqlite"),
        )
    }

    fn store(&mut self) -> crate::Result<&mut Store> {
        if self.store.is_none() {
            if let Some(dir) = self.path.parent().filter(|d| !d.as_os_str().is_empty()) {
                std::fs::create_dir_all(dir).map_err(|source| crate::Error::Io {
                    path: dir.to_path_buf(),
                    source,
                })?;
            }
            self.store = Some(Store::open(&self.path)?);
        }
        self.store
            .as_mut()
            .ok_or_else(|| crate::Error::Invalid("history database not open".into()))
    }

    fn select(&mut self, name: &str) -> crate::Result<i64> {
        let op = self.store()?.operator(name)?;
        self.progress = self.store()?.progress(op.id)?;
        self.operator = Some((op.id, op.name));
        Ok(op.id)
    }

    fn refresh(&mut self) -> crate::Result<()> {
        if let Some((id, _)) = self.operator {
            self.progress = self.store()?.progress(id)?;
        }
        Ok(())
    }

    /// Stores the attempts the trainer scored since the last call (each in its own
    /// transaction).
    pub fn record(&mut self, tr: &mut Trainer) {
        let (recorder, now) = (tr.recorder().cloned(), tr.time());
        let Some(t) = tr.training_mut() else {
            return;
        };
        let scored = t.take_scored();
        let finished = t.is_finished();
        if let Some(r) = &recorder {
            // The session's recording holds the scores too (`/training`).
            let lesson = t.run().lesson().id;
            for (_, a) in &scored {
                let target = a.target.to_string();
                let scored = Some((a.score, &a.metrics));
                r.training(now, lesson, &target, scored, &a.feedback.join(" "));
            }
        }
        let Some(session) = self.session else {
            return;
        };
        let r = (|| -> crate::Result<()> {
            for (i, a) in &scored {
                self.store()?.record_attempt(session, *i, a)?;
            }
            if finished {
                self.store()?.finish_session(session)?;
                self.session = None;
            }
            if !scored.is_empty() {
                self.refresh()?;
            }
            Ok(())
        })();
        if let Err(e) = r {
            self.message = Some(format!("history not saved: {e}"));
        }
    }
}

fn open_input(cmd: &UiCommand, tr: &Trainer) -> crate::Result<Option<LiveInput>> {
    let rate = tr.config().rate_hz;
    Ok(match cmd {
        UiCommand::UseSynthetic(seed) => Some(LiveInput::Synthetic(Box::new(LiveOperator::new(
            *seed, rate,
        )?))),
        UiCommand::OpenReplay(path) if crate::recorder::replay::is_recording(path) => {
            let replay = crate::recorder::replay::Replay::open(path)
                .map_err(|e| crate::Error::Invalid(format!("{e:#}")))?;
            let name = path.display().to_string();
            let mut r = ReplaySource::from_trace(name, replay.trace.clone())?;
            r.play();
            Some(LiveInput::Recording(Box::new((r, replay))))
        }
        UiCommand::OpenReplay(path) => {
            let mut r = ReplaySource::load(path, None)?;
            r.play();
            Some(LiveInput::Replay(r))
        }
        UiCommand::OpenGlove(spec) => Some(LiveInput::CyberGlove(Box::new(
            inputs::CyberGlove::open_spec(spec)
                .map_err(|e| crate::Error::Invalid(format!("CyberGlove {spec}: {e}")))?,
        ))),
        #[cfg(feature = "gamepad")]
        UiCommand::OpenGamepad => Some(LiveInput::Gamepad(
            inputs::gamepad::GamepadSource::open(inputs::gamepad::MapperConfig::default(), rate)
                .map_err(|e| crate::Error::Invalid(format!("gamepad: {e}")))?,
        )),
        #[cfg(not(feature = "gamepad"))]
        UiCommand::OpenGamepad => {
            return Err(crate::Error::Invalid(
                "this taskman was built without the `gamepad` feature".into(),
            ));
        }
        _ => None,
    })
}

/// Commands also go to `target`'s slave, over the lab network: on `session` (the Lab
/// panel's, for the same lab and endpoints) or a session of its own.
#[cfg(feature = "zenoh")]
pub fn connect_cell(
    target: &crate::carrier::CellTarget,
    session: Option<&lab::Lab>,
    tr: &mut Trainer,
) -> crate::Result<()> {
    let carrier = target
        .open(session)
        .map_err(|e| crate::Error::Invalid(format!("cell {}: {e}", target.cell)))?;
    tr.set_remote_over(Box::new(carrier))
}

/// Without the `zenoh` feature there is no lab network to connect to.
#[cfg(not(feature = "zenoh"))]
fn connect_cell(_target: &crate::carrier::CellTarget, _tr: &mut Trainer) -> crate::Result<()> {
    Err(crate::Error::Invalid(crate::carrier::NO_ZENOH.into()))
}

/// Applies one command to the trainer and the history. Errors come back as text for the UI.
pub fn apply(cmd: &UiCommand, tr: &mut Trainer, hist: &mut HistoryState) -> Result<(), String> {
    let r: crate::Result<()> = (|| {
        match cmd {
            UiCommand::UseDemo => tr.set_input(None)?,
            UiCommand::OpenHand(spec) => tr.open_hand(spec)?,
            UiCommand::ConnectRemote(addr) => {
                let a = addr.parse().map_err(|e| {
                    crate::Error::Invalid(format!(
                        "remote slave `{addr}`: {e} (expected ADDR:PORT)"
                    ))
                })?;
                tr.set_remote(Some(a))?;
            }
            #[cfg(feature = "zenoh")]
            UiCommand::ConnectCell(target) => connect_cell(target, None, tr)?,
            #[cfg(not(feature = "zenoh"))]
            UiCommand::ConnectCell(target) => connect_cell(target, tr)?,
            UiCommand::LocalOnly => tr.set_remote(None)?,
            UiCommand::SetControl(c) => tr.set_control(*c),
            UiCommand::UseSynthetic(_)
            | UiCommand::OpenReplay(_)
            | UiCommand::OpenGlove(_)
            | UiCommand::OpenGamepad => {
                let input = open_input(cmd, tr)?;
                tr.set_input(input)?;
            }
            UiCommand::Perform(g) => match tr.input_mut() {
                Some(LiveInput::Synthetic(op)) => op.perform(*g)?,
                _ => {
                    return Err(crate::Error::Invalid(
                        "perform needs the synthetic input".into(),
                    ));
                }
            },
            UiCommand::Demo => match tr.input_mut() {
                Some(LiveInput::Synthetic(op)) => op.demo()?,
                _ => {
                    return Err(crate::Error::Invalid(
                        "demo needs the synthetic input".into(),
                    ));
                }
            },
            UiCommand::ReplayToggle => {
                if let Some(r) = tr.input_mut().and_then(LiveInput::replay_mut) {
                    r.toggle();
                }
            }
            UiCommand::ReplaySeek(t) => {
                if let Some(r) = tr.input_mut().and_then(LiveInput::replay_mut) {
                    let start = r.span().0;
                    r.seek(start + t);
                }
            }
            UiCommand::ReplaySpeed(s) => {
                if let Some(r) = tr.input_mut().and_then(LiveInput::replay_mut) {
                    r.set_speed(*s)?;
                }
            }
            UiCommand::Standby => {
                tr.standby();
            }
            UiCommand::StartRecording(path) => tr.start_recording(path)?,
            UiCommand::StopRecording => tr.stop_recording()?,
            UiCommand::ReplaceObject => tr.replace_object()?,
            UiCommand::StartLesson {
                lesson,
                operator,
                demonstrate,
            } => {
                let l = handyman::training::lessons::by_id(lesson)
                    .ok_or_else(|| crate::Error::Invalid(format!("no lesson `{lesson}`")))?;
                let op = hist.select(operator)?;
                if let Some(s) = hist.session.take() {
                    hist.store()?.finish_session(s)?;
                }
                // The looping demo session performs on its own: a lesson needs an input that
                // follows the prompts, so it starts with the synthetic operator.
                if tr.input().is_none() {
                    let seed = tr.config().seed;
                    let live = LiveOperator::new(seed, tr.config().rate_hz)?;
                    tr.set_input(Some(LiveInput::Synthetic(Box::new(live))))?;
                }
                let source = tr.input().map_or("synthetic", LiveInput::kind_name);
                hist.session = Some(hist.store()?.start_session(op, lesson, source)?);
                tr.start_training(l, *demonstrate)?;
            }
            UiCommand::StopLesson => {
                tr.stop_training();
                if let Some(s) = hist.session.take() {
                    hist.store()?.finish_session(s)?;
                }
            }
            UiCommand::RestartAttempt => {
                if let Some(t) = tr.training_mut() {
                    t.restart_attempt();
                }
            }
            UiCommand::SkipPrompt => {
                if let Some(t) = tr.training_mut() {
                    t.skip();
                }
            }
            UiCommand::SelectOperator(name) => {
                hist.select(name)?;
            }
            UiCommand::ExportCsv { path, operator } => {
                let id = match operator {
                    Some(name) => Some(hist.select(name)?),
                    None => None,
                };
                let n = hist.store()?.export_csv(id, path)?;
                hist.message = Some(format!("exported {n} attempts to {}", path.display()));
            }
        }
        Ok(())
    })();
    r.map_err(|e| e.to_string())
}
