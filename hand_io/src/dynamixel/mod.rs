//! Dynamixel Protocol 2.0 servos on a serial bus, as an end effector (LEAP-hand style).
//!
//! Uses the `dynamixel2` crate (which opens the port through `serial2`: no libudev). On
//! [`DynamixelHand::open`] every mapped servo is pinged, its torque switched off, its
//! operating mode set to current-based position control (5), its Goal Current set to the
//! joint's `current_limit`, and its torque switched on. Each [`EndEffector::command`]
//! converts the targets to ticks, checks them against the joints' limits (refusing the whole
//! command otherwise: nothing outside the limits is ever written), writes them with one
//! SYNC_WRITE of Goal Position and reads back Present Current, Velocity and Position with
//! one SYNC_READ. Stiffness and damping are not mapped (the servos run their own position
//! loop); all-zero stiffness switches the torque off (relax), anything else on.
//!
//! A failed transfer (an unplugged adapter, a servo that stops answering) marks the bus
//! **lost** — [`DynamixelHand::health`] and an error from `command` report it — and each later
//! cycle tries again. Dropping the hand switches the torque off.
//!
//! Control table (X series): Operating Mode 11, Torque Enable 64, Goal Current 102, Goal
//! Position 116, Present Current 126, Present Velocity 128, Present Position 132.

pub mod config;
pub mod emulator;

use std::path::Path;
use std::time::Instant;

use dynamixel2::Bus;
use dynamixel2::instructions::SyncWriteData;
use tasklib::effector::{EndEffector, JointCommand, JointInfo, JointState, LinkContact};

pub use config::{DynamixelConfig, ServoJoint};

use crate::OutputHealth;
use crate::error::{Error, Result};

/// Control-table addresses (X series, Protocol 2.0).
pub mod addr {
    /// Operating Mode (1 byte).
    pub const OPERATING_MODE: u16 = 11;
    /// Torque Enable (1 byte).
    pub const TORQUE_ENABLE: u16 = 64;
    /// Goal Current (2 bytes).
    pub const GOAL_CURRENT: u16 = 102;
    /// Goal Position (4 bytes).
    pub const GOAL_POSITION: u16 = 116;
    /// Present Current (2 bytes), then Present Velocity (4) and Present Position (4).
    pub const PRESENT_CURRENT: u16 = 126;
}

/// Current-based position control.
pub const MODE_CURRENT_POSITION: u8 = 5;
/// mA per raw current unit (X series).
pub const MA_PER_UNIT: f32 = 2.69;
/// rad/s per raw velocity unit (0.229 rev/min).
pub const RAD_S_PER_UNIT: f32 = 0.229 * std::f32::consts::TAU / 60.0;

type DxlBus = Bus<Vec<u8>, Vec<u8>>;

/// A hand of Dynamixel servos.
pub struct DynamixelHand {
    bus: DxlBus,
    config: DynamixelConfig,
    joints: Vec<JointInfo>,
    ids: Vec<u8>,
    state: Vec<JointState>,
    torque: bool,
    lost: bool,
    start: Instant,
    last_ok: Instant,
    health: OutputHealth,
    port: String,
}

impl std::fmt::Debug for DynamixelHand {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DynamixelHand")
            .field("port", &self.port)
            .field("ids", &self.ids)
            .field("torque", &self.torque)
            .field("lost", &self.lost)
            .finish_non_exhaustive()
    }
}

fn servo(id: u8, e: impl std::fmt::Display) -> Error {
    Error::Servo {
        id,
        reason: e.to_string(),
    }
}

impl DynamixelHand {
    /// Opens `port`, checks every servo of `config` answers, and enables torque.
    pub fn open(port: &Path, config: DynamixelConfig) -> Result<Self> {
        let bus = Bus::open_with_buffers(port, config.baud, vec![0; 1024], vec![0; 1024]).map_err(
            |source| Error::Io {
                what: format!("opening {}", port.display()),
                source,
            },
        )?;
        let ids: Vec<u8> = config.joints.iter().map(|j| j.id).collect();
        let mut hand = Self {
            bus,
            joints: config.infos(),
            state: vec![JointState::default(); ids.len()],
            ids,
            config,
            torque: false,
            lost: false,
            start: Instant::now(),
            last_ok: Instant::now(),
            health: OutputHealth::default(),
            port: port.display().to_string(),
        };
        for j in hand.config.joints.clone() {
            hand.bus
                .ping(j.id)
                .map_err(|e| servo(j.id, format!("no answer to PING: {e}")))?;
            hand.bus
                .write_u8(j.id, addr::TORQUE_ENABLE, 0)
                .map_err(|e| servo(j.id, e))?;
            hand.bus
                .write_u8(j.id, addr::OPERATING_MODE, MODE_CURRENT_POSITION)
                .map_err(|e| servo(j.id, e))?;
            hand.bus
                .write_u16(j.id, addr::GOAL_CURRENT, j.current_limit)
                .map_err(|e| servo(j.id, e))?;
        }
        hand.read_back()?;
        // Start where the servos are, so enabling torque does not move them.
        let here: Vec<i32> = hand
            .config
            .joints
            .iter()
            .zip(&hand.state)
            .map(|(j, s)| {
                let (lo, hi) = j.tick_range();
                j.ticks(s.position).clamp(lo, hi) as i32
            })
            .collect();
        hand.write_goals(&here)?;
        hand.set_torque(true)?;
        // A round trip after the (unanswered) SYNC_WRITE: the bus took it and still answers.
        hand.read_back()?;
        hand.health.connected = true;
        Ok(hand)
    }

    /// Opens the map at `map` and the bus at `port`.
    pub fn open_with_map(port: &Path, map: &Path) -> Result<Self> {
        Self::open(port, DynamixelConfig::load(map)?)
    }

    /// Switches every servo's torque on or off (one SYNC_WRITE).
    pub fn set_torque(&mut self, on: bool) -> Result<()> {
        let v = u8::from(on);
        let data: Vec<SyncWriteData<u8>> = self
            .ids
            .iter()
            .map(|&motor_id| SyncWriteData { motor_id, data: v })
            .collect();
        self.bus
            .sync_write_u8(addr::TORQUE_ENABLE, &data)
            .map_err(|e| Error::Io {
                what: format!("{}: torque {}", self.port, if on { "on" } else { "off" }),
                source: std::io::Error::other(e.to_string()),
            })?;
        self.torque = on;
        Ok(())
    }

    /// Whether torque is on.
    pub const fn torque(&self) -> bool {
        self.torque
    }

    /// Health and counters.
    pub fn health(&self) -> OutputHealth {
        let mut h = self.health.clone();
        h.connected = !self.lost;
        h
    }

    fn write_goals(&mut self, ticks: &[i32]) -> Result<()> {
        let data: Vec<SyncWriteData<u32>> = self
            .ids
            .iter()
            .zip(ticks)
            .map(|(&motor_id, &t)| SyncWriteData {
                motor_id,
                data: t as u32,
            })
            .collect();
        self.bus
            .sync_write_u32(addr::GOAL_POSITION, &data)
            .map_err(|e| Error::Io {
                what: format!("{}: goal positions", self.port),
                source: std::io::Error::other(e.to_string()),
            })
    }

    /// Reads current, velocity and position of every servo (one SYNC_READ).
    pub fn read_back(&mut self) -> Result<()> {
        let ids = self.ids.clone();
        let rs = self
            .bus
            .sync_read(&ids, addr::PRESENT_CURRENT, 10)
            .map_err(|e| Error::Io {
                what: format!("{}: reading present state", self.port),
                source: std::io::Error::other(e.to_string()),
            })?;
        if rs.len() != ids.len() {
            return Err(Error::ServosMissing {
                port: self.port.clone(),
                answered: rs.len(),
                asked: ids.len(),
            });
        }
        for ((r, j), s) in rs.iter().zip(&self.config.joints).zip(&mut self.state) {
            let d = &r.data;
            if d.len() != 10 {
                return Err(servo(j.id, format!("{} bytes of present state", d.len())));
            }
            let current = i16::from_le_bytes([d[0], d[1]]);
            let velocity = i32::from_le_bytes([d[2], d[3], d[4], d[5]]);
            let position = i32::from_le_bytes([d[6], d[7], d[8], d[9]]);
            *s = JointState {
                position: j.rad(position),
                velocity: f32::from(j.sign) * velocity as f32 * RAD_S_PER_UNIT,
                // An estimate: 1 N·m per A; the map's max_effort bounds what adapters ask.
                effort: f32::from(j.sign) * f32::from(current) * MA_PER_UNIT * 1e-3,
            };
        }
        self.health.received += 1;
        Ok(())
    }

    fn cycle(&mut self, commands: &[JointCommand]) -> Result<()> {
        let mut ticks = Vec::with_capacity(commands.len());
        for (c, j) in commands.iter().zip(&self.config.joints) {
            if !c.position.is_finite() || !(j.lower..=j.upper).contains(&c.position) {
                return Err(Error::TargetRefused {
                    driver: "dynamixel",
                    joint: j.name.clone(),
                    reason: format!("target {} outside {}..{}", c.position, j.lower, j.upper),
                });
            }
            let (lo, hi) = j.tick_range();
            ticks.push(j.ticks(c.position).clamp(lo, hi) as i32);
        }
        let relax = commands.iter().all(|c| c.stiffness <= 0.0);
        if relax == self.torque || self.lost {
            self.set_torque(!relax)?;
        }
        self.write_goals(&ticks)?;
        self.health.sent += 1;
        self.read_back()
    }
}

impl EndEffector for DynamixelHand {
    fn joints(&self) -> &[JointInfo] {
        &self.joints
    }

    fn command(&mut self, commands: &[JointCommand]) -> tasklib::Result<()> {
        if commands.len() != self.joints.len() {
            return Err(Error::CountMismatch {
                driver: "dynamixel",
                what: "commands",
                got: commands.len(),
                joints: self.joints.len(),
            }
            .into());
        }
        match self.cycle(commands) {
            Ok(()) => {
                self.lost = false;
                self.last_ok = Instant::now();
                Ok(())
            }
            Err(e @ Error::TargetRefused { .. }) => Err(e.into()),
            Err(e) => {
                if !self.lost {
                    self.health.losses += 1;
                }
                self.lost = true;
                self.health.last_error = Some(e.to_string());
                Err(Error::Lost {
                    peer: format!("dynamixel bus {} ({e})", self.port),
                    silent_ms: self.last_ok.elapsed().as_millis() as u64,
                    limit_ms: self.config.timeout_ms,
                }
                .into())
            }
        }
    }

    fn read_state(&self, out: &mut [JointState]) -> tasklib::Result<()> {
        if out.len() != self.state.len() {
            return Err(Error::CountMismatch {
                driver: "dynamixel",
                what: "state slots",
                got: out.len(),
                joints: self.state.len(),
            }
            .into());
        }
        out.copy_from_slice(&self.state);
        Ok(())
    }

    fn contacts(&self) -> Vec<LinkContact> {
        Vec::new()
    }

    fn time(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }

    fn health(&self) -> OutputHealth {
        DynamixelHand::health(self)
    }
}

impl Drop for DynamixelHand {
    fn drop(&mut self) {
        if self.torque && !self.lost {
            let _ = self.set_torque(false);
        }
    }
}
