#![doc = include_str!("../README.md")]

pub mod joint;
pub mod pose;

pub use joint::{GuardCounts, GuardedJoints, brake_to_rest, send_audited};
pub use pose::{PoseServo, PoseServoConfig, ServoCounts, ServoEvent, ServoState};
