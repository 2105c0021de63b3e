//! What every scenario kind provides, and what it hands back: the [`ScenarioKind`] trait that
//! [`super::KINDS`] lists, the [`RunOptions`] a run takes, and the loop every kind runs on.

use std::path::PathBuf;

use anyhow::Result;

use crate::error::ScenarioError;
use gauntlet_record::RecordingInfo;
use gauntlet_runtime::{
    Outcome, Pacing, Progress, Recording, RecordingSummary, RunStats, Scenario,
};
use serde::Serialize;

use super::arm::ArmDrivers;
use crate::config::ControllerKind;
use gauntlet_runtime::replay::{self, ReplayReport};
use gauntlet_view::live::Scene;
use gauntlet_view::report::Figures;

/// A named scenario of a kind: what `gauntlet run NAME` runs.
#[derive(Debug, Clone, Copy)]
pub struct Named {
    /// Its name on the command line (`gauntlet run NAME`).
    pub name: &'static str,
    /// One line on what it is (`gauntlet run --list`).
    pub about: &'static str,
    /// Its embedded scenario file (`--show-default-config`).
    pub file: &'static str,
    /// The devices that deliver samples that `--fault DEVICE:…` may name (gloves, trackers,
    /// the SpaceMouse).
    pub streams: &'static [&'static str],
    /// The arms `--fault DEVICE:…` may name (`disconnect`, `protective-stop`).
    pub arms: &'static [&'static str],
}

/// A scenario file to run: its text, where it came from (for errors), and its path when it was
/// read from one (the files it names are found beside it).
#[derive(Debug, Clone)]
pub struct ScenarioFile {
    /// The TOML text.
    pub text: String,
    /// Its name in errors: the path, or `embedded NAME`.
    pub origin: String,
    /// The file it was read from, if any.
    pub path: Option<PathBuf>,
}

impl ScenarioFile {
    /// The embedded file of `named`.
    pub fn embedded(named: &Named) -> Self {
        Self {
            text: named.file.to_owned(),
            origin: format!("embedded {}", named.name),
            path: None,
        }
    }
}

/// What a finished run hands back, whatever its kind.
#[derive(Debug, Clone)]
pub struct Ran {
    /// The summary as printed.
    pub text: String,
    /// The summary as pretty JSON (the kind's `<Scenario>Summary`, field order kept).
    pub json: String,
    /// The task succeeded.
    pub success: bool,
    /// The run was stopped on request.
    pub interrupted: bool,
    /// Where the run was recorded.
    pub recording: Option<RecordingSummary>,
    /// The recording failed part way (what came before is readable).
    pub recording_error: Option<String>,
}

/// One kind of scenario: its named scenarios, how it runs, replays and reports. Registered
/// once, in [`super::KINDS`]; every command that lists, runs, replays, reports or sweeps a
/// scenario reads it from there.
pub trait ScenarioKind: Sync {
    /// The `scenario_kind` values its recordings carry.
    fn recorded_as(&self) -> &'static [&'static str];

    /// Its named scenarios, the first its main one.
    fn scenarios(&self) -> &'static [Named];

    /// What its replay counts as operator samples, in words (`glove samples`).
    fn inputs(&self) -> &'static str;

    /// Parse and check a scenario file of this kind (`origin` names it in errors).
    fn check(&self, text: &str, origin: &str) -> Result<(), ScenarioError>;

    /// Refuse the command-line options this kind does not take, saying why. By default
    /// `--robot URL` (one arm driven over RTDE or Zenoh) and `--controller` are seed 000's
    /// alone; a program hands any kind its own drivers through [`RunOptions::arms`].
    fn refuse(&self, asked: &Asked, name: &str) -> Result<(), ScenarioError> {
        if asked.robot {
            return Err(ScenarioError::Input(anyhow::anyhow!(
                "--robot drives one UR arm with seed 000's controller; `{name}` runs its robots in simulation only"
            )));
        }
        if asked.controller {
            return Err(ScenarioError::Input(anyhow::anyhow!(
                "--controller chooses seed 000's joint-velocity controller; `{name}` servos poses through IK and has none"
            )));
        }
        Ok(())
    }

    /// The stem of its default recording's name (`runs/STEM-<time>.mcap`): by default the
    /// scenario's name on the command line.
    fn recording_stem(&self, _file: &ScenarioFile, named: &Named) -> Result<String, ScenarioError> {
        Ok(named.name.to_owned())
    }

    /// Run `file` as `opts` say.
    fn run(
        &self,
        file: &ScenarioFile,
        opts: RunOptions,
        progress: &mut dyn Progress,
    ) -> Result<Ran, ScenarioError>;

    /// Replay one of its recordings.
    fn replay(&self, rec: &replay::Recording) -> Result<ReplayReport, ScenarioError>;

    /// The report's figures of one of its recordings, and the rows it adds to the table.
    fn figures(&self, rec: &replay::Recording) -> Result<Figures, ScenarioError>;
}

/// Which of the options only some kinds take the command line asked for.
#[derive(Debug, Clone, Copy, Default)]
pub struct Asked {
    /// `--controller`.
    pub controller: bool,
    /// `--robot URL`.
    pub robot: bool,
}

/// What a kind's `<Kind>Summary` tells the registry: its text, how the run ended and where it
/// was recorded ([`run_summary!`] implements it from the summary's fields).
pub trait RunSummary: Serialize {
    /// The summary as printed.
    fn text(&self) -> String;
    /// (the task succeeded, the run was stopped on request).
    fn ended(&self) -> (bool, bool);
    /// Where it was recorded, and how the recording failed if it did.
    fn recorded(&self) -> (Option<RecordingSummary>, Option<String>);
}

/// `impl RunSummary for $summary`, printed by `$text`, from its fields `task_success`,
/// `interrupted`, `recording` and `recording_error`.
macro_rules! run_summary {
    ($summary:ty, $text:path) => {
        impl $crate::kind::RunSummary for $summary {
            fn text(&self) -> String {
                $text(self)
            }
            fn ended(&self) -> (bool, bool) {
                (self.task_success, self.interrupted)
            }
            fn recorded(&self) -> (Option<gauntlet_runtime::RecordingSummary>, Option<String>) {
                (self.recording.clone(), self.recording_error.clone())
            }
        }
    };
}
pub(crate) use run_summary;

/// A run's summary as [`Ran`].
pub(crate) fn ran(summary: &impl RunSummary) -> Result<Ran> {
    let (success, interrupted) = summary.ended();
    let (recording, recording_error) = summary.recorded();
    Ok(Ran {
        text: summary.text(),
        json: serde_json::to_string_pretty(summary)? + "\n",
        success,
        interrupted,
        recording,
        recording_error,
    })
}

/// Run options from the command line.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Record every stream to this MCAP file.
    pub record: Option<PathBuf>,
    /// Serve a live view (Foxglove WebSocket) on this port of 127.0.0.1 (0: any free port).
    /// Implies real-time pacing.
    pub live: Option<u16>,
    /// Override the scenario's controller (joint-velocity scenarios only).
    pub controller: Option<ControllerKind>,
    /// Override the scenario's seed.
    pub seed: Option<u64>,
    /// Pace simulated time to the wall clock.
    pub realtime: bool,
    /// Set to stop the run early (Ctrl-C): the arms are brought to rest, the recording closed.
    pub stop: gauntlet_runtime::Stop,
    /// Faults to inject into the scenario's devices (`--fault`).
    pub faults: gauntlet_runtime::Faults,
    /// The arms' drivers: the simulated ones by default, or the caller's (a real robot must
    /// be paced in real time: set `realtime`).
    pub arms: ArmDrivers,
}

impl RunOptions {
    /// Real time when asked for or when a live view is served; otherwise as fast as the machine
    /// allows.
    pub fn pacing(&self) -> Pacing {
        if self.realtime || self.live.is_some() {
            Pacing::RealTime
        } else {
            Pacing::Simulated
        }
    }
}

/// Run `scenario` on the runtime as `opts` say, the same way for every scenario: the live view
/// (if asked for) drawing `scene()`, the recording of `info` (to the file and/or the live view),
/// the loop, and the server stopped afterwards whatever happened.
pub(crate) fn run_on_runtime<S: Scenario, T: Serialize>(
    scenario: &mut S,
    opts: &RunOptions,
    mut info: RecordingInfo,
    scene: impl FnOnce() -> Result<Scene>,
    progress: &mut dyn Progress,
    summarise: impl FnOnce(&S, &RunStats) -> T,
) -> Result<Outcome<T>> {
    let (live, mirror) = match opts.live {
        Some(port) => {
            let (view, mirror) = gauntlet_view::live::start("127.0.0.1", port, scene()?)?;
            progress.note(&view.banner());
            (Some(view), Some(mirror))
        }
        None => (None, None),
    };
    if !opts.faults.0.is_empty() {
        let list: Vec<String> = opts.faults.0.iter().map(ToString::to_string).collect();
        info.metadata.insert("faults".into(), list.join(" "));
    }
    let recording = (opts.record.is_some() || mirror.is_some()).then(|| Recording {
        path: opts.record.clone(),
        info,
        mirror,
        disk_budget: opts.faults.disk_budget(),
    });
    // The runtime's errors name the recording's file themselves.
    let out = gauntlet_runtime::run(
        scenario,
        opts.pacing(),
        recording,
        progress,
        &opts.stop,
        summarise,
    );
    if let Some(view) = live {
        view.stop();
    }
    Ok(out?)
}
