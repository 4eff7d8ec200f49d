//! The Lab panel (feature `zenoh`): the cells the lab network carries, live — cell, hand,
//! master operator, state, sync, RTT, loss, holds, as `taskman lab` lists them (one
//! [`lab::LabWatch`]) — and, per cell, "Command" (this window's master commands the cell's
//! slave: the Output panel's Zenoh connection, [`UiCommand::ConnectCell`], refused while the
//! cell has a master unless "Take over" is ticked) or "Observe" (the cell's hand mirrored as
//! a ghost over the 3D view from the joint states its slave publishes; nothing is sent to
//! the cell).
//!
//! Drawing only queues; the logic step ([`LabUi::step`]) subscribes and takes in what
//! arrived; the lab is joined on a thread of its own.

use std::collections::BTreeMap;
use std::sync::mpsc;
use std::time::Instant;

use crate::carrier::CellTarget;
use crate::render::ghost::GhostPose;

use super::commands::UiCommand;
use super::output_panel::endpoints;

/// What the panel asked for, applied by the logic step.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Action {
    Open,
    Close,
    Observe(String),
    StopObserving,
}

/// The lab watched: its session and the view of its cells.
#[derive(Debug)]
struct Watching {
    lab: lab::Lab,
    /// The endpoints it connected to.
    connect: Vec<String>,
    watch: lab::LabWatch,
}

/// A cell observed: the hand's joint state and the object's pose as its slave publishes them.
#[derive(Debug)]
pub struct Observed {
    /// The cell.
    pub cell: String,
    /// The hand (the joint state's frame), once one arrived.
    pub hand: Option<String>,
    /// The joints' names, as published.
    pub names: Vec<String>,
    /// Their positions (rad or m).
    pub positions: Vec<f32>,
    /// The object's pose, once one arrived.
    pub object: Option<engine::Pose>,
    /// Joint states taken in.
    pub updates: u64,
    /// Messages that could not be read (counted, skipped).
    pub malformed: u64,
    /// When the last joint state arrived.
    pub last: Option<Instant>,
    joints: lab::Subscription,
    pose: lab::Subscription,
}

impl Observed {
    fn open(lab: &lab::Lab, cell: &str) -> lab::Result<Self> {
        let keys = lab.cell(cell)?;
        Ok(Self {
            cell: cell.to_string(),
            hand: None,
            names: Vec::new(),
            positions: Vec::new(),
            object: None,
            updates: 0,
            malformed: 0,
            last: None,
            joints: lab::Subscription::open(lab, &keys.joints())?,
            pose: lab::Subscription::open(lab, &keys.ros_object_pose())?,
        })
    }

    /// Takes in every message that arrived; the newest counts.
    fn poll(&mut self) {
        while let Some((_, bytes)) = self.joints.recv(None) {
            match lab::cdr::read_joint_state(&bytes) {
                Ok(js) if js.name.len() == js.position.len() => {
                    self.hand = Some(js.frame_id);
                    self.names = js.name;
                    self.positions = js.position.iter().map(|p| *p as f32).collect();
                    self.updates += 1;
                    self.last = Some(Instant::now());
                }
                _ => self.malformed += 1,
            }
        }
        while let Some((_, bytes)) = self.pose.recv(None) {
            match lab::cdr::read_pose_stamped(&bytes) {
                Ok(p) => {
                    let [x, y, z] = p.position.map(|v| v as f32);
                    let [qx, qy, qz, qw] = p.orientation.map(|v| v as f32);
                    let q = rapier3d::math::glamx::Quat::from_xyzw(qx, qy, qz, qw);
                    if q.is_finite() && q.length() > 0.5 {
                        self.object = Some(engine::Pose::from_parts(
                            engine::Vec3::new(x, y, z),
                            q.normalize(),
                        ));
                    }
                }
                Err(_) => self.malformed += 1,
            }
        }
    }
}

/// The panel's own state.
#[derive(Debug)]
pub struct LabUi {
    /// The lab's name.
    pub lab: String,
    /// The Zenoh endpoint(s) to connect to, `tcp/HOST:PORT`.
    pub connect: String,
    /// The operator this window's master names when it commands a cell.
    pub operator: String,
    /// Whether "Command" takes the cell over from its current master.
    pub take_over: bool,
    /// Why the last action failed.
    pub error: Option<String>,
    watching: Option<Watching>,
    /// The lab being joined, off the window's thread.
    opening: Option<mpsc::Receiver<lab::Result<Watching>>>,
    observed: Option<Observed>,
    pending: Vec<Action>,
}

impl Default for LabUi {
    fn default() -> Self {
        Self {
            lab: "default".into(),
            connect: "tcp/127.0.0.1:7447".into(),
            operator: "window".into(),
            take_over: false,
            error: None,
            watching: None,
            opening: None,
            observed: None,
            pending: Vec::new(),
        }
    }
}

impl LabUi {
    /// Whether the lab is watched.
    pub fn is_open(&self) -> bool {
        self.watching.is_some()
    }

    /// The cells seen, by name, while the lab is watched.
    pub fn cells(&self) -> Option<&BTreeMap<String, lab::CellView>> {
        self.watching.as_ref().map(|w| w.watch.cells())
    }

    /// The cell observed, if one is.
    pub fn observed(&self) -> Option<&Observed> {
        self.observed.as_ref()
    }

    /// The observed hand, for the 3D view's ghost (once a joint state arrived).
    pub fn ghost(&self) -> Option<GhostPose<'_>> {
        let o = self.observed.as_ref().filter(|o| o.updates > 0)?;
        Some(GhostPose {
            names: &o.names,
            positions: &o.positions,
            object: o.object.map(|p| (p, false)),
        })
    }

    /// Makes `target`'s slave the window's remote slave — on this panel's lab session when it
    /// is open on the same lab and endpoints (one session per window: the cell's master is
    /// then seen by this panel, and on the lab as the session's other declarations are),
    /// else on a session of its own.
    pub fn connect_cell(
        &self,
        target: &CellTarget,
        tr: &mut crate::trainer::Trainer,
    ) -> Result<(), String> {
        let session = self
            .watching
            .as_ref()
            .filter(|w| w.lab.name() == target.lab && w.connect == target.connect)
            .map(|w| &w.lab);
        super::commands::connect_cell(target, session, tr).map_err(|e| e.to_string())
    }

    /// The cell `cell` for this window's master.
    fn target(&self, cell: &str) -> CellTarget {
        CellTarget {
            lab: self.lab.trim().to_string(),
            connect: endpoints(&self.connect),
            cell: cell.to_string(),
            operator: self.operator.trim().to_string(),
            take_over: self.take_over,
        }
    }

    /// Whether the lab is being joined (off the window's thread).
    pub fn is_opening(&self) -> bool {
        self.opening.is_some()
    }

    /// The logic step's part: applies what the panel asked for, takes in the lab once it
    /// was joined (off the window's thread: its endpoint and one liveliness query, about
    /// half a second), then what arrived, without waiting.
    pub fn step(&mut self) {
        for action in std::mem::take(&mut self.pending) {
            if let Err(e) = self.apply(&action) {
                self.error = Some(e.to_string());
            }
        }
        if let Some(rx) = &self.opening {
            match rx.try_recv() {
                Ok(Ok(w)) => {
                    self.watching = Some(w);
                    self.opening = None;
                }
                Ok(Err(e)) => {
                    self.error = Some(e.to_string());
                    self.opening = None;
                }
                Err(mpsc::TryRecvError::Empty) => {}
                Err(mpsc::TryRecvError::Disconnected) => {
                    self.error = Some("joining the lab stopped without an answer".into());
                    self.opening = None;
                }
            }
        }
        if let Some(w) = &mut self.watching {
            w.watch.poll(None);
        }
        if let Some(o) = &mut self.observed {
            o.poll();
        }
    }

    fn apply(&mut self, action: &Action) -> lab::Result<()> {
        self.error = None;
        match action {
            Action::Open => {
                self.close();
                let connect = endpoints(&self.connect);
                let config = lab::LabConfig {
                    connect: connect.clone(),
                    ..lab::LabConfig::new(self.lab.trim())
                };
                let (tx, rx) = mpsc::channel();
                std::thread::spawn(move || {
                    let joined = lab::Lab::open(&config).and_then(|lab| {
                        let watch = lab::LabWatch::open(&lab)?;
                        Ok(Watching {
                            lab,
                            connect,
                            watch,
                        })
                    });
                    // The window may have gone; then nobody needs the answer.
                    let _ = tx.send(joined);
                });
                self.opening = Some(rx);
            }
            Action::Close => self.close(),
            Action::Observe(cell) => {
                if let Some(w) = &self.watching {
                    self.observed = Some(Observed::open(&w.lab, cell)?);
                }
            }
            Action::StopObserving => self.observed = None,
        }
        Ok(())
    }

    /// Stops watching. The session stays open while a cell's master of this window uses it
    /// (it closes with its last user).
    fn close(&mut self) {
        self.observed = None;
        self.watching = None;
        self.opening = None;
    }
}

/// The text of an optional value, `–` when unknown.
fn or_dash(v: Option<String>) -> String {
    v.unwrap_or_else(|| "–".into())
}

/// Draws the panel. `commanding`: the cell this window's master commands now (the Output
/// panel's); its "Command" and "Observe" then give way to the Output panel's "Local only".
pub fn show(
    ui: &mut egui::Ui,
    st: &mut LabUi,
    commanding: Option<&CellTarget>,
    out: &mut Vec<UiCommand>,
) {
    egui::Grid::new("lab fields").num_columns(2).show(ui, |ui| {
        let open = st.is_open() || st.is_opening();
        for (label, field, hover) in [
            ("Lab", &mut st.lab, "every key starts taskman/<lab>/"),
            (
                "Endpoint",
                &mut st.connect,
                "tcp/HOST:PORT of a peer or router (multicast scouting is off)",
            ),
        ] {
            ui.label(label);
            ui.add_enabled(
                !open,
                egui::TextEdit::singleline(field).desired_width(160.0),
            )
            .on_hover_text(hover);
            ui.end_row();
        }
        ui.label("Operator");
        ui.add(egui::TextEdit::singleline(&mut st.operator).desired_width(160.0))
            .on_hover_text("the name the lab shows for this window's master");
        ui.end_row();
    });
    ui.horizontal(|ui| {
        if st.is_open() {
            if ui.button("Close lab").clicked() {
                st.pending.push(Action::Close);
            }
        } else if st.is_opening() {
            ui.label(format!("Joining lab {}…", st.lab.trim()));
        } else if ui.button("Open lab").clicked() {
            st.pending.push(Action::Open);
        }
        ui.checkbox(&mut st.take_over, "Take over")
            .on_hover_text("Command replaces the cell's current master (it sees it and stops)");
    });
    if let Some(cells) = st.cells() {
        let mut asked = None;
        cells_table(ui, cells, commanding, st.observed(), &mut asked);
        match asked {
            Some(Row::Command(cell)) => out.push(UiCommand::ConnectCell(st.target(&cell))),
            Some(Row::Observe(cell)) => st.pending.push(Action::Observe(cell)),
            Some(Row::StopObserving) => st.pending.push(Action::StopObserving),
            None => {}
        }
    }
    if let Some(o) = st.observed() {
        ui.label(format!(
            "Observing cell {} ({}): {} joint states, the hand drawn as a ghost; nothing is sent to the cell.",
            o.cell,
            or_dash(o.hand.clone()),
            o.updates
        ));
        if o.malformed > 0 {
            ui.label(format!("{} messages could not be read.", o.malformed));
        }
    }
    if let Some(e) = &st.error {
        ui.colored_label(egui::Color32::from_rgb(230, 110, 90), e);
    }
}

/// What a row's button asked for.
enum Row {
    Command(String),
    Observe(String),
    StopObserving,
}

fn cells_table(
    ui: &mut egui::Ui,
    cells: &BTreeMap<String, lab::CellView>,
    commanding: Option<&CellTarget>,
    observed: Option<&Observed>,
    asked: &mut Option<Row>,
) {
    if cells.is_empty() {
        ui.label("No cells seen yet.");
        return;
    }
    egui::Grid::new("lab cells")
        .num_columns(11)
        .striped(true)
        .show(ui, |ui| {
            // The buttons first: the panel may be narrower than the table.
            for h in [
                "", "", "cell", "hand", "operator", "state", "sync", "rtt ms", "loss %", "holds",
                "slave",
            ] {
                ui.strong(h);
            }
            ui.end_row();
            for c in cells.values() {
                let mine = commanding.is_some_and(|t| t.cell == c.cell);
                if mine {
                    ui.label("commanded here");
                } else if ui
                    .add_enabled(commanding.is_none(), egui::Button::new("Command"))
                    .on_hover_text("this window's master commands the cell's slave")
                    .on_disabled_hover_text("this window commands another cell (Local only first)")
                    .clicked()
                {
                    *asked = Some(Row::Command(c.cell.clone()));
                }
                if observed.is_some_and(|o| o.cell == c.cell) {
                    if ui.button("Stop observing").clicked() {
                        *asked = Some(Row::StopObserving);
                    }
                } else if ui
                    .button("Observe")
                    .on_hover_text("mirror the cell's hand without commanding it")
                    .clicked()
                {
                    *asked = Some(Row::Observe(c.cell.clone()));
                }
                ui.label(&c.cell);
                ui.label(or_dash(c.hand.clone()));
                ui.label(if c.master_alive {
                    or_dash(c.operator.clone())
                } else {
                    "–".into()
                });
                ui.label(or_dash(c.state.clone()));
                ui.label(or_dash(
                    c.sync.map(|s| if s { "yes" } else { "no" }.to_string()),
                ));
                ui.label(or_dash(c.rtt_ms.map(|r| format!("{r:.2}"))));
                ui.label(or_dash(c.loss.map(|l| format!("{:.1}", l * 100.0))));
                ui.label(or_dash(c.holds.map(|h| h.to_string())));
                ui.label(if !c.slave_alive {
                    "gone"
                } else if c.hold == Some(true) {
                    "HOLD"
                } else {
                    "up"
                });
                ui.end_row();
            }
        });
}

impl super::TrainerApp {
    /// The Lab panel's state (tests and tools; the window goes through the panel).
    pub fn lab_ui(&self) -> &LabUi {
        &self.lab_ui
    }

    /// The Lab panel's state, mutably (its fields, as typed).
    pub fn lab_ui_mut(&mut self) -> &mut LabUi {
        &mut self.lab_ui
    }
}
