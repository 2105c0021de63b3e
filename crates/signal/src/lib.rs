#![doc = include_str!("../README.md")]

mod butterworth;
mod calibration;
mod error;
mod filter;
mod sync;

pub use butterworth::{Butterworth, Section};
pub use calibration::{Calibration, ChannelRange, HandCalibration, JointConstraint, constraint_of};
pub use error::SignalError;
pub use filter::LowPass;
pub use sync::{HISTORY, Paired, SyncCounts, SyncError, SyncParams, Synchroniser};
