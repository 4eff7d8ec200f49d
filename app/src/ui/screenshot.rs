//! A screenshot the window saves at a given frame (`taskman window --screenshot`).

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// A pending screenshot request.
pub(super) struct Screenshot {
    pub(super) path: PathBuf,
    pub(super) at_frame: usize,
    pub(super) requested: bool,
    pub(super) done: Arc<Mutex<Option<Result<(), String>>>>,
}

/// Writes egui's screenshot as a PNG (atomically).
pub(super) fn save_screenshot(img: &egui::ColorImage, path: &std::path::Path) -> crate::Result<()> {
    let [w, h] = img.size;
    let rgba = crate::render::RgbaImage {
        width: w as u32,
        height: h as u32,
        pixels: img.pixels.iter().flat_map(|c| c.to_array()).collect(),
    };
    rgba.write_png(path)
}

impl super::TrainerApp {
    /// Saves a screenshot of the window to `path` (PNG) at frame `at_frame`, then closes.
    pub fn screenshot(mut self, path: PathBuf, at_frame: usize) -> Self {
        self.screenshot = Some(Screenshot {
            path,
            at_frame,
            requested: false,
            done: Arc::new(Mutex::new(None)),
        });
        self
    }
}
