//! Linux SocketCAN (the `socketcan` feature), for a lab with a CAN adapter (`can0`, or a
//! `vcan` interface where the kernel has it — this build machine's has not).

use socketcan::{CanSocket, EmbeddedFrame, ExtendedId, Frame, Id, Socket, StandardId};

use super::{CanBus, CanError, CanFrame, CanId};

/// A SocketCAN interface, non-blocking.
pub struct SocketCanBus {
    socket: CanSocket,
    interface: String,
}

impl std::fmt::Debug for SocketCanBus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SocketCanBus({})", self.interface)
    }
}

impl SocketCanBus {
    /// Open `interface` (e.g. `can0`).
    pub fn open(interface: &str) -> Result<Self, CanError> {
        let io = |e: std::io::Error| CanError::Io {
            interface: interface.to_owned(),
            message: e.to_string(),
        };
        let socket = CanSocket::open(interface).map_err(io)?;
        socket.set_nonblocking(true).map_err(io)?;
        Ok(Self {
            socket,
            interface: interface.to_owned(),
        })
    }

    fn io(&self, e: std::io::Error) -> CanError {
        CanError::Io {
            interface: self.interface.clone(),
            message: e.to_string(),
        }
    }
}

impl CanBus for SocketCanBus {
    fn send(&mut self, frame: &CanFrame) -> Result<(), CanError> {
        let id: Id = match frame.id() {
            CanId::Standard(v) => StandardId::new(v).map(Id::Standard),
            CanId::Extended(v) => ExtendedId::new(v).map(Id::Extended),
        }
        .ok_or(CanError::Id(frame.id().raw()))?;
        let f = socketcan::CanFrame::new(id, frame.data())
            .ok_or(CanError::Length(frame.data().len()))?;
        self.socket.write_frame(&f).map_err(|e| self.io(e))
    }

    fn recv(&mut self) -> Result<Option<CanFrame>, CanError> {
        match self.socket.read_frame() {
            Ok(f) => {
                let id = match f.id() {
                    Id::Standard(s) => CanId::Standard(s.as_raw()),
                    Id::Extended(e) => CanId::Extended(e.as_raw()),
                };
                if f.is_remote_frame() || f.is_error_frame() {
                    return Ok(None);
                }
                CanFrame::new(id, f.data()).map(Some)
            }
            Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => Ok(None),
            Err(e) => Err(self.io(e)),
        }
    }
}
