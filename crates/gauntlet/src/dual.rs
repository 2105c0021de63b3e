//! The `dual-arm` scenario (seed 002): two arms on one table teleoperated from two magnetic
//! wrist trackers through the virtual coupling of Eqs. 1–2, every command validated by the
//! configuration guard (joint limits, workspace, singularity, collision of self, the other
//! robot and the scene) and by the joint limiter and watchdog; holds on invalid commands,
//! automatic re-synchronisation when the command is valid again, manual re-synchronisation
//! through the tracker's clutch.

use std::collections::BTreeMap;
use std::time::Instant;

use anyhow::{Context, Result, bail};
use gauntlet_core::clock::on_clock;
use gauntlet_core::{ArmDriver, JointVelocityCommand};
use gauntlet_kinematics::{Chain, DlsIk};
use gauntlet_mapping::Coupling;
use gauntlet_safety::collision::{CollisionChecker, SceneBox};
use gauntlet_safety::guard::{
    ConfigurationGuard, GuardConfig, HoldReason, Verdict, Workspace, braking_offset,
    coordinated_brake,
};
use gauntlet_safety::{ArmLimits, Supervisor};
use gauntlet_signal::{Butterworth, LowPass};
use gauntlet_sim::{
    FASTRAK, FLOCK_OF_BIRDS, SimArm, SimTracker, TrackerModel, TrackerSample, Workcell,
};
use nalgebra::{
    Isometry3, Point3, Quaternion, SVector, Translation3, UnitQuaternion, Vector3, Vector4, Vector6,
};
use serde::{Deserialize, Serialize};

use crate::config::{Loop, non_negative, positive};
use crate::scenario::{Percentiles, Progress};

/// The embedded dual-arm scenario.
pub const DUAL_SCENARIO: &str = include_str!("../../../assets/scenarios/dual-arm.toml");
/// The robot both arms are (UR3e with a parallel gripper).
const URDF: &str = crate::config::DEFAULT_URDF;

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
    /// Parse and range-check; `origin` names the text in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let s: DualScenario = toml::from_str(text).map_err(|e| anyhow::anyhow!("{origin}: {e}"))?;
        s.check()
            .with_context(|| format!("{origin}: invalid scenario"))?;
        Ok(s)
    }

    fn check(&self) -> Result<()> {
        positive("time_limit_s", self.time_limit_s)?;
        positive("loop.rate_hz", self.control.rate_hz)?;
        positive("loop.watchdog_s", self.control.watchdog_s)?;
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
        Ok(())
    }
}

fn tracker_model(name: &str) -> Result<TrackerModel> {
    match name {
        "fastrak" => Ok(FASTRAK),
        "flock-of-birds" => Ok(FLOCK_OF_BIRDS),
        other => bail!("`{other}`: expected `fastrak` or `flock-of-birds`"),
    }
}

fn deg6(v: [f64; 6]) -> SVector<f64, 6> {
    SVector::from(v.map(f64::to_radians))
}

/// What the arm is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum ArmState {
    Following,
    Holding(HoldReason),
    Clutched,
}

/// One teleoperated arm: coupling, IK, guard state, supervisor.
struct TeleopArm {
    index: usize,
    chain: Chain,
    base: Isometry3<f64>,
    camera: UnitQuaternion<f64>,
    scale: f64,
    coupling: Option<Coupling>,
    version: u64,
    ik: DlsIk,
    q_ref: SVector<f64, 6>,
    max_dq: SVector<f64, 6>,
    acceleration: SVector<f64, 6>,
    state: ArmState,
    /// The newest tracker reading, as read.
    raw: Option<TrackerSample>,
    /// The IK solution of the last step (the next one starts from it).
    goal: Option<SVector<f64, 6>>,
    /// The same, filtered.
    last: Option<TrackerSample>,
    arm: Supervisor<SimArm, 6>,
    tracker: SimTracker,
    /// Low-pass on position (3) and quaternion (4) of the tracker readings.
    filter: LowPass,
    filtered: [f64; 7],
    counts: ArmCounts,
    dt: f64,
    /// `GAUNTLET_TRACE` was set: print each hold (read once, not in the loop).
    trace: bool,
}

/// What one arm's supervision did.
#[derive(Debug, Clone, Default, Serialize)]
pub struct ArmCounts {
    /// Holds begun, by reason.
    pub holds: BTreeMap<&'static str, u64>,
    /// Automatic re-synchronisations (the command became valid again).
    pub automatic_resyncs: u64,
    /// Manual re-synchronisations (clutch released).
    pub manual_resyncs: u64,
    /// Couplings re-established because the operator changed camera or scale.
    pub view_recouplings: u64,
    /// Control steps spent holding.
    pub steps_holding: u64,
    /// Commands sent whose configuration (the limiter's reference: where the sent commands
    /// lead) collides or leaves the workspace. Must be 0.
    pub invalid_configurations_sent: u64,
    /// Commands the joint limiter changed.
    pub limiter_clamps: u64,
    /// Tracker readings refused (non-finite values).
    pub rejected_samples: u64,
    /// Control steps braked without holding: the arm was too fast for the clearance left but
    /// not blocked.
    pub slowdown_steps: u64,
}

impl TeleopArm {
    fn tcp(&self, q: &SVector<f64, 6>) -> Isometry3<f64> {
        self.chain.forward(q.as_slice())
    }

    /// The operator switched camera or scale: the virtual operator workspace is aligned with the
    /// new camera and the coupling re-established where the hand and the arm are now (seed 002,
    /// Sec. 4.1).
    fn set_view(&mut self, camera_yaw_deg: f64, scale: f64) {
        self.camera = UnitQuaternion::from_euler_angles(0.0, 0.0, camera_yaw_deg.to_radians());
        self.scale = scale;
        if let Some(s) = self.last {
            self.couple(&s.pose);
        }
        self.counts.view_recouplings += 1;
    }

    fn couple(&mut self, hip: &Isometry3<f64>) {
        let tcp = self.tcp(&self.q_ref);
        self.coupling = Some(Coupling::new(&tcp, hip, &self.camera, self.scale));
        self.version += 1;
    }

    /// Low-pass a reading (position, and the quaternion kept on one hemisphere and
    /// renormalised).
    fn filter(&mut self, s: TrackerSample, first: bool) -> TrackerSample {
        let (p, mut q) = (s.pose.translation.vector, s.pose.rotation.coords);
        if q.dot(&Vector4::new(
            self.filtered[3],
            self.filtered[4],
            self.filtered[5],
            self.filtered[6],
        )) < 0.0
        {
            q = -q;
        }
        let x = [p.x, p.y, p.z, q.x, q.y, q.z, q.w];
        if first {
            self.filter.prime(&x);
        }
        self.filter.step(&x, &mut self.filtered);
        let f = &self.filtered;
        let rotation = UnitQuaternion::from_quaternion(Quaternion::new(f[6], f[3], f[4], f[5]));
        TrackerSample {
            pose: Isometry3::from_parts(Translation3::new(f[0], f[1], f[2]), rotation),
            ..s
        }
    }

    /// The next sent configuration toward `target` from the sent reference `r`: the IK
    /// solution for the target (warm-started from the previous one, so it stays on its
    /// branch), then a servo step toward it — proportional, never faster than it can brake
    /// (√(2·a·|e|)), within the teleoperation speed (shrunk near a singularity) and one step of
    /// acceleration from the previous command. Returns the velocity to send, where it leads,
    /// the IK's remaining pose error and the braking offset from there.
    fn propose(
        &mut self,
        r: &SVector<f64, 6>,
        target: &Isometry3<f64>,
        scale: f64,
    ) -> (
        SVector<f64, 6>,
        SVector<f64, 6>,
        Vector6<f64>,
        SVector<f64, 6>,
    ) {
        let start = self.goal.unwrap_or(*r);
        let sol = self.ik.solve(&self.chain, target, &start);
        self.goal = Some(sol.q);
        let err = gauntlet_kinematics::pose_error(&self.chain.forward(sol.q.as_slice()), target);
        let previous = *self.arm.inner().last_command();
        // Coordinated: every joint along the straight joint-space line to the solution, at
        // the rate the most constrained joint allows; then the change from the previous
        // command scaled as a whole to one step of acceleration.
        let e = sol.q - r;
        let mut rate = SERVO_GAIN;
        for k in 0..6 {
            let ek = e[k].abs();
            if ek > 1e-12 {
                let vmax = self.max_dq[k] / self.dt * scale;
                rate = rate
                    .min(vmax / ek)
                    .min((2.0 * self.acceleration[k] / ek).sqrt());
            }
        }
        let change = e * rate - previous;
        let mut f = 1.0f64;
        for k in 0..6 {
            let limit = self.acceleration[k] * self.dt;
            if change[k].abs() > limit {
                f = f.min(limit / change[k].abs());
            }
        }
        let v = previous + change * f;
        let next = r + v * self.dt;
        (v, next, err, self.braking_offset(&v))
    }

    /// Whether the slowest possible move from rest toward `next` (one step of acceleration,
    /// along the same joint-space direction) is valid: the arm is not blocked, only too fast.
    fn creep_is_valid(
        &self,
        r: &SVector<f64, 6>,
        next: &SVector<f64, 6>,
        guard: &mut ConfigurationGuard<6>,
    ) -> bool {
        let d = next - r;
        let n = (0..6).fold(0.0f64, |m, k| {
            m.max(d[k].abs() / (self.acceleration[k] * self.dt * self.dt))
        });
        if n <= 0.0 {
            return false;
        }
        let v = d / self.dt / n.max(1.0);
        let step = r + v * self.dt;
        guard.assess(
            self.index,
            r,
            &step,
            &Vector6::zeros(),
            &self.braking_offset(&v),
        ) == Verdict::Valid
    }

    /// Where coordinated braking from `v` stops, relative to where it starts.
    fn braking_offset(&self, v: &SVector<f64, 6>) -> SVector<f64, 6> {
        braking_offset(v, &self.acceleration, self.dt)
    }

    /// The next command while braking (see [`coordinated_brake`]).
    fn brake(&self) -> SVector<f64, 6> {
        coordinated_brake(self.arm.inner().last_command(), &self.acceleration, self.dt)
    }

    fn step(
        &mut self,
        t: f64,
        sample: Option<TrackerSample>,
        guard: &mut ConfigurationGuard<6>,
    ) -> Result<()> {
        // The newest reading, held and low-passed at the loop rate (so the 120–144 Hz steps
        // of the tracker are smoothed too).
        let first = self.raw.is_none();
        if let Some(s) = sample {
            let p = s.pose.translation.vector;
            let q = s.pose.rotation.coords;
            if s.t.is_finite() && p.iter().chain(q.iter()).all(|v| v.is_finite()) {
                self.raw = Some(s);
            } else {
                // Refused before it touches the filter; the watchdog stops the arm if no
                // good reading follows.
                self.counts.rejected_samples += 1;
            }
        }
        let q_meas = self.arm.state().position;
        // Where the commands sent so far lead (the limiter's integrated reference): the
        // configuration the guard reasons about.
        let r = self.arm.inner().reference().copied().unwrap_or(q_meas);
        self.q_ref = r;
        if let Some(raw) = self.raw {
            let s = self.filter(raw, first);
            if self.coupling.is_none() {
                self.couple(&s.pose);
            }
            self.last = Some(s);
        }
        let input_t = self.raw.map_or(f64::NEG_INFINITY, |s| s.t);
        // Braking unless a valid step is found: coordinated, along the last velocity, to the
        // stop point validated with the previous step.
        let mut velocity = self.brake();
        let mut validated = None;
        if let (Some(s), Some(coupling)) = (self.last, self.coupling) {
            match (self.state, s.clutch) {
                (ArmState::Clutched, true) => {}
                (ArmState::Clutched, false) => {
                    // Manual re-synchronisation: couple anew where the hand is now.
                    self.couple(&s.pose);
                    self.counts.manual_resyncs += 1;
                    self.state = ArmState::Following;
                }
                (_, true) => self.state = ArmState::Clutched,
                (ArmState::Holding(reason), false) => {
                    // Seed 002: hold until the commanded configuration itself — the IK
                    // solution for where the operator's hand now points — is valid again (with
                    // a margin inside the workspace, so an arm held at the edge does not
                    // chatter).
                    let target = coupling.target(&s.pose);
                    let sol = self.ik.solve(&self.chain, &target, &r);
                    let resume = sol.converged && guard.may_resume(self.index, &r, &sol.q) && {
                        // ...and so is the first step toward it, braking point included (from
                        // that solution: the servo's IK starts where this one ended).
                        self.goal = Some(sol.q);
                        let scale = guard.speed_scale(self.index, &r).max(0.05);
                        let (_, next, err, stop) = self.propose(&r, &target, scale);
                        guard.assess(self.index, &r, &next, &err, &stop) == Verdict::Valid
                    };
                    if resume {
                        // Automatic re-synchronisation. After a collision or workspace hold the
                        // coupling is kept: the servo takes the arm from where it holds to the
                        // valid command, smoothly (velocity- and acceleration-limited, every
                        // step checked). After a singularity or an IK that could not follow,
                        // the coupling is re-established (seed 002, Sec. 4.1), so the arm
                        // continues from where it is.
                        if matches!(reason, HoldReason::Singularity | HoldReason::TrackingError) {
                            self.couple(&s.pose);
                        }
                        self.counts.automatic_resyncs += 1;
                        self.state = ArmState::Following;
                    }
                }
                (ArmState::Following, false) => {
                    let target = coupling.target(&s.pose);
                    // Near a singularity the allowed joint step shrinks (never to zero, so
                    // motion that leaves the singularity is always possible).
                    let scale = guard.speed_scale(self.index, &r).max(0.05);
                    let (v, next, err, stop) = self.propose(&r, &target, scale);
                    match guard.assess(self.index, &r, &next, &err, &stop) {
                        Verdict::Valid => {
                            velocity = v;
                            validated = Some(next);
                            guard.commit(self.index, next);
                        }
                        // Too fast for the clearance left (the braking path would reach an
                        // obstacle or the edge) but a creep toward the target is fine: brake
                        // along the validated path without holding (a slow-down, as MoveIt
                        // Servo slows near obstacles).
                        Verdict::Invalid(HoldReason::Collision(_) | HoldReason::Workspace, _)
                            if self.creep_is_valid(&r, &next, guard) =>
                        {
                            self.counts.slowdown_steps += 1;
                        }
                        Verdict::Invalid(reason, what) => {
                            if self.trace {
                                eprintln!(
                                    "t={t:.3} arm {} hold {}: {what} (condition {:.1}, scale {scale:.2}, v {:?})",
                                    self.index,
                                    reason.name(),
                                    guard.condition(self.index, &r),
                                    self.arm.inner().last_command().as_slice()
                                );
                            }
                            *self.counts.holds.entry(reason.name()).or_default() += 1;
                            self.state = ArmState::Holding(reason);
                        }
                    }
                }
            }
        }
        if self.state != ArmState::Following {
            self.counts.steps_holding += 1;
        }
        self.arm.command(&JointVelocityCommand {
            t,
            input_t,
            velocity,
        })?;
        if self.arm.decision().any() {
            self.counts.limiter_clamps += 1;
        }
        // The audit: the configuration the sent commands lead to must be free. When the
        // limiter passed the validated step unchanged it was checked above; anything else
        // (braking, a limiter clamp) is checked here.
        if let Some(sent) = self.arm.inner().reference().copied()
            && validated != Some(sent)
            && !guard.is_free(self.index, &sent)
        {
            if self.trace && self.counts.invalid_configurations_sent < 3 {
                eprintln!(
                    "t={t:.3} arm {} INVALID SENT {:?} state {:?}",
                    self.index,
                    sent.as_slice(),
                    self.state
                );
            }
            self.counts.invalid_configurations_sent += 1;
        }
        Ok(())
    }
}

/// Gain of the joint servo toward the IK solution, 1/s.
const SERVO_GAIN: f64 = 15.0;

/// A step of the operator's plan for one arm.
#[derive(Debug, Clone, Copy)]
enum Step {
    /// Bring the TCP to this world position (the operator aims there through the coupling).
    Move(Point3<f64>),
    /// Close or open the gripper.
    Grip(bool),
    /// Wait.
    Pause(f64),
    /// Press the clutch, move the hand by this much (operator frame) to a more comfortable
    /// place, release.
    Clutch(Vector3<f64>),
    /// Switch to the camera of this yaw (deg) and this displacement scale.
    View(f64, f64),
}

/// The simulated operator of one arm: minimum-jerk hand moves toward the hand pose that the
/// current coupling maps onto the wanted TCP position; a move restarts from where the hand is
/// when the coupling changes (the operator sees the arm and adapts).
struct HandOperator {
    plan: Vec<(&'static str, Step)>,
    at: usize,
    hand: Isometry3<f64>,
    from: Isometry3<f64>,
    to: Isometry3<f64>,
    t0: f64,
    duration: f64,
    started: bool,
    version: u64,
    clutch: bool,
    grip: bool,
    /// A camera / scale change the operator asks for (taken by the loop).
    view: Option<(f64, f64)>,
    speed: f64,
    finished_at: Option<f64>,
}

fn min_jerk(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

impl HandOperator {
    fn new(plan: Vec<(&'static str, Step)>, hand: Isometry3<f64>, speed: f64) -> Self {
        Self {
            plan,
            at: 0,
            hand,
            from: hand,
            to: hand,
            t0: 0.0,
            duration: 0.0,
            started: false,
            version: 0,
            clutch: false,
            grip: false,
            view: None,
            speed,
            finished_at: None,
        }
    }

    fn begin_move(&mut self, t: f64, to: Isometry3<f64>) {
        self.from = self.hand;
        self.to = to;
        self.t0 = t;
        let d = (to.translation.vector - self.hand.translation.vector).norm();
        self.duration = (d / self.speed).max(0.3);
    }

    fn advance(&mut self, t: f64, arm: &TeleopArm) {
        let Some((_, step)) = self.plan.get(self.at).copied() else {
            self.finished_at.get_or_insert(t);
            return;
        };
        let coupling = arm.coupling;
        let aim = |p: Point3<f64>, c: &Coupling| {
            let world = Isometry3::from_parts(
                Translation3::from(p.coords),
                arm.base.rotation * arm.tcp(&arm.q_ref).rotation,
            );
            c.hand_for(&(arm.base.inverse() * world))
        };
        match step {
            Step::Move(p) => {
                let Some(c) = coupling else { return };
                if !self.started || arm.version != self.version {
                    self.begin_move(t, aim(p, &c));
                    self.started = true;
                    self.version = arm.version;
                }
            }
            Step::Pause(d) => {
                if !self.started {
                    self.begin_move(t, self.hand);
                    self.duration = d;
                    self.started = true;
                }
            }
            Step::Grip(close) => {
                self.grip = close;
                self.next();
                return;
            }
            Step::View(yaw, scale) => {
                self.view = Some((yaw, scale));
                self.next();
                return;
            }
            Step::Clutch(shift) => {
                if !self.started {
                    self.clutch = true;
                    let to = Isometry3::from_parts(
                        Translation3::from(self.hand.translation.vector + shift),
                        self.hand.rotation,
                    );
                    self.begin_move(t, to);
                    self.duration = self.duration.max(1.0);
                    self.started = true;
                }
            }
        }
        let s = min_jerk((t - self.t0) / self.duration.max(1e-9));
        self.hand = Isometry3::from_parts(
            Translation3::from(
                self.from
                    .translation
                    .vector
                    .lerp(&self.to.translation.vector, s),
            ),
            self.from.rotation.slerp(&self.to.rotation, s),
        );
        if t - self.t0 >= self.duration {
            if matches!(step, Step::Clutch(_)) {
                self.clutch = false;
            }
            self.next();
        }
    }

    fn next(&mut self) {
        self.at += 1;
        self.started = false;
    }

    fn step_name(&self) -> &'static str {
        self.plan.get(self.at).map_or("done", |p| p.0)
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
    /// Distance from the prism to the box's centre line, mm.
    pub placement_error_mm: f64,
    /// Simulated time until both operators finished, s.
    pub task_time_s: f64,
    /// Arm A's supervision.
    pub arm_a: ArmCounts,
    /// Arm B's supervision.
    pub arm_b: ArmCounts,
    /// Commands sent in collision or outside the workspace, both arms. Must be 0.
    pub invalid_configurations_sent: u64,
    /// Wall-clock time of one control step for both arms (tracker polling, coupling, IK,
    /// guard with collision checks, limiter, watchdog), µs.
    pub control_step_us: Percentiles,
    /// Collision pairs checked per configuration.
    pub collision_pairs: usize,
    /// Control steps simulated.
    pub steps: u64,
    /// Wall-clock duration, s.
    pub wall_time_s: f64,
}

fn scene_boxes(sc: &SceneConfig) -> Vec<SceneBox> {
    let [cx, cy, cz] = sc.box_center;
    let [ix, iy] = sc.box_inner;
    let (h, w) = (sc.box_wall_height, sc.box_wall_thickness);
    vec![
        SceneBox {
            name: "table",
            center: sc.table_center,
            size: sc.table_size,
        },
        SceneBox {
            name: "box wall -x",
            center: [cx - ix / 2.0 - w / 2.0, cy, cz + h / 2.0],
            size: [w, iy + 2.0 * w, h],
        },
        SceneBox {
            name: "box wall +x",
            center: [cx + ix / 2.0 + w / 2.0, cy, cz + h / 2.0],
            size: [w, iy + 2.0 * w, h],
        },
        SceneBox {
            name: "box wall -y",
            center: [cx, cy - iy / 2.0 - w / 2.0, cz + h / 2.0],
            size: [ix, w, h],
        },
        SceneBox {
            name: "box wall +y",
            center: [cx, cy + iy / 2.0 + w / 2.0, cz + h / 2.0],
            size: [ix, w, h],
        },
    ]
}

/// Run the dual-arm scenario.
/// The guard over both arms and the two teleoperated arms, at home.
fn build(s: &DualScenario, seed: u64) -> Result<(ConfigurationGuard<6>, Vec<TeleopArm>, usize)> {
    let dt = 1.0 / s.control.rate_hz;
    let g = &s.guard;
    let mut checker = CollisionChecker::new(g.collision_margin_m);
    let arms_cfg = [&s.arm_a, &s.arm_b];
    for (k, a) in arms_cfg.iter().enumerate() {
        checker
            .add_robot(
                ["a", "b"][k],
                URDF,
                "base_link",
                "tcp",
                Isometry3::translation(a.base[0], a.base[1], a.base[2]),
            )
            .context("robot model")?;
    }
    for b in scene_boxes(&s.scene) {
        checker.add_box(b)?;
    }
    let pairs = checker.pair_count();
    let start: Vec<SVector<f64, 6>> = arms_cfg.iter().map(|a| deg6(a.home_deg)).collect();
    {
        let qs: Vec<&[f64]> = start.iter().map(|q| q.as_slice()).collect();
        if let Some(c) = checker.check(&qs) {
            bail!("the home configurations collide: {} – {}", c.a, c.b);
        }
    }
    let workspaces: Vec<Workspace> = arms_cfg
        .iter()
        .map(|a| Workspace {
            min: a.workspace_min,
            max: a.workspace_max,
        })
        .collect();
    let guard = ConfigurationGuard::new(
        checker,
        workspaces,
        start.clone(),
        GuardConfig {
            slow_condition: g.slow_condition,
            stop_condition: g.stop_condition,
            joint_margin_rad: g.joint_margin_deg.to_radians(),
            max_pose_error_m: g.max_pose_error_m,
            characteristic_length_m: g.characteristic_length_m,
            ..GuardConfig::default()
        },
    );
    let chain = Chain::from_urdf(URDF, "base_link", "tcp")?;
    let lim = chain.limits().to_vec();
    let camera =
        UnitQuaternion::from_euler_angles(0.0, 0.0, s.coupling.camera_yaw_deg.to_radians());
    let mut arms = Vec::new();
    for (k, a) in arms_cfg.iter().enumerate() {
        let limits = ArmLimits::new(
            SVector::from_fn(|j, _| lim[j].lower),
            SVector::from_fn(|j, _| lim[j].upper),
            SVector::from_fn(|j, _| lim[j].velocity),
            deg6(a.acceleration_limit_deg_s2),
        )?;
        let home = deg6(a.home_deg);
        arms.push(TeleopArm {
            index: k,
            chain: chain.clone(),
            base: Isometry3::translation(a.base[0], a.base[1], a.base[2]),
            camera,
            scale: s.coupling.scale,
            coupling: None,
            version: 0,
            // A few iterations per tick from the previous solution.
            ik: DlsIk {
                max_iterations: 8,
                ..DlsIk::default()
            },
            q_ref: home,
            max_dq: SVector::repeat(a.speed_deg_s.to_radians() * dt),
            acceleration: deg6(a.acceleration_limit_deg_s2),
            state: ArmState::Following,
            raw: None,
            goal: None,
            last: None,
            arm: Supervisor::new(SimArm::ur3e(home), limits, dt, s.control.watchdog_s)?,
            tracker: SimTracker::new(tracker_model(&a.tracker)?, seed ^ ((k as u64 + 1) * 0x9E37)),
            filter: LowPass::new(
                &Butterworth::lowpass(
                    s.tracker.filter_order,
                    s.tracker.cutoff_hz,
                    s.control.rate_hz,
                )
                .context("`[tracker]`")?,
                7,
            ),
            filtered: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            counts: ArmCounts::default(),
            dt,
            trace: std::env::var_os("GAUNTLET_TRACE").is_some(),
        });
    }
    Ok((guard, arms, pairs))
}

/// Run the dual-arm scenario.
pub fn run(
    s: &DualScenario,
    seed: Option<u64>,
    progress: &mut impl Progress,
) -> Result<DualSummary> {
    let seed = seed.unwrap_or(s.seed);
    let dt = 1.0 / s.control.rate_hz;
    let (mut guard, mut arms, pairs) = build(s, seed)?;
    let chain = Chain::from_urdf(URDF, "base_link", "tcp")?;
    // Plans, in world TCP positions.
    let sc = &s.scene;
    let prism = Point3::from(sc.prism);
    let over = |p: Point3<f64>| Point3::new(p.x, p.y, 0.15);
    let box_floor = Point3::from(sc.box_center);
    let place = Point3::new(
        box_floor.x,
        box_floor.y,
        box_floor.z + sc.box_wall_height * 0.75,
    );
    let o = &s.operator;
    let wa = &s.arm_a;
    let plan_a = vec![
        ("pause", Step::Pause(o.pause_s)),
        ("move above the prism", Step::Move(over(prism))),
        ("descend to the prism", Step::Move(prism)),
        ("grasp", Step::Grip(true)),
        ("wait for the grip", Step::Pause(1.0)),
        ("lift", Step::Move(over(prism))),
        (
            "push into the table",
            Step::Move(Point3::new(prism.x, prism.y + 0.05, -o.overshoot_m)),
        ),
        ("notice the hold", Step::Pause(o.pause_s)),
        ("come back up", Step::Move(over(prism))),
        (
            "reach past the workspace edge",
            Step::Move(Point3::new(
                wa.workspace_max[0] + o.reach_past_edge_m,
                prism.y,
                0.15,
            )),
        ),
        ("notice the hold", Step::Pause(o.pause_s)),
        ("come back", Step::Move(over(prism))),
        (
            "clutch: re-centre the hand",
            Step::Clutch(Vector3::new(-0.12, 0.0, -0.05)),
        ),
        ("switch to the side camera", Step::View(90.0, 1.0)),
        ("move above the box", Step::Move(over(box_floor))),
        ("fine scale for the placement", Step::View(90.0, 0.5)),
        ("lower into the box", Step::Move(place)),
        ("release", Step::Grip(false)),
        ("wait for the release", Step::Pause(1.0)),
        ("lift clear", Step::Move(over(box_floor))),
    ];
    let b_home = arms[1].base * arms[1].tcp(&arms[1].q_ref);
    let b0 = Point3::from(b_home.translation.vector);
    let plan_b = vec![
        ("pause", Step::Pause(2.0)),
        (
            "move toward the box",
            Step::Move(Point3::new(b0.x + 0.05, b0.y - 0.15, 0.2)),
        ),
        ("hold still", Step::Pause(5.0)),
        ("move back", Step::Move(Point3::new(b0.x, b0.y, b0.z))),
    ];
    // The operator's hands start at the origin of their tracker workspaces, in the pose the
    // trackers read as identity.
    let mut ops = [
        HandOperator::new(plan_a, Isometry3::translation(0.3, 0.0, 1.0), o.speed_m_s),
        HandOperator::new(plan_b, Isometry3::translation(0.3, 0.6, 1.0), o.speed_m_s),
    ];
    let mut workcell = Workcell::new(chain.clone(), prism, sc.capture_radius_m);
    let steps_max = (s.time_limit_s / dt).ceil() as u64;
    let mut step_us = Vec::with_capacity(steps_max.min(1 << 22) as usize);
    progress.start(ops[0].plan.len());
    let mut shown = usize::MAX;
    let wall = Instant::now();
    let mut t = 0.0;
    let mut steps = 0;
    for k in 0..steps_max {
        t = on_clock(k as f64 * dt);
        for (op, arm) in ops.iter_mut().zip(arms.iter_mut()) {
            op.advance(t, arm);
            if let Some((yaw, scale)) = op.view.take() {
                arm.set_view(yaw, scale);
            }
        }
        let started = Instant::now();
        for (op, arm) in ops.iter().zip(arms.iter_mut()) {
            let sample = arm.tracker.poll(t, &op.hand, op.clutch);
            arm.step(t, sample, &mut guard)?;
        }
        step_us.push(started.elapsed().as_secs_f64() * 1e6);
        for arm in &mut arms {
            arm.arm.inner_mut().inner_mut().advance(dt);
        }
        let qa = arms[0].arm.state().position;
        workcell.advance(dt, qa.as_slice(), ops[0].grip);
        steps += 1;
        if ops[0].at != shown {
            shown = ops[0].at;
            progress.update(shown, ops[0].step_name(), t);
        }
        if ops.iter().all(|o| o.finished_at.is_some()) {
            break;
        }
    }
    let w = workcell.state();
    let inside = (w.object_in_world.x - box_floor.x).abs() <= sc.box_inner[0] / 2.0
        && (w.object_in_world.y - box_floor.y).abs() <= sc.box_inner[1] / 2.0
        && w.object_in_world.z <= box_floor.z + sc.box_wall_height;
    let placement_error_mm = ((w.object_in_world.x - box_floor.x).powi(2)
        + (w.object_in_world.y - box_floor.y).powi(2))
    .sqrt()
        * 1e3;
    let invalid: u64 = arms
        .iter()
        .map(|a| a.counts.invalid_configurations_sent)
        .sum();
    let finished = ops.iter().all(|o| o.finished_at.is_some());
    let failure = if !finished {
        Some(format!(
            "time limit {} s reached at `{}`",
            s.time_limit_s,
            ops[0].step_name()
        ))
    } else if invalid > 0 {
        Some(format!("{invalid} invalid configurations were sent"))
    } else if w.holding {
        Some("the prism is still in the gripper".into())
    } else if !inside {
        Some(format!(
            "the prism rests at ({:.3}, {:.3}, {:.3}), outside the box",
            w.object_in_world.x, w.object_in_world.y, w.object_in_world.z
        ))
    } else {
        None
    };
    let [a, b] = [&arms[0], &arms[1]];
    Ok(DualSummary {
        scenario: s.name.clone(),
        seed,
        task_success: failure.is_none(),
        failure,
        placement_error_mm,
        task_time_s: ops
            .iter()
            .filter_map(|o| o.finished_at)
            .fold(0.0, f64::max)
            .max(if finished { 0.0 } else { t }),
        arm_a: a.counts.clone(),
        arm_b: b.counts.clone(),
        invalid_configurations_sent: invalid,
        control_step_us: Percentiles::of(&mut step_us),
        collision_pairs: pairs,
        steps,
        wall_time_s: wall.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn scenario() -> DualScenario {
        DualScenario::parse(DUAL_SCENARIO, "embedded").expect("parses")
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(std::env::var("GAUNTLET_PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(8)))]
        /// DESIGN.md invariants 1, 2 and 4 for any operator: random hand jumps and sweeps
        /// (through the table, the other arm, the workspace edges), clutch presses and garbage
        /// readings; whatever the arms are commanded, no sent configuration collides or leaves
        /// the workspace.
        #[test]
        fn no_operator_input_makes_a_sent_configuration_invalid(
            moves in proptest::collection::vec(
                (proptest::array::uniform3(-0.6f64..0.6), proptest::array::uniform3(-1.5f64..1.5), 0.05f64..0.7, any::<bool>(), 0u8..20),
                1..7,
            ),
            seed in any::<u64>(),
        ) {
            let s = scenario();
            let (mut guard, mut arms, _) = build(&s, seed).expect("builds");
            let dt = 1.0 / s.control.rate_hz;
            let start = [Isometry3::translation(0.3, 0.0, 1.0), Isometry3::translation(0.3, 0.6, 1.0)];
            let mut hand = start;
            let mut k = 0u64;
            for (i, (dp, dr, duration, clutch, garbage)) in moves.iter().enumerate() {
                let which = i % 2;
                let from = hand[which];
                let to = Isometry3::from_parts(
                    Translation3::from(start[which].translation.vector + Vector3::from(*dp)),
                    UnitQuaternion::from_euler_angles(dr[0] * 0.3, dr[1] * 0.3, dr[2]),
                );
                let n = (duration / dt) as u64;
                for j in 0..n {
                    let t = on_clock(k as f64 * dt);
                    let u = min_jerk(j as f64 / n as f64);
                    hand[which] = Isometry3::from_parts(
                        Translation3::from(from.translation.vector.lerp(&to.translation.vector, u)),
                        from.rotation.slerp(&to.rotation, u),
                    );
                    for (a, arm) in arms.iter_mut().enumerate() {
                        let mut sample = arm.tracker.poll(t, &hand[a], *clutch && a == which && j < n / 2);
                        if *garbage == 0 && j == n / 3 {
                            sample = Some(TrackerSample { t, pose: Isometry3::translation(f64::NAN, 0.0, 0.0), clutch: false });
                        }
                        arm.step(t, sample, &mut guard).expect("steps");
                        arm.arm.inner_mut().inner_mut().advance(dt);
                    }
                    k += 1;
                }
            }
            for arm in &arms {
                prop_assert_eq!(arm.counts.invalid_configurations_sent, 0);
                let q = arm.arm.state().position;
                prop_assert!(q.iter().all(|v| v.is_finite()));
            }
        }
    }

    #[test]
    fn the_embedded_run_holds_resyncs_and_places_the_prism() {
        let s = run(&scenario(), None, &mut ()).expect("runs");
        assert!(s.task_success, "{:?}", s.failure);
        assert_eq!(s.invalid_configurations_sent, 0);
        // The push into the table holds once, and sometimes once more on the way back up.
        let table = s
            .arm_a
            .holds
            .get("environment_collision")
            .copied()
            .unwrap_or(0);
        assert!((1..=2).contains(&table), "{:?}", s.arm_a.holds);
        assert_eq!(
            s.arm_a.holds.get("workspace"),
            Some(&1),
            "{:?}",
            s.arm_a.holds
        );
        assert!(s.arm_a.automatic_resyncs >= 2);
        assert_eq!(s.arm_a.manual_resyncs, 1);
        assert_eq!(s.arm_a.view_recouplings, 2);
        assert!(s.placement_error_mm < 20.0);
    }

    #[test]
    fn bad_scenarios_are_refused_by_key() {
        let e = format!(
            "{:#}",
            DualScenario::parse(
                &DUAL_SCENARIO.replace("scale = 1.0", "scale = -1.0"),
                "x.toml"
            )
            .unwrap_err()
        );
        assert!(e.contains("coupling.scale"), "{e}");
        let e = format!(
            "{:#}",
            DualScenario::parse(
                &DUAL_SCENARIO.replace("[guard]", "[guard]\ntypo = 1"),
                "x.toml"
            )
            .unwrap_err()
        );
        assert!(e.contains("typo"), "{e}");
        let e = format!(
            "{:#}",
            DualScenario::parse(
                &DUAL_SCENARIO.replace("tracker = \"fastrak\"", "tracker = \"vive\""),
                "x.toml"
            )
            .unwrap_err()
        );
        assert!(e.contains("vive") && e.contains("arm_a.tracker"), "{e}");
    }
}
