//! What an arm-hand run measured, from the scenario's state and the runtime's figures.

use gauntlet_physics::{ObjectEvents, Shape};
use gauntlet_runtime::{Percentiles, RecordingSummary, RunStats};
use gauntlet_servo::ServoCounts;
use nalgebra::{Isometry3, Point3, Vector3};
use serde::Serialize;

use super::config::{TaskKind, Teleoperation};
use super::{ArmHand, ArmHandScenario, HandCounts, Inputs};

/// What an arm-hand run measured.
#[derive(Debug, Clone, Serialize)]
pub struct ArmHandSummary {
    /// Scenario name.
    pub scenario: String,
    /// Simulation seed.
    pub seed: u64,
    /// The object ended upright within tolerance of the mark, released, nothing dropped,
    /// nothing invalid sent.
    pub task_success: bool,
    /// Why not, if not.
    pub failure: Option<String>,
    /// The run was stopped on request (Ctrl-C).
    pub interrupted: bool,
    /// A run stopped early: when the arm began to be braked, s.
    pub halt_started_s: Option<f64>,
    /// A run stopped early: how long the arm took to come to rest, s.
    pub halted_in_s: Option<f64>,
    /// Simulated time until the operator finished, s.
    pub task_time_s: f64,
    /// Distance from the object to the mark, mm (a tower: the farthest block's from the
    /// tower's axis).
    pub placement_error_mm: f64,
    /// The object's tilt from upright, deg (a tower: the most tilted block's).
    pub tilt_deg: f64,
    /// A tower: blocks stacked in order from the bottom, and how many there are.
    pub blocks_stacked: Option<[usize; 2]>,
    /// The drawer (seed 001 Sec. V-A): how far it was drawn, how far open it was left, whether
    /// the object lies in its tray.
    pub drawer: Option<DrawerOutcome>,
    /// Where each object's centre ended (world, m).
    pub objects_at_m: Vec<[f64; 3]>,
    /// Times the object fell from the hand (a tower: any block).
    pub drops: u32,
    /// Times it slipped in the hand (moved more than 5 mm relative to the palm while held).
    pub slips: u32,
    /// Longest hold, s.
    pub longest_hold_s: f64,
    /// Every preshape and grasp the hand finished: time (s), which, success, what happened.
    pub hand_results: Vec<(f64, String, bool, String)>,
    /// When each joint of the grasp switched from position to torque control, s after the
    /// grasp began (seed 001 Fig. 11).
    pub switched_to_torque: Vec<(String, f64)>,
    /// Standard deviation of the closing joints' actuator torques while the object was held
    /// still aloft under the autonomous grasp (the task's `hold_s`), mean over the joints, N·m
    /// (None: not held so).
    pub hold_torque_std_auto_nm: Option<f64>,
    /// The same under full teleoperation (None: not held so).
    pub hold_torque_std_teleop_nm: Option<f64>,
    /// Full teleoperation's glove → hand mapping: `joint` or `fingertip`.
    pub teleoperation: String,
    /// Under the fingertip mapping: how far the robot's fingertips ended from their targets
    /// over the glove readings, mm (None: the joint mapping).
    pub fingertip_error_mm: Option<TipErrors>,
    /// Largest force rendered on each finger of the CyberGrasp (thumb … little), N.
    pub peak_haptic_n: [f64; 5],
    /// Force-feedback commands sent (one per control step).
    pub haptic_commands: usize,
    /// The hand's inputs and modes.
    pub hand: HandCounts,
    /// The arm's supervision.
    pub arm: ServoCounts,
    /// Commands sent in collision or outside the workspace. Must be 0.
    pub invalid_configurations_sent: u64,
    /// Commands the watchdog replaced by a stop.
    pub stale_commands: u64,
    /// Wall-clock time of one control step (devices, hand control, force feedback, servo with
    /// IK, guard and supervisor), µs.
    pub control_step_us: Percentiles,
    /// Wall-clock time of one physics step of the hand and the object, µs.
    pub physics_step_us: Percentiles,
    /// Age of the newest SpaceMouse input when the command leaves, plus the step, ms.
    pub sample_to_command_latency_ms: Option<Percentiles>,
    /// Control steps simulated.
    pub steps: u64,
    /// Wall-clock duration, s.
    pub wall_time_s: f64,
    /// Control steps that ended after the next was due (real-time runs only).
    pub deadline_misses: u64,
    /// Wall-clock time of handing one step's records to the recorder, µs.
    pub recording_handoff_us: Option<Percentiles>,
    /// The recording, if the run was recorded.
    pub recording: Option<RecordingSummary>,
    /// The recording could not be completed: why.
    pub recording_error: Option<String>,
}

/// What became of the drawer.
#[derive(Debug, Clone, Serialize)]
pub struct DrawerOutcome {
    /// The farthest it was drawn, mm.
    pub drawn_max_mm: f64,
    /// How far open it was at the end, mm.
    pub open_at_end_mm: f64,
    /// The object lies inside its tray, on the floor.
    pub object_in_tray: bool,
    /// The nearest the arm's links came to the moving tray (the guard checks them against it
    /// where the physics has it), mm, and which link and which part of the tray.
    pub arm_clearance_mm: Option<f64>,
    /// Those two, named ("arm/link_5", "tray front wall").
    pub arm_nearest: Option<[String; 2]>,
}

/// A drawer left open less than this is closed, m.
const CLOSED_M: f64 = 0.005;

/// Where an object ended against where it should.
#[derive(Debug, Clone, Copy, Default)]
struct Placement {
    /// Its centre, world.
    at: Vector3<f64>,
    /// Horizontal distance from the goal, mm.
    off_mm: f64,
    /// Height above (+) or below where it should stand (on the table, or on the block below
    /// as that one ended), mm.
    rise_mm: f64,
    /// Tilt from upright, deg.
    tilt_deg: f64,
}

impl Placement {
    /// In place: within `tolerance_m` of its goal's vertical axis, standing on its support
    /// (within 5 mm), upright (within 10 deg).
    fn stacked(&self, tolerance_m: f64) -> bool {
        self.off_mm <= tolerance_m * 1e3 && self.rise_mm.abs() <= 5.0 && self.tilt_deg <= 10.0
    }
}

/// Every object's placement (in a drawer: against its place in the tray as the tray ended).
fn placements(s: &ArmHandScenario, a: &ArmHand) -> Vec<Placement> {
    a.goals
        .iter()
        .enumerate()
        .map(|(k, goal)| {
            let pose = a.scene.object_pose(k).unwrap_or_else(Isometry3::identity);
            let rest = a.objects[k].shape.rest_height();
            let goal = match (a.scene.drawer(), s.task.place_in_tray_m) {
                (Some((_, _, tray)), Some([px, py])) => {
                    tray.transform_point(&Point3::new(px, py, rest)).coords
                }
                _ => *goal,
            };
            let off = pose.translation.vector - goal;
            // Where it should stand: on the table, or on its support as that one ended.
            let base = a.support_top(k);
            Placement {
                at: pose.translation.vector,
                off_mm: off.xy().norm() * 1e3,
                rise_mm: (pose.translation.z - base - rest) * 1e3,
                // A ball has no upright.
                tilt_deg: match a.objects[k].shape {
                    Shape::Ball { .. } => 0.0,
                    _ => gauntlet_physics::tilt_deg(&pose),
                },
            }
        })
        .collect()
}

/// The fingertip mapping's remaining tip distances.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct TipErrors {
    /// Glove readings mapped.
    pub readings: u64,
    /// Mean over the readings of the worst finger's distance, mm.
    pub mean_mm: f64,
    /// The largest, mm.
    pub max_mm: f64,
}

impl TipErrors {
    /// Count one reading whose worst finger is `worst_m` from its target.
    pub(super) fn add(&mut self, worst_m: f64) {
        self.readings += 1;
        let mm = worst_m * 1e3;
        self.mean_mm += (mm - self.mean_mm) / self.readings as f64;
        self.max_mm = self.max_mm.max(mm);
    }
}

/// A running mean and variance (Welford's): a hold of any length in constant memory, nothing
/// allocated on the control step.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Moments {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Moments {
    /// One more value.
    pub(super) fn add(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }

    /// The population standard deviation, with two values or more.
    fn std(&self) -> Option<f64> {
        (self.n > 1).then(|| (self.m2 / self.n as f64).sqrt())
    }
}

/// The mean over the joints of each one's standard deviation (None: no joint has two values).
fn std_mean(per_joint: &[Moments]) -> Option<f64> {
    let stds: Vec<f64> = per_joint.iter().filter_map(Moments::std).collect();
    (!stds.is_empty()).then(|| stds.iter().sum::<f64>() / stds.len() as f64)
}

pub(super) fn summarise(
    s: &ArmHandScenario,
    a: &ArmHand,
    seed: u64,
    run: &RunStats,
) -> ArmHandSummary {
    let placed = placements(s, a);
    // The pick-place's object, or the tower's worst-placed block.
    let worst = placed
        .iter()
        .copied()
        .reduce(|w, p| if p.off_mm > w.off_mm { p } else { w })
        .unwrap_or_default();
    let (placement_error_mm, tilt_deg) = (
        worst.off_mm,
        placed.iter().fold(0.0, |m: f64, p| m.max(p.tilt_deg)),
    );
    let mut events = ObjectEvents::default();
    for k in 0..a.goals.len() {
        let e = a.scene.object_events(k).unwrap_or_default();
        events.drops += e.drops;
        events.slips += e.slips;
        events.held |= e.held;
        events.longest_hold_s = events.longest_hold_s.max(e.longest_hold_s);
    }
    let tower = (s.task.kind == TaskKind::Tower).then(|| {
        let stacked = placed
            .iter()
            .take_while(|p| p.stacked(s.task.place_tolerance_m))
            .count();
        [stacked, placed.len()]
    });
    let drawer = a.scene.drawer().map(|(spec, opening, tray)| {
        let inside = (0..a.goals.len()).all(|k| {
            let at = a.scene.object_pose(k).map(|p| p.translation.vector);
            let rest = a.objects[k].shape.rest_height();
            at.is_some_and(|p| spec.holds(&tray, &p, rest))
        });
        let checker = a.guard.checker();
        DrawerOutcome {
            drawn_max_mm: a.drawn_max_m * 1e3,
            open_at_end_mm: opening * 1e3,
            object_in_tray: inside,
            arm_clearance_mm: a.tray.nearest.map(|c| c.0 * 1e3),
            arm_nearest: a
                .tray
                .nearest
                .map(|(_, x, y)| [x, y].map(|b| checker.body_name(b).to_owned())),
        }
    });
    let counts = a.servo.counts().clone();
    let invalid = counts.invalid_configurations_sent;
    let finished_at = match &a.inputs {
        Inputs::Operator(op, _) => op.finished_at,
        Inputs::Recorded(_) => Some(run.end_s),
    };
    let step_name = match &a.inputs {
        Inputs::Operator(op, _) => op.step_name(),
        Inputs::Recorded(_) => "replay",
    };
    let failure = if let Some(f) = &run.failure {
        Some(f.clone())
    } else if run.interrupted {
        Some(format!("stopped on request at t = {:.3} s", run.end_s))
    } else if finished_at.is_none() && events.longest_hold_s < 0.5 {
        let p = worst.at;
        Some(format!(
            "the hand never took the object (it lies at {:.3}, {:.3}, {:.3}); time limit {} s reached at `{step_name}`",
            p.x, p.y, p.z, s.time_limit_s
        ))
    } else if finished_at.is_none() {
        Some(format!(
            "time limit {} s reached at `{step_name}`",
            s.time_limit_s
        ))
    } else if invalid > 0 {
        Some(format!("{invalid} invalid configurations were sent"))
    } else if events.drops > 0 {
        Some(format!("the object was dropped {} times", events.drops))
    } else if events.held {
        Some("the object is still in the hand".into())
    } else if let Some([stacked, of]) = tower.filter(|[k, n]| k < n) {
        let p = placed[stacked];
        Some(format!(
            "{stacked} of {of} blocks stacked: block {} rests {:.1} mm off the tower's axis, {:.1} mm from its height, {:.0} deg from upright",
            stacked + 1,
            p.off_mm,
            p.rise_mm,
            p.tilt_deg
        ))
    } else if let Some(d) = drawer.as_ref().filter(|d| !d.object_in_tray) {
        let p = worst.at;
        Some(format!(
            "the object is not in the drawer (it lies at {:.3}, {:.3}, {:.3}; the drawer drawn {:.0} mm at most)",
            p.x, p.y, p.z, d.drawn_max_mm
        ))
    } else if let Some(d) = drawer
        .as_ref()
        .filter(|d| d.open_at_end_mm > CLOSED_M * 1e3)
    {
        Some(format!(
            "the drawer was left {:.1} mm open",
            d.open_at_end_mm
        ))
    } else if drawer.is_some() {
        // In the tray and the tray closed: the ball rolls where the tray's moves take it.
        None
    } else if placement_error_mm > s.task.place_tolerance_m * 1e3 {
        Some(format!(
            "the object rests {placement_error_mm:.1} mm from the mark (tolerance {:.0} mm)",
            s.task.place_tolerance_m * 1e3
        ))
    } else if tilt_deg > 10.0 {
        Some(format!(
            "the object fell over ({tilt_deg:.0} deg from upright)"
        ))
    } else {
        None
    };
    ArmHandSummary {
        scenario: s.name.clone(),
        seed,
        task_success: failure.is_none(),
        failure,
        interrupted: run.interrupted,
        halt_started_s: run.halt_started_s,
        halted_in_s: run.halted_in_s,
        task_time_s: finished_at.unwrap_or(run.end_s),
        placement_error_mm,
        tilt_deg,
        blocks_stacked: tower,
        drawer,
        objects_at_m: placed.iter().map(|p| [p.at.x, p.at.y, p.at.z]).collect(),
        drops: events.drops,
        slips: events.slips,
        longest_hold_s: events.longest_hold_s,
        hand_results: a
            .results
            .iter()
            .map(|(t, w, ok, m)| (*t, (*w).to_owned(), *ok, m.clone()))
            .collect(),
        switched_to_torque: a.switched.clone(),
        hold_torque_std_auto_nm: std_mean(&a.hold[0]),
        hold_torque_std_teleop_nm: std_mean(&a.hold[1]),
        teleoperation: match s.hand.teleoperation {
            Teleoperation::Joint => "joint",
            Teleoperation::Fingertip => "fingertip",
        }
        .into(),
        fingertip_error_mm: a.tip_errors,
        peak_haptic_n: a.peak_haptic,
        haptic_commands: a.haptics.received.len(),
        hand: a.counts.clone(),
        arm: counts,
        invalid_configurations_sent: invalid,
        stale_commands: a.servo.arm().stale_commands(),
        control_step_us: run.control_step_us,
        physics_step_us: a.physics_us.percentiles(),
        sample_to_command_latency_ms: run.sample_to_command_latency_ms,
        steps: run.steps,
        wall_time_s: run.wall_time_s,
        deadline_misses: run.deadline_misses,
        recording_handoff_us: run.recording_handoff_us,
        recording: None,
        recording_error: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn running_moments_agree_with_the_two_pass_standard_deviation() {
        let v = [0.11, 0.13, 0.12, 0.2, 0.09, 0.15];
        let mut m = Moments::default();
        v.iter().for_each(|x| m.add(*x));
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let two_pass = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt();
        assert!((m.std().expect("six values") - two_pass).abs() < 1e-15);
        let mut one = Moments::default();
        one.add(1.0);
        assert_eq!(std_mean(&[one, Moments::default()]), None);
    }
}
