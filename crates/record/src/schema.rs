//! The `ros2msg` schemas of the recorded messages, in the form Foxglove and the ROS 2 MCAP
//! storage plugin read (the main definition, then each dependency after a separator line).

const SEP: &str =
    "================================================================================\n";

const TIME: &str = "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n";
const HEADER: &str = "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n";

/// `sensor_msgs/msg/JointState`.
pub const JOINT_STATE: &str = "sensor_msgs/msg/JointState";
/// `tf2_msgs/msg/TFMessage`.
pub const TF_MESSAGE: &str = "tf2_msgs/msg/TFMessage";
/// `std_msgs/msg/String`.
pub const STRING: &str = "std_msgs/msg/String";
/// Gauntlet's supervisor decision: the flags of `gauntlet-safety`'s `Decision` per joint.
pub const DECISION: &str = "gauntlet_msgs/msg/SupervisorDecision";

/// `geometry_msgs/msg/PoseStamped`.
pub const POSE_STAMPED: &str = "geometry_msgs/msg/PoseStamped";
/// `sensor_msgs/msg/Joy`.
pub const JOY: &str = "sensor_msgs/msg/Joy";
/// Gauntlet's configuration-guard verdict on one step of one robot.
pub const GUARD_VERDICT: &str = "gauntlet_msgs/msg/GuardVerdict";
/// Gauntlet's servo events: holds, re-synchronisations, clutch, camera and scale changes.
pub const SERVO_EVENT: &str = "gauntlet_msgs/msg/ServoEvent";

/// The `.msg` text of Gauntlet's own message types (also shipped as the ROS 2 interface package
/// `ros2/gauntlet_msgs`; a test keeps the two equal).
pub const GAUNTLET_MSGS: [(&str, &str); 3] = [
    (
        "SupervisorDecision",
        "# Per joint, what the supervisor did to the command: bit 1 velocity limit, 2 acceleration\n# limit, 4 position limit, 8 non-finite request (stopped), 16 stale input (stopped).\nstd_msgs/Header header\nstring[] name\nuint8[] flags\n",
    ),
    (
        "GuardVerdict",
        "# The configuration guard's verdict on one control step of one robot.\n# verdict: \"valid\", or why the step was refused (e.g. \"environment_collision\", \"workspace\").\n# body_a, body_b: the pair in contact (empty if none); distance: their distance, m (NaN if none).\n# condition_number: of the unit-free Jacobian at the step.\nstd_msgs/Header header\nstring verdict\nstring body_a\nstring body_b\nfloat64 distance\nfloat64 condition_number\n",
    ),
    (
        "ServoEvent",
        "# A pose-servo event: hold, automatic_resync, manual_resync, clutch, view.\n# reason: why (a hold's reason), empty if none. camera_yaw_deg, scale: the view after a view event.\nstd_msgs/Header header\nstring event\nstring reason\nfloat64 camera_yaw_deg\nfloat64 scale\n",
    ),
];

fn gauntlet_msg(name: &str) -> &'static str {
    GAUNTLET_MSGS
        .iter()
        .find(|(n, _)| *n == name)
        .map_or("", |(_, t)| t)
}

/// The schema text of `name`, one of the constants above.
pub fn definition(name: &str) -> Option<String> {
    Some(match name {
        JOINT_STATE => format!(
            "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n{SEP}{HEADER}{SEP}{TIME}"
        ),
        TF_MESSAGE => format!(
            "geometry_msgs/TransformStamped[] transforms\n{SEP}MSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\ngeometry_msgs/Transform transform\n{SEP}MSG: geometry_msgs/Transform\ngeometry_msgs/Vector3 translation\ngeometry_msgs/Quaternion rotation\n{SEP}MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n{SEP}MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n{SEP}{HEADER}{SEP}{TIME}"
        ),
        STRING => "string data\n".to_owned(),
        DECISION => format!(
            "{}{SEP}{HEADER}{SEP}{TIME}",
            gauntlet_msg("SupervisorDecision")
        ),
        GUARD_VERDICT => format!("{}{SEP}{HEADER}{SEP}{TIME}", gauntlet_msg("GuardVerdict")),
        SERVO_EVENT => format!("{}{SEP}{HEADER}{SEP}{TIME}", gauntlet_msg("ServoEvent")),
        POSE_STAMPED => format!(
            "std_msgs/Header header\ngeometry_msgs/Pose pose\n{SEP}{HEADER}{SEP}{TIME}{SEP}MSG: geometry_msgs/Pose\ngeometry_msgs/Point position\ngeometry_msgs/Quaternion orientation\n{SEP}MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n{SEP}MSG: geometry_msgs/Quaternion\nfloat64 x\nfloat64 y\nfloat64 z\nfloat64 w\n"
        ),
        JOY => format!(
            "std_msgs/Header header\nfloat32[] axes\nint32[] buttons\n{SEP}{HEADER}{SEP}{TIME}"
        ),
        _ => return None,
    })
}
