//! Which topic each pipeline stage is recorded on.

use gauntlet_core::Hand;

/// Robot joint states (positions and velocities in one message), `sensor_msgs/msg/JointState`.
pub const JOINT_STATES: &str = "/joint_states";
/// Link poses of the robot, `tf2_msgs/msg/TFMessage` (base link → each link).
pub const TF: &str = "/tf";
/// The robot's URDF, once, `std_msgs/msg/String` (Foxglove's 3-D panel draws the robot from it).
pub const ROBOT_DESCRIPTION: &str = "/robot_description";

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
