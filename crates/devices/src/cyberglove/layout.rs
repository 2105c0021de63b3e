//! Which CyberGlove sensor feeds which of Gauntlet's 20 glove channels.
//!
//! Gauntlet's channels are per finger — spread, MCP, PIP, DIP (`gauntlet_core::channel`) —
//! while the CyberGlove measures abduction *between* neighbouring fingers and has no DIP sensors
//! in its 18-sensor version. The choices, each a row below:
//! - a finger's spread is the abduction sensor on its side away from the middle finger
//!   (thumb ← thumb–index, index ← middle–index, ring ← ring–middle, little ← little–ring);
//!   the middle finger, which abduction is measured against, shares the middle–index sensor;
//! - the thumb's fourth channel (`thumb_dip`) carries the thumb roll sensor;
//! - on an 18-sensor glove each DIP channel repeats its finger's PIP sensor (DIP follows PIP in
//!   a human finger, about ⅔ of it: the calibration scales it);
//! - palm arch and the two wrist sensors have no channel: they stay in the [`Record`].
//!
//! The 22-sensor order is `REFERENCES.md`'s; the 18-sensor order (thumb roll, MCP, IP,
//! abduction; index MCP, PIP; middle MCP, PIP, middle–index abduction; ring MCP, PIP,
//! ring–middle abduction; little MCP, PIP, little–ring abduction; palm arch, wrist pitch,
//! wrist yaw) is the CyberGlove II manual's as commonly reproduced, *not checked here*
//! against a device.

use gauntlet_core::GLOVE_CHANNELS;

use super::Record;

/// The names of a 22-sensor glove's sensors, in its own order (REFERENCES.md): the joint
/// names of a recorded CyberGlove stream.
pub const SENSOR_NAMES_22: [&str; 22] = [
    "thumb_roll",
    "thumb_mcp",
    "thumb_ip",
    "thumb_index_abduction",
    "index_mcp",
    "index_pip",
    "index_dip",
    "middle_mcp",
    "middle_pip",
    "middle_dip",
    "middle_index_abduction",
    "ring_mcp",
    "ring_pip",
    "ring_dip",
    "ring_middle_abduction",
    "little_mcp",
    "little_pip",
    "little_dip",
    "little_ring_abduction",
    "palm_arch",
    "wrist_pitch",
    "wrist_yaw",
];

/// Sensor index for each channel of a 22-sensor glove.
pub const LAYOUT_22: [usize; GLOVE_CHANNELS] = [
    3, 1, 2, 0, // thumb: thumb–index abduction, MCP, IP, roll
    10, 4, 5, 6, // index: middle–index abduction, MCP, PIP, DIP
    10, 7, 8, 9, // middle: middle–index abduction, MCP, PIP, DIP
    14, 11, 12, 13, // ring: ring–middle abduction, MCP, PIP, DIP
    18, 15, 16, 17, // little: little–ring abduction, MCP, PIP, DIP
];

/// Sensor index for each channel of an 18-sensor glove (no DIP sensors).
pub const LAYOUT_18: [usize; GLOVE_CHANNELS] = [
    3, 1, 2, 0, // thumb
    8, 4, 5, 5, // index: DIP ← PIP
    8, 6, 7, 7, // middle
    11, 9, 10, 10, // ring
    14, 12, 13, 13, // little
];

/// The layout of a glove with `sensors` sensors (18 or 22).
pub fn layout(sensors: usize) -> &'static [usize; GLOVE_CHANNELS] {
    if sensors == 18 {
        &LAYOUT_18
    } else {
        &LAYOUT_22
    }
}

/// A record's sensors as Gauntlet's channels, in raw counts (1…254).
pub fn channels(record: &Record) -> [f64; GLOVE_CHANNELS] {
    let s = record.sensors();
    let map = layout(s.len());
    let mut out = [0.0; GLOVE_CHANNELS];
    for (o, &i) in out.iter_mut().zip(map) {
        *o = s.get(i).copied().map_or(f64::NAN, f64::from);
    }
    out
}

#[cfg(test)]
mod tests {
    use gauntlet_core::{Finger, FingerJoint, channel};

    use super::*;

    #[test]
    fn every_finger_sensor_of_a_22_sensor_glove_feeds_a_channel() {
        let mut used: Vec<usize> = LAYOUT_22.to_vec();
        used.sort_unstable();
        used.dedup();
        // All but palm arch (19) and the wrist (20, 21).
        assert_eq!(used, (0..19).collect::<Vec<_>>());
        let r = Record::new(&(1..=22).collect::<Vec<u8>>(), None, None);
        let c = channels(&r);
        assert_eq!(c[channel(Finger::Index, FingerJoint::Dip)], 7.0);
        assert_eq!(c[channel(Finger::Little, FingerJoint::Spread)], 19.0);
        assert_eq!(c[channel(Finger::Thumb, FingerJoint::Pip)], 3.0);
    }

    #[test]
    fn an_18_sensor_glove_repeats_pip_for_dip() {
        let r = Record::new(&(1..=18).collect::<Vec<u8>>(), None, None);
        let c = channels(&r);
        for f in [Finger::Index, Finger::Middle, Finger::Ring, Finger::Little] {
            assert_eq!(
                c[channel(f, FingerJoint::Dip)],
                c[channel(f, FingerJoint::Pip)]
            );
        }
        let mut used: Vec<usize> = LAYOUT_18.to_vec();
        used.sort_unstable();
        used.dedup();
        assert_eq!(used, (0..15).collect::<Vec<_>>());
        assert!(c.iter().all(|v| v.is_finite()));
    }
}
