//! Cartesian fingertip mapping (seed 001's precision grasps): the operator's fingertips, from
//! the glove's joint angles through a human hand model scaled to the operator, become targets
//! for the robot hand's fingertips, reached by per-finger inverse kinematics over the coupled
//! Jacobian within the joint limits, warm-started from the last solution, then low-passed.
//!
//! Each robot finger follows the human finger of the same name. Its target is the human tip
//! relative to the human finger's base, scaled by the ratio of the two fingers' lengths, from
//! the robot finger's base (the two hands' bases and lengths differ: mapping tips palm-to-palm
//! would ask for points one hand cannot reach). A finger with more than three degrees of
//! freedom (the thumbs: base rotation, abduction, flexions) is redundant for a tip position —
//! the IK alone would reach the tip with any of many oppositions, drifting from the operator's
//! — so its leading degrees of freedom follow the human's namesakes joint to joint and the IK
//! places the tip with the last three. No allocation per step.

use nalgebra::Vector3;

use crate::error::HandError;
use crate::kin;
use crate::model::HandModel;

/// Inverse-kinematics iterations per finger per step (warm-started, a few suffice at 1 kHz).
pub const ITERATIONS: usize = 6;

/// Iterations per finger of [`FingertipRetarget::human_for`] (not on the control path: it
/// converges from a cold start).
const INVERSE_ITERATIONS: usize = 50;

/// One finger pair.
#[derive(Debug, Clone, PartialEq)]
struct Pair {
    human: usize,
    robot: usize,
    scale: f64,
    human_base: Vector3<f64>,
    robot_base: Vector3<f64>,
    /// A finger with more than three degrees of freedom is redundant for a fingertip position
    /// (the thumb's base rotation and its abduction reach the same points): its leading ones
    /// follow the human's namesakes joint to joint, (robot, human) degree of freedom; the IK
    /// moves the last three.
    copied: Vec<(usize, usize)>,
    /// The leading degrees of freedom without a human namesake: held.
    held: Vec<usize>,
}

impl Pair {
    /// Whether the IK may move robot degree of freedom `d`.
    fn solves(&self, d: usize) -> bool {
        !self.copied.iter().any(|(r, _)| *r == d) && !self.held.contains(&d)
    }

    /// Whether the inverse's IK may move human degree of freedom `d`.
    fn solves_human(&self, d: usize) -> bool {
        !self.copied.iter().any(|(_, h)| *h == d)
    }
}

/// The mapping from a human hand's degrees of freedom to a robot hand's.
#[derive(Debug, Clone)]
pub struct FingertipRetarget {
    human: HandModel,
    robot: HandModel,
    pairs: Vec<Pair>,
    /// The IK's solution, warm start of the next step.
    solved: Vec<f64>,
    /// The low-passed output.
    out: Vec<f64>,
    alpha: f64,
    started: bool,
    errors: Vec<f64>,
}

impl FingertipRetarget {
    /// Map `human` (scaled to the operator already) to `robot`, starting from the robot's
    /// degrees of freedom `start`; the output is low-passed with corner `cutoff_hz` at a step
    /// period of `dt` s (`cutoff_hz` = ∞: no filter). Fingers pair by name; a robot finger
    /// without a human namesake is held where `start` puts it.
    pub fn new(
        human: &HandModel,
        robot: &HandModel,
        start: &[f64],
        cutoff_hz: f64,
        dt: f64,
    ) -> Result<Self, HandError> {
        if start.len() != robot.dofs() {
            return Err(HandError::Length {
                what: "start",
                expected: robot.dofs(),
                got: start.len(),
            });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(HandError::Parameter {
                what: "dt",
                value: dt,
                why: "must be a positive, finite step period, s",
            });
        }
        if cutoff_hz.is_nan() || cutoff_hz <= 0.0 {
            return Err(HandError::Parameter {
                what: "cutoff_hz",
                value: cutoff_hz,
                why: "must be a positive frequency (or infinite: no filter)",
            });
        }
        let mut pairs = Vec::new();
        let (zero_h, zero_r) = (vec![0.0; human.dofs()], vec![0.0; robot.dofs()]);
        for (r, rf) in robot.fingers.iter().enumerate() {
            if let Some(h) = human.fingers.iter().position(|hf| hf.name == rf.name) {
                // Lengths from the straight finger: base to tip.
                let lh = (kin::fingertip(&human.fingers[h], &zero_h)
                    - human.fingers[h].palm_from_base.translation.vector)
                    .norm();
                let lr =
                    (kin::fingertip(rf, &zero_r) - rf.palm_from_base.translation.vector).norm();
                let dofs = rf.dofs();
                let (mut copied, mut held) = (Vec::new(), Vec::new());
                for &d in &dofs[..dofs.len().saturating_sub(3)] {
                    match human.dof(&robot.dof_names[d]) {
                        Some(hd) => copied.push((d, hd)),
                        None => held.push(d),
                    }
                }
                pairs.push(Pair {
                    human: h,
                    robot: r,
                    scale: lr / lh,
                    human_base: human.fingers[h].palm_from_base.translation.vector,
                    robot_base: rf.palm_from_base.translation.vector,
                    copied,
                    held,
                });
            }
        }
        if pairs.is_empty() {
            return Err(HandError::Parameter {
                what: "fingers",
                value: 0.0,
                why: "no finger of the robot hand has a namesake in the human hand",
            });
        }
        let alpha = if cutoff_hz.is_infinite() {
            1.0
        } else {
            1.0 - (-2.0 * std::f64::consts::PI * cutoff_hz * dt).exp()
        };
        Ok(Self {
            human: human.clone(),
            robot: robot.clone(),
            errors: vec![0.0; robot.fingers.len()],
            pairs,
            solved: start.to_vec(),
            out: start.to_vec(),
            alpha,
            started: false,
        })
    }

    /// The robot fingertip target of pair `p` for the human tip `tip` (palm frame, m).
    fn target(p: &Pair, tip: &Vector3<f64>) -> Vector3<f64> {
        p.robot_base + (tip - p.human_base) * p.scale
    }

    /// One step: the human hand's degrees of freedom in, the robot's out (rad). Non-finite
    /// input is an error and the output holds.
    pub fn step(&mut self, human_dofs: &[f64]) -> Result<&[f64], HandError> {
        if human_dofs.len() != self.human.dofs() {
            return Err(HandError::Length {
                what: "human_dofs",
                expected: self.human.dofs(),
                got: human_dofs.len(),
            });
        }
        crate::error::check_finite("human_dofs", human_dofs)?;
        for p in &self.pairs {
            for &(r, h) in &p.copied {
                let (lo, hi) = self.robot.dof_limits[r];
                self.solved[r] = human_dofs[h].clamp(lo, hi);
            }
            let tip = kin::fingertip(&self.human.fingers[p.human], human_dofs);
            let target = Self::target(p, &tip);
            self.errors[p.robot] = kin::reach(
                &self.robot,
                p.robot,
                &target,
                &mut self.solved,
                // `reach` moves only this finger's degrees of freedom (its Jacobian's columns).
                &|d| p.solves(d),
                ITERATIONS,
            );
        }
        if self.started {
            for (o, s) in self.out.iter_mut().zip(&self.solved) {
                *o += self.alpha * (s - *o);
            }
        } else {
            self.out.copy_from_slice(&self.solved);
            self.started = true;
        }
        Ok(&self.out)
    }

    /// The inverse of the mapping, for simulated operators: move `human_dofs` (warm start in,
    /// answer out) so that the human fingertips are where this mapping would put the robot's
    /// fingertips at `robot_dofs` — the hand an operator forms to put the robot's fingers
    /// there. Per-finger IK on the human model within its limits; human fingers without a
    /// robot namesake are untouched. Returns the largest remaining human-tip distance, m.
    pub fn human_for(&self, robot_dofs: &[f64], human_dofs: &mut [f64]) -> Result<f64, HandError> {
        for (what, v, n) in [
            ("robot_dofs", robot_dofs, self.robot.dofs()),
            ("human_dofs", &*human_dofs, self.human.dofs()),
        ] {
            if v.len() != n {
                return Err(HandError::Length {
                    what,
                    expected: n,
                    got: v.len(),
                });
            }
            crate::error::check_finite(what, v)?;
        }
        let mut worst = 0.0f64;
        for p in &self.pairs {
            for &(r, h) in &p.copied {
                let (lo, hi) = self.human.dof_limits[h];
                human_dofs[h] = robot_dofs[r].clamp(lo, hi);
            }
            let tip = kin::fingertip(&self.robot.fingers[p.robot], robot_dofs);
            let target = p.human_base + (tip - p.robot_base) / p.scale;
            let e = kin::reach(
                &self.human,
                p.human,
                &target,
                human_dofs,
                &|d| p.solves_human(d),
                INVERSE_ITERATIONS,
            );
            worst = worst.max(e);
        }
        Ok(worst)
    }

    /// The last output, rad.
    pub fn output(&self) -> &[f64] {
        &self.out
    }

    /// Each robot finger's remaining distance to its target after the last step, m (0 for a
    /// finger without a namesake).
    pub fn tip_errors(&self) -> &[f64] {
        &self.errors
    }

    /// The robot fingertip targets for `human_dofs`, palm frame, m (for checks and benchmarks:
    /// what the optimiser is asked to reach), one per paired finger, with its robot finger.
    pub fn targets(&self, human_dofs: &[f64]) -> Vec<(usize, Vector3<f64>)> {
        self.pairs
            .iter()
            .map(|p| {
                let tip = kin::fingertip(&self.human.fingers[p.human], human_dofs);
                (p.robot, Self::target(p, &tip))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn human() -> HandModel {
        // The SAH's kinematics at human size (its file: human lengths × 1.4).
        HandModel::embedded("sah").unwrap().scaled(1.0 / 1.4)
    }

    #[test]
    fn reachable_targets_are_reached_and_the_filter_smooths() {
        let (h, r) = (human(), HandModel::embedded("hit-dlr").unwrap());
        let start = vec![0.0; r.dofs()];
        let mut m = FingertipRetarget::new(&h, &r, &start, f64::INFINITY, 1e-3).unwrap();
        // Curl the human fingers slowly; every robot fingertip follows its target closely.
        let mut q = vec![0.0; h.dofs()];
        for k in 0..400 {
            let s = k as f64 / 400.0;
            for (d, name) in h.dof_names.iter().enumerate() {
                if name.ends_with("proximal") || name.ends_with("medial") {
                    q[d] = 0.8 * s;
                }
            }
            m.step(&q).unwrap();
        }
        let worst = m.tip_errors().iter().fold(0.0f64, |a, b| a.max(*b));
        assert!(worst < 2e-3, "tip errors {:?}", m.tip_errors());
        let out = m.step(&q).unwrap().to_vec();
        for (d, (lo, hi)) in r.dof_limits.iter().enumerate() {
            assert!(out[d] >= *lo - 1e-12 && out[d] <= *hi + 1e-12, "dof {d}");
        }
        // A low-pass: a step in the input moves the output part of the way in one step.
        let mut f = FingertipRetarget::new(&h, &r, &start, 5.0, 1e-3).unwrap();
        f.step(&vec![0.0; h.dofs()]).unwrap();
        let bent = f.targets(&q);
        assert!(!bent.is_empty());
        let first = f.step(&q).unwrap().to_vec();
        let mut solved = FingertipRetarget::new(&h, &r, &start, f64::INFINITY, 1e-3).unwrap();
        let full = solved.step(&q).unwrap().to_vec();
        let moved: f64 = first.iter().map(|x| x.abs()).sum();
        let all: f64 = full.iter().map(|x| x.abs()).sum();
        assert!(moved > 0.0 && moved < 0.1 * all, "{moved} of {all}");
    }

    #[test]
    fn bad_input_is_refused_and_the_output_holds() {
        let (h, r) = (human(), HandModel::embedded("sdh").unwrap());
        assert!(FingertipRetarget::new(&h, &r, &[0.0], 5.0, 1e-3).is_err());
        assert!(FingertipRetarget::new(&h, &r, &vec![0.0; r.dofs()], f64::NAN, 1e-3).is_err());
        // A bad period is named as the period, not as the corner frequency.
        let e = FingertipRetarget::new(&h, &r, &vec![0.0; r.dofs()], 5.0, -1e-3)
            .expect_err("refused")
            .to_string();
        assert!(e.contains("dt") && !e.contains("cutoff_hz"), "{e}");
        // The SDH's fingers are named finger_1, finger_2 and thumb: only the thumb pairs.
        let mut m = FingertipRetarget::new(&h, &r, &vec![0.0; r.dofs()], 5.0, 1e-3).unwrap();
        assert_eq!(m.targets(&vec![0.0; h.dofs()]).len(), 1);
        let mut q = vec![0.1; h.dofs()];
        let before = m.step(&q).unwrap().to_vec();
        q[0] = f64::NAN;
        assert!(m.step(&q).is_err());
        assert!(m.step(&[0.0]).is_err());
        assert_eq!(
            m.output(),
            &before[..],
            "the refused steps left the output where it was"
        );
    }
}
