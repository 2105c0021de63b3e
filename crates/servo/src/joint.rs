//! The guarded joint-velocity path (seed 000): each requested joint velocity is previewed
//! through the joint limiter; where it would take the arm, and the braking path from there,
//! must pass the configuration guard, or the arm brakes along the path validated before. Every
//! sent configuration is audited.

use gauntlet_core::{ArmDriver, DriverError, JointVelocityCommand, Stage, Tap};
use gauntlet_safety::Supervisor;
use gauntlet_safety::guard::{ConfigurationGuard, Verdict, braking_offset, coordinated_brake};
use nalgebra::SVector;
use serde::Serialize;

/// What the guard did on a joint-velocity path.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct GuardCounts {
    /// Commands replaced by coordinated braking because where they led (or the braking path from
    /// there) was refused.
    pub braked: u64,
    /// Commands sent whose configuration (the limiter's reference) collides or leaves the
    /// workspace: the audit. Must be 0.
    pub invalid_configurations_sent: u64,
}

/// Send `command` to robot `index` of `guard` through `arm`, then audit: unless the limiter's
/// new reference (where the sent commands lead) is exactly the configuration the guard just
/// validated, it is checked again. Records the command and the supervisor's decision. Returns
/// whether an invalid configuration was sent.
pub fn send_audited<D: ArmDriver<N>, const N: usize>(
    arm: &mut Supervisor<D, N>,
    guard: &mut ConfigurationGuard<N>,
    index: usize,
    command: &JointVelocityCommand<N>,
    validated: Option<SVector<f64, N>>,
    tap: &mut impl Tap,
) -> Result<bool, DriverError> {
    arm.command(command)?;
    let stage = index as u8;
    tap.record(
        Stage::Command(stage),
        command.t,
        arm.inner().last_command().as_slice(),
    );
    let flags = arm.decision().flags.map(f64::from);
    tap.record(Stage::SupervisorDecision(stage), command.t, &flags);
    Ok(match arm.inner().reference().copied() {
        Some(sent) if validated != Some(sent) => !guard.is_free(index, &sent),
        _ => false,
    })
}

/// One step of bringing robot `index` to rest (a stopping run: Ctrl-C, a vanished device):
/// coordinated braking from the last command (every joint slowed by the same fraction, within
/// the acceleration limits `acceleration`, along the path the guard last validated), sent and
/// audited like any command. Returns whether the command sent is zero (the arm is commanded
/// to rest) and whether an invalid configuration was sent.
pub fn brake_to_rest<D: ArmDriver<N>, const N: usize>(
    arm: &mut Supervisor<D, N>,
    guard: &mut ConfigurationGuard<N>,
    index: usize,
    acceleration: &SVector<f64, N>,
    dt: f64,
    t: f64,
    tap: &mut impl Tap,
) -> Result<(bool, bool), DriverError> {
    let velocity = coordinated_brake(arm.inner().last_command(), acceleration, dt);
    // A stopping command is never stale: it is the stop the watchdog would ask for.
    let command = JointVelocityCommand {
        t,
        input_t: t,
        velocity,
    };
    let invalid = send_audited(arm, guard, index, &command, None, tap)?;
    Ok((
        arm.inner().last_command().iter().all(|v| *v == 0.0),
        invalid,
    ))
}

/// A joint-velocity teleoperated arm behind the configuration guard and the supervisor.
pub struct GuardedJoints<D, const N: usize> {
    arm: Supervisor<D, N>,
    index: usize,
    acceleration: SVector<f64, N>,
    dt: f64,
    counts: GuardCounts,
}

impl<D: ArmDriver<N>, const N: usize> GuardedJoints<D, N> {
    /// Robot `index` of the guard, driven through `arm` every `dt` seconds with acceleration
    /// limits `acceleration` (rad/s², the limiter's).
    pub fn new(
        arm: Supervisor<D, N>,
        index: usize,
        acceleration: SVector<f64, N>,
        dt: f64,
    ) -> Self {
        Self {
            arm,
            index,
            acceleration,
            dt,
            counts: GuardCounts::default(),
        }
    }

    /// The supervised arm.
    pub fn arm(&self) -> &Supervisor<D, N> {
        &self.arm
    }

    /// The supervised arm, to advance a simulated driver.
    pub fn arm_mut(&mut self) -> &mut Supervisor<D, N> {
        &mut self.arm
    }

    /// What the guard did so far.
    pub fn counts(&self) -> GuardCounts {
        self.counts
    }

    /// One step of bringing the arm to rest ([`brake_to_rest`]); `true` once it is commanded
    /// to rest.
    pub fn brake(
        &mut self,
        t: f64,
        guard: &mut ConfigurationGuard<N>,
        tap: &mut impl Tap,
    ) -> Result<bool, DriverError> {
        let (rest, invalid) = brake_to_rest(
            &mut self.arm,
            guard,
            self.index,
            &self.acceleration,
            self.dt,
            t,
            tap,
        )?;
        self.counts.invalid_configurations_sent += u64::from(invalid);
        Ok(rest)
    }

    /// Send `command` (recorded as `Command(index)` and `SupervisorDecision(index)`): where the
    /// limiter would take the arm with it, and the braking path from there, must pass `guard`;
    /// otherwise the arm brakes along the path validated with the previous command.
    pub fn send(
        &mut self,
        command: JointVelocityCommand<N>,
        guard: &mut ConfigurationGuard<N>,
        tap: &mut impl Tap,
    ) -> Result<(), DriverError> {
        let limiter = self.arm.inner();
        let r = limiter
            .reference()
            .copied()
            .unwrap_or_else(|| self.arm.state().position);
        let v = limiter.preview(&command.velocity);
        let next = r + v * self.dt;
        let stop = braking_offset(&v, &self.acceleration, self.dt);
        let verdict = guard.assess(self.index, &r, &next, &nalgebra::Vector6::zeros(), &stop);
        let (command, validated) = if verdict == Verdict::Valid {
            guard.commit(self.index, next);
            (command, Some(next))
        } else {
            self.counts.braked += 1;
            let velocity = coordinated_brake(limiter.last_command(), &self.acceleration, self.dt);
            (
                JointVelocityCommand {
                    velocity,
                    ..command
                },
                None,
            )
        };
        if send_audited(&mut self.arm, guard, self.index, &command, validated, tap)? {
            self.counts.invalid_configurations_sent += 1;
        }
        Ok(())
    }
}
