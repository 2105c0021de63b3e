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
            "# Per joint, what the supervisor did to the command: bit 1 velocity limit, 2 acceleration\n# limit, 4 position limit, 8 non-finite request (stopped), 16 stale input (stopped).\nstd_msgs/Header header\nstring[] name\nuint8[] flags\n{SEP}{HEADER}{SEP}{TIME}"
        ),
        _ => return None,
    })
}
