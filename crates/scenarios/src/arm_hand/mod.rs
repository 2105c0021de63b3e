//! The `arm-hand` scenario (seed 001): a Stäubli arm carrying the HIT/DLR hand in contact
//! physics, teleoperated from a SpaceMouse (TCP velocity, through the same guarded pose servo
//! as seed 002's trackers) and a CyberGlove (the hand under full teleoperation, joint to joint),
//! the hand's modes switched by the SpaceMouse's three buttons as the seed sets them: (1) full
//! teleoperation ↔ autonomous, (2) go to the selected preshape, (3) execute the parallel
//! torque/position grasp. The contact forces go back to a simulated CyberGrasp at the control
//! rate (F = J_F⁻ᵀ τ per finger). This file assembles it and runs its pipeline; the loop is the
//! runtime's.

mod assemble;
mod buttons;
mod camera;
mod config;
mod devices;
mod figures;
mod kind;
mod operator;
mod plan;
mod replay;
mod station;
mod streams;
mod summary;
mod text;

use anyhow::{Context, Result, bail};
use gauntlet_core::{ArmDriver, Stage, Tap, TrackerSample};
use gauntlet_hands::{
    CyberGraspDouble, GloveToHand, GraspParams, HandControl, HandModel, Haptics, JointMode, Mode,
    Preshape, TaskState, cybergrasp_forces, kin,
};
use gauntlet_kinematics::{Chain, DlsIk};
use gauntlet_mapping::{PuckParams, TcpTarget};
use gauntlet_physics::Scene;
use gauntlet_runtime::{Distribution, Faults, FaultyArm, Progress};
use gauntlet_safety::guard::ConfigurationGuard;
use gauntlet_safety::{ArmLimits, Supervisor};
use gauntlet_servo::{PoseServo, PoseServoConfig};
use gauntlet_signal::Butterworth;
use nalgebra::{Isometry3, SVector, Vector3};
use serde::Serialize;

pub use assemble::assemble;
use assemble::assemble_inputs;
pub use config::{
    ARM_HAND_DRAWER_SCENARIO, ARM_HAND_PINCH_SCENARIO, ARM_HAND_SCENARIO, ARM_HAND_SPHERE_SCENARIO,
    ARM_HAND_TOWER_SCENARIO, ArmHandScenario,
};
pub use kind::Kind;
pub use replay::replay;
pub use streams::{live_scene, recording_info};
pub use summary::ArmHandSummary;
use summary::summarise;
pub use text::summary_text;

/// Name of seed 001's scenario (and the kind its variants record).
pub const ARM_HAND: &str = "arm-hand";

use super::arm::{Arm, ArmDrivers, ArmSlot};
use super::{RunOptions, run_on_runtime};
use devices::DeviceFaults;
use operator::{BUTTONS, Operator, Readings, View};
use plan::waypoints;
pub(crate) use station::scene_boxes;
use station::{base_in_world, deg6, furnish, guard, tx60};

/// The arm (seed 001's RX60; the TX60 is the nearest published model).
pub const URDF: &str = include_str!("../../../../assets/robots/staubli_tx60.urdf");
/// The arm's chain: base to flange. The palm's frame is the flange's (the hand is mounted on
/// it without an adapter).
const BASE: &str = "base_link";
const TIP: &str = "tool0";

/// The commanded palm pose the IK step cannot follow closer than this: the guard holds, m.
const MAX_POSE_ERROR_M: f64 = 0.03;
/// How far the SpaceMouse's target may turn ahead of the palm, rad.
const TARGET_LEAD_RAD: f64 = 0.1;

/// The devices with fault plans: the SpaceMouse and the glove (`--fault spacemouse:…`,
/// `--fault glove:…`) and the arm (`--fault arm:…`).
pub const DEVICES: ([&str; 2], [&str; 1]) = ([devices::SPACEMOUSE, devices::GLOVE], ["arm"]);

/// One arm's servo: a simulated TX60 behind its fault plan.
pub type Servo = PoseServo<FaultyArm<Arm>>;

/// Where the operator's inputs come from.
enum Inputs {
    /// The simulated operator, its devices behind their fault plans.
    Operator(Box<Operator>, Box<DeviceFaults>),
    /// A recording: its device readings, and the commands to compare.
    Recorded(Box<replay::Recorded>),
}

/// Counts of the hand's inputs and modes.
#[derive(Debug, Clone, Default, Serialize)]
pub struct HandCounts {
    /// Button presses, per button (1, 2, 3, 4).
    pub presses: [u64; BUTTONS],
    /// Presses of buttons 2 and 3 under full teleoperation (the seed's buttons act in the
    /// autonomous mode only): ignored.
    pub ignored_presses: u64,
    /// Glove readings refused (non-finite): the hand kept its last reference.
    pub rejected_glove: u64,
    /// SpaceMouse readings refused (non-finite): the arm's target stood still.
    pub rejected_puck: u64,
    /// Control steps under full teleoperation whose newest glove reading was older than the
    /// watchdog: the hand held its reference.
    pub stale_glove_steps: u64,
    /// Control steps whose newest SpaceMouse reading was older than the watchdog: the arm's
    /// target stood still (a silent SpaceMouse does not go on moving the arm).
    pub stale_puck_steps: u64,
    /// Control steps the SpaceMouse's target had run too far ahead of the palm and was pulled
    /// back to it (the arm slowed near a singularity, or held).
    pub leashed_steps: u64,
}

/// The arm, the hand in its scene, the devices' pipeline and the operator.
pub struct ArmHand {
    servo: Servo,
    guard: ConfigurationGuard<6>,
    chain: Chain,
    scene: Scene,
    control: HandControl,
    map: GloveToHand,
    /// The hand's preshapes, and the one selected (button 4 selects the next).
    preshapes: Vec<Preshape>,
    selected: usize,
    puck: PuckParams,
    target: TcpTarget,
    inputs: Inputs,
    pending: Readings,
    haptics: CyberGraspDouble,
    /// Scratch, per degree of freedom.
    follow: Vec<f64>,
    grav: Vec<f64>,
    torque: Vec<f64>,
    buttons: [bool; BUTTONS],
    axes: [f64; 6],
    glove_t: f64,
    /// When the SpaceMouse last reported, s.
    puck_t: Option<f64>,
    /// A device that is gone, named: the run stops at the next control step.
    lost: Option<String>,
    /// Which camera the operator is shown (seed 001's rule), and the last one recorded.
    camera: camera::CameraRule,
    shown: Option<camera::View>,
    counts: HandCounts,
    /// Every preshape and grasp result: (t, what, success, message).
    results: Vec<(f64, &'static str, bool, String)>,
    /// Actuator torques of the closing joints while the object is held off the table, per mode
    /// (autonomous, full teleoperation): for their standard deviation.
    hold: [Vec<summary::Moments>; 2],
    switched: Vec<(String, f64)>,
    peak_haptic: [f64; 5],
    /// The fingertip mapping's tip distances (None: joint to joint).
    tip_errors: Option<summary::TipErrors>,
    physics_us: Distribution,
    /// Scratch: the hand's state as recorded.
    state: Vec<f64>,
    plan: Vec<&'static str>,
    dt: f64,
    watchdog_s: f64,
    time_limit_s: f64,
    /// Where each object should end (its centre).
    goals: Vec<Vector3<f64>>,
    /// The objects, and what each is to stand on.
    objects: Vec<gauntlet_physics::ObjectSpec>,
    supports: Vec<Support>,
    /// The farthest the drawer was drawn, m.
    drawn_max_m: f64,
    /// The drawer's tray in the guard.
    tray: station::TrayInGuard,
}

/// What an object is to stand on when it is set down.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Support {
    /// The table.
    Table,
    /// A tower's block below it.
    Object(usize),
    /// The drawer's tray.
    Tray,
}

impl ArmHand {
    /// The palm in the world from the arm's measured joints.
    fn palm(&self) -> Isometry3<f64> {
        let q = self.servo.arm().state().position;
        self.servo.base_in_world() * self.chain.forward(q.as_slice())
    }

    /// Height of the top of what object `k` is to stand on: the table (0), the drawer's floor,
    /// or, in a tower, the block below as it stands now, m.
    fn support_top(&self, k: usize) -> f64 {
        match self.supports.get(k).copied().unwrap_or(Support::Table) {
            Support::Table => 0.0,
            Support::Object(below) => {
                let at = self
                    .scene
                    .object_pose(below)
                    .map_or(0.0, |p| p.translation.z);
                let o = &self.objects[below];
                at + o.shape.stack_height().unwrap_or(0.0) - o.shape.rest_height()
            }
            Support::Tray => self.scene.drawer().map_or(0.0, |d| d.2.translation.z),
        }
    }

    /// The object the operator works on (a replay: the first).
    fn focus(&self) -> usize {
        match &self.inputs {
            Inputs::Operator(op, _) => op.focus,
            Inputs::Recorded(_) => 0,
        }
    }

    fn view(&self) -> View {
        let focus = self.focus();
        let support_top = self.support_top(focus);
        View {
            palm: self.palm(),
            object: self
                .scene
                .object_pose(focus)
                .map_or(Vector3::zeros(), |p| p.translation.vector),
            support_top,
            drawer_opening: self.scene.drawer().map_or(0.0, |d| d.1),
            mode: self.control.mode(),
            torque_joints: self.control.torque_joints(),
            closing: self.preshape().closing_dofs(),
            selected: self.selected,
        }
    }

    fn hand_step(&mut self, t: f64, tap: &mut impl Tap) {
        let (model, scene) = (self.control.model(), &self.scene);
        kin::gravity_torques(
            model,
            scene.angles(),
            &scene.gravity_in_palm(),
            &mut self.grav,
        );
        let state = self.control.step(
            scene.angles(),
            scene.velocities(),
            scene.tau_ext(),
            &self.grav,
            &mut self.torque,
        );
        if let Some(TaskState::Done { success, message }) = state {
            let what = if self.control.mode() == Mode::Grasp {
                "grasp"
            } else {
                "preshape"
            };
            if what == "grasp"
                && let Some(at) = self.control.switched_at()
            {
                let names = &self.control.model().dof_names;
                self.switched = at
                    .iter()
                    .enumerate()
                    .filter_map(|(d, s)| s.map(|s| (names[d].clone(), s)))
                    .collect();
            }
            self.results.push((t, what, success, message));
        }
        tap.record(Stage::HandCommand(0), t, &self.torque);
        self.state.clear();
        self.state.push(f64::from(self.control.mode() as u8));
        match self.control.joint_modes() {
            Some(modes) => self.state.extend(
                modes
                    .iter()
                    .map(|j| f64::from(u8::from(*j == JointMode::Torque))),
            ),
            None => self.state.extend(self.torque.iter().map(|_| 0.0)),
        }
        tap.record(Stage::HandMode(0), t, &self.state);
        // Force feedback at the control rate: the contact torques as fingertip forces.
        let forces = cybergrasp_forces(self.control.model(), scene.angles(), scene.tau_ext());
        // The double only records; it cannot fail.
        let _ = self.haptics.send(t, &forces);
        let rendered = self.haptics.received.last().map_or([0.0; 5], |r| r.1);
        for (p, f) in self.peak_haptic.iter_mut().zip(rendered) {
            *p = p.max(f);
        }
        tap.record(Stage::HapticForces(0), t, &rendered);
    }
}

impl ArmHand {
    /// One control step: the devices' readings, the hand, the arm.
    fn teleoperate(&mut self, t: f64, tap: &mut impl Tap) -> Result<(), String> {
        if let Some(why) = self.lost.take() {
            return Err(why);
        }
        if let Some(g) = self.pending.glove.take() {
            tap.record(Stage::GloveAngles(0), t, &g);
            match self.map.apply(&g, &mut self.follow) {
                Ok(()) => {
                    self.glove_t = t;
                    if let (Some(sum), Some(e)) = (&mut self.tip_errors, self.map.tip_errors()) {
                        sum.add(e.iter().fold(0.0, |a, b| a.max(*b)));
                    }
                    self.control
                        .set_follow(&self.follow)
                        .map_err(|e| format!("glove → hand map: {e}"))?;
                }
                Err(_) => self.counts.rejected_glove += 1,
            }
        }
        if self.control.mode() == Mode::Teleoperation && t - self.glove_t > self.watchdog_s {
            // No fresh glove reading: the reference stays where it was.
            self.counts.stale_glove_steps += 1;
        }
        if let Some((axes, buttons)) = self.pending.puck.take() {
            self.puck_t = Some(t);
            tap.record(Stage::SpaceMouseAxes, t, &axes);
            tap.record(
                Stage::SpaceMouseButtons,
                t,
                &buttons.map(|b| f64::from(u8::from(b))),
            );
            if axes.iter().all(|a| a.is_finite()) {
                self.axes = axes;
                self.on_buttons(t, buttons);
            } else {
                // A corrupted report: neither its axes nor its buttons are believed.
                self.counts.rejected_puck += 1;
                self.axes = [0.0; 6];
            }
        }
        if self.puck_t.is_some_and(|at| t - at > self.watchdog_s) {
            // No fresh SpaceMouse reading: the target stands still.
            self.counts.stale_puck_steps += 1;
            self.axes = [0.0; 6];
        }
        self.hand_step(t, tap);
        // The puck's twist moves the TCP target; the servo follows it as it follows a tracker.
        let twist = self.puck.twist(&self.axes).unwrap_or([0.0; 6]);
        let glove_drives = self.control.mode() == Mode::Teleoperation;
        let view = self.camera.update(
            twist.iter().any(|v| *v != 0.0),
            glove_drives.then_some(&self.follow[..]),
        );
        if self.shown != Some(view) {
            self.shown = Some(view);
            tap.record(
                Stage::Camera(0),
                t,
                &[f64::from(u8::from(view == camera::View::HandEye))],
            );
        }
        self.target.step(&twist, self.dt);
        // The target leads the arm by at most half the pose error the guard holds at: a
        // slowed or held arm is not left behind by a SpaceMouse still deflected.
        if self
            .target
            .leash(&self.palm(), 0.5 * MAX_POSE_ERROR_M, TARGET_LEAD_RAD)
        {
            self.counts.leashed_steps += 1;
        }
        let pose = self.target.pose();
        let sample = TrackerSample {
            t,
            pose,
            clutch: false,
        };
        self.servo
            .step(t, Some(sample), &mut self.guard, tap)
            .map_err(|e| format!("the arm refused a command: {e}"))
    }

    /// The hand holds what it has (a grasp goes on regulating); the arm brakes.
    fn brake(&mut self, t: f64, tap: &mut impl Tap) -> Result<bool, String> {
        self.hand_step(t, tap);
        self.servo
            .brake(t, &mut self.guard, tap)
            .map_err(|e| format!("the arm refused a command: {e}"))
    }

    /// A replay: this step's commands against the recorded ones.
    fn compare(&mut self, t: f64) {
        if let Inputs::Recorded(r) = &mut self.inputs {
            let arm = self.servo.arm().inner().last_command();
            r.compare(t, arm.as_slice(), &self.torque);
        }
    }
}

impl gauntlet_runtime::Scenario for ArmHand {
    fn period_s(&self) -> f64 {
        self.dt
    }

    fn time_limit_s(&self) -> f64 {
        self.time_limit_s
    }

    fn plan(&self) -> Vec<&'static str> {
        self.plan.clone()
    }

    fn world(&mut self, t: f64, _tap: &mut impl Tap) {
        let view = self.view();
        self.pending = match &mut self.inputs {
            Inputs::Operator(op, faults) => match faults.apply(t, {
                op.see_hand(self.scene.angles());
                op.advance(t, &view)
            }) {
                Ok(r) => r,
                Err(e) => {
                    self.lost.get_or_insert_with(|| e.to_string());
                    Readings::default()
                }
            },
            Inputs::Recorded(r) => r.readings_at(t),
        };
    }

    fn control(&mut self, t: f64, tap: &mut impl Tap) -> Result<(), String> {
        let out = match &self.inputs {
            // The recorded run failed here (and sent nothing): so does its replay.
            Inputs::Recorded(r) if r.failed_at(t) => {
                return Err("the recorded run failed at this step".into());
            }
            // The recorded run was braking from here on: so is its replay.
            Inputs::Recorded(r) if r.halted_by(t) => self.brake(t, tap).map(drop),
            _ => self.teleoperate(t, tap),
        };
        self.compare(t);
        out
    }

    fn halt(&mut self, t: f64, tap: &mut impl Tap) -> Result<bool, String> {
        let rest = self.brake(t, tap);
        self.compare(t);
        rest
    }

    fn physics(&mut self, t: f64, tap: &mut impl Tap) {
        self.servo
            .arm_mut()
            .inner_mut()
            .inner_mut()
            .advance(self.dt);
        let arm = self.servo.arm().state();
        tap.record(Stage::JointStates(0), t, arm.values(&mut [0.0; 12]));
        let palm = self.palm();
        let began = std::time::Instant::now();
        self.scene.step(&palm, &self.torque);
        self.physics_us.add(began.elapsed().as_secs_f64() * 1e6, t);
        let sc = &self.scene;
        let n = sc.angles().len();
        self.state.clear();
        self.state.extend_from_slice(sc.angles());
        self.state.extend_from_slice(sc.velocities());
        self.state.extend_from_slice(sc.tau_ext());
        tap.record(Stage::HandState(0), t, &self.state);
        let drawer = sc.drawer().map(|(_, opening, tray)| {
            self.drawn_max_m = self.drawn_max_m.max(opening);
            tray
        });
        if let Some(tray) = drawer {
            self.tray
                .follow(&mut self.guard, &tray, sc.steps(), arm.position.as_slice());
        }
        // The objects' poses, then the drawer's tray's.
        let poses = (0..self.goals.len()).filter_map(|k| sc.object_pose(k));
        for (k, p) in poses.chain(drawer).enumerate() {
            let (v, q) = (p.translation.vector, p.rotation);
            tap.record(
                Stage::ObjectPose(k as u8),
                t,
                &[v.x, v.y, v.z, q.i, q.j, q.k, q.w],
            );
        }
        // The torques of a hold: closing joints, the object off the table in the hand, held
        // still (the operator keeping the arm still; a replay has no operator and no figure).
        let keeping = matches!(&self.inputs, Inputs::Operator(op, _) if op.keeping());
        let held = keeping && sc.object_events(self.focus()).is_some_and(|e| e.held);
        let k = match self.control.mode() {
            Mode::Grasp => Some(0),
            Mode::Teleoperation => Some(1),
            _ => None,
        };
        if let (true, Some(k)) = (held, k) {
            for d in 0..n {
                if self.preshape().closing_sign(d) != 0.0 {
                    self.hold[k][d].add(self.torque[d]);
                }
            }
        }
    }

    fn input_age(&self, t: f64) -> Option<f64> {
        // The newest SpaceMouse reading (the servo's own input, the TCP target, is made every
        // step from it).
        self.puck_t.map(|p| t - p)
    }

    fn plan_step(&self) -> usize {
        match &self.inputs {
            Inputs::Operator(op, _) => op.at,
            Inputs::Recorded(_) => 0,
        }
    }

    fn finished(&self) -> bool {
        match &self.inputs {
            Inputs::Operator(op, _) => op.finished_at.is_some(),
            Inputs::Recorded(r) => r.done(),
        }
    }
}

/// Run the arm-hand scenario from `text` (named `origin` in errors).
pub fn run(
    text: &str,
    origin: &str,
    opts: RunOptions,
    progress: &mut dyn Progress,
) -> Result<ArmHandSummary> {
    let s = ArmHandScenario::parse(text, origin)?;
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
    Ok(ArmHandSummary {
        recording: out.recording,
        recording_error: out.recording_error,
        ..out.summary
    })
}

#[cfg(test)]
mod tests;
