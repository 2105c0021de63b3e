//! The `glove-fuzzy-ur3e` scenario: assembly, the control loop, and the summary.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use gauntlet_core::{
    ArmDriver, GLOVE_CHANNELS, GloveSource, Hand, JointVelocityCommand, Stage, Tap,
};
use gauntlet_kinematics::Chain;
use gauntlet_mapping::{
    ARM_JOINTS, Fuzzy, Gripper, IntentMapper, JointVelocityController, Piecewise,
};
use gauntlet_record::{Overflow, Recorder, RecordingInfo, RecordingStats};
use gauntlet_safety::collision::{CollisionChecker, SceneBox};
use gauntlet_safety::guard::{
    ConfigurationGuard, GuardConfig, Verdict, Workspace, braking_offset, coordinated_brake,
};
use gauntlet_safety::{ArmLimits, Supervisor, SupervisorStats};
use gauntlet_signal::{Butterworth, Calibration, ChannelRange};
use gauntlet_sim::{Action, OperatorConfig, SimArm, SimGlove, SimOperator, SpeedCurve, Workcell};
use nalgebra::{Point3, SVector};
use serde::Serialize;

use crate::config::{ControllerKind, Loaded};
use crate::pipeline::Pipeline;

/// Run options from the command line.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Record every stream to this MCAP file.
    pub record: Option<PathBuf>,
    /// Serve a live view (Foxglove WebSocket) on this port of 127.0.0.1 (0: any free port).
    /// Implies real-time pacing.
    pub live: Option<u16>,
    /// Override the scenario's controller.
    pub controller: Option<ControllerKind>,
    /// Override the scenario's seed.
    pub seed: Option<u64>,
    /// Pace simulated time to the wall clock.
    pub realtime: bool,
}

/// Percentiles of a measured distribution.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Percentiles {
    /// Median.
    pub p50: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest.
    pub max: f64,
}

impl Percentiles {
    /// Percentiles of `v` (sorted in place); NaN for an empty slice.
    pub fn of(v: &mut [f64]) -> Self {
        if v.is_empty() {
            return Self {
                p50: f64::NAN,
                p99: f64::NAN,
                max: f64::NAN,
            };
        }
        v.sort_by(f64::total_cmp);
        let at = |p: f64| v[((v.len() - 1) as f64 * p).round() as usize];
        Self {
            p50: at(0.5),
            p99: at(0.99),
            max: v[v.len() - 1],
        }
    }
}

/// What a run measured.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Controller used.
    pub controller: &'static str,
    /// Simulation seed.
    pub seed: u64,
    /// Object placed within the success radius, operator finished the plan, nothing dropped.
    pub task_success: bool,
    /// Why the task failed, if it did.
    pub failure: Option<String>,
    /// Distance from the object's final position to the target, mm.
    pub placement_error_mm: f64,
    /// Simulated time from start to the operator finishing the plan (or the time limit), s.
    pub task_time_s: f64,
    /// Largest measured speed of each joint, deg/s.
    pub peak_joint_velocity_deg_s: [f64; 6],
    /// RMS jerk of each joint's measured motion, deg/s³ (lower is smoother).
    pub rms_jerk_deg_s3: [f64; 6],
    /// Wall-clock time of one control step (glove polling, filter, normalisation, mapping,
    /// controller, supervisor), µs.
    pub control_step_us: Percentiles,
    /// Age of the newest glove sample when a command is sent, plus the step's compute time, ms.
    pub sample_to_command_latency_ms: Percentiles,
    /// Group delay of the Butterworth filter at DC, ms (adds to the latency for slow motion).
    pub filter_group_delay_ms: f64,
    /// Supervisor interventions.
    pub supervisor: SupervisorCounts,
    /// What the configuration guard (collisions with itself and the table) did.
    pub guard: GuardCounts,
    /// Glove samples refused (non-finite, out of order).
    pub rejected_samples: u64,
    /// Control steps simulated.
    pub steps: u64,
    /// Wall-clock duration of the run, s.
    pub wall_time_s: f64,
    /// Wall-clock time of handing one iteration's records to the recorder thread, µs (after
    /// the command has been sent; recorded runs only).
    pub recording_handoff_us: Option<Percentiles>,
    /// The recording, if the run was recorded.
    pub recording: Option<RecordingSummary>,
}

/// Where a run was recorded and what the file holds.
#[derive(Debug, Clone, Serialize)]
pub struct RecordingSummary {
    /// The MCAP file.
    pub path: PathBuf,
    /// Messages written.
    pub messages: u64,
    /// Records dropped because the writer fell behind (real-time runs only; otherwise the
    /// loop waits and nothing is dropped).
    pub dropped: u64,
    /// File size, bytes.
    pub bytes: u64,
}

impl RecordingSummary {
    fn new(path: PathBuf, s: RecordingStats) -> Self {
        Self {
            path,
            messages: s.messages,
            dropped: s.dropped,
            bytes: s.bytes,
        }
    }
}

/// Supervisor counters in the summary.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SupervisorCounts {
    /// Commands sent.
    pub commands: u64,
    /// Commands a limit changed.
    pub clamped: u64,
    /// Commands changed near a position limit.
    pub position_clamps: u64,
    /// Commands with non-finite values (replaced by a stop).
    pub non_finite: u64,
    /// Commands replaced by a stop because input was stale.
    pub stale: u64,
}

impl From<SupervisorStats> for SupervisorCounts {
    fn from(s: SupervisorStats) -> Self {
        Self {
            commands: s.commands,
            clamped: s.clamped_commands,
            position_clamps: s.position_clamps,
            non_finite: s.non_finite_commands,
            stale: s.stale_commands,
        }
    }
}

/// Progress callbacks (the CLI draws a bar with them).
pub trait Progress {
    /// The plan has `steps` steps.
    fn start(&mut self, steps: usize);
    /// Now at plan step `index`, named `what`, at simulated time `t`.
    fn update(&mut self, index: usize, what: &str, t: f64);
    /// Something the user should know before the run goes on (where the live view is).
    fn note(&mut self, _what: &str) {}
}

impl Progress for () {
    fn start(&mut self, _: usize) {}
    fn update(&mut self, _: usize, _: &str, _: f64) {}
}

fn deg(v: [f64; 6]) -> SVector<f64, 6> {
    SVector::from(v.map(f64::to_radians))
}

/// Everything a run needs, assembled and validated.
pub struct Assembly<C> {
    /// Operator-side pipeline.
    pub pipeline: Pipeline<C>,
    /// Supervisor around the simulated arm.
    pub arm: Supervisor<SimArm, 6>,
    /// Gloves, left then right.
    pub gloves: [SimGlove; 2],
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
    /// What the guard did.
    pub guard_counts: GuardCounts,
    acceleration: SVector<f64, 6>,
}

/// What the configuration guard did in a joint-velocity scenario.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct GuardCounts {
    /// Commands replaced by coordinated braking because where they led (or the braking path from
    /// there) collides.
    pub braked: u64,
    /// Commands sent whose configuration (the limiter's reference) collides: the audit. Must
    /// be 0.
    pub invalid_configurations_sent: u64,
}

/// Build the scenario with controller `C`.
pub fn assemble<C: JointVelocityController>(
    loaded: &Loaded,
    mut controller: C,
    seed: u64,
) -> Result<Assembly<C>> {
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
    let arm = Supervisor::new(SimArm::ur3e(home), limits, dt, s.control.watchdog_s)?;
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
        glove(Hand::Left, 11, &mut jitter),
        glove(Hand::Right, 22, &mut jitter),
    ];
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
        bail!("the home pose collides: {} – {}", c.a, c.b);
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
    Ok(Assembly {
        pipeline,
        arm,
        gloves,
        workcell,
        operator,
        target,
        plan_names: plan.iter().map(|p| p.0).collect(),
        dt,
        filter,
        guard,
        guard_counts: GuardCounts::default(),
        acceleration: deg(s.robot.acceleration_limit_deg_s2),
    })
}

impl<C: JointVelocityController> Assembly<C> {
    /// The world before the control step: the operator watches the arm and moves; the
    /// gloves sense the hands.
    pub fn world_step(&mut self, t: f64) {
        let q = self.arm.state().position;
        self.operator.advance(t, self.dt, &q);
        for g in &mut self.gloves {
            g.sense(self.operator.hand(g.hand()));
        }
    }

    /// One control step: poll the gloves, run the pipeline, send the command through the
    /// supervisor. Returns how many samples were refused (non-finite, out of order, or a
    /// glove that has vanished — then no fresh input arrives and the watchdog stops the arm).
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
                Err(_) => rejected += 1,
            }
        }
        let command = self.pipeline.command(t, tap);
        self.send(command)?;
        tap.record(
            Stage::Command,
            t,
            self.arm.inner().last_command().as_slice(),
        );
        let flags = self.arm.decision().flags.map(f64::from);
        tap.record(Stage::SupervisorDecision, t, &flags);
        Ok(rejected)
    }

    /// Send `command` through the configuration guard and the supervisor: where the limiter
    /// would take the arm with it, and the braking path from there, must be free of collisions
    /// (itself, the pads); otherwise the arm brakes along the path validated with the previous
    /// command. Every sent configuration is audited.
    pub fn send(
        &mut self,
        command: JointVelocityCommand<6>,
    ) -> Result<(), gauntlet_core::DriverError> {
        // The guard: where the limiter would take the arm with this request, and the braking
        // path from there, must be free; otherwise the arm brakes along the path validated
        // with the previous command.
        let limiter = self.arm.inner();
        let r = limiter
            .reference()
            .copied()
            .unwrap_or_else(|| self.arm.state().position);
        let v = limiter.preview(&command.velocity);
        let next = r + v * self.dt;
        let stop = braking_offset(&v, &self.acceleration, self.dt);
        let verdict = self
            .guard
            .assess(0, &r, &next, &nalgebra::Vector6::zeros(), &stop);
        let command = if verdict == Verdict::Valid {
            self.guard.commit(0, next);
            command
        } else {
            self.guard_counts.braked += 1;
            JointVelocityCommand {
                velocity: coordinated_brake(limiter.last_command(), &self.acceleration, self.dt),
                ..command
            }
        };
        self.arm.command(&command)?;
        if let Some(sent) = self.arm.inner().reference().copied()
            && sent != next
            && !self.guard.is_free(0, &sent)
        {
            self.guard_counts.invalid_configurations_sent += 1;
        }
        Ok(())
    }

    /// Physics after the control step: the arm's joint loops and the gripper.
    pub fn physics_step(&mut self, t: f64, tap: &mut impl Tap) {
        self.arm.inner_mut().inner_mut().advance(self.dt);
        let after = self.arm.state();
        tap.record(Stage::RobotPosition, t, after.position.as_slice());
        tap.record(Stage::RobotVelocity, t, after.velocity.as_slice());
        let closed = self.pipeline.gripper() == Gripper::Closed;
        self.workcell
            .advance(self.dt, after.position.as_slice(), closed);
        let w = self.workcell.state();
        tap.record(
            Stage::Gripper,
            t,
            &[w.closure, f64::from(u8::from(w.holding))],
        );
        let o = w.object_in_world;
        tap.record(Stage::ObjectPosition, t, &[o.x, o.y, o.z]);
    }
}

/// Collects the figures of the summary from the tapped streams.
#[derive(Debug, Default)]
struct Metrics {
    peak: [f64; 6],
    /// The two previous velocity samples, newest first.
    previous: Option<([f64; 6], Option<[f64; 6]>)>,
    jerk_sq: [f64; 6],
    jerk_n: u64,
    dt: f64,
}

impl Tap for Metrics {
    fn record(&mut self, stage: Stage, _t: f64, values: &[f64]) {
        if stage != Stage::RobotVelocity {
            return;
        }
        let mut v = [0.0; 6];
        v.iter_mut().zip(values).for_each(|(a, b)| *a = *b);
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

/// The tap of a run: the summary's metrics, and the recorder when recording.
struct RunTap<'a> {
    metrics: &'a mut Metrics,
    recorder: Option<&'a mut Recorder>,
}

impl Tap for RunTap<'_> {
    #[inline]
    fn record(&mut self, stage: Stage, t: f64, values: &[f64]) {
        self.metrics.record(stage, t, values);
        if let Some(r) = &mut self.recorder {
            r.record(stage, t, values);
        }
    }
}

/// The metadata a recording of this run stores, enough to rebuild the pipeline for a replay.
pub fn recording_info(loaded: &Loaded, kind: ControllerKind, seed: u64) -> Result<RecordingInfo> {
    let chain = Chain::from_urdf(&loaded.urdf.0, "base_link", "tcp")
        .with_context(|| format!("robot description {}", loaded.urdf.1))?;
    let metadata = [
        ("scenario", loaded.scenario.name.clone()),
        ("scenario_toml", loaded.text.0.clone()),
        ("scenario_origin", loaded.text.1.clone()),
        ("fll", loaded.fll.0.clone()),
        ("urdf", loaded.urdf.0.clone()),
        ("calibration", loaded.calibration.0.clone()),
        (
            "controller",
            match kind {
                ControllerKind::Fuzzy => "fuzzy",
                ControllerKind::Piecewise => "piecewise",
            }
            .to_owned(),
        ),
        ("seed", seed.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();
    Ok(RecordingInfo {
        metadata,
        joint_names: chain.joint_names().to_vec(),
        chain: Some(chain),
        urdf: Some(loaded.urdf.0.clone()),
    })
}

/// Run the scenario to completion and summarise.
pub fn run(loaded: &Loaded, opts: RunOptions, progress: &mut impl Progress) -> Result<Summary> {
    let kind = opts.controller.unwrap_or(loaded.scenario.controller);
    let seed = opts.seed.unwrap_or(loaded.scenario.seed);
    let realtime = opts.realtime || opts.live.is_some();
    let (live, mirror) = match opts.live {
        Some(port) => {
            let chain = Chain::from_urdf(&loaded.urdf.0, "base_link", "tcp")
                .with_context(|| format!("robot description {}", loaded.urdf.1))?;
            let at = |pose: [f64; 6]| {
                Point3::from(chain.forward(deg(pose).as_slice()).translation.vector)
            };
            let t = &loaded.scenario.task;
            let (view, mirror) = crate::live::start(
                "127.0.0.1",
                port,
                &loaded.urdf.0,
                at(t.grasp_deg),
                at(t.place_deg),
            )?;
            progress.note(&format!(
                "live view on ws://127.0.0.1:{} (Foxglove: open connection, Foxglove WebSocket; \
                 3-D panel display frame `view`)",
                view.port()
            ));
            (Some(view), Some(mirror))
        }
        None => (None, None),
    };
    let mut recorder = if opts.record.is_some() || mirror.is_some() {
        if let Some(dir) = opts
            .record
            .as_deref()
            .and_then(|p| p.parent())
            .filter(|d| !d.as_os_str().is_empty())
        {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("creating the recording folder {}", dir.display()))?;
        }
        let overflow = if realtime {
            Overflow::Drop
        } else {
            Overflow::Wait
        };
        Some(Recorder::start(
            opts.record.as_deref(),
            recording_info(loaded, kind, seed)?,
            overflow,
            mirror,
        )?)
    } else {
        None
    };
    let summary = match kind {
        ControllerKind::Fuzzy => {
            let c = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1)?;
            run_with(loaded, c, seed, realtime, recorder.as_mut(), progress)
        }
        ControllerKind::Piecewise => run_with(
            loaded,
            Piecewise,
            seed,
            realtime,
            recorder.as_mut(),
            progress,
        ),
    };
    // A failed run still closes its recording: nothing recorded is lost.
    let recorder = match (recorder, &opts.record) {
        (Some(r), None) => {
            // Live view only: no file to report.
            r.finish(None)?;
            None
        }
        (r, _) => r,
    };
    if let Some(view) = live {
        view.stop();
    }
    let summary = match (summary, recorder) {
        (Ok(s), Some(r)) => {
            let path = r.path().to_owned();
            let stats = r.finish(Some(serde_json::to_string(&s)?))?;
            Summary {
                recording: Some(RecordingSummary::new(path, stats)),
                ..s
            }
        }
        (Err(e), Some(r)) => {
            let path = r.path().display().to_string();
            r.finish(None)
                .with_context(|| format!("after the run failed: {e:#}"))?;
            return Err(e.context(format!("the run was recorded up to the failure in {path}")));
        }
        (s, None) => s?,
    };
    Ok(summary)
}

fn run_with<C: JointVelocityController>(
    loaded: &Loaded,
    controller: C,
    seed: u64,
    realtime: bool,
    recorder: Option<&mut Recorder>,
    progress: &mut impl Progress,
) -> Result<Summary> {
    let name = controller.name();
    let mut a = assemble(loaded, controller, seed)?;
    let s = &loaded.scenario;
    let steps_max = (s.time_limit_s / a.dt).ceil() as u64;
    let mut metrics = Metrics {
        dt: a.dt,
        ..Metrics::default()
    };
    let mut tap = RunTap {
        metrics: &mut metrics,
        recorder,
    };
    let mut step_us = Vec::with_capacity(steps_max.min(1 << 22) as usize);
    let mut latency_ms = Vec::with_capacity(step_us.capacity());
    let mut handoff_us = Vec::with_capacity(if tap.recorder.is_some() {
        step_us.capacity()
    } else {
        0
    });
    let mut rejected = 0u64;
    let mut failure = None;
    let wall = Instant::now();
    progress.start(a.plan_names.len());
    let mut shown = usize::MAX;
    let mut steps = 0;
    let mut t = 0.0;
    let mut finished = false;
    for k in 0..steps_max {
        t = gauntlet_core::clock::on_clock(k as f64 * a.dt);
        a.world_step(t);
        let started = Instant::now();
        match a.control_step(t, &mut tap) {
            Ok(r) => rejected += r,
            Err(e) => {
                failure = Some(format!("arm refused a command at t = {t:.3} s: {e}"));
                break;
            }
        }
        let elapsed = started.elapsed().as_secs_f64();
        step_us.push(elapsed * 1e6);
        latency_ms.push((t - a.pipeline.newest_sample_t() + elapsed) * 1e3);
        a.physics_step(t, &mut tap);
        if let Some(r) = &mut tap.recorder {
            // After the command has left: the hand-over to the writer thread never delays it.
            let started = Instant::now();
            r.publish();
            handoff_us.push(started.elapsed().as_secs_f64() * 1e6);
        }
        steps += 1;
        let index = a.operator.step_index();
        if index != shown {
            shown = index;
            progress.update(index, a.plan_names.get(index).copied().unwrap_or("done"), t);
        }
        if a.operator.finished_at().is_some() {
            finished = true;
            break;
        }
        if realtime {
            let ahead = t - wall.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(std::time::Duration::from_secs_f64(ahead));
            }
        }
    }
    let w = a.workcell.state();
    let placement_error_mm = (w.object_in_world - a.target).norm() * 1e3;
    if failure.is_none() {
        failure = if !finished {
            Some(format!(
                "time limit {} s reached at plan step {:?}",
                s.time_limit_s,
                a.plan_names.get(a.operator.step_index())
            ))
        } else if w.dropped {
            Some("the object was dropped".into())
        } else if w.holding {
            Some("the object is still in the gripper".into())
        } else if placement_error_mm > s.task.success_radius_mm {
            Some(format!(
                "object {placement_error_mm:.1} mm from the target (limit {} mm)",
                s.task.success_radius_mm
            ))
        } else {
            None
        };
    }
    let rms = |j: usize| {
        (metrics.jerk_sq[j] / metrics.jerk_n.max(1) as f64)
            .sqrt()
            .to_degrees()
    };
    Ok(Summary {
        scenario: s.name.clone(),
        controller: name,
        seed,
        task_success: failure.is_none(),
        failure,
        placement_error_mm,
        task_time_s: a.operator.finished_at().unwrap_or(t),
        peak_joint_velocity_deg_s: metrics.peak.map(f64::to_degrees),
        rms_jerk_deg_s3: std::array::from_fn(rms),
        control_step_us: Percentiles::of(&mut step_us),
        sample_to_command_latency_ms: Percentiles::of(&mut latency_ms),
        filter_group_delay_ms: a.filter.dc_group_delay_s() * 1e3,
        supervisor: a.arm.stats().into(),
        guard: a.guard_counts,
        rejected_samples: rejected,
        steps,
        wall_time_s: wall.elapsed().as_secs_f64(),
        recording_handoff_us: (!handoff_us.is_empty()).then(|| Percentiles::of(&mut handoff_us)),
        recording: None,
    })
}
