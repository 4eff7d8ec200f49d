//! Saves a screenshot of the trainer window in Training mode, mid-lesson, with a progress chart
//! from two earlier sessions — the README's `docs/training.png`:
//!
//! ```sh
//! WGPU_BACKEND=vulkan cargo run -p taskman --example training_screenshot -- docs/training.png
//! ```
//!
//! Optional arguments after the file: frames before the screenshot (default 40; the frame time
//! is printed on exit), window width and height (default 1280 880). The history goes to a
//! temporary database; nothing of the user's is touched.

use std::path::PathBuf;

use anyhow::Context;
use taskman::trainer::{Trainer, TrainerConfig};
use taskman::ui::{Mode, TrainerApp, UiCommand};

const OPERATOR: &str = "Ada";

fn lesson(app: &mut TrainerApp, id: &str, seconds: f64) {
    app.send(UiCommand::StartLesson {
        lesson: id.into(),
        operator: OPERATOR.into(),
        demonstrate: true,
    });
    for _ in 0..(seconds / 0.05) as usize {
        app.logic_step(0.05);
        if app.trainer().training().is_some_and(|t| t.is_finished()) {
            break;
        }
    }
}

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let out = PathBuf::from(args.get(1).map_or("docs/training.png", String::as_str));
    // Optional: frames before the screenshot (the frame time is printed on exit), size.
    let frames: usize = args.get(2).and_then(|a| a.parse().ok()).unwrap_or(40);
    let width: f32 = args.get(3).and_then(|a| a.parse().ok()).unwrap_or(1280.0);
    let height: f32 = args.get(4).and_then(|a| a.parse().ok()).unwrap_or(880.0);
    let db = std::env::temp_dir().join(format!("taskman-shot-{}.sqlite", std::process::id()));
    // Two earlier sessions, headless, for the progress chart.
    {
        let mut app = TrainerApp::new(Trainer::new(TrainerConfig::default())?, false)
            .with_history(db.clone());
        app.send(UiCommand::UseSynthetic(3));
        lesson(&mut app, "formations", 30.0);
        lesson(&mut app, "grasps", 60.0);
        app.send(UiCommand::StopLesson);
        app.logic_step(0.05);
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("TaskMan Studio — training")
            .with_inner_size([width, height]),
        renderer: eframe::Renderer::Wgpu,
        ..Default::default()
    };
    let mut options = options;
    options.wgpu_options.surface.present_mode = wgpu::PresentMode::AutoNoVsync;
    let (db2, out2) = (db.clone(), out.clone());
    eframe::run_native(
        "taskman-training",
        options,
        Box::new(move |cc| {
            let has_gpu = match cc.wgpu_render_state.as_ref() {
                Some(rs) => {
                    TrainerApp::install_gpu(rs, 1.0);
                    true
                }
                None => false,
            };
            let mut app = TrainerApp::new(Trainer::new(TrainerConfig::default())?, has_gpu)
                .with_history(db2)
                .with_mode(Mode::Training)
                .screenshot(out2, frames);
            app.send(UiCommand::UseSynthetic(3));
            app.training_ui_mut().operator = OPERATOR.into();
            app.training_ui_mut().lesson = 3;
            lesson(&mut app, "manip3", 13.0);
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| anyhow::anyhow!("{e}"))
    .context("opening the window")?;
    let _ = std::fs::remove_file(&db);
    for ext in ["-wal", "-shm"] {
        let mut p = db.clone().into_os_string();
        p.push(ext);
        let _ = std::fs::remove_file(p);
    }
    println!("saved {}", out.display());
    Ok(())
}
