//! Trainer logic in simulated time (no sleeps, no window).

use super::*;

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
        (tr.sim_time() - 2.0).abs() <= 0.0011,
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
    // The in-process wire round trip: the slave follows within a cycle.
    assert!(tr.sync().is_in_sync() || matches!(tr.sync(), SyncStatus::OutOfSync { cycles: 1 }));
    let l = tr.link();
    assert_eq!(l.frames, tr.cycles());
    assert_eq!(l.bytes, 3 * l.frames);
    assert!((l.bytes_per_s - 75.0).abs() < 2.0, "{} B/s", l.bytes_per_s);
    assert!((l.cycle_period_s - 0.04).abs() < 1e-6);
    assert_eq!(l.decode_errors, 0);
    let h = tr.history();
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
    let sa: Vec<_> = a.history().points().map(|p| p.scores).collect();
    let sb: Vec<_> = b.history().points().map(|p| p.scores).collect();
    assert_eq!(sa, sb);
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
    run(&mut tr, len + 5.0, 0.1)?;
    assert_eq!(tr.session(), 2);
    assert!(tr.session_time() < 6.0);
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
    assert!((tr.sim_time() - 0.01).abs() < 1e-6);
    assert!((tr.sim_skipped() - 0.49).abs() < 1e-3);
    Ok(())
}

#[test]
fn the_hand_holds_its_pose_and_the_object_stays_put() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig::default())?;
    let before = tr.sim().link_poses();
    run(&mut tr, 1.0, 0.02)?;
    let after = tr.sim().link_poses();
    assert_eq!(before.len(), after.len());
    for (p, q) in before.iter().zip(&after) {
        assert!((p.translation - q.translation).length() < 0.01);
    }
    let id = tr.object().ok_or(Error::Invalid("no object".into()))?;
    let pose = tr.sim().object_pose(id)?;
    let start = engine::Vec3::from_array(OBJECT_POSITION);
    assert!((pose.translation - start).length() < 0.01);
    assert!(!tr.sim().has_non_finite_state());
    Ok(())
}

#[test]
fn object_kinds_parse() {
    assert_eq!("box".parse::<ObjectKind>().ok(), Some(ObjectKind::Box));
    assert_eq!("none".parse::<ObjectKind>().ok(), Some(ObjectKind::None));
    assert!("teapot".parse::<ObjectKind>().is_err());
    assert!(object_spec(ObjectKind::None, Pose::IDENTITY, 0.05).is_none());
}

#[test]
fn the_demo_session_grasps_and_moves_the_box_through_the_adapter() -> Result<()> {
    let mut tr = Trainer::new(TrainerConfig::default())?;
    let id = tr.object().ok_or(Error::Invalid("no object".into()))?;
    let mut held_for = 0.0;
    let mut moved = 0.0f32;
    let mut start = None;
    for _ in 0..(60.0 / 0.02) as usize {
        tr.step(0.02)?;
        let r = tr.hand.report();
        if matches!(
            tr.slave_state(),
            SlaveState::Grasp(_) | SlaveState::Manipulate { .. }
        ) && r.is_some_and(|r| {
            r.phase == tasklib::adapter::Phase::Hold
                || r.phase == tasklib::adapter::Phase::Manipulate
        }) {
            held_for += 0.02;
            let p = tr.sim().object_pose(id)?.translation;
            let s = *start.get_or_insert(p);
            moved = moved.max((p - s).length());
        }
        if held_for > 5.0 && moved > 0.005 {
            break;
        }
    }
    assert!(
        held_for > 5.0,
        "held {held_for:.1} s; {}",
        tr.adapter_status()
    );
    assert!(
        moved > 0.005,
        "the box moved {:.1} mm while held",
        moved * 1e3
    );
    assert!(tr.task_frame().is_some());
    assert!(tr.adapter_status().starts_with("dlr_hit_hand adapter"));
    Ok(())
}
