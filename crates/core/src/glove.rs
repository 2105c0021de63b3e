//! Data-glove samples and the glove device trait.
//!
//! The channel layout follows the MANUS ergonomics stream of seed 000's Prime X glove
//! (`../shared/REFERENCES.md`, "Data gloves"): for each finger, thumb to little, the MCP
//! spread (abduction), the MCP, PIP and DIP flexion. For the thumb, "PIP" is the thumb's IP
//! joint, which seed 000 Table 1 calls "right thumb PIP".

use std::fmt;

use crate::DriverError;

/// Channels per hand: five fingers × (spread, MCP, PIP, DIP).
pub const GLOVE_CHANNELS: usize = 20;

/// Which hand a glove is worn on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Hand {
    /// The operator's left hand.
    Left,
    /// The operator's right hand.
    Right,
}

impl fmt::Display for Hand {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Hand::Left => "left",
            Hand::Right => "right",
        })
    }
}

/// A finger, thumb to little.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Finger {
    /// Thumb.
    Thumb,
    /// Index finger.
    Index,
    /// Middle finger.
    Middle,
    /// Ring finger.
    Ring,
    /// Little finger.
    Little,
}

/// A measured degree of freedom of one finger.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FingerJoint {
    /// MCP abduction/adduction (β in seed 000 Eq. 2).
    Spread,
    /// Metacarpophalangeal flexion.
    Mcp,
    /// Proximal interphalangeal flexion (the thumb's IP joint).
    Pip,
    /// Distal interphalangeal flexion.
    Dip,
}

/// All fingers in channel order.
pub const ALL_FINGERS: [Finger; 5] = [
    Finger::Thumb,
    Finger::Index,
    Finger::Middle,
    Finger::Ring,
    Finger::Little,
];

/// All joints of a finger in channel order.
pub const ALL_JOINTS: [FingerJoint; 4] = [
    FingerJoint::Spread,
    FingerJoint::Mcp,
    FingerJoint::Pip,
    FingerJoint::Dip,
];

/// Index of a finger joint in a [`GloveSample`]'s channels.
pub const fn channel(finger: Finger, joint: FingerJoint) -> usize {
    finger as usize * 4 + joint as usize
}

/// Human-readable name of a channel index, e.g. `index_pip`.
pub fn channel_name(channel: usize) -> String {
    let finger = ["thumb", "index", "middle", "ring", "little"];
    let joint = ["spread", "mcp", "pip", "dip"];
    match (finger.get(channel / 4), joint.get(channel % 4)) {
        (Some(f), Some(j)) => format!("{f}_{j}"),
        _ => format!("channel_{channel}"),
    }
}

/// One reading of every sensor of one glove, in the device's raw units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GloveSample {
    /// The hand the glove is worn on.
    pub hand: Hand,
    /// Time the sample was taken, in seconds on the scenario clock.
    pub t: f64,
    /// Raw sensor values in channel order (see [`channel`]).
    pub raw: [f64; GLOVE_CHANNELS],
}

impl GloveSample {
    /// A sample of `hand` taken at `t` seconds.
    pub const fn new(hand: Hand, t: f64, raw: [f64; GLOVE_CHANNELS]) -> Self {
        Self { hand, t, raw }
    }

    /// The first channel that holds NaN or an infinity, if any.
    pub fn first_non_finite(&self) -> Option<usize> {
        self.raw.iter().position(|v| !v.is_finite())
    }

    /// Whether the timestamp and every channel are finite.
    pub fn is_finite(&self) -> bool {
        self.t.is_finite() && self.first_non_finite().is_none()
    }
}

/// A data glove: real (serial, network stream) or simulated.
///
/// `poll` never blocks: it returns the newest sample not yet returned, or `None` when there is
/// nothing new. A device that has vanished returns an error; the pipeline then stops feeding
/// fresh input and the supervisor's watchdog brings the robot to rest.
pub trait GloveSource: Send {
    /// The hand this glove is worn on.
    fn hand(&self) -> Hand;
    /// The newest sample not returned before, if one has arrived by `now`.
    fn poll(&mut self, now: f64) -> Result<Option<GloveSample>, DriverError>;
}
