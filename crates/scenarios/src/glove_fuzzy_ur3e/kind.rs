//! `glove-fuzzy-ur3e` in the registry.

use gauntlet_runtime::Progress;

use super::{DEVICES, NAME, replay, run};
use crate::config::{DEFAULT_SCENARIO, GloveScenario, Loaded};
use crate::error::Result;
use crate::{Asked, Named, Ran, RunOptions, ScenarioFile, ScenarioKind, ran};

/// Seed 000's scenario kind.
pub struct Kind;

const NAMED: &[Named] = &[Named {
    name: NAME,
    about: "seed 000: two data gloves -> Butterworth -> Eq. 1-2 -> Table 1 gestures -> fuzzy (Table 2) or piecewise (Eq. 4) joint velocities -> guarded UR3e; pick and place (default)",
    file: DEFAULT_SCENARIO,
    streams: &DEVICES.0,
    arms: &DEVICES.1,
}];

/// The scenario and the files it names (found beside the scenario file it was read from).
fn load(file: &ScenarioFile) -> Result<Loaded> {
    Ok(Loaded::from_text(
        &file.text,
        &file.origin,
        file.path.as_deref().and_then(std::path::Path::parent),
    )?)
}

impl ScenarioKind for Kind {
    fn recorded_as(&self) -> &'static [&'static str] {
        &[NAME]
    }

    fn scenarios(&self) -> &'static [Named] {
        NAMED
    }

    fn inputs(&self) -> &'static str {
        "glove samples"
    }

    fn check(&self, text: &str, origin: &str) -> Result<()> {
        Ok(GloveScenario::parse(text, origin).map(drop)?)
    }

    /// Seed 000's scenario takes `--robot` and `--controller`.
    fn refuse(&self, _asked: &Asked, _name: &str) -> Result<()> {
        Ok(())
    }

    /// The file's own `name`, from its TOML alone (the files it names are read once, by the run).
    fn recording_stem(&self, file: &ScenarioFile, _named: &Named) -> Result<String> {
        Ok(GloveScenario::parse(&file.text, &file.origin)?.name)
    }

    fn run(
        &self,
        file: &ScenarioFile,
        opts: RunOptions,
        progress: &mut dyn Progress,
    ) -> Result<Ran> {
        Ok(ran(&run(&load(file)?, opts, progress)?)?)
    }

    fn replay(
        &self,
        rec: &gauntlet_runtime::replay::Recording,
    ) -> Result<gauntlet_runtime::replay::ReplayReport> {
        Ok(replay::replay(rec)?)
    }

    fn figures(
        &self,
        rec: &gauntlet_runtime::replay::Recording,
    ) -> Result<gauntlet_view::report::Figures> {
        Ok(super::figures::figures(rec)?)
    }
}
