//! The scenarios, one per file: each supplies its world, its operator, its pipeline and the
//! streams it records to the runtime (`gauntlet-runtime`), which runs the loop.

pub mod dual_arm;
pub mod glove_fuzzy_ur3e;

use std::path::PathBuf;

use gauntlet_runtime::Pacing;

use crate::config::ControllerKind;

/// Name of seed 000's scenario.
pub const GLOVE_FUZZY_UR3E: &str = "glove-fuzzy-ur3e";
/// Name of seed 002's scenario.
pub const DUAL_ARM: &str = "dual-arm";

/// Every scenario: its name and one line on what it is.
pub const LIST: [(&str, &str); 2] = [
    (
        GLOVE_FUZZY_UR3E,
        "seed 000: two data gloves -> Butterworth -> Eq. 1-2 -> Table 1 gestures -> fuzzy (Table 2) or piecewise (Eq. 4) joint velocities -> guarded UR3e; pick and place (default)",
    ),
    (
        DUAL_ARM,
        "seed 002: two wrist trackers -> virtual coupling (Eqs. 1-2) -> IK -> guarded servo of two arms (collision, workspace, singularity; holds, re-sync, clutch, camera and scale changes)",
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
