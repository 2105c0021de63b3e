//! The loop: one tick per control period on the scenario clock, the same for every scenario.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use gauntlet_core::clock::on_clock;
use gauntlet_core::{Stage, Tap};
use gauntlet_record::{Mirror, Overflow, RecordError, Recorder, RecordingInfo, RecordingStats};
use serde::Serialize;

use crate::stats::{Distribution, Percentiles};

/// How long before a real-time tick is due the loop stops sleeping and spins, s.
const SPIN_S: f64 = 200e-6;

/// Longest a stopping run keeps commanding its robots toward rest, s of scenario time.
pub const HALT_LIMIT_S: f64 = 10.0;

/// A scenario: its world, its operator, its pipeline and the streams it records. It writes no
/// loop; [`run`] calls these once per control period, in this order.
pub trait Scenario {
    /// Control period, s.
    fn period_s(&self) -> f64;
    /// Simulated-time limit, s: the run stops there if the scenario has not finished.
    fn time_limit_s(&self) -> f64;
    /// Names of the plan's steps (for progress).
    fn plan(&self) -> Vec<&'static str>;
    /// Before the control step at `t`: simulated people move and simulated devices sense
    /// (a real device reads on its own thread instead; see [`crate::DeviceThread`]).
    fn world(&mut self, t: f64, tap: &mut impl Tap);
    /// The control step at `t`: poll the devices, run the pipeline, send the commands through
    /// the supervisor. An error stops the run and is reported as its failure.
    fn control(&mut self, t: f64, tap: &mut impl Tap) -> Result<(), String>;
    /// After the command has been sent: simulated physics, measured robot states.
    fn physics(&mut self, t: f64, tap: &mut impl Tap);
    /// Age of the newest operator input at `t`, s, when the scenario knows it (the latency
    /// figure adds the step's compute time to it).
    fn input_age(&self, _t: f64) -> Option<f64> {
        None
    }
    /// Bring every robot to rest, in place of [`Scenario::control`]: the run is stopping early
    /// (a stop request such as Ctrl-C, a failed control step, a recorder that failed). Called
    /// once per tick — `world` and `physics` go on around it — until it returns `Ok(true)`
    /// (every robot commanded to rest and still) or an error (a driver that can no longer be
    /// commanded: the run ends at once), for at most [`HALT_LIMIT_S`]. Commands go through the
    /// supervisor as always. Default: there is no robot to stop.
    fn halt(&mut self, _t: f64, _tap: &mut impl Tap) -> Result<bool, String> {
        Ok(true)
    }
    /// Which plan step the operator is at (an index into [`Scenario::plan`]).
    fn plan_step(&self) -> usize;
    /// Whether the task is over (the run stops after this tick).
    fn finished(&self) -> bool;
}

/// How simulated time relates to the wall clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Pacing {
    /// As fast as the machine allows, deterministic: same seed, same run. The recorder waits
    /// rather than drop data.
    Simulated,
    /// Each tick starts at its time on the wall clock; a tick that ends after the next one was
    /// due is a deadline miss. The recorder never makes the loop wait.
    RealTime,
}

/// A request to stop a run early, from a signal handler (Ctrl-C) or another thread: the run
/// brings its robots to rest, closes its recording and returns its summary.
#[derive(Debug, Clone, Default)]
pub struct Stop(Arc<AtomicBool>);

impl Stop {
    /// No stop requested yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// Ask the run to stop.
    pub fn request(&self) {
        self.0.store(true, Ordering::SeqCst);
    }

    /// Whether a stop was requested.
    pub fn is_requested(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }

    /// The flag itself, for `signal_hook::flag::register`.
    pub fn flag(&self) -> Arc<AtomicBool> {
        Arc::clone(&self.0)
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

/// Where a run is recorded, and what else sees its messages.
#[derive(Default)]
pub struct Recording {
    /// The MCAP file (none: no file, e.g. a live view only).
    pub path: Option<PathBuf>,
    /// What the file says it is, and the streams it holds.
    pub info: RecordingInfo,
    /// A second destination of every message (the live view).
    pub mirror: Option<Box<dyn Mirror>>,
    /// Fault injection: the disk is full after this many bytes.
    pub disk_budget: Option<u64>,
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

/// What the loop measured, whatever the scenario.
#[derive(Debug, Clone, Serialize)]
pub struct RunStats {
    /// How time was paced.
    pub pacing: Pacing,
    /// Control steps run.
    pub steps: u64,
    /// Simulated time of the last step, s.
    pub end_s: f64,
    /// Wall-clock duration of the loop, s.
    pub wall_time_s: f64,
    /// Wall-clock time of one control step (device polling to the commands sent), µs.
    pub control_step_us: Percentiles,
    /// The same, as the histogram itself (to merge runs: `gauntlet soak`).
    #[serde(skip)]
    pub control_step_distribution: Distribution,
    /// Age of the newest operator input when the commands leave, plus the step's compute time,
    /// ms (scenarios that know their input's age).
    pub sample_to_command_latency_ms: Option<Percentiles>,
    /// Ticks that ended after the next one was due (real-time pacing only).
    pub deadline_misses: u64,
    /// Wall-clock time of handing one iteration's records to the recorder thread, µs (after
    /// the commands have been sent; recorded runs only).
    pub recording_handoff_us: Option<Percentiles>,
    /// Why the run stopped early: a failed control step, a recorder that stopped, or robots
    /// that could not be brought to rest.
    pub failure: Option<String>,
    /// The run was stopped on request (Ctrl-C).
    pub interrupted: bool,
    /// A run that stopped early: when the robots began to be brought to rest (the first tick
    /// of `halt`), s of scenario time.
    pub halt_started_s: Option<f64>,
    /// A run that stopped early: how long the robots took to come to rest from the stop, s of
    /// scenario time (none if the run ended normally or a robot could not be commanded).
    pub halted_in_s: Option<f64>,
}

/// Errors of the runtime itself (a scenario's own failures are in [`RunStats::failure`]).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RuntimeError {
    /// The recording could not be made or closed.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// The recording folder could not be made.
    #[error("creating the recording folder {path}: {source}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The summary could not be written as JSON.
    #[error("the run's summary as JSON: {0}")]
    Summary(#[from] serde_json::Error),
}

/// What [`run`] returns: the scenario's summary, the loop's figures, the recording.
#[derive(Debug, Clone)]
pub struct Outcome<T> {
    /// The scenario's summary (stored in the recording too).
    pub summary: T,
    /// The loop's figures.
    pub run: RunStats,
    /// The recording, if there was a file.
    pub recording: Option<RecordingSummary>,
    /// The recording could not be completed (a full disk, a writer that failed): why. What
    /// was written before is in the file, readable up to its last complete chunk.
    pub recording_error: Option<String>,
}

/// The loop's tap: the recorder's staging buffer, if recording.
struct RecorderTap<'a>(Option<&'a mut Recorder>);

impl Tap for RecorderTap<'_> {
    #[inline]
    fn record(&mut self, stage: Stage, t: f64, values: &[f64]) {
        if let Some(r) = &mut self.0 {
            r.record(stage, t, values);
        }
    }
}

/// Run `scenario` to its end (finished, the time limit, or stopped early: `stop` requested, a
/// failed control step, a recorder that failed — then the robots are brought to rest first),
/// recording it as `recording` says, and summarise it with `summarise` — whose result is also
/// stored in the recording. A failed or stopped run still closes its recording: nothing
/// recorded is lost.
pub fn run<S: Scenario, T: Serialize>(
    scenario: &mut S,
    pacing: Pacing,
    recording: Option<Recording>,
    progress: &mut dyn Progress,
    stop: &Stop,
    summarise: impl FnOnce(&S, &RunStats) -> T,
) -> Result<Outcome<T>, RuntimeError> {
    let mut recorder = match recording {
        Some(r) => {
            if let Some(dir) = r
                .path
                .as_deref()
                .and_then(|p| p.parent())
                .filter(|d| !d.as_os_str().is_empty())
            {
                std::fs::create_dir_all(dir).map_err(|e| RuntimeError::Folder {
                    path: dir.to_owned(),
                    source: e,
                })?;
            }
            let overflow = match pacing {
                Pacing::Simulated => Overflow::Wait,
                Pacing::RealTime => Overflow::Drop,
            };
            let path = r.path.clone();
            Some((
                Recorder::start_with_budget(
                    r.path.as_deref(),
                    r.info,
                    overflow,
                    r.mirror,
                    r.disk_budget,
                )?,
                path,
            ))
        }
        None => None,
    };
    let stats = tick(
        scenario,
        pacing,
        recorder.as_mut().map(|(r, _)| r),
        progress,
        stop,
    );
    let summary = summarise(scenario, &stats);
    let (recording, recording_error) = match recorder {
        Some((r, path)) => {
            let text = path
                .is_some()
                .then(|| serde_json::to_string(&summary))
                .transpose()?;
            match (r.finish(text), path) {
                (Ok(stats), Some(path)) => (Some(RecordingSummary::new(path, stats)), None),
                (Ok(_), None) => (None, None),
                (Err(e), _) => (None, Some(error_chain(&e))),
            }
        }
        None => (None, None),
    };
    Ok(Outcome {
        summary,
        run: stats,
        recording,
        recording_error,
    })
}

/// An error and its sources, `: `-separated (the recorder's I/O errors say what failed only
/// in their source: "no space left on device").
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut source = e.source();
    while let Some(c) = source {
        let text = c.to_string();
        if !s.contains(&text) {
            s.push_str(": ");
            s.push_str(&text);
        }
        source = c.source();
    }
    s
}

fn tick<S: Scenario>(
    s: &mut S,
    pacing: Pacing,
    recorder: Option<&mut Recorder>,
    progress: &mut dyn Progress,
    stop: &Stop,
) -> RunStats {
    let dt = s.period_s();
    let steps_max = (s.time_limit_s() / dt).ceil().max(0.0) as u64;
    let plan = s.plan();
    let mut tap = RecorderTap(recorder);
    let mut step_us = Distribution::new();
    let mut latency_ms = Distribution::new();
    let mut handoff_us = Distribution::new();
    let mut failure: Option<String> = None;
    let mut interrupted = false;
    // When the robots began to be brought to rest, and when they were.
    let mut halt_from: Option<f64> = None;
    let mut halted_in_s = None;
    let mut misses = 0;
    progress.start(plan.len());
    let mut shown = usize::MAX;
    let mut t = 0.0;
    let wall = Instant::now();
    let mut k = 0u64;
    while k < steps_max || halt_from.is_some() {
        t = on_clock(k as f64 * dt);
        if halt_from.is_none() {
            if stop.is_requested() {
                interrupted = true;
                halt_from = Some(t);
            } else if tap.0.as_ref().is_some_and(|r| r.writer_stopped()) {
                failure = Some(format!(
                    "t = {t:.3} s: the recording stopped (its error follows); the run was stopped too, so that nothing goes unrecorded"
                ));
                halt_from = Some(t);
            }
        }
        s.world(t, &mut tap);
        let started = Instant::now();
        let result = match halt_from {
            None => s.control(t, &mut tap).map(|()| false),
            Some(_) => s.halt(t, &mut tap),
        };
        let elapsed = started.elapsed().as_secs_f64();
        let at_rest = match result {
            Ok(at_rest) => at_rest,
            Err(e) if halt_from.is_none() => {
                // A failed step: bring the robots to rest from the next tick on (the commands
                // this tick sent before it failed stand for one period, as any command does;
                // a replay then sees whole ticks of one kind).
                failure = Some(format!("t = {t:.3} s: {e}"));
                halt_from = Some(on_clock((k + 1) as f64 * dt));
                false
            }
            Err(e) => {
                // The driver takes no command any more (disconnected, protectively stopped):
                // what stops the robot now is its own controller.
                failure = Some(match failure {
                    Some(f) if f.ends_with(&e) => format!(
                        "{f}; no command reaches the robot any more: its own controller must stop it"
                    ),
                    Some(f) => format!("{f}; braking to rest failed at t = {t:.3} s: {e}"),
                    None => format!("t = {t:.3} s: braking to rest failed: {e}"),
                });
                break;
            }
        };
        step_us.add(elapsed * 1e6, t);
        if let Some(age) = s.input_age(t) {
            latency_ms.add((age + elapsed) * 1e3, t);
        }
        s.physics(t, &mut tap);
        if let Some(r) = &mut tap.0 {
            // After the commands have left: the hand-over to the writer thread never delays them.
            let started = Instant::now();
            r.publish();
            handoff_us.add(started.elapsed().as_secs_f64() * 1e6, t);
        }
        let index = s.plan_step();
        if index != shown {
            shown = index;
            progress.update(index, plan.get(index).copied().unwrap_or("done"), t);
        }
        match halt_from {
            Some(t0) if at_rest => {
                halted_in_s = Some(t - t0);
                break;
            }
            Some(t0) if t - t0 >= HALT_LIMIT_S => {
                let why = format!("the robots were not at rest {HALT_LIMIT_S} s after the stop");
                failure = Some(match failure {
                    Some(f) => format!("{f}; {why}"),
                    None => why,
                });
                break;
            }
            Some(_) => {}
            None if s.finished() => break,
            None => {}
        }
        if pacing == Pacing::RealTime {
            // The next tick is due at its time on the wall clock.
            let due = (k + 1) as f64 * dt;
            let ahead = due - wall.elapsed().as_secs_f64();
            if ahead > 0.0 {
                // Sleep most of the way and wait out the rest spinning: a sleeping thread is
                // woken up to a few hundred µs late on a loaded machine, a spinning one is not.
                if ahead > SPIN_S {
                    std::thread::sleep(Duration::from_secs_f64(ahead - SPIN_S));
                }
                while wall.elapsed().as_secs_f64() < due {
                    std::hint::spin_loop();
                }
            } else {
                misses += 1;
            }
        }
        k += 1;
    }
    RunStats {
        pacing,
        steps: step_us.len(),
        end_s: t,
        wall_time_s: wall.elapsed().as_secs_f64(),
        control_step_us: step_us.percentiles(),
        control_step_distribution: step_us,
        sample_to_command_latency_ms: (!latency_ms.is_empty()).then(|| latency_ms.percentiles()),
        deadline_misses: misses,
        recording_handoff_us: (!handoff_us.is_empty()).then(|| handoff_us.percentiles()),
        failure,
        interrupted,
        halt_started_s: halt_from,
        halted_in_s,
    }
}
