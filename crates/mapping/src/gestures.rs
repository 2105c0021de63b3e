//! Seed 000 Table 1: which fingers drive which joint, and the gripper gesture.

use gauntlet_core::{Finger, FingerJoint, GLOVE_CHANNELS, channel};
use nalgebra::SVector;

use crate::{JointVelocityController, MappingError};

/// Joints of the arm.
pub const ARM_JOINTS: usize = 6;

/// Table 1: the right-hand channel whose flexion drives joints 1–6 (thumb PIP, index,
/// middle, ring, little, thumb MCP). A finger's flexion is read from its PIP channel.
pub const TABLE1: [usize; ARM_JOINTS] = [
    channel(Finger::Thumb, FingerJoint::Pip),
    channel(Finger::Index, FingerJoint::Pip),
    channel(Finger::Middle, FingerJoint::Pip),
    channel(Finger::Ring, FingerJoint::Pip),
    channel(Finger::Little, FingerJoint::Pip),
    channel(Finger::Thumb, FingerJoint::Mcp),
];

/// The left-hand channel that sets the direction (Table 1's `left_ring`).
pub const LEFT_RING: usize = channel(Finger::Ring, FingerJoint::Pip);
/// The left-hand channel of the gripper gesture (Gauntlet's choice).
pub const LEFT_GRIPPER: usize = channel(Finger::Index, FingerJoint::Pip);

/// The gripper command.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gripper {
    /// Open.
    Open,
    /// Closed.
    Closed,
}

/// What the operator's hands ask for at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intent {
    /// Normalised flexion of the left ring finger.
    pub left_ring: f64,
    /// Normalised flexion of the right finger of each joint, Table 1 order.
    pub right_x: [f64; ARM_JOINTS],
    /// Gripper command.
    pub gripper: Gripper,
}

/// Reads Table 1 and the gripper gesture from normalised glove values.
#[derive(Debug, Clone, Copy)]
pub struct GestureMap {
    gripper: Gripper,
}

impl Default for GestureMap {
    fn default() -> Self {
        Self {
            gripper: Gripper::Open,
        }
    }
}

impl GestureMap {
    /// Bend past this to close the gripper.
    pub const CLOSE_ABOVE: f64 = 0.5;
    /// Straighten below this to open it; in between the gripper keeps its state (hysteresis,
    /// so sensor noise cannot chatter it).
    pub const OPEN_BELOW: f64 = -0.5;

    /// The intent in normalised left and right glove values.
    pub fn read(&mut self, left: &[f64; GLOVE_CHANNELS], right: &[f64; GLOVE_CHANNELS]) -> Intent {
        let g = left[LEFT_GRIPPER];
        if g > Self::CLOSE_ABOVE {
            self.gripper = Gripper::Closed;
        } else if g < Self::OPEN_BELOW {
            self.gripper = Gripper::Open;
        }
        Intent {
            left_ring: left[LEFT_RING],
            right_x: TABLE1.map(|c| right[c]),
            gripper: self.gripper,
        }
    }
}

/// Intent → joint velocities: one controller per joint, each output scaled by the joint's
/// velocity scale (rad/s at full output).
#[derive(Debug, Clone)]
pub struct IntentMapper<C> {
    controller: C,
    scale: SVector<f64, ARM_JOINTS>,
}

impl<C: JointVelocityController> IntentMapper<C> {
    /// A mapper with velocity scales in rad/s.
    pub fn new(controller: C, scale: SVector<f64, ARM_JOINTS>) -> Result<Self, MappingError> {
        for (j, s) in scale.iter().enumerate() {
            if !(s.is_finite() && *s > 0.0) {
                return Err(MappingError::BadScale {
                    joint: j + 1,
                    value: *s,
                });
            }
        }
        Ok(Self { controller, scale })
    }

    /// The controller.
    pub fn controller(&mut self) -> &mut C {
        &mut self.controller
    }

    /// Joint velocities, rad/s.
    pub fn velocities(&mut self, intent: &Intent) -> SVector<f64, ARM_JOINTS> {
        SVector::from_fn(|j, _| {
            self.controller
                .velocity(intent.left_ring, intent.right_x[j])
                * self.scale[j]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Piecewise;

    #[test]
    fn table1_routes_each_finger_to_its_joint() {
        let mut m = GestureMap::default();
        let left = [-1.0; GLOVE_CHANNELS];
        for j in 0..ARM_JOINTS {
            let mut right = [-1.0; GLOVE_CHANNELS];
            right[TABLE1[j]] = 0.9;
            let intent = m.read(&left, &right);
            let mut mapper = IntentMapper::new(Piecewise, SVector::repeat(2.0)).expect("valid");
            let v = mapper.velocities(&intent);
            for k in 0..ARM_JOINTS {
                let want = if k == j { (0.9 - 0.5) * 2.0 } else { 0.0 };
                assert!(
                    (v[k] - want).abs() < 1e-12,
                    "finger {j} joint {k}: {}",
                    v[k]
                );
            }
        }
    }

    #[test]
    fn gripper_has_hysteresis() {
        let mut m = GestureMap::default();
        let right = [-1.0; GLOVE_CHANNELS];
        let mut left = [-1.0; GLOVE_CHANNELS];
        left[LEFT_GRIPPER] = 0.6;
        assert_eq!(m.read(&left, &right).gripper, Gripper::Closed);
        left[LEFT_GRIPPER] = 0.0;
        assert_eq!(m.read(&left, &right).gripper, Gripper::Closed);
        left[LEFT_GRIPPER] = -0.6;
        assert_eq!(m.read(&left, &right).gripper, Gripper::Open);
    }

    #[test]
    fn bad_scale_is_refused() {
        let mut s = SVector::repeat(1.0);
        s[3] = f64::NAN;
        assert!(matches!(
            IntentMapper::new(Piecewise, s),
            Err(MappingError::BadScale { joint: 4, .. })
        ));
    }
}
