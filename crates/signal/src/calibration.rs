//! Per-operator calibration and the normalisation of seed 000 Eq. (1)–(2).
//!
//! Seed 000 Eq. (1), θ̂ = 2θ_c/θ_j − 1, is the θ_min = 0 case of
//! θ̂ = 2(θ − θ_min)/(θ_max − θ_min) − 1 (docs/design.md): straight is −1, fully bent +1.
//! The joint constraints of Eq. (2) (MCP 0–90°, PIP 0–110°, DIP 0–90°, spread −15…15°)
//! are clamps on the angle, so a sensor reading past its calibrated end never leaves [−1, 1].
//!
//! A calibration records, per hand and channel, the raw sensor value at the two ends of the
//! joint's constraint. It is stored as TOML:
//!
//! ```toml
//! operator = "alice"
//! [right]
//! index_pip = [112.0, 871.0]   # raw value straight, raw value fully bent
//! ```

use std::collections::BTreeMap;

use gauntlet_core::{ALL_JOINTS, FingerJoint, GLOVE_CHANNELS, Hand, channel_name};
use serde::{Deserialize, Serialize};

use crate::SignalError;

/// A joint's anatomical range (seed 000 Eq. 2), radians.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointConstraint {
    /// Lower end (straight, or full adduction), rad.
    pub min_rad: f64,
    /// Upper end (fully bent, or full abduction), rad.
    pub max_rad: f64,
}

/// The Eq. (2) constraint of a finger joint.
pub fn constraint_of(joint: FingerJoint) -> JointConstraint {
    let deg = |a: f64, b: f64| JointConstraint {
        min_rad: a.to_radians(),
        max_rad: b.to_radians(),
    };
    match joint {
        FingerJoint::Spread => deg(-15.0, 15.0),
        FingerJoint::Mcp => deg(0.0, 90.0),
        FingerJoint::Pip => deg(0.0, 110.0),
        FingerJoint::Dip => deg(0.0, 90.0),
    }
}

/// Raw sensor values at the two ends of one channel's joint constraint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelRange {
    /// Raw value at the constraint's lower end.
    pub raw_min: f64,
    /// Raw value at the constraint's upper end.
    pub raw_max: f64,
}

/// Calibration of one glove.
#[derive(Debug, Clone, PartialEq)]
pub struct HandCalibration {
    channels: [ChannelRange; GLOVE_CHANNELS],
}

impl HandCalibration {
    /// A calibration from per-channel ranges; every range must be finite with min < max.
    pub fn new(hand: Hand, channels: [ChannelRange; GLOVE_CHANNELS]) -> Result<Self, SignalError> {
        for (i, r) in channels.iter().enumerate() {
            if !(r.raw_min.is_finite() && r.raw_max.is_finite() && r.raw_min < r.raw_max) {
                return Err(SignalError::BadRange {
                    place: format!("[{hand}] {}", channel_name(i)),
                    min: r.raw_min,
                    max: r.raw_max,
                });
            }
        }
        Ok(Self { channels })
    }

    /// The range of channel `i`.
    pub fn range(&self, i: usize) -> ChannelRange {
        self.channels[i]
    }

    /// Normalise raw readings to [−1, 1] (Eq. 1 generalised, clamped by Eq. 2). A non-finite
    /// reading stays non-finite; the pipeline rejects such samples before they get here.
    pub fn normalise(&self, raw: &[f64], out: &mut [f64]) {
        for ((r, o), c) in raw.iter().zip(out.iter_mut()).zip(&self.channels) {
            let unit = ((r - c.raw_min) / (c.raw_max - c.raw_min)).clamp(0.0, 1.0);
            *o = 2.0 * unit - 1.0;
        }
    }

    /// Joint angle in radians of channel `i` for a raw reading, clamped to Eq. (2).
    pub fn angle_rad(&self, i: usize, raw: f64) -> f64 {
        let c = self.channels[i];
        let k = constraint_of(ALL_JOINTS[i % 4]);
        let unit = ((raw - c.raw_min) / (c.raw_max - c.raw_min)).clamp(0.0, 1.0);
        k.min_rad + unit * (k.max_rad - k.min_rad)
    }
}

/// Calibration of both gloves of one operator.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// Who this calibration is for.
    pub operator: String,
    /// Left glove.
    pub left: HandCalibration,
    /// Right glove.
    pub right: HandCalibration,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct CalibrationFile {
    operator: String,
    left: BTreeMap<String, [f64; 2]>,
    right: BTreeMap<String, [f64; 2]>,
}

impl Calibration {
    /// The calibration of `hand`.
    pub fn hand(&self, hand: Hand) -> &HandCalibration {
        match hand {
            Hand::Left => &self.left,
            Hand::Right => &self.right,
        }
    }

    /// Parse a calibration file; `source_name` (usually the path) is used in errors.
    pub fn from_toml(text: &str, source_name: &str) -> Result<Self, SignalError> {
        let file: CalibrationFile = toml::from_str(text).map_err(|e| SignalError::BadFile {
            source_name: source_name.to_owned(),
            message: e.to_string(),
        })?;
        let hand = |hand: Hand, table: &BTreeMap<String, [f64; 2]>| {
            let names: Vec<String> = (0..GLOVE_CHANNELS).map(channel_name).collect();
            if let Some(unknown) = table.keys().find(|k| !names.contains(k)) {
                return Err(SignalError::BadFile {
                    source_name: source_name.to_owned(),
                    message: format!(
                        "[{hand}] unknown channel `{unknown}` (expected one of {})",
                        names.join(", ")
                    ),
                });
            }
            let mut ranges = [ChannelRange {
                raw_min: 0.0,
                raw_max: 1.0,
            }; GLOVE_CHANNELS];
            for (i, name) in names.iter().enumerate() {
                let [raw_min, raw_max] = *table.get(name).ok_or_else(|| SignalError::BadFile {
                    source_name: source_name.to_owned(),
                    message: format!("[{hand}] missing channel `{name}`"),
                })?;
                ranges[i] = ChannelRange { raw_min, raw_max };
            }
            HandCalibration::new(hand, ranges).map_err(|e| match e {
                SignalError::BadRange { place, min, max } => SignalError::BadRange {
                    place: format!("{source_name} {place}"),
                    min,
                    max,
                },
                other => other,
            })
        };
        Ok(Self {
            operator: file.operator,
            left: hand(Hand::Left, &file.left)?,
            right: hand(Hand::Right, &file.right)?,
        })
    }

    /// The calibration as TOML text that [`Calibration::from_toml`] reads back.
    pub fn to_toml(&self) -> String {
        let table = |h: &HandCalibration| {
            (0..GLOVE_CHANNELS)
                .map(|i| {
                    (
                        channel_name(i),
                        [h.channels[i].raw_min, h.channels[i].raw_max],
                    )
                })
                .collect()
        };
        let file = CalibrationFile {
            operator: self.operator.clone(),
            left: table(&self.left),
            right: table(&self.right),
        };
        // Serialising plain maps of numbers cannot fail.
        toml::to_string(&file).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn uniform(min: f64, max: f64) -> Calibration {
        let r = [ChannelRange {
            raw_min: min,
            raw_max: max,
        }; GLOVE_CHANNELS];
        Calibration {
            operator: "t".into(),
            left: HandCalibration::new(Hand::Left, r).expect("valid"),
            right: HandCalibration::new(Hand::Right, r).expect("valid"),
        }
    }

    #[test]
    fn eq1_endpoints_and_eq2_clamps() {
        let c = uniform(100.0, 900.0);
        let mut out = [0.0; 4];
        c.right.normalise(&[100.0, 900.0, 500.0, 2000.0], &mut out);
        assert_eq!(out, [-1.0, 1.0, 0.0, 1.0]);
        c.right.normalise(&[-5.0, 300.0, f64::NAN, 0.0], &mut out);
        assert_eq!(out[0], -1.0);
        assert!((out[1] + 0.5).abs() < 1e-15);
        assert!(out[2].is_nan());
        // PIP (channel 2) spans 0..110°: mid-range is 55°.
        assert!((c.right.angle_rad(2, 500.0) - 55f64.to_radians()).abs() < 1e-12);
        assert!((c.right.angle_rad(2, 1e9) - 110f64.to_radians()).abs() < 1e-12);
    }

    #[test]
    fn toml_round_trip() {
        let c = uniform(10.0, 250.5);
        let back = Calibration::from_toml(&c.to_toml(), "mem").expect("round trip");
        assert_eq!(back, c);
    }

    #[test]
    fn min_not_below_max_is_rejected_with_place() {
        let text = uniform(10.0, 20.0).to_toml().replacen(
            "index_pip = [10.0, 20.0]",
            "index_pip = [30.0, 20.0]",
            1,
        );
        let e = Calibration::from_toml(&text, "cal.toml").unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("cal.toml") && msg.contains("index_pip") && msg.contains("30"),
            "{msg}"
        );
    }

    #[test]
    fn unknown_and_missing_channels_are_named() {
        let good = uniform(10.0, 20.0).to_toml();
        let unknown = good.replacen("index_pip", "index_pipp", 1);
        let e = Calibration::from_toml(&unknown, "c")
            .unwrap_err()
            .to_string();
        assert!(e.contains("index_pipp"), "{e}");
        let extra = format!("{good}\nbogus = 1\n");
        assert!(Calibration::from_toml(&extra, "c").is_err());
    }
}
