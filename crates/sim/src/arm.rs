//! A simulated arm: per-joint velocity loops on a motor model.

use gauntlet_core::{ArmDriver, DriverError, JointState, JointVelocityCommand};
use nalgebra::SVector;

/// One joint's drive: motor, friction, torque limit and its PI velocity loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointDrive {
    /// Inertia seen at the joint (link and reflected rotor), kg·m².
    pub inertia: f64,
    /// Viscous friction, N·m·s/rad.
    pub viscous: f64,
    /// Coulomb friction, N·m.
    pub coulomb: f64,
    /// Torque limit, N·m.
    pub torque_max: f64,
    /// Proportional gain of the velocity loop, N·m·s/rad.
    pub kp: f64,
    /// Integral gain, N·m/rad.
    pub ki: f64,
}

impl JointDrive {
    /// An industrial arm's drives from each joint's reflected inertia (kg·m²) and torque limit
    /// (N·m): viscous friction 4 × the inertia, Coulomb friction 2 % of the limit, a 15 Hz
    /// velocity loop.
    pub fn arm<const N: usize>(inertia: [f64; N], effort: [f64; N]) -> [JointDrive; N] {
        std::array::from_fn(|j| {
            Self::tuned(
                inertia[j],
                inertia[j] * 4.0,
                effort[j] * 0.02,
                effort[j],
                15.0,
            )
        })
    }

    /// A drive tuned for a velocity-loop bandwidth of `bandwidth_hz`.
    pub fn tuned(
        inertia: f64,
        viscous: f64,
        coulomb: f64,
        torque_max: f64,
        bandwidth_hz: f64,
    ) -> Self {
        let w = 2.0 * std::f64::consts::PI * bandwidth_hz;
        Self {
            inertia,
            viscous,
            coulomb,
            torque_max,
            kp: inertia * w,
            ki: inertia * w * w / 4.0,
        }
    }
}

/// A simulated `N`-joint arm taking velocity commands.
#[derive(Debug, Clone)]
pub struct SimArm<const N: usize = 6> {
    state: JointState<N>,
    target: SVector<f64, N>,
    integral: SVector<f64, N>,
    drives: [JointDrive; N],
    position_min: SVector<f64, N>,
    position_max: SVector<f64, N>,
    substep_s: f64,
    connected: bool,
}

impl SimArm<6> {
    /// A UR3e-like arm (torque limits 56, 56, 28, 12, 12, 12 N·m; REFERENCES.md) at rest at
    /// `q`, with its joint limits of ±2π (elbow ±π).
    pub fn ur3e(q: SVector<f64, 6>) -> Self {
        let drives = JointDrive::arm(
            [0.35, 0.35, 0.12, 0.02, 0.02, 0.01],
            [56.0, 56.0, 28.0, 12.0, 12.0, 12.0],
        );
        let tau = 2.0 * std::f64::consts::PI;
        let max = SVector::from([tau, tau, std::f64::consts::PI, tau, tau, tau]);
        Self::new(q, drives, -max, max)
    }
}

impl<const N: usize> SimArm<N> {
    /// An arm at rest at `q`.
    pub fn new(
        q: SVector<f64, N>,
        drives: [JointDrive; N],
        position_min: SVector<f64, N>,
        position_max: SVector<f64, N>,
    ) -> Self {
        Self {
            state: JointState::at_rest(0.0, q),
            target: SVector::zeros(),
            integral: SVector::zeros(),
            drives,
            position_min,
            position_max,
            substep_s: 0.000_25,
            connected: true,
        }
    }

    /// The arm `chain` describes, at rest at `q`: its joint limits and, as the drives' torque
    /// limits, its joints' `effort`s (the URDF's), each joint's reflected inertia (kg·m²)
    /// given ([`JointDrive::arm`]). `None` if the chain has not `N` joints.
    pub fn from_chain(
        q: SVector<f64, N>,
        inertia: [f64; N],
        chain: &gauntlet_kinematics::Chain,
    ) -> Option<Self> {
        let lim = chain.limits();
        (lim.len() == N).then(|| {
            Self::new(
                q,
                JointDrive::arm(inertia, std::array::from_fn(|j| lim[j].effort)),
                SVector::from_fn(|j, _| lim[j].lower),
                SVector::from_fn(|j, _| lim[j].upper),
            )
        })
    }

    /// Simulate a cable pull: later commands fail with `Disconnected`.
    pub fn disconnect(&mut self) {
        self.connected = false;
        self.target = SVector::zeros();
    }

    /// Advance the physics by `dt` seconds (in sub-steps of 0.25 ms).
    pub fn advance(&mut self, dt: f64) {
        let steps = (dt / self.substep_s).ceil().max(1.0) as usize;
        let h = dt / steps as f64;
        for _ in 0..steps {
            for j in 0..N {
                let d = &self.drives[j];
                let v = self.state.velocity[j];
                let err = self.target[j] - v;
                let unsat = d.kp * err + d.ki * self.integral[j];
                let torque = unsat.clamp(-d.torque_max, d.torque_max);
                // Anti-windup: integrate only while the drive is not saturated.
                if torque == unsat {
                    self.integral[j] += err * h;
                }
                let friction = d.viscous * v + d.coulomb * (v / 0.01).tanh();
                let v_next = v + (torque - friction) / d.inertia * h;
                let mut q_next = self.state.position[j] + v_next * h;
                let mut v_out = v_next;
                if q_next > self.position_max[j] || q_next < self.position_min[j] {
                    q_next = q_next.clamp(self.position_min[j], self.position_max[j]);
                    v_out = 0.0;
                }
                self.state.position[j] = q_next;
                self.state.velocity[j] = v_out;
            }
        }
        self.state.t += dt;
    }
}

impl<const N: usize> ArmDriver<N> for SimArm<N> {
    fn state(&self) -> JointState<N> {
        self.state
    }

    fn advance(&mut self, dt: f64) {
        SimArm::advance(self, dt);
    }

    fn command(&mut self, command: &JointVelocityCommand<N>) -> Result<(), DriverError> {
        if !self.connected {
            return Err(DriverError::Disconnected {
                device: "sim arm".into(),
                reason: "simulated disconnect".into(),
            });
        }
        if let Some(j) = command.first_non_finite() {
            return Err(DriverError::Refused {
                device: "sim arm".into(),
                reason: format!("joint {} velocity {}", j + 1, command.velocity[j]),
            });
        }
        self.target = command.velocity;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_arm_from_its_chain_takes_the_chains_limits_and_efforts() {
        let urdf = include_str!("../../../assets/robots/staubli_tx90.urdf");
        let chain = gauntlet_kinematics::Chain::from_urdf(urdf, "base_link", "tool0").unwrap();
        let arm = SimArm::<6>::from_chain(SVector::zeros(), [1.0; 6], &chain).unwrap();
        for (j, lim) in chain.limits().iter().enumerate() {
            assert_eq!(arm.drives[j].torque_max, lim.effort);
            assert_eq!(
                (arm.position_min[j], arm.position_max[j]),
                (lim.lower, lim.upper)
            );
        }
        // A chain of another length is not this arm.
        assert!(SimArm::<5>::from_chain(SVector::zeros(), [1.0; 5], &chain).is_none());
    }

    #[test]
    fn tracks_a_step_and_stops_at_hard_limits() {
        let mut arm = SimArm::ur3e(SVector::zeros());
        let v = SVector::from([1.0, -1.0, 2.0, 3.0, -3.0, 1.0]);
        arm.command(&JointVelocityCommand {
            t: 0.0,
            input_t: 0.0,
            velocity: v,
        })
        .expect("connected");
        for _ in 0..250 {
            arm.advance(0.002);
        }
        assert!(
            (arm.state().velocity - v).abs().max() < 0.02,
            "{}",
            arm.state().velocity
        );
        for _ in 0..2000 {
            arm.advance(0.002);
        }
        // Joint 3 (elbow) ran into its +π stop.
        assert_eq!(arm.state().position[2], std::f64::consts::PI);
        assert_eq!(arm.state().velocity[2], 0.0);
    }

    #[test]
    fn refuses_nan_and_reports_disconnect() {
        let mut arm = SimArm::ur3e(SVector::zeros());
        let mut v = SVector::zeros();
        v[1] = f64::NAN;
        assert!(
            arm.command(&JointVelocityCommand {
                t: 0.0,
                input_t: 0.0,
                velocity: v
            })
            .is_err()
        );
        arm.disconnect();
        assert!(matches!(
            arm.command(&JointVelocityCommand {
                t: 0.0,
                input_t: 0.0,
                velocity: SVector::zeros()
            }),
            Err(DriverError::Disconnected { .. })
        ));
    }
}
