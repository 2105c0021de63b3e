//! Universal Robots: the RTDE protocol, a client, the arm driver, Gauntlet's URScript, and a
//! fake controller for tests and demos.

mod arm;
mod client;
mod fake;
pub mod rtde;
pub mod script;
pub mod vars;

pub use arm::{UrOptions, UrRtdeArm};
pub use client::RtdeClient;
pub use fake::{FakeUr, FakeUrConfig, TICK_S};
