#![doc = include_str!("../README.md")]

mod arm;
mod glove;
mod operator;
mod tracker;
mod workcell;

pub use arm::{JointDrive, SimArm};
pub use gauntlet_core::TrackerSample;
pub use glove::{SimGlove, SimHand};
pub use operator::{Action, OperatorConfig, SimOperator, SpeedCurve};
pub use tracker::{FASTRAK, FLOCK_OF_BIRDS, SimTracker, TrackerModel};
pub use workcell::{Workcell, WorkcellState};
