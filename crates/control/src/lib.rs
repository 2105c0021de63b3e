//! Joint-level control for the hand loops: seed 003's fuzzy (e, Δe) controller run from a
//! compiled lookup table for every joint in one scan, a PID baseline, a finger-joint drive
//! model to run them against, the step-response metrics of seed 003's comparison table, and
//! the tracking experiment that fills it.
//!
//! ```
//! use gauntlet_control::{Drive, DriveParams, Pid, PidGains, JointController};
//!
//! let mut drive = Drive::new(DriveParams::embedded());
//! let mut pid = Pid::new(PidGains { kp: 40.0, ki: 200.0, kd: 0.5 }, 1e-3, 12.0).unwrap();
//! for _ in 0..500 {
//!     let u = pid.step(0.5, drive.measured());
//!     drive.step(u, 1e-3);
//! }
//! assert!((drive.angle - 0.5).abs() < 0.01);
//! ```

mod drive;
mod error;
mod experiment;
mod fuzzy_joint;
mod metrics;
mod pid;

pub use drive::{DEFAULT_DRIVE, Drive, DriveParams, Encoder, Gear, Link, Load, Motor, SUBSTEP_S};
pub use error::ControlError;
pub use experiment::{
    Controllers, Experiment, ExperimentConfig, Row, SEED003_LOAD_SSE_INCREASE, SEED003_TABLE, Scan,
    Summary, Trial, TrialResult, min_jerk,
};
pub use fuzzy_joint::{FuzzyBank, FuzzyScaling, SEED003_FLL, TABLE_POINTS};
pub use metrics::{Metrics, StepMetrics};
pub use pid::{JointController, Pid, PidGains};
