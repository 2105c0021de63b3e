//! The CiA 402 master: brings drives to Operation Enabled, runs them cycle by cycle (RPDO1,
//! SYNC, TPDO1), reads and writes their objects by SDO, and resets faults.

use super::{State, controlword_toward_enabled};
use crate::can::canopen::{NmtCommand, Sdo, abort, pdo_u16_i32};
use crate::can::{CanBus, CanError, CanFrame, CanId};

/// What the master knows of one drive after a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Feedback {
    /// Statusword of the last TPDO.
    pub statusword: u16,
    /// Position actual (counts).
    pub position: i32,
    /// The last EMCY code received, if any.
    pub emcy: Option<u16>,
    /// Whether a TPDO arrived this cycle.
    pub fresh: bool,
}

/// A CiA 402 master for drives at `nodes` on a bus.
#[derive(Debug)]
pub struct Cia402Master<B: CanBus> {
    /// The bus.
    pub bus: B,
    nodes: Vec<u8>,
    feedback: Vec<Feedback>,
    controlwords: Vec<u16>,
    /// Polls of `recv` a request waits for its answer (the in-memory bus answers at once).
    pub patience: usize,
}

impl<B: CanBus> Cia402Master<B> {
    /// A master for these node ids.
    pub fn new(bus: B, nodes: &[u8]) -> Self {
        Self {
            bus,
            nodes: nodes.to_vec(),
            feedback: vec![
                Feedback {
                    statusword: 0,
                    position: 0,
                    emcy: None,
                    fresh: false
                };
                nodes.len()
            ],
            controlwords: vec![0; nodes.len()],
            patience: 1000,
        }
    }

    /// The drives' feedback, in node order.
    pub fn feedback(&self) -> &[Feedback] {
        &self.feedback
    }

    fn absorb(&mut self, f: &CanFrame) {
        let CanId::Standard(id) = f.id() else { return };
        for (k, &n) in self.nodes.iter().enumerate() {
            let n = u16::from(n);
            if id == 0x180 + n {
                if let Ok((sw, pos)) = pdo_u16_i32(f) {
                    self.feedback[k] = Feedback {
                        statusword: sw,
                        position: pos,
                        fresh: true,
                        ..self.feedback[k]
                    };
                }
            } else if id == 0x080 + n && f.data().len() >= 2 {
                self.feedback[k].emcy = Some(u16::from_le_bytes([f.data()[0], f.data()[1]]));
            }
        }
    }

    fn sdo(&mut self, node: u8, request: Sdo) -> Result<Sdo, CanError> {
        let (index, sub) = match request {
            Sdo::Download { index, sub, .. } | Sdo::Upload { index, sub } => (index, sub),
            _ => (0, 0),
        };
        self.bus.send(&request.frame(node, false))?;
        for _ in 0..self.patience {
            let Some(f) = self.bus.recv()? else { continue };
            if f.id() != CanId::Standard(0x580 + u16::from(node)) {
                self.absorb(&f);
                continue;
            }
            return match Sdo::parse(&f, true)? {
                Sdo::Abort { code, .. } => Err(CanError::SdoAbort {
                    node,
                    index,
                    sub,
                    code,
                    meaning: abort::meaning(code),
                }),
                answer => Ok(answer),
            };
        }
        Err(CanError::Timeout {
            node,
            what: format!("SDO answer for {index:04x}:{sub}"),
            cycles: self.patience,
        })
    }

    /// Write an object of a drive.
    pub fn sdo_write(
        &mut self,
        node: u8,
        index: u16,
        sub: u8,
        bytes: &[u8],
    ) -> Result<(), CanError> {
        let mut value = [0u8; 4];
        let len = bytes.len().clamp(1, 4);
        value[..bytes.len().min(4)].copy_from_slice(&bytes[..bytes.len().min(4)]);
        self.sdo(
            node,
            Sdo::Download {
                index,
                sub,
                value,
                len: len as u8,
            },
        )
        .map(|_| ())
    }

    /// Read an object of a drive: its bytes.
    pub fn sdo_read(&mut self, node: u8, index: u16, sub: u8) -> Result<Vec<u8>, CanError> {
        match self.sdo(node, Sdo::Upload { index, sub })? {
            Sdo::UploadOk { value, len, .. } => Ok(value[..usize::from(len)].to_vec()),
            other => Err(CanError::Malformed {
                protocol: "SDO",
                id: 0x580 + u32::from(node),
                data: format!("{other:?}"),
                why: "not an upload response".into(),
            }),
        }
    }

    /// Reset communication, set every drive's mode of operation, start them (Operational).
    pub fn start(&mut self, mode: i8) -> Result<(), CanError> {
        self.bus.send(&NmtCommand::ResetCommunication.frame(0))?;
        while self.bus.recv()?.is_some() {}
        for n in self.nodes.clone() {
            self.sdo_write(n, 0x6060, 0, &mode.to_le_bytes())?;
        }
        self.bus.send(&NmtCommand::Start.frame(0))
    }

    /// One cycle: RPDO1 (controlword, target) to every drive, SYNC, the drives' TPDOs read.
    pub fn cycle(&mut self, controlwords: &[u16], targets: &[i32]) -> Result<(), CanError> {
        for fb in &mut self.feedback {
            fb.fresh = false;
        }
        for (k, &n) in self.nodes.iter().enumerate() {
            let cw = controlwords.get(k).copied().unwrap_or(0);
            let target = targets.get(k).copied().unwrap_or(self.feedback[k].position);
            self.bus.send(&crate::can::canopen::rpdo1(n, cw, target))?;
            self.controlwords[k] = cw;
        }
        self.bus.send(&crate::can::canopen::sync())?;
        while let Some(f) = self.bus.recv()? {
            self.absorb(&f);
        }
        Ok(())
    }

    /// Drive every node to Operation Enabled (resetting faults), holding each where it is;
    /// at most `cycles` cycles.
    pub fn enable(&mut self, cycles: usize) -> Result<(), CanError> {
        for _ in 0..cycles {
            let states: Vec<Option<State>> = self
                .feedback
                .iter()
                .map(|f| State::from_statusword(f.statusword))
                .collect();
            if self.feedback.iter().all(|f| f.fresh)
                && states.iter().all(|s| *s == Some(State::OperationEnabled))
            {
                return Ok(());
            }
            let cws: Vec<u16> = states
                .iter()
                .zip(&self.controlwords)
                .map(|(s, prev)| controlword_toward_enabled(s.unwrap_or(State::NotReady), *prev))
                .collect();
            let hold: Vec<i32> = self.feedback.iter().map(|f| f.position).collect();
            self.cycle(&cws, &hold)?;
        }
        let k = self
            .feedback
            .iter()
            .position(|f| State::from_statusword(f.statusword) != Some(State::OperationEnabled))
            .unwrap_or(0);
        Err(CanError::Timeout {
            node: self.nodes.get(k).copied().unwrap_or(0),
            what: "Operation Enabled".into(),
            cycles,
        })
    }
}
