//! `taskman render`: the 3D scene (hand, object, task frame) rendered off-screen with wgpu —
//! no window, no display — and written as a PNG.

use std::path::PathBuf;

use crate::render::{Camera, Frame, Offscreen};
use crate::trainer::{self, ObjectKind};
use anyhow::Context;
use engine::urdf::LoadOptions;

/// Arguments of `taskman render`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The hand: `builtin:dlr_hit_hand` or a URDF file.
    #[arg(long, default_value = "builtin:dlr_hit_hand")]
    pub hand: String,
    /// The object in front of the hand: box, sphere, cylinder or none.
    #[arg(long, default_value = "box")]
    pub object: String,
    /// Image width (pixels).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height (pixels).
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Simulated seconds to let the hand settle under impedance control before rendering.
    #[arg(long, default_value_t = 0.0)]
    pub settle: f64,
    /// Output PNG (written atomically).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let object: ObjectKind = args.object.parse()?;
    if !(args.settle.is_finite() && (0.0..=60.0).contains(&args.settle)) {
        anyhow::bail!("--settle {} outside 0..=60 s", args.settle);
    }
    let model = engine::builtin::load_hand(&args.hand, &LoadOptions::default())
        .with_context(|| format!("loading hand {}", args.hand))?;
    let (mut sim, _) = trainer::build_sim(&model, object)?;
    sim.step_n((args.settle / 0.001).round() as usize, 0.001);
    let task_frame = (object != ObjectKind::None).then(|| {
        engine::Pose::from_translation(engine::Vec3::from_array(trainer::OBJECT_POSITION))
    });
    let frame = Frame::from_sim(&sim, task_frame);
    let camera = if args.hand == "builtin:dlr_hit_hand" {
        Camera::default()
    } else {
        frame.bounds().map_or_else(Camera::default, |(lo, hi)| {
            Camera::default().framing(lo, hi)
        })
    };
    let mut gpu = Offscreen::new().context(
        "off-screen rendering needs a wgpu adapter: a GPU driver, or Mesa's software Vulkan \
         (Debian/Ubuntu: mesa-vulkan-drivers; then WGPU_BACKEND=vulkan)",
    )?;
    let image = gpu.render(&frame, &camera, args.width, args.height)?;
    image.write_png(&args.out)?;
    println!(
        "wrote {} ({}×{}, {} instances, {})",
        args.out.display(),
        image.width,
        image.height,
        frame.items.len(),
        gpu.adapter_description()
    );
    Ok(())
}
