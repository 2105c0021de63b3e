#![doc = include_str!("../README.md")]

pub mod autograsp;
pub mod experiment;
pub mod mine;
pub mod soak;
pub mod sweep;
pub mod tools;
