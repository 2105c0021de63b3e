//! The arms a scenario drives: the simulated ones, or drivers the caller hands in
//! ([`ArmDrivers`]: a real UR over RTDE or a robot over Zenoh from the command line, or a lab's
//! own `ArmDriver` from its program). A handed-in driver must stand at the scenario's home pose;
//! the scenario puts it behind the same fault plan, supervisor and guard as a simulated arm.

use std::sync::Arc;

use anyhow::{Result, bail};
use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand};
use gauntlet_kinematics::Chain;
use gauntlet_sim::SimArm;
use nalgebra::SVector;

/// Simulated, or a driver handed in.
// The simulated arm, the common case, stays inline (it is stepped every tick); a driver is boxed.
#[allow(clippy::large_enum_variant)]
pub enum Arm {
    /// The simulated arm's joint loops, advanced by the scenario's physics step.
    Sim(SimArm),
    /// A driver of the caller's: its joint loops run by themselves (or in its `advance`).
    Driver(Box<dyn ArmDriver<6>>),
}

impl Arm {
    /// The physics step: the simulated arm advances; a driver does what its `advance` does.
    pub fn advance(&mut self, dt: f64) {
        match self {
            Self::Sim(a) => a.advance(dt),
            Self::Driver(d) => d.advance(dt),
        }
    }
}

impl ArmDriver<6> for Arm {
    fn state(&self) -> JointState<6> {
        match self {
            Self::Sim(a) => a.state(),
            Self::Driver(a) => a.state(),
        }
    }

    fn command(&mut self, command: &JointVelocityCommand<6>) -> Result<(), DriverError> {
        match self {
            Self::Sim(a) => a.command(command),
            Self::Driver(a) => a.command(command),
        }
    }

    fn advance(&mut self, dt: f64) {
        Arm::advance(self, dt);
    }
}

/// What a scenario tells a driver factory about the arm it wants.
#[derive(Debug)]
pub struct ArmSlot<'a> {
    /// The arm's index in the scenario (0 for a one-arm scenario, 0 and 1 for `a` and `b`).
    pub index: usize,
    /// Its name (`arm`, `a`, `b`), as `--fault` names it.
    pub name: &'a str,
    /// The pose the task starts at, rad: the driver's robot must stand there.
    pub home: SVector<f64, 6>,
    /// Its kinematic chain (joint names, limits) from the scenario's description.
    pub chain: &'a Chain,
}

/// Makes a driver for an arm slot, or says why it cannot.
pub type ArmFactory = dyn Fn(&ArmSlot<'_>) -> Result<Box<dyn ArmDriver<6>>> + Send + Sync;

/// The drivers of a scenario's arms: the simulated ones (the default), or a factory the caller
/// hands in, asked once per arm. `label` names the drivers in errors (`--robot ur://HOST`).
#[derive(Clone, Default)]
pub struct ArmDrivers {
    factory: Option<(String, Arc<ArmFactory>)>,
}

impl std::fmt::Debug for ArmDrivers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.factory {
            None => f.write_str("ArmDrivers(simulated)"),
            Some((label, _)) => write!(f, "ArmDrivers({label})"),
        }
    }
}

impl ArmDrivers {
    /// Drive every arm with what `factory` makes; `label` names them in errors.
    pub fn new(
        label: impl Into<String>,
        factory: impl Fn(&ArmSlot<'_>) -> Result<Box<dyn ArmDriver<6>>> + Send + Sync + 'static,
    ) -> Self {
        Self {
            factory: Some((label.into(), Arc::new(factory))),
        }
    }

    /// Whether the arms are the simulated ones.
    pub fn simulated(&self) -> bool {
        self.factory.is_none()
    }

    /// Arm `slot`'s driver: `sim()` when none was handed in, else the factory's, refused unless
    /// it stands at the slot's home pose (within 0.05 rad on every joint).
    pub fn make(&self, slot: &ArmSlot<'_>, sim: impl FnOnce() -> Result<SimArm>) -> Result<Arm> {
        let Some((label, factory)) = &self.factory else {
            return Ok(Arm::Sim(sim()?));
        };
        let driver = factory(slot)?;
        let q = driver.state().position;
        for j in 0..6 {
            if !((q[j] - slot.home[j]).abs() <= 0.05) {
                bail!(
                    "{label}: arm `{}` joint {} is at {:.1} deg, but the task starts at its home \
                     pose {:.1} deg; move the robot there first",
                    slot.name,
                    j + 1,
                    q[j].to_degrees(),
                    slot.home[j].to_degrees()
                );
            }
        }
        Ok(Arm::Driver(driver))
    }
}
