//! Seed 001's primitive autograsp (its Sec. IV): per degree of freedom, PD position control
//! along the closing trajectory in free space; when the contact torque passes τ_th the joint
//! switches to impedance torque control, its reference moved each period by the target
//! impedance, θ_d^i = θ_d^(i−1) + Δθ_i, Δθ_i = (τ_d − τ_ext)/(J_d s² + B_d s + K_d) — the
//! reference keeps moving until τ_ext = τ_d, so the grasp holds its torque whatever the
//! operator's fingers do.

use serde::Deserialize;

use crate::error::{HandError, check_finite};
use crate::impedance::{Impedance, ImpedanceParams};
use crate::model::HandModel;
use crate::preshape::Preshape;

/// Seed 001's switching threshold: 10 N·mm.
pub const SEED001_TAU_TH: f64 = 0.010;

/// The autograsp's parameters (`assets/hands/autograsp.toml`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspParams {
    /// Contact torque that switches a joint to torque control, N·m (seed 001: 0.010).
    pub tau_th: f64,
    /// Desired contact torque while holding, N·m.
    pub tau_d: f64,
    /// Target impedance of the reference update.
    pub impedance: ImpedanceParams,
    /// Position gain, N·m/rad.
    pub kp: f64,
    /// Velocity gain, N·m·s/rad.
    pub kd: f64,
    /// Time the closing trajectory takes from the preshape to its closing target, s.
    pub close_time_s: f64,
}

/// The parameters Gauntlet ships.
pub const DEFAULT_PARAMS: &str = include_str!("../../../assets/hands/autograsp.toml");

impl GraspParams {
    /// Parse and check; `origin` names the file in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, HandError> {
        let p: Self =
            toml::from_str(text).map_err(|e| crate::error::config(origin, e.to_string()))?;
        for (what, v) in [
            ("tau_th", p.tau_th),
            ("tau_d", p.tau_d),
            ("kp", p.kp),
            ("close_time_s", p.close_time_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(HandError::Parameter {
                    what,
                    value: v,
                    why: "must be a positive number",
                });
            }
        }
        if !(p.kd.is_finite() && p.kd >= 0.0) {
            return Err(HandError::Parameter {
                what: "kd",
                value: p.kd,
                why: "must be a number ≥ 0",
            });
        }
        if p.tau_d <= p.tau_th {
            return Err(HandError::Parameter {
                what: "tau_d",
                value: p.tau_d,
                why: "must exceed tau_th (a held joint would switch back and forth)",
            });
        }
        Ok(p)
    }

    /// The shipped parameters.
    pub fn embedded() -> Self {
        #[allow(clippy::expect_used)]
        Self::from_toml(DEFAULT_PARAMS, "embedded: autograsp.toml")
            .expect("the shipped autograsp parameters are valid (tested)")
    }
}

/// How one degree of freedom is controlled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointMode {
    /// PD position control along the reference.
    Position,
    /// Impedance torque control: in contact, the reference moved by the target impedance.
    Torque,
}

/// PD position control of every degree of freedom with gravity feed-forward, clamped to each
/// actuator's torque: the position loop of full teleoperation (seed 001 Fig. 3) and of the
/// autograsp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pd {
    /// Position gain, N·m/rad.
    pub kp: f64,
    /// Velocity gain, N·m·s/rad.
    pub kd: f64,
}

impl Pd {
    /// The actuator torques toward `reference` from the measured angles and velocities, with
    /// `gravity` (the holding torques) fed forward. A non-finite result is 0 (limp).
    pub fn torques(
        &self,
        model: &HandModel,
        reference: &[f64],
        theta: &[f64],
        theta_dot: &[f64],
        gravity: &[f64],
        out: &mut [f64],
    ) {
        for d in 0..model.dofs() {
            let u = self.kp * (reference[d] - theta[d]) - self.kd * theta_dot[d] + gravity[d];
            let lim = model.dof_max_torque[d];
            out[d] = if u.is_finite() {
                u.clamp(-lim, lim)
            } else {
                0.0
            };
        }
    }
}

/// Seed 001's parallel torque/position controller for one autonomous grasp.
#[derive(Debug, Clone)]
pub struct ParallelControl {
    params: GraspParams,
    dt: f64,
    start: Vec<f64>,
    target: Vec<f64>,
    sign: Vec<f64>,
    reference: Vec<f64>,
    mode: Vec<JointMode>,
    switched_at: Vec<Option<f64>>,
    imp: Vec<Impedance>,
    /// The closing fingers' closing degrees of freedom, per finger (model index, dofs).
    fingers: Vec<(usize, Vec<usize>)>,
    t: f64,
}

impl ParallelControl {
    /// A controller for `model` at period `dt` s, closing from `preshape`.
    pub fn new(
        model: &HandModel,
        params: GraspParams,
        dt: f64,
        preshape: &Preshape,
    ) -> Result<Self, HandError> {
        let n = model.dofs();
        if preshape.open.len() != n {
            return Err(HandError::Length {
                what: "preshape",
                expected: n,
                got: preshape.open.len(),
            });
        }
        let imp = Impedance::new(params.impedance, dt)?;
        let fingers = preshape
            .fingers
            .iter()
            .filter_map(|&f| {
                let dofs: Vec<usize> = model.fingers.get(f)?.dofs();
                let closing: Vec<usize> = dofs
                    .into_iter()
                    .filter(|&d| preshape.closing_sign(d) != 0.0)
                    .collect();
                (!closing.is_empty()).then_some((f, closing))
            })
            .collect();
        Ok(Self {
            fingers,
            params,
            dt,
            start: preshape.open.clone(),
            target: preshape.close.clone(),
            sign: (0..n).map(|d| preshape.closing_sign(d)).collect(),
            reference: preshape.open.clone(),
            mode: vec![JointMode::Position; n],
            switched_at: vec![None; n],
            imp: vec![imp; n],
            t: 0.0,
        })
    }

    /// One period: measured angles, velocities (rad, rad/s), external torques (N·m, in each
    /// joint's positive sense), gravity torques to feed forward; writes the actuator torques.
    /// A non-finite measurement is an error and `torque` is zeroed (the fingers go limp rather
    /// than act on garbage; the object may slip, which the scenario counts).
    pub fn step(
        &mut self,
        model: &HandModel,
        theta: &[f64],
        theta_dot: &[f64],
        tau_ext: &[f64],
        gravity: &[f64],
        torque: &mut [f64],
    ) -> Result<(), HandError> {
        let n = model.dofs();
        for (what, v) in [
            ("theta", theta),
            ("theta_dot", theta_dot),
            ("tau_ext", tau_ext),
            ("gravity", gravity),
        ] {
            if v.len() != n {
                return Err(HandError::Length {
                    what,
                    expected: n,
                    got: v.len(),
                });
            }
            if let Err(e) = check_finite(what, v) {
                torque.iter_mut().for_each(|t| *t = 0.0);
                return Err(e);
            }
        }
        self.t += self.dt;
        let s = min_jerk((self.t / self.params.close_time_s).min(1.0));
        for d in 0..n {
            if self.sign[d] == 0.0 {
                continue;
            }
            // The contact torque that resists closing.
            let resist = -self.sign[d] * tau_ext[d];
            if self.mode[d] == JointMode::Position && resist > self.params.tau_th {
                self.mode[d] = JointMode::Torque;
                self.switched_at[d] = Some(self.t);
                self.imp[d].reset();
                // Contact: the reference starts from where the joint is.
                self.reference[d] = theta[d];
            }
            match self.mode[d] {
                JointMode::Position => {
                    self.reference[d] = self.start[d] + s * (self.target[d] - self.start[d]);
                }
                JointMode::Torque => {
                    let dtheta = self.imp[d].step(self.params.tau_d - resist);
                    let (lo, hi) = model.dof_limits[d];
                    self.reference[d] = (self.reference[d] + self.sign[d] * dtheta).clamp(lo, hi);
                }
            }
        }
        Pd {
            kp: self.params.kp,
            kd: self.params.kd,
        }
        .torques(model, &self.reference, theta, theta_dot, gravity, torque);
        Ok(())
    }

    /// The references θ_d, rad.
    pub fn reference(&self) -> &[f64] {
        &self.reference
    }

    /// Each degree of freedom's mode.
    pub fn modes(&self) -> &[JointMode] {
        &self.mode
    }

    /// When each degree of freedom switched to torque control, s after the grasp started.
    pub fn switched_at(&self) -> &[Option<f64>] {
        &self.switched_at
    }

    /// Whether the grasp encloses the object: each closing finger in contact (seed 001: "it
    /// encloses each finger"), some closing joint of it in torque control — a finger whose
    /// proximal link presses the object grips it though its outer joint touches nothing.
    pub fn enclosed(&self) -> bool {
        self.untouched().next().is_none()
    }

    /// The closing fingers (model indices) none of whose closing joints has made contact.
    pub fn untouched(&self) -> impl Iterator<Item = usize> + '_ {
        self.fingers
            .iter()
            .filter(|(_, dofs)| dofs.iter().all(|&d| self.mode[d] != JointMode::Torque))
            .map(|(f, _)| *f)
    }
}

/// Minimum-jerk profile 0 → 1 over s ∈ [0, 1].
pub fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A preshape that closes the index finger's flexions by 0.6 rad and nothing else.
    fn setup() -> (HandModel, Preshape, GraspParams) {
        let model = HandModel::embedded("hit-dlr").unwrap();
        let open = vec![0.2; model.dofs()];
        let mut close = open.clone();
        for name in ["index_proximal", "index_medial"] {
            close[model.dof(name).unwrap()] += 0.6;
        }
        let p = Preshape {
            name: "test".into(),
            description: String::new(),
            open,
            close,
            fingers: vec![model.finger("index").unwrap()],
            centre: nalgebra::Vector3::zeros(),
            release: None,
        };
        (model, p, GraspParams::embedded())
    }

    #[test]
    fn a_joint_switches_to_torque_control_when_contact_passes_the_threshold() {
        let (model, p, params) = setup();
        let n = model.dofs();
        let mut c = ParallelControl::new(&model, params, 1e-3, &p).unwrap();
        let d = model.dof("index_proximal").unwrap();
        let sign = p.closing_sign(d);
        assert_eq!(sign, 1.0);
        let mut torque = vec![0.0; n];
        let zeros = vec![0.0; n];
        let theta = p.open.clone();
        // Just under τ_th: stays in position control.
        let mut tau = vec![0.0; n];
        tau[d] = -sign * 0.99 * params.tau_th;
        c.step(&model, &theta, &zeros, &tau, &zeros, &mut torque)
            .unwrap();
        assert_eq!(c.modes()[d], JointMode::Position);
        // Just over: torque control, the reference taken from the measured angle.
        tau[d] = -sign * 1.01 * params.tau_th;
        c.step(&model, &theta, &zeros, &tau, &zeros, &mut torque)
            .unwrap();
        assert_eq!(c.modes()[d], JointMode::Torque);
        assert!(c.switched_at()[d].is_some());
        // A torque pulling the finger closed (no contact) never switches a joint.
        let other = model.dof("thumb_proximal").unwrap();
        assert_eq!(c.modes()[other], JointMode::Position);
        // The index, the only closing finger, touches with its proximal joint: enclosed,
        // though its medial joint is still in position control.
        assert!(c.enclosed());
    }

    #[test]
    fn a_grasp_is_enclosed_when_every_closing_finger_touches() {
        let (model, mut p, params) = setup();
        let n = model.dofs();
        let thumb = model.dof("thumb_proximal").unwrap();
        p.close[thumb] += 0.6;
        p.fingers.insert(0, model.finger("thumb").unwrap());
        let mut c = ParallelControl::new(&model, params, 1e-3, &p).unwrap();
        let (mut torque, zeros) = (vec![0.0; n], vec![0.0; n]);
        let mut tau = vec![0.0; n];
        let press = |d: usize, tau: &mut [f64]| tau[d] = -p.closing_sign(d) * 2.0 * params.tau_th;
        assert!(!c.enclosed());
        // The index's medial joint meets the object: the thumb has not.
        press(model.dof("index_medial").unwrap(), &mut tau);
        c.step(&model, &p.open, &zeros, &tau, &zeros, &mut torque)
            .unwrap();
        assert!(!c.enclosed());
        assert_eq!(
            c.untouched().collect::<Vec<_>>(),
            [model.finger("thumb").unwrap()]
        );
        press(thumb, &mut tau);
        c.step(&model, &p.open, &zeros, &tau, &zeros, &mut torque)
            .unwrap();
        assert!(c.enclosed());
        assert_eq!(c.untouched().count(), 0);
    }

    #[test]
    fn in_contact_the_reference_moves_until_the_torque_is_the_desired_one() {
        let (model, p, params) = setup();
        let n = model.dofs();
        let d = model.dof("index_proximal").unwrap();
        let mut c = ParallelControl::new(&model, params, 1e-3, &p).unwrap();
        // A rigid wall at the preshape angle with a stiff contact: τ_ext follows the PD torque.
        let wall = p.open[d];
        let mut torque = vec![0.0; n];
        let zeros = vec![0.0; n];
        let mut tau = vec![0.0; n];
        tau[d] = -0.02; // contact from the first period
        for _ in 0..3000 {
            c.step(&model, &p.open, &zeros, &tau, &zeros, &mut torque)
                .unwrap();
            // The wall pushes back with what the actuator pushes against it.
            tau[d] = -torque[d].max(0.0);
        }
        assert_eq!(c.modes()[d], JointMode::Torque);
        assert!(
            (torque[d] - params.tau_d).abs() < 0.02 * params.tau_d,
            "held torque {} vs τ_d {}",
            torque[d],
            params.tau_d
        );
        assert!(c.reference()[d] > wall);
    }

    #[test]
    fn non_finite_measurements_are_refused_and_the_torques_zeroed() {
        let (model, p, params) = setup();
        let n = model.dofs();
        let mut c = ParallelControl::new(&model, params, 1e-3, &p).unwrap();
        let mut torque = vec![1.0; n];
        let zeros = vec![0.0; n];
        let mut theta = p.open.clone();
        theta[3] = f64::NAN;
        let e = c
            .step(&model, &theta, &zeros, &zeros, &zeros, &mut torque)
            .unwrap_err();
        assert!(e.to_string().contains("theta[3]"), "{e}");
        assert!(torque.iter().all(|t| *t == 0.0));
    }

    #[test]
    fn shipped_parameters_parse_and_bad_ones_are_named() {
        let p = GraspParams::embedded();
        assert_eq!(p.tau_th, SEED001_TAU_TH);
        let bad = DEFAULT_PARAMS.replace("tau_d = ", "tau_d = -");
        assert!(
            GraspParams::from_toml(&bad, "g.toml")
                .unwrap_err()
                .to_string()
                .contains("tau_d")
        );
        let bad = format!("{DEFAULT_PARAMS}\nextra = 1\n");
        assert!(
            GraspParams::from_toml(&bad, "g.toml")
                .unwrap_err()
                .to_string()
                .contains("extra")
        );
    }
}
