#![allow(clippy::unwrap_used, clippy::expect_used)]
//! Off-screen rendering of the built-in hand with wgpu: the image is not blank, the hand is
//! where the camera looks, and two renders agree. Without a wgpu adapter the test says it is
//! skipped and why — unless `TASKMAN_REQUIRE_GPU=1`, then it fails (CI installs Mesa's
//! software Vulkan and sets it).

use taskman::render::{Camera, Frame, Offscreen, RgbaImage};
use workcell::{ObjectKind, Workcell, WorkcellConfig};

const W: u32 = 320;
const H: u32 = 240;

fn require_gpu() -> bool {
    std::env::var("TASKMAN_REQUIRE_GPU").is_ok_and(|v| v == "1")
}

/// The off-screen renderer, or `None` (skip) when there is no adapter and none is required.
fn offscreen() -> Option<Offscreen> {
    match Offscreen::new() {
        Ok(o) => {
            eprintln!("rendering with {}", o.adapter_description());
            Some(o)
        }
        Err(e) if !require_gpu() => {
            eprintln!(
                "skipped: {e} (install a GPU driver or Mesa's software Vulkan, e.g. \
                 mesa-vulkan-drivers; set TASKMAN_REQUIRE_GPU=1 to make this a failure)"
            );
            None
        }
        Err(e) => panic!("TASKMAN_REQUIRE_GPU=1 but no wgpu adapter: {e}"),
    }
}

/// The workcell's scene of `hand` with `object` (on its tray, the floor below).
fn scene_of(hand: &str, object: ObjectKind) -> Frame {
    let cell = Workcell::new(WorkcellConfig {
        hand: hand.into(),
        object,
        ..WorkcellConfig::default()
    })
    .unwrap();
    Frame::from_sim(cell.sim().unwrap(), None)
}

fn scene(object: ObjectKind) -> Frame {
    scene_of(engine::builtin::DEFAULT_HAND, object)
}

fn diff(a: &RgbaImage, b: &RgbaImage) -> (u8, usize) {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let mut max = 0u8;
    let mut differing = 0;
    for (p, q) in a.pixels.chunks(4).zip(b.pixels.chunks(4)) {
        let d = p
            .iter()
            .zip(q)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        max = max.max(d);
        differing += usize::from(d > 8);
    }
    (max, differing)
}

fn is_background(p: [u8; 4], bg: [u8; 4]) -> bool {
    p.iter().zip(bg).all(|(a, b)| a.abs_diff(b) <= 3)
}

#[test]
fn renders_the_builtin_hand() {
    let Some(mut gpu) = offscreen() else { return };
    let frame = scene(ObjectKind::None);
    let camera = Camera::default();
    let a = gpu.render(&frame, &camera, W, H).unwrap();
    assert_eq!(a.pixels.len(), (W * H * 4) as usize);

    // Not blank: the corner is background; a good share of pixels is not.
    let bg = a.pixel(0, 0).unwrap();
    let empty = Frame {
        background: frame.background,
        ..Frame::default()
    };
    let blank = gpu.render(&empty, &camera, W, H).unwrap();
    assert_eq!(
        blank.pixel(W / 2, H / 2),
        Some(bg),
        "background colour is uniform"
    );
    let covered = a
        .pixels
        .chunks(4)
        .filter(|p| !is_background([p[0], p[1], p[2], p[3]], bg))
        .count();
    let share = covered as f64 / f64::from(W * H);
    assert!(
        (0.03..0.8).contains(&share),
        "hand covers {:.1} % of the image",
        share * 100.0
    );

    // The hand is where the camera looks: the middle of the image has hand pixels, the
    // border (an eighth of the size) has almost none.
    let (mut centre, mut border) = (0, 0);
    for y in 0..H {
        for x in 0..W {
            let hit = usize::from(!is_background(a.pixel(x, y).unwrap(), bg));
            if (W / 4..W * 3 / 4).contains(&x) && (H / 4..H * 3 / 4).contains(&y) {
                centre += hit;
            } else if !(W / 8..W * 7 / 8).contains(&x) || !(H / 16..H * 15 / 16).contains(&y) {
                border += hit;
            }
        }
    }
    let centre_share = centre as f64 / f64::from(W * H / 4);
    assert!(
        centre_share > 0.15,
        "middle of the image {:.1} % hand",
        centre_share * 100.0
    );
    assert!(
        border < (W * H / 100) as usize,
        "{border} hand pixels at the border"
    );

    // Stable: a second render agrees within a tolerance.
    let b = gpu.render(&frame, &camera, W, H).unwrap();
    let (max, differing) = diff(&a, &b);
    assert!(
        differing <= (W * H / 1000) as usize,
        "{differing} pixels differ (max {max})"
    );

    // The object adds pixels; turning the camera changes the image.
    let with_box = gpu.render(&scene(ObjectKind::Box), &camera, W, H).unwrap();
    assert!(diff(&a, &with_box).1 > 50, "the box is visible");
    let mut turned = camera;
    turned.orbit(300.0, 0.0);
    let c = gpu.render(&frame, &turned, W, H).unwrap();
    assert!(diff(&a, &c).1 > 500, "orbiting changes the view");
}

#[test]
fn writes_a_png_atomically() {
    let Some(mut gpu) = offscreen() else { return };
    let img = gpu
        .render(&scene(ObjectKind::Box), &Camera::default(), 64, 48)
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("hand.png");
    img.write_png(&path).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "no temporary file left: {names:?}");
    assert!(
        gpu.render(&Frame::default(), &Camera::default(), 0, 10)
            .is_err()
    );
}

/// The hand corpus (`$TASKMAN_HAND_CORPUS`, relative to the workspace root), if set.
fn corpus() -> Option<std::path::PathBuf> {
    let p = std::path::PathBuf::from(std::env::var_os("TASKMAN_HAND_CORPUS")?);
    Some(if p.is_absolute() {
        p
    } else {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(p)
    })
}

#[test]
fn renders_a_mesh_hand_framed() {
    let Some(dir) = corpus() else {
        eprintln!("skipped: TASKMAN_HAND_CORPUS is unset (CI: ../shared/hands)");
        return;
    };
    let Some(mut gpu) = offscreen() else { return };
    let path = dir.join("schunk_svh_hand/schunk_svh_hand_left.urdf");
    let frame = scene_of(&path.to_string_lossy(), ObjectKind::None);
    let (lo, hi) = frame.bounds().unwrap();
    let camera = Camera::default().framing(lo, hi);
    let img = gpu.render(&frame, &camera, W, H).unwrap();
    let bg = img.pixel(0, 0).unwrap();
    let covered = img
        .pixels
        .chunks(4)
        .filter(|p| !is_background([p[0], p[1], p[2], p[3]], bg))
        .count();
    let share = covered as f64 / f64::from(W * H);
    assert!(
        (0.03..0.9).contains(&share),
        "mesh hand covers {:.1} %",
        share * 100.0
    );
    let centre = img.pixel(W / 2, H / 2).unwrap();
    let mid_row_hits = (0..W)
        .filter(|&x| !is_background(img.pixel(x, H / 2).unwrap(), bg))
        .count();
    assert!(
        mid_row_hits > 5,
        "centre row empty (centre pixel {centre:?})"
    );
}

/// Mean sRGB luminance (0–255) of a pixel.
fn luma(p: [u8; 4]) -> f64 {
    0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
}

#[test]
fn a_black_hand_stands_out_from_the_background() {
    let Some(dir) = corpus() else {
        eprintln!("skipped: TASKMAN_HAND_CORPUS is unset (CI: ../shared/hands)");
        return;
    };
    let Some(mut gpu) = offscreen() else { return };
    // The Allegro hand is black anodised: its links are near the background's darkness.
    let path = dir.join("allegro_hand/allegro_hand_right.urdf");
    let mut frame = scene_of(&path.to_string_lossy(), ObjectKind::None);
    let (lo, hi) = frame.bounds().unwrap();
    let camera = Camera::default().framing(lo, hi);
    // The hand alone (no tray, no floor), so every pixel that is not background is the hand.
    if let Some(n) = frame.subject {
        frame.items.truncate(n);
    }
    // Only its black links (not the white fingertips).
    frame.items.retain(|d| {
        let c = d.instance.color;
        0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2] < 0.15
    });
    let img = gpu.render(&frame, &camera, W, H).unwrap();
    let bg = img.pixel(0, 0).unwrap();
    let hand: Vec<f64> = img
        .pixels
        .chunks(4)
        .map(|p| [p[0], p[1], p[2], p[3]])
        .filter(|p| !is_background(*p, bg))
        .map(luma)
        .collect();
    assert!(hand.len() > 500, "{} hand pixels", hand.len());
    let mean = hand.iter().sum::<f64>() / hand.len() as f64;
    let spread = (hand.iter().map(|l| (l - mean).powi(2)).sum::<f64>() / hand.len() as f64).sqrt();
    let contrast = (mean - luma(bg)).abs();
    println!(
        "hand luma {mean:.1} ± {spread:.1}, background {:.1}",
        luma(bg)
    );
    // Visible: the hand differs from the background, and its shading shows its shape.
    assert!(
        contrast >= 25.0,
        "hand {mean:.1} vs background {:.1}",
        luma(bg)
    );
    assert!(spread >= 10.0, "flat shading: ± {spread:.1}");
}
