#![doc = include_str!("../README.md")]

mod controller;
mod coupling;
mod gestures;
mod puck;

pub use controller::{Fuzzy, JointVelocityController, MappingError, Piecewise};
pub use coupling::Coupling;
pub use gestures::{
    ARM_JOINTS, GestureMap, Gripper, Intent, IntentMapper, LEFT_GRIPPER, LEFT_RING, TABLE1,
};
pub use puck::{PuckError, PuckParams, TcpTarget};
