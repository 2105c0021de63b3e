//! The `dual-arm` scenario (seed 002): two arms on one table teleoperated from two magnetic
//! wrist trackers through the virtual coupling of Eqs. 1–2, each through the pose servo of
//! `gauntlet-servo` (configuration guard, joint limiter, watchdog; holds, automatic and manual
//! re-synchronisation). This file assembles it, lists its streams and summarises it; the loop
//! is the runtime's.

mod config;
mod figures;
mod hands;
mod hands_config;
mod kind;
mod operator;
mod replay;
mod streams;
mod text;

use anyhow::{Context, Result, bail};
use gauntlet_core::{ArmDriver, Stage, Tap, TrackerSample};
use gauntlet_kinematics::Chain;
use gauntlet_runtime::{
    FaultPlan, Faults, FaultyArm, Percentiles, Progress, RecordingSummary, RunStats,
};
use gauntlet_safety::collision::{CollisionChecker, SceneBox};
use gauntlet_safety::guard::{ConfigurationGuard, GuardConfig, Workspace};
use gauntlet_safety::{ArmLimits, Supervisor};
use gauntlet_servo::{PoseServo, PoseServoConfig, ServoCounts};
use gauntlet_signal::Butterworth;
use gauntlet_sim::{SimArm, SimTracker, Workcell};
use nalgebra::{Isometry3, Point3, SVector};
use serde::Serialize;

pub use config::{DUAL_HAND_SCENARIO, DUAL_SCENARIO, DualRobot, DualScenario};
pub use hands::{HandsConfig, HandsSummary};
pub use kind::Kind;
pub use replay::replay;
pub use streams::{live_scene, recording_info, streams};
pub use text::summary_text;

/// Name of seed 002's scenario.
pub const DUAL_ARM: &str = "dual-arm";
/// Name of seed 002's scenario with its hands.
pub const DUAL_HAND: &str = "dual-hand";

use super::arm::{Arm, ArmDrivers, ArmSlot};
use super::{RunOptions, run_on_runtime};
use config::{ArmConfig, SceneConfig, tracker_model};
use operator::HandOperator;

/// The arms' names: the prefix of their topics and frames.
pub const ARMS: [&str; 2] = ["a", "b"];

/// The arm of a topic of this scenario and the rest of its name: `/b/tracker/raw` → (1,
/// `tracker/raw`).
pub fn arm_topic(topic: &str) -> Option<(usize, &str)> {
    ARMS.iter().enumerate().find_map(|(k, p)| {
        topic
            .strip_prefix('/')
            .and_then(|t| t.strip_prefix(p))
            .and_then(|t| t.strip_prefix('/'))
            .map(|w| (k, w))
    })
}

fn deg6(v: [f64; 6]) -> SVector<f64, 6> {
    SVector::from(v.map(f64::to_radians))
}

/// The two arms, their guard, trackers, operators and the workcell, assembled and validated.
pub struct DualArm {
    /// The guard over both arms, the table and the box.
    pub guard: ConfigurationGuard<6>,
    /// The arms' servos, A then B.
    pub servos: Vec<Servo>,
    trackers: Vec<SimTracker>,
    /// Each tracker's fault plan (none unless `--fault` names it).
    tracker_faults: Vec<FaultPlan<TrackerSample>>,
    operators: [HandOperator; 2],
    workcell: Workcell,
    scene: SceneConfig,
    dt: f64,
    time_limit_s: f64,
    pairs: usize,
    /// Seed 002's hands, in `dual-hand`.
    hands: Option<hands::Hands>,
    /// Each arm's description (in `dual-hand` arm A carries the SAH).
    urdfs: [&'static str; 2],
}

/// The configuration guard over both arms (at home), the table and the box.
pub fn guard(s: &DualScenario) -> Result<ConfigurationGuard<6>> {
    let g = &s.guard;
    let mut checker = CollisionChecker::new(g.collision_margin_m);
    let arms_cfg = [&s.arm_a, &s.arm_b];
    for (k, a) in arms_cfg.iter().enumerate() {
        checker
            .add_robot(ARMS[k], s.urdf(k), "base_link", "tcp", base_in_world(a))
            .context("robot model")?;
    }
    for b in scene_boxes(&s.scene) {
        checker.add_box(b)?;
    }
    let start: Vec<SVector<f64, 6>> = arms_cfg.iter().map(|a| deg6(a.home_deg)).collect();
    {
        let qs: Vec<&[f64]> = start.iter().map(|q| q.as_slice()).collect();
        if let Some(c) = checker.check(&qs) {
            bail!("the home configurations collide: {}", checker.describe(&c));
        }
    }
    let workspaces: Vec<Workspace> = arms_cfg
        .iter()
        .map(|a| Workspace {
            min: a.workspace_min,
            max: a.workspace_max,
        })
        .collect();
    Ok(ConfigurationGuard::new(
        checker,
        workspaces,
        start,
        GuardConfig {
            slow_condition: g.slow_condition,
            stop_condition: g.stop_condition,
            joint_margin_rad: g.joint_margin_deg.to_radians(),
            max_pose_error_m: g.max_pose_error_m,
            characteristic_length_m: g.characteristic_length_m,
            ..GuardConfig::default()
        },
    ))
}

/// Where an arm's base stands in the world.
pub fn base_in_world(a: &ArmConfig) -> Isometry3<f64> {
    Isometry3::translation(a.base[0], a.base[1], a.base[2])
}

/// A TX90's joint loops: the published torque limits (the URDF's `effort`s, REFERENCES.md),
/// its joint limits, reflected inertias assumed (heavier than the UR3e's).
fn tx90(q: SVector<f64, 6>, chain: &Chain) -> Result<SimArm> {
    SimArm::from_chain(q, [1.2, 1.2, 0.4, 0.04, 0.04, 0.02], chain)
        .context("the TX90's chain has not six joints")
}

/// One arm's servo: its driver (simulated, or handed in) behind its fault plan.
pub type Servo = PoseServo<FaultyArm<Arm>>;

/// Where an arm's TCP (a hand's palm) is in the world, from its measured joints.
fn tcp_in_world(servo: &Servo) -> Isometry3<f64> {
    servo.base_in_world() * servo.tcp_in_base(&servo.arm().state().position)
}

/// The devices that deliver samples, and the arms, that faults can be injected into
/// (`--fault DEVICE:…`); in `dual-hand` the gloves too (`a-glove`, `b-glove`).
pub const DEVICES: ([&str; 2], [&str; 2]) = (["a-tracker", "b-tracker"], ["a-arm", "b-arm"]);

/// The guard over both arms, the arms' servos at home (their drivers, `arms`' or the
/// simulated ones, failing as `faults` say) and their trackers.
pub fn assemble_arms(
    s: &DualScenario,
    seed: u64,
    faults: &Faults,
    arms: &ArmDrivers,
) -> Result<(ConfigurationGuard<6>, Vec<Servo>, Vec<SimTracker>)> {
    let mut streams = DEVICES.0.to_vec();
    if s.hands.is_some() {
        streams.extend(hands::GLOVES);
    }
    faults
        .check(&streams, &DEVICES.1)
        .map_err(anyhow::Error::msg)?;
    let dt = 1.0 / s.control.rate_hz;
    let arms_cfg = [&s.arm_a, &s.arm_b];
    let guard = guard(s)?;
    let filter = Butterworth::lowpass(
        s.tracker.filter_order,
        s.tracker.cutoff_hz,
        s.control.rate_hz,
    )
    .context("`[tracker]`")?;
    let trace = std::env::var_os("GAUNTLET_TRACE").is_some();
    let mut servos = Vec::new();
    let mut trackers = Vec::new();
    for (k, a) in arms_cfg.iter().enumerate() {
        let chain = Chain::from_urdf(s.urdf(k), "base_link", "tcp")?;
        let lim = chain.limits().to_vec();
        let limits = ArmLimits::new(
            SVector::from_fn(|j, _| lim[j].lower),
            SVector::from_fn(|j, _| lim[j].upper),
            SVector::from_fn(|j, _| lim[j].velocity),
            deg6(a.acceleration_limit_deg_s2),
        )?;
        let home = deg6(a.home_deg);
        let slot = ArmSlot {
            index: k,
            name: ARMS[k],
            home,
            chain: &chain,
        };
        let arm = arms.make(&slot, || match s.robot {
            DualRobot::Ur3e => Ok(SimArm::ur3e(home)),
            DualRobot::Tx90 => tx90(home, &chain),
        })?;
        let driver = FaultyArm::new(arm, faults.plan(&format!("{}-arm", ARMS[k])));
        let arm = Supervisor::new(driver, limits, dt, s.control.watchdog_s)?;
        let config = PoseServoConfig {
            base_in_world: base_in_world(a),
            camera_yaw_deg: s.coupling.camera_yaw_deg,
            scale: s.coupling.scale,
            speed_rad_s: a.speed_deg_s.to_radians(),
            acceleration: deg6(a.acceleration_limit_deg_s2),
            dt,
            filter: filter.clone(),
            // A few iterations per tick from the previous solution.
            ik_iterations: 8,
            trace,
        };
        servos.push(PoseServo::new(k, chain.clone(), arm, &config));
        trackers.push(SimTracker::new(
            tracker_model(&a.tracker)?,
            seed ^ ((k as u64 + 1) * 0x9E37),
        ));
    }
    Ok((guard, servos, trackers))
}

/// Assemble the scenario for `seed`, its devices failing as `faults` say, its arms driven by
/// `arms`' drivers (the simulated ones by default).
pub fn assemble(
    s: &DualScenario,
    seed: u64,
    faults: &Faults,
    arms: &ArmDrivers,
) -> Result<DualArm> {
    let (guard, servos, trackers) = assemble_arms(s, seed, faults, arms)?;
    let tracker_faults = ARMS
        .iter()
        .map(|a| faults.plan(&format!("{a}-tracker")))
        .collect();
    let chain = Chain::from_urdf(s.urdf(0), "base_link", "tcp")?;
    let b = &servos[1];
    let b_home = b.base_in_world() * b.tcp_in_base(b.reference());
    let operators = operator::operators(s, Point3::from(b_home.translation.vector));
    let workcell = Workcell::new(chain, Point3::from(s.scene.prism), s.scene.capture_radius_m);
    let hands = match &s.hands {
        Some(h) => Some(hands::Hands::new(
            s,
            h,
            [0, 1].map(|k| tcp_in_world(&servos[k])),
            seed,
            faults,
        )?),
        None => None,
    };
    Ok(DualArm {
        hands,
        urdfs: [s.urdf(0), s.urdf(1)],
        pairs: guard.checker().pair_count(),
        guard,
        servos,
        trackers,
        tracker_faults,
        operators,
        workcell,
        scene: s.scene.clone(),
        dt: 1.0 / s.control.rate_hz,
        time_limit_s: s.time_limit_s,
    })
}

impl gauntlet_runtime::Scenario for DualArm {
    fn period_s(&self) -> f64 {
        self.dt
    }

    fn time_limit_s(&self) -> f64 {
        self.time_limit_s
    }

    fn plan(&self) -> Vec<&'static str> {
        self.operators[0].plan.iter().map(|p| p.0).collect()
    }

    fn world(&mut self, t: f64, tap: &mut impl Tap) {
        if let Some(h) = &self.hands {
            // Each operator sees where the object sits in the hand while it holds it (and
            // remembers it after: set down, it is no longer held).
            for k in 0..2 {
                if let Some(at) = h.held_at(k) {
                    let tcp = tcp_in_world(&self.servos[k]).translation.vector;
                    self.operators[k].tcp_from_object = Some(tcp - at);
                }
            }
        }
        for (op, servo) in self.operators.iter_mut().zip(self.servos.iter_mut()) {
            op.advance(t, servo);
            if let Some((yaw, scale)) = op.view.take() {
                servo.set_view(t, yaw, scale, tap);
            }
        }
    }

    fn control(&mut self, t: f64, tap: &mut impl Tap) -> Result<(), String> {
        // A glove that is gone ends the run, but only after this tick's commands have all left
        // (the servo fed nothing, the hands holding): a replay sees the tick whole.
        let mut glove_gone = None;
        for (k, servo) in self.servos.iter_mut().enumerate() {
            let op = &self.operators[k];
            let polled = Ok(self.trackers[k].poll(t, &op.hand, op.clutch));
            let mut sample = self.tracker_faults[k]
                .apply(t, polled)
                .map_err(|e| e.to_string())?;
            if let Some(h) = &mut self.hands {
                // Seed 002's synchronisation: the servo is fed the wrist pose at the glove's time.
                if let Some(s) = sample {
                    tap.record(Stage::TrackerReading(k as u8), s.t, &s.pose_values());
                    h.tracker(k, s);
                }
                sample = h.glove(k, t, self.dt, op.grip, tap).unwrap_or_else(|e| {
                    glove_gone.get_or_insert(e);
                    None
                });
            }
            servo
                .step(t, sample, &mut self.guard, tap)
                .map_err(|e| format!("arm {} refused a command: {e}", ARMS[k]))?;
        }
        if let Some(h) = &mut self.hands {
            h.control(t, tap);
        }
        glove_gone.map_or(Ok(()), Err)
    }

    fn halt(&mut self, t: f64, tap: &mut impl Tap) -> Result<bool, String> {
        let mut rest = true;
        for (k, servo) in self.servos.iter_mut().enumerate() {
            rest &= servo
                .brake(t, &mut self.guard, tap)
                .map_err(|e| format!("arm {} refused a command: {e}", ARMS[k]))?;
        }
        // The hands hold their postures.
        if let Some(h) = &mut self.hands {
            h.control(t, tap);
        }
        Ok(rest)
    }

    fn physics(&mut self, t: f64, tap: &mut impl Tap) {
        for (k, servo) in self.servos.iter_mut().enumerate() {
            servo.arm_mut().inner_mut().inner_mut().advance(self.dt);
            let after = servo.arm().state();
            tap.record(Stage::JointStates(k as u8), t, after.values(&mut [0.0; 12]));
        }
        if let Some(h) = &mut self.hands {
            // The prism is arm A's hand's to take: no gripper model.
            let tcps = [0, 1].map(|k| tcp_in_world(&self.servos[k]));
            h.physics(t, tcps, tap);
            h.record_objects(t, tap);
        } else {
            let qa = self.servos[0].arm().state().position;
            self.workcell
                .advance(self.dt, qa.as_slice(), self.operators[0].grip);
            self.workcell.record(t, tap);
        }
    }

    fn input_age(&self, t: f64) -> Option<f64> {
        let oldest = self
            .servos
            .iter()
            .map(|s| s.input_t())
            .fold(f64::INFINITY, f64::min);
        oldest.is_finite().then_some(t - oldest)
    }

    fn plan_step(&self) -> usize {
        self.operators[0].at
    }

    fn finished(&self) -> bool {
        self.operators.iter().all(|o| o.finished_at.is_some())
    }
}

/// What a dual-arm run measured.
#[derive(Debug, Clone, Serialize)]
pub struct DualSummary {
    /// Scenario name.
    pub scenario: String,
    /// Simulation seed.
    pub seed: u64,
    /// The prism ended inside the box, both operators finished, nothing invalid was sent.
    pub task_success: bool,
    /// Why not, if not.
    pub failure: Option<String>,
    /// The run was stopped on request (Ctrl-C); the arms were brought to rest first.
    pub interrupted: bool,
    /// A run stopped early: when the arms began to be braked to rest, s (replay brakes there
    /// too).
    pub halt_started_s: Option<f64>,
    /// A run stopped early: how long the arms took to come to rest, s.
    pub halted_in_s: Option<f64>,
    /// Distance from the prism to the box's centre line, mm.
    pub placement_error_mm: f64,
    /// Simulated time until both operators finished, s.
    pub task_time_s: f64,
    /// Arm A's supervision.
    pub arm_a: ServoCounts,
    /// Arm B's supervision.
    pub arm_b: ServoCounts,
    /// Commands sent in collision or outside the workspace, both arms. Must be 0.
    pub invalid_configurations_sent: u64,
    /// Commands the watchdog replaced by a stop because the tracker's input was older than
    /// `loop.watchdog_s`, arm A then arm B.
    pub stale_commands: [u64; 2],
    /// Wall-clock time of one control step for both arms (tracker polling, coupling, IK,
    /// guard with collision checks, limiter, watchdog), µs.
    pub control_step_us: Percentiles,
    /// The same as a histogram, to merge runs (`gauntlet soak`); not in the JSON.
    #[serde(skip)]
    pub control_step_distribution: gauntlet_runtime::Distribution,
    /// Age of the older arm's newest tracker reading when the commands leave, plus the step's
    /// compute time, ms.
    pub sample_to_command_latency_ms: Option<Percentiles>,
    /// Collision pairs checked per configuration.
    pub collision_pairs: usize,
    /// Control steps simulated.
    pub steps: u64,
    /// Wall-clock duration, s.
    pub wall_time_s: f64,
    /// Control steps that ended after the next was due (real-time runs only).
    pub deadline_misses: u64,
    /// Wall-clock time of handing one iteration's records to the recorder thread, µs.
    pub recording_handoff_us: Option<Percentiles>,
    /// The recording, if the run was recorded.
    pub recording: Option<RecordingSummary>,
    /// The recording could not be completed (a full disk): why. What was written before is
    /// readable.
    pub recording_error: Option<String>,
    /// `dual-hand`: the hands, their gloves and the glove–tracker pairing.
    pub hands: Option<HandsSummary>,
}

/// What is wrong with arm B's can at the end, if anything: still held, dropped, off its mark,
/// fallen over.
fn can_failure(h: &hands::Hands) -> Option<String> {
    let c = h.object(1);
    let what = &c.name;
    if c.held {
        Some(format!("the {what} is still in arm b's hand"))
    } else if c.drops > 0 {
        Some(format!(
            "the {what} fell from arm b's hand {} times",
            c.drops
        ))
    } else if c.from_goal_mm > CAN_MARK_MM {
        Some(format!(
            "the {what} rests {:.0} mm from its mark (at most {CAN_MARK_MM:.0})",
            c.from_goal_mm
        ))
    } else if c.tilt_deg > MAX_TILT_DEG {
        Some(format!(
            "the {what} lies {:.0} deg from upright",
            c.tilt_deg
        ))
    } else {
        None
    }
}

/// How far from its mark arm B's can may be set down, mm.
const CAN_MARK_MM: f64 = 20.0;

/// A placed prism standing further from upright than this has fallen over, deg.
const MAX_TILT_DEG: f64 = 10.0;

pub(super) fn scene_boxes(sc: &SceneConfig) -> Vec<SceneBox> {
    let [cx, cy, cz] = sc.box_center;
    let [ix, iy] = sc.box_inner;
    let (h, w) = (sc.box_wall_height, sc.box_wall_thickness);
    let b = |name, center, size| SceneBox { name, center, size };
    vec![
        b("table", sc.table_center, sc.table_size),
        b(
            "box wall -x",
            [cx - ix / 2.0 - w / 2.0, cy, cz + h / 2.0],
            [w, iy + 2.0 * w, h],
        ),
        b(
            "box wall +x",
            [cx + ix / 2.0 + w / 2.0, cy, cz + h / 2.0],
            [w, iy + 2.0 * w, h],
        ),
        b(
            "box wall -y",
            [cx, cy - iy / 2.0 - w / 2.0, cz + h / 2.0],
            [ix, w, h],
        ),
        b(
            "box wall +y",
            [cx, cy + iy / 2.0 + w / 2.0, cz + h / 2.0],
            [ix, w, h],
        ),
    ]
}

/// Run the dual-arm scenario from `text` (named `origin` in errors).
pub fn run(
    text: &str,
    origin: &str,
    opts: RunOptions,
    progress: &mut dyn Progress,
) -> Result<DualSummary> {
    let s = DualScenario::parse(text, origin)?;
    let seed = opts.seed.unwrap_or(s.seed);
    let mut a = assemble(&s, seed, &opts.faults, &opts.arms)?;
    let info = recording_info(&a, text, origin, &s.name, seed);
    let out = run_on_runtime(
        &mut a,
        &opts,
        info,
        || Ok(live_scene(&s)),
        progress,
        |a, run| summarise(&s, a, seed, run),
    )?;
    Ok(DualSummary {
        recording: out.recording,
        recording_error: out.recording_error,
        ..out.summary
    })
}

fn summarise(s: &DualScenario, a: &DualArm, seed: u64, run: &RunStats) -> DualSummary {
    let sc = &a.scene;
    let box_floor = Point3::from(sc.box_center);
    // Where the prism is and whether it is still held: the gripper model's, or in `dual-hand`
    // the physics' of arm A's hand (its centre; drops and tilt counted there).
    let prism = a.hands.as_ref().map(|h| h.object(0));
    let prism = prism.as_ref();
    let (object, holding) = match &prism {
        Some(p) => (Point3::from(p.at), p.held),
        None => {
            let w = a.workcell.state();
            (w.object_in_world, w.holding)
        }
    };
    let top = box_floor.z + sc.box_wall_height;
    let inside = (object.x - box_floor.x).abs() <= sc.box_inner[0] / 2.0
        && (object.y - box_floor.y).abs() <= sc.box_inner[1] / 2.0
        && object.z <= top;
    let placement_error_mm =
        ((object.x - box_floor.x).powi(2) + (object.y - box_floor.y).powi(2)).sqrt() * 1e3;
    let invalid: u64 = a
        .servos
        .iter()
        .map(|s| s.counts().invalid_configurations_sent)
        .sum();
    let ops = &a.operators;
    let finished = ops.iter().all(|o| o.finished_at.is_some());
    let failure = if let Some(f) = &run.failure {
        Some(f.clone())
    } else if run.interrupted {
        Some(format!("stopped on request at t = {:.3} s", run.end_s))
    } else if !finished {
        Some(format!(
            "time limit {} s reached at `{}`",
            s.time_limit_s,
            ops[0].step_name()
        ))
    } else if invalid > 0 {
        Some(format!("{invalid} invalid configurations were sent"))
    } else if let Some((k, at)) = a
        .hands
        .as_ref()
        .and_then(|h| (0..2).find_map(|k| h.diverged_at[k].map(|at| (k, at))))
    {
        Some(format!(
            "the simulation of arm {}'s hand diverged at t = {at:.3} s",
            ARMS[k]
        ))
    } else if holding {
        Some(format!(
            "the prism is still in the {}",
            if prism.is_some() { "hand" } else { "gripper" }
        ))
    } else if !inside {
        Some(format!(
            "the prism rests at ({:.3}, {:.3}, {:.3}), outside the box",
            object.x, object.y, object.z
        ))
    } else if let Some(p) = prism.filter(|p| p.drops > 0) {
        Some(format!(
            "the prism fell from the hand {} time{}",
            p.drops,
            if p.drops == 1 { "" } else { "s" }
        ))
    } else if let Some(p) = prism.filter(|p| p.tilt_deg > MAX_TILT_DEG) {
        Some(format!(
            "the prism lies {:.0} deg from upright in the box",
            p.tilt_deg
        ))
    } else {
        a.hands.as_ref().and_then(can_failure)
    };
    DualSummary {
        scenario: s.name.clone(),
        seed,
        task_success: failure.is_none(),
        failure,
        interrupted: run.interrupted,
        halt_started_s: run.halt_started_s,
        halted_in_s: run.halted_in_s,
        placement_error_mm,
        task_time_s: ops
            .iter()
            .filter_map(|o| o.finished_at)
            .fold(0.0, f64::max)
            .max(if finished { 0.0 } else { run.end_s }),
        arm_a: a.servos[0].counts().clone(),
        arm_b: a.servos[1].counts().clone(),
        invalid_configurations_sent: invalid,
        stale_commands: [0, 1].map(|k| a.servos[k].arm().stale_commands()),
        control_step_us: run.control_step_us,
        control_step_distribution: run.control_step_distribution.clone(),
        sample_to_command_latency_ms: run.sample_to_command_latency_ms,
        collision_pairs: a.pairs,
        steps: run.steps,
        wall_time_s: run.wall_time_s,
        deadline_misses: run.deadline_misses,
        recording_handoff_us: run.recording_handoff_us,
        recording: None,
        recording_error: None,
        hands: a.hands.as_ref().map(hands::Hands::summary),
    }
}

#[cfg(test)]
mod tests;
