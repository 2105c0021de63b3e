//! A simulated hand at a workstation that takes seed 001's two hand commands as tasks with
//! progress — go to a preshape (its SpaceMouse button 2), execute the autonomous grasp (button
//! 3) — for a robot process to serve as actions (seed 002's goals with feedback). There is no arm:
//! the palm starts a few centimetres from an object on the table, and a grasp begins by bringing
//! it to the object (what seed 001's operator does with the SpaceMouse before pressing the
//! button), then closes. Between tasks the hand holds its last posture (PD with gravity
//! feed-forward); after a grasp it keeps regulating the grasp torque.

use gauntlet_hands::{
    GraspParams, HandControl, HandModel, Preshape, Preshapes, TaskState, kin, min_jerk,
};
use nalgebra::Isometry3;

use crate::error::PhysicsError;
use crate::scene::Scene;
use crate::trial::TrialSpec;

/// How long bringing the palm to the object takes at the start of a grasp, s.
pub const APPROACH_S: f64 = 0.8;

/// A grasp waiting for the palm to reach the object.
#[derive(Debug, Clone)]
struct Approach {
    /// When the palm set off, and from where.
    t0: f64,
    from: Isometry3<f64>,
    tau_d: Option<f64>,
}

/// The hand, its scene and the task it is doing.
#[derive(Debug)]
pub struct HandStation {
    scene: Scene,
    control: HandControl,
    preshapes: Preshapes,
    palm: Isometry3<f64>,
    grasp_pose: Isometry3<f64>,
    selected: Preshape,
    approach: Option<Approach>,
    grav: Vec<f64>,
    torque: Vec<f64>,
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
            control: HandControl::new(model, params, dt, &spec.preshape.open)
                .map_err(hand_error)?,
            preshapes,
            palm: start,
            grasp_pose: spec.grasp_pose,
            selected: spec.preshape.clone(),
            approach: None,
            grav: vec![0.0; n],
            torque: vec![0.0; n],
            t: 0.0,
        })
    }

    /// Seed 001's hand (HIT/DLR) with its shipped preshapes and autograsp parameters, open
    /// 6 cm from the 50 mm bottle of its cylindrical power grasp, at `dt` s.
    pub fn seed001(dt: f64) -> Result<Self, PhysicsError> {
        let model = HandModel::embedded("hit-dlr").map_err(hand_error)?;
        let shapes = Preshapes::embedded(&model, "hit-dlr").map_err(hand_error)?;
        let spec = TrialSpec::seed001(&model, &shapes)?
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
                self.control.model().name,
                names.join(", ")
            ));
        };
        self.selected = p.clone();
        self.approach = None;
        self.control.preshape(p, self.scene.angles());
        Ok(())
    }

    /// Start seed 001's autonomous grasp from the selected preshape, holding `tau_d` N·m of
    /// contact torque per joint (None: the configured τ_d): the palm is brought to the object
    /// (if it is not there), then the hand closes. Refused for a τ_d that is not above τ_th or
    /// beyond what the weakest closing actuator can give.
    pub fn grasp(&mut self, tau_d: Option<f64>) -> Result<(), String> {
        self.control.grasp_params(&self.selected, tau_d)?;
        let far = (self.palm.translation.vector - self.grasp_pose.translation.vector).norm() > 1e-6;
        if far {
            // Hold the posture the hand is in while the palm travels.
            self.control.hold(self.scene.angles());
            self.approach = Some(Approach {
                t0: self.t,
                from: self.palm,
                tau_d,
            });
            Ok(())
        } else {
            self.control.grasp(&self.selected, tau_d)
        }
    }

    /// One period: the task's control, then the physics. The task's state while it runs, once
    /// when it ends, and None after that (or with no task).
    pub fn step(&mut self) -> Option<TaskState> {
        let t = self.t;
        let mut state = None;
        if let Some(a) = &self.approach {
            let s = (t - a.t0) / APPROACH_S;
            let p = a
                .from
                .translation
                .vector
                .lerp(&self.grasp_pose.translation.vector, min_jerk(s));
            self.palm = Isometry3::from_parts(p.into(), self.grasp_pose.rotation);
            if s >= 1.0 {
                let tau_d = a.tau_d;
                self.approach = None;
                self.palm = self.grasp_pose;
                if let Err(message) = self.control.grasp(&self.selected, tau_d) {
                    state = Some(TaskState::Done {
                        success: false,
                        message,
                    });
                }
            } else {
                state = Some(TaskState::Running { progress: 0.0 });
            }
        }
        let (model, scene) = (self.control.model(), &self.scene);
        kin::gravity_torques(
            model,
            scene.angles(),
            &scene.gravity_in_palm(),
            &mut self.grav,
        );
        let task = self.control.step(
            scene.angles(),
            scene.velocities(),
            scene.tau_ext(),
            &self.grav,
            &mut self.torque,
        );
        self.scene.step(&self.palm, &self.torque);
        self.t += self.scene.dt();
        state.or(task)
    }

    /// The hand.
    pub fn model(&self) -> &HandModel {
        self.control.model()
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
        self.control.torque_joints()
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
