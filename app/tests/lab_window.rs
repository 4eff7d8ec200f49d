#![cfg_attr(not(feature = "zenoh"), allow(missing_docs))]
#![cfg(feature = "zenoh")]
#![allow(clippy::unwrap_used, clippy::expect_used)] // test code: a panic is a failure report
//! The window's Lab and Output panels on the lab's Zenoh network, driven headless with
//! egui_kittest (no GPU) as a user does — fields typed, buttons clicked — against a real
//! `taskman slave --transport zenoh` on loopback (`tcp/127.0.0.1:PORT`, multicast scouting
//! off). The window's logic step runs on the wall clock, as in the window; what the tests
//! wait for are real events (the slave's status on the lab, its JSON lines, joint states),
//! each with a failure guard.

mod common;

use std::time::{Duration, Instant};

use common::{Proc, free_port, router};
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use serde_json::Value;
use taskman::trainer::{Trainer, TrainerConfig};
use taskman::ui::{TrainerApp, UiCommand};

/// How long any one awaited event may take before the test fails.
const GUARD: Duration = Duration::from_secs(60);

/// `taskman slave` of `cell` with the Zenoh options `zenoh`, once its `listening` line came.
fn slave(lab: &str, cell: &str, zenoh: &[&str]) -> (Proc, Instant) {
    let mut args = vec![
        "slave",
        "--transport",
        "zenoh",
        "--lab",
        lab,
        "--cell",
        cell,
        "--json-status",
        "--duration",
        "300",
    ];
    args.extend_from_slice(zenoh);
    let p = Proc::spawn(&args);
    let l = p.next();
    assert_eq!(l["event"], "listening", "{l}");
    (p, Instant::now())
}

/// The window, keyed like the slaves of this test binary (their default key file, which
/// the first slave made) or, without a slave, unkeyed; its panels in a window tall enough
/// to show them all; its input the synthetic operator (in standby until asked to perform),
/// not the looping demo.
fn window(keyed: bool) -> Harness<'static, TrainerApp> {
    let mut tr = Trainer::new(TrainerConfig::default()).unwrap();
    let key = common::config_home().join("taskman/link.key");
    tr.set_link_key(keyed.then(|| tasklib::link::LinkKey::load(key).unwrap()));
    let mut app = TrainerApp::new(tr, false);
    app.send(UiCommand::UseSynthetic(3));
    app.logic_step(0.0);
    assert_eq!(
        app.trainer().input().map(|i| i.kind_name()),
        Some("synthetic")
    );
    Harness::builder()
        .with_size(egui::vec2(1600.0, 2400.0))
        .build_ui_state(|ui, app: &mut TrainerApp| app.show(ui), app)
}

/// Runs the window on the wall clock (logic steps, a frame drawn every few) until `f` says
/// what it waited for.
fn until<T>(
    h: &mut Harness<'static, TrainerApp>,
    what: &str,
    mut f: impl FnMut(&TrainerApp) -> Option<T>,
) -> T {
    let guard = Instant::now() + GUARD;
    let mut last = Instant::now();
    for i in 0u64.. {
        let now = Instant::now();
        h.state_mut().logic_step((now - last).as_secs_f64());
        last = now;
        if i % 8 == 0 {
            h.run_steps(1);
        }
        if let Some(v) = f(h.state()) {
            h.run_steps(1);
            return v;
        }
        assert!(
            now < guard,
            "{what} within {GUARD:?}; output error {:?}, lab error {:?}, cells {:?}, observing {}",
            h.state().output_ui().error,
            h.state().lab_ui().error,
            h.state().lab_ui().cells(),
            h.state()
                .lab_ui()
                .observed()
                .map_or("nothing".to_string(), |o| format!(
                    "{} ({} joint states, {} malformed)",
                    o.cell, o.updates, o.malformed
                ))
        );
        // Leave the cores to the slave and Zenoh's threads between polls (a loaded CI
        // machine has two).
        std::thread::yield_now();
    }
    unreachable!()
}

/// Opens the Lab panel, types the lab, endpoint and operator, clicks "Open lab" and waits
/// until `cell`'s slave is listed.
fn open_lab(h: &mut Harness<'static, TrainerApp>, lab: &str, ep: &str, cell: &str) {
    h.run_steps(2);
    h.get_by_label("Lab").click();
    h.run_steps(2);
    let ui = h.state_mut().lab_ui_mut();
    ui.lab = lab.into();
    ui.connect = ep.into();
    ui.operator = "ann".into();
    h.get_by_label("Open lab").click();
    h.run_steps(1);
    let c = until(h, "the cell listed with its slave", |app| {
        app.lab_ui()
            .cells()?
            .get(cell)
            .filter(|v| v.slave_alive && v.hand.is_some() && v.state.is_some())
            .cloned()
    });
    assert_eq!(c.hand.as_deref(), Some("builtin:dlr_hit_hand"), "{c:?}");
    assert_eq!(c.state.as_deref(), Some("STANDBY"), "{c:?}");
    // A few frames for the cells' table to be laid out: egui sizes a new grid in a first,
    // invisible pass, and a click at a button's place in that pass misses it (on a loaded
    // machine the cell can appear right before the click).
    h.run_steps(3);
    h.get_by_label(cell);
}

/// The slave state the Lab panel shows for `cell`.
fn cell_state(app: &TrainerApp, cell: &str) -> Option<String> {
    app.lab_ui().cells()?.get(cell)?.state.clone()
}

#[test]
fn the_lab_panel_commands_a_zenoh_slave_and_its_state_follows_the_window() {
    // A lab through a router: the slave and a second master its clients, the window a peer.
    let (_router, ep) = router("win");
    let z = ["--zenoh-mode", "client", "--zenoh-connect", ep.as_str()];
    let (s, _) = slave("win", "c1", &z);
    let mut h = window(true);
    open_lab(&mut h, "win", &ep, "c1");
    h.get_by_label("Command").click();
    h.run_steps(1);
    let to = until(&mut h, "the window commanding the cell", |app| {
        app.trainer().remote().map(|r| {
            use taskman::master_side::SlaveEndpoint as _;
            r.describe()
        })
    });
    assert_eq!(to, "zenoh win/c1");
    assert_eq!(h.state().output_ui().error, None);
    h.get_by_label_contains("Commanding cell c1 of lab win as operator ann.");
    h.get_by_label("commanded here");
    // The synthetic operator performs gestures in a row; the slave's state, as the lab
    // reports it, follows each.
    for (gesture, expect) in [
        ("GRASP3", "GRASP3"),
        ("3:XTP", "3:"),
        ("STANDBY", "STANDBY"),
    ] {
        h.state_mut()
            .send(UiCommand::Perform(gesture.parse().unwrap()));
        let state = until(&mut h, &format!("the slave in {expect}"), |app| {
            cell_state(app, "c1").filter(|s| s.starts_with(expect))
        });
        println!("{gesture}: the slave in {state}");
    }
    // The lab names the window's master, in sync (its status, published at 5 Hz).
    let c = until(&mut h, "the window's master in sync on the lab", |app| {
        app.lab_ui()
            .cells()?
            .get("c1")
            .filter(|v| v.sync == Some(true) && v.rtt_ms.is_some())
            .cloned()
    });
    assert_eq!(c.operator.as_deref(), Some("ann"), "{c:?}");
    // The slave applied the window's commands and names its master.
    let lines = s.until(|v| v["event"] == "status" && v["applied"].as_u64() > Some(0));
    let last = lines.last().unwrap();
    assert_eq!(last["operator"], "ann", "{last}");
    assert_eq!(last["sessions"], 1, "{last}");
    // A second master is refused: the cell has one (the window's).
    let mut bob = Proc::spawn_capturing(&[
        "master",
        "--transport",
        "zenoh",
        "--lab",
        "win",
        "--cell",
        "c1",
        "--zenoh-mode",
        "client",
        "--zenoh-connect",
        &ep,
        "--operator",
        "bob",
        "--input",
        "synthetic:3",
        "--script",
        "session",
        "--json-status",
    ]);
    let (status, err) = bob.wait_stderr();
    assert!(!status.success());
    assert!(err.contains("already has a master (operator ann)"), "{err}");
    // Local only: the window stops commanding; the cell's master goes from the lab.
    h.get_by_label("Local only").click();
    h.run_steps(1);
    until(&mut h, "the cell without a master", |app| {
        let c = app.lab_ui().cells()?.get("c1")?;
        (app.trainer().remote().is_none() && !c.master_alive).then_some(())
    });
}

#[test]
fn the_lab_panel_observes_a_cell_without_sending_it_anything() {
    // Peer mode: the slave listens, the window connects to it.
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let (s, started) = slave("obs", "c2", &["--zenoh-listen", &ep]);
    let mut h = window(true);
    open_lab(&mut h, "obs", &ep, "c2");
    h.get_by_label("Observe").click();
    h.run_steps(1);
    let (names, positions) = until(&mut h, "five joint states observed", |app| {
        let o = app.lab_ui().observed().filter(|o| o.updates >= 5)?;
        Some((o.names.clone(), o.positions.clone()))
    });
    let observed_at = started.elapsed().as_secs_f64();
    let model = engine::builtin::load_hand("builtin:dlr_hit_hand", &Default::default()).unwrap();
    let dofs: Vec<String> = model
        .dof_joints()
        .into_iter()
        .map(|j| model.joints[j].name.clone())
        .collect();
    assert_eq!(names, dofs, "the hand's joints, by name");
    assert_eq!(positions.len(), names.len());
    assert!(positions.iter().all(|p| p.is_finite()), "{positions:?}");
    let o = h.state().lab_ui().observed().unwrap();
    assert_eq!(o.hand.as_deref(), Some("builtin:dlr_hit_hand"));
    assert_eq!(o.malformed, 0);
    // The 3D view mirrors it as a ghost; the window commands nothing.
    let ghost = h.state().lab_ui().ghost().expect("a ghost");
    assert_eq!(ghost.names.len(), dofs.len());
    assert!(h.state().trainer().remote().is_none());
    h.get_by_label_contains("Observing cell c2 (builtin:dlr_hit_hand)");
    h.get_by_label("Stop observing");
    // The slave heard nothing from the window: its status after the observation.
    let line = s
        .until(|v: &Value| {
            v["event"] == "status" && v["t"].as_f64().is_some_and(|t| t > observed_at)
        })
        .pop()
        .unwrap();
    assert_eq!(line["received"], 0, "{line}");
    assert_eq!(line["applied"], 0, "{line}");
    assert_eq!(line["sessions"], 0, "{line}");
    assert_eq!(line["operator"], Value::Null, "{line}");
    assert_eq!(line["state"], "STANDBY", "{line}");
}

#[test]
fn the_output_panel_commands_a_zenoh_cell_until_another_master_takes_it_over() {
    let (_router, ep) = router("out");
    let z = ["--zenoh-mode", "client", "--zenoh-connect", ep.as_str()];
    let (_s, _) = slave("out", "c3", &z);
    // The lab as `taskman lab` sees it, beside the window.
    let viewer = lab::Lab::open(&lab::LabConfig {
        mode: lab::Mode::Client,
        connect: vec![ep.clone()],
        ..lab::LabConfig::new("out")
    })
    .unwrap();
    let mut view = lab::LabWatch::open(&viewer).unwrap();
    let mut h = window(true);
    h.run_steps(2);
    h.get_by_label("Zenoh").click();
    h.run_steps(1);
    let o = h.state_mut().output_ui_mut();
    o.lab = "out".into();
    o.cell = "c3".into();
    o.connect = ep.clone();
    o.operator = "dan".into();
    h.run_steps(1);
    h.get_by_label("Connect cell").click();
    h.run_steps(1);
    let to = until(&mut h, "the window commanding the cell", |app| {
        app.trainer().remote().map(|r| {
            use taskman::master_side::SlaveEndpoint as _;
            r.describe()
        })
    });
    assert_eq!(to, "zenoh out/c3");
    h.get_by_label_contains("Commanding cell c3 of lab out as operator dan.");
    h.state_mut()
        .send(UiCommand::Perform("GRASP3".parse().unwrap()));
    let c = until(&mut h, "the slave grasping, dan's master in sync", |_| {
        view.poll(None);
        view.cells()
            .get("c3")
            .filter(|c| c.state.as_deref() == Some("GRASP3") && c.sync == Some(true))
            .cloned()
    });
    assert_eq!(c.operator.as_deref(), Some("dan"), "{c:?}");
    // Another master takes the cell over: the window sees it, says so and stops commanding.
    let mut cat = Proc::spawn_capturing(&[
        "master",
        "--transport",
        "zenoh",
        "--lab",
        "out",
        "--cell",
        "c3",
        "--zenoh-mode",
        "client",
        "--zenoh-connect",
        &ep,
        "--operator",
        "cat",
        "--take-over",
        "--input",
        "synthetic:3",
        "--script",
        "FORM3,STANDBY",
        "--json-status",
    ]);
    let by = until(&mut h, "the take-over seen by the window", |app| {
        app.output_ui().taken_over.clone()
    });
    assert_eq!(by, "cat");
    h.get_by_label_contains("Operator cat took the cell over: this window no longer commands it.");
    until(&mut h, "the window's commands refused", |app| {
        (app.trainer().remote()?.send_errors() > 0).then_some(())
    });
    let done = cat.event("done");
    let (status, err) = cat.wait_stderr();
    assert!(status.success(), "{status}: {err}");
    assert_eq!(done["sync"], true, "{done}");
}

#[test]
fn a_lab_nobody_answers_is_an_error_in_the_panel_and_the_window_runs_on_meanwhile() {
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let mut h = window(false);
    h.run_steps(2);
    h.get_by_label("Lab").click();
    h.run_steps(2);
    let ui = h.state_mut().lab_ui_mut();
    ui.lab = "none".into();
    ui.connect = ep.clone();
    h.get_by_label("Open lab").click();
    h.run_steps(1);
    let t0 = h.state().trainer().time();
    let mut slowest = Duration::ZERO;
    let err = until(&mut h, "the panel's error", |app| {
        app.lab_ui().error.clone()
    });
    // Joining happened off the window's thread: the simulation ran on (the logic steps were
    // the window's own), and no frame waited for the endpoint.
    let mut last = Instant::now();
    for _ in 0..3 {
        h.state_mut().logic_step(last.elapsed().as_secs_f64());
        h.run_steps(1);
        slowest = slowest.max(last.elapsed());
        last = Instant::now();
    }
    assert!(
        err.contains(&ep) && err.contains("no Zenoh peer or router answered"),
        "{err}"
    );
    assert!(h.state().trainer().time() - t0 > 4.0, "the window ran on");
    assert!(slowest < Duration::from_secs(1), "{slowest:?}");
    assert!(!h.state().lab_ui().is_open());
    h.get_by_label_contains("no Zenoh peer or router answered");
    h.get_by_label("Open lab");
}
