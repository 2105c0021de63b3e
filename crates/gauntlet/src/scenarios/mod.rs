//! The scenarios, one per file: each supplies its world, its operator, its pipeline and the
//! streams it records to the runtime (`gauntlet-runtime`), which runs the loop.

pub mod arm;
pub mod arm_hand;
pub mod dual_arm;
pub mod glove_fuzzy_ur3e;

use std::path::PathBuf;

use anyhow::Result;
use gauntlet_record::RecordingInfo;
use gauntlet_runtime::{Outcome, Pacing, Progress, Recording, RunStats, Scenario};
use serde::Serialize;

use crate::config::ControllerKind;
use crate::live::Scene;

/// Name of seed 000's scenario.
pub const GLOVE_FUZZY_UR3E: &str = "glove-fuzzy-ur3e";
/// Name of seed 002's scenario.
pub const DUAL_ARM: &str = "dual-arm";
/// Name of seed 001's scenario.
pub const ARM_HAND: &str = "arm-hand";
/// Name of seed 001's tower.
pub const ARM_HAND_TOWER: &str = "arm-hand-tower";
/// Name of seed 001's drawer and ball.
pub const ARM_HAND_DRAWER: &str = "arm-hand-drawer";
/// Name of seed 001's small precise grasp (its Fig. 10 (1)) on the arm.
pub const ARM_HAND_PINCH: &str = "arm-hand-pinch";
/// Name of seed 001's sphere precise grasp (its Fig. 10 (3)) on the arm.
pub const ARM_HAND_SPHERE: &str = "arm-hand-sphere";
/// Every arm-hand scenario (seed 001's station).
pub const ARM_HAND_ALL: [&str; 5] = [
    ARM_HAND,
    ARM_HAND_TOWER,
    ARM_HAND_DRAWER,
    ARM_HAND_PINCH,
    ARM_HAND_SPHERE,
];
/// Name of seed 002's scenario with its hands.
pub const DUAL_HAND: &str = "dual-hand";

/// Every scenario: its name and one line on what it is.
pub const LIST: [(&str, &str); 8] = [
    (
        GLOVE_FUZZY_UR3E,
        "seed 000: two data gloves -> Butterworth -> Eq. 1-2 -> Table 1 gestures -> fuzzy (Table 2) or piecewise (Eq. 4) joint velocities -> guarded UR3e; pick and place (default)",
    ),
    (
        DUAL_ARM,
        "seed 002: two wrist trackers -> virtual coupling (Eqs. 1-2) -> IK -> guarded servo of two Staubli TX90s (collision, workspace, singularity; holds, re-sync, clutch, camera and scale changes)",
    ),
    (
        DUAL_HAND,
        "seed 002 with its hands: dual-arm, plus two CyberGloves each paired with its wrist tracker by time stamp -> Table 1 -> SAH on arm A, Table 2 -> SDH on arm B, both hands in contact physics; the SAH puts the prism in the box, the SDH carries a can",
    ),
    (
        ARM_HAND,
        "seed 001: SpaceMouse -> TCP velocity -> guarded servo of a Staubli arm; CyberGlove -> joint map -> HIT/DLR hand in contact physics; buttons: teleoperation/autonomous, preshape, autograsp; CyberGrasp force feedback; pick and place a can",
    ),
    (
        ARM_HAND_TOWER,
        "seed 001's tower (Sec. V-B): arm-hand's station and buttons; seven blocks picked one by one under the autonomous grasp and stacked",
    ),
    (
        ARM_HAND_DRAWER,
        "seed 001's drawer (Sec. V-A): arm-hand's station and buttons; a drawer drawn by its handle, a ball picked from its stand and put in, the drawer pushed closed",
    ),
    (
        ARM_HAND_PINCH,
        "seed 001's small precise grasp (Fig. 10 (1)): arm-hand's station and buttons; a 24 mm bar pinched from above by thumb and index under the autograsp, carried and set down",
    ),
    (
        ARM_HAND_SPHERE,
        "seed 001's sphere precise grasp (Fig. 10 (3)): arm-hand's station and buttons; a 40 mm ball in four fingertips, the palm down, carried, set down and let go",
    ),
];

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
    /// Drive this robot instead of the simulated arm (`ur://HOST[:PORT]` or
    /// `zenoh://HOST:PORT`); implies real time.
    pub robot: Option<String>,
    /// The identity to connect to a `zenoh://` robot as (a `user:password` file).
    pub credentials: Option<PathBuf>,
}

impl RunOptions {
    /// Real time when asked for or when a live view is served; otherwise as fast as the machine
    /// allows.
    pub fn pacing(&self) -> Pacing {
        if self.realtime || self.live.is_some() || self.robot.is_some() {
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
            let (view, mirror) = crate::live::start("127.0.0.1", port, scene()?)?;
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
