//! CiA 402 drives on CANopen: the device state machine (controlword 0x6040 → statusword
//! 0x6041), a simulated finger-joint drive that implements it as a CAN node (NMT, SDO server,
//! synchronous RPDO/TPDO, cyclic synchronous position (mode 8) and velocity (mode 9), following-
//! error fault, EMCY), and a master that brings drives to Operation Enabled, runs them cycle by
//! cycle and resets faults. Controlwords and statusword masks are canopen's (`p402.py`
//! `TRANSITIONTABLE`, `SW_MASK`); the tests compare them with the fixture.

use gauntlet_control::{Drive, DriveParams, JointController, Pid, PidGains};

use super::canopen::{NmtCommand, NmtState, Sdo, abort, emcy, heartbeat, pdo_u16_i32, tpdo1};
use super::{CanError, CanFrame, CanId, CanNode};

mod master;

pub use master::{Cia402Master, Feedback};

/// Device states (CiA 402 Fig. 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// Not ready to switch on.
    NotReady,
    /// Switch on disabled.
    SwitchOnDisabled,
    /// Ready to switch on.
    ReadyToSwitchOn,
    /// Switched on.
    SwitchedOn,
    /// Operation enabled: the drive follows its targets.
    OperationEnabled,
    /// Quick stop active: braking.
    QuickStopActive,
    /// Fault reaction active: braking after a fault.
    FaultReactionActive,
    /// Fault.
    Fault,
}

/// Remote bit (9): the drive obeys the bus.
const REMOTE: u16 = 0x0200;
/// Voltage enabled bit (4).
const VOLTAGE: u16 = 0x0010;

impl State {
    /// The statusword the drive reports in this state.
    pub fn statusword(self) -> u16 {
        REMOTE
            | match self {
                State::NotReady => 0x00,
                State::SwitchOnDisabled => 0x40,
                State::ReadyToSwitchOn => 0x21,
                State::SwitchedOn => 0x23 | VOLTAGE,
                State::OperationEnabled => 0x27 | VOLTAGE,
                State::QuickStopActive => 0x07 | VOLTAGE,
                State::FaultReactionActive => 0x0F | VOLTAGE,
                State::Fault => 0x08,
            }
    }

    /// The state a statusword reports (CiA 402 Table 30's masks).
    pub fn from_statusword(sw: u16) -> Option<Self> {
        let s = sw & 0x6F;
        let f = sw & 0x4F;
        Some(match () {
            _ if f == 0x00 => State::NotReady,
            _ if f == 0x40 => State::SwitchOnDisabled,
            _ if s == 0x21 => State::ReadyToSwitchOn,
            _ if s == 0x23 => State::SwitchedOn,
            _ if s == 0x27 => State::OperationEnabled,
            _ if s == 0x07 => State::QuickStopActive,
            _ if f == 0x0F => State::FaultReactionActive,
            _ if f == 0x08 => State::Fault,
            _ => return None,
        })
    }

    /// The state a controlword moves this state to (`previous`: the last controlword, for the
    /// fault reset's rising edge). Automatic transitions (braking done) are the drive's.
    pub fn next(self, cw: u16, previous: u16) -> Self {
        use State::*;
        let fault_reset = cw & 0x80 != 0 && previous & 0x80 == 0;
        if self == Fault {
            return if fault_reset { SwitchOnDisabled } else { Fault };
        }
        if matches!(self, NotReady | FaultReactionActive) {
            return self;
        }
        let disable_voltage = cw & 0x02 == 0;
        let quick_stop = cw & 0x06 == 0x02;
        let shutdown = cw & 0x87 == 0x06;
        let switch_on = cw & 0x8F == 0x07;
        let enable = cw & 0x8F == 0x0F;
        match self {
            _ if disable_voltage => SwitchOnDisabled,
            OperationEnabled if quick_stop => QuickStopActive,
            // Quick-stop option code 6: brake and stay; enable operation resumes (16).
            QuickStopActive if enable => OperationEnabled,
            QuickStopActive => QuickStopActive,
            _ if quick_stop => SwitchOnDisabled,
            SwitchOnDisabled if shutdown => ReadyToSwitchOn,
            SwitchedOn | OperationEnabled if shutdown => ReadyToSwitchOn,
            ReadyToSwitchOn if switch_on => SwitchedOn,
            OperationEnabled if switch_on => SwitchedOn,
            ReadyToSwitchOn | SwitchedOn if enable => OperationEnabled,
            s => s,
        }
    }
}

/// The controlword a master sends to move a drive from `from` toward Operation Enabled
/// (canopen's `TRANSITIONTABLE` entries for the path 2 → 3 → 4, and 15 after a fault).
pub fn controlword_toward_enabled(from: State, previous: u16) -> u16 {
    match from {
        State::SwitchOnDisabled | State::NotReady => 0x0006,
        State::ReadyToSwitchOn => 0x0007,
        State::SwitchedOn | State::OperationEnabled => 0x000F,
        State::QuickStopActive | State::FaultReactionActive => 0x0000,
        // A rising edge of bit 7: 0x0000 first if it was already set.
        State::Fault if previous & 0x80 != 0 => 0x0000,
        State::Fault => 0x0080,
    }
}

/// Modes of operation (0x6060).
pub const MODE_CSP: i8 = 8;
/// Cyclic synchronous velocity.
pub const MODE_CSV: i8 = 9;

/// EMCY code of a following error (CiA 402).
pub const FOLLOWING_ERROR: u16 = 0x8611;

/// A simulated CiA 402 finger-joint drive: a [`Drive`] under a local position (CSP) or
/// velocity (CSV) loop run on every SYNC.
#[derive(Debug, Clone)]
pub struct Cia402Drive {
    /// Node id (1–127).
    pub node: u8,
    /// NMT state.
    pub nmt: NmtState,
    /// Device state.
    pub state: State,
    /// Mode of operation.
    pub mode: i8,
    /// The mechanism.
    pub drive: Drive,
    /// SYNC period (s).
    pub period_s: f64,
    /// Following-error limit (rad) in CSP; beyond it for `FOLLOWING_CYCLES` cycles: fault.
    pub following_limit_rad: f64,
    /// Heartbeat period (ms, 0 off).
    pub heartbeat_ms: u16,
    controlword: u16,
    latched: Option<(u16, i32)>,
    latched_velocity: Option<(u16, i32)>,
    target: i32,
    target_velocity: i32,
    position_loop: Pid,
    velocity_loop: Pid,
    following_cycles: u32,
    braking_cycles: u32,
    since_heartbeat_ms: f64,
    /// Faults seen (EMCY codes), most recent last.
    pub faults: Vec<u16>,
}

/// Longest fault reaction (s): braking ends at standstill or after this, then Fault.
pub const FAULT_REACTION_S: f64 = 0.1;

/// Cycles beyond the following-error limit before the drive faults.
pub const FOLLOWING_CYCLES: u32 = 20;

impl Cia402Drive {
    /// A drive at node `node`, powered up (Switch on disabled, Pre-operational).
    pub fn new(node: u8, params: DriveParams, period_s: f64) -> Result<Self, CanError> {
        let bad = |what: &str, v: f64| CanError::Range {
            what: what.into(),
            value: v,
            range: "node 1–127, period 0.1–100 ms",
        };
        if !(1..=127).contains(&node) {
            return Err(bad("node", f64::from(node)));
        }
        if !(1e-4..=0.1).contains(&period_s) {
            return Err(bad("period_s", period_s));
        }
        let limit = params.motor.supply_v;
        let pid = |g| Pid::new(g, period_s, limit).map_err(|_| bad("period_s", period_s));
        Ok(Self {
            node,
            nmt: NmtState::PreOperational,
            state: State::SwitchOnDisabled,
            mode: 0,
            drive: Drive::new(params),
            period_s,
            following_limit_rad: 0.3,
            heartbeat_ms: 0,
            controlword: 0,
            latched: None,
            latched_velocity: None,
            target: 0,
            target_velocity: 0,
            position_loop: pid(PidGains {
                kp: 40.0,
                ki: 200.0,
                kd: 0.5,
            })?,
            velocity_loop: pid(PidGains {
                kp: 2.0,
                ki: 20.0,
                kd: 0.0,
            })?,
            following_cycles: 0,
            braking_cycles: 0,
            since_heartbeat_ms: 0.0,
            faults: Vec::new(),
        })
    }

    /// Encoder counts per joint radian.
    pub fn counts_per_rad(&self) -> f64 {
        1.0 / self.drive.params.count_rad()
    }

    /// Position actual (counts).
    pub fn position(&self) -> i32 {
        (self.drive.measured() * self.counts_per_rad()).round() as i32
    }

    fn velocity_counts(&self) -> i32 {
        (self.drive.velocity * self.counts_per_rad()).round() as i32
    }

    /// Make the drive fault now (e.g. a test's injected over-current), with this EMCY code.
    pub fn inject_fault(&mut self, code: u16, replies: &mut Vec<CanFrame>) {
        self.fault(code, replies);
    }

    fn fault(&mut self, code: u16, replies: &mut Vec<CanFrame>) {
        if matches!(self.state, State::Fault | State::FaultReactionActive) {
            return;
        }
        self.state = State::FaultReactionActive;
        self.braking_cycles = 0;
        self.following_cycles = 0;
        self.faults.push(code);
        replies.push(emcy(self.node, code, 0x01));
    }

    fn apply_controlword(&mut self, cw: u16) {
        let before = self.state;
        self.state = self.state.next(cw, self.controlword);
        self.controlword = cw;
        if self.state == State::OperationEnabled && before != State::OperationEnabled {
            // Enabling holds where the joint is: no jump to a stale target.
            self.target = self.position();
            self.target_velocity = 0;
            self.position_loop.reset();
            self.velocity_loop.reset();
        }
    }

    fn read(&self, index: u16) -> Option<([u8; 4], u8)> {
        let w = |v: &[u8]| {
            let mut b = [0u8; 4];
            b[..v.len()].copy_from_slice(v);
            Some((b, v.len() as u8))
        };
        match index {
            0x1000 => w(&0x0002_0192u32.to_le_bytes()),
            0x1017 => w(&self.heartbeat_ms.to_le_bytes()),
            0x6040 => w(&self.controlword.to_le_bytes()),
            0x6041 => w(&self.state.statusword().to_le_bytes()),
            0x6060 | 0x6061 => w(&self.mode.to_le_bytes()),
            0x6064 => w(&self.position().to_le_bytes()),
            0x606C => w(&self.velocity_counts().to_le_bytes()),
            0x607A => w(&self.target.to_le_bytes()),
            0x60FF => w(&self.target_velocity.to_le_bytes()),
            _ => None,
        }
    }

    /// Write an object; the abort code if refused.
    fn write(&mut self, index: u16, value: [u8; 4], len: u8) -> Result<(), u32> {
        let size = self.read(index).map(|(_, n)| n).ok_or(abort::NO_OBJECT)?;
        if matches!(index, 0x1000 | 0x6041 | 0x6061 | 0x6064 | 0x606C) {
            return Err(abort::READ_ONLY);
        }
        if len != size {
            return Err(abort::LENGTH);
        }
        let i32v = i32::from_le_bytes(value);
        match index {
            0x1017 => self.heartbeat_ms = u16::from_le_bytes([value[0], value[1]]),
            0x6040 => self.apply_controlword(u16::from_le_bytes([value[0], value[1]])),
            0x6060 => {
                let m = value[0] as i8;
                if ![0, MODE_CSP, MODE_CSV].contains(&m) {
                    return Err(abort::RANGE);
                }
                self.mode = m;
            }
            0x607A => self.target = i32v,
            0x60FF => self.target_velocity = i32v,
            _ => return Err(abort::READ_ONLY),
        }
        Ok(())
    }

    fn sdo(&mut self, f: &CanFrame, replies: &mut Vec<CanFrame>) {
        let answer = match Sdo::parse(f, false) {
            Ok(Sdo::Download {
                index,
                sub,
                value,
                len,
            }) => match (sub, self.write(index, value, len)) {
                (0, Ok(())) => Sdo::DownloadOk { index, sub },
                (0, Err(code)) => Sdo::Abort { index, sub, code },
                _ => Sdo::Abort {
                    index,
                    sub,
                    code: if self.read(index).is_some() {
                        abort::NO_SUB
                    } else {
                        abort::NO_OBJECT
                    },
                },
            },
            Ok(Sdo::Upload { index, sub }) => match (sub, self.read(index)) {
                (0, Some((value, len))) => Sdo::UploadOk {
                    index,
                    sub,
                    value,
                    len,
                },
                (_, Some(_)) => Sdo::Abort {
                    index,
                    sub,
                    code: abort::NO_SUB,
                },
                (_, None) => Sdo::Abort {
                    index,
                    sub,
                    code: abort::NO_OBJECT,
                },
            },
            // A client's abort ends nothing here (transfers are one frame).
            Ok(_) => return,
            Err(_) => {
                let d = f.data();
                let (index, sub) = if d.len() >= 4 {
                    (u16::from_le_bytes([d[1], d[2]]), d[3])
                } else {
                    (0, 0)
                };
                Sdo::Abort {
                    index,
                    sub,
                    code: abort::COMMAND,
                }
            }
        };
        replies.push(answer.frame(self.node, true));
    }

    /// One SYNC: latch the RPDOs, run the local loop for a period, report TPDO1.
    fn on_sync(&mut self, replies: &mut Vec<CanFrame>) {
        if let Some((cw, target)) = self.latched.take() {
            self.apply_controlword(cw);
            if self.state == State::OperationEnabled {
                self.target = target;
            }
        }
        if let Some((cw, v)) = self.latched_velocity.take() {
            self.apply_controlword(cw);
            if self.state == State::OperationEnabled {
                self.target_velocity = v;
            }
        }
        let cpr = self.counts_per_rad();
        let y = self.drive.measured();
        let volts = match self.state {
            State::OperationEnabled if self.mode == MODE_CSP => {
                let r = f64::from(self.target) / cpr;
                if (r - y).abs() > self.following_limit_rad {
                    self.following_cycles += 1;
                } else {
                    self.following_cycles = 0;
                }
                if self.following_cycles > FOLLOWING_CYCLES {
                    self.fault(FOLLOWING_ERROR, replies);
                    0.0
                } else {
                    self.position_loop.step(r, y)
                }
            }
            State::OperationEnabled if self.mode == MODE_CSV => self
                .velocity_loop
                .step(f64::from(self.target_velocity) / cpr, self.drive.velocity),
            State::QuickStopActive | State::FaultReactionActive => {
                // Brake to standstill; after a fault, then the automatic transition to Fault
                // (a quick stop stays braked: option code 6).
                self.braking_cycles += 1;
                let stopped = self.drive.velocity.abs() < 1e-2
                    || self.braking_cycles as f64 * self.period_s >= FAULT_REACTION_S;
                if stopped && self.state == State::FaultReactionActive {
                    self.state = State::Fault;
                    0.0
                } else {
                    self.velocity_loop.step(0.0, self.drive.velocity)
                }
            }
            _ => 0.0,
        };
        self.drive.step(volts, self.period_s);
        if self.nmt == NmtState::Operational {
            replies.push(tpdo1(self.node, self.state.statusword(), self.position()));
        }
        if self.heartbeat_ms > 0 {
            self.since_heartbeat_ms += self.period_s * 1e3;
            if self.since_heartbeat_ms + 1e-9 >= f64::from(self.heartbeat_ms) {
                self.since_heartbeat_ms = 0.0;
                replies.push(heartbeat(self.node, self.nmt));
            }
        }
    }
}

impl CanNode for Cia402Drive {
    fn receive(&mut self, f: &CanFrame, replies: &mut Vec<CanFrame>) {
        let CanId::Standard(id) = f.id() else { return };
        let node = u16::from(self.node);
        match id {
            0x000 => {
                let Ok(Some((cmd, to))) = NmtCommand::parse(f) else {
                    return;
                };
                if to != 0 && to != self.node {
                    return;
                }
                self.nmt = match cmd {
                    NmtCommand::Start => NmtState::Operational,
                    NmtCommand::Stop => NmtState::Stopped,
                    NmtCommand::PreOperational => NmtState::PreOperational,
                    NmtCommand::ResetNode | NmtCommand::ResetCommunication => {
                        if cmd == NmtCommand::ResetNode {
                            self.state = State::SwitchOnDisabled;
                            self.mode = 0;
                            self.controlword = 0;
                        }
                        replies.push(heartbeat(self.node, NmtState::BootUp));
                        NmtState::PreOperational
                    }
                };
            }
            0x080 if f.data().is_empty() && self.nmt != NmtState::Stopped => self.on_sync(replies),
            _ if id == 0x600 + node && self.nmt != NmtState::Stopped => self.sdo(f, replies),
            _ if id == 0x200 + node && self.nmt == NmtState::Operational => match pdo_u16_i32(f) {
                Ok(v) => self.latched = Some(v),
                // CiA 301: PDO not processed due to length error.
                Err(_) => replies.push(emcy(self.node, 0x8210, 0x11)),
            },
            _ if id == 0x300 + node && self.nmt == NmtState::Operational => match pdo_u16_i32(f) {
                Ok(v) => self.latched_velocity = Some(v),
                Err(_) => replies.push(emcy(self.node, 0x8210, 0x11)),
            },
            _ => {}
        }
    }
}
