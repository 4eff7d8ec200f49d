#![allow(clippy::unwrap_used, clippy::expect_used)]
//! The window's replay of a recording shows the recorded hand and object as a translucent
//! "ghost" over the live scene: a recording made by the real binary is read back, the ghost
//! is posed by its joint states (a grasp closes the ghost's fingers), and rendered off-screen
//! it is blended over the live hand — visible, yet not opaque. On the built-in hand and the
//! Allegro. Without a wgpu adapter the render is skipped and why, unless
//! `TASKMAN_REQUIRE_GPU=1`, then it fails.

mod common;

use taskman::recorder::replay::Replay;
use taskman::render::{Camera, Frame, Offscreen, RgbaImage};
use workcell::{Workcell, WorkcellConfig};

fn offscreen() -> Option<Offscreen> {
    match Offscreen::new() {
        Ok(o) => Some(o),
        Err(e) if std::env::var("TASKMAN_REQUIRE_GPU").is_ok_and(|v| v == "1") => {
            panic!("TASKMAN_REQUIRE_GPU=1 but no wgpu adapter: {e}")
        }
        Err(e) => {
            eprintln!("skipped the render: {e}");
            None
        }
    }
}

/// Pixels of `b` that differ from `a` (by more than 8 in a channel), and of those, how many
/// equal `c` (within 3).
fn changed(a: &RgbaImage, b: &RgbaImage, c: &RgbaImage) -> (usize, usize) {
    let (mut changed, mut as_c) = (0, 0);
    for ((p, q), r) in a
        .pixels
        .chunks(4)
        .zip(b.pixels.chunks(4))
        .zip(c.pixels.chunks(4))
    {
        let d = |x: &[u8], y: &[u8]| x.iter().zip(y).map(|(u, v)| u.abs_diff(*v)).max();
        if d(p, q).unwrap_or(0) > 8 {
            changed += 1;
            as_c += usize::from(d(q, r).unwrap_or(0) <= 3);
        }
    }
    (changed, as_c)
}

#[test]
fn a_replayed_recording_draws_its_hand_as_a_translucent_ghost() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("r.mcap");
    let mut gpu = offscreen();
    for hand in common::hands() {
        let out = common::taskman(&[
            "scenario",
            "--hand",
            &hand,
            "--synthetic",
            "4",
            "--script",
            "FORM3,GRASP3,3:ZTP,FORM3,STANDBY",
            "--record",
            file.to_str().unwrap(),
        ]);
        assert!(matches!(out.status.code(), Some(0 | 1)), "{out:?}");
        let replay = Replay::open(&file).unwrap();
        let live = Workcell::new(WorkcellConfig {
            hand: hand.clone(),
            ..WorkcellConfig::default()
        })
        .unwrap();
        let sim = live.sim().unwrap();
        let t0 = replay.trace.samples[0].t;
        // The ghost while the recording held its grasp (the object lifted off its tray).
        let (_, held_log) = replay
            .objects
            .iter()
            .map(|(l, o)| (o, *l))
            .find(|(o, _)| o.held && o.displacement.iter().any(|d| d.abs() > 5.0))
            .map(|(o, l)| (o.clone(), l))
            .expect("the recording holds and moves the object");
        let i = replay.glove_log.partition_point(|l| *l <= held_log);
        let t_held = replay.trace.samples[i.saturating_sub(1)].t;
        let (open, held) = (
            replay.ghost_at(t0).expect("joint states from the start"),
            replay.ghost_at(t_held).unwrap(),
        );
        assert!(held.object.is_some(), "{hand}: the recorded object pose");
        let draw = |g| {
            let mut f = Frame::from_sim(sim, None);
            let live_items = f.items.len();
            assert!(f.ghost_over(sim, g) > 0);
            (f, live_items)
        };
        let (f_open, n) = draw(&open);
        let (f_held, _) = draw(&held);
        let moved = f_open.items[n..]
            .iter()
            .zip(&f_held.items[n..])
            .filter(|(a, b)| a.instance.rot != b.instance.rot)
            .count();
        assert!(
            moved > 3,
            "{hand}: the grasp closes the ghost's fingers ({moved})"
        );
        let Some(gpu) = gpu.as_mut() else { continue };
        // The live scene alone, with the ghost, and with the ghost made opaque.
        let live_frame = Frame::from_sim(sim, None);
        let (lo, hi) = live_frame.bounds().unwrap();
        let camera = Camera::default().framing(lo, hi);
        let alone = gpu.render(&live_frame, &camera, 320, 240).unwrap();
        let ghosted = gpu.render(&f_held, &camera, 320, 240).unwrap();
        let mut opaque = f_held.clone();
        for it in &mut opaque.items[n..] {
            it.instance.color[3] = 1.0;
        }
        let solid = gpu.render(&opaque, &camera, 320, 240).unwrap();
        let (changed, as_solid) = changed(&alone, &ghosted, &solid);
        println!("{hand}: the ghost changes {changed} pixels, {as_solid} of them as if opaque");
        assert!(changed > 300, "{hand}: the ghost is visible");
        assert!(
            as_solid * 10 < changed,
            "{hand}: the ghost is blended, not opaque"
        );
    }
}
