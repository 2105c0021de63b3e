#![doc = include_str!("../README.md")]
//!
//! ```
//! use gauntlet_drivers::can::{CanBus, CanFrame, MemoryBus, broadcast};
//!
//! let mut bus = MemoryBus::new(1_000_000);
//! for frame in broadcast::encode(&[1.0, -2.5, 12.0]).expect("in range") {
//!     bus.send(&frame).expect("sent");
//! }
//! assert_eq!(bus.frames_sent(), 1);
//! ```

pub mod can;
pub mod ur;
