//! What a recording holds: the list of streams a scenario declares, each a tapped [`Stage`]
//! with its topic and how its values become a ROS 2 message. The runtime records whatever a
//! scenario declares; no scenario writes recorder code.

use gauntlet_core::Stage;
use gauntlet_kinematics::Chain;
use nalgebra::Isometry3;

use crate::schema;

/// Which field of a `sensor_msgs/msg/JointState` the values fill.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointField {
    /// `position`.
    Position,
    /// `velocity`.
    Velocity,
    /// The first half `position`, the second `velocity` (a robot's measured state).
    PositionVelocity,
    /// `effort` (torques or forces).
    Effort,
    /// Thirds: `position`, `velocity`, `effort` (a hand's measured state with its joint
    /// torque sensors).
    PositionVelocityEffort,
}

/// Link poses on `/tf` drawn from a joint stream's positions.
#[derive(Debug, Clone)]
pub struct Links {
    /// The robot's chain.
    pub chain: Chain,
    /// Prefix of every frame name (`""`, or `"a/"` for one of several robots).
    pub prefix: String,
    /// Where the robot's base stands in the `world` frame; `None`: no world frame (one robot,
    /// everything in `base_link`).
    pub base_in_world: Option<Isometry3<f64>>,
}

/// How a stream's values are encoded.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum StreamKind {
    /// `sensor_msgs/msg/JointState`; `links` adds the robot's link poses on `/tf`.
    Joints {
        /// Entry names.
        names: Vec<String>,
        /// Which field the values fill.
        field: JointField,
        /// Link poses from the positions, on `/tf`.
        links: Option<Links>,
    },
    /// `gauntlet_msgs/msg/SupervisorDecision`: per-joint flags.
    Decision {
        /// Joint names.
        names: Vec<String>,
    },
    /// `geometry_msgs/msg/PoseStamped` from `x y z qx qy qz qw`; with `child_frame`, the pose
    /// is also a frame of that name on `/tf` (child of `frame_id`), so viewers draw it.
    Pose {
        /// The frame the pose is in.
        frame_id: String,
        /// The frame it also is on `/tf`, if any.
        child_frame: Option<String>,
    },
    /// `sensor_msgs/msg/Joy` with the values as buttons (no axes).
    Buttons,
    /// A point (`x y z`) as a frame on `/tf`, written when it moves and once a second.
    Point {
        /// Parent frame.
        parent: String,
        /// The point's frame.
        child: String,
    },
    /// `gauntlet_msgs/msg/GuardVerdict` from `reason, body a, body b, distance, condition`.
    Verdict {
        /// Reason names by code (0: valid).
        reasons: Vec<String>,
        /// Body names by index.
        bodies: Vec<String>,
    },
    /// `gauntlet_msgs/msg/ServoEvent` from `event, reason, camera yaw (deg), scale`.
    Event {
        /// Event names by code.
        events: Vec<String>,
        /// Reason names by code (0: none).
        reasons: Vec<String>,
    },
}

impl StreamKind {
    /// The `ros2msg` schema name of the stream's messages.
    pub fn schema(&self) -> &'static str {
        match self {
            StreamKind::Joints { .. } => schema::JOINT_STATE,
            StreamKind::Decision { .. } => schema::DECISION,
            StreamKind::Pose { .. } => schema::POSE_STAMPED,
            StreamKind::Buttons => schema::JOY,
            StreamKind::Point { .. } => schema::TF_MESSAGE,
            StreamKind::Verdict { .. } => schema::GUARD_VERDICT,
            StreamKind::Event { .. } => schema::SERVO_EVENT,
        }
    }
}

/// One recorded stream: what is tapped, where it goes, how it is encoded.
#[derive(Debug, Clone)]
pub struct StreamSpec {
    /// The tapped stage.
    pub stage: Stage,
    /// The topic.
    pub topic: String,
    /// The encoding.
    pub kind: StreamKind,
}

impl StreamSpec {
    /// A stream of `stage` on `topic`.
    pub fn new(stage: Stage, topic: impl Into<String>, kind: StreamKind) -> Self {
        Self {
            stage,
            topic: topic.into(),
            kind,
        }
    }
}
