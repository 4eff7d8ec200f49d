//! `taskman` / `taskman window`: the trainer window on the built-in DLR/HIT Hand II with the
//! synthetic operator as input and the simulated hand as output.

use std::path::Path;

use anyhow::Context;

use super::args::{HandArgs, ObjectArgs};
use crate::render::{Camera, Frame};
use crate::trainer::{Trainer, TrainerConfig};
use crate::ui::TrainerApp;

/// Arguments of `taskman window`.
#[derive(Debug, Clone, clap::Args)]
pub struct Args {
    /// The hand.
    #[command(flatten)]
    pub hand: HandArgs,
    /// Synthetic operator seed.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// The object.
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Window width (logical pixels).
    #[arg(long, default_value_t = 1280.0)]
    pub width: f32,
    /// Window height (logical pixels).
    #[arg(long, default_value_t = 720.0)]
    pub height: f32,
    /// Close after this many frames and print the frame time (median, p95, mean), where a
    /// frame goes (UI CPU, logic step, GPU submit/present) and the adapter (said when it is a
    /// CPU device); runs without vsync so the number is the renderer's, not the display's.
    #[arg(long)]
    pub frames: Option<usize>,
    /// Save a screenshot of the window to this PNG after `--frames` frames (default 90),
    /// then close.
    #[arg(long)]
    pub screenshot: Option<std::path::PathBuf>,
    /// Advance the session by exactly this much time (s, 0.001–0.1: the logic step's cap) per frame instead of by the
    /// frame's wall time: frame N then shows the same moment of the session on any renderer
    /// (reproducible screenshots).
    #[arg(long, value_name = "SECONDS")]
    pub frame_step: Option<f64>,
    /// Leave the 3D view out (panels only; for very slow software renderers).
    #[arg(long)]
    pub no_3d: bool,
    /// Render the 3D view at this fraction of its pixels' width and height (0.25–1, filtered
    /// up to its size); default 0.5 on a CPU device (a software rasterizer), else 1.
    #[arg(long, value_name = "SCALE", value_parser = parse_render_scale)]
    pub render_scale: Option<f32>,
    /// Open in Training mode.
    #[arg(long)]
    pub training: bool,
    /// The training history's SQLite file (default `$TASKMAN_HISTORY`, else
    /// `~/.local/share/taskman/history.sqlite`).
    #[arg(long)]
    pub history: Option<std::path::PathBuf>,
}

impl Default for Args {
    fn default() -> Self {
        Self {
            hand: HandArgs::default(),
            seed: 1,
            object: ObjectArgs::default(),
            width: 1280.0,
            height: 720.0,
            frames: None,
            screenshot: None,
            frame_step: None,
            no_3d: false,
            render_scale: None,
            training: false,
            history: None,
        }
    }
}

/// `--render-scale`: a number in [`crate::ui::viewport::RENDER_SCALES`].
fn parse_render_scale(text: &str) -> Result<f32, String> {
    let range = crate::ui::viewport::RENDER_SCALES;
    match text.trim().parse::<f32>() {
        Ok(v) if range.contains(&v) => Ok(v),
        Ok(v) => Err(format!(
            "{v} is outside {}–{} (a fraction of the 3D view's width and height)",
            range.start(),
            range.end()
        )),
        Err(_) => Err(format!("`{text}` is not a number")),
    }
}

/// Whether a display server is reachable through the environment (X11 or Wayland).
fn display_available() -> bool {
    ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()))
}

const NO_DISPLAY_HINT: &str = "the trainer window needs a display (DISPLAY or WAYLAND_DISPLAY \
    is unset); run `taskman demo` for the terminal demo, or `taskman render --out scene.png` \
    for an off-screen image";

/// Why a screenshot cannot be written to `path`, before the window opens: its folder is
/// missing or not a folder, or the path is a folder.
fn screenshot_target_problem(path: &Path) -> Option<String> {
    if path.is_dir() {
        return Some(format!("{} is a folder, not a PNG file", path.display()));
    }
    let folder = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match std::fs::metadata(folder) {
        Ok(m) if m.is_dir() => None,
        Ok(_) => Some(format!("{} is not a folder", folder.display())),
        Err(e) => Some(format!("its folder {}: {e}", folder.display())),
    }
}

/// Runs the subcommand; fails when a `--screenshot` was asked for and not written.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if let Some(path) = &args.screenshot
        && let Some(why) = screenshot_target_problem(path)
    {
        anyhow::bail!(
            "--screenshot {}: cannot save the screenshot there: {why}",
            path.display()
        );
    }
    if !display_available() {
        anyhow::bail!(NO_DISPLAY_HINT);
    }
    // Before the renderer starts: a software rasterizer's per-frame buffers stay in the heap.
    super::malloc_tuning::keep_large_blocks();
    if let Some(s) = args.frame_step
        && !(s.is_finite() && (0.001..=0.1).contains(&s))
    {
        anyhow::bail!(
            "--frame-step {s}: a frame may advance the session by 0.001 to 0.1 s (the logic step's cap)"
        );
    }
    let object = args.object.object;
    if !(args.width.is_finite()
        && args.height.is_finite()
        && args.width >= 320.0
        && args.height >= 240.0)
    {
        anyhow::bail!("window size {}×{} below 320×240", args.width, args.height);
    }
    let trainer = Trainer::with_hand(
        &args.hand.hand,
        TrainerConfig {
            seed: args.seed,
            object,
            hand_toml: args.hand.hand_toml.clone(),
            ..TrainerConfig::default()
        },
    )
    .with_context(|| format!("starting the trainer on {}", args.hand.context()))?;
    // The default camera suits the built-in hand; frame any other.
    let camera = if args.hand.is_builtin() {
        Camera::default()
    } else {
        trainer
            .sim()
            .and_then(|sim| Frame::from_sim(sim, None).bounds())
            .map_or_else(Camera::default, |(lo, hi)| {
                Camera::default().framing(lo, hi)
            })
    };
    let mut options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("TaskMan Studio — trainer")
            .with_inner_size([args.width, args.height]),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    if args.frames.is_some() {
        options.wgpu_options.surface.present_mode = wgpu::PresentMode::AutoNoVsync;
    }
    let frames = args.frames;
    let screenshot = args.screenshot.clone();
    let no_3d = args.no_3d;
    let asked_scale = args.render_scale;
    let frame_step = args.frame_step;
    let training = args.training;
    let history = args.history.clone();
    // A file older than this was not written by this window (with slack for file systems
    // that keep coarse modification times).
    let started = std::time::SystemTime::now()
        .checked_sub(std::time::Duration::from_secs(2))
        .unwrap_or(std::time::UNIX_EPOCH);
    eframe::run_native(
        "taskman",
        options,
        Box::new(move |cc| {
            let mut render_scale = None;
            let has_gpu = match cc.wgpu_render_state.as_ref() {
                Some(rs) if !no_3d => {
                    let cpu = rs.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
                    let scale = asked_scale
                        .unwrap_or_else(|| crate::ui::viewport::default_render_scale(cpu));
                    TrainerApp::install_gpu(rs, scale);
                    render_scale = Some(scale);
                    true
                }
                _ => false,
            };
            let mut app = TrainerApp::new(trainer, has_gpu)
                .with_camera(camera)
                .exit_after(frames);
            if let Some(rs) = cc.wgpu_render_state.as_ref() {
                app = app.with_adapter(crate::ui::Adapter::new(&rs.adapter.get_info()));
            }
            if let Some(s) = frame_step {
                app = app.with_frame_step(s);
            }
            if let Some(s) = render_scale {
                app = app.with_render_scale(s);
            }
            if training {
                app = app.with_mode(crate::ui::Mode::Training);
            }
            if let Some(path) = history {
                app = app.with_history(path);
            }
            if let Some(path) = screenshot {
                app = app.screenshot(path, frames.unwrap_or(90));
            }
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("{e}"))
    .context("opening the trainer window (try `taskman demo` for the terminal demo)")?;
    // The window reports a failed save on standard error; the exit status says it too.
    if let Some(path) = &args.screenshot {
        let written = std::fs::metadata(path)
            .and_then(|m| m.modified())
            .is_ok_and(|t| t >= started);
        if !written {
            anyhow::bail!("--screenshot {}: no screenshot was saved", path.display());
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_render_scale_is_a_fraction_from_a_quarter_to_one() {
        assert_eq!(parse_render_scale("0.5"), Ok(0.5));
        assert_eq!(parse_render_scale(" 1 "), Ok(1.0));
        assert_eq!(parse_render_scale("0.25"), Ok(0.25));
        for bad in ["0.2", "1.5", "-1", "NaN", "inf"] {
            let e = parse_render_scale(bad).expect_err(bad);
            assert!(e.contains("outside 0.25–1"), "{bad}: {e}");
        }
        let e = parse_render_scale("half").expect_err("half");
        assert_eq!(e, "`half` is not a number");
        assert_eq!(crate::ui::viewport::default_render_scale(true), 0.5);
        assert_eq!(crate::ui::viewport::default_render_scale(false), 1.0);
    }
}
