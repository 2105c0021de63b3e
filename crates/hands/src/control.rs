//! One dexterous hand's control under seed 001's two modes: full teleoperation (the glove's
//! mapped posture through PD position control) and the autonomous mode of its three SpaceMouse
//! buttons — hold still, go to the selected preshape (button 2), execute the parallel
//! torque/position grasp (button 3), which goes on regulating its contact torques until the
//! operator leaves the mode. It computes torques from what the hand measures; the physics (or a
//! real hand) applies them. `gauntlet-physics`'s hand station and the `arm-hand` scenario both
//! drive a hand with it.

use crate::autograsp::{GraspParams, JointMode, ParallelControl, Pd, min_jerk};
use crate::error::HandError;
use crate::model::HandModel;
use crate::preshape::Preshape;

/// How long going to a preshape takes (a minimum-jerk motion from the current posture), s.
pub const PRESHAPE_S: f64 = 1.0;
/// A preshape has been reached when every degree of freedom is within this of it, rad.
pub const REACHED_RAD: f64 = 0.05;
/// A grasp holds once every closing degree of freedom has been in torque control this long, s.
pub const SETTLE_S: f64 = 0.2;
/// How long after its closing trajectory a grasp may take to enclose the object, s.
pub const GRASP_SLACK_S: f64 = 1.0;

/// Where a task is.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskState {
    /// Under way; progress 0…1.
    Running {
        /// Fraction done.
        progress: f64,
    },
    /// Over (reported once).
    Done {
        /// Reached the preshape, or the grasp holds.
        success: bool,
        /// What happened, for the operator.
        message: String,
    },
}

/// The hand's control mode, as recorded (`Stage::HandMode`'s code).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Full teleoperation: the glove's posture, position control.
    Teleoperation = 0,
    /// Autonomous, holding the last posture.
    Hold = 1,
    /// Autonomous, going to a preshape.
    Preshape = 2,
    /// Autonomous grasp (closing or holding).
    Grasp = 3,
}

#[derive(Debug, Clone)]
enum Task {
    Follow,
    Hold,
    Preshape {
        from: Vec<f64>,
        to: Vec<f64>,
        t0: f64,
    },
    Grasp {
        ctl: Box<ParallelControl>,
        t0: f64,
        settled_since: Option<f64>,
        reported: bool,
    },
}

/// A hand's controller.
#[derive(Debug, Clone)]
pub struct HandControl {
    model: HandModel,
    params: GraspParams,
    dt: f64,
    task: Task,
    /// Full teleoperation's reference, and the posture a hold keeps.
    follow: Vec<f64>,
    hold: Vec<f64>,
    selected: Option<Preshape>,
    /// Scratch: a preshape motion's reference (no allocation per step).
    reference: Vec<f64>,
    t: f64,
}

impl HandControl {
    /// A controller of `model` stepped every `dt` s, holding `posture` (rad per degree of
    /// freedom) in the autonomous mode.
    pub fn new(
        model: &HandModel,
        params: GraspParams,
        dt: f64,
        posture: &[f64],
    ) -> Result<Self, HandError> {
        let n = model.dofs();
        if posture.len() != n {
            return Err(HandError::Length {
                what: "posture",
                expected: n,
                got: posture.len(),
            });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(HandError::Parameter {
                what: "dt",
                value: dt,
                why: "must be a period > 0 s",
            });
        }
        Ok(Self {
            model: model.clone(),
            params,
            dt,
            task: Task::Hold,
            follow: posture.to_vec(),
            hold: posture.to_vec(),
            selected: None,
            reference: vec![0.0; n],
            t: 0.0,
        })
    }

    /// The mode it is in.
    pub fn mode(&self) -> Mode {
        match self.task {
            Task::Follow => Mode::Teleoperation,
            Task::Hold => Mode::Hold,
            Task::Preshape { .. } => Mode::Preshape,
            Task::Grasp { .. } => Mode::Grasp,
        }
    }

    /// Full teleoperation from now on (seed 001's button 1 from the autonomous mode): the hand
    /// follows [`HandControl::set_follow`]'s posture; a grasp under way ends.
    pub fn teleoperate(&mut self) {
        self.task = Task::Follow;
    }

    /// The autonomous mode from now on (button 1 from full teleoperation): hold `posture`.
    pub fn hold(&mut self, posture: &[f64]) {
        self.hold.copy_from_slice(posture);
        self.task = Task::Hold;
    }

    /// Full teleoperation's reference, rad per degree of freedom (the glove through the joint
    /// map), clamped into the joints' limits. A non-finite value is refused and the previous
    /// reference kept.
    pub fn set_follow(&mut self, posture: &[f64]) -> Result<(), HandError> {
        if posture.len() != self.follow.len() {
            return Err(HandError::Length {
                what: "posture",
                expected: self.follow.len(),
                got: posture.len(),
            });
        }
        crate::error::check_finite("posture", posture)?;
        for (d, (r, v)) in self.follow.iter_mut().zip(posture).enumerate() {
            let (lo, hi) = self.model.dof_limits[d];
            *r = v.clamp(lo, hi);
        }
        Ok(())
    }

    /// Start going to `preshape` from `angles` (seed 001's button 2); it becomes the selected
    /// preshape a later grasp closes from. Replaces the task under way.
    pub fn preshape(&mut self, preshape: &Preshape, angles: &[f64]) {
        self.selected = Some(preshape.clone());
        self.task = Task::Preshape {
            from: angles.to_vec(),
            to: preshape.open.clone(),
            t0: self.t,
        };
    }

    /// Start seed 001's autonomous grasp from `preshape` (button 3), holding `tau_d` N·m of
    /// contact torque per joint (None: the configured τ_d). Refused for a τ_d that is not above
    /// τ_th or beyond what the weakest closing actuator can give.
    pub fn grasp(&mut self, preshape: &Preshape, tau_d: Option<f64>) -> Result<(), String> {
        let params = self.grasp_params(preshape, tau_d)?;
        let ctl = ParallelControl::new(&self.model, params, self.dt, preshape)
            .map_err(|e| e.to_string())?;
        self.selected = Some(preshape.clone());
        self.task = Task::Grasp {
            ctl: Box::new(ctl),
            t0: self.t,
            settled_since: None,
            reported: false,
        };
        Ok(())
    }

    /// The autograsp's parameters for a grasp from `preshape` holding `tau_d` (see
    /// [`HandControl::grasp`]), or why it would be refused.
    pub fn grasp_params(
        &self,
        preshape: &Preshape,
        tau_d: Option<f64>,
    ) -> Result<GraspParams, String> {
        let mut params = self.params;
        if let Some(v) = tau_d {
            let weakest = (0..self.model.dofs())
                .filter(|&d| preshape.closing_sign(d) != 0.0)
                .map(|d| self.model.dof_max_torque[d])
                .fold(f64::INFINITY, f64::min);
            if !(v.is_finite() && v > params.tau_th && v < weakest) {
                return Err(format!(
                    "torque target {v} N·m: must be above τ_th = {} N·m and below the weakest closing actuator's {weakest} N·m",
                    params.tau_th
                ));
            }
            params.tau_d = v;
        }
        Ok(params)
    }

    /// The preshape last gone to or grasped from.
    pub fn selected(&self) -> Option<&Preshape> {
        self.selected.as_ref()
    }

    /// One period: the torques for measured `angles`, `velocities`, contact torques `tau_ext`
    /// and the gravity torques to feed forward. Returns the task's state while a preshape or a
    /// grasp runs, once when it ends, and None otherwise. A non-finite measurement during a
    /// grasp ends it (the hand holds where it is, torques zeroed this period) and is reported.
    pub fn step(
        &mut self,
        angles: &[f64],
        velocities: &[f64],
        tau_ext: &[f64],
        gravity: &[f64],
        torque: &mut [f64],
    ) -> Option<TaskState> {
        let model = &self.model;
        let pd = Pd {
            kp: self.params.kp,
            kd: self.params.kd,
        };
        let t = self.t;
        self.t += self.dt;
        match &mut self.task {
            Task::Follow => {
                pd.torques(model, &self.follow, angles, velocities, gravity, torque);
                None
            }
            Task::Hold => {
                pd.torques(model, &self.hold, angles, velocities, gravity, torque);
                None
            }
            Task::Preshape { from, to, t0 } => {
                let s = (t - *t0) / PRESHAPE_S;
                let m = min_jerk(s);
                for ((r, a), b) in self.reference.iter_mut().zip(from.iter()).zip(to.iter()) {
                    *r = a + m * (b - a);
                }
                pd.torques(model, &self.reference, angles, velocities, gravity, torque);
                let (worst, err) = angles
                    .iter()
                    .zip(to.iter())
                    .map(|(a, b)| (a - b).abs())
                    .enumerate()
                    .fold((0, 0.0), |w, (d, e)| if e > w.1 { (d, e) } else { w });
                if s >= 1.0 && (err < REACHED_RAD || s >= 1.5) {
                    let name = self.selected.as_ref().map_or("", |p| p.name.as_str());
                    let message = if err < REACHED_RAD {
                        format!("reached {name:?}")
                    } else {
                        format!(
                            "{name:?} not reached: {} is {err:.3} rad from it (blocked?)",
                            model.dof_names[worst]
                        )
                    };
                    self.hold.clone_from(to);
                    self.task = Task::Hold;
                    Some(TaskState::Done {
                        success: err < REACHED_RAD,
                        message,
                    })
                } else {
                    Some(TaskState::Running {
                        progress: s.min(1.0),
                    })
                }
            }
            Task::Grasp {
                ctl,
                t0,
                settled_since,
                reported,
            } => {
                if let Err(e) = ctl.step(model, angles, velocities, tau_ext, gravity, torque) {
                    self.hold.copy_from_slice(angles);
                    self.task = Task::Hold;
                    return Some(TaskState::Done {
                        success: false,
                        message: format!("grasp stopped: {e}"),
                    });
                }
                let elapsed = t - *t0;
                if ctl.enclosed() {
                    settled_since.get_or_insert(t);
                } else {
                    *settled_since = None;
                }
                let closing = self.selected.as_ref().map_or(0, Preshape::closing_dofs);
                let torque_joints = count_torque(ctl.modes());
                let done = if settled_since.is_some_and(|s| t - s >= SETTLE_S) {
                    Some((
                        true,
                        format!(
                            "holding: every closing finger in contact, {torque_joints} of {closing} closing joints regulate their contact torque"
                        ),
                    ))
                } else if elapsed > self.params.close_time_s + GRASP_SLACK_S {
                    let untouched: Vec<&str> = ctl
                        .untouched()
                        .filter_map(|f| model.fingers.get(f).map(|f| f.name.as_str()))
                        .collect();
                    Some((
                        false,
                        format!(
                            "not enclosed: the {} made no contact ({torque_joints} of {closing} closing joints did)",
                            untouched.join(" and ")
                        ),
                    ))
                } else {
                    None
                };
                match (done, *reported) {
                    (Some((success, message)), false) => {
                        *reported = true;
                        Some(TaskState::Done { success, message })
                    }
                    (_, true) => None,
                    (None, false) => Some(TaskState::Running {
                        progress: (elapsed / self.params.close_time_s).min(1.0),
                    }),
                }
            }
        }
    }

    /// Each degree of freedom's mode (all position control unless a grasp runs).
    pub fn joint_modes(&self) -> Option<&[JointMode]> {
        match &self.task {
            Task::Grasp { ctl, .. } => Some(ctl.modes()),
            _ => None,
        }
    }

    /// How many degrees of freedom are in torque control.
    pub fn torque_joints(&self) -> usize {
        self.joint_modes().map_or(0, count_torque)
    }

    /// When each degree of freedom of the grasp under way switched to torque control, s after
    /// it started.
    pub fn switched_at(&self) -> Option<&[Option<f64>]> {
        match &self.task {
            Task::Grasp { ctl, .. } => Some(ctl.switched_at()),
            _ => None,
        }
    }

    /// The hand.
    pub fn model(&self) -> &HandModel {
        &self.model
    }

    /// The autograsp's parameters.
    pub fn params(&self) -> &GraspParams {
        &self.params
    }
}

fn count_torque(modes: &[JointMode]) -> usize {
    modes.iter().filter(|m| **m == JointMode::Torque).count()
}
