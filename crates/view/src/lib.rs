#![doc = include_str!("../README.md")]

pub mod inspect;
pub mod live;
pub mod plot;
pub mod report;
pub mod surface;
