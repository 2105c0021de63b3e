//! Finger kinematics in the palm frame: link frames, the fingertip, the fingertip Jacobian over
//! the finger's degrees of freedom (coupled joints folded in), and seed 001's fingertip force
//! from joint torques, F = J_F⁻ᵀ τ.

use nalgebra::{Isometry3, Matrix3, SMatrix, Translation3, UnitQuaternion, Vector3};

use crate::model::{Finger, HandModel, joint_angle};

/// Most degrees of freedom one finger may follow (the thumb: base, abduction, two flexions).
pub const FINGER_DOFS: usize = 4;

/// Most joints one finger may have.
pub const FINGER_JOINTS: usize = 6;

/// A fingertip's Jacobian over its finger's degrees of freedom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipJacobian {
    /// Which degrees of freedom of the hand the columns are, in order (`n` of them).
    pub dofs: [usize; FINGER_DOFS],
    /// How many columns are used.
    pub n: usize,
    /// ∂tip/∂q, m/rad, in the palm frame (columns past `n` are zero).
    pub m: SMatrix<f64, 3, FINGER_DOFS>,
}

/// Each link's frame in the palm frame, for these degrees of freedom; returns how many.
pub fn link_frames(
    finger: &Finger,
    dofs: &[f64],
    out: &mut [Isometry3<f64>; FINGER_JOINTS],
) -> usize {
    let mut frame = finger.palm_from_base;
    for (k, j) in finger.joints.iter().enumerate().take(FINGER_JOINTS) {
        let q = joint_angle(j, dofs);
        frame *= Isometry3::from_parts(
            Translation3::from(j.origin),
            UnitQuaternion::from_axis_angle(&j.axis, q),
        );
        out[k] = frame;
    }
    finger.joints.len().min(FINGER_JOINTS)
}

/// The fingertip of `finger` in the palm frame, m.
pub fn fingertip(finger: &Finger, dofs: &[f64]) -> Vector3<f64> {
    let mut frames = [Isometry3::identity(); FINGER_JOINTS];
    let n = link_frames(finger, dofs, &mut frames);
    (frames[n - 1] * nalgebra::Point3::from(finger.tip)).coords
}

/// The fingertip Jacobian of `finger` (columns: its degrees of freedom, in the order
/// [`Finger::dofs`] gives).
pub fn tip_jacobian(finger: &Finger, dofs: &[f64]) -> TipJacobian {
    let mut frames = [Isometry3::identity(); FINGER_JOINTS];
    let n = link_frames(finger, dofs, &mut frames);
    let tip = (frames[n - 1] * nalgebra::Point3::from(finger.tip)).coords;
    let mut jac = TipJacobian {
        dofs: [0; FINGER_DOFS],
        n: 0,
        m: SMatrix::zeros(),
    };
    for (k, j) in finger.joints.iter().enumerate().take(n) {
        let (dof, ratio) = j.follows();
        let col = match jac.dofs[..jac.n].iter().position(|&d| d == dof) {
            Some(c) => c,
            None if jac.n < FINGER_DOFS => {
                jac.dofs[jac.n] = dof;
                jac.n += 1;
                jac.n - 1
            }
            None => continue,
        };
        let axis = frames[k].rotation * j.axis.into_inner();
        let lever = tip - frames[k].translation.vector;
        let v = axis.cross(&lever) * ratio;
        for r in 0..3 {
            jac.m[(r, col)] += v[r];
        }
    }
    jac
}

/// Damping of the least-squares inverse in [`tip_force`], m (keeps the force bounded where a
/// straight finger makes the Jacobian singular).
pub const FORCE_DAMPING: f64 = 1e-3;

/// Seed 001's fingertip force from the torques of the finger's degrees of freedom,
/// F = J_F⁻ᵀ τ, solved in the damped least-squares sense F = (J Jᵀ + λ²I)⁻¹ J τ (exact when J
/// is square and well conditioned; the thumb's four columns make it a least-squares fit).
/// `tau` holds one torque per Jacobian column, N·m; the force is what the fingertip applies
/// to the world, N, in the palm frame.
pub fn tip_force(jac: &TipJacobian, tau: &[f64]) -> Vector3<f64> {
    let mut jt = Vector3::zeros();
    for c in 0..jac.n {
        jt += jac.m.column(c) * tau[c];
    }
    let jjt: Matrix3<f64> = jac.m * jac.m.transpose() + Matrix3::identity() * FORCE_DAMPING.powi(2);
    jjt.cholesky().map_or_else(Vector3::zeros, |c| c.solve(&jt))
}

/// The actuator torque per degree of freedom that holds the fingers still against gravity
/// (`gravity` in the palm frame, m/s²): minus the torque the links' weights put on each joint,
/// summed onto its degree of freedom by virtual work (a coupled joint's by its ratio). Each
/// link's mass sits at the middle of its segment.
pub fn gravity_torques(model: &HandModel, dofs: &[f64], gravity: &Vector3<f64>, out: &mut [f64]) {
    out.iter_mut().for_each(|t| *t = 0.0);
    let mut frames = [Isometry3::identity(); FINGER_JOINTS];
    for f in &model.fingers {
        let n = link_frames(f, dofs, &mut frames);
        for k in 0..n {
            let j = &f.joints[k];
            let (dof, ratio) = j.follows();
            let axis = frames[k].rotation * j.axis.into_inner();
            let origin = frames[k].translation.vector;
            let mut tau = 0.0;
            for i in k..n {
                let link = &f.joints[i];
                let centre =
                    (frames[i] * nalgebra::Point3::new(0.0, 0.0, 0.5 * link.length)).coords;
                tau += axis.dot(&(centre - origin).cross(&(gravity * link.mass)));
            }
            out[dof] -= ratio * tau;
        }
    }
}

/// Per-finger inverse kinematics: move `finger`'s degrees of freedom in `dofs` (the others are
/// untouched) so its tip approaches `target` (palm frame, m), by damped least squares over its
/// coupled Jacobian, within the joints' limits. Returns the remaining distance, m.
pub fn reach(
    model: &HandModel,
    finger: usize,
    target: &Vector3<f64>,
    dofs: &mut [f64],
    movable: &dyn Fn(usize) -> bool,
    iterations: usize,
) -> f64 {
    let f = &model.fingers[finger];
    let mut err = target - fingertip(f, dofs);
    for _ in 0..iterations {
        if err.norm() < 1e-5 {
            break;
        }
        let mut jac = tip_jacobian(f, dofs);
        for c in 0..jac.n {
            if !movable(jac.dofs[c]) {
                jac.m.column_mut(c).fill(0.0);
            }
        }
        let jjt: Matrix3<f64> = jac.m * jac.m.transpose() + Matrix3::identity() * 1e-4;
        let Some(y) = jjt.cholesky().map(|c| c.solve(&err)) else {
            break;
        };
        for c in 0..jac.n {
            let d = jac.dofs[c];
            let (lo, hi) = model.dof_limits[d];
            // A step of at most 0.2 rad keeps the linearisation honest.
            let step = jac.m.column(c).dot(&y).clamp(-0.2, 0.2);
            dofs[d] = (dofs[d] + step).clamp(lo, hi);
        }
        err = target - fingertip(f, dofs);
    }
    err.norm()
}

/// Every fingertip of `model` in the palm frame.
pub fn fingertips(model: &HandModel, dofs: &[f64]) -> Vec<Vector3<f64>> {
    model.fingers.iter().map(|f| fingertip(f, dofs)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(model: &HandModel, pick: impl Fn(usize) -> f64) -> Vec<f64> {
        (0..model.dofs())
            .map(|d| {
                let (lo, hi) = model.dof_limits[d];
                lo + (hi - lo) * pick(d)
            })
            .collect()
    }

    #[test]
    fn jacobian_matches_finite_differences_with_couplings() {
        for name in ["hit-dlr", "sah"] {
            let model = HandModel::embedded(name).unwrap();
            let q = pose(&model, |d| 0.2 + 0.05 * (d % 7) as f64);
            for f in &model.fingers {
                let jac = tip_jacobian(f, &q);
                assert_eq!(jac.n, f.dofs().len());
                for c in 0..jac.n {
                    let h = 1e-6;
                    let (mut a, mut b) = (q.clone(), q.clone());
                    a[jac.dofs[c]] += h;
                    b[jac.dofs[c]] -= h;
                    let fd = (fingertip(f, &a) - fingertip(f, &b)) / (2.0 * h);
                    assert!(
                        (fd - jac.m.column(c)).norm() < 1e-7,
                        "{name} {} column {c}",
                        f.name
                    );
                }
            }
        }
    }

    #[test]
    fn force_from_torques_inverts_the_transpose_jacobian() {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let q = pose(&model, |_| 0.4);
        for f in &model.fingers {
            let jac = tip_jacobian(f, &q);
            let force = Vector3::new(1.5, -4.0, 2.0);
            // τ = Jᵀ F: the torques a fingertip force F produces at the joints.
            let tau: Vec<f64> = (0..jac.n).map(|c| jac.m.column(c).dot(&force)).collect();
            let back = tip_force(&jac, &tau);
            assert!(
                (back - force).norm() < 1e-3 * force.norm(),
                "{}: {back} vs {force}",
                f.name
            );
        }
    }

    #[test]
    fn gravity_torques_match_the_potential_energy_gradient() {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let q = pose(&model, |d| 0.3 + 0.04 * (d % 5) as f64);
        let g = Vector3::new(0.0, -9.81, -2.0);
        // Potential energy V(q) = -Σ m g·c: the holding torque is ∂V/∂q.
        let energy = |q: &[f64]| -> f64 {
            let mut frames = [Isometry3::identity(); FINGER_JOINTS];
            let mut v = 0.0;
            for f in &model.fingers {
                let n = link_frames(f, q, &mut frames);
                for i in 0..n {
                    let c = (frames[i] * nalgebra::Point3::new(0.0, 0.0, 0.5 * f.joints[i].length))
                        .coords;
                    v -= f.joints[i].mass * g.dot(&c);
                }
            }
            v
        };
        let mut tau = vec![0.0; model.dofs()];
        gravity_torques(&model, &q, &g, &mut tau);
        for d in 0..model.dofs() {
            let h = 1e-6;
            let (mut a, mut b) = (q.clone(), q.clone());
            a[d] += h;
            b[d] -= h;
            let fd = (energy(&a) - energy(&b)) / (2.0 * h);
            assert!(
                (fd - tau[d]).abs() < 1e-7,
                "{}: {fd} vs {}",
                model.dof_names[d],
                tau[d]
            );
        }
    }

    #[test]
    fn reach_puts_a_fingertip_on_a_reachable_target_within_limits() {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let f = model.finger("index").unwrap();
        let goal = pose(&model, |d| 0.3 + 0.1 * (d % 3) as f64);
        let target = fingertip(&model.fingers[f], &goal);
        let mut q = pose(&model, |_| 0.5);
        let before = q.clone();
        let left = reach(&model, f, &target, &mut q, &|_| true, 100);
        assert!(left < 1e-4, "{left}");
        for d in 0..model.dofs() {
            let (lo, hi) = model.dof_limits[d];
            assert!(q[d] >= lo && q[d] <= hi);
            if !model.fingers[f].dofs().contains(&d) {
                assert_eq!(q[d], before[d], "another finger moved");
            }
        }
    }

    #[test]
    fn a_straight_finger_gives_a_bounded_force() {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let q = vec![0.0; model.dofs()];
        let f = &model.fingers[model.finger("index").unwrap()];
        let jac = tip_jacobian(f, &q);
        let force = tip_force(&jac, &[0.1, 0.1, 0.1]);
        assert!(force.iter().all(|x| x.is_finite()) && force.norm() < 1e4);
    }
}
