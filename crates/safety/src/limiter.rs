//! The joint limiter: position, velocity and acceleration limits and finite values
//! (docs/design.md invariant 1), as a wrapper around any arm driver.
//!
//! Strategy: *clamp*. Each joint's commanded velocity is clamped, in this order of
//! authority, to the window allowed by the acceleration limit from the previous command,
//! the velocity limit, and the braking bound toward each position limit
//! ([`crate::braking_speed`]). A command with any non-finite value is replaced by a stop
//! request for every joint (the robot decelerates, never jumps). The limiter integrates its
//! own commands for the position bound, starting from the measured position, so the bound
//! holds for the commands whatever the robot's tracking lag.

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand};
use nalgebra::SVector;

use crate::{ArmLimits, SafetyError, braking_speed};

/// What the supervisor did to one command, per joint (bit flags).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision<const N: usize> {
    /// Per joint: [`Decision::VELOCITY`] | [`Decision::ACCELERATION`] | [`Decision::POSITION`]
    /// | [`Decision::NON_FINITE`] | [`Decision::STALE`].
    pub flags: [u8; N],
}

impl<const N: usize> Decision<N> {
    /// The request exceeded the velocity limit.
    pub const VELOCITY: u8 = 1;
    /// The request changed faster than the acceleration limit allows.
    pub const ACCELERATION: u8 = 2;
    /// The request would have run into a position limit.
    pub const POSITION: u8 = 4;
    /// The request held NaN or an infinity; the arm was told to stop.
    pub const NON_FINITE: u8 = 8;
    /// The operator input was stale; the arm was told to stop.
    pub const STALE: u8 = 16;

    /// Whether any joint was altered.
    pub fn any(&self) -> bool {
        self.flags.iter().any(|f| *f != 0)
    }
}

/// Counts of supervisor interventions.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SupervisorStats {
    /// Commands passed to the robot.
    pub commands: u64,
    /// Commands changed by a velocity, acceleration or position limit.
    pub clamped_commands: u64,
    /// Commands changed because a position limit was near.
    pub position_clamps: u64,
    /// Commands that held a non-finite value.
    pub non_finite_commands: u64,
    /// Commands replaced by a stop because the input was stale.
    pub stale_commands: u64,
}

/// Limits every command passed to the inner driver.
#[derive(Debug)]
pub struct JointLimiter<D, const N: usize> {
    inner: D,
    limits: ArmLimits<N>,
    dt: f64,
    last_velocity: SVector<f64, N>,
    reference: Option<SVector<f64, N>>,
    decision: Decision<N>,
    stats: SupervisorStats,
}

impl<D: ArmDriver<N>, const N: usize> JointLimiter<D, N> {
    /// Wrap `inner`; commands are assumed to come every `period_s` seconds.
    pub fn new(inner: D, limits: ArmLimits<N>, period_s: f64) -> Result<Self, SafetyError> {
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(SafetyError::BadPeriod {
                what: "control period",
                value: period_s,
            });
        }
        Ok(Self {
            inner,
            limits,
            dt: period_s,
            last_velocity: SVector::zeros(),
            reference: None,
            decision: Decision { flags: [0; N] },
            stats: SupervisorStats::default(),
        })
    }

    /// The limits in force.
    pub fn limits(&self) -> &ArmLimits<N> {
        &self.limits
    }

    /// The wrapped driver.
    pub fn inner(&self) -> &D {
        &self.inner
    }

    /// Unwrap the driver.
    pub fn into_inner(self) -> D {
        self.inner
    }

    /// The wrapped driver, mutably (for simulation stepping; commands must go through
    /// [`ArmDriver::command`] on the limiter).
    pub fn inner_mut(&mut self) -> &mut D {
        &mut self.inner
    }

    /// What was decided for the last command.
    pub fn decision(&self) -> &Decision<N> {
        &self.decision
    }

    /// The velocity sent with the last command.
    pub fn last_command(&self) -> &SVector<f64, N> {
        &self.last_velocity
    }

    /// The configuration the commands sent so far lead to: the measured position at the
    /// first command, integrated with every limited velocity since (`None` before the first).
    pub fn reference(&self) -> Option<&SVector<f64, N>> {
        self.reference.as_ref()
    }

    /// Intervention counts.
    pub fn stats(&self) -> SupervisorStats {
        self.stats
    }

    /// The velocity [`JointLimiter::limit`] would send for `requested` now, without changing
    /// anything (a guard in front of the limiter checks where it leads).
    pub fn preview(&self, requested: &SVector<f64, N>) -> SVector<f64, N> {
        let q = self
            .reference
            .unwrap_or_else(|| self.inner.state().position);
        self.window(&q, requested).0
    }

    /// The limited velocity for `requested`, updating the limiter's state.
    pub fn limit(&mut self, requested: &SVector<f64, N>) -> SVector<f64, N> {
        let q = *self
            .reference
            .get_or_insert_with(|| self.inner.state().position);
        let finite = requested.iter().all(|v| v.is_finite());
        let (out, flags) = self.window(&q, requested);
        self.stats.commands += 1;
        if flags.iter().any(|f| f & !Decision::<N>::NON_FINITE != 0) {
            self.stats.clamped_commands += 1;
        }
        if flags.iter().any(|f| f & Decision::<N>::POSITION != 0) {
            self.stats.position_clamps += 1;
        }
        if !finite {
            self.stats.non_finite_commands += 1;
        }
        self.decision = Decision { flags };
        self.last_velocity = out;
        self.reference = Some(q + out * self.dt);
        out
    }

    /// The clamp itself: the limited velocity and the decision flags, from the reference `q`.
    fn window(
        &self,
        q: &SVector<f64, N>,
        requested: &SVector<f64, N>,
    ) -> (SVector<f64, N>, [u8; N]) {
        let finite = requested.iter().all(|v| v.is_finite());
        let l = &self.limits;
        let mut out = SVector::zeros();
        let mut flags = [0u8; N];
        for j in 0..N {
            let mut f = 0;
            let mut target = if finite {
                requested[j]
            } else {
                f |= Decision::<N>::NON_FINITE;
                0.0
            };
            let (a, vmax) = (l.acceleration_max[j], l.velocity_max[j]);
            if target.abs() > vmax {
                f |= Decision::<N>::VELOCITY;
                target = target.clamp(-vmax, vmax);
            }
            let prev = self.last_velocity[j];
            let (acc_lo, acc_hi) = (prev - a * self.dt, prev + a * self.dt);
            let pos_hi = braking_speed(l.position_max[j] - q[j], a, self.dt);
            let pos_lo = -braking_speed(q[j] - l.position_min[j], a, self.dt);
            let lo = acc_lo.max(-vmax).max(pos_lo);
            let hi = acc_hi.min(vmax).min(pos_hi);
            let v = if lo <= hi {
                let v = target.clamp(lo, hi);
                if v != target {
                    f |= if target > pos_hi || target < pos_lo {
                        Decision::<N>::POSITION
                    } else {
                        Decision::<N>::ACCELERATION
                    };
                }
                v
            } else {
                // Only reachable from a state that already broke a limit (e.g. started
                // outside the range): brake as hard as allowed.
                f |= Decision::<N>::POSITION;
                0.0f64.clamp(acc_lo, acc_hi)
            };
            out[j] = v;
            flags[j] = f;
        }
        (out, flags)
    }

    pub(crate) fn mark_stale(&mut self) {
        for f in &mut self.decision.flags {
            *f |= Decision::<N>::STALE;
        }
    }
}

impl<D: ArmDriver<N>, const N: usize> ArmDriver<N> for JointLimiter<D, N> {
    fn state(&self) -> JointState<N> {
        self.inner.state()
    }

    fn advance(&mut self, dt: f64) {
        self.inner.advance(dt);
    }

    fn command(&mut self, command: &JointVelocityCommand<N>) -> Result<(), DriverError> {
        let velocity = self.limit(&command.velocity);
        self.inner.command(&JointVelocityCommand {
            velocity,
            ..*command
        })
    }
}
