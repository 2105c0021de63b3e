//! How a glove drives a robot hand under full teleoperation: joint to joint through a table
//! (seed 001's joint-space mapping, seed 002's Tables 1–2), or through the operator's
//! fingertips (seed 001's Cartesian mapping for precision grasps): the same table read onto a
//! human hand model scaled to the operator, whose fingertips the robot's then reach.

use crate::error::HandError;
use crate::mapping::JointMap;
use crate::model::HandModel;
use crate::retarget::FingertipRetarget;

/// The Cartesian path: glove → human hand (a table) → fingertips → robot hand (IK).
#[derive(Debug, Clone)]
pub struct FingertipGlove {
    /// The table onto the human hand model.
    pub glove: JointMap,
    /// The human fingertips to the robot's.
    pub retarget: FingertipRetarget,
    /// The human hand's degrees of freedom: the last glove reading's (rad).
    human: Vec<f64>,
    /// Scratch: a reading's human posture before it is accepted.
    next: Vec<f64>,
    /// The inverse's warm start (the operator's side).
    inverse: Vec<f64>,
}

/// A glove → robot hand mapping.
#[derive(Debug, Clone)]
pub enum GloveToHand {
    /// Joint to joint.
    Joint(JointMap),
    /// Through the fingertips.
    Fingertip(Box<FingertipGlove>),
}

impl GloveToHand {
    /// The Cartesian mapping: `table` (its rows name degrees of freedom that `human` has)
    /// read onto `human`, whose fingertips `robot`'s reach; the robot's output low-passed at
    /// `cutoff_hz` for readings `dt` s apart.
    pub fn fingertip(
        table: JointMap,
        human: &HandModel,
        robot: &HandModel,
        cutoff_hz: f64,
        dt: f64,
    ) -> Result<Self, HandError> {
        let mut start = vec![0.0; robot.dofs()];
        robot.clamp(&mut start);
        let retarget = FingertipRetarget::new(human, robot, &start, cutoff_hz, dt)?;
        let mut straight = vec![0.0; human.dofs()];
        human.clamp(&mut straight);
        Ok(Self::Fingertip(Box::new(FingertipGlove {
            glove: table,
            retarget,
            next: straight.clone(),
            inverse: straight.clone(),
            human: straight,
        })))
    }

    /// Set the robot hand's degrees of freedom `dofs` from calibrated glove `sensors` (rad).
    /// A reading with a non-finite sensor that the table reads is an error, and `dofs` (and
    /// the mapping's state) are left as they were: the hand holds.
    pub fn apply(&mut self, sensors: &[f64], dofs: &mut [f64]) -> Result<(), HandError> {
        match self {
            Self::Joint(m) => m.apply(sensors, dofs),
            Self::Fingertip(f) => {
                if dofs.len() != f.retarget.output().len() {
                    return Err(HandError::Length {
                        what: "robot dofs",
                        expected: f.retarget.output().len(),
                        got: dofs.len(),
                    });
                }
                f.next.copy_from_slice(&f.human);
                f.glove.apply(sensors, &mut f.next)?;
                dofs.copy_from_slice(f.retarget.step(&f.next)?);
                std::mem::swap(&mut f.human, &mut f.next);
                Ok(())
            }
        }
    }

    /// Glove readings (rad) that map to the robot posture `dofs`, or as near as the mapping
    /// allows — what an operator looking at the robot hand does with their own (the simulated
    /// operators use it). Sensors the table does not read keep their value.
    pub fn sensors_for(&mut self, dofs: &[f64], sensors: &mut [f64]) -> Result<(), HandError> {
        match self {
            Self::Joint(m) => m.sensors_for(dofs, sensors),
            Self::Fingertip(f) => {
                f.retarget.human_for(dofs, &mut f.inverse)?;
                f.glove.sensors_for(&f.inverse, sensors)
            }
        }
    }

    /// Each paired robot finger's distance to its fingertip target after the last reading, m
    /// (none for the joint mapping).
    pub fn tip_errors(&self) -> Option<&[f64]> {
        match self {
            Self::Joint(_) => None,
            Self::Fingertip(f) => Some(f.retarget.tip_errors()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn human() -> HandModel {
        HandModel::embedded("sah").unwrap().scaled(1.0 / 1.4)
    }

    #[test]
    fn the_fingertip_glove_reproduces_a_robot_posture_from_the_readings_for_it() {
        let (h, r) = (human(), HandModel::embedded("hit-dlr").unwrap());
        let table = JointMap::embedded_onto("seed001-hit-dlr", &h).unwrap();
        let mut g = GloveToHand::fingertip(table, &h, &r, f64::INFINITY, 0.01).unwrap();
        // A half-closed robot hand: the operator's glove for it, read back, gives it again.
        let mut want = vec![0.0; r.dofs()];
        for (d, name) in r.dof_names.iter().enumerate() {
            if name.ends_with("proximal") || name.ends_with("medial") {
                want[d] = 0.6;
            }
        }
        let base = r.dof("thumb_base").unwrap();
        want[base] = 0.8;
        r.clamp(&mut want);
        let mut sensors = vec![0.0; 22];
        g.sensors_for(&want, &mut sensors).unwrap();
        let mut got = vec![0.0; r.dofs()];
        for _ in 0..5 {
            g.apply(&sensors, &mut got).unwrap();
        }
        let tips = |q: &[f64]| crate::kin::fingertips(&r, q);
        for (f, (a, b)) in tips(&want).iter().zip(tips(&got)).enumerate() {
            assert!(
                (a - b).norm() < 1e-3,
                "finger {f}: {:.2} mm off",
                (a - b).norm() * 1e3
            );
        }
        assert!(g.tip_errors().unwrap().iter().all(|e| *e < 1e-3));
        // The thumb is redundant for its tip: its base rotation came through joint to joint,
        // not wherever the IK would have left it.
        assert!(
            (got[base] - want[base]).abs() < 1e-9,
            "{} vs {}",
            got[base],
            want[base]
        );
        // A corrupted reading is refused and changes nothing.
        let before = got.clone();
        sensors[4] = f64::NAN;
        assert!(g.apply(&sensors, &mut got).is_err());
        assert_eq!(got, before);
        // Joint to joint is the table itself.
        let (m, _) = JointMap::embedded("seed001-hit-dlr").unwrap();
        let mut j = GloveToHand::Joint(m.clone());
        assert!(j.tip_errors().is_none());
        let mut s2 = vec![0.0; 22];
        j.sensors_for(&want, &mut s2).unwrap();
        let mut q = vec![0.0; r.dofs()];
        j.apply(&s2, &mut q).unwrap();
        let mut q2 = vec![0.0; r.dofs()];
        m.apply(&s2, &mut q2).unwrap();
        assert_eq!(q, q2);
    }
}
