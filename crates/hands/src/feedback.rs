//! Force feedback (seed 001, Sec. III.C): each fingertip's force from the joint torques,
//! F = J_F⁻ᵀ τ_ext, sent at the control rate to a haptic device — a CyberGrasp gives one
//! unipolar force per finger (its cable only pulls), 0–12 N.

use gauntlet_core::DriverError;

use crate::kin::{tip_force, tip_jacobian};
use crate::model::HandModel;

/// Fingers of a CyberGrasp, thumb to little.
pub const CYBERGRASP_FINGERS: usize = 5;

/// Largest CyberGrasp force, N (seed 001).
pub const CYBERGRASP_MAX_N: f64 = 12.0;

/// The operator's fingers, in a CyberGrasp's order.
pub const OPERATOR_FINGERS: [&str; CYBERGRASP_FINGERS] =
    ["thumb", "index", "middle", "ring", "little"];

/// A haptic device that renders one force per operator finger.
pub trait Haptics: Send {
    /// Render `forces` (N, one per finger, thumb to little) at scenario time `t` s.
    fn send(&mut self, t: f64, forces: &[f64; CYBERGRASP_FINGERS]) -> Result<(), DriverError>;
}

/// A simulated CyberGrasp: clamps as the device does and keeps everything it received.
#[derive(Debug, Default, Clone)]
pub struct CyberGraspDouble {
    /// Every command, as rendered: (time s, forces N).
    pub received: Vec<(f64, [f64; CYBERGRASP_FINGERS])>,
}

impl Haptics for CyberGraspDouble {
    fn send(&mut self, t: f64, forces: &[f64; CYBERGRASP_FINGERS]) -> Result<(), DriverError> {
        let mut rendered = [0.0; CYBERGRASP_FINGERS];
        for (r, f) in rendered.iter_mut().zip(forces) {
            // A cable pulls only; a non-finite command renders nothing.
            *r = if f.is_finite() {
                f.clamp(0.0, CYBERGRASP_MAX_N)
            } else {
                0.0
            };
        }
        self.received.push((t, rendered));
        Ok(())
    }
}

/// Which robot finger feeds each operator finger (by name; the HIT/DLR and SAH have no
/// little finger, so it gets nothing).
pub fn finger_routing(model: &HandModel) -> [Option<usize>; CYBERGRASP_FINGERS] {
    OPERATOR_FINGERS.map(|name| model.finger(name))
}

/// The force per operator finger from the external torques of the hand's degrees of freedom:
/// |J_F⁻ᵀ τ_ext| per robot finger, routed by [`finger_routing`].
pub fn cybergrasp_forces(
    model: &HandModel,
    dofs: &[f64],
    tau_ext: &[f64],
) -> [f64; CYBERGRASP_FINGERS] {
    let mut out = [0.0; CYBERGRASP_FINGERS];
    for (o, f) in out.iter_mut().zip(finger_routing(model)) {
        let Some(f) = f else { continue };
        let jac = tip_jacobian(&model.fingers[f], dofs);
        let mut tau = [0.0; crate::kin::FINGER_DOFS];
        for c in 0..jac.n {
            tau[c] = tau_ext[jac.dofs[c]];
        }
        *o = tip_force(&jac, &tau[..jac.n]).norm();
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_double_renders_unipolar_forces_within_range() {
        let mut g = CyberGraspDouble::default();
        g.send(0.001, &[-3.0, 5.0, 40.0, f64::NAN, 0.0]).unwrap();
        assert_eq!(
            g.received,
            vec![(0.001, [0.0, 5.0, CYBERGRASP_MAX_N, 0.0, 0.0])]
        );
    }

    #[test]
    fn a_fingertip_force_comes_back_from_the_torques_it_causes() {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let mut q = vec![0.0; model.dofs()];
        for (d, (lo, hi)) in model.dof_limits.iter().enumerate() {
            q[d] = lo + 0.35 * (hi - lo);
        }
        let index = model.finger("index").unwrap();
        let jac = tip_jacobian(&model.fingers[index], &q);
        let push = nalgebra::Vector3::new(0.0, 3.0, -1.0);
        let mut tau = vec![0.0; model.dofs()];
        for c in 0..jac.n {
            tau[jac.dofs[c]] = jac.m.column(c).dot(&push);
        }
        let f = cybergrasp_forces(&model, &q, &tau);
        assert!((f[1] - push.norm()).abs() < 1e-3 * push.norm(), "{f:?}");
        assert_eq!((f[0], f[2], f[4]), (0.0, 0.0, 0.0));
    }
}
