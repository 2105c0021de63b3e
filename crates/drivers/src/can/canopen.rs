//! CANopen (CiA 301) frames as Gauntlet's CiA 402 master and its simulated drives exchange
//! them: NMT, SYNC, heartbeat, EMCY, expedited SDO, and PDOs. COB-IDs and command specifiers
//! are in `REFERENCES.md`; the tests compare every encoding with Python's `canopen`.

use super::{CanError, CanFrame, CanId};

/// SYNC's COB-ID.
pub const SYNC_ID: u16 = 0x080;

/// NMT commands (the first byte of a 0x000 frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NmtCommand {
    /// Enter Operational.
    Start = 0x01,
    /// Enter Stopped.
    Stop = 0x02,
    /// Enter Pre-operational.
    PreOperational = 0x80,
    /// Reset the node.
    ResetNode = 0x81,
    /// Reset communication.
    ResetCommunication = 0x82,
}

impl NmtCommand {
    /// The frame commanding `node` (0: every node).
    pub fn frame(self, node: u8) -> CanFrame {
        // Two bytes on id 0 always fit.
        CanFrame::standard(0x000, &[self as u8, node]).unwrap_or_else(|_| unreachable!())
    }

    /// Parse an NMT frame: (command, addressed node).
    pub fn parse(f: &CanFrame) -> Result<Option<(Self, u8)>, CanError> {
        if f.id() != CanId::Standard(0) {
            return Ok(None);
        }
        let &[cs, node] = f.data() else {
            return Err(f.malformed("NMT", "2 data bytes expected"));
        };
        let cmd = match cs {
            0x01 => NmtCommand::Start,
            0x02 => NmtCommand::Stop,
            0x80 => NmtCommand::PreOperational,
            0x81 => NmtCommand::ResetNode,
            0x82 => NmtCommand::ResetCommunication,
            other => return Err(f.malformed("NMT", format!("unknown command 0x{other:02x}"))),
        };
        Ok(Some((cmd, node)))
    }
}

/// NMT states as a heartbeat reports them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NmtState {
    /// Boot-up (sent once after a reset).
    BootUp = 0x00,
    /// Stopped.
    Stopped = 0x04,
    /// Operational: PDOs flow.
    Operational = 0x05,
    /// Pre-operational: SDO only.
    PreOperational = 0x7F,
}

/// The heartbeat (or boot-up) frame of `node`.
pub fn heartbeat(node: u8, state: NmtState) -> CanFrame {
    CanFrame::standard(0x700 + u16::from(node), &[state as u8]).unwrap_or_else(|_| unreachable!())
}

/// The SYNC frame.
pub fn sync() -> CanFrame {
    CanFrame::standard(SYNC_ID, &[]).unwrap_or_else(|_| unreachable!())
}

/// An emergency frame of `node`: error code, error register, and five manufacturer bytes.
pub fn emcy(node: u8, code: u16, register: u8) -> CanFrame {
    let c = code.to_le_bytes();
    CanFrame::standard(
        0x080 + u16::from(node),
        &[c[0], c[1], register, 0, 0, 0, 0, 0],
    )
    .unwrap_or_else(|_| unreachable!())
}

/// SDO abort codes Gauntlet's drives send (CiA 301 Table 22).
pub mod abort {
    /// Command specifier not valid or unknown.
    pub const COMMAND: u32 = 0x0504_0001;
    /// Attempt to write a read-only object.
    pub const READ_ONLY: u32 = 0x0601_0002;
    /// Object does not exist in the object dictionary.
    pub const NO_OBJECT: u32 = 0x0602_0000;
    /// Data type does not match, length of service parameter does not match.
    pub const LENGTH: u32 = 0x0607_0010;
    /// Value range of parameter exceeded.
    pub const RANGE: u32 = 0x0609_0030;
    /// Sub-index does not exist.
    pub const NO_SUB: u32 = 0x0609_0011;

    /// What a code means.
    pub fn meaning(code: u32) -> &'static str {
        match code {
            COMMAND => "command specifier not valid",
            READ_ONLY => "object is read-only",
            NO_OBJECT => "object does not exist",
            LENGTH => "length does not match",
            RANGE => "value out of range",
            NO_SUB => "sub-index does not exist",
            _ => "see CiA 301",
        }
    }
}

/// An expedited SDO request or response (segmented transfers are not used: every object the
/// drives have is at most 4 bytes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sdo {
    /// Client → server: write `len` bytes (1–4) of `value`.
    Download {
        /// Object index.
        index: u16,
        /// Sub-index.
        sub: u8,
        /// Little-endian value.
        value: [u8; 4],
        /// Bytes used.
        len: u8,
    },
    /// Server → client: the write succeeded.
    DownloadOk {
        /// Object index.
        index: u16,
        /// Sub-index.
        sub: u8,
    },
    /// Client → server: read.
    Upload {
        /// Object index.
        index: u16,
        /// Sub-index.
        sub: u8,
    },
    /// Server → client: the value read.
    UploadOk {
        /// Object index.
        index: u16,
        /// Sub-index.
        sub: u8,
        /// Little-endian value.
        value: [u8; 4],
        /// Bytes used.
        len: u8,
    },
    /// Either way: the transfer is aborted.
    Abort {
        /// Object index.
        index: u16,
        /// Sub-index.
        sub: u8,
        /// Abort code.
        code: u32,
    },
}

impl Sdo {
    /// The frame from the client (`0x600 + node`) or the server (`0x580 + node`).
    pub fn frame(&self, node: u8, from_server: bool) -> CanFrame {
        let id = if from_server { 0x580 } else { 0x600 } + u16::from(node);
        let mut d = [0u8; 8];
        let (cs, index, sub, payload) = match *self {
            Sdo::Download {
                index,
                sub,
                value,
                len,
            } => (0x23 | ((4 - len.clamp(1, 4)) << 2), index, sub, value),
            Sdo::DownloadOk { index, sub } => (0x60, index, sub, [0; 4]),
            Sdo::Upload { index, sub } => (0x40, index, sub, [0; 4]),
            Sdo::UploadOk {
                index,
                sub,
                value,
                len,
            } => (0x43 | ((4 - len.clamp(1, 4)) << 2), index, sub, value),
            Sdo::Abort { index, sub, code } => (0x80, index, sub, code.to_le_bytes()),
        };
        d[0] = cs;
        d[1..3].copy_from_slice(&index.to_le_bytes());
        d[3] = sub;
        d[4..8].copy_from_slice(&payload);
        CanFrame::standard(id, &d).unwrap_or_else(|_| unreachable!())
    }

    /// Parse an SDO frame of either direction (`from_server` says which the id was).
    pub fn parse(f: &CanFrame, from_server: bool) -> Result<Self, CanError> {
        let d = f.data();
        if d.len() != 8 {
            return Err(f.malformed("SDO", format!("{} data bytes, 8 expected", d.len())));
        }
        let index = u16::from_le_bytes([d[1], d[2]]);
        let sub = d[3];
        let mut value = [0u8; 4];
        value.copy_from_slice(&d[4..8]);
        let cs = d[0];
        // Expedited with the size indicated (e = 1, s = 1), or expedited with no size (4).
        let expedited_len = |cs: u8| {
            if cs & 0x03 == 0x03 {
                Some(4 - ((cs >> 2) & 0x03))
            } else if cs & 0x03 == 0x02 {
                Some(4)
            } else {
                None
            }
        };
        match (cs >> 5, from_server) {
            (4, _) if cs == 0x80 => Ok(Sdo::Abort {
                index,
                sub,
                code: u32::from_le_bytes(value),
            }),
            (1, false) => match expedited_len(cs) {
                Some(len) => Ok(Sdo::Download {
                    index,
                    sub,
                    value,
                    len,
                }),
                None => Err(f.malformed("SDO", "segmented download (only expedited is supported)")),
            },
            (2, false) if cs == 0x40 => Ok(Sdo::Upload { index, sub }),
            (3, true) if cs == 0x60 => Ok(Sdo::DownloadOk { index, sub }),
            (2, true) => match expedited_len(cs) {
                Some(len) => Ok(Sdo::UploadOk {
                    index,
                    sub,
                    value,
                    len,
                }),
                None => Err(f.malformed("SDO", "segmented upload (only expedited is supported)")),
            },
            _ => Err(f.malformed("SDO", format!("command specifier 0x{cs:02x}"))),
        }
    }
}

/// RPDO1 of the drives: controlword (u16) then target position (i32), as mapped by
/// 0x1600 = [0x6040 0010, 0x607A 0020].
pub fn rpdo1(node: u8, controlword: u16, target: i32) -> CanFrame {
    let mut d = [0u8; 6];
    d[..2].copy_from_slice(&controlword.to_le_bytes());
    d[2..].copy_from_slice(&target.to_le_bytes());
    CanFrame::standard(0x200 + u16::from(node), &d).unwrap_or_else(|_| unreachable!())
}

/// RPDO2 of the drives: controlword (u16) then target velocity (i32, counts/s).
pub fn rpdo2(node: u8, controlword: u16, velocity: i32) -> CanFrame {
    let mut d = [0u8; 6];
    d[..2].copy_from_slice(&controlword.to_le_bytes());
    d[2..].copy_from_slice(&velocity.to_le_bytes());
    CanFrame::standard(0x300 + u16::from(node), &d).unwrap_or_else(|_| unreachable!())
}

/// TPDO1 of the drives: statusword (u16) then position actual (i32), as mapped by
/// 0x1A00 = [0x6041 0010, 0x6064 0020].
pub fn tpdo1(node: u8, statusword: u16, position: i32) -> CanFrame {
    let mut d = [0u8; 6];
    d[..2].copy_from_slice(&statusword.to_le_bytes());
    d[2..].copy_from_slice(&position.to_le_bytes());
    CanFrame::standard(0x180 + u16::from(node), &d).unwrap_or_else(|_| unreachable!())
}

/// A 6-byte (u16, i32) PDO's values.
pub fn pdo_u16_i32(f: &CanFrame) -> Result<(u16, i32), CanError> {
    let d = f.data();
    if d.len() != 6 {
        return Err(f.malformed("PDO", format!("{} data bytes, 6 mapped", d.len())));
    }
    Ok((
        u16::from_le_bytes([d[0], d[1]]),
        i32::from_le_bytes([d[2], d[3], d[4], d[5]]),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sdo_round_trips_and_malformed_frames_are_named() {
        let cases = [
            Sdo::Download {
                index: 0x6060,
                sub: 0,
                value: [8, 0, 0, 0],
                len: 1,
            },
            Sdo::DownloadOk {
                index: 0x6060,
                sub: 0,
            },
            Sdo::Upload {
                index: 0x6041,
                sub: 0,
            },
            Sdo::UploadOk {
                index: 0x6041,
                sub: 0,
                value: [0x37, 2, 0, 0],
                len: 2,
            },
            Sdo::Abort {
                index: 0x2000,
                sub: 0,
                code: abort::NO_OBJECT,
            },
        ];
        for (k, s) in cases.iter().enumerate() {
            let server = matches!(k, 1 | 3 | 4);
            assert_eq!(Sdo::parse(&s.frame(5, server), server).expect("parses"), *s);
        }
        let short = CanFrame::standard(0x605, &[0x40, 0x41]).expect("valid");
        let e = Sdo::parse(&short, false).expect_err("short");
        assert!(
            e.to_string().contains("0x605") && e.to_string().contains("2 data bytes"),
            "{e}"
        );
        let segmented = CanFrame::standard(0x605, &[0x21, 0, 0x10, 0, 9, 0, 0, 0]).expect("valid");
        assert!(Sdo::parse(&segmented, false).is_err());
        let nmt = CanFrame::standard(0, &[0x07, 5]).expect("valid");
        assert!(NmtCommand::parse(&nmt).is_err());
        assert!(pdo_u16_i32(&CanFrame::standard(0x185, &[0; 5]).expect("valid")).is_err());
    }
}
