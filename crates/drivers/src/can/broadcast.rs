//! Seed 003's broadcast: the central controller puts every joint's command of one scan on the
//! bus at once, and each joint's DSP picks out its own ("a single CAN data frame … each
//! distributed DSP-based joint controller … listens for messages containing its assigned
//! data").
//!
//! A command is a drive voltage in 1 mV steps as a little-endian i16 (±32.767 V). Twelve or
//! more joints do not fit one classic 8-byte frame: four go in each frame, frames
//! `BASE_ID + k` for joints 4k…4k+3, sent back to back in the same scan — 3 frames for 12
//! joints. The layout is `assets/can/seed003_broadcast.dbc`, whose `cantools` encodings the
//! tests reproduce byte for byte. (CAN FD would carry 12 commands in one 24-byte frame; with
//! classic CAN at 1 Mbit/s the three frames take ≈ 0.35 ms, `frame_bits`.)

use super::{CanError, CanFrame, CanId, CanNode};

/// Identifier of the first frame (joints 0–3).
pub const BASE_ID: u16 = 0x100;
/// Joints per frame.
pub const JOINTS_PER_FRAME: usize = 4;
/// Most joints the scheme addresses (frames 0x100–0x10F).
pub const MAX_JOINTS: usize = 64;
/// Volts per count.
pub const VOLTS_PER_COUNT: f64 = 0.001;

/// The frames of one scan.
pub fn encode(volts: &[f64]) -> Result<Vec<CanFrame>, CanError> {
    if volts.len() > MAX_JOINTS {
        return Err(CanError::Range {
            what: "joints".into(),
            value: volts.len() as f64,
            range: "1 to 64",
        });
    }
    let mut out = Vec::with_capacity(volts.len().div_ceil(JOINTS_PER_FRAME));
    for (k, chunk) in volts.chunks(JOINTS_PER_FRAME).enumerate() {
        let mut data = [0u8; 8];
        for (j, v) in chunk.iter().enumerate() {
            let counts = (v / VOLTS_PER_COUNT).round();
            if !(counts >= f64::from(i16::MIN) && counts <= f64::from(i16::MAX)) {
                return Err(CanError::Range {
                    what: format!("joint {} command (V)", k * JOINTS_PER_FRAME + j),
                    value: *v,
                    range: "−32.768 V to 32.767 V",
                });
            }
            data[2 * j..2 * j + 2].copy_from_slice(&(counts as i16).to_le_bytes());
        }
        // Unused slots of the last frame are sent as 0 V.
        out.push(CanFrame::standard(BASE_ID + k as u16, &data)?);
    }
    Ok(out)
}

/// Joint `joint`'s command in `frame`, if the frame carries it.
pub fn decode(frame: &CanFrame, joint: usize) -> Result<Option<f64>, CanError> {
    let k = joint / JOINTS_PER_FRAME;
    if frame.id() != CanId::Standard(BASE_ID + k as u16) || joint >= MAX_JOINTS {
        return Ok(None);
    }
    if frame.data().len() != 8 {
        return Err(frame.malformed(
            "broadcast",
            format!("{} data bytes, 8 expected", frame.data().len()),
        ));
    }
    let j = joint % JOINTS_PER_FRAME;
    let raw = i16::from_le_bytes([frame.data()[2 * j], frame.data()[2 * j + 1]]);
    Ok(Some(f64::from(raw) * VOLTS_PER_COUNT))
}

/// A joint's DSP on the bus: it keeps the last command addressed to it, and counts frames it
/// could not read.
#[derive(Debug, Clone, PartialEq)]
pub struct JointDsp {
    /// Which joint.
    pub joint: usize,
    /// The last command received (V), `None` before the first.
    pub command: Option<f64>,
    /// Frames for this joint that were malformed.
    pub malformed: u64,
}

impl JointDsp {
    /// The DSP of `joint`.
    pub fn new(joint: usize) -> Self {
        Self {
            joint,
            command: None,
            malformed: 0,
        }
    }
}

impl CanNode for JointDsp {
    fn receive(&mut self, frame: &CanFrame, _replies: &mut Vec<CanFrame>) {
        match decode(frame, self.joint) {
            Ok(Some(v)) => self.command = Some(v),
            Ok(None) => {}
            Err(_) => self.malformed += 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn twelve_joints_take_three_frames_and_round_trip() {
        let v: Vec<f64> = (0..12).map(|j| j as f64 - 5.5).collect();
        let frames = encode(&v).expect("in range");
        assert_eq!(frames.len(), 3);
        for (j, want) in v.iter().enumerate() {
            let got = frames
                .iter()
                .find_map(|f| decode(f, j).expect("well formed"));
            assert_eq!(got, Some(*want));
        }
        assert!(encode(&[40.0]).is_err());
        assert!(encode(&[f64::NAN]).is_err());
        let short = CanFrame::standard(BASE_ID, &[0; 4]).expect("valid");
        assert!(decode(&short, 1).is_err());
        assert_eq!(decode(&short, 5).expect("not addressed"), None);
    }
}
