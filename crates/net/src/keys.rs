//! Key expressions, in rmw_zenoh's form `<domain>/<topic>/<dds type>/<type hash>` for ROS 2
//! domain 0, with the type hash rmw_zenoh writes on ROS 2 Humble (`TypeHashNotSupported`);
//! Jazzy's `RIHS01_…` hashes are not computed here.

/// The ROS 2 domain.
pub const DOMAIN: u32 = 0;
const NO_HASH: &str = "TypeHashNotSupported";

pub(crate) fn key(topic: &str, dds_type: &str) -> String {
    format!("{DOMAIN}/{topic}/{dds_type}/{NO_HASH}")
}

/// The robot's joint states (`sensor_msgs/msg/JointState` on `/gauntlet/joint_states`).
pub fn joint_states() -> String {
    key(
        "gauntlet/joint_states",
        "sensor_msgs::msg::dds_::JointState_",
    )
}

/// The operator's commands (`gauntlet_msgs/msg/JointVelocityCommand` on `/gauntlet/command`).
pub fn command() -> String {
    key(
        "gauntlet/command",
        "gauntlet_msgs::msg::dds_::JointVelocityCommand_",
    )
}

/// The robot's status (`gauntlet_msgs/msg/RobotStatus` on `/gauntlet/status`).
pub fn status() -> String {
    key("gauntlet/status", "gauntlet_msgs::msg::dds_::RobotStatus_")
}

/// The collision-check service (`gauntlet_msgs/srv/CheckConfiguration`, seed 002's service).
pub fn check() -> String {
    key(
        "gauntlet/check_configuration",
        "gauntlet_msgs::srv::dds_::CheckConfiguration_",
    )
}

/// The hand's two actions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum HandAction {
    /// `gauntlet_msgs/action/Preshape` on `/gauntlet/hand/preshape`.
    Preshape,
    /// `gauntlet_msgs/action/Grasp` on `/gauntlet/hand/grasp`.
    Grasp,
}

impl HandAction {
    /// Both.
    pub const ALL: [Self; 2] = [Self::Preshape, Self::Grasp];

    fn names(self) -> (&'static str, &'static str) {
        match self {
            Self::Preshape => ("preshape", "Preshape"),
            Self::Grasp => ("grasp", "Grasp"),
        }
    }

    /// The key expression of one of its parts: `send_goal`, `get_result` or `feedback`, in
    /// rmw_zenoh's layout.
    pub fn key(self, part: &str) -> String {
        let (topic, ty) = self.names();
        let dds = match part {
            "send_goal" => format!("{ty}_SendGoal_"),
            "get_result" => format!("{ty}_GetResult_"),
            _ => format!("{ty}_FeedbackMessage_"),
        };
        key(
            &format!("gauntlet/hand/{topic}/_action/{part}"),
            &format!("gauntlet_msgs::action::dds_::{dds}"),
        )
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn keys_follow_rmw_zenoh() {
        assert_eq!(
            super::joint_states(),
            "0/gauntlet/joint_states/sensor_msgs::msg::dds_::JointState_/TypeHashNotSupported"
        );
        for k in [super::command(), super::status(), super::check()] {
            zenoh::key_expr::KeyExpr::try_from(k.clone()).expect("a valid key expression");
        }
    }
}
