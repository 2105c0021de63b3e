#![doc = include_str!("../README.md")]

mod autograsp;
mod control;
mod error;
mod feedback;
mod glove;
mod impedance;
pub mod kin;
mod mapping;
mod model;
mod preshape;
mod retarget;
mod urdf;

pub use autograsp::{GraspParams, JointMode, ParallelControl, Pd, SEED001_TAU_TH, min_jerk};
pub use control::{GRASP_SLACK_S, HandControl, Mode, PRESHAPE_S, REACHED_RAD, SETTLE_S, TaskState};
pub use error::HandError;
pub use feedback::{
    CYBERGRASP_FINGERS, CYBERGRASP_MAX_N, CyberGraspDouble, Haptics, OPERATOR_FINGERS,
    cybergrasp_forces, finger_routing,
};
pub use glove::{FingertipGlove, GloveToHand};
pub use impedance::{Impedance, ImpedanceParams};
pub use mapping::{JointMap, Row};
pub use model::{Drive, Finger, HandModel, Joint, Palm, joint_angle};
pub use preshape::{Preshape, Preshapes, SEED001_PRESHAPES};
pub use retarget::FingertipRetarget;
