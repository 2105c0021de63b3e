#![doc = include_str!("../README.md")]

pub mod action;
pub mod config;
pub mod denials;
pub mod keys;
mod link;
pub mod msg;

use std::path::PathBuf;

pub use action::{HandAction, HandClient, HandFeedback, HandGoal, HandResult, HandServer};
pub use config::{Credentials, KeyFiles, OPERATOR, VIEWER, make_keys};
pub use link::{Received, RobotLink, ZenohArm};

/// What can go wrong on the link.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NetError {
    /// A credentials file that cannot be read or is not `user:password`.
    #[error("{path}: {why}", path = .path.display())]
    Credentials {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        why: String,
    },
    /// Zenoh refused or failed.
    #[error("{what}: {why}")]
    Zenoh {
        /// What was being done.
        what: String,
        /// Zenoh's reason.
        why: String,
    },
    /// No robot answered.
    #[error(
        "{at}: no robot state within {waited_s} s (is `gauntlet robot` running there, and are these credentials in its dictionary?)"
    )]
    NoRobot {
        /// Where.
        at: String,
        /// How long it waited.
        waited_s: f64,
    },
    /// Making keys failed.
    #[error("keys: {0}")]
    Keys(String),
}
