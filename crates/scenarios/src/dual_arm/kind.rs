//! `dual-arm` and `dual-hand` in the registry.

use gauntlet_runtime::Progress;

use super::{
    DEVICES, DUAL_ARM, DUAL_HAND, DUAL_HAND_SCENARIO, DUAL_SCENARIO, DualScenario, hands, run,
};
use crate::error::Result;
use crate::{Named, Ran, RunOptions, ScenarioFile, ScenarioKind, ran};

/// Seed 002's scenario kind: two arms, with or without their hands.
pub struct Kind;

const NAMED: &[Named] = &[
    Named {
        name: DUAL_ARM,
        about: "seed 002: two wrist trackers -> virtual coupling (Eqs. 1-2) -> IK -> guarded servo of two Staubli TX90s (collision, workspace, singularity; holds, re-sync, clutch, camera and scale changes)",
        file: DUAL_SCENARIO,
        streams: &DEVICES.0,
        arms: &DEVICES.1,
    },
    Named {
        name: DUAL_HAND,
        about: "seed 002 with its hands: dual-arm, plus two CyberGloves each paired with its wrist tracker by time stamp -> Table 1 -> SAH on arm A, Table 2 -> SDH on arm B, both hands in contact physics; the SAH puts the prism in the box, the SDH carries a can",
        file: DUAL_HAND_SCENARIO,
        streams: &[
            DEVICES.0[0],
            DEVICES.0[1],
            hands::GLOVES[0],
            hands::GLOVES[1],
        ],
        arms: &DEVICES.1,
    },
];

impl ScenarioKind for Kind {
    fn recorded_as(&self) -> &'static [&'static str] {
        &[DUAL_ARM, DUAL_HAND]
    }

    fn scenarios(&self) -> &'static [Named] {
        NAMED
    }

    fn inputs(&self) -> &'static str {
        "tracker readings"
    }

    fn check(&self, text: &str, origin: &str) -> Result<()> {
        Ok(DualScenario::parse(text, origin).map(drop)?)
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

    /// `dual-hand` records every stream of `dual-arm`: seed 002's figures are the arms'.
    fn figures(
        &self,
        rec: &gauntlet_runtime::replay::Recording,
    ) -> Result<gauntlet_view::report::Figures> {
        Ok(super::figures::figures(rec)?)
    }
}
