//! The stale-input watchdog (docs/design.md invariant 3).

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand};
use nalgebra::SVector;

use crate::{JointLimiter, SafetyError};

/// Replaces a command by a stop request when the operator sample it came from is older than
/// the watchdog period (or its timestamps are not finite). Wraps a [`JointLimiter`], which
/// turns the stop request into a deceleration within the acceleration limit.
#[derive(Debug)]
pub struct Watchdog<L, const N: usize> {
    inner: L,
    period_s: f64,
    stale_commands: u64,
}

impl<D: ArmDriver<N>, const N: usize> Watchdog<JointLimiter<D, N>, N> {
    /// Wrap a limiter; inputs older than `period_s` seconds stop the arm.
    pub fn wrap(inner: JointLimiter<D, N>, period_s: f64) -> Result<Self, SafetyError> {
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(SafetyError::BadPeriod {
                what: "watchdog period",
                value: period_s,
            });
        }
        Ok(Self {
            inner,
            period_s,
            stale_commands: 0,
        })
    }

    /// The limiter inside.
    pub fn inner(&self) -> &JointLimiter<D, N> {
        &self.inner
    }

    /// The limiter inside, mutably.
    pub fn inner_mut(&mut self) -> &mut JointLimiter<D, N> {
        &mut self.inner
    }

    /// The watchdog period, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// Unwrap the limiter.
    pub fn into_inner(self) -> JointLimiter<D, N> {
        self.inner
    }

    /// Commands replaced by a stop so far.
    pub fn stale_commands(&self) -> u64 {
        self.stale_commands
    }
}

impl<D: ArmDriver<N>, const N: usize> ArmDriver<N> for Watchdog<JointLimiter<D, N>, N> {
    fn state(&self) -> JointState<N> {
        self.inner.state()
    }

    fn advance(&mut self, dt: f64) {
        self.inner.advance(dt);
    }

    fn command(&mut self, command: &JointVelocityCommand<N>) -> Result<(), DriverError> {
        let age = command.t - command.input_t;
        // A NaN timestamp fails the range check, so it counts as stale.
        let stale = !(0.0..=self.period_s).contains(&age);
        if !stale {
            return self.inner.command(command);
        }
        self.stale_commands += 1;
        let result = self.inner.command(&JointVelocityCommand {
            velocity: SVector::zeros(),
            ..*command
        });
        self.inner.mark_stale();
        result
    }
}
