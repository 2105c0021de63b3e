//! A simulated hand at a workstation that takes seed 001's two hand commands as tasks with
//! progress — go to a preshape (its SpaceMouse button 2), execute the autonomous grasp (button
//! 3) — for a robot process to serve as actions (seed 002's goals with feedback). There is no arm:
//! the palm starts a few centimetres from an object on the table, and a grasp begins by bringing
//! it to the object (what seed 001's operator does with the SpaceMouse before pressing the
//! button), then closes. Between tasks the hand holds its last posture (PD with gravity
//! feed-forward); after a grasp it keeps regulating the grasp torque.

use gauntlet_hands::{
    GraspParams, HandModel, JointMode, ParallelControl, Pd, Preshape, Preshapes, kin, min_jerk,
};
use nalgebra::Isometry3;

use crate::scene::{PhysicsError, Scene};
use crate::trial::TrialSpec;

/// How long going to a preshape takes (a minimum-jerk motion from the current posture), s.
pub const PRESHAPE_S: f64 = 1.0;
/// A preshape has been reached when every degree of freedom is within this of it, rad.
pub const REACHED_RAD: f64 = 0.05;
/// A grasp holds once every closing degree of freedom has been in torque control this long, s.
pub const SETTLE_S: f64 = 0.2;
/// How long after its closing trajectory a grasp may take to enclose the object, s.
pub const GRASP_SLACK_S: f64 = 1.0;
/// How long bringing the palm to the object takes at the start of a grasp, s.
pub const APPROACH_S: f64 = 0.8;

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

#[derive(Debug, Clone)]
enum Task {
    Idle,
    Preshape {
        from: Vec<f64>,
        to: Vec<f64>,
        t0: f64,
    },
    Grasp {
        ctl: Box<ParallelControl>,
        /// When the palm set off, and from where.
        t0: f64,
        from: Isometry3<f64>,
        /// When closing began (after the approach).
        closing_t0: f64,
        settled_since: Option<f64>,
        reported: bool,
    },
}

/// The hand, its scene and the task it is doing.
#[derive(Debug)]
pub struct HandStation {
    scene: Scene,
    model: HandModel,
    params: GraspParams,
    preshapes: Preshapes,
    palm: Isometry3<f64>,
    grasp_pose: Isometry3<f64>,
    hold: Vec<f64>,
    selected: Preshape,
    task: Task,
    grav: Vec<f64>,
    torque: Vec<f64>,
    /// Scratch: the preshape motion's reference (no allocation per step).
    reference: Vec<f64>,
    t: f64,
}

impl HandStation {
    /// The hand of `model` with `preshapes` in the open posture of `spec`'s preshape, its palm
    /// where `spec`'s approach starts (its grasp pose + `approach_from`), `spec`'s object on
    /// the table, stepped every `dt` s.
    pub fn new(
        model: &HandModel,
        params: GraspParams,
        preshapes: Preshapes,
        spec: &TrialSpec,
        dt: f64,
    ) -> Result<Self, PhysicsError> {
        let start = spec.approach_start();
        let scene = spec.scene(model, dt)?;
        let n = model.dofs();
        Ok(Self {
            scene,
            model: model.clone(),
            params,
            preshapes,
            palm: start,
            grasp_pose: spec.grasp_pose,
            hold: spec.preshape.open.clone(),
            selected: spec.preshape.clone(),
            task: Task::Idle,
            grav: vec![0.0; n],
            torque: vec![0.0; n],
            reference: vec![0.0; n],
            t: 0.0,
        })
    }

    /// Seed 001's hand (HIT/DLR) with its shipped preshapes and autograsp parameters, open
    /// 6 cm from the 50 mm bottle of its cylindrical power grasp, at `dt` s.
    pub fn seed001(dt: f64) -> Result<Self, PhysicsError> {
        let model = HandModel::embedded("hit-dlr").map_err(hand_error)?;
        let shapes = Preshapes::embedded(&model, "hit-dlr").map_err(hand_error)?;
        let spec = TrialSpec::seed001(&shapes)?
            .into_iter()
            .find(|s| s.preshape.name == "cylinder-power")
            .ok_or_else(|| PhysicsError::Parameter {
                what: "preshape \"cylinder-power\"".into(),
                value: f64::NAN,
                why: "has no trial",
            })?;
        Self::new(&model, GraspParams::embedded(), shapes, &spec, dt)
    }

    /// Start going to preshape `name`; refused (naming the preshapes there are) if the hand has
    /// no such preshape. Replaces the task under way, a grasp included (the hand opens).
    pub fn preshape(&mut self, name: &str) -> Result<(), String> {
        let Some(p) = self.preshapes.get(name) else {
            let names: Vec<&str> = self
                .preshapes
                .shapes
                .iter()
                .map(|p| p.name.as_str())
                .collect();
            return Err(format!(
                "no preshape {name:?} for the {} hand (it has: {})",
                self.model.name,
                names.join(", ")
            ));
        };
        self.selected = p.clone();
        self.task = Task::Preshape {
            from: self.scene.angles().to_vec(),
            to: p.open.clone(),
            t0: self.t,
        };
        Ok(())
    }

    /// Start seed 001's autonomous grasp from the selected preshape, holding `tau_d` N·m of
    /// contact torque per joint (None: the configured τ_d): the palm is brought to the object
    /// (if it is not there), then the hand closes. Refused for a τ_d that is not above τ_th or
    /// beyond what the weakest closing actuator can give.
    pub fn grasp(&mut self, tau_d: Option<f64>) -> Result<(), String> {
        let mut params = self.params;
        if let Some(v) = tau_d {
            let weakest = (0..self.model.dofs())
                .filter(|&d| self.selected.closing_sign(d) != 0.0)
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
        let ctl = ParallelControl::new(&self.model, params, self.scene.dt(), &self.selected)
            .map_err(|e| e.to_string())?;
        let far = (self.palm.translation.vector - self.grasp_pose.translation.vector).norm() > 1e-6;
        self.task = Task::Grasp {
            ctl: Box::new(ctl),
            t0: self.t,
            from: self.palm,
            closing_t0: self.t + if far { APPROACH_S } else { 0.0 },
            settled_since: None,
            reported: false,
        };
        Ok(())
    }

    /// One period: the task's control, then the physics. The task's state while it runs, once
    /// when it ends, and None after that (or with no task).
    pub fn step(&mut self) -> Option<TaskState> {
        let (model, scene) = (&self.model, &mut self.scene);
        kin::gravity_torques(
            model,
            scene.angles(),
            &scene.gravity_in_palm(),
            &mut self.grav,
        );
        let pd = Pd {
            kp: self.params.kp,
            kd: self.params.kd,
        };
        let t = self.t;
        let state = match &mut self.task {
            Task::Idle => {
                let (q, qd) = (scene.angles(), scene.velocities());
                pd.torques(model, &self.hold, q, qd, &self.grav, &mut self.torque);
                None
            }
            Task::Preshape { from, to, t0 } => {
                let s = (t - *t0) / PRESHAPE_S;
                let m = min_jerk(s);
                for ((r, a), b) in self.reference.iter_mut().zip(from.iter()).zip(to.iter()) {
                    *r = a + m * (b - a);
                }
                let (q, qd) = (scene.angles(), scene.velocities());
                pd.torques(model, &self.reference, q, qd, &self.grav, &mut self.torque);
                let (worst, err) = q
                    .iter()
                    .zip(to.iter())
                    .map(|(a, b)| (a - b).abs())
                    .enumerate()
                    .fold((0, 0.0), |w, (d, e)| if e > w.1 { (d, e) } else { w });
                if s >= 1.0 && (err < REACHED_RAD || s >= 1.5) {
                    let message = if err < REACHED_RAD {
                        format!("reached {:?}", self.selected.name)
                    } else {
                        format!(
                            "{:?} not reached: {} is {:.3} rad from it (blocked?)",
                            self.selected.name, model.dof_names[worst], err
                        )
                    };
                    self.hold = to.clone();
                    self.task = Task::Idle;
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
                t0,
                from,
                closing_t0,
                ..
            } if t < *closing_t0 => {
                let s = min_jerk((t - *t0) / (*closing_t0 - *t0));
                let p = from
                    .translation
                    .vector
                    .lerp(&self.grasp_pose.translation.vector, s);
                self.palm = Isometry3::from_parts(p.into(), self.grasp_pose.rotation);
                let (q, qd) = (scene.angles(), scene.velocities());
                pd.torques(model, &self.hold, q, qd, &self.grav, &mut self.torque);
                Some(TaskState::Running { progress: 0.0 })
            }
            Task::Grasp {
                ctl,
                closing_t0,
                settled_since,
                reported,
                ..
            } => {
                self.palm = self.grasp_pose;
                let (q, qd, tau) = (scene.angles(), scene.velocities(), scene.tau_ext());
                if let Err(e) = ctl.step(model, q, qd, tau, &self.grav, &mut self.torque) {
                    self.hold = q.to_vec();
                    self.task = Task::Idle;
                    Some(TaskState::Done {
                        success: false,
                        message: format!("grasp stopped: {e}"),
                    })
                } else {
                    let elapsed = t - *closing_t0;
                    if ctl.enclosed() {
                        settled_since.get_or_insert(t);
                    } else {
                        *settled_since = None;
                    }
                    let (closing, torque_joints) =
                        (self.selected.closing_dofs(), count_torque(ctl.modes()));
                    let done = if settled_since.is_some_and(|s| t - s >= SETTLE_S) {
                        Some((
                            true,
                            format!(
                                "holding: {torque_joints} of {closing} closing joints regulate their contact torque"
                            ),
                        ))
                    } else if elapsed > self.params.close_time_s + GRASP_SLACK_S {
                        Some((
                            false,
                            format!(
                                "not enclosed: {torque_joints} of {closing} closing joints made contact"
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
        };
        self.scene.step(&self.palm, &self.torque);
        self.t += self.scene.dt();
        state
    }

    /// The hand.
    pub fn model(&self) -> &HandModel {
        &self.model
    }

    /// The preshapes' names.
    pub fn preshape_names(&self) -> Vec<&str> {
        self.preshapes
            .shapes
            .iter()
            .map(|p| p.name.as_str())
            .collect()
    }

    /// Angles of the degrees of freedom, rad.
    pub fn angles(&self) -> &[f64] {
        self.scene.angles()
    }

    /// Contact torques, N·m.
    pub fn tau_ext(&self) -> &[f64] {
        self.scene.tau_ext()
    }

    /// How many degrees of freedom are in torque control (0 unless a grasp is under way or
    /// holding).
    pub fn torque_joints(&self) -> usize {
        match &self.task {
            Task::Grasp { ctl, .. } => count_torque(ctl.modes()),
            _ => 0,
        }
    }

    /// The scene (object poses, drops).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Simulated time, s.
    pub fn t(&self) -> f64 {
        self.t
    }
}

fn count_torque(modes: &[JointMode]) -> usize {
    modes.iter().filter(|m| **m == JointMode::Torque).count()
}

fn hand_error(e: gauntlet_hands::HandError) -> PhysicsError {
    PhysicsError::Parameter {
        what: format!("hand ({e})"),
        value: f64::NAN,
        why: "is not usable",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(st: &mut HandStation, limit_s: f64) -> (Vec<f64>, TaskState) {
        let mut progress = Vec::new();
        let steps = (limit_s / st.scene.dt()) as usize;
        for _ in 0..steps {
            match st.step() {
                Some(TaskState::Running { progress: p }) => progress.push(p),
                Some(done) => return (progress, done),
                None => panic!("no task"),
            }
        }
        panic!("the task did not end in {limit_s} s");
    }

    #[test]
    fn a_preshape_then_a_grasp_of_the_bottle_report_progress_and_succeed() {
        let mut st = HandStation::seed001(1e-3).expect("station");
        assert!(st.step().is_none(), "idle at first");
        let e = st.preshape("fist").expect_err("no such preshape");
        assert!(
            e.contains("cylinder-power") && e.contains("\"fist\""),
            "{e}"
        );
        st.preshape("cylinder-power").expect("known");
        let (p, done) = run(&mut st, 3.0);
        assert!(p.windows(2).all(|w| w[1] >= w[0]) && *p.last().unwrap() <= 1.0);
        assert!(
            matches!(done, TaskState::Done { success: true, .. }),
            "{done:?}"
        );
        assert!(st.step().is_none(), "reported once");
        assert!(st.grasp(Some(0.005)).is_err(), "below τ_th");
        assert!(st.grasp(Some(f64::NAN)).is_err());
        st.grasp(None).expect("starts");
        let (p, done) = run(&mut st, 5.0);
        assert!(!p.is_empty());
        let TaskState::Done { success, message } = done else {
            unreachable!()
        };
        assert!(success, "{message}");
        assert!(st.torque_joints() > 0);
        // The grasp goes on holding (nothing more to report) and the bottle stays put.
        let z = st.scene().object_pose(0).expect("bottle").translation.z;
        for _ in 0..200 {
            assert!(st.step().is_none());
        }
        let z2 = st.scene().object_pose(0).expect("bottle").translation.z;
        assert!((z - z2).abs() < 1e-3);
    }
}
