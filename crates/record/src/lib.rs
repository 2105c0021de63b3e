#![doc = include_str!("../README.md")]

pub mod cdr;
pub mod reader;
pub mod schema;
pub mod stream;
pub mod topic;
mod writer;

use std::path::PathBuf;

pub use reader::{
    ButtonsMsg, Contents, Damage, DecisionMsg, EventMsg, JointStateMsg, Message, NotMcap, PoseMsg,
    VerdictMsg, walk,
};
pub use stream::{JointField, Links, StreamKind, StreamSpec};
pub use writer::{FLUSH_EVERY, Mirror, Overflow, Recorder, RecordingInfo, RecordingStats, WIDTH};

/// Version of the recording layout (topics, schemas, metadata keys). A reader refuses to
/// replay a recording of another format version.
pub const FORMAT_VERSION: u32 = 1;

/// Errors from recording.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// The file could not be created or written.
    #[error("recording {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The MCAP writer failed.
    #[error("recording {path}: {source}")]
    Mcap {
        /// The file.
        path: PathBuf,
        /// Why.
        source: mcap::McapError,
    },
    /// The writer thread panicked.
    #[error("recording {path}: the writer thread panicked")]
    WriterPanicked {
        /// The file.
        path: PathBuf,
    },
}
