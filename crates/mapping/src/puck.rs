//! Seed 001's SpaceMouse → TCP velocity: the puck's six axes, each through a dead band and its
//! own scale (optionally only the dominant axis, as 3-D mice offer for novices), as a twist of
//! the tool centre point, integrated into the TCP target the arm's pose servo follows — the same
//! guarded servo the wrist trackers feed (`gauntlet-servo`).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// How the puck's axes become a twist.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PuckParams {
    /// Counts at full deflection (spacenavd reports about ±350 for a SpaceNavigator).
    pub full_scale: f64,
    /// Dead band, as a fraction of full deflection: below it an axis reads 0; above it the
    /// axis rises from 0, so the twist has no step at the band's edge.
    pub deadband: f64,
    /// Per-axis scale and sign (x, y, z, rx, ry, rz), applied to the dead-banded deflection.
    pub axis_scale: [f64; 6],
    /// Linear speed at full deflection, m/s.
    pub max_linear_m_s: f64,
    /// Angular speed at full deflection, rad/s.
    pub max_angular_rad_s: f64,
    /// Only the most deflected axis moves the arm (the others read 0).
    pub dominant_axis: bool,
}

impl Default for PuckParams {
    fn default() -> Self {
        Self {
            full_scale: 350.0,
            deadband: 0.1,
            axis_scale: [1.0; 6],
            max_linear_m_s: 0.1,
            max_angular_rad_s: 0.5,
            dominant_axis: false,
        }
    }
}

/// What is wrong with a puck reading or the parameters.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PuckError {
    /// An axis that is not a number.
    #[error("SpaceMouse axis {axis} reads {value}: not a number (the arm holds)")]
    NotFinite {
        /// Axis 0–5 (x, y, z, rx, ry, rz).
        axis: usize,
        /// The reading.
        value: f64,
    },
    /// A parameter out of range.
    #[error("SpaceMouse {what} = {value}: {why}")]
    Parameter {
        /// Which.
        what: &'static str,
        /// Its value.
        value: f64,
        /// The range.
        why: &'static str,
    },
}

impl PuckParams {
    /// Check the parameters.
    pub fn check(&self) -> Result<(), PuckError> {
        let bad = |what, value, why| Err(PuckError::Parameter { what, value, why });
        if !(self.full_scale.is_finite() && self.full_scale > 0.0) {
            return bad("full_scale", self.full_scale, "must be a positive count");
        }
        if !(0.0..1.0).contains(&self.deadband) {
            return bad("deadband", self.deadband, "must be in [0, 1)");
        }
        for (what, v) in [
            ("max_linear_m_s", self.max_linear_m_s),
            ("max_angular_rad_s", self.max_angular_rad_s),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(what, v, "must be a number ≥ 0");
            }
        }
        if let Some(v) = self.axis_scale.iter().find(|v| !v.is_finite()) {
            return bad("axis_scale", *v, "must be finite");
        }
        Ok(())
    }

    /// The twist (linear m/s in x, y, z; angular rad/s about x, y, z) for raw `axes`. A
    /// non-finite axis is an error (the caller holds the arm).
    pub fn twist(&self, axes: &[f64; 6]) -> Result<[f64; 6], PuckError> {
        let mut d = [0.0; 6];
        for (k, &a) in axes.iter().enumerate() {
            if !a.is_finite() {
                return Err(PuckError::NotFinite { axis: k, value: a });
            }
            let x = (a / self.full_scale).clamp(-1.0, 1.0);
            let m = ((x.abs() - self.deadband) / (1.0 - self.deadband)).max(0.0);
            d[k] = m.copysign(x);
        }
        if self.dominant_axis {
            let top = (0..6).fold(0, |b, k| if d[k].abs() > d[b].abs() { k } else { b });
            for (k, v) in d.iter_mut().enumerate() {
                if k != top {
                    *v = 0.0;
                }
            }
        }
        Ok(std::array::from_fn(|k| {
            let max = if k < 3 {
                self.max_linear_m_s
            } else {
                self.max_angular_rad_s
            };
            d[k] * self.axis_scale[k] * max
        }))
    }
}

/// The TCP target the puck moves: translation in the world frame, rotation about the world
/// axes through the TCP (what a user watching the arm expects from pushing and twisting the
/// puck).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TcpTarget {
    pose: Isometry3<f64>,
}

impl TcpTarget {
    /// Start at `pose`.
    pub fn new(pose: Isometry3<f64>) -> Self {
        Self { pose }
    }

    /// Move by `twist` for `dt` s (the rotation by its exponential map: exact for a constant
    /// twist).
    pub fn step(&mut self, twist: &[f64; 6], dt: f64) -> Isometry3<f64> {
        let v = Vector3::new(twist[0], twist[1], twist[2]) * dt;
        let w = Vector3::new(twist[3], twist[4], twist[5]) * dt;
        self.pose = Isometry3::from_parts(
            Translation3::from(self.pose.translation.vector + v),
            UnitQuaternion::from_scaled_axis(w) * self.pose.rotation,
        );
        self.pose
    }

    /// Where it is.
    pub fn pose(&self) -> Isometry3<f64> {
        self.pose
    }

    /// Keep within `max_m` and `max_rad` of `arm` (the TCP where the arm is): a rate device
    /// moves the arm, and the arm does not always follow at the commanded speed (slowed near a
    /// singularity, held by its guard); a target let run ahead of it would end so far off that
    /// the servo could never follow it again. Pulled back along the straight line and the
    /// shortest rotation to the arm. Returns whether it was pulled.
    pub fn leash(&mut self, arm: &Isometry3<f64>, max_m: f64, max_rad: f64) -> bool {
        let mut pulled = false;
        let off = self.pose.translation.vector - arm.translation.vector;
        if off.norm() > max_m {
            self.pose.translation.vector = arm.translation.vector + off * (max_m / off.norm());
            pulled = true;
        }
        let turn = arm.rotation.rotation_to(&self.pose.rotation);
        if turn.angle() > max_rad {
            self.pose.rotation = arm
                .rotation
                .slerp(&self.pose.rotation, max_rad / turn.angle());
            pulled = true;
        }
        pulled
    }

    /// Jump to `pose` (re-synchronisation: the target restarts from where the arm is).
    pub fn reset(&mut self, pose: Isometry3<f64>) {
        self.pose = pose;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_leashed_target_stays_within_its_lead_of_the_arm() {
        let arm = Isometry3::translation(0.1, 0.2, 0.3);
        let mut t = TcpTarget::new(arm);
        // Near the arm: untouched.
        t.step(&[0.01, 0.0, 0.0, 0.0, 0.0, 0.1], 1.0);
        let before = t.pose();
        assert!(!t.leash(&arm, 0.02, 0.2));
        assert_eq!(t.pose(), before);
        // Run ahead (0.05 m, 0.5 rad): pulled back onto the lead, along the same direction.
        t.step(&[0.04, 0.0, 0.0, 0.0, 0.0, 0.4], 1.0);
        assert!(t.leash(&arm, 0.02, 0.2));
        let off = t.pose().translation.vector - arm.translation.vector;
        assert!((off - Vector3::new(0.02, 0.0, 0.0)).norm() < 1e-12, "{off}");
        let turn = arm.rotation.rotation_to(&t.pose().rotation);
        assert!((turn.angle() - 0.2).abs() < 1e-12);
        assert!((turn.axis().expect("turned").into_inner() - Vector3::z()).norm() < 1e-12);
    }

    #[test]
    fn the_dead_band_has_no_step_and_full_scale_clamps() {
        let p = PuckParams::default();
        let at = |c: f64| p.twist(&[c, 0.0, 0.0, 0.0, 0.0, 0.0]).expect("finite")[0];
        assert_eq!(at(0.1 * 350.0 - 1e-6), 0.0);
        assert!(
            at(0.1 * 350.0 + 1e-6).abs() < 1e-8,
            "continuous at the edge"
        );
        assert!((at(350.0) - 0.1).abs() < 1e-12);
        assert_eq!(at(700.0), at(350.0));
        assert_eq!(at(-350.0), -at(350.0));
        assert!(
            (at(0.55 * 350.0) - 0.05).abs() < 1e-12,
            "linear above the band"
        );
    }

    #[test]
    fn scales_signs_dominant_axis_and_nan() {
        let mut p = PuckParams {
            axis_scale: [1.0, -1.0, 0.5, 1.0, 1.0, 2.0],
            ..PuckParams::default()
        };
        let t = p
            .twist(&[350.0, 350.0, 350.0, 0.0, 0.0, 350.0])
            .expect("finite");
        assert_eq!(t, [0.1, -0.1, 0.05, 0.0, 0.0, 1.0]);
        p.dominant_axis = true;
        let t = p
            .twist(&[200.0, -300.0, 100.0, 0.0, 250.0, 0.0])
            .expect("finite");
        assert_eq!(t.iter().filter(|v| **v != 0.0).count(), 1);
        assert!(t[1] > 0.0, "axis y, sign flipped by its scale: {t:?}");
        let e = p
            .twist(&[0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0])
            .expect_err("NaN");
        assert!(e.to_string().contains("axis 2"), "{e}");
        assert!(
            PuckParams {
                deadband: 1.0,
                ..PuckParams::default()
            }
            .check()
            .is_err()
        );
        assert!(PuckParams::default().check().is_ok());
    }

    #[test]
    fn a_constant_twist_integrates_exactly() {
        let start = Isometry3::translation(0.3, 0.0, 0.2);
        let mut t = TcpTarget::new(start);
        let twist = [0.05, 0.0, -0.02, 0.0, 0.0, 0.4];
        for _ in 0..500 {
            t.step(&twist, 0.002);
        }
        let p = t.pose();
        assert!((p.translation.vector - Vector3::new(0.35, 0.0, 0.18)).norm() < 1e-12);
        assert!((p.rotation.angle() - 0.4).abs() < 1e-9);
        assert!((p.rotation.axis().expect("rotated").z - 1.0).abs() < 1e-9);
        t.reset(start);
        assert_eq!(t.pose(), start);
    }
}
