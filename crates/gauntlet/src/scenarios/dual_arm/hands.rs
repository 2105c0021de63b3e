//! Seed 002's hands on its two arms (`dual-hand`): a Schunk SAH on arm A driven by a CyberGlove
//! through the seed's Table 1, a Schunk SDH on arm B through Table 2, each hand in contact
//! physics with its palm on its arm's TCP. As seed 002's SinCybTrac nodes do, each glove sample
//! is paired with its wrist tracker by time stamp — the tracker's pose interpolated at the
//! glove's time, the skew bounded, stale never paired with fresh — and the pair is the operator's
//! input: the arm's servo is fed the paired wrist pose, the hand the glove's posture.

use anyhow::{Context, Result};
use gauntlet_core::{Stage, Tap, TrackerSample};
use gauntlet_hands::{GraspParams, HandControl, HandModel, JointMap, kin};
use gauntlet_physics::Scene;
use gauntlet_signal::{SyncCounts, SyncParams, Synchroniser};
use nalgebra::Isometry3;
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use crate::config::{non_negative, positive};

/// The CyberGlove's sensors.
const SENSORS: usize = 22;

/// `[hands]` of a dual-arm file: with it the scenario is `dual-hand`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandsConfig {
    /// Glove readings per second.
    pub glove_rate_hz: f64,
    /// Noise of a calibrated glove angle, deg.
    pub glove_noise_deg: f64,
    /// Largest glove–tracker skew paired, ms.
    pub max_skew_ms: f64,
    /// Largest gap between the two tracker readings a pose is interpolated between, ms.
    pub max_gap_ms: f64,
    /// The operator's finger flexion with the hand open and closed, deg.
    pub open_deg: f64,
    /// With the hand closed (the grip), deg.
    pub closed_deg: f64,
    /// How long the operator's hand takes to close or open, s (first order).
    pub close_s: f64,
}

impl HandsConfig {
    pub(super) fn check(&self) -> Result<()> {
        positive("hands.glove_rate_hz", self.glove_rate_hz)?;
        non_negative("hands.glove_noise_deg", self.glove_noise_deg)?;
        positive("hands.max_skew_ms", self.max_skew_ms)?;
        positive("hands.max_gap_ms", self.max_gap_ms)?;
        non_negative("hands.open_deg", self.open_deg)?;
        positive("hands.closed_deg", self.closed_deg)?;
        positive("hands.close_s", self.close_s)?;
        Ok(())
    }
}

/// The hand of each arm, A then B: (model, seed 002's table).
pub const HANDS: [(&str, &str); 2] = [("sah", "seed002-sah"), ("sdh", "seed002-sdh")];

/// One arm's glove, synchroniser and hand.
pub(super) struct ArmHand {
    pub(super) map: JointMap,
    pub(super) control: HandControl,
    pub(super) scene: Scene,
    pub(super) sync: Synchroniser,
    /// The operator's own finger flexion now (first order toward open or closed), rad.
    flexion: f64,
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
}

impl Hands {
    /// The two hands open, their palms at `palms` (world), stepped every `dt` s.
    pub fn new(cfg: &HandsConfig, palms: [Isometry3<f64>; 2], dt: f64, seed: u64) -> Result<Self> {
        let substeps = (dt / PHYSICS_DT_MAX).ceil().max(1.0) as usize;
        let mut arms = Vec::new();
        for (k, (hand, table)) in HANDS.iter().enumerate() {
            let model = HandModel::embedded(hand)?;
            let (map, _) = JointMap::embedded(table)?;
            let n = model.dofs();
            let mut posture = vec![0.0; n];
            let open = vec![cfg.open_deg.to_radians(); SENSORS];
            map.apply(&open, &mut posture)?;
            let mut scene = Scene::new(&model, &palms[k], &posture, &[], dt / substeps as f64)
                .with_context(|| format!("the {hand} hand's scene"))?;
            // The arms' guard keeps their links off the table but knows nothing of the hands,
            // and the prism is still taken by the gripper model: in these scenes the hands
            // touch nothing (Fig. 5's push into the table crushed the SAH's fingers on it).
            scene.remove_table();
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
                flexion: cfg.open_deg.to_radians(),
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
        })
    }

    /// A tracker reading of arm `k` for the synchroniser (a refused one is counted there).
    pub(super) fn tracker(&mut self, k: usize, s: TrackerSample) {
        let _ = self.arms[k].sync.push(s);
    }

    /// Arm `k`'s operator at `t` with the hand closing (`grip`) or not: when the glove reports,
    /// its reading goes to the hand and is paired with the wrist; the paired sample (stamped
    /// with the glove's time) is returned for the arm's servo.
    pub(super) fn glove(
        &mut self,
        k: usize,
        t: f64,
        dt: f64,
        grip: bool,
        tap: &mut impl Tap,
    ) -> Option<TrackerSample> {
        let cfg = &self.cfg;
        let a = &mut self.arms[k];
        let goal = if grip { cfg.closed_deg } else { cfg.open_deg }.to_radians();
        a.flexion += (goal - a.flexion) * (dt / cfg.close_s).min(1.0);
        let due = ((t + 1e-9) / self.period).floor();
        if due < a.next_glove as f64 {
            return None;
        }
        a.next_glove = due as u64 + 1;
        // Every flexion sensor bent as the operator's fingers are; abductions and the thumb
        // roll held at 0, each with the glove's noise.
        for (i, s) in a.sensors.iter_mut().enumerate() {
            let flexes = matches!(i, 1 | 2 | 4..=9 | 11..=13 | 15..=17);
            *s = if flexes { a.flexion } else { 0.0 } + self.noise.sample(&mut self.rng);
        }
        tap.record(Stage::GloveAngles(k as u8), t, &a.sensors);
        a.read_glove();
        let paired = a.sync.pair(t).ok()?;
        tap.record(Stage::GlovePairing(k as u8), t, &[paired.skew_s]);
        Some(TrackerSample {
            t,
            pose: paired.pose,
            clutch: paired.clutch,
        })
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

    /// The hands' physics with their palms at `palms` (world).
    pub(super) fn physics(&mut self, t: f64, palms: [Isometry3<f64>; 2], tap: &mut impl Tap) {
        for (k, a) in self.arms.iter_mut().enumerate() {
            for _ in 0..self.substeps {
                a.scene.step(&palms[k], &a.torque);
            }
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

    /// What the hands measured.
    pub fn summary(&self) -> HandsSummary {
        HandsSummary {
            hands: [0, 1].map(|k| self.arms[k].control.model().name.clone()),
            sync: [0, 1].map(|k| self.arms[k].sync.counts()),
            rejected_glove: [0, 1].map(|k| self.arms[k].rejected_glove),
            diverged_at_s: self.diverged_at,
        }
    }
}
