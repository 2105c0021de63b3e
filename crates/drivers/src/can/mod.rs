//! The CAN field bus: frames, their exact length on the wire, a bus trait with an in-memory
//! implementation (and SocketCAN behind the `socketcan` feature), seed 003's broadcast
//! frames and CANopen CiA 402.

mod bus;
mod frame;
mod timing;

pub mod broadcast;
pub mod canopen;
pub mod cia402;
#[cfg(feature = "socketcan")]
mod socket;

pub use bus::{CanBus, CanNode, MemoryBus};
pub use frame::{CanError, CanFrame, CanId};
#[cfg(feature = "socketcan")]
pub use socket::SocketCanBus;
pub use timing::{crc15, frame_bits, stuff_bits_worst_case, unstuffed_bits};
