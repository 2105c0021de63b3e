//! The arm a joint-velocity scenario drives: the simulated UR3e, or a real (or fake) UR over
//! RTDE (`gauntlet run --robot ur://HOST`).

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand};
use gauntlet_drivers::ur::UrRtdeArm;
use gauntlet_sim::SimArm;

/// Simulated or over RTDE.
// The simulated arm, the common case, stays inline (it is stepped every tick); the UR is boxed.
#[allow(clippy::large_enum_variant)]
pub enum Arm {
    /// The simulated UR3e joint loops, advanced by the scenario's physics step.
    Sim(SimArm),
    /// A UR controller: its own joint loops run in real time.
    Ur(Box<UrRtdeArm>),
}

impl Arm {
    /// The physics step: the simulated arm advances; a real one moves by itself.
    pub fn advance(&mut self, dt: f64) {
        if let Self::Sim(a) = self {
            a.advance(dt);
        }
    }
}

impl ArmDriver<6> for Arm {
    fn state(&self) -> JointState<6> {
        match self {
            Self::Sim(a) => a.state(),
            Self::Ur(a) => a.state(),
        }
    }

    fn command(&mut self, command: &JointVelocityCommand<6>) -> Result<(), DriverError> {
        match self {
            Self::Sim(a) => a.command(command),
            Self::Ur(a) => a.command(command),
        }
    }
}
