//! The trainer window (eframe with the wgpu renderer): a 3D viewport with run/pause/step and
//! orbit/pan/zoom, the sensor traces, the score bars, the recognized gesture and Δx, the
//! master and slave state diagrams with sync status, and link statistics.
//!
//! The simulation and recognition advance only in [`TrainerApp::logic_step`] (eframe's
//! `App::logic`); [`TrainerApp::show`] draws and queues commands, nothing more, so the panels
//! can be driven headless (egui_kittest) with the same code.

pub mod commands;
mod frame_stats;
pub mod hand_panel;
pub mod input_panel;
#[cfg(feature = "zenoh")]
pub mod lab_panel;
pub mod output_panel;
pub mod panels;
mod screenshot;
pub mod states;
pub mod training_metrics;
pub mod training_panel;
pub mod viewport;

use std::path::PathBuf;
use std::time::Instant;

use crate::render::{Camera, Frame};
use crate::trainer::Trainer;

pub use commands::{HistoryState, UiCommand};
pub use frame_stats::{Adapter, FrameSplit, FrameStats};
pub use viewport::ViewportResources;

use screenshot::{Screenshot, save_screenshot};

/// What the left panel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Live traces and scores.
    Live,
    /// Training: lessons, scores, progress.
    Training,
}

/// The keyboard shortcuts, as shown in the window.
pub const SHORTCUTS: &str = "Keys: Space run/pause · S step · Esc standby/release · \
    R restart attempt · N next prompt";

/// The trainer window's state.
pub struct TrainerApp {
    trainer: Trainer,
    camera: Camera,
    home: Camera,
    running: bool,
    speed: f64,
    pending_steps: u32,
    has_gpu: bool,
    error: Option<String>,
    stats: FrameStats,
    exit_after: Option<usize>,
    screenshot: Option<Screenshot>,
    master_edges: Vec<(usize, usize)>,
    slave_edges: Vec<(usize, usize)>,
    mode: Mode,
    commands: Vec<UiCommand>,
    input_ui: input_panel::InputUi,
    hand_ui: hand_panel::HandUi,
    output_ui: output_panel::OutputUi,
    #[cfg(feature = "zenoh")]
    lab_ui: lab_panel::LabUi,
    training_ui: training_panel::TrainingUi,
    history: HistoryState,
    /// The wgpu adapter the window draws with, for the frame-time report.
    adapter: Option<Adapter>,
    /// Whether the panels leave their background to the frame's clear colour (eframe clears
    /// with the panel fill, see [`eframe::App::clear_color`]); off where nothing clears.
    cleared_background: bool,
    /// Window size in physical pixels, for the frame-time report.
    size_px: [u32; 2],
    /// Session time each frame advances by, instead of its wall time (s).
    frame_step: Option<f64>,
    /// The 3D view's render scale, where it renders (for the frame report).
    render_scale: Option<f32>,
}

impl TrainerApp {
    /// One recognition cycle: what "step" advances while paused (s).
    pub const STEP_S: f64 = 0.04;

    /// A window state around `trainer`; `has_gpu` says whether the wgpu render state (and
    /// [`ViewportResources`]) exists, else the viewport shows a placeholder.
    pub fn new(trainer: Trainer, has_gpu: bool) -> Self {
        Self {
            trainer,
            camera: Camera::default(),
            home: Camera::default(),
            running: true,
            speed: 1.0,
            pending_steps: 0,
            has_gpu,
            error: None,
            stats: FrameStats::default(),
            exit_after: None,
            screenshot: None,
            master_edges: states::master_edges(),
            slave_edges: states::slave_edges(),
            mode: Mode::Live,
            commands: Vec::new(),
            input_ui: input_panel::InputUi::default(),
            hand_ui: hand_panel::HandUi::default(),
            output_ui: output_panel::OutputUi::default(),
            #[cfg(feature = "zenoh")]
            lab_ui: lab_panel::LabUi::default(),
            training_ui: training_panel::TrainingUi::default(),
            history: HistoryState::new(HistoryState::default_path()),
            adapter: None,
            cleared_background: false,
            size_px: [0, 0],
            frame_step: None,
            render_scale: None,
        }
    }

    /// Advances the session by `seconds` per frame, whatever the frame's wall time (times the
    /// speed setting; the logic step caps it at 0.1 s, and `taskman window` refuses more).
    pub fn with_frame_step(mut self, seconds: f64) -> Self {
        self.frame_step = Some(seconds);
        self
    }

    /// Names the wgpu adapter in the frame-time report.
    pub fn with_adapter(mut self, adapter: Adapter) -> Self {
        self.adapter = Some(adapter);
        self
    }

    /// Says in the frame-time report at which scale the 3D view renders (what
    /// [`TrainerApp::install_gpu`] was given).
    pub fn with_render_scale(mut self, scale: f32) -> Self {
        self.render_scale = Some(scale);
        self
    }

    /// The frame-time report of `taskman window --frames N`, or `None` before any frame
    /// after the warm-up.
    pub fn frame_report(&self) -> Option<String> {
        let report = self.stats.report(self.adapter.as_ref(), self.size_px)?;
        Some(match self.render_scale {
            Some(s) if s < 1.0 => format!(
                "{report}; the 3D view rendered at {:.0} % of its width and height \
                 (--render-scale)",
                s * 100.0
            ),
            _ => report,
        })
    }

    /// Blocks until a task verification started in the Hand panel has finished (scripted
    /// runs and tests); the panel shows it on the next frame.
    pub fn wait_for_verification(&mut self) {
        self.hand_ui.wait_for_verification();
    }

    /// Keeps the training history in `path` (default: [`HistoryState::default_path`]).
    pub fn with_history(mut self, path: PathBuf) -> Self {
        self.history = HistoryState::new(path);
        self
    }

    /// Opens in `mode`.
    pub fn with_mode(mut self, mode: Mode) -> Self {
        self.mode = mode;
        self
    }

    /// The left panel's mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// The training history.
    pub fn history(&self) -> &HistoryState {
        &self.history
    }

    /// Queues a command, as the panels do (applied by the next logic step).
    pub fn send(&mut self, cmd: UiCommand) {
        self.commands.push(cmd);
    }

    /// The panels' own fields of the Training panel.
    pub fn training_ui_mut(&mut self) -> &mut training_panel::TrainingUi {
        &mut self.training_ui
    }

    /// The trainer, mutably (tests and tools; the window goes through commands).
    pub fn trainer_mut(&mut self) -> &mut Trainer {
        &mut self.trainer
    }

    /// Starts with `camera` (also what "Reset view" and a double click return to).
    pub fn with_camera(mut self, camera: Camera) -> Self {
        self.camera = camera;
        self.home = camera;
        self
    }

    /// Closes the window after `frames` frames (for measuring frame time and screenshots).
    pub fn exit_after(mut self, frames: Option<usize>) -> Self {
        self.exit_after = frames;
        self
    }

    /// Installs the viewport's GPU resources into eframe's wgpu render state; the 3D view
    /// renders at `scale` × its pixels (see [`viewport::RENDER_SCALES`]).
    pub fn install_gpu(rs: &egui_wgpu::RenderState, scale: f32) {
        let res = ViewportResources::new(&rs.device, rs.target_format, scale);
        rs.renderer.write().callback_resources.insert(res);
    }

    /// The trainer.
    pub fn trainer(&self) -> &Trainer {
        &self.trainer
    }

    /// Whether simulated time runs.
    pub fn is_running(&self) -> bool {
        self.running
    }

    /// Frame timing so far.
    pub fn frame_stats(&self) -> &FrameStats {
        &self.stats
    }

    /// The last error from the trainer (the run pauses on it).
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Runs or pauses.
    pub fn set_running(&mut self, on: bool) {
        self.running = on;
    }

    /// Queues one cycle step (applied by the next logic step; pauses the run).
    pub fn request_step(&mut self) {
        self.running = false;
        self.pending_steps += 1;
    }

    /// The logic step: advances the trainer by `wall_dt · speed` while running, or by the
    /// queued single steps while paused. `wall_dt` is clamped to 0..=0.1 s.
    pub fn logic_step(&mut self, wall_dt: f64) {
        for cmd in std::mem::take(&mut self.commands) {
            let result = match &cmd {
                // On the Lab panel's session, when it has one for that lab: one session.
                #[cfg(feature = "zenoh")]
                UiCommand::ConnectCell(t) => self.lab_ui.connect_cell(t, &mut self.trainer),
                _ => commands::apply(&cmd, &mut self.trainer, &mut self.history),
            };
            match cmd {
                UiCommand::OpenHand(_) => self.hand_ui.error = result.err(),
                UiCommand::ConnectRemote(_) | UiCommand::ConnectCell(_) | UiCommand::LocalOnly => {
                    self.output_ui.switched(&cmd, result);
                }
                _ => self.input_ui.error = result.err(),
            }
        }
        output_panel::poll(&mut self.output_ui, &mut self.trainer);
        #[cfg(feature = "zenoh")]
        self.lab_ui.step();
        let dt = if self.running {
            wall_dt.clamp(0.0, 0.1) * self.speed
        } else {
            let n = std::mem::take(&mut self.pending_steps);
            f64::from(n) * Self::STEP_S
        };
        if dt > 0.0 {
            // Steps of at most one second each (the trainer's limit).
            let mut left = dt;
            while left > 0.0 {
                let d = left.min(1.0);
                if let Err(e) = self.trainer.step(d) {
                    self.error = Some(e.to_string());
                    self.running = false;
                    break;
                }
                left -= d;
            }
        }
        self.history.record(&mut self.trainer);
    }

    /// Draws the whole window into `ui` and applies the user's commands (run/pause/step,
    /// speed, camera); never advances the simulation.
    pub fn show(&mut self, ui: &mut egui::Ui) {
        // Letter keys and Space go to a text field while one has focus.
        let typing = ui.ctx().egui_wants_keyboard_input();
        if !typing && ui.input(|i| i.key_pressed(egui::Key::Space)) {
            self.running = !self.running;
        }
        if !typing && ui.input(|i| i.key_pressed(egui::Key::Period) || i.key_pressed(egui::Key::S))
        {
            self.request_step();
        }
        if ui.input(|i| i.key_pressed(egui::Key::Escape)) {
            self.commands.push(UiCommand::Standby);
        }
        if !typing && ui.input(|i| i.key_pressed(egui::Key::R)) {
            self.commands.push(UiCommand::RestartAttempt);
        }
        if !typing && ui.input(|i| i.key_pressed(egui::Key::N)) {
            self.commands.push(UiCommand::SkipPrompt);
        }
        // Where the frame is cleared with the panel fill, the panels paint no background of
        // their own: a full-window fill of blended pixels less, which a software rasterizer
        // feels. Same pixels either way.
        let cleared = self.cleared_background;
        let panel_frame = |f: egui::Frame| {
            if cleared {
                f.fill(egui::Color32::TRANSPARENT)
            } else {
                f
            }
        };
        let side = panel_frame(egui::Frame::side_top_panel(ui.style()));
        egui::Panel::top("controls")
            .frame(side)
            .show(ui, |ui| self.controls(ui));
        egui::Panel::left("input")
            .frame(side)
            .default_size(400.0)
            .resizable(true)
            .show(ui, |ui| {
                // A scroll bar always shown: at 720 px the panel is taller than the window.
                egui::ScrollArea::vertical()
                    .id_salt("left panel")
                    .scroll_bar_visibility(egui::scroll_area::ScrollBarVisibility::AlwaysVisible)
                    .show(ui, |ui| self.left_panel(ui));
            });
        egui::Panel::right("state")
            .frame(side)
            .default_size(340.0)
            .resizable(true)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.right_panel(ui));
            });
        egui::CentralPanel::default()
            .frame(panel_frame(egui::Frame::central_panel(ui.style())))
            .show(ui, |ui| {
                let mut frame = self.trainer.sim().map_or_else(Frame::default, |sim| {
                    Frame::from_sim(sim, self.trainer.task_frame())
                });
                // Replaying a recording: its hand and object, translucent, over the live scene.
                if let (Some(sim), Some(crate::trainer::LiveInput::Recording(rec))) =
                    (self.trainer.sim(), self.trainer.input())
                    && let Some(ghost) = rec.1.ghost_at(rec.0.position())
                {
                    frame.ghost_over(sim, &ghost);
                }
                // Observing a cell of the lab: its hand, translucent, over the live scene.
                #[cfg(feature = "zenoh")]
                if let (Some(sim), Some(ghost)) = (self.trainer.sim(), self.lab_ui.ghost()) {
                    frame.ghost_over(sim, &ghost);
                }
                viewport::show(ui, &mut self.camera, self.home, frame, self.has_gpu);
            });
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let label = if self.running { "Pause" } else { "Run" };
            if ui.button(label).on_hover_text("Space").clicked() {
                self.running = !self.running;
            }
            if ui
                .button("Step")
                .on_hover_text("S: one 40 ms cycle")
                .clicked()
            {
                self.request_step();
            }
            ui.add(
                egui::Slider::new(&mut self.speed, 0.1..=4.0)
                    .text("speed")
                    .logarithmic(true),
            );
            if ui.button("Reset view").clicked() {
                self.camera = self.home;
            }
            if ui
                .button("Standby")
                .on_hover_text("Esc: standby/release now")
                .clicked()
            {
                self.commands.push(UiCommand::Standby);
            }
            if ui
                .button("Re-place object")
                .on_hover_text("put the object back on its tray at the grasp site (counted)")
                .clicked()
            {
                self.commands.push(UiCommand::ReplaceObject);
            }
            ui.separator();
            ui.selectable_value(&mut self.mode, Mode::Live, "Live");
            ui.selectable_value(&mut self.mode, Mode::Training, "Training");
            ui.separator();
            ui.monospace(format!(
                "t = {:7.2} s   physics {:7.2} s",
                self.trainer.time(),
                self.trainer.sim_time()
            ));
            if let Some(e) = &self.error {
                ui.colored_label(egui::Color32::from_rgb(240, 90, 80), format!("error: {e}"));
            }
        });
        ui.horizontal_wrapped(|ui| {
            ui.colored_label(
                egui::Color32::from_rgb(230, 190, 90),
                self.trainer.adapter_status(),
            );
            ui.separator();
            let dropped = self.trainer.object_status().is_some_and(|o| o.dropped);
            let color = if dropped {
                panels::N_COLOR
            } else {
                egui::Color32::from_rgb(200, 200, 210)
            };
            ui.colored_label(color, self.trainer.object_line());
        });
        ui.label(egui::RichText::new(SHORTCUTS).size(13.0));
    }

    fn left_panel(&mut self, ui: &mut egui::Ui) {
        let tr = &self.trainer;
        ui.heading("Input");
        input_panel::show(ui, tr, &mut self.input_ui, &mut self.commands);
        ui.separator();
        egui::CollapsingHeader::new(egui::RichText::new("Hand").heading())
            .default_open(false)
            .show(ui, |ui| {
                hand_panel::show(ui, tr, &mut self.hand_ui, &mut self.commands);
            });
        ui.separator();
        if self.mode == Mode::Training {
            ui.heading("Training");
            training_panel::show(
                ui,
                tr,
                &mut self.training_ui,
                &self.history,
                &mut self.commands,
            );
            ui.separator();
        }
        panels::traces(ui, tr);
        ui.separator();
        panels::scores(ui, tr);
    }

    fn right_panel(&mut self, ui: &mut egui::Ui) {
        let tr = &self.trainer;
        ui.heading("Recognition");
        panels::recognition(ui, tr);
        ui.separator();
        let master = tr.master_state();
        ui.heading(format!("Master  {}", master.label()));
        states::draw(
            ui,
            &states::MASTER_NODES,
            &self.master_edges,
            states::master_node(master),
            egui::Color32::from_rgb(250, 200, 60),
        );
        let slave = tr.slave_state();
        ui.heading(format!("Slave  {}", slave.label()));
        states::draw(
            ui,
            &states::SLAVE_NODES,
            &self.slave_edges,
            states::slave_node(slave),
            egui::Color32::from_rgb(120, 200, 250),
        );
        let sync = tr.sync();
        let color = if sync.is_in_sync() {
            panels::P_COLOR
        } else {
            panels::N_COLOR
        };
        ui.horizontal(|ui| {
            ui.label("Slave:");
            ui.colored_label(color, sync.to_string());
        });
        if let Some(held) = tr.inherited_grasp() {
            ui.colored_label(
                panels::N_COLOR,
                format!(
                    "the slave holds {} from another session: it keeps holding until you release it (Standby)",
                    held.label()
                ),
            );
        }
        ui.separator();
        ui.heading("Link");
        panels::link(ui, tr);
        output_panel::show(ui, tr, &mut self.output_ui, &mut self.commands);
        #[cfg(feature = "zenoh")]
        egui::CollapsingHeader::new(egui::RichText::new("Lab").heading())
            .default_open(false)
            .show(ui, |ui| {
                let commanding = self.output_ui.commanding.as_ref();
                lab_panel::show(ui, &mut self.lab_ui, commanding, &mut self.commands);
            });
    }
}

impl eframe::App for TrainerApp {
    fn logic(&mut self, ctx: &egui::Context, frame: &mut eframe::Frame) {
        self.stats.tick(frame.info().cpu_usage);
        let size = ctx.content_rect().size() * ctx.pixels_per_point();
        self.size_px = [size.x.round() as u32, size.y.round() as u32];
        let dt = self
            .frame_step
            .unwrap_or_else(|| ctx.input(|i| f64::from(i.unstable_dt)));
        let started = Instant::now();
        self.logic_step(dt);
        self.stats.record_logic(started.elapsed().as_secs_f64());
        let frames = self.stats.frames();
        if let Some(shot) = &mut self.screenshot {
            if !shot.requested && frames >= shot.at_frame {
                shot.requested = true;
                let (path, done) = (shot.path.clone(), shot.done.clone());
                ctx.send_viewport_cmd(egui::ViewportCommand::Screenshot(
                    egui::ScreenshotCallback::new(move |img| {
                        let r = save_screenshot(&img, &path).map_err(|e| e.to_string());
                        if let Ok(mut d) = done.lock() {
                            *d = Some(r);
                        }
                    }),
                ));
            }
            let finished = shot.done.lock().ok().and_then(|mut d| d.take());
            if let Some(r) = finished {
                match r {
                    Ok(()) => eprintln!("taskman: saved {}", shot.path.display()),
                    Err(e) => eprintln!("taskman: screenshot failed: {e}"),
                }
                ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            }
        } else if self.exit_after.is_some_and(|n| frames >= n) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        // Keep animating while the simulation runs (or a measured/screenshot run is pending);
        // paused, egui repaints on input only.
        if self.running || self.exit_after.is_some() || self.screenshot.is_some() {
            ctx.request_repaint();
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        // The panels' background (they paint none of their own in the window, see `show`).
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.cleared_background = true;
        self.show(ui);
    }

    fn on_exit(&mut self) {
        if let Some(report) = self.frame_report() {
            eprintln!("taskman: {report}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn logic_step_runs_pauses_and_steps() -> crate::Result<()> {
        let tr = Trainer::new(crate::trainer::TrainerConfig::default())?;
        let mut app = TrainerApp::new(tr, false);
        app.logic_step(0.05);
        assert!((app.trainer().time() - 0.05).abs() < 1e-9);
        app.logic_step(5.0); // clamped to 0.1 s
        assert!((app.trainer().time() - 0.15).abs() < 1e-9);
        app.request_step();
        assert!(!app.is_running());
        app.logic_step(0.05);
        assert!((app.trainer().time() - 0.19).abs() < 1e-9);
        app.logic_step(0.05); // paused, nothing queued
        assert!((app.trainer().time() - 0.19).abs() < 1e-9);
        Ok(())
    }
}
