#![doc = include_str!("../README.md")]

mod chain;

pub use chain::{Chain, JointKind, JointLimit, KinematicsError};
