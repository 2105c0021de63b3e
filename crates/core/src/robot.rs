//! Robot joint states, commands and the arm driver trait.

use nalgebra::SVector;

/// Measured state of an `N`-joint robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointState<const N: usize> {
    /// Time of the measurement, seconds on the scenario clock.
    pub t: f64,
    /// Joint positions, rad (m for prismatic joints).
    pub position: SVector<f64, N>,
    /// Joint velocities, rad/s.
    pub velocity: SVector<f64, N>,
}

impl<const N: usize> JointState<N> {
    /// Positions then velocities, into `out` (2·N values: what `Stage::JointStates` records);
    /// returns the filled part.
    pub fn values<'a>(&self, out: &'a mut [f64]) -> &'a [f64] {
        let n = (2 * N).min(out.len());
        for (k, o) in out.iter_mut().take(n).enumerate() {
            *o = if k < N {
                self.position[k]
            } else {
                self.velocity[k - N]
            };
        }
        &out[..n]
    }

    /// The state packed as `[t, q…, q̇…]` (what the drivers' I/O threads share): `values`
    /// holds at least 1 + 2·N numbers.
    pub fn from_packed(values: &[f64]) -> Self {
        Self {
            t: values[0],
            position: SVector::from_fn(|j, _| values[1 + j]),
            velocity: SVector::from_fn(|j, _| values[1 + N + j]),
        }
    }

    /// A robot at rest at `position`.
    pub fn at_rest(t: f64, position: SVector<f64, N>) -> Self {
        Self {
            t,
            position,
            velocity: SVector::zeros(),
        }
    }
}

/// A joint-velocity command for an `N`-joint robot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointVelocityCommand<const N: usize> {
    /// Time the command is issued, seconds on the scenario clock.
    pub t: f64,
    /// Time of the oldest operator sample this command was computed from; the supervisor's
    /// watchdog compares it with `t` (docs/design.md invariant 3).
    pub input_t: f64,
    /// Commanded joint velocities, rad/s.
    pub velocity: SVector<f64, N>,
}

impl<const N: usize> JointVelocityCommand<N> {
    /// The first joint whose velocity is NaN or infinite, if any (a driver refuses such a
    /// command, naming the joint).
    pub fn first_non_finite(&self) -> Option<usize> {
        self.velocity.iter().position(|v| !v.is_finite())
    }
}

/// Errors from a device or robot driver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DriverError {
    /// The device stopped answering.
    #[error("{device}: disconnected ({reason})")]
    Disconnected {
        /// Which device.
        device: String,
        /// What was observed.
        reason: String,
    },
    /// The device sent something that is not a valid reading.
    #[error("{device}: bad data: {reason}")]
    BadData {
        /// Which device.
        device: String,
        /// What was wrong, naming the value.
        reason: String,
    },
    /// A command was refused by the driver.
    #[error("{device}: command refused: {reason}")]
    Refused {
        /// Which device.
        device: String,
        /// Why.
        reason: String,
    },
}

/// A robot arm that takes joint-velocity commands — simulated, UR RTDE, CAN CiA 402.
///
/// Safety limits are never implemented inside a driver: they are wrappers around any
/// `ArmDriver` (see `gauntlet-safety`).
pub trait ArmDriver<const N: usize>: Send {
    /// The newest measured joint state.
    fn state(&self) -> JointState<N>;
    /// Send a velocity command; the driver's own joint loops track it until the next one.
    fn command(&mut self, command: &JointVelocityCommand<N>) -> Result<(), DriverError>;
    /// The scenario's physics step of `dt` seconds: a simulated arm integrates its joint loops
    /// here; a real one moves by itself (the default does nothing).
    fn advance(&mut self, dt: f64) {
        let _ = dt;
    }
}

/// Any driver, boxed: what a scenario takes when the caller hands in its own.
impl<const N: usize> ArmDriver<N> for Box<dyn ArmDriver<N>> {
    fn state(&self) -> JointState<N> {
        (**self).state()
    }
    fn command(&mut self, command: &JointVelocityCommand<N>) -> Result<(), DriverError> {
        (**self).command(command)
    }
    fn advance(&mut self, dt: f64) {
        (**self).advance(dt);
    }
}
