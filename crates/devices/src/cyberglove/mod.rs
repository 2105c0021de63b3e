//! CyberGlove II over serial: the protocol, the channel layout, the driver and its double.

mod double;
pub mod layout;
pub mod protocol;
mod serial;

pub use double::{Fault, GloveDouble};
pub use protocol::{Event, Format, ProtocolError, Record, StreamParser};
pub use serial::{CyberGlove, GloveStats, Mode, Options};
