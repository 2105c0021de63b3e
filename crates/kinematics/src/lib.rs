#![doc = include_str!("../README.md")]

mod chain;
mod ik;

pub use chain::{Chain, JointKind, JointLimit, KinematicsError};
pub use ik::{
    DlsIk, IkSolution, condition_number, fallback_starts, manipulability, pose_error,
    singular_values, split,
};
