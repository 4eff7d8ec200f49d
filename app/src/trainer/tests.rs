//! Trainer logic in simulated time (no sleeps, no window).

use tasklib::master::SyncStatus;
use tasklib::state::{MasterState, SlaveState};

use super::*;
use crate::{Error, Result};

fn run(tr: &mut Trainer, seconds: f64, dt: f64) -> Result<()> {
    let n = (seconds / dt).round() as usize;
    for _ in 0..n {
        tr.step(dt)?;
    }
    Ok(())
}

#[test]
fn simulated_time_advances_only_with_step() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig::default())?;
    assert_eq!(tr.time(), 0.0);
    assert_eq!(tr.cycles(), 0);
    tr.step(0.0)?;
    assert_eq!(tr.cycles(), 0);
    run(&mut tr, 2.0, 0.02)?;
    assert!((tr.time() - 2.0).abs() < 1e-9);
    // One cycle per 40 ms (the first needs a full rate window).
    assert!((40..=51).contains(&tr.cycles()), "{} cycles", tr.cycles());
    assert!(
        (tr.sim_time() - 2.0).abs() <= workcell::CONTROL_PERIOD + 1e-9,
        "sim at {}",
        tr.sim_time()
    );
    assert_eq!(tr.sim_skipped(), 0.0);
    Ok(())
}

#[test]
fn bad_steps_are_refused() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig::default())?;
    for dt in [f64::NAN, -0.1, 2.0, f64::INFINITY] {
        assert!(tr.step(dt).is_err(), "{dt}");
    }
    assert_eq!(tr.time(), 0.0);
    Ok(())
}

#[test]
fn the_session_reaches_grasp_and_manipulation_in_sync() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig::default())?;
    assert_eq!(tr.sync(), SyncStatus::NoSlave, "nothing acknowledged yet");
    run(&mut tr, 60.0, 0.04)?;
    let v = tr.visited_states();
    assert!(
        v.iter().any(|s| matches!(s, MasterState::Formation(_))),
        "{v:?}"
    );
    assert!(
        v.iter().any(|s| matches!(s, MasterState::Grasp(_))),
        "{v:?}"
    );
    assert!(
        v.iter()
            .any(|s| matches!(s, MasterState::Manipulate { .. })),
        "{v:?}"
    );
    // The in-process link: every command acknowledged within its cycle.
    assert!(tr.sync().is_answering(), "{}", tr.sync());
    let l = tr.link();
    assert_eq!(l.frames, tr.cycles());
    // The first cycle's hello (25 bytes) opens the session; every other cycle sends one
    // 16-byte command datagram.
    assert_eq!(
        l.bytes,
        25 + 16 * (l.frames - 1),
        "16-byte command datagrams"
    );
    assert!(
        (l.bytes_per_s - 400.0).abs() < 10.0,
        "{} B/s",
        l.bytes_per_s
    );
    assert!((l.cycle_period_s - 0.04).abs() < 1e-6);
    assert_eq!((l.decode_errors, l.slave_rejections), (0, 0));
    let s = tr.link_stats();
    assert_eq!(s.sent, s.acks, "{s:?}");
    let h = tr.cycle_log();
    assert_eq!(h.len(), 250, "10 s of 40 ms cycles");
    let last = h.last().map(|p| p.t).unwrap_or_default();
    assert!(last > 59.9 && last <= 60.0, "{last}");
    Ok(())
}

#[test]
fn same_seed_same_run_whatever_the_frame_rate() -> Result<()> {
    let mut a = Trainer::new(TrainerConfig::default())?;
    let mut b = Trainer::new(TrainerConfig::default())?;
    run(&mut a, 20.0, 1.0 / 60.0)?;
    run(&mut b, 20.0, 0.04)?;
    assert_eq!(a.cycles(), b.cycles());
    assert_eq!(a.visited_states(), b.visited_states());
    assert_eq!(a.master_state(), b.master_state());
    let sa: Vec<_> = a.cycle_log().points().map(|p| p.scores).collect();
    let sb: Vec<_> = b.cycle_log().points().map(|p| p.scores).collect();
    assert_eq!(sa, sb);
    // The physics too: the workcell runs up to each sample before the sample is fed.
    assert_eq!(
        a.object_status().map(|o| o.position_mm),
        b.object_status().map(|o| o.position_mm)
    );
    Ok(())
}

#[test]
fn sessions_repeat_with_time_going_on() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig {
        rate_hz: 50.0,
        ..TrainerConfig::default()
    })?;
    let len = tr.session_length();
    assert!(len > 10.0, "session of {len} s");
    assert_eq!(tr.session(), 1);
    run(&mut tr, len + 5.0, 0.1)?;
    assert_eq!(tr.session(), 2);
    assert!(tr.session_time() < 6.0, "{}", tr.session_time());
    assert!(tr.cycles() as f64 >= (len + 4.0) / 0.04);
    Ok(())
}

#[test]
fn a_stalled_frame_skips_physics_instead_of_spiralling() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig {
        max_sim_steps: 10,
        ..TrainerConfig::default()
    })?;
    tr.step(0.5)?;
    assert!((tr.sim_time() - 0.01).abs() < 1e-6, "{}", tr.sim_time());
    // Skipped in whole control periods: what is left is run at the next step.
    let skipped = tr.sim_skipped();
    assert!((0.48 - 1e-6..=0.49 + 1e-6).contains(&skipped), "{skipped}");
    Ok(())
}

#[test]
fn the_open_hand_holds_its_pose_and_the_box_rests_on_its_tray() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig::default())?;
    let poses = |tr: &Trainer| tr.sim().map(engine::Sim::link_poses).unwrap_or_default();
    let before = poses(&tr);
    run(&mut tr, 1.0, 0.02)?;
    let after = poses(&tr);
    assert!(!before.is_empty() && before.len() == after.len());
    for (p, q) in before.iter().zip(&after) {
        assert!((p.translation - q.translation).length() < 0.01);
    }
    let o = tr
        .object_status()
        .ok_or(Error::Invalid("no object".into()))?;
    assert!(o.on_support && o.in_reach && !o.held && !o.dropped, "{o:?}");
    let site = tr
        .workcell()
        .site()
        .ok_or(Error::Invalid("no site".into()))?;
    let at = engine::Vec3::from_array(o.position_mm) * 1e-3;
    assert!((at - site.translation).length() < 0.003, "{at} vs {site:?}");
    assert!(tr.sim().is_some_and(|s| !s.has_non_finite_state()));
    Ok(())
}

#[test]
fn the_demo_grasps_and_moves_the_box_through_the_adapter() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig::default())?;
    let mut held_for = 0.0;
    let mut moved = 0.0f32;
    for _ in 0..(60.0 / 0.02) as usize {
        tr.step(0.02)?;
        let grasping = matches!(
            tr.slave_state(),
            SlaveState::Grasp(_) | SlaveState::Manipulate { .. }
        );
        if let Some(o) = tr.object_status().filter(|o| grasping && o.held) {
            held_for += 0.02;
            let d = o.displacement;
            moved = moved.max(d[1].abs().max(d[3].abs()).max(d[5].abs()));
        }
        if held_for > 5.0 && moved > 5.0 {
            break;
        }
    }
    assert!(
        held_for > 5.0,
        "held {held_for:.1} s; {}",
        tr.adapter_status()
    );
    assert!(moved > 5.0, "the box moved {moved:.1} mm while held");
    assert!(tr.task_frame().is_some());
    assert!(tr.adapter_status().starts_with("dlr_hit_hand adapter"));
    Ok(())
}

#[test]
fn a_lost_glove_holds_the_object_and_standby_releases_it() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig::default())?;
    // Run the demo until the box is held.
    for _ in 0..3000 {
        tr.step(0.02)?;
        if tr.object_status().is_some_and(|o| o.held) {
            break;
        }
    }
    assert!(
        tr.object_status().is_some_and(|o| o.held),
        "{}",
        tr.object_line()
    );
    // A glove that sends NaN: the master holds, the slave keeps the grasp.
    let nan = handyman::GloveSample {
        t: 0.0,
        values: [f32::NAN; handyman::SENSORS],
    };
    let bad = handyman::glove::source::TraceSource::new("a broken glove", vec![nan; 3]);
    tr.set_input(Some(LiveInput::Other(Box::new(bad))))?;
    run(&mut tr, 1.0, 0.02)?;
    assert!(tr.input_loss().is_some_and(|l| l.reason.contains("NaN")));
    assert!(tr.slave_state().is_grasping(), "{}", tr.slave_state());
    assert!(tr.object_status().is_some_and(|o| o.held && !o.dropped));
    // The operator's standby (Esc) releases it: set down on its tray, not dropped.
    assert!(tr.standby());
    run(&mut tr, 2.0, 0.02)?;
    assert_eq!(tr.slave_state(), SlaveState::Standby);
    let o = tr
        .object_status()
        .ok_or(Error::Invalid("no object".into()))?;
    assert!(o.on_support && !o.dropped, "{o:?}");
    Ok(())
}
