#![doc = include_str!("../README.md")]

pub mod collision;
pub mod guard;
mod limiter;
mod limits;
mod watchdog;

pub use limiter::{Decision, JointLimiter, SupervisorStats};
pub use limits::{ArmLimits, SafetyError, braking_speed};
pub use watchdog::Watchdog;

/// The supervisor stack every scenario runs through: the watchdog outside, the joint
/// limiter inside, so a stale input becomes a stop request that the limiter then
/// decelerates within the acceleration limit.
pub type Supervisor<D, const N: usize> = Watchdog<JointLimiter<D, N>, N>;

impl<D: gauntlet_core::ArmDriver<N>, const N: usize> Supervisor<D, N> {
    /// Wrap `driver` with limits for commands every `period_s` seconds and a watchdog that
    /// stops the arm when the operator's input is older than `watchdog_s`.
    pub fn new(
        driver: D,
        limits: ArmLimits<N>,
        period_s: f64,
        watchdog_s: f64,
    ) -> Result<Self, SafetyError> {
        Watchdog::wrap(JointLimiter::new(driver, limits, period_s)?, watchdog_s)
    }

    /// What the limiter decided for the last command (flags per joint).
    pub fn decision(&self) -> &Decision<N> {
        self.inner().decision()
    }

    /// Counts of interventions since start.
    pub fn stats(&self) -> SupervisorStats {
        let mut s = self.inner().stats();
        s.stale_commands = self.stale_commands();
        s
    }
}
