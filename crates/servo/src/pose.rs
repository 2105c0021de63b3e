//! The pose servo of seed 002: a wrist tracker's reading, low-passed, mapped to a TCP target by
//! the virtual coupling (Eqs. 1–2), solved by warm-started IK, approached by a coordinated,
//! braking-aware joint step that the configuration guard validates before the joint limiter
//! and watchdog send it. Refused steps brake; blocked arms hold and re-synchronise
//! automatically when the command is valid again, or manually through the clutch.

use std::collections::BTreeMap;

use gauntlet_core::{
    ArmDriver, DriverError, JointVelocityCommand, Stage, Tap, TrackerSample, pose_values,
};
use gauntlet_kinematics::{Chain, DlsIk};
use gauntlet_mapping::Coupling;
use gauntlet_safety::Supervisor;
use gauntlet_safety::guard::{
    ConfigurationGuard, Detail, HoldReason, Refusal, Verdict, braking_offset, coordinated_brake,
};
use gauntlet_signal::{Butterworth, LowPass};
use nalgebra::{Isometry3, Quaternion, SVector, Translation3, UnitQuaternion, Vector4, Vector6};
use serde::Serialize;

use crate::joint::{brake_to_rest, send_audited};

/// Gain of the joint servo toward the IK solution, 1/s.
const SERVO_GAIN: f64 = 15.0;
/// The smallest speed factor near a singularity: never 0, so motion that leaves it is possible.
const MIN_SPEED_SCALE: f64 = 0.05;

/// What the servo is doing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ServoState {
    /// Following the operator's hand.
    Following,
    /// Holding the last valid configuration, for this reason.
    Holding(HoldReason),
    /// The clutch is pressed: the hand moves, the arm does not.
    Clutched,
}

/// A servo event, as recorded on `ServoEvent(k)` (its code is its place in [`ServoEvent::ALL`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ServoEvent {
    /// A hold began.
    Hold,
    /// The command became valid again and the arm follows.
    AutomaticResync,
    /// The clutch was released: coupled anew.
    ManualResync,
    /// The clutch was pressed.
    Clutch,
    /// The camera or the scale changed: coupled anew.
    View,
}

impl ServoEvent {
    /// Every event, by code.
    pub const ALL: [ServoEvent; 5] = [
        ServoEvent::Hold,
        ServoEvent::AutomaticResync,
        ServoEvent::ManualResync,
        ServoEvent::Clutch,
        ServoEvent::View,
    ];

    /// Its name in recordings and summaries.
    pub fn name(self) -> &'static str {
        match self {
            ServoEvent::Hold => "hold",
            ServoEvent::AutomaticResync => "automatic_resync",
            ServoEvent::ManualResync => "manual_resync",
            ServoEvent::Clutch => "clutch",
            ServoEvent::View => "view",
        }
    }

    /// Its code in recordings.
    pub fn code(self) -> u8 {
        Self::ALL
            .iter()
            .position(|e| *e == self)
            .map_or(0, |i| i as u8)
    }
}

/// What one arm's servo did.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ServoCounts {
    /// Holds begun, by reason (every reason present from the start, so that counting a hold in
    /// the loop never allocates).
    pub holds: BTreeMap<&'static str, u64>,
    /// Automatic re-synchronisations (the command became valid again).
    pub automatic_resyncs: u64,
    /// Manual re-synchronisations (clutch released).
    pub manual_resyncs: u64,
    /// Couplings re-established because the operator changed camera or scale.
    pub view_recouplings: u64,
    /// Control steps spent holding (the clutch included).
    pub steps_holding: u64,
    /// Commands sent whose configuration (the limiter's reference: where the sent commands
    /// lead) collides or leaves the workspace. Must be 0.
    pub invalid_configurations_sent: u64,
    /// Commands the joint limiter changed.
    pub limiter_clamps: u64,
    /// Tracker readings refused (non-finite, or no newer than the last one).
    pub rejected_samples: u64,
    /// Control steps braked without holding: the arm was too fast for the clearance left but
    /// not blocked.
    pub slowdown_steps: u64,
}

/// How a pose servo is set up.
#[derive(Debug, Clone)]
pub struct PoseServoConfig {
    /// The robot's base in the world.
    pub base_in_world: Isometry3<f64>,
    /// Yaw of the camera the operator looks through, deg (the virtual workspace turns with it).
    pub camera_yaw_deg: f64,
    /// Displacement scale, hand → TCP.
    pub scale: f64,
    /// Teleoperation joint speed, rad/s.
    pub speed_rad_s: f64,
    /// Acceleration limits, rad/s² (the limiter's).
    pub acceleration: SVector<f64, 6>,
    /// Control period, s.
    pub dt: f64,
    /// The low-pass on the tracker's position and quaternion, designed at the loop rate.
    pub filter: Butterworth,
    /// IK iterations per control step (warm-started from the previous solution).
    pub ik_iterations: usize,
    /// Print each hold and each invalid configuration sent to stderr.
    pub trace: bool,
}

/// The proposed step: velocity to send, where it leads, the IK's remaining pose error and the
/// braking offset from there.
struct Proposal {
    velocity: SVector<f64, 6>,
    next: SVector<f64, 6>,
    error: Vector6<f64>,
    stop: SVector<f64, 6>,
}

/// One pose-teleoperated arm: coupling, IK, guard state, supervisor.
pub struct PoseServo<D> {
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
    state: ServoState,
    /// The newest valid tracker reading, as read.
    raw: Option<TrackerSample>,
    /// The IK solution of the last step (the next one starts from it).
    goal: Option<SVector<f64, 6>>,
    /// The newest reading, filtered.
    last: Option<TrackerSample>,
    arm: Supervisor<D, 6>,
    /// Low-pass on position (3) and quaternion (4) of the tracker readings.
    filter: LowPass,
    filtered: [f64; 7],
    counts: ServoCounts,
    dt: f64,
    trace: bool,
}

impl Default for ServoCounts {
    fn default() -> Self {
        Self {
            holds: HoldReason::ALL.iter().map(|r| (r.name(), 0)).collect(),
            automatic_resyncs: 0,
            manual_resyncs: 0,
            view_recouplings: 0,
            steps_holding: 0,
            invalid_configurations_sent: 0,
            limiter_clamps: 0,
            rejected_samples: 0,
            slowdown_steps: 0,
        }
    }
}

impl ServoCounts {
    /// Holds begun, all reasons together.
    pub fn total_holds(&self) -> u64 {
        self.holds.values().sum()
    }
}

impl<D: ArmDriver<6>> PoseServo<D> {
    /// Robot `index` of the guard: `chain` (base → TCP) driven through `arm`.
    pub fn new(index: usize, chain: Chain, arm: Supervisor<D, 6>, c: &PoseServoConfig) -> Self {
        let q_ref = arm.state().position;
        Self {
            index,
            chain,
            base: c.base_in_world,
            camera: UnitQuaternion::from_euler_angles(0.0, 0.0, c.camera_yaw_deg.to_radians()),
            scale: c.scale,
            coupling: None,
            version: 0,
            ik: DlsIk {
                max_iterations: c.ik_iterations,
                ..DlsIk::default()
            },
            q_ref,
            max_dq: SVector::repeat(c.speed_rad_s * c.dt),
            acceleration: c.acceleration,
            state: ServoState::Following,
            raw: None,
            goal: None,
            last: None,
            arm,
            filter: LowPass::new(&c.filter, 7),
            filtered: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            counts: ServoCounts::default(),
            dt: c.dt,
            trace: c.trace,
        }
    }

    /// What the servo did so far.
    pub fn counts(&self) -> &ServoCounts {
        &self.counts
    }

    /// What it is doing.
    pub fn state(&self) -> ServoState {
        self.state
    }

    /// The supervised arm.
    pub fn arm(&self) -> &Supervisor<D, 6> {
        &self.arm
    }

    /// The supervised arm, to advance a simulated driver.
    pub fn arm_mut(&mut self) -> &mut Supervisor<D, 6> {
        &mut self.arm
    }

    /// The coupling in force, once the first reading has arrived.
    pub fn coupling(&self) -> Option<&Coupling> {
        self.coupling.as_ref()
    }

    /// Goes up by one each time the coupling is re-established (an operator that aims through
    /// it restarts its move).
    pub fn coupling_version(&self) -> u64 {
        self.version
    }

    /// The robot's base in the world.
    pub fn base_in_world(&self) -> &Isometry3<f64> {
        &self.base
    }

    /// Time of the newest valid tracker reading (−∞ before the first).
    pub fn input_t(&self) -> f64 {
        self.raw.map_or(f64::NEG_INFINITY, |s| s.t)
    }

    /// Where the sent commands lead (the configuration the guard reasons about).
    pub fn reference(&self) -> &SVector<f64, 6> {
        &self.q_ref
    }

    /// The TCP in the robot's base frame at `q`.
    pub fn tcp_in_base(&self, q: &SVector<f64, 6>) -> Isometry3<f64> {
        self.chain.forward(q.as_slice())
    }

    /// The operator switched camera or scale: the virtual operator workspace is aligned with the
    /// new camera and the coupling re-established where the hand and the arm are now (seed 002,
    /// Sec. 4.1). Recorded as a `view` event at `t`.
    pub fn set_view(&mut self, t: f64, camera_yaw_deg: f64, scale: f64, tap: &mut impl Tap) {
        self.camera = UnitQuaternion::from_euler_angles(0.0, 0.0, camera_yaw_deg.to_radians());
        self.scale = scale;
        if let Some(s) = self.last {
            self.couple(&s.pose);
        }
        self.counts.view_recouplings += 1;
        self.event(t, ServoEvent::View, None, [camera_yaw_deg, scale], tap);
    }

    fn event(
        &self,
        t: f64,
        e: ServoEvent,
        reason: Option<HoldReason>,
        view: [f64; 2],
        tap: &mut impl Tap,
    ) {
        let reason = reason.map_or(0.0, |r| f64::from(r.code()));
        tap.record(
            Stage::ServoEvent(self.index as u8),
            t,
            &[f64::from(e.code()), reason, view[0], view[1]],
        );
    }

    fn couple(&mut self, hip: &Isometry3<f64>) {
        let tcp = self.tcp_in_base(&self.q_ref);
        self.coupling = Some(Coupling::new(&tcp, hip, &self.camera, self.scale));
        self.version += 1;
    }

    /// Low-pass a reading (position, and the quaternion kept on one hemisphere and
    /// renormalised).
    fn filter(&mut self, s: TrackerSample, first: bool) -> TrackerSample {
        let (p, mut q) = (s.pose.translation.vector, s.pose.rotation.coords);
        let f = &self.filtered;
        if q.dot(&Vector4::new(f[3], f[4], f[5], f[6])) < 0.0 {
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
    /// acceleration from the previous command.
    fn propose(
        &mut self,
        t: f64,
        r: &SVector<f64, 6>,
        target: &Isometry3<f64>,
        scale: f64,
        tap: &mut impl Tap,
    ) -> Proposal {
        let start = self.goal.unwrap_or(*r);
        let sol = self.ik.solve(&self.chain, target, &start);
        self.goal = Some(sol.q);
        let error = gauntlet_kinematics::pose_error(&self.chain.forward(sol.q.as_slice()), target);
        let (ep, er) = gauntlet_kinematics::split(&error);
        let mut ik = [0.0; 8];
        ik[..6].copy_from_slice(sol.q.as_slice());
        ik[6] = ep.norm();
        ik[7] = er.norm();
        tap.record(Stage::IkSolution(self.index as u8), t, &ik);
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
        let velocity = previous + change * f;
        let next = r + velocity * self.dt;
        Proposal {
            velocity,
            next,
            error,
            stop: braking_offset(&velocity, &self.acceleration, self.dt),
        }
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
        let stop = braking_offset(&v, &self.acceleration, self.dt);
        guard.assess(self.index, r, &step, &Vector6::zeros(), &stop) == Verdict::Valid
    }

    /// The TCP pose the coupling asks for with the reading `s` (recorded).
    fn target(
        &self,
        t: f64,
        coupling: &Coupling,
        s: &TrackerSample,
        tap: &mut impl Tap,
    ) -> Isometry3<f64> {
        let target = coupling.target(&s.pose);
        tap.record(
            Stage::PoseTarget(self.index as u8),
            t,
            &pose_values(&target),
        );
        target
    }

    /// The next step toward `target` from `r` and the guard's verdict on it (recorded), with
    /// the condition number at `r` and the speed factor it allowed: near a singularity the
    /// allowed joint step shrinks, never to zero, so motion that leaves the singularity is
    /// always possible.
    fn assessed(
        &mut self,
        t: f64,
        r: &SVector<f64, 6>,
        target: &Isometry3<f64>,
        guard: &mut ConfigurationGuard<6>,
        tap: &mut impl Tap,
    ) -> (Proposal, Verdict, f64, f64) {
        let condition = guard.condition(self.index, r);
        let scale = guard.speed_scale_for(condition).max(MIN_SPEED_SCALE);
        let p = self.propose(t, r, target, scale, tap);
        let verdict = guard.assess(self.index, r, &p.next, &p.error, &p.stop);
        self.verdict(t, &verdict, condition, tap);
        (p, verdict, condition, scale)
    }

    /// Record the guard's verdict on a step.
    fn verdict(&self, t: f64, verdict: &Verdict, condition: f64, tap: &mut impl Tap) {
        let (code, a, b, d) = match verdict {
            Verdict::Valid => (0.0, -1.0, -1.0, f64::NAN),
            Verdict::Invalid(Refusal { reason, detail }) => {
                let code = f64::from(reason.code());
                match detail {
                    Detail::Contact(c) => (code, c.a as f64, c.b as f64, c.distance),
                    _ => (code, -1.0, -1.0, f64::NAN),
                }
            }
        };
        tap.record(
            Stage::GuardVerdict(self.index as u8),
            t,
            &[code, a, b, d, condition],
        );
    }

    /// One step of bringing the arm to rest ([`brake_to_rest`]); `true` once it is commanded
    /// to rest.
    pub fn brake(
        &mut self,
        t: f64,
        guard: &mut ConfigurationGuard<6>,
        tap: &mut impl Tap,
    ) -> Result<bool, DriverError> {
        let (rest, invalid) = brake_to_rest(
            &mut self.arm,
            guard,
            self.index,
            &self.acceleration,
            self.dt,
            t,
            tap,
        )?;
        self.counts.invalid_configurations_sent += u64::from(invalid);
        Ok(rest)
    }

    /// One control step at `t` with the tracker's new reading, if one arrived.
    pub fn step(
        &mut self,
        t: f64,
        sample: Option<TrackerSample>,
        guard: &mut ConfigurationGuard<6>,
        tap: &mut impl Tap,
    ) -> Result<(), DriverError> {
        let k = self.index as u8;
        // The newest reading, held and low-passed at the loop rate (so the 120–144 Hz steps
        // of the tracker are smoothed too).
        let first = self.raw.is_none();
        if let Some(s) = sample {
            tap.record(Stage::TrackerRaw(k), s.t, &s.pose_values());
            tap.record(
                Stage::TrackerButtons(k),
                s.t,
                &[f64::from(u8::from(s.clutch))],
            );
            // A reading no newer than the last one (a link that duplicates or reorders) would
            // move the arm back along the operator's path: refused like a non-finite one.
            let newer = self.raw.is_none_or(|r| s.t > r.t);
            if s.is_finite() && newer {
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
            if sample.is_some() {
                tap.record(Stage::TrackerFiltered(k), t, &s.pose_values());
            }
            if self.coupling.is_none() {
                self.couple(&s.pose);
            }
            self.last = Some(s);
        }
        let input_t = self.raw.map_or(f64::NEG_INFINITY, |s| s.t);
        // Braking unless a valid step is found: coordinated, along the last velocity, to the
        // stop point validated with the previous step.
        let mut velocity =
            coordinated_brake(self.arm.inner().last_command(), &self.acceleration, self.dt);
        let mut validated = None;
        if let (Some(s), Some(coupling)) = (self.last, self.coupling) {
            match (self.state, s.clutch) {
                (ServoState::Clutched, true) => {}
                (ServoState::Clutched, false) => {
                    // Manual re-synchronisation: couple anew where the hand is now.
                    self.couple(&s.pose);
                    self.counts.manual_resyncs += 1;
                    self.state = ServoState::Following;
                    self.event(t, ServoEvent::ManualResync, None, [f64::NAN; 2], tap);
                }
                (_, true) => {
                    self.state = ServoState::Clutched;
                    self.event(t, ServoEvent::Clutch, None, [f64::NAN; 2], tap);
                }
                (ServoState::Holding(reason), false) => {
                    self.try_resume(t, reason, &s, &coupling, &r, guard, tap);
                }
                (ServoState::Following, false) => {
                    let target = self.target(t, &coupling, &s, tap);
                    let (p, verdict, condition, scale) = self.assessed(t, &r, &target, guard, tap);
                    match verdict {
                        Verdict::Valid => {
                            velocity = p.velocity;
                            validated = Some(p.next);
                            guard.commit(self.index, p.next);
                        }
                        // Too fast for the clearance left (the braking path would reach an
                        // obstacle or the edge) but a creep toward the target is fine: brake
                        // along the validated path without holding (a slow-down, as MoveIt
                        // Servo slows near obstacles).
                        Verdict::Invalid(Refusal {
                            reason: HoldReason::Collision(_) | HoldReason::Workspace,
                            ..
                        }) if self.creep_is_valid(&r, &p.next, guard) => {
                            self.counts.slowdown_steps += 1;
                        }
                        Verdict::Invalid(refusal) => {
                            if self.trace {
                                eprintln!(
                                    "t={t:.3} arm {} hold {}: {} (condition {condition:.1}, scale {scale:.2}, v {:?})",
                                    self.index,
                                    refusal.reason.name(),
                                    guard.describe(self.index, &refusal),
                                    self.arm.inner().last_command().as_slice()
                                );
                            }
                            if let Some(n) = self.counts.holds.get_mut(refusal.reason.name()) {
                                *n += 1;
                            }
                            self.state = ServoState::Holding(refusal.reason);
                            self.event(
                                t,
                                ServoEvent::Hold,
                                Some(refusal.reason),
                                [f64::NAN; 2],
                                tap,
                            );
                        }
                    }
                }
            }
        }
        if self.state != ServoState::Following {
            self.counts.steps_holding += 1;
        }
        let command = JointVelocityCommand {
            t,
            input_t,
            velocity,
        };
        let invalid = send_audited(&mut self.arm, guard, self.index, &command, validated, tap)?;
        if self.arm.decision().any() {
            self.counts.limiter_clamps += 1;
        }
        if invalid {
            if self.trace && self.counts.invalid_configurations_sent < 3 {
                eprintln!(
                    "t={t:.3} arm {} INVALID SENT {:?} state {:?}",
                    self.index,
                    self.arm.inner().reference().map(|q| q.as_slice().to_vec()),
                    self.state
                );
            }
            self.counts.invalid_configurations_sent += 1;
        }
        Ok(())
    }

    /// Seed 002: hold until the commanded configuration itself — the IK solution for where the
    /// operator's hand now points — is valid again (with a margin inside the workspace, so an
    /// arm held at the edge does not chatter), and so is the first step toward it.
    #[allow(clippy::too_many_arguments)]
    fn try_resume(
        &mut self,
        t: f64,
        reason: HoldReason,
        s: &TrackerSample,
        coupling: &Coupling,
        r: &SVector<f64, 6>,
        guard: &mut ConfigurationGuard<6>,
        tap: &mut impl Tap,
    ) {
        let target = self.target(t, coupling, s, tap);
        let sol = self.ik.solve(&self.chain, &target, r);
        let resume = sol.converged && guard.may_resume(self.index, r, &sol.q) && {
            // ...and so is the first step toward it, braking point included (from that
            // solution: the servo's IK starts where this one ended).
            self.goal = Some(sol.q);
            self.assessed(t, r, &target, guard, tap).1 == Verdict::Valid
        };
        if resume {
            // Automatic re-synchronisation. After a collision or workspace hold the coupling
            // is kept: the servo takes the arm from where it holds to the valid command,
            // smoothly (velocity- and acceleration-limited, every step checked). After a
            // singularity or an IK that could not follow, the coupling is re-established
            // (seed 002, Sec. 4.1), so the arm continues from where it is.
            if matches!(reason, HoldReason::Singularity | HoldReason::TrackingError) {
                self.couple(&s.pose);
            }
            self.counts.automatic_resyncs += 1;
            self.state = ServoState::Following;
            self.event(
                t,
                ServoEvent::AutomaticResync,
                Some(reason),
                [f64::NAN; 2],
                tap,
            );
        }
    }
}
