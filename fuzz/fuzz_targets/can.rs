//! Any sequence of CAN frames: every parser (NMT, SDO both ways, PDO, the broadcast) answers
//! with a value or an error, and a CiA 402 drive and a broadcast DSP on the bus never panic
//! and keep their state machine's rules.
#![no_main]

use gauntlet_control::DriveParams;
use gauntlet_drivers::can::canopen::{NmtCommand, Sdo, pdo_u16_i32};
use gauntlet_drivers::can::cia402::{Cia402Drive, State};
use gauntlet_drivers::can::{CanFrame, CanId, CanNode, broadcast};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(mut drive) = Cia402Drive::new(5, DriveParams::embedded(), 1e-3) else { return };
    let mut dsp = broadcast::JointDsp::new(3);
    let mut replies = Vec::new();
    // Each record: 2 id bytes (top bit: extended), 1 length byte, then the data.
    let mut rest = data;
    while rest.len() >= 3 {
        let raw = u32::from(u16::from_le_bytes([rest[0], rest[1]]));
        let id = if raw & 0x8000 != 0 { CanId::Extended(raw & 0x7FFF) } else { CanId::Standard((raw & 0x7FF) as u16) };
        let n = usize::from(rest[2] % 9).min(rest.len() - 3);
        let Ok(f) = CanFrame::new(id, &rest[3..3 + n]) else { break };
        rest = &rest[3 + n..];
        let _ = NmtCommand::parse(&f);
        let _ = Sdo::parse(&f, false);
        let _ = Sdo::parse(&f, true);
        let _ = pdo_u16_i32(&f);
        let _ = broadcast::decode(&f, 3);
        let before = drive.state;
        drive.receive(&f, &mut replies);
        dsp.receive(&f, &mut replies);
        if before == State::Fault {
            assert!(matches!(drive.state, State::Fault | State::SwitchOnDisabled));
        }
        assert!(drive.drive.angle.is_finite() && drive.drive.velocity.is_finite());
        replies.clear();
    }
});
