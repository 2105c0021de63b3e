#![doc = include_str!("../README.md")]

mod butterworth;
mod calibration;
mod error;
mod filter;

pub use butterworth::{Butterworth, Section};
pub use calibration::{Calibration, ChannelRange, HandCalibration, JointConstraint, constraint_of};
pub use error::SignalError;
pub use filter::LowPass;
