//! `arm-hand` and its variants in the registry.

use gauntlet_runtime::Progress;

use super::{
    ARM_HAND, ARM_HAND_DRAWER_SCENARIO, ARM_HAND_PINCH_SCENARIO, ARM_HAND_SCENARIO,
    ARM_HAND_SPHERE_SCENARIO, ARM_HAND_TOWER_SCENARIO, ArmHandScenario, DEVICES, run,
};
use crate::error::Result;
use crate::{Named, Ran, RunOptions, ScenarioFile, ScenarioKind, ran};

/// Seed 001's station: one arm, its hand, the SpaceMouse and the glove.
pub struct Kind;

/// A variant of the station: its name, its line, its file.
const fn station(name: &'static str, about: &'static str, file: &'static str) -> Named {
    Named {
        name,
        about,
        file,
        streams: &DEVICES.0,
        arms: &DEVICES.1,
    }
}

const NAMED: &[Named] = &[
    station(
        ARM_HAND,
        "seed 001: SpaceMouse -> TCP velocity -> guarded servo of a Staubli arm; CyberGlove -> joint map -> HIT/DLR hand in contact physics; buttons: teleoperation/autonomous, preshape, autograsp; CyberGrasp force feedback; pick and place a can",
        ARM_HAND_SCENARIO,
    ),
    station(
        "arm-hand-tower",
        "seed 001's tower (Sec. V-B): arm-hand's station and buttons; seven blocks picked one by one under the autonomous grasp and stacked",
        ARM_HAND_TOWER_SCENARIO,
    ),
    station(
        "arm-hand-drawer",
        "seed 001's drawer (Sec. V-A): arm-hand's station and buttons; a drawer drawn by its handle, a ball picked from its stand and put in, the drawer pushed closed",
        ARM_HAND_DRAWER_SCENARIO,
    ),
    station(
        "arm-hand-pinch",
        "seed 001's small precise grasp (Fig. 10 (1)): arm-hand's station and buttons; a 24 mm bar pinched from above by thumb and index under the autograsp, carried and set down",
        ARM_HAND_PINCH_SCENARIO,
    ),
    station(
        "arm-hand-sphere",
        "seed 001's sphere precise grasp (Fig. 10 (3)): arm-hand's station and buttons; a 40 mm ball in four fingertips, the palm down, carried, set down and let go",
        ARM_HAND_SPHERE_SCENARIO,
    ),
];

impl ScenarioKind for Kind {
    fn recorded_as(&self) -> &'static [&'static str] {
        &[ARM_HAND]
    }

    fn scenarios(&self) -> &'static [Named] {
        NAMED
    }

    fn inputs(&self) -> &'static str {
        "ticks with SpaceMouse and glove readings"
    }

    fn check(&self, text: &str, origin: &str) -> Result<()> {
        Ok(ArmHandScenario::parse(text, origin).map(drop)?)
    }

    fn run(
        &self,
        file: &ScenarioFile,
        opts: RunOptions,
        progress: &mut dyn Progress,
    ) -> Result<Ran> {
        Ok(ran(&run(&file.text, &file.origin, opts, progress)?)?)
    }

    fn replay(
        &self,
        rec: &gauntlet_runtime::replay::Recording,
    ) -> Result<gauntlet_runtime::replay::ReplayReport> {
        Ok(super::replay::replay(rec)?)
    }

    fn figures(
        &self,
        rec: &gauntlet_runtime::replay::Recording,
    ) -> Result<gauntlet_view::report::Figures> {
        Ok(super::figures::figures(rec)?)
    }
}
