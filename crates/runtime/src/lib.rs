#![doc = include_str!("../README.md")]

mod device;
pub mod fault;
pub mod files;
pub mod replay;
mod run;
mod stats;

pub use device::{Device, DeviceThread, ThreadedGlove, ThreadedTracker};
pub use fault::{Fault, FaultKind, FaultPlan, Faults, FaultyArm, FaultyGlove, Sample};
pub use run::{
    HALT_LIMIT_S, Outcome, Pacing, Progress, Recording, RecordingSummary, RunStats, RuntimeError,
    Scenario, Stop, run,
};
pub use stats::{Distribution, Percentiles};
