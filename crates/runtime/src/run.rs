//! The loop: one tick per control period on the scenario clock, the same for every scenario.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use gauntlet_core::clock::on_clock;
use gauntlet_core::{Stage, Tap};
use gauntlet_record::{Mirror, Overflow, RecordError, Recorder, RecordingInfo, RecordingStats};
use serde::Serialize;

use crate::stats::Percentiles;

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
    /// Age of the newest operator input when the commands leave, plus the step's compute time,
    /// ms (scenarios that know their input's age).
    pub sample_to_command_latency_ms: Option<Percentiles>,
    /// Ticks that ended after the next one was due (real-time pacing only).
    pub deadline_misses: u64,
    /// Wall-clock time of handing one iteration's records to the recorder thread, µs (after
    /// the commands have been sent; recorded runs only).
    pub recording_handoff_us: Option<Percentiles>,
    /// Why the run stopped early, if a control step failed.
    pub failure: Option<String>,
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

/// Run `scenario` to its end (finished, a failed control step, or the time limit), recording
/// it as `recording` says, and summarise it with `summarise` — whose result is also stored in
/// the recording. A failed run still closes its recording: nothing recorded is lost.
pub fn run<S: Scenario, T: Serialize>(
    scenario: &mut S,
    pacing: Pacing,
    recording: Option<Recording>,
    progress: &mut dyn Progress,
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
                Recorder::start(r.path.as_deref(), r.info, overflow, r.mirror)?,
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
    );
    let summary = summarise(scenario, &stats);
    let recording = match recorder {
        Some((r, Some(path))) => {
            let stats = r.finish(Some(serde_json::to_string(&summary)?))?;
            Some(RecordingSummary::new(path, stats))
        }
        Some((r, None)) => {
            r.finish(None)?;
            None
        }
        None => None,
    };
    Ok(Outcome {
        summary,
        run: stats,
        recording,
    })
}

fn tick<S: Scenario>(
    s: &mut S,
    pacing: Pacing,
    recorder: Option<&mut Recorder>,
    progress: &mut dyn Progress,
) -> RunStats {
    let dt = s.period_s();
    let steps_max = (s.time_limit_s() / dt).ceil().max(0.0) as u64;
    let plan = s.plan();
    let mut tap = RecorderTap(recorder);
    let capacity = steps_max.min(1 << 22) as usize;
    let mut step_us = Vec::with_capacity(capacity);
    let mut latency_ms = Vec::with_capacity(capacity);
    let mut handoff_us = Vec::with_capacity(if tap.0.is_some() { capacity } else { 0 });
    let mut failure = None;
    let mut misses = 0;
    progress.start(plan.len());
    let mut shown = usize::MAX;
    let mut t = 0.0;
    let wall = Instant::now();
    for k in 0..steps_max {
        t = on_clock(k as f64 * dt);
        s.world(t, &mut tap);
        let started = Instant::now();
        let result = s.control(t, &mut tap);
        let elapsed = started.elapsed().as_secs_f64();
        if let Err(e) = result {
            failure = Some(format!("t = {t:.3} s: {e}"));
            break;
        }
        step_us.push(elapsed * 1e6);
        if let Some(age) = s.input_age(t) {
            latency_ms.push((age + elapsed) * 1e3);
        }
        s.physics(t, &mut tap);
        if let Some(r) = &mut tap.0 {
            // After the commands have left: the hand-over to the writer thread never delays them.
            let started = Instant::now();
            r.publish();
            handoff_us.push(started.elapsed().as_secs_f64() * 1e6);
        }
        let index = s.plan_step();
        if index != shown {
            shown = index;
            progress.update(index, plan.get(index).copied().unwrap_or("done"), t);
        }
        if s.finished() {
            break;
        }
        if pacing == Pacing::RealTime {
            // The next tick is due at its time on the wall clock.
            let due = (k + 1) as f64 * dt;
            let ahead = due - wall.elapsed().as_secs_f64();
            if ahead > 0.0 {
                std::thread::sleep(Duration::from_secs_f64(ahead));
            } else {
                misses += 1;
            }
        }
    }
    // Step k ran at k·dt on the scenario clock: the worst step's time is its index's.
    let control_step_us = Percentiles::with_worst(&step_us, |k| on_clock(k as f64 * dt));
    RunStats {
        pacing,
        steps: step_us.len() as u64,
        end_s: t,
        wall_time_s: wall.elapsed().as_secs_f64(),
        control_step_us,
        sample_to_command_latency_ms: (!latency_ms.is_empty())
            .then(|| Percentiles::of(&mut latency_ms)),
        deadline_misses: misses,
        recording_handoff_us: (!handoff_us.is_empty()).then(|| Percentiles::of(&mut handoff_us)),
        failure,
    }
}
