#![doc = include_str!("../README.md")]

mod device;
mod run;
mod stats;

pub use device::{Device, DeviceThread, ThreadedGlove, ThreadedTracker};
pub use run::{
    Outcome, Pacing, Progress, Recording, RecordingSummary, RunStats, RuntimeError, Scenario, run,
};
pub use stats::Percentiles;
