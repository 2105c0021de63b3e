//! The arm-hand scenario file (`assets/scenarios/arm-hand.toml`): every key checked, unknown
//! keys refused by name.

use anyhow::{Context, Result, bail};
use gauntlet_hands::{GloveToHand, HandModel, JointMap, Preshapes};
use gauntlet_physics::{DrawerSpec, ObjectSpec, Shape};
use serde::Deserialize;

use crate::config::{Loop, check_loop, non_negative, positive, within};

/// The embedded arm-hand scenario.
pub const ARM_HAND_SCENARIO: &str = include_str!("../../../../assets/scenarios/arm-hand.toml");
/// The embedded tower (seed 001 Sec. V-B) on the same station.
pub const ARM_HAND_TOWER_SCENARIO: &str =
    include_str!("../../../../assets/scenarios/arm-hand-tower.toml");
/// The embedded drawer and ball (seed 001 Sec. V-A) on the same station.
pub const ARM_HAND_DRAWER_SCENARIO: &str =
    include_str!("../../../../assets/scenarios/arm-hand-drawer.toml");

/// The embedded small precise grasp (seed 001 Fig. 10 (1)) on the same station.
pub const ARM_HAND_PINCH_SCENARIO: &str =
    include_str!("../../../../assets/scenarios/arm-hand-pinch.toml");
/// The embedded sphere precise grasp (seed 001 Fig. 10 (3)) on the same station.
pub const ARM_HAND_SPHERE_SCENARIO: &str =
    include_str!("../../../../assets/scenarios/arm-hand-sphere.toml");

/// The arm-hand scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmHandScenario {
    /// Scenario name.
    pub name: String,
    /// Simulation seed.
    pub seed: u64,
    /// Simulated-time limit, s.
    pub time_limit_s: f64,
    /// Control loop.
    #[serde(rename = "loop")]
    pub control: Loop,
    /// The arm.
    pub arm: ArmSettings,
    /// The SpaceMouse.
    pub spacemouse: SpaceMouseSettings,
    /// The glove.
    pub glove: GloveSettings,
    /// The hand.
    pub hand: HandSettings,
    /// The object and the place mark.
    pub task: TaskSettings,
    /// The simulated operator.
    pub operator: OperatorSettings,
}

/// `[arm]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmSettings {
    /// Base position in the world, m.
    pub base: [f64; 3],
    /// Where the start pose's IK begins, deg.
    pub ik_start_deg: [f64; 6],
    /// Teleoperation joint speed limit, deg/s.
    pub speed_deg_s: f64,
    /// Acceleration limits, deg/s².
    pub acceleration_limit_deg_s2: [f64; 6],
    /// Workspace box of the palm, lower corner, m.
    pub workspace_min: [f64; 3],
    /// Upper corner, m.
    pub workspace_max: [f64; 3],
    /// Link–table clearance, m.
    pub collision_margin_m: f64,
}

/// `[spacemouse]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceMouseSettings {
    /// Readings per second.
    pub rate_hz: f64,
    /// Dead band, fraction of full scale.
    pub dead_band: f64,
    /// TCP speed at full deflection, m/s.
    pub translation_m_s: f64,
    /// TCP turn rate at full deflection, rad/s.
    pub rotation_rad_s: f64,
    /// Only the dominant axis moves.
    pub dominant_axis: bool,
    /// Butterworth order on the TCP target.
    pub filter_order: usize,
    /// Its cut-off, Hz.
    pub cutoff_hz: f64,
}

/// `[glove]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GloveSettings {
    /// Readings per second.
    pub rate_hz: f64,
    /// Noise of a calibrated joint angle, deg.
    pub noise_deg: f64,
}

/// `[hand]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandSettings {
    /// A shipped hand model.
    pub model: String,
    /// A shipped joint-space map for it.
    pub mapping: String,
    /// The selected preshape.
    pub preshape: String,
    /// How the glove drives the hand under full teleoperation.
    #[serde(default)]
    pub teleoperation: Teleoperation,
    /// The fingertip mapping's human hand.
    #[serde(default)]
    pub fingertip: FingertipSettings,
}

/// `hand.teleoperation`: seed 001's two glove → hand mappings.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Teleoperation {
    /// `hand.mapping`'s table, glove joint to robot joint (for power grasps).
    #[default]
    Joint,
    /// The table read onto a human hand model, whose fingertips the robot's reach by
    /// per-finger IK (for precision grasps).
    Fingertip,
}

/// `[hand.fingertip]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingertipSettings {
    /// A shipped hand whose kinematics, scaled, are the operator's hand.
    pub human: String,
    /// Its scale to the operator's hand.
    pub scale: f64,
    /// Low-pass corner on the robot's degrees of freedom, Hz.
    pub cutoff_hz: f64,
}

impl Default for FingertipSettings {
    fn default() -> Self {
        Self {
            human: "human".into(),
            scale: 1.0,
            cutoff_hz: 10.0,
        }
    }
}

/// `[task.object]` (the physics' object spec, every key checked).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSettings {
    /// Name.
    pub name: String,
    /// `ball`, `cuboid`, `cylinder` or `prism`.
    pub shape: String,
    /// Ball or cylinder radius, m.
    pub radius: Option<f64>,
    /// Cylinder half height, m.
    pub half_height: Option<f64>,
    /// Cuboid half extents, m.
    pub half_extents: Option<[f64; 3]>,
    /// Prism triangle side, m.
    pub side: Option<f64>,
    /// Prism half length, m.
    pub half_length: Option<f64>,
    /// Mass, kg.
    pub mass: f64,
    /// Where it rests on the table, m.
    pub at: [f64; 2],
    /// Coulomb friction.
    pub friction: f64,
    /// Angular damping standing in for rolling resistance (a ball's), 1/s (0: none).
    #[serde(default)]
    pub rolling_damping: f64,
}

impl ObjectSettings {
    /// The physics' object.
    pub fn spec(&self) -> Result<ObjectSpec> {
        let need = |v: Option<f64>, key: &str| {
            let v =
                v.with_context(|| format!("`task.object.{key}` is needed for a {}", self.shape))?;
            positive(&format!("task.object.{key}"), v)?;
            Ok::<f64, anyhow::Error>(v)
        };
        let shape = match self.shape.as_str() {
            "ball" => Shape::Ball {
                radius: need(self.radius, "radius")?,
            },
            "cylinder" => Shape::Cylinder {
                radius: need(self.radius, "radius")?,
                half_height: need(self.half_height, "half_height")?,
            },
            "cuboid" => {
                let h = self
                    .half_extents
                    .context("`task.object.half_extents` is needed for a cuboid")?;
                for (i, v) in h.iter().enumerate() {
                    positive(&format!("task.object.half_extents[{i}]"), *v)?;
                }
                Shape::Cuboid { half_extents: h }
            }
            "prism" => Shape::Prism {
                side: need(self.side, "side")?,
                half_length: need(self.half_length, "half_length")?,
            },
            other => {
                bail!("`task.object.shape` = {other:?}: expected ball, cuboid, cylinder or prism")
            }
        };
        positive("task.object.mass", self.mass)?;
        non_negative("task.object.friction", self.friction)?;
        non_negative("task.object.rolling_damping", self.rolling_damping)?;
        Ok(ObjectSpec {
            name: self.name.clone(),
            shape,
            mass: self.mass,
            at: self.at,
            base_z: 0.0,
            friction: self.friction,
            fixed: false,
            rolling_damping: self.rolling_damping,
        })
    }
}

/// `task.kind`: which of seed 001's experiments the operator does.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TaskKind {
    /// Pick the object up and place it on the mark.
    #[default]
    PickPlace,
    /// Seed 001 Sec. V-B: `blocks` copies of the object in a row, stacked one by one on the
    /// mark.
    Tower,
    /// Seed 001 Sec. V-A: draw the drawer by its handle, put the object (a ball) in it, close
    /// it.
    Drawer,
}

impl TaskKind {
    /// The name the file gives it.
    pub fn name(self) -> &'static str {
        match self {
            TaskKind::PickPlace => "pick-place",
            TaskKind::Tower => "tower",
            TaskKind::Drawer => "drawer",
        }
    }
}

/// `task.grasp_from`: which way the palm meets the object (seed 001's Fig. 10 grasps differ).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GraspFrom {
    /// From the side: the grasp side faces +x, the flexion axes vertical, the palm comes along
    /// +x (power grasps: the can, the bottle, the blocks, the handle, the ball).
    #[default]
    Side,
    /// From above, the fingers pointing down, the palm tilted until the preshape's first two
    /// closing fingertips are level (`gauntlet_physics::pinch_from_above`): the palm comes down
    /// (seed 001's small precise grasp of a bar between thumb and index).
    Above,
    /// From above, the palm facing down and the fingers pointing along +x
    /// (`gauntlet_physics::from_above`): the palm comes down (seed 001's sphere precise grasp of
    /// a ball in four fingertips).
    PalmDown,
}

/// Most blocks a tower takes.
pub const MAX_BLOCKS: usize = 12;

/// `[task]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaskSettings {
    /// Which experiment.
    #[serde(default)]
    pub kind: TaskKind,
    /// The object (a tower's first block).
    pub object: ObjectSettings,
    /// A tower's blocks (`kind = "tower"` only).
    pub blocks: Option<usize>,
    /// From one block to the next on the table, m (`kind = "tower"` only).
    pub block_spacing_m: Option<[f64; 2]>,
    /// Where it should end, m (x, y on the table; a pick-place or a tower).
    pub place_at: Option<[f64; 2]>,
    /// The drawer (`kind = "drawer"` only).
    pub drawer: Option<DrawerSpec>,
    /// How far the operator draws it, m (`kind = "drawer"` only).
    pub draw_m: Option<f64>,
    /// Where the object goes in the drawn tray, from its inside's centre (x, y), m
    /// (`kind = "drawer"` only).
    pub place_in_tray_m: Option<[f64; 2]>,
    /// Height of a fixed stand the object rests on at the start, m (0: on the table).
    #[serde(default)]
    pub stand_m: f64,
    /// Which way the palm meets the object.
    #[serde(default)]
    pub grasp_from: GraspFrom,
    /// Height of the grasp centre, m.
    pub grasp_height_m: f64,
    /// Approach distance (along +x from the side, down from above), m.
    pub approach_m: f64,
    /// How far short of the grasp pose the operator stops the palm, m.
    pub standoff_m: f64,
    /// How much deeper in the hand than the preshape's grasp centre the object sits, m.
    pub depth_m: f64,
    /// Carrying height above the grasp, m.
    pub lift_m: f64,
    /// Start height above the approach, m.
    pub start_above_m: f64,
    /// Success radius around the mark, m.
    pub place_tolerance_m: f64,
    /// How long the object is held still aloft after the carry, first under the autonomous
    /// grasp, then under full teleoperation, s (0: no holds; the autonomous grasp keeps it until
    /// the operator lets go).
    pub hold_s: f64,
}

impl TaskSettings {
    /// The objects on the table: the object, or a tower's blocks (the first where the object
    /// is, each next one `block_spacing_m` further on).
    pub fn objects(&self) -> Result<Vec<ObjectSpec>> {
        let mut first = self.object.spec()?;
        non_negative("task.stand_m", self.stand_m)?;
        first.base_z = self.stand_m;
        let kind = self.kind.name();
        let only = |key: &str, given: bool, for_kind: &str| {
            if given && kind != for_kind {
                bail!("`task.{key}` is for `task.kind = \"{for_kind}\"` (this task is a {kind})");
            }
            Ok(())
        };
        only("blocks", self.blocks.is_some(), "tower")?;
        only("block_spacing_m", self.block_spacing_m.is_some(), "tower")?;
        only("drawer", self.drawer.is_some(), "drawer")?;
        only("draw_m", self.draw_m.is_some(), "drawer")?;
        only("place_in_tray_m", self.place_in_tray_m.is_some(), "drawer")?;
        only(
            "grasp_from = \"above\"",
            self.grasp_from == GraspFrom::Above,
            "pick-place",
        )?;
        only(
            "grasp_from = \"palm-down\"",
            self.grasp_from == GraspFrom::PalmDown,
            "pick-place",
        )?;
        if self.place_at.is_some() == (self.kind == TaskKind::Drawer) {
            bail!(match self.kind {
                TaskKind::Drawer => {
                    "`task.place_at` is not for a drawer (the object goes in the tray: `task.place_in_tray_m`)"
                }
                _ => "`task.place_at` is needed: where the object should end",
            });
        }
        match self.kind {
            TaskKind::PickPlace => Ok(vec![first]),
            TaskKind::Drawer => {
                let d = self
                    .drawer
                    .as_ref()
                    .context("`[task.drawer]` is needed for a drawer")?;
                d.check().context("`[task.drawer]`")?;
                let draw = self
                    .draw_m
                    .context("`task.draw_m` is needed for a drawer")?;
                positive("task.draw_m", draw)?;
                within(
                    "task.draw_m",
                    draw,
                    (0.0, d.travel_m),
                    "m (`drawer.travel_m`)",
                )?;
                let [px, py] = self
                    .place_in_tray_m
                    .context("`task.place_in_tray_m` is needed for a drawer")?;
                let r = first.shape.footprint_radius();
                let [ix, iy] = d.inner_half_m;
                if !(px.abs() + r <= ix && py.abs() + r <= iy) {
                    bail!(
                        "`task.place_in_tray_m` = [{px}, {py}]: the object ({:.0} mm across) would not fit inside the tray there",
                        2e3 * r
                    );
                }
                Ok(vec![first])
            }
            TaskKind::Tower => {
                let n = self.blocks.context("`task.blocks` is needed for a tower")?;
                if !(1..=MAX_BLOCKS).contains(&n) {
                    bail!("`task.blocks` = {n}: a tower takes 1 to {MAX_BLOCKS} blocks");
                }
                if first.shape.stack_height().is_none() {
                    bail!(
                        "`task.object.shape` = {:?}: a tower stacks cylinders or cuboids",
                        self.object.shape
                    );
                }
                let [dx, dy] = self
                    .block_spacing_m
                    .context("`task.block_spacing_m` is needed for a tower")?;
                let gap = (dx * dx + dy * dy).sqrt();
                if !(gap.is_finite() && gap > 2.0 * first.shape.footprint_radius()) {
                    bail!(
                        "`task.block_spacing_m` = [{dx}, {dy}]: the blocks would touch ({:.0} mm apart, {:.0} mm wide)",
                        gap * 1e3,
                        2e3 * first.shape.footprint_radius()
                    );
                }
                Ok((0..n)
                    .map(|k| {
                        let mut b = first.clone();
                        b.name = format!("{} {}", first.name, k + 1);
                        b.at = [first.at[0] + k as f64 * dx, first.at[1] + k as f64 * dy];
                        b
                    })
                    .collect())
            }
        }
    }
}

/// `[operator]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OperatorSettings {
    /// Steering gain, 1/s.
    pub gain_per_s: f64,
    /// Arrival tolerance, m.
    pub tolerance_m: f64,
    /// Pause after a button or an arrival, s.
    pub pause_s: f64,
    /// How much further than the robot hand's posture the operator closes the glove to hold
    /// under full teleoperation, deg.
    pub squeeze_deg: f64,
    /// Time given to the autonomous grasp, s.
    pub grasp_wait_s: f64,
}

/// What the file names, loaded: the hand, its map and preshapes.
pub struct HandParts {
    /// The hand.
    pub model: HandModel,
    /// Full teleoperation's mapping.
    pub map: GloveToHand,
    /// Its preshapes.
    pub preshapes: Preshapes,
}

impl ArmHandScenario {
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
        let a = &self.arm;
        positive("arm.speed_deg_s", a.speed_deg_s)?;
        for (j, v) in a.acceleration_limit_deg_s2.iter().enumerate() {
            positive(&format!("arm.acceleration_limit_deg_s2[{j}]"), *v)?;
        }
        for i in 0..3 {
            if !(a.workspace_min[i] < a.workspace_max[i]) {
                bail!("`arm.workspace_min[{i}]` must be below `arm.workspace_max[{i}]`");
            }
        }
        non_negative("arm.collision_margin_m", a.collision_margin_m)?;
        let m = &self.spacemouse;
        positive("spacemouse.rate_hz", m.rate_hz)?;
        within("spacemouse.dead_band", m.dead_band, (0.0, 0.5), "")?;
        positive("spacemouse.translation_m_s", m.translation_m_s)?;
        positive("spacemouse.rotation_rad_s", m.rotation_rad_s)?;
        positive("spacemouse.cutoff_hz", m.cutoff_hz)?;
        positive("glove.rate_hz", self.glove.rate_hz)?;
        non_negative("glove.noise_deg", self.glove.noise_deg)?;
        let t = &self.task;
        positive("task.grasp_height_m", t.grasp_height_m)?;
        positive("task.approach_m", t.approach_m)?;
        non_negative("task.standoff_m", t.standoff_m)?;
        non_negative("task.depth_m", t.depth_m)?;
        positive("task.lift_m", t.lift_m)?;
        positive("task.start_above_m", t.start_above_m)?;
        positive("task.place_tolerance_m", t.place_tolerance_m)?;
        non_negative("task.hold_s", t.hold_s)?;
        t.objects()?;
        let o = &self.operator;
        positive("operator.gain_per_s", o.gain_per_s)?;
        positive("operator.tolerance_m", o.tolerance_m)?;
        non_negative("operator.pause_s", o.pause_s)?;
        non_negative("operator.squeeze_deg", o.squeeze_deg)?;
        positive("operator.grasp_wait_s", o.grasp_wait_s)?;
        self.hand_parts()?;
        Ok(())
    }

    /// The hand, its map and preshapes the file names, checked against each other.
    pub fn hand_parts(&self) -> Result<HandParts> {
        let h = &self.hand;
        let model = HandModel::embedded(&h.model).context("`hand.model`")?;
        let (map, for_hand) = JointMap::embedded(&h.mapping).context("`hand.mapping`")?;
        if for_hand.name != model.name {
            bail!(
                "`hand.mapping` = {:?} drives the {}, not the {}",
                h.mapping,
                for_hand.name,
                model.name
            );
        }
        let map = match h.teleoperation {
            Teleoperation::Joint => GloveToHand::Joint(map),
            Teleoperation::Fingertip => {
                let f = &h.fingertip;
                positive("hand.fingertip.scale", f.scale)?;
                positive("hand.fingertip.cutoff_hz", f.cutoff_hz)?;
                let human = HandModel::embedded(&f.human)
                    .context("`hand.fingertip.human`")?
                    .scaled(f.scale);
                let table = JointMap::embedded_onto(&h.mapping, &human)
                    .context("`hand.mapping` read onto `hand.fingertip.human`")?;
                GloveToHand::fingertip(table, &human, &model, f.cutoff_hz, 1.0 / self.glove.rate_hz)
                    .context("`[hand.fingertip]`")?
            }
        };
        let preshapes =
            Preshapes::embedded(&model, &h.model).context("`hand.model`'s preshapes")?;
        if preshapes.get(&h.preshape).is_none() {
            let names: Vec<&str> = preshapes.shapes.iter().map(|p| p.name.as_str()).collect();
            bail!(
                "`hand.preshape` = {:?}: the {} has {}",
                h.preshape,
                model.name,
                names.join(", ")
            );
        }
        Ok(HandParts {
            model,
            map,
            preshapes,
        })
    }
}
