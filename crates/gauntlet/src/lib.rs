//! Gauntlet: teleoperation of robot arms and hands from data gloves.
//!
//! This crate is the command-line program and the scenarios it runs; the parts live in the
//! `gauntlet-*` crates (see the workspace README). [`scenarios`] holds the scenarios, one per file,
//! [`pipeline::Pipeline`] is seed 000's operator-side pipeline.

pub mod autograsp;
pub mod calibrate;
pub mod config;
pub mod devices;
pub mod exit;
pub mod experiment;
pub mod inspect;
pub mod live;
pub mod mine;
pub mod pipeline;
pub mod plot;
pub mod remote;
pub mod replay;
pub mod report;
pub mod robots;
pub mod scenarios;
pub mod soak;
pub mod surface;
pub mod text;
pub mod tools;
