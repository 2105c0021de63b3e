//! Seed 001's autonomous-grasp experiment (its Sec. V.C, Figs. 10–11) as a repeatable trial: the
//! hand goes to a preshape, the arm brings the palm to the object, the hand closes — by seed
//! 001's parallel torque/position autograsp, or under full teleoperation (a glove reference the
//! operator closes, with hand tremor, through PD position control) — the arm lifts and holds.
//! Reported: whether the object came up and stayed, drops and slips, when each joint switched
//! to torque control, and the joint-torque standard deviation while holding (the seed claims
//! autograsp holds steadier torques than teleoperation).

use gauntlet_hands::{
    GraspParams, HandModel, JointMode, ParallelControl, Pd, Preshape, kin, min_jerk,
};
use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

use crate::error::PhysicsError;
use crate::objects::ObjectSpec;
use crate::scene::Scene;

/// How the hand is commanded while it closes and holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum HandMode {
    /// Seed 001's autograsp (parallel torque/position control).
    Autograsp,
    /// Full teleoperation: the operator closes the glove to the preshape's closing target and
    /// holds it there with physiological tremor of this standard deviation (rad, low-passed at
    /// [`TREMOR_HZ`]).
    Teleop {
        /// Tremor standard deviation, rad.
        tremor_rad: f64,
        /// Random seed of the tremor.
        seed: u64,
    },
}

/// Corner frequency of the simulated tremor, Hz (physiological tremor sits at 8–12 Hz; the
/// glove's filter passes less).
pub const TREMOR_HZ: f64 = 5.0;

/// One trial's set-up.
#[derive(Debug, Clone)]
pub struct TrialSpec {
    /// Name (for reports).
    pub name: String,
    /// The preshape.
    pub preshape: Preshape,
    /// The object.
    pub object: ObjectSpec,
    /// The palm's pose when it has reached the object.
    pub grasp_pose: Isometry3<f64>,
    /// Where the approach starts, relative to the grasp pose's position (world, m).
    pub approach_from: Vector3<f64>,
    /// How high the arm lifts, m.
    pub lift_m: f64,
    /// How long it holds after lifting, s.
    pub hold_s: f64,
}

impl TrialSpec {
    /// Seed 001's three autonomous grasps of its Fig. 10 with the HIT/DLR hand (`model`) and
    /// its `preshapes`: a precise grasp of a small object (thumb and index pinch a 24 mm square
    /// bar 80 mm tall at its centre from above, the fingers pointing down, the palm tilted so
    /// that the two fingertips are level: [`pinch_from_above`]), a cylindrical power grasp (a
    /// 50 mm, 0.2 kg bottle from the side, against the palm) and a sphere precise grasp (the
    /// thumb and three fingertips around a 40 mm, 40 g ball from above, the palm down). From
    /// the side the flexion axes are vertical and the fingertips close horizontally; from above
    /// with the palm down they also move up or down and can slide over the object. The arm
    /// places the palm as the seed's operator does ("controls the robot arm to the appropriate
    /// position … adjusting the hand palm's position and orientation"): the preshape's grasp
    /// centre on the object's centre (the ball's: 5 mm below it, where the fingertips close).
    pub fn seed001(
        model: &HandModel,
        preshapes: &gauntlet_hands::Preshapes,
    ) -> Result<Vec<Self>, PhysicsError> {
        let get = |name: &str| {
            preshapes
                .get(name)
                .cloned()
                .ok_or_else(|| PhysicsError::Parameter {
                    what: format!("preshape {name:?}"),
                    value: f64::NAN,
                    why: "is not in the hand's preshapes",
                })
        };
        let (top, side) = (from_above(), from_the_side());
        let place = |p: &Preshape, rot: nalgebra::UnitQuaternion<f64>, centre: Vector3<f64>| {
            grasp_pose(p, rot, centre)
        };
        let object = |name: &str, shape: crate::Shape, mass: f64| ObjectSpec {
            name: name.into(),
            shape,
            mass,
            at: [0.0, 0.0],
            base_z: 0.0,
            friction: 0.8,
            fixed: false,
            rolling_damping: 0.0,
        };
        let small = get("small-precision")?;
        let pinch = pinch_from_above(model, &small)?;
        let cylinder = get("cylinder-power")?;
        let sphere = get("sphere-precision")?;
        Ok(vec![
            Self {
                name: "small precise".into(),
                // Pinched at its centre: the bar does not swing about the line between the
                // fingertips (20 mm below the top of a 50 mm bar it turned 1 rad as it was lifted),
                // and the index's tip stays clear of the table (at 20 mm it met it).
                grasp_pose: place(&small, pinch, Vector3::new(0.0, 0.0, 0.04)),
                preshape: small,
                object: object(
                    "24 mm bar",
                    crate::Shape::Cuboid {
                        half_extents: [0.012, 0.012, 0.04],
                    },
                    0.03,
                ),
                approach_from: Vector3::new(0.0, 0.0, 0.05),
                lift_m: 0.1,
                hold_s: 1.5,
            },
            Self {
                name: "cylindrical power".into(),
                // The operator stops the palm 3 mm short of the bottle (the preshape's grasp
                // centre on its axis puts the palm against it; 3 mm further the palm pushed it
                // over, at 9 of 9 placements 3 mm apart around this pose the autograsp held).
                grasp_pose: place(&cylinder, side, Vector3::new(-0.003, 0.0, 0.07)),
                preshape: cylinder,
                object: object(
                    "50 mm bottle",
                    crate::Shape::Cylinder {
                        radius: 0.025,
                        half_height: 0.075,
                    },
                    0.2,
                ),
                approach_from: Vector3::new(-0.06, 0.0, 0.0),
                lift_m: 0.1,
                hold_s: 1.5,
            },
            Self {
                name: "sphere precise".into(),
                // The preshape's grasp centre lies 5 mm below the ball's centre.
                grasp_pose: place(&sphere, top, Vector3::new(0.0, 0.0, 0.015)),
                preshape: sphere,
                // 60 mm is too large for a fingertip grasp of this hand: the thumb reaches that
                // depth below the palm only nearly straight, at most 67 mm from the other tips.
                object: object("40 mm ball", crate::Shape::Ball { radius: 0.02 }, 0.04),
                approach_from: Vector3::new(0.0, 0.0, 0.05),
                lift_m: 0.1,
                hold_s: 1.5,
            },
        ])
    }
}

/// A palm orientation for grasping from above: the grasp side (palm −y) faces down, the
/// fingers point along world +x.
pub fn from_above() -> nalgebra::UnitQuaternion<f64> {
    nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
        nalgebra::Matrix3::from_columns(&[Vector3::y(), Vector3::z(), Vector3::x()]),
    ))
}

/// A palm orientation for grasping from the side: the grasp side faces world +x, the flexion
/// axis is vertical, the fingers point along world −y.
pub fn from_the_side() -> nalgebra::UnitQuaternion<f64> {
    nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
        nalgebra::Matrix3::from_columns(&[Vector3::z(), -Vector3::x(), -Vector3::y()]),
    ))
}

/// A palm orientation for pinching from above with `preshape`'s first two closing fingers (the
/// thumb and the index of seed 001's small precise grasp): the fingers point down, the grasp
/// side faces world +x, and the palm is turned about a horizontal axis until the two fingertips
/// are level, so that they meet a standing object's sides at one height.
pub fn pinch_from_above(
    model: &HandModel,
    preshape: &Preshape,
) -> Result<nalgebra::UnitQuaternion<f64>, PhysicsError> {
    let down = nalgebra::UnitQuaternion::from_rotation_matrix(
        &nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[
            -Vector3::y(),
            -Vector3::x(),
            -Vector3::z(),
        ])),
    );
    let [a, b] = match preshape.fingers.as_slice() {
        [a, b, ..] => [*a, *b].map(|f| down * kin::fingertip(&model.fingers[f], &preshape.open)),
        _ => {
            return Err(PhysicsError::Parameter {
                what: format!("preshape {:?}", preshape.name),
                value: preshape.fingers.len() as f64,
                why: "closes fewer than two fingers: nothing to pinch with",
            });
        }
    };
    let d = b - a;
    let level = Vector3::new(d.x, d.y, 0.0);
    match nalgebra::UnitQuaternion::rotation_between(&d, &level) {
        Some(tilt) if level.norm() > 1e-3 => Ok(tilt * down),
        _ => Err(PhysicsError::Parameter {
            what: format!("preshape {:?} pinch", preshape.name),
            value: d.norm(),
            why: "has its two fingertips less than 1 mm apart across: no level pinch",
        }),
    }
}

/// The palm pose that puts `preshape`'s grasp centre on `centre` (world) with the palm turned
/// `rotation`: where seed 001's operator places the hand before pressing the grasp button.
pub fn grasp_pose(
    preshape: &Preshape,
    rotation: nalgebra::UnitQuaternion<f64>,
    centre: Vector3<f64>,
) -> Isometry3<f64> {
    Isometry3::from_parts((centre - rotation * preshape.centre).into(), rotation)
}

impl TrialSpec {
    /// Where the approach starts: the grasp pose moved by `approach_from`.
    pub fn approach_start(&self) -> Isometry3<f64> {
        Isometry3::from_parts(
            (self.grasp_pose.translation.vector + self.approach_from).into(),
            self.grasp_pose.rotation,
        )
    }

    /// The trial's scene: `model` open in the preshape at the approach's start, the object on
    /// the table, stepped every `dt` s.
    pub fn scene(&self, model: &HandModel, dt: f64) -> Result<Scene, PhysicsError> {
        Scene::new(
            model,
            &self.approach_start(),
            &self.preshape.open,
            std::slice::from_ref(&self.object),
            dt,
        )
    }
}

/// The phases, with their durations, s.
const SETTLE_S: f64 = 0.3;
const APPROACH_S: f64 = 0.8;
const LIFT_S: f64 = 1.0;

/// One period of a trial (Fig. 11's data).
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Phase: settle, approach, close, lift, hold.
    pub phase: &'static str,
    /// Angles of the degrees of freedom, rad.
    pub angles: Vec<f64>,
    /// Actuator torques, N·m.
    pub torques: Vec<f64>,
    /// Contact torques, N·m.
    pub tau_ext: Vec<f64>,
    /// Which degrees of freedom are in torque control (autograsp).
    pub torque_mode: Vec<bool>,
    /// The object's pose after the step (world).
    pub object: Isometry3<f64>,
}

/// What a trial gave.
#[derive(Debug, Clone)]
pub struct TrialResult {
    /// The trial's name.
    pub name: String,
    /// How the hand was commanded.
    pub mode: HandMode,
    /// How far the object rose with the arm, m (the lift is `TrialSpec::lift_m`).
    pub rise_m: f64,
    /// Whether it came up with the hand and was still held at the end.
    pub success: bool,
    /// Drops and slips counted.
    pub drops: u32,
    /// Slips counted.
    pub slips: u32,
    /// When each degree of freedom switched to torque control, s after closing began.
    pub switched: Vec<(String, f64)>,
    /// Standard deviation of the actuator torque while holding, averaged over the closing
    /// degrees of freedom, N·m.
    pub hold_torque_std: f64,
    /// Mean actuator torque while holding, over the closing degrees of freedom, N·m.
    pub hold_torque_mean: f64,
    /// Every period.
    pub samples: Vec<Sample>,
    /// Wall time per physics step, s (p50, p99, max).
    pub step_s: (f64, f64, f64),
}

/// Run one trial at period `dt` s.
pub fn run_trial(
    model: &HandModel,
    params: &GraspParams,
    spec: &TrialSpec,
    mode: HandMode,
    dt: f64,
) -> Result<TrialResult, PhysicsError> {
    let start = spec.approach_start();
    let mut scene = spec.scene(model, dt)?;
    let n = model.dofs();
    let mut ctl = ParallelControl::new(model, *params, dt, &spec.preshape).map_err(|e| {
        PhysicsError::Parameter {
            what: format!("autograsp ({e})"),
            value: f64::NAN,
            why: "is not usable",
        }
    })?;
    let pd = Pd {
        kp: params.kp,
        kd: params.kd,
    };
    let (mut torque, mut grav, mut reference) =
        (vec![0.0; n], vec![0.0; n], spec.preshape.open.clone());
    let close_s = params.close_time_s + 0.5;
    let total = SETTLE_S + APPROACH_S + close_s + LIFT_S + spec.hold_s;
    let steps = (total / dt).round() as usize;
    let object_z0 = scene.object_pose(0).map_or(0.0, |p| p.translation.z);
    let (mut rng, tremor) = match mode {
        HandMode::Teleop { tremor_rad, seed } => {
            (rand::rngs::SmallRng::seed_from_u64(seed), tremor_rad)
        }
        HandMode::Autograsp => (rand::rngs::SmallRng::seed_from_u64(0), 0.0),
    };
    // A first-order low-pass of white noise with the variance `tremor²` at its output.
    let a = (-2.0 * std::f64::consts::PI * TREMOR_HZ * dt).exp();
    let white =
        Normal::new(0.0, tremor * (1.0 - a * a).sqrt()).map_err(|_| PhysicsError::Parameter {
            what: "tremor_rad".into(),
            value: tremor,
            why: "must be a number ≥ 0",
        })?;
    let mut shake = vec![0.0; n];
    let closing: Vec<usize> = (0..n)
        .filter(|&d| spec.preshape.closing_sign(d) != 0.0)
        .collect();
    let mut samples = Vec::with_capacity(steps);
    let mut step_times = Vec::with_capacity(steps);
    let mut hold_torques: Vec<Vec<f64>> = vec![Vec::new(); n];
    for k in 0..steps {
        let t = k as f64 * dt;
        let (phase, palm) = if t < SETTLE_S {
            ("settle", start)
        } else if t < SETTLE_S + APPROACH_S {
            let s = min_jerk((t - SETTLE_S) / APPROACH_S);
            (
                "approach",
                Isometry3::from_parts(
                    (spec.grasp_pose.translation.vector + spec.approach_from * (1.0 - s)).into(),
                    spec.grasp_pose.rotation,
                ),
            )
        } else if t < SETTLE_S + APPROACH_S + close_s {
            ("close", spec.grasp_pose)
        } else {
            let s = min_jerk((t - SETTLE_S - APPROACH_S - close_s) / LIFT_S);
            let up = Vector3::new(0.0, 0.0, spec.lift_m * s);
            let phase = if s < 1.0 { "lift" } else { "hold" };
            (
                phase,
                Isometry3::from_parts(
                    (spec.grasp_pose.translation.vector + up).into(),
                    spec.grasp_pose.rotation,
                ),
            )
        };
        kin::gravity_torques(model, scene.angles(), &scene.gravity_in_palm(), &mut grav);
        let closing_now = !matches!(phase, "settle" | "approach");
        match mode {
            HandMode::Autograsp if closing_now => {
                if ctl
                    .step(
                        model,
                        scene.angles(),
                        scene.velocities(),
                        scene.tau_ext(),
                        &grav,
                        &mut torque,
                    )
                    .is_err()
                {
                    torque.iter_mut().for_each(|x| *x = 0.0);
                }
            }
            HandMode::Teleop { .. } if closing_now => {
                let tc = t - SETTLE_S - APPROACH_S;
                let s = min_jerk(tc / params.close_time_s);
                for d in 0..n {
                    shake[d] = a * shake[d] + white.sample(&mut rng);
                    let (lo, hi) = model.dof_limits[d];
                    let q = spec.preshape.open[d]
                        + s * (spec.preshape.close[d] - spec.preshape.open[d]);
                    reference[d] = if spec.preshape.closing_sign(d) != 0.0 {
                        (q + shake[d]).clamp(lo, hi)
                    } else {
                        q
                    };
                }
                pd.torques(
                    model,
                    &reference,
                    scene.angles(),
                    scene.velocities(),
                    &grav,
                    &mut torque,
                );
            }
            _ => pd.torques(
                model,
                &spec.preshape.open,
                scene.angles(),
                scene.velocities(),
                &grav,
                &mut torque,
            ),
        }
        let began = std::time::Instant::now();
        scene.step(&palm, &torque);
        step_times.push(began.elapsed().as_secs_f64());
        if phase == "hold" {
            for &d in &closing {
                hold_torques[d].push(torque[d]);
            }
        }
        samples.push(Sample {
            t,
            phase,
            angles: scene.angles().to_vec(),
            torques: torque.clone(),
            tau_ext: scene.tau_ext().to_vec(),
            torque_mode: ctl
                .modes()
                .iter()
                .map(|m| *m == JointMode::Torque && mode == HandMode::Autograsp)
                .collect(),
            object: scene.object_pose(0).unwrap_or_else(Isometry3::identity),
        });
    }
    let rise = scene.object_pose(0).map_or(0.0, |p| p.translation.z) - object_z0;
    let events = scene.object_events(0).unwrap_or_default();
    let (mut std_sum, mut mean_sum) = (0.0, 0.0);
    for &d in &closing {
        let v = &hold_torques[d];
        let m = v.iter().sum::<f64>() / v.len().max(1) as f64;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len().max(1) as f64;
        std_sum += var.sqrt();
        mean_sum += m;
    }
    let c = closing.len().max(1) as f64;
    step_times.sort_by(f64::total_cmp);
    let pick = |q: f64| {
        step_times
            .get(((step_times.len() as f64 - 1.0) * q).round() as usize)
            .copied()
            .unwrap_or(0.0)
    };
    Ok(TrialResult {
        name: spec.name.clone(),
        mode,
        rise_m: rise,
        success: rise > 0.8 * spec.lift_m && events.held,
        drops: events.drops,
        slips: events.slips,
        switched: ctl
            .switched_at()
            .iter()
            .enumerate()
            .filter_map(|(d, s)| {
                s.filter(|_| mode == HandMode::Autograsp)
                    .map(|s| (model.dof_names[d].clone(), s))
            })
            .collect(),
        hold_torque_std: std_sum / c,
        hold_torque_mean: mean_sum / c,
        samples,
        step_s: (
            pick(0.5),
            pick(0.99),
            step_times.last().copied().unwrap_or(0.0),
        ),
    })
}
