#![doc = include_str!("../README.md")]

mod convert;
mod drawer;
mod error;
mod hand;
mod objects;
mod scene;
mod station;
mod trial;

pub use drawer::{DrawerSpec, HandleSpec};
pub use error::PhysicsError;
pub use gauntlet_hands::TaskState;
pub use hand::SimHand;
pub use objects::{GraspMonitor, ObjectEvents, ObjectSpec, SLIP_M, Shape, tilt_deg};
pub use scene::{GRAVITY, LENGTH_UNIT_M, SOLVER_SUBSTEPS, Scene};
pub use station::HandStation;
pub use trial::{
    HandMode, Sample, TREMOR_HZ, TrialResult, TrialSpec, from_above, from_the_side, grasp_pose,
    pinch_from_above, run_trial,
};
