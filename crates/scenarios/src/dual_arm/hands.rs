//! Seed 002's hands on its two arms (`dual-hand`): a Schunk SAH on arm A driven by a CyberGlove
//! through the seed's Table 1, a Schunk SDH on arm B through Table 2, each hand in contact
//! physics on its arm's flange (`assets/robots/staubli_tx90_{sah,sdh}.urdf`: an angled adapter,
//! the hand as two boxes for the arms' guard, the `tcp` its grasp point). As seed 002's
//! SinCybTrac nodes do, each glove sample is paired with its wrist tracker by time stamp — the
//! tracker's pose interpolated at the glove's time, the skew bounded, stale never paired with
//! fresh — and the pair is the operator's input: the arm's servo is fed the paired wrist pose,
//! the hand the glove's posture. Each hand's scene holds the table and its object — arm A's the
//! prism and the box's walls, arm B's the can — and the operators take them: the SAH puts the
//! prism in the box, the SDH sets the can on its mark. (Two scenes: the prism and the can never
//! meet.)

use anyhow::{Context, Result};
use gauntlet_core::{Stage, Tap, TrackerSample};
use gauntlet_hands::{GraspParams, HandControl, HandModel, JointMap, kin};
use gauntlet_kinematics::Chain;
use gauntlet_physics::{ObjectSpec, Scene, Shape};
use gauntlet_runtime::{FaultKind, FaultPlan, Faults, Percentiles, Sample};
use gauntlet_signal::{SyncCounts, SyncParams, Synchroniser};
use nalgebra::{Isometry3, Vector3};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use super::config::{DualScenario, SceneConfig};
pub use super::hands_config::{HandSide, HandsConfig};

/// The CyberGlove's sensors.
const SENSORS: usize = 22;

/// The hand of each arm, A then B: (model, seed 002's table, the link of the arm's
/// description that is the hand's palm frame).
pub const HANDS: [(&str, &str, &str); 2] = [
    ("sah", "seed002-sah", "sah_palm"),
    ("sdh", "seed002-sdh", "sdh_palm"),
];

/// One arm's glove, synchroniser and hand.
pub(super) struct ArmHand {
    pub(super) map: JointMap,
    pub(super) control: HandControl,
    pub(super) scene: Scene,
    pub(super) sync: Synchroniser,
    /// The operator's own hand now: 0 open … 1 closed (first order toward either).
    closure: f64,
    /// Where the palm is in the arm's `tcp` frame.
    tcp_from_palm: Isometry3<f64>,
    /// Where the palm was at the end of the last period (world).
    palm_was: Isometry3<f64>,
    next_glove: u64,
    /// Scratch.
    sensors: Vec<f64>,
    posture: Vec<f64>,
    grav: Vec<f64>,
    pub(super) torque: Vec<f64>,
    state: Vec<f64>,
    pub(super) rejected_glove: u64,
}

impl ArmHand {
    /// The palm in the world with the arm's `tcp` at `tcp`.
    fn palm(&self, tcp: &Isometry3<f64>) -> Isometry3<f64> {
        tcp * self.tcp_from_palm
    }

    /// The glove reading in `sensors` through the table to the hand's reference (a refused one
    /// is counted and the hand holds).
    fn read_glove(&mut self) {
        match self.map.apply(&self.sensors, &mut self.posture) {
            Ok(()) => {
                let _ = self.control.set_follow(&self.posture);
            }
            Err(_) => self.rejected_glove += 1,
        }
    }
}

/// What an operator's glove reads with the hand (`side`) `closure` of the way from open (0) to
/// closed (1), noise aside, into `out` (the CyberGlove's 22 sensors): the fingers' MCP and
/// PIP/DIP flexions and the thumb's roll and flexions as configured, abductions, the palm arch
/// and the wrist at 0.
pub(super) fn glove_posture<'a>(side: &HandSide, closure: f64, out: &'a mut [f64]) -> &'a [f64] {
    let at = |[open, closed]: [f64; 2]| (open + (closed - open) * closure).to_radians();
    for (i, s) in out.iter_mut().enumerate() {
        *s = match i {
            0 => at(side.thumb_roll_deg),
            1 | 2 => at(side.thumb_deg),
            4 | 7 | 11 | 15 => at(side.mcp_deg),
            5 | 6 | 8 | 9 | 12 | 13 | 16 | 17 => at(side.pip_deg),
            _ => 0.0,
        };
    }
    out
}

/// Where a hand's palm frame (`palm`, a link of the arm's description) is in its arm's `tcp`
/// frame.
pub(super) fn palm_in_tcp(urdf: &str, palm: &str) -> Result<Isometry3<f64>> {
    let tcp = Chain::from_urdf(urdf, "base_link", "tcp")?;
    let palm = Chain::from_urdf(urdf, "base_link", palm)?;
    let q = vec![0.0; tcp.dof()];
    Ok(tcp.forward(&q).inverse() * palm.forward(&q))
}

/// Where arm `k`'s object stands: its grasp point (arm A's prism under `scene.prism`).
fn object_at(cfg: &HandsConfig, scene: &SceneConfig, k: usize) -> [f64; 3] {
    if k == 0 {
        scene.prism
    } else {
        cfg.b.at.unwrap_or(scene.prism)
    }
}

/// Arm `k`'s object standing on the table under its grasp point.
fn object(cfg: &HandsConfig, scene: &SceneConfig, k: usize) -> Result<ObjectSpec> {
    let side = cfg.side(k);
    let [x, y, _] = object_at(cfg, scene, k);
    Ok(ObjectSpec {
        name: side.object.clone(),
        shape: side.shape()?,
        mass: side.mass_kg,
        at: [x, y],
        base_z: 0.0,
        friction: side.friction,
        fixed: false,
        rolling_damping: 0.0,
    })
}

/// The gloves as `--fault` names them, arm A's then arm B's.
pub const GLOVES: [&str; 2] = ["a-glove", "b-glove"];

/// One CyberGlove report: its 22 calibrated angles, rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct GloveReading([f64; SENSORS]);

impl Sample for GloveReading {
    // Stamped by the tick it arrives at (`Hands::new` refuses a time jump).
    fn shift(&mut self, _by: f64) {}
    fn poison(&mut self) {
        self.0 = [f64::NAN; SENSORS];
    }
}

/// Physics steps per control period: the hands' contact physics is stepped at 1 kHz or faster
/// (at 500 Hz the SAH's light fingers diverged within two seconds).
const PHYSICS_DT_MAX: f64 = 1e-3;

/// Both arms' hands and gloves.
pub struct Hands {
    pub(super) arms: Vec<ArmHand>,
    substeps: usize,
    /// When a hand's simulation left its joint limits by more than a radian or stopped being
    /// finite (the run fails), per arm.
    pub(super) diverged_at: [Option<f64>; 2],
    period: f64,
    noise: Normal<f64>,
    rng: SmallRng,
    cfg: HandsConfig,
    /// Where each arm's object should end (horizontally, world): the box's centre, the mark.
    goals: [[f64; 2]; 2],
    /// Wall-clock time of each hand's physics per control period (its substeps), µs.
    physics_us: [gauntlet_runtime::Distribution; 2],
    /// Each glove's fault plan (none unless `--fault` names it).
    glove_faults: [FaultPlan<GloveReading>; 2],
}

/// What a dual-hand run measured of the hands.
#[derive(Debug, Clone, Serialize)]
pub struct HandsSummary {
    /// The hands, A then B.
    pub hands: [String; 2],
    /// Glove samples paired with a tracker pose, and refused (stale, gaps, bad), per arm.
    pub sync: [SyncCounts; 2],
    /// Glove readings the table refused (non-finite), per arm.
    pub rejected_glove: [u64; 2],
    /// When a hand's simulation diverged (left its joint limits by more than a radian), per
    /// arm: the run fails.
    pub diverged_at_s: [Option<f64>; 2],
    /// What happened to each arm's object (A's prism, B's can): held now, drops, slips, the
    /// longest hold, where it ends.
    pub objects: [HeldObject; 2],
    /// Wall-clock time of each hand's physics (hand and object, rapier) per control period —
    /// its 1 kHz substeps — µs, per arm.
    pub physics_step_us: [Percentiles; 2],
}

/// An arm's object, from its hand's physics.
#[derive(Debug, Clone, Serialize)]
pub struct HeldObject {
    /// What it is (`prism`, `can`).
    pub name: String,
    /// Whether the hand holds it at the end.
    pub held: bool,
    /// Times it fell from the hand (touching no finger, standing on nothing).
    pub drops: u32,
    /// Times it moved more than 5 mm in the hand while held.
    pub slips: u32,
    /// The longest hold, s.
    pub longest_hold_s: f64,
    /// Where it ends, world, m.
    pub at: [f64; 3],
    /// How far its axis ends from upright, deg.
    pub tilt_deg: f64,
    /// How far it is from where it should end (arm A's: the box's centre, arm B's: its mark),
    /// horizontally, mm.
    pub from_goal_mm: f64,
}

impl HeldObject {
    fn of(scene: &Scene, goal: [f64; 2]) -> Self {
        let e = scene.object_events(0).unwrap_or_default();
        let pose = scene.object_pose(0).unwrap_or_else(Isometry3::identity);
        Self {
            name: scene
                .objects()
                .next()
                .map_or_else(String::new, |o| o.name.clone()),
            held: e.held,
            drops: e.drops,
            slips: e.slips,
            longest_hold_s: e.longest_hold_s,
            at: pose.translation.vector.into(),
            tilt_deg: gauntlet_physics::tilt_deg(&pose),
            from_goal_mm: (pose.translation.x - goal[0]).hypot(pose.translation.y - goal[1]) * 1e3,
        }
    }
}

impl Hands {
    /// `s`'s two hands (`cfg`, its `[hands]`) open on their arms with the arms' `tcp`s at
    /// `tcps` (world), stepped every control period, over the table with their objects; arm
    /// A's beside the box too; the gloves' noise from `seed`, the gloves failing as `faults` say
    /// (a replay's: none, it reads what came through).
    pub fn new(
        s: &DualScenario,
        cfg: &HandsConfig,
        tcps: [Isometry3<f64>; 2],
        seed: u64,
        faults: &Faults,
    ) -> Result<Self> {
        let (scene_cfg, dt) = (&s.scene, 1.0 / s.control.rate_hz);
        if let Some(f) = faults
            .0
            .iter()
            .find(|f| matches!(f.kind, FaultKind::TimeJump(_)) && GLOVES.contains(&&*f.device))
        {
            anyhow::bail!(
                "--fault `{f}`: the gloves' readings in this scenario carry no time stamp of their own (they are stamped on arrival, then paired with the trackers): a time jump cannot happen to them"
            );
        }
        let substeps = (dt / PHYSICS_DT_MAX).ceil().max(1.0) as usize;
        let mut arms = Vec::new();
        for (k, (hand, table, palm_link)) in HANDS.iter().enumerate() {
            let model = HandModel::embedded(hand)?;
            let (map, _) = JointMap::embedded(table)?;
            let n = model.dofs();
            let mut posture = vec![0.0; n];
            map.apply(
                glove_posture(cfg.side(k), 0.0, &mut [0.0; SENSORS]),
                &mut posture,
            )?;
            let tcp_from_palm = palm_in_tcp(s.urdf(k), palm_link)
                .with_context(|| format!("where arm {}'s hand sits", super::ARMS[k]))?;
            let palm = tcps[k] * tcp_from_palm;
            let objects = [object(cfg, scene_cfg, k)?];
            let mut scene = Scene::new(&model, &palm, &posture, &objects, dt / substeps as f64)
                .with_context(|| format!("the {hand} hand's scene"))?;
            // The guard's table (the scene's own is 1.6 m square about the origin: arm B's side
            // lies beyond it), and for arm A the box's walls.
            scene.remove_table();
            for b in super::scene_boxes(scene_cfg)
                .iter()
                .filter(|b| k == 0 || b.name == "table")
            {
                scene.add_fixture(&ObjectSpec {
                    name: b.name.to_owned(),
                    shape: Shape::Cuboid {
                        half_extents: b.size.map(|v| v / 2.0),
                    },
                    mass: 1.0,
                    at: [b.center[0], b.center[1]],
                    base_z: b.center[2] - b.size[2] / 2.0,
                    friction: 0.6,
                    fixed: true,
                    rolling_damping: 0.0,
                })?;
            }
            let mut control = HandControl::new(&model, GraspParams::embedded(), dt, &posture)?;
            control.set_follow(&posture)?;
            control.teleoperate();
            arms.push(ArmHand {
                map,
                control,
                scene,
                sync: Synchroniser::new(SyncParams {
                    max_skew_s: cfg.max_skew_ms * 1e-3,
                    max_gap_s: cfg.max_gap_ms * 1e-3,
                }),
                closure: 0.0,
                tcp_from_palm,
                palm_was: palm,
                next_glove: 0,
                sensors: vec![0.0; SENSORS],
                posture,
                grav: vec![0.0; n],
                torque: vec![0.0; n],
                state: Vec::with_capacity(3 * n),
                rejected_glove: 0,
            });
        }
        Ok(Self {
            arms,
            substeps,
            diverged_at: [None; 2],
            period: 1.0 / cfg.glove_rate_hz,
            noise: Normal::new(0.0, cfg.glove_noise_deg.to_radians())?,
            rng: SmallRng::seed_from_u64(seed ^ 0x61_0e5),
            cfg: cfg.clone(),
            goals: [
                [scene_cfg.box_center[0], scene_cfg.box_center[1]],
                cfg.b.mark.unwrap_or([0.0; 2]),
            ],
            physics_us: [
                gauntlet_runtime::Distribution::new(),
                gauntlet_runtime::Distribution::new(),
            ],
            glove_faults: GLOVES.map(|g| faults.plan(g)),
        })
    }

    /// A tracker reading of arm `k` for the synchroniser (a refused one is counted there).
    pub(super) fn tracker(&mut self, k: usize, s: TrackerSample) {
        let _ = self.arms[k].sync.push(s);
    }

    /// Arm `k`'s operator at `t` with the hand closing (`grip`) or not: when the glove reports
    /// (through its fault plan), its reading goes to the hand and is paired with the wrist; the
    /// paired sample (stamped with the glove's time) is returned for the arm's servo. A glove
    /// that is gone is an error naming it; a silent one feeds the servo nothing (its watchdog
    /// stops the arm) and the hand holds its posture.
    pub(super) fn glove(
        &mut self,
        k: usize,
        t: f64,
        dt: f64,
        grip: bool,
        tap: &mut impl Tap,
    ) -> Result<Option<TrackerSample>, String> {
        let cfg = &self.cfg;
        let a = &mut self.arms[k];
        let goal = if grip { 1.0 } else { 0.0 };
        a.closure += (goal - a.closure) * (dt / cfg.close_s).min(1.0);
        let due = ((t + 1e-9) / self.period).floor();
        let polled = (due >= a.next_glove as f64).then(|| {
            a.next_glove = due as u64 + 1;
            // The glove reads the operator's hand, each sensor with its noise.
            let mut r = [0.0; SENSORS];
            glove_posture(cfg.side(k), a.closure, &mut r);
            for v in &mut r {
                *v += self.noise.sample(&mut self.rng);
            }
            GloveReading(r)
        });
        let came = self.glove_faults[k]
            .apply(t, Ok(polled))
            .map_err(|e| e.to_string())?;
        let Some(GloveReading(r)) = came else {
            return Ok(None);
        };
        a.sensors.copy_from_slice(&r);
        tap.record(Stage::GloveAngles(k as u8), t, &a.sensors);
        a.read_glove();
        let Ok(paired) = a.sync.pair(t) else {
            return Ok(None);
        };
        tap.record(Stage::GlovePairing(k as u8), t, &[paired.skew_s]);
        Ok(Some(TrackerSample {
            t,
            pose: paired.pose,
            clutch: paired.clutch,
        }))
    }

    /// Arm `k`'s glove reading `sensors` (a recording's), to its hand.
    pub(super) fn replay_glove(&mut self, k: usize, sensors: &[f64]) {
        let a = &mut self.arms[k];
        if sensors.len() == a.sensors.len() {
            a.sensors.copy_from_slice(sensors);
            a.read_glove();
        } else {
            a.rejected_glove += 1;
        }
    }

    /// The hands' control (after the arms' commands have left).
    pub(super) fn control(&mut self, t: f64, tap: &mut impl Tap) {
        for (k, a) in self.arms.iter_mut().enumerate() {
            let (model, scene) = (a.control.model(), &a.scene);
            kin::gravity_torques(model, scene.angles(), &scene.gravity_in_palm(), &mut a.grav);
            a.control.step(
                scene.angles(),
                scene.velocities(),
                scene.tau_ext(),
                &a.grav,
                &mut a.torque,
            );
            tap.record(Stage::HandCommand(k as u8), t, &a.torque);
        }
    }

    /// The hands' physics with the arms' `tcp`s at `tcps` (world).
    pub(super) fn physics(&mut self, t: f64, tcps: [Isometry3<f64>; 2], tap: &mut impl Tap) {
        for (k, a) in self.arms.iter_mut().enumerate() {
            // The arm moves through the period, not in one jump at its start: each physics
            // substep takes the palm its share of the way (a palm that jumped once a period and
            // rested between shook the prism out of the SAH's grasp).
            let palm = a.palm(&tcps[k]);
            let began = std::time::Instant::now();
            for i in 1..=self.substeps {
                let f = i as f64 / self.substeps as f64;
                a.scene.step(&a.palm_was.lerp_slerp(&palm, f), &a.torque);
            }
            a.palm_was = palm;
            self.physics_us[k].add(began.elapsed().as_secs_f64() * 1e6, t);
            let sc = &a.scene;
            let limits = &a.control.model().dof_limits;
            let wild = sc
                .angles()
                .iter()
                .zip(limits)
                .any(|(q, (lo, hi))| !(q.is_finite() && *q > lo - 1.0 && *q < hi + 1.0));
            if wild && self.diverged_at[k].is_none() {
                self.diverged_at[k] = Some(t);
            }
            a.state.clear();
            a.state.extend_from_slice(sc.angles());
            a.state.extend_from_slice(sc.velocities());
            a.state.extend_from_slice(sc.tau_ext());
            tap.record(Stage::HandState(k as u8), t, &a.state);
        }
    }

    /// Arm `k`'s object now.
    pub fn object(&self, k: usize) -> HeldObject {
        HeldObject::of(&self.arms[k].scene, self.goals[k])
    }

    /// Where arm `k`'s object is (its centre, world) while its hand holds it; allocates
    /// nothing (the operators look every tick).
    pub(super) fn held_at(&self, k: usize) -> Option<Vector3<f64>> {
        let scene = &self.arms[k].scene;
        scene
            .object_events(0)
            .filter(|e| e.held)
            .and(scene.object_pose(0))
            .map(|p| p.translation.vector)
    }

    /// Tap the operator's hand closure and whether arm A's hand holds the prism (the gripper's
    /// stream in `dual-arm`), where the prism is (its centre, world), and arm B's can's pose.
    pub(super) fn record_objects(&self, t: f64, tap: &mut impl Tap) {
        let a = &self.arms[0];
        let e = a.scene.object_events(0).unwrap_or_default();
        tap.record(Stage::Gripper, t, &[a.closure, f64::from(u8::from(e.held))]);
        let p = a
            .scene
            .object_pose(0)
            .map_or(Vector3::zeros(), |p| p.translation.vector);
        tap.record(Stage::ObjectPosition, t, &[p.x, p.y, p.z]);
        if let Some(p) = self.arms[1].scene.object_pose(0) {
            let (v, q) = (p.translation.vector, p.rotation);
            tap.record(
                Stage::ObjectPose(1),
                t,
                &[v.x, v.y, v.z, q.i, q.j, q.k, q.w],
            );
        }
    }

    /// What the hands measured.
    pub fn summary(&self) -> HandsSummary {
        HandsSummary {
            hands: [0, 1].map(|k| self.arms[k].control.model().name.clone()),
            sync: [0, 1].map(|k| self.arms[k].sync.counts()),
            rejected_glove: [0, 1].map(|k| self.arms[k].rejected_glove),
            diverged_at_s: self.diverged_at,
            objects: [0, 1].map(|k| self.object(k)),
            physics_step_us: [0, 1].map(|k| self.physics_us[k].percentiles()),
        }
    }
}
