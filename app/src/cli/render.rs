//! `taskman render`: the 3D scene (hand, object, task frame) rendered off-screen with wgpu —
//! no window, no display — and written as a PNG.

use std::path::PathBuf;

use anyhow::Context;
use workcell::{Workcell, WorkcellConfig};

use super::args::{HandArgs, ObjectArgs};
use crate::render::{Camera, Frame, Offscreen};

/// Arguments of `taskman render`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The hand.
    #[command(flatten)]
    pub hand: HandArgs,
    /// The object.
    #[command(flatten)]
    pub object: ObjectArgs,
    /// Image width (pixels).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height (pixels).
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Simulated seconds to let the hand settle under impedance control before rendering.
    #[arg(long, default_value_t = 0.0)]
    pub settle: f64,
    /// Camera azimuth about the world z axis (degrees; 0 looks from +x).
    #[arg(long)]
    pub yaw: Option<f32>,
    /// Camera elevation (degrees).
    #[arg(long)]
    pub pitch: Option<f32>,
    /// Camera distance from its target (m).
    #[arg(long)]
    pub distance: Option<f32>,
    /// Render this many times and report the mean time per render (read-back included).
    #[arg(long, default_value_t = 1)]
    pub repeat: u32,
    /// Output PNG (written atomically).
    #[arg(long)]
    pub out: PathBuf,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if !(args.settle.is_finite() && (0.0..=60.0).contains(&args.settle)) {
        anyhow::bail!("--settle {} outside 0..=60 s", args.settle);
    }
    let mut cell = Workcell::new(WorkcellConfig {
        object: args.object.object,
        ..args.hand.workcell()
    })
    .with_context(|| args.hand.context())?;
    let Some(sim) = cell.sim_mut() else {
        anyhow::bail!("{}: no simulation to render", args.hand.context());
    };
    sim.step_n((args.settle / 0.001).round() as usize, 0.001);
    let Some(sim) = cell.sim() else {
        anyhow::bail!("{}: no simulation to render", args.hand.context());
    };
    let frame = Frame::from_sim(sim, cell.site());
    let camera = if args.hand.is_builtin() {
        Camera::default()
    } else {
        frame.bounds().map_or_else(Camera::default, |(lo, hi)| {
            Camera::default().framing(lo, hi)
        })
    };
    let mut camera = camera;
    if let Some(y) = args.yaw {
        camera.yaw = y.to_radians();
    }
    if let Some(p) = args.pitch {
        camera.pitch = p.to_radians().clamp(-Camera::MAX_PITCH, Camera::MAX_PITCH);
    }
    if let Some(d) = args.distance {
        let (lo, hi) = Camera::DISTANCE_RANGE;
        if !(d.is_finite() && (lo..=hi).contains(&d)) {
            anyhow::bail!("--distance {d} outside {lo}..={hi} m");
        }
        camera.distance = d;
    }
    let mut gpu = Offscreen::new().context(
        "off-screen rendering needs a wgpu adapter: a GPU driver, or Mesa's software Vulkan \
         (Debian/Ubuntu: mesa-vulkan-drivers; then WGPU_BACKEND=vulkan)",
    )?;
    let started = std::time::Instant::now();
    let mut image = gpu.render(&frame, &camera, args.width, args.height)?;
    let first = started.elapsed();
    let repeat = args.repeat.clamp(1, 10_000);
    let started = std::time::Instant::now();
    for _ in 1..repeat {
        image = gpu.render(&frame, &camera, args.width, args.height)?;
    }
    if repeat > 1 {
        println!(
            "{} renders: {:.2} ms each after the first ({:.1} ms)",
            repeat - 1,
            started.elapsed().as_secs_f64() * 1e3 / f64::from(repeat - 1),
            first.as_secs_f64() * 1e3
        );
    }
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
