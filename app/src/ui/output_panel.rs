//! The Output panel: where the slave's commands go — the local simulated hand only, or also
//! a remote slave (`taskman slave` beside a real hand), the local hand then being its
//! mirror — over UDP (the slave's address) or the lab's Zenoh network (lab, cell, endpoint;
//! feature `zenoh`), switchable at run time, with the link's health; and what the slave
//! executes: task space or joint space (the paper's baseline), switchable at run time (the
//! hand ramps).

use std::time::{Duration, Instant};

use workcell::Control;

use crate::carrier::CellTarget;
use crate::cli::transport::Transport;
use crate::master_side::SlaveEndpoint as _;
use crate::trainer::Trainer;

use super::commands::UiCommand;

/// How often the window's master publishes its status to the lab (`taskman lab`, 5 Hz).
const LAB_STATUS: Duration = Duration::from_millis(200);

/// The panel's own state.
#[derive(Debug, Clone)]
pub struct OutputUi {
    /// How a remote slave is reached.
    pub transport: Transport,
    /// The remote slave's address as typed (UDP).
    pub addr: String,
    /// The lab's name (Zenoh).
    pub lab: String,
    /// The cell (Zenoh).
    pub cell: String,
    /// The Zenoh endpoint to connect to, `tcp/HOST:PORT` (Zenoh).
    pub connect: String,
    /// The operator this window's master names on the lab (Zenoh).
    pub operator: String,
    /// Whether to take the cell over from its current master (Zenoh).
    pub take_over: bool,
    /// Why the last switch failed.
    pub error: Option<String>,
    /// The cell commanded now, when the output goes to one.
    pub commanding: Option<CellTarget>,
    /// The operator who took the commanded cell over, if one did.
    pub taken_over: Option<String>,
    /// Whether the commanded cell's slave is there (its liveliness token), where known.
    pub slave_alive: Option<bool>,
    next_status: Option<Instant>,
}

impl Default for OutputUi {
    fn default() -> Self {
        Self {
            transport: Transport::Udp,
            addr: "127.0.0.1:7700".into(),
            lab: "default".into(),
            cell: "cell1".into(),
            connect: "tcp/127.0.0.1:7447".into(),
            operator: "window".into(),
            take_over: false,
            error: None,
            commanding: None,
            taken_over: None,
            slave_alive: None,
            next_status: None,
        }
    }
}

impl OutputUi {
    /// The cell the Zenoh fields name.
    pub fn target(&self) -> CellTarget {
        CellTarget {
            lab: self.lab.trim().to_string(),
            connect: endpoints(&self.connect),
            cell: self.cell.trim().to_string(),
            operator: self.operator.trim().to_string(),
            take_over: self.take_over,
        }
    }

    /// After a switch was applied: which cell, if any, the output commands now.
    pub fn switched(&mut self, cmd: &UiCommand, result: Result<(), String>) {
        match (&result, cmd) {
            (Ok(()), UiCommand::ConnectCell(t)) => self.commanding = Some(t.clone()),
            (Ok(()), _) => self.commanding = None,
            (Err(_), _) => {}
        }
        if result.is_ok() {
            self.taken_over = None;
            self.slave_alive = None;
        }
        self.error = result.err();
    }
}

/// The endpoints of a comma- or space-separated list.
pub fn endpoints(text: &str) -> Vec<String> {
    text.split([',', ' '])
        .map(str::trim)
        .filter(|e| !e.is_empty())
        .map(str::to_string)
        .collect()
}

/// The logic step's part (never while drawing): what the remote slave's carrier knows (a
/// take-over, the slave's liveliness), and the window master's status on the lab (5 Hz) —
/// operator, state, sync, RTT, loss, as `taskman master` publishes it.
pub fn poll(st: &mut OutputUi, tr: &mut Trainer) {
    let Some(remote) = tr.remote_mut() else {
        return;
    };
    let carrier = remote.carrier();
    if !carrier.is_lab() {
        return;
    }
    st.slave_alive = carrier.peer_alive();
    if let Some(by) = carrier.taken_over() {
        st.taken_over = Some(by);
    }
    let now = Instant::now();
    if st.next_status.is_some_and(|t| now < t) {
        return;
    }
    st.next_status = Some(now + LAB_STATUS);
    let s = tr.link_stats();
    let json = serde_json::json!({
        "event": "lab",
        "operator": st.commanding.as_ref().map(|c| c.operator.clone()),
        "state": tr.master_state().label(),
        "sync": s.sync.is_in_sync(),
        "slave": s.sync.to_string(),
        "rtt_p50_ms": s.rtt_p50.map(|x| x * 1e3),
        "loss": s.loss,
        "source": "window",
    });
    if let (Ok(j), Some(remote)) = (serde_json::to_vec(&json), tr.remote()) {
        remote.publish_status(&j);
    }
}

/// Draws the panel; switches are queued as [`UiCommand::ConnectRemote`],
/// [`UiCommand::ConnectCell`] and [`UiCommand::LocalOnly`].
pub fn show(ui: &mut egui::Ui, tr: &Trainer, st: &mut OutputUi, out: &mut Vec<UiCommand>) {
    let control = tr.control();
    ui.horizontal(|ui| {
        ui.label("Control");
        for (c, label, hover) in [
            (
                Control::Task,
                "Task space",
                "TaskMan: the recognized tasks, executed by the adapter",
            ),
            (
                Control::Joint,
                "Joint space",
                "The paper's baseline: the glove's joint angles mapped directly onto the hand",
            ),
        ] {
            if ui
                .selectable_label(control == c, label)
                .on_hover_text(hover)
                .clicked()
                && control != c
            {
                out.push(UiCommand::SetControl(c));
            }
        }
        if tr.output_ramping() {
            ui.label("ramping");
        }
    });
    // A remote slave's control as its control ack reported it (a switch is asked over the
    // link and shown as switching until the slave acknowledges it).
    if let Some(remote) = tr.remote_control() {
        ui.label(format!("Remote slave: {remote}"));
    }
    match tr.remote() {
        None => {
            ui.label("Output: local simulated hand");
            transport_choice(ui, st);
            match st.transport {
                Transport::Udp => udp_fields(ui, st, out),
                Transport::Zenoh => zenoh_fields(ui, st, out),
            }
        }
        Some(r) => {
            let s = tr.link_stats();
            ui.label(format!(
                "Output: remote slave {} (the local hand mirrors it)",
                r.describe()
            ));
            let ms = |v: Option<f64>| v.map_or("–".into(), |v| format!("{:.2} ms", v * 1e3));
            ui.monospace(format!(
                "slave {}  rtt p50 {}  loss {:.0} %  acks {}{}",
                s.sync,
                ms(s.rtt_p50),
                s.loss * 100.0,
                s.acks,
                if s.slave_hold { "  HOLD" } else { "" }
            ));
            if let Some(c) = &st.commanding {
                ui.label(format!(
                    "Commanding cell {} of lab {} as operator {}.",
                    c.cell, c.lab, c.operator
                ));
            }
            if st.slave_alive == Some(false) {
                ui.colored_label(
                    super::panels::N_COLOR,
                    "The cell's slave went away (its liveliness token was withdrawn).",
                );
            }
            if let Some(by) = &st.taken_over {
                ui.colored_label(
                    super::panels::N_COLOR,
                    format!("Operator {by} took the cell over: this window no longer commands it."),
                );
            }
            if ui.button("Local only").clicked() {
                out.push(UiCommand::LocalOnly);
            }
        }
    }
    if let Some(e) = &st.error {
        ui.colored_label(egui::Color32::from_rgb(230, 110, 90), e);
    }
}

/// UDP or Zenoh (Zenoh only in a build with the feature; otherwise shown, disabled, saying so).
fn transport_choice(ui: &mut egui::Ui, st: &mut OutputUi) {
    ui.horizontal(|ui| {
        ui.label("Transport");
        ui.selectable_value(&mut st.transport, Transport::Udp, "UDP")
            .on_hover_text("Point to point: the slave's ADDR:PORT");
        let zenoh = ui
            .add_enabled(
                cfg!(feature = "zenoh"),
                egui::Button::selectable(st.transport == Transport::Zenoh, "Zenoh"),
            )
            .on_hover_text("The lab network: a cell of many (lab, cell, endpoint)")
            .on_disabled_hover_text(crate::carrier::NO_ZENOH);
        if zenoh.clicked() {
            st.transport = Transport::Zenoh;
        }
    });
    if !cfg!(feature = "zenoh") {
        ui.label("Zenoh: this build lacks the `zenoh` feature.");
    }
}

fn udp_fields(ui: &mut egui::Ui, st: &mut OutputUi, out: &mut Vec<UiCommand>) {
    ui.horizontal(|ui| {
        ui.label("Remote slave");
        ui.add(egui::TextEdit::singleline(&mut st.addr).desired_width(140.0))
            .on_hover_text("ADDR:PORT of `taskman slave --listen …`");
        if ui.button("Connect").clicked() {
            out.push(UiCommand::ConnectRemote(st.addr.trim().to_string()));
        }
    });
}

fn zenoh_fields(ui: &mut egui::Ui, st: &mut OutputUi, out: &mut Vec<UiCommand>) {
    egui::Grid::new("output zenoh")
        .num_columns(2)
        .show(ui, |ui| {
            for (label, field, hover) in [
                ("Lab", &mut st.lab, "every key starts taskman/<lab>/"),
                ("Cell", &mut st.cell, "the cell of `taskman slave --cell …`"),
                (
                    "Endpoint",
                    &mut st.connect,
                    "tcp/HOST:PORT of a peer or router (multicast scouting is off)",
                ),
                ("Operator", &mut st.operator, "the name the lab shows"),
            ] {
                ui.label(label);
                ui.add(egui::TextEdit::singleline(field).desired_width(160.0))
                    .on_hover_text(hover);
                ui.end_row();
            }
        });
    ui.horizontal(|ui| {
        ui.checkbox(&mut st.take_over, "Take over")
            .on_hover_text("replace the cell's current master (it sees the take-over and stops)");
        if ui.button("Connect cell").clicked() {
            out.push(UiCommand::ConnectCell(st.target()));
        }
    });
}

impl super::TrainerApp {
    /// The Output panel's state (tests and tools; the window goes through the panel).
    pub fn output_ui(&self) -> &OutputUi {
        &self.output_ui
    }

    /// The Output panel's state, mutably (its fields, as typed).
    pub fn output_ui_mut(&mut self) -> &mut OutputUi {
        &mut self.output_ui
    }
}
