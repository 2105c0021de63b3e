//! The dual-arm scenario file (`assets/scenarios/dual-arm.toml`): every key checked, unknown
//! keys refused by name.

use anyhow::{Context, Result, bail};
use gauntlet_sim::{FASTRAK, FLOCK_OF_BIRDS, TrackerModel};
use serde::Deserialize;

use crate::config::{Loop, check_loop, non_negative, positive};

/// The embedded dual-arm scenario.
pub const DUAL_SCENARIO: &str = include_str!("../../../../assets/scenarios/dual-arm.toml");
/// The embedded dual-hand scenario: the dual-arm one with seed 002's hands.
pub const DUAL_HAND_SCENARIO: &str = include_str!("../../../../assets/scenarios/dual-hand.toml");

/// Arm A's description in `dual-hand`: the TX90 carrying the SAH, its `tcp` the hand's grasp
/// point.
pub const TX90_SAH_URDF: &str = include_str!("../../../../assets/robots/staubli_tx90_sah.urdf");
/// Arm B's description in `dual-hand`: the TX90 carrying the SDH, its `tcp` the hand's grasp
/// point.
pub const TX90_SDH_URDF: &str = include_str!("../../../../assets/robots/staubli_tx90_sdh.urdf");

/// The dual-arm scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DualScenario {
    /// Scenario name.
    pub name: String,
    /// Simulation seed.
    pub seed: u64,
    /// Simulated-time limit, s.
    pub time_limit_s: f64,
    /// The arms, both alike: `staubli-tx90` (seed 002's) or `ur3e` (absent: `ur3e`, what
    /// recordings made before the key existed ran).
    #[serde(default)]
    pub robot: DualRobot,
    /// Control loop.
    #[serde(rename = "loop")]
    pub control: Loop,
    /// Tracker filtering.
    pub tracker: TrackerFilterConfig,
    /// Eqs. 1–2.
    pub coupling: CouplingConfig,
    /// The configuration guard.
    pub guard: GuardSettings,
    /// The first arm (it does the pick-and-place).
    pub arm_a: ArmConfig,
    /// The second arm.
    pub arm_b: ArmConfig,
    /// Table, prism and box.
    pub scene: SceneConfig,
    /// The simulated operator.
    pub operator: DualOperatorConfig,
    /// Seed 002's hands (`dual-hand`): absent, the arms carry grippers only (`dual-arm`).
    #[serde(default)]
    pub hands: Option<super::hands_config::HandsConfig>,
}

/// The arms `dual-arm` can drive, each with a parallel gripper: seed 002's Stäubli TX90, and
/// the UR3e of seed 000.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
pub enum DualRobot {
    /// `staubli-tx90` (`assets/robots/staubli_tx90_gripper.urdf`).
    #[serde(rename = "staubli-tx90")]
    Tx90,
    /// `ur3e` (`assets/robots/ur3e_gripper.urdf`).
    #[default]
    #[serde(rename = "ur3e")]
    Ur3e,
}

impl DualRobot {
    /// The arm's description, base_link → tcp (the gripper's grasp point).
    pub fn urdf(self) -> &'static str {
        match self {
            Self::Tx90 => include_str!("../../../../assets/robots/staubli_tx90_gripper.urdf"),
            Self::Ur3e => crate::config::DEFAULT_URDF,
        }
    }
}

/// `[tracker]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackerFilterConfig {
    /// Butterworth order of the low-pass on the tracker's position and orientation.
    pub filter_order: usize,
    /// Its cut-off, Hz.
    pub cutoff_hz: f64,
}

/// `[coupling]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CouplingConfig {
    /// Displacement scale.
    pub scale: f64,
    /// Camera yaw, deg.
    pub camera_yaw_deg: f64,
}

/// `[guard]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardSettings {
    /// Slow-down condition number.
    pub slow_condition: f64,
    /// Stop condition number.
    pub stop_condition: f64,
    /// Length dividing the Jacobian's linear rows, m.
    pub characteristic_length_m: f64,
    /// Joint limit margin, deg.
    pub joint_margin_deg: f64,
    /// Largest pose error before holding, m.
    pub max_pose_error_m: f64,
    /// Collision clearance, m.
    pub collision_margin_m: f64,
}

/// `[arm_a]`, `[arm_b]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmConfig {
    /// Base position in the world, m.
    pub base: [f64; 3],
    /// Start configuration, deg.
    pub home_deg: [f64; 6],
    /// Teleoperation joint speed limit, deg/s.
    pub speed_deg_s: f64,
    /// Acceleration limits, deg/s².
    pub acceleration_limit_deg_s2: [f64; 6],
    /// Workspace box, lower corner, m.
    pub workspace_min: [f64; 3],
    /// Workspace box, upper corner, m.
    pub workspace_max: [f64; 3],
    /// `fastrak` or `flock-of-birds`.
    pub tracker: String,
}

/// `[scene]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneConfig {
    /// Table centre, m.
    pub table_center: [f64; 3],
    /// Table size, m.
    pub table_size: [f64; 3],
    /// The prism's grasp point, m.
    pub prism: [f64; 3],
    /// The box's floor centre, m.
    pub box_center: [f64; 3],
    /// Inner size of the box, m.
    pub box_inner: [f64; 2],
    /// Wall height, m.
    pub box_wall_height: f64,
    /// Wall thickness, m.
    pub box_wall_thickness: f64,
    /// Gripper capture radius, m.
    pub capture_radius_m: f64,
}

/// `[operator]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DualOperatorConfig {
    /// Hand speed, m/s.
    pub speed_m_s: f64,
    /// Pauses, s.
    pub pause_s: f64,
    /// How far below the table top the operator pushes, m.
    pub overshoot_m: f64,
    /// How far past the workspace edge the operator reaches, m.
    pub reach_past_edge_m: f64,
}

impl DualScenario {
    /// Arm `k`'s description, `base_link` → `tcp`: in `dual-hand` arm A carries the SAH and
    /// arm B the SDH, else each arm its gripper.
    pub fn urdf(&self, k: usize) -> &'static str {
        match (&self.hands, k) {
            (Some(_), 0) => TX90_SAH_URDF,
            (Some(_), _) => TX90_SDH_URDF,
            (None, _) => self.robot.urdf(),
        }
    }

    /// Parse and range-check; `origin` names the text in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        crate::config::parse_checked(text, origin, Self::check)
    }

    fn check(&self) -> Result<()> {
        check_loop(
            &self.name,
            self.time_limit_s,
            self.control.rate_hz,
            self.control.watchdog_s,
        )?;
        positive("coupling.scale", self.coupling.scale)?;
        positive("tracker.cutoff_hz", self.tracker.cutoff_hz)?;
        let g = &self.guard;
        positive("guard.slow_condition", g.slow_condition)?;
        positive("guard.stop_condition", g.stop_condition)?;
        if g.stop_condition <= g.slow_condition {
            bail!(
                "`guard.stop_condition` = {} must be above `guard.slow_condition` = {}",
                g.stop_condition,
                g.slow_condition
            );
        }
        positive("guard.characteristic_length_m", g.characteristic_length_m)?;
        non_negative("guard.joint_margin_deg", g.joint_margin_deg)?;
        positive("guard.max_pose_error_m", g.max_pose_error_m)?;
        non_negative("guard.collision_margin_m", g.collision_margin_m)?;
        for (name, a) in [("arm_a", &self.arm_a), ("arm_b", &self.arm_b)] {
            positive(&format!("{name}.speed_deg_s"), a.speed_deg_s)?;
            for (j, v) in a.acceleration_limit_deg_s2.iter().enumerate() {
                positive(&format!("{name}.acceleration_limit_deg_s2[{j}]"), *v)?;
            }
            for i in 0..3 {
                if !(a.workspace_min[i] < a.workspace_max[i]) {
                    bail!("`{name}.workspace_min[{i}]` must be below `{name}.workspace_max[{i}]`");
                }
            }
            tracker_model(&a.tracker).with_context(|| format!("`{name}.tracker`"))?;
        }
        let sc = &self.scene;
        positive("scene.box_wall_height", sc.box_wall_height)?;
        positive("scene.box_wall_thickness", sc.box_wall_thickness)?;
        positive("scene.capture_radius_m", sc.capture_radius_m)?;
        positive("operator.speed_m_s", self.operator.speed_m_s)?;
        non_negative("operator.pause_s", self.operator.pause_s)?;
        non_negative("operator.overshoot_m", self.operator.overshoot_m)?;
        non_negative(
            "operator.reach_past_edge_m",
            self.operator.reach_past_edge_m,
        )?;
        if let Some(h) = &self.hands {
            if self.robot != DualRobot::Tx90 {
                bail!(
                    "`[hands]` needs `robot = \"staubli-tx90\"`: the hands' mounts are described for the TX90 only (assets/robots/staubli_tx90_sah.urdf, staubli_tx90_sdh.urdf)"
                );
            }
            h.check()?;
        }
        Ok(())
    }
}

pub(super) fn tracker_model(name: &str) -> Result<TrackerModel> {
    match name {
        "fastrak" => Ok(FASTRAK),
        "flock-of-birds" => Ok(FLOCK_OF_BIRDS),
        other => bail!("`{other}`: expected `fastrak` or `flock-of-birds`"),
    }
}
