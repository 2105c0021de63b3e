//! Which topic each pipeline stage is recorded on.

use gauntlet_core::{Hand, Stage};

/// Robot joint states (positions and velocities in one message), `sensor_msgs/msg/JointState`.
pub const JOINT_STATES: &str = "/joint_states";
/// Link poses of the robot, `tf2_msgs/msg/TFMessage` (base link → each link).
pub const TF: &str = "/tf";
/// The robot's URDF, once, `std_msgs/msg/String` (Foxglove's 3-D panel draws the robot from it).
pub const ROBOT_DESCRIPTION: &str = "/robot_description";

/// The topic of `stage`, and whether the values go in the message's `velocity` field (rad/s)
/// rather than `position`.
pub fn of(stage: Stage) -> Option<(&'static str, bool)> {
    Some(match stage {
        Stage::GloveRaw(Hand::Left) => ("/glove/left/raw", false),
        Stage::GloveRaw(Hand::Right) => ("/glove/right/raw", false),
        Stage::GloveFiltered(Hand::Left) => ("/glove/left/filtered", false),
        Stage::GloveFiltered(Hand::Right) => ("/glove/right/filtered", false),
        Stage::Normalised(Hand::Left) => ("/glove/left/normalised", false),
        Stage::Normalised(Hand::Right) => ("/glove/right/normalised", false),
        Stage::ControllerOutput => ("/arm/controller_output", true),
        Stage::Command => ("/arm/command", true),
        Stage::SupervisorDecision => ("/arm/supervisor", false),
        Stage::Gripper => ("/gripper", false),
        Stage::RobotPosition | Stage::RobotVelocity => (JOINT_STATES, false),
        _ => return None,
    })
}

/// Every stage with a topic of its own, in channel order.
pub const STAGES: [Stage; 10] = [
    Stage::GloveRaw(Hand::Left),
    Stage::GloveFiltered(Hand::Left),
    Stage::Normalised(Hand::Left),
    Stage::GloveRaw(Hand::Right),
    Stage::GloveFiltered(Hand::Right),
    Stage::Normalised(Hand::Right),
    Stage::ControllerOutput,
    Stage::SupervisorDecision,
    Stage::Command,
    Stage::Gripper,
];

/// The hand of a glove topic.
pub fn glove_hand(topic: &str) -> Option<Hand> {
    if topic.starts_with("/glove/left/") {
        Some(Hand::Left)
    } else if topic.starts_with("/glove/right/") {
        Some(Hand::Right)
    } else {
        None
    }
}
