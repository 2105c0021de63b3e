//! Classic CAN 2.0 data frames (standard 11-bit and extended 29-bit identifiers, 0–8 bytes).

/// An identifier.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum CanId {
    /// 11 bits (CAN 2.0A, and 2.0B's base format).
    Standard(u16),
    /// 29 bits (CAN 2.0B's extended format).
    Extended(u32),
}

impl CanId {
    /// The raw value.
    pub fn raw(self) -> u32 {
        match self {
            CanId::Standard(id) => u32::from(id),
            CanId::Extended(id) => id,
        }
    }
}

/// What can go wrong on the bus or in a frame.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CanError {
    /// An identifier beyond its format's bits.
    #[error("CAN identifier 0x{0:x} does not fit its format (11 bits standard, 29 extended)")]
    Id(u32),
    /// More than 8 data bytes.
    #[error("a classic CAN frame carries at most 8 data bytes, not {0}")]
    Length(usize),
    /// A value that the frame format cannot carry.
    #[error("{what} = {value} is outside what the frame carries ({range})")]
    Range {
        /// Which value.
        what: String,
        /// The value.
        value: f64,
        /// The range it must fall in.
        range: &'static str,
    },
    /// A frame that does not parse as the protocol says.
    #[error("malformed {protocol} frame 0x{id:03x} [{data}]: {why}")]
    Malformed {
        /// Protocol (SDO, PDO, NMT, …).
        protocol: &'static str,
        /// Identifier.
        id: u32,
        /// The data, hex.
        data: String,
        /// What is wrong.
        why: String,
    },
    /// A CANopen device refused a request.
    #[error("node {node}: SDO {index:04x}:{sub} aborted with 0x{code:08x} ({meaning})")]
    SdoAbort {
        /// Node id.
        node: u8,
        /// Object index.
        index: u16,
        /// Sub-index.
        sub: u8,
        /// Abort code (CiA 301).
        code: u32,
        /// What it means.
        meaning: &'static str,
    },
    /// No answer in time.
    #[error("node {node}: no {what} within {cycles} cycles")]
    Timeout {
        /// Node id.
        node: u8,
        /// What was awaited.
        what: String,
        /// How long.
        cycles: usize,
    },
    /// The adapter failed (SocketCAN).
    #[error("CAN interface {interface}: {message}")]
    Io {
        /// Interface name.
        interface: String,
        /// The OS error.
        message: String,
    },
}

/// A data frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CanFrame {
    id: CanId,
    len: u8,
    data: [u8; 8],
}

impl CanFrame {
    /// A frame, checked.
    pub fn new(id: CanId, data: &[u8]) -> Result<Self, CanError> {
        match id {
            CanId::Standard(v) if v > 0x7FF => return Err(CanError::Id(u32::from(v))),
            CanId::Extended(v) if v > 0x1FFF_FFFF => return Err(CanError::Id(v)),
            _ => {}
        }
        if data.len() > 8 {
            return Err(CanError::Length(data.len()));
        }
        let mut d = [0u8; 8];
        d[..data.len()].copy_from_slice(data);
        Ok(Self {
            id,
            len: data.len() as u8,
            data: d,
        })
    }

    /// A standard-format frame.
    pub fn standard(id: u16, data: &[u8]) -> Result<Self, CanError> {
        Self::new(CanId::Standard(id), data)
    }

    /// The identifier.
    pub fn id(&self) -> CanId {
        self.id
    }

    /// The data bytes.
    pub fn data(&self) -> &[u8] {
        &self.data[..usize::from(self.len)]
    }

    /// The data as hex, for messages.
    pub fn hex(&self) -> String {
        self.data()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// A "malformed" error about this frame.
    pub fn malformed(&self, protocol: &'static str, why: impl Into<String>) -> CanError {
        CanError::Malformed {
            protocol,
            id: self.id.raw(),
            data: self.hex(),
            why: why.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identifiers_and_lengths_are_checked() {
        assert!(CanFrame::standard(0x7FF, &[0; 8]).is_ok());
        assert_eq!(CanFrame::standard(0x800, &[]), Err(CanError::Id(0x800)));
        assert!(CanFrame::new(CanId::Extended(0x1FFF_FFFF), &[]).is_ok());
        assert!(CanFrame::new(CanId::Extended(0x2000_0000), &[]).is_err());
        assert_eq!(CanFrame::standard(1, &[0; 9]), Err(CanError::Length(9)));
        let f = CanFrame::standard(0x605, &[0x2f, 0x60]).expect("valid");
        assert_eq!(f.data(), &[0x2f, 0x60]);
        assert_eq!(f.hex(), "2f 60");
    }
}
