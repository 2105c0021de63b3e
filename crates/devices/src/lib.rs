#![doc = include_str!("../README.md")]

pub mod cyberglove;
pub mod spacemouse;
pub mod udp;
