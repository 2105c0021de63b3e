//! The `glove-fuzzy-ur3e` scenario's streams, its run on the runtime, and its summary.

use anyhow::{Context, Result};
use gauntlet_core::{GLOVE_CHANNELS, Hand, Stage, channel_name};
use gauntlet_kinematics::Chain;
use gauntlet_mapping::{Fuzzy, JointVelocityController, Piecewise};
use gauntlet_record::{JointField, Links, RecordingInfo, StreamKind, StreamSpec, topic};
use gauntlet_runtime::{Percentiles, Progress, RecordingSummary, RunStats};
use gauntlet_safety::SupervisorStats;
use gauntlet_servo::GuardCounts;
use nalgebra::Point3;
use serde::Serialize;

use super::{Glove, assemble, deg};
use crate::config::{ControllerKind, Loaded};
use crate::{RunOptions, run_on_runtime};

/// What a run measured.
#[derive(Debug, Clone, Serialize)]
pub struct GloveSummary {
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
    /// The run was stopped on request (Ctrl-C); the arms were brought to rest first.
    pub interrupted: bool,
    /// A run stopped early: when the arms began to be braked to rest, s (replay brakes there
    /// too).
    pub halt_started_s: Option<f64>,
    /// A run stopped early: how long the arms took to come to rest, s.
    pub halted_in_s: Option<f64>,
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
    /// Control steps that ended after the next was due (real-time runs only).
    pub deadline_misses: u64,
    /// Wall-clock time of handing one iteration's records to the recorder thread, µs (after
    /// the command has been sent; recorded runs only).
    pub recording_handoff_us: Option<Percentiles>,
    /// The recording, if the run was recorded.
    pub recording: Option<RecordingSummary>,
    /// The recording could not be completed (a full disk): why. What was written before is
    /// readable.
    pub recording_error: Option<String>,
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

/// The streams a run of this scenario records, on the topics seed 000's tools read.
pub fn streams(chain: &Chain) -> Vec<StreamSpec> {
    let joints = chain.joint_names().to_vec();
    let glove: Vec<String> = (0..GLOVE_CHANNELS).map(channel_name).collect();
    let kind = |names: &[String], field| StreamKind::Joints {
        names: names.to_vec(),
        field,
        links: None,
    };
    let mut out = Vec::new();
    for (hand, side) in [(Hand::Left, "left"), (Hand::Right, "right")] {
        for (stage, what) in [
            (Stage::GloveRaw(hand), "raw"),
            (Stage::GloveFiltered(hand), "filtered"),
            (Stage::Normalised(hand), "normalised"),
        ] {
            out.push(StreamSpec::new(
                stage,
                format!("/glove/{side}/{what}"),
                kind(&glove, JointField::Position),
            ));
        }
    }
    out.extend([
        StreamSpec::new(
            Stage::ControllerOutput,
            "/arm/controller_output",
            kind(&joints, JointField::Velocity),
        ),
        StreamSpec::new(
            Stage::SupervisorDecision(0),
            "/arm/supervisor",
            StreamKind::Decision {
                names: joints.clone(),
            },
        ),
        StreamSpec::new(
            Stage::Command(0),
            "/arm/command",
            kind(&joints, JointField::Velocity),
        ),
        StreamSpec::new(
            Stage::Gripper,
            "/gripper",
            kind(&["closure".into(), "holding".into()], JointField::Position),
        ),
        StreamSpec::new(
            Stage::JointStates(0),
            topic::JOINT_STATES,
            StreamKind::Joints {
                names: joints,
                field: JointField::PositionVelocity,
                links: Some(Links {
                    chain: chain.clone(),
                    prefix: String::new(),
                    base_in_world: None,
                }),
            },
        ),
        StreamSpec::new(
            Stage::ObjectPosition,
            topic::TF,
            StreamKind::Point {
                parent: "base_link".into(),
                child: "object".into(),
            },
        ),
    ]);
    out
}

/// The metadata a recording of this run stores, enough to rebuild the pipeline for a replay,
/// and its streams.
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
        ("controller", kind.name().to_owned()),
        ("seed", seed.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();
    Ok(RecordingInfo {
        metadata,
        streams: streams(&chain),
        latched: vec![(topic::ROBOT_DESCRIPTION.into(), loaded.urdf.0.clone())],
    })
}

/// Run the scenario to completion and summarise.
pub fn run(loaded: &Loaded, opts: RunOptions, progress: &mut dyn Progress) -> Result<GloveSummary> {
    let kind = opts.controller.unwrap_or(loaded.scenario.controller);
    match kind {
        ControllerKind::Fuzzy => {
            let c = Fuzzy::from_fll(&loaded.fll.0, &loaded.fll.1)?;
            run_with(loaded, kind, c, &opts, progress)
        }
        ControllerKind::Piecewise => run_with(loaded, kind, Piecewise, &opts, progress),
    }
}

fn run_with<C: JointVelocityController>(
    loaded: &Loaded,
    kind: ControllerKind,
    controller: C,
    opts: &RunOptions,
    progress: &mut dyn Progress,
) -> Result<GloveSummary> {
    let name = controller.name();
    let seed = opts.seed.unwrap_or(loaded.scenario.seed);
    let mut a = assemble(loaded, controller, seed, &opts.faults, &opts.arms)?;
    let scene = || {
        let chain = Chain::from_urdf(&loaded.urdf.0, "base_link", "tcp")
            .with_context(|| format!("robot description {}", loaded.urdf.1))?;
        let at =
            |pose: [f64; 6]| Point3::from(chain.forward(deg(pose).as_slice()).translation.vector);
        let t = &loaded.scenario.task;
        Ok(gauntlet_view::live::Scene::single(
            &loaded.urdf.0,
            at(t.grasp_deg),
            at(t.place_deg),
        ))
    };
    let info = recording_info(loaded, kind, seed)?;
    let out = run_on_runtime(&mut a, opts, info, scene, progress, |a, run| {
        summarise(loaded, a, name, seed, run)
    })?;
    Ok(GloveSummary {
        recording: out.recording,
        recording_error: out.recording_error,
        ..out.summary
    })
}

fn summarise<C: JointVelocityController>(
    loaded: &Loaded,
    a: &Glove<C>,
    controller: &'static str,
    seed: u64,
    run: &RunStats,
) -> GloveSummary {
    let s = &loaded.scenario;
    let w = a.workcell.state();
    let placement_error_mm = (w.object_in_world - a.target).norm() * 1e3;
    let finished = a.operator.finished_at().is_some();
    let failure = if let Some(f) = &run.failure {
        Some(f.clone())
    } else if run.interrupted {
        Some(format!("stopped on request at t = {:.3} s", run.end_s))
    } else if !finished {
        Some(format!(
            "time limit {} s reached at plan step `{}`",
            s.time_limit_s,
            a.plan_names
                .get(a.operator.step_index())
                .copied()
                .unwrap_or("done")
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
    let m = &a.metrics;
    let rms = |j: usize| (m.jerk_sq[j] / m.jerk_n.max(1) as f64).sqrt().to_degrees();
    GloveSummary {
        scenario: s.name.clone(),
        controller,
        seed,
        task_success: failure.is_none(),
        failure,
        interrupted: run.interrupted,
        halt_started_s: run.halt_started_s,
        halted_in_s: run.halted_in_s,
        placement_error_mm,
        task_time_s: a.operator.finished_at().unwrap_or(run.end_s),
        peak_joint_velocity_deg_s: m.peak.map(f64::to_degrees),
        rms_jerk_deg_s3: std::array::from_fn(rms),
        control_step_us: run.control_step_us,
        sample_to_command_latency_ms: run
            .sample_to_command_latency_ms
            .unwrap_or_else(|| Percentiles::of(&mut [])),
        filter_group_delay_ms: a.filter.dc_group_delay_s() * 1e3,
        supervisor: a.joints.arm().stats().into(),
        guard: a.joints.counts(),
        rejected_samples: a.rejected,
        steps: run.steps,
        wall_time_s: run.wall_time_s,
        deadline_misses: run.deadline_misses,
        recording_handoff_us: run.recording_handoff_us,
        recording: None,
        recording_error: None,
    }
}
