#![doc = include_str!("../README.md")]

pub mod clock;
mod glove;
mod robot;
mod shared;
mod spacemouse;
mod tap;
mod tracker;

pub use glove::{
    ALL_FINGERS, ALL_JOINTS, Finger, FingerJoint, GLOVE_CHANNELS, GloveSample, GloveSource, Hand,
    channel, channel_name,
};
pub use robot::{ArmDriver, DriverError, JointState, JointVelocityCommand};
pub use shared::SharedValues;
pub use spacemouse::SpaceMouseSample;
pub use tap::{NullTap, Stage, Tap};
pub use tracker::{TrackerSample, TrackerSource, pose_from_values, pose_values};
