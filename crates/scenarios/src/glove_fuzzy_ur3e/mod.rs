//! The `glove-fuzzy-ur3e` scenario (seed 000): its assembly and its part of the loop (the loop
//! itself is the runtime's); `run.rs` has its streams, its run and its summary.

mod figures;
mod kind;
pub mod replay;
mod run;
mod text;

pub use kind::Kind;
pub use run::{GloveSummary, SupervisorCounts, recording_info, run, streams};
pub use text::summary_text;

/// Name of seed 000's scenario.
pub const NAME: &str = "glove-fuzzy-ur3e";

use anyhow::{Context, Result, bail};
use gauntlet_core::{
    ArmDriver, GLOVE_CHANNELS, GloveSource, Hand, JointVelocityCommand, Stage, Tap,
};
use gauntlet_kinematics::Chain;
use gauntlet_mapping::{ARM_JOINTS, Gripper, IntentMapper, JointVelocityController};
use gauntlet_runtime::{Faults, FaultyArm, FaultyGlove};

use super::arm::{Arm, ArmDrivers, ArmSlot};
use gauntlet_safety::collision::{CollisionChecker, SceneBox};
use gauntlet_safety::guard::{ConfigurationGuard, GuardConfig, Workspace};
use gauntlet_safety::{ArmLimits, Supervisor};
use gauntlet_servo::GuardedJoints;
use gauntlet_signal::{Butterworth, Calibration, ChannelRange};
use gauntlet_sim::{Action, OperatorConfig, SimArm, SimGlove, SimOperator, SpeedCurve, Workcell};
use nalgebra::{Point3, SVector};

use crate::config::Loaded;
use crate::pipeline::Pipeline;

pub(crate) fn deg(v: [f64; 6]) -> SVector<f64, 6> {
    SVector::from(v.map(f64::to_radians))
}

/// Everything a run needs, assembled and validated.
pub struct Glove<C> {
    /// Operator-side pipeline.
    pub pipeline: Pipeline<C>,
    /// The simulated arm behind the configuration guard and the supervisor.
    pub joints: GuardedJoints<FaultyArm<Arm>, 6>,
    /// Gloves, left then right (behind their fault plans: none unless `--fault` names them).
    pub gloves: [FaultyGlove<SimGlove>; 2],
    /// Gripper, object, table.
    pub workcell: Workcell,
    /// The simulated person.
    pub operator: SimOperator,
    /// Where the object should end, m.
    pub target: Point3<f64>,
    /// Plan step names.
    pub plan_names: Vec<&'static str>,
    /// Control period, s.
    pub dt: f64,
    /// Filter design.
    pub filter: Butterworth,
    /// The configuration guard: the arm against itself and the table, every command.
    pub guard: ConfigurationGuard<6>,
    /// Glove samples refused so far.
    pub rejected: u64,
    time_limit_s: f64,
    pub(crate) metrics: Metrics,
}

/// The devices that deliver samples, and the arm, that faults can be injected into
/// (`--fault DEVICE:…`).
pub const DEVICES: ([&str; 2], [&str; 1]) = (["left-glove", "right-glove"], ["arm"]);

/// The robot's half of the scenario: the arm (simulated, or a UR over RTDE) behind the
/// supervisor and the configuration guard, the chain, and the task's points. It is all a robot
/// needs without its operator: `gauntlet robot` builds only this.
pub struct RobotSide {
    /// The arm behind the configuration guard and the supervisor.
    pub joints: GuardedJoints<FaultyArm<Arm>, 6>,
    /// The configuration guard: the arm against itself and the pads, every command.
    pub guard: ConfigurationGuard<6>,
    /// The arm's kinematic chain.
    pub chain: Chain,
    /// Where the object stands, m.
    pub object: Point3<f64>,
    /// Where it should end, m.
    pub target: Point3<f64>,
    /// The task's home pose, rad.
    pub home: SVector<f64, 6>,
    /// Control period, s.
    pub dt: f64,
}

/// Build the robot's half of the scenario, its arm driven by `arms`' driver (the simulated
/// UR3e by default).
pub fn robot_side(loaded: &Loaded, faults: &Faults, arms: &ArmDrivers) -> Result<RobotSide> {
    let s = &loaded.scenario;
    let chain = Chain::from_urdf(&loaded.urdf.0, "base_link", "tcp")
        .with_context(|| format!("robot description {}", loaded.urdf.1))?;
    if chain.dof() != ARM_JOINTS {
        bail!(
            "{}: base_link → tcp has {} joints, the scenario needs 6",
            loaded.urdf.1,
            chain.dof()
        );
    }
    let lim = chain.limits();
    for j in 0..ARM_JOINTS {
        let urdf_deg_s = lim[j].velocity.to_degrees();
        if s.robot.speed_scale_deg_s[j] > urdf_deg_s + 1e-9 {
            bail!(
                "`robot.speed_scale_deg_s[{j}]` = {} exceeds joint {} ({})'s velocity limit {urdf_deg_s:.1} deg/s in {}",
                s.robot.speed_scale_deg_s[j],
                j + 1,
                chain.joint_names()[j],
                loaded.urdf.1
            );
        }
    }
    for (name, pose) in s.poses() {
        for j in 0..ARM_JOINTS {
            let q = pose[j].to_radians();
            if q < lim[j].lower || q > lim[j].upper {
                bail!(
                    "`task.{name}[{j}]` = {} deg is outside joint {}'s range in {}",
                    pose[j],
                    j + 1,
                    loaded.urdf.1
                );
            }
        }
    }
    let limits = ArmLimits::new(
        SVector::from_fn(|j, _| lim[j].lower),
        SVector::from_fn(|j, _| lim[j].upper),
        SVector::from_fn(|j, _| lim[j].velocity),
        deg(s.robot.acceleration_limit_deg_s2),
    )?;
    let dt = 1.0 / s.control.rate_hz;
    let home = deg(s.task.home_deg);
    let driver = arms.make(
        &ArmSlot {
            index: 0,
            name: "arm",
            home,
            chain: &chain,
        },
        || Ok(SimArm::ur3e(home)),
    )?;
    let arm = Supervisor::new(
        FaultyArm::new(driver, faults.plan("arm")),
        limits,
        dt,
        s.control.watchdog_s,
    )?;
    let joints = GuardedJoints::new(arm, 0, deg(s.robot.acceleration_limit_deg_s2), dt);
    let object = Point3::from(
        chain
            .forward(deg(s.task.grasp_deg).as_slice())
            .translation
            .vector,
    );
    let target = Point3::from(
        chain
            .forward(deg(s.task.place_deg).as_slice())
            .translation
            .vector,
    );
    // The arm against itself and the surfaces the object stands on and is placed on: a
    // 20 × 20 cm pad under each, its top 5 cm below the grasp point (seed 000 gives no table
    // geometry; the object's grasp point is 16 cm above the arm's base, so a table under the
    // whole cell would cut through the shoulder). Seed 000 commands joints directly, so no
    // singularity or workspace rule applies here (those guard Cartesian teleoperation,
    // `dual-arm`).
    let mut checker = CollisionChecker::new(0.005);
    checker
        .add_robot(
            "arm",
            &loaded.urdf.0,
            "base_link",
            "tcp",
            nalgebra::Isometry3::identity(),
        )
        .with_context(|| format!("collision model of {}", loaded.urdf.1))?;
    for (name, p) in [
        ("pad under the object", object),
        ("pad under the target", target),
    ] {
        checker.add_box(SceneBox {
            name,
            center: [p.x, p.y, p.z - 0.05 - 0.02],
            size: [0.2, 0.2, 0.04],
        })?;
    }
    if let Some(c) = checker.check(&[home.as_slice()]) {
        bail!("the home pose collides: {}", checker.describe(&c));
    }
    let guard = ConfigurationGuard::new(
        checker,
        vec![Workspace {
            min: [-10.0; 3],
            max: [10.0; 3],
        }],
        vec![home],
        GuardConfig {
            slow_condition: f64::INFINITY,
            stop_condition: f64::INFINITY,
            joint_margin_rad: 0.0,
            max_pose_error_m: f64::INFINITY,
            max_pose_error_rad: f64::INFINITY,
            ..GuardConfig::default()
        },
    );
    Ok(RobotSide {
        joints,
        guard,
        chain,
        object,
        target,
        home,
        dt,
    })
}

/// Build the scenario with controller `C`, its devices failing as `faults` say, its arm driven
/// by `arms`' driver (the simulated UR3e by default; a handed-in one must stand at the task's
/// home pose).
pub fn assemble<C: JointVelocityController>(
    loaded: &Loaded,
    mut controller: C,
    seed: u64,
    faults: &Faults,
    arms: &ArmDrivers,
) -> Result<Glove<C>> {
    faults
        .check(&DEVICES.0, &DEVICES.1)
        .map_err(anyhow::Error::msg)?;
    let s = &loaded.scenario;
    let RobotSide {
        joints,
        guard,
        chain,
        object,
        target,
        home,
        dt,
    } = robot_side(loaded, faults, arms)?;
    let filter = Butterworth::lowpass(s.filter.order, s.filter.cutoff_hz, s.glove.rate_hz)
        .context("`[filter]`")?;
    let calibration = Calibration::from_toml(&loaded.calibration.0, &loaded.calibration.1)?;
    let scale = deg(s.robot.speed_scale_deg_s);
    let positive = controller.positive_direction();
    let curve = SpeedCurve::learn(|x| controller.velocity(positive, x));
    if curve.max_speed() <= 0.0 {
        bail!(
            "the controller never moves a joint: check the rule base {}",
            loaded.fll.1
        );
    }
    let mapper = IntentMapper::new(controller, scale)?;
    let pipeline = Pipeline::new(&filter, calibration.clone(), mapper);
    // The true sensor ends differ from the calibration file by up to calibration_error_counts.
    let mut spread = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut jitter = |x: f64| {
        spread ^= spread << 13;
        spread ^= spread >> 7;
        spread ^= spread << 17;
        x + s.glove.calibration_error_counts
            * ((spread >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0)
    };
    let glove = |hand: Hand, k: u64, jitter: &mut dyn FnMut(f64) -> f64| {
        let cal = calibration.hand(hand);
        let ranges: [ChannelRange; GLOVE_CHANNELS] = std::array::from_fn(|i| {
            let r = cal.range(i);
            ChannelRange {
                raw_min: jitter(r.raw_min),
                raw_max: jitter(r.raw_max),
            }
        });
        SimGlove::new(
            hand,
            s.glove.rate_hz,
            ranges,
            s.glove.noise_counts,
            s.glove.drift_counts_per_min,
            seed ^ k,
        )
    };
    let gloves = [
        FaultyGlove::new(
            glove(Hand::Left, 11, &mut jitter),
            faults.plan("left-glove"),
        ),
        FaultyGlove::new(
            glove(Hand::Right, 22, &mut jitter),
            faults.plan("right-glove"),
        ),
    ];
    let workcell = Workcell::new(chain, object, s.robot.capture_radius_m);
    let t = &s.task;
    let plan = vec![
        (
            "move above the object",
            Action::MoveTo(deg(t.above_object_deg)),
        ),
        ("descend to the object", Action::MoveTo(deg(t.grasp_deg))),
        ("grasp", Action::Close),
        ("lift", Action::MoveTo(deg(t.above_object_deg))),
        (
            "shift to the target",
            Action::MoveTo(deg(t.above_target_deg)),
        ),
        ("set down", Action::MoveTo(deg(t.place_deg))),
        ("release", Action::Open),
        ("lift clear", Action::MoveTo(deg(t.above_target_deg))),
        ("return home", Action::MoveTo(home)),
    ];
    let o = &s.operator;
    let operator = SimOperator::new(
        OperatorConfig {
            reaction_s: o.reaction_s,
            decision_hz: o.decision_hz,
            tolerance_rad: o.tolerance_deg.to_radians(),
            perception_noise_rad: o.perception_noise_deg.to_radians(),
            approach_s: o.approach_s,
            settle_s: o.settle_s,
            grip_wait_s: o.grip_wait_s,
            finger_tau_s: o.finger_tau_s,
            anticipation_s: o.anticipation_s,
        },
        plan.iter().map(|p| p.1).collect(),
        curve,
        positive,
        scale,
        seed ^ 33,
    );
    Ok(Glove {
        pipeline,
        joints,
        gloves,
        workcell,
        operator,
        target,
        plan_names: plan.iter().map(|p| p.0).collect(),
        dt,
        filter,
        guard,
        rejected: 0,
        time_limit_s: s.time_limit_s,
        metrics: Metrics {
            dt,
            ..Metrics::default()
        },
    })
}

impl<C: JointVelocityController> Glove<C> {
    /// The world before the control step: the operator watches the arm and moves; the
    /// gloves sense the hands.
    pub fn world_step(&mut self, t: f64) {
        let q = self.joints.arm().state().position;
        self.operator.advance(t, self.dt, &q);
        for g in &mut self.gloves {
            let hand = g.hand();
            g.inner_mut().sense(self.operator.hand(hand));
        }
    }

    /// One control step: poll the gloves, run the pipeline, send the command through the
    /// guard and the supervisor. Returns how many samples were refused (non-finite, out of
    /// order, bad data). A glove that has vanished is an error: the run stops and brings the
    /// arm to rest.
    pub fn control_step(
        &mut self,
        t: f64,
        tap: &mut impl Tap,
    ) -> Result<u64, gauntlet_core::DriverError> {
        let mut rejected = 0;
        for g in &mut self.gloves {
            match g.poll(t) {
                Ok(Some(sample)) => {
                    if self.pipeline.on_sample(&sample, tap).is_err() {
                        rejected += 1;
                    }
                }
                Ok(None) => {}
                Err(e @ gauntlet_core::DriverError::Disconnected { .. }) => return Err(e),
                Err(_) => rejected += 1,
            }
        }
        let command = self.pipeline.command(t, tap);
        self.send(command, tap)?;
        Ok(rejected)
    }

    /// Send `command` through the configuration guard (where the limiter would take the arm,
    /// and the braking path from there, must be free of the arm itself and the pads; otherwise
    /// the arm brakes along the path validated before) and the supervisor, audited.
    pub fn send(
        &mut self,
        command: JointVelocityCommand<6>,
        tap: &mut impl Tap,
    ) -> Result<(), gauntlet_core::DriverError> {
        self.joints.send(command, &mut self.guard, tap)
    }

    /// Physics after the control step: the arm's joint loops and the gripper.
    pub fn physics_step(&mut self, t: f64, tap: &mut impl Tap) {
        self.joints
            .arm_mut()
            .inner_mut()
            .inner_mut()
            .advance(self.dt);
        // (A robot over RTDE moves by itself; its state is what the next line reads.)
        let after = self.joints.arm().state();
        tap.record(Stage::JointStates(0), t, after.values(&mut [0.0; 12]));
        self.metrics.add(after.velocity.into());
        let closed = self.pipeline.gripper() == Gripper::Closed;
        self.workcell
            .advance(self.dt, after.position.as_slice(), closed);
        self.workcell.record(t, tap);
    }
}

impl<C: JointVelocityController> gauntlet_runtime::Scenario for Glove<C> {
    fn period_s(&self) -> f64 {
        self.dt
    }

    fn time_limit_s(&self) -> f64 {
        self.time_limit_s
    }

    fn plan(&self) -> Vec<&'static str> {
        self.plan_names.clone()
    }

    fn world(&mut self, t: f64, _tap: &mut impl Tap) {
        self.world_step(t);
    }

    fn control(&mut self, t: f64, tap: &mut impl Tap) -> Result<(), String> {
        self.rejected += self.control_step(t, tap).map_err(|e| e.to_string())?;
        Ok(())
    }

    fn halt(&mut self, t: f64, tap: &mut impl Tap) -> Result<bool, String> {
        self.joints
            .brake(t, &mut self.guard, tap)
            .map_err(|e| e.to_string())
    }

    fn physics(&mut self, t: f64, tap: &mut impl Tap) {
        self.physics_step(t, tap);
    }

    fn input_age(&self, t: f64) -> Option<f64> {
        Some(t - self.pipeline.newest_sample_t())
    }

    fn plan_step(&self) -> usize {
        self.operator.step_index()
    }

    fn finished(&self) -> bool {
        self.operator.finished_at().is_some()
    }
}

/// Collects the figures of the summary from the measured joint velocities.
#[derive(Debug, Default)]
pub(crate) struct Metrics {
    pub(crate) peak: [f64; 6],
    /// The two previous velocity samples, newest first.
    previous: Option<([f64; 6], Option<[f64; 6]>)>,
    pub(crate) jerk_sq: [f64; 6],
    pub(crate) jerk_n: u64,
    dt: f64,
}

impl Metrics {
    fn add(&mut self, v: [f64; 6]) {
        for j in 0..6 {
            self.peak[j] = self.peak[j].max(v[j].abs());
        }
        // Jerk as the second difference of velocity: (v_k − 2v_{k−1} + v_{k−2}) / dt².
        self.previous = match self.previous {
            None => Some((v, None)),
            Some((b, None)) => Some((v, Some(b))),
            Some((b, Some(c))) => {
                for j in 0..6 {
                    let jerk = (v[j] - 2.0 * b[j] + c[j]) / (self.dt * self.dt);
                    self.jerk_sq[j] += jerk * jerk;
                }
                self.jerk_n += 1;
                Some((v, Some(b)))
            }
        };
    }
}
