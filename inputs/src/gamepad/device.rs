//! A real gamepad through gilrs (cargo feature `gamepad`, needs libudev-dev): a background
//! thread keeps the first connected pad's state; [`GamepadSource`] runs it through the
//! [`GamepadMapper`] at a fixed sample rate on the host clock.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use gilrs::{Axis, Button, Gilrs};
use handyman::glove::source::{Connection, GloveSource, SourceHealth, SourcePoll};

use crate::error::{Error, Result};
use crate::gamepad::mapping::{Buttons, GamepadMapper, MapperConfig, PadState};

/// What the polling thread last saw: the pad's state and its name (`None`: no pad).
#[derive(Debug, Clone, Default)]
struct Seen {
    pad: PadState,
    name: Option<String>,
}

/// Reads the first connected gamepad's state from gilrs.
fn read_pad(gilrs: &Gilrs) -> Seen {
    let Some((_, g)) = gilrs.gamepads().next() else {
        return Seen::default();
    };
    let trigger = |b: Button| g.button_data(b).map_or(0.0, |d| d.value());
    Seen {
        pad: PadState {
            left_x: g.value(Axis::LeftStickX),
            left_y: g.value(Axis::LeftStickY),
            right_x: g.value(Axis::RightStickX),
            right_y: g.value(Axis::RightStickY),
            left_trigger: trigger(Button::LeftTrigger2),
            right_trigger: trigger(Button::RightTrigger2),
            buttons: Buttons {
                south: g.is_pressed(Button::South),
                east: g.is_pressed(Button::East),
                west: g.is_pressed(Button::West),
                north: g.is_pressed(Button::North),
                left_shoulder: g.is_pressed(Button::LeftTrigger),
                dpad_left: g.is_pressed(Button::DPadLeft),
                dpad_right: g.is_pressed(Button::DPadRight),
            },
        },
        name: Some(g.name().to_string()),
    }
}

/// A gamepad as a glove source (see the module doc).
#[derive(Debug)]
pub struct GamepadSource {
    mapper: GamepadMapper,
    seen: Arc<Mutex<Seen>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
    start: Instant,
    period: f64,
}

impl GamepadSource {
    /// Starts gilrs and samples the mapping at `rate_hz` (10..=1000). Fails when gilrs
    /// cannot start (no udev, unsupported platform).
    pub fn open(cfg: MapperConfig, rate_hz: f64) -> Result<Self> {
        if !(rate_hz.is_finite() && (10.0..=1000.0).contains(&rate_hz)) {
            return Err(Error::invalid(
                "rate_hz",
                format!("{rate_hz} is outside 10..=1000"),
            ));
        }
        let seen = Arc::new(Mutex::new(Seen::default()));
        let stop = Arc::new(AtomicBool::new(false));
        let (ready_tx, ready_rx) = std::sync::mpsc::channel();
        let thread = {
            let seen = Arc::clone(&seen);
            let stop = Arc::clone(&stop);
            std::thread::Builder::new()
                .name("gamepad".into())
                .spawn(move || {
                    let mut gilrs = match Gilrs::new() {
                        Ok(g) => {
                            let _ = ready_tx.send(Ok(()));
                            g
                        }
                        Err(e) => {
                            let _ = ready_tx.send(Err(e.to_string()));
                            return;
                        }
                    };
                    while !stop.load(Ordering::Relaxed) {
                        // Drain events (gilrs updates its state from them), then snapshot.
                        while gilrs
                            .next_event_blocking(Some(Duration::from_millis(5)))
                            .is_some()
                        {}
                        let now = read_pad(&gilrs);
                        *seen.lock().unwrap_or_else(|e| e.into_inner()) = now;
                    }
                })
                .map_err(|e| Error::io("starting the gamepad thread", e))?
        };
        match ready_rx.recv() {
            Ok(Ok(())) => {}
            Ok(Err(e)) => return Err(Error::Gamepad(e)),
            Err(_) => return Err(Error::Gamepad("the gamepad thread ended".into())),
        }
        Ok(Self {
            mapper: GamepadMapper::new(cfg),
            seen,
            stop,
            thread: Some(thread),
            start: Instant::now(),
            period: 1.0 / rate_hz,
        })
    }

    /// The mapper (its current pose, for the UI).
    pub fn mapper(&self) -> &GamepadMapper {
        &self.mapper
    }

    fn seen(&self) -> Seen {
        self.seen.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
}

impl Drop for GamepadSource {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

impl GloveSource for GamepadSource {
    fn describe(&self) -> String {
        match self.seen().name {
            Some(n) => format!("gamepad {n}"),
            None => "gamepad (none connected)".into(),
        }
    }

    /// One sample per elapsed sample period (at most 0.25 s of backlog is caught up).
    fn poll(&mut self) -> handyman::Result<SourcePoll> {
        let now = self.start.elapsed().as_secs_f64();
        let next = self.mapper.time() + self.period;
        if now < next {
            return Ok(SourcePoll::Pending);
        }
        let dt = if now - next > 0.25 {
            now - self.mapper.time()
        } else {
            self.period
        };
        let pad = self.seen().pad;
        Ok(SourcePoll::Sample(self.mapper.step(&pad, dt)))
    }

    fn health(&self) -> SourceHealth {
        match self.seen().name {
            Some(n) => SourceHealth::connected(format!(
                "gamepad {n} · pose {}",
                self.mapper.pose().gesture()
            )),
            None => SourceHealth {
                connection: Connection::Disconnected,
                detail: "no gamepad connected".into(),
                errors: 0,
            },
        }
    }
}
