//! What an arm-hand run records and what its live view draws.

use gauntlet_core::Stage;
use gauntlet_devices::cyberglove::layout::SENSOR_NAMES_22;
use gauntlet_hands::OPERATOR_FINGERS;
use gauntlet_kinematics::Chain;
use gauntlet_record::{JointField, Links, RecordingInfo, StreamKind, StreamSpec};
use gauntlet_safety::guard::HoldReason;
use gauntlet_servo::ServoEvent;

use super::{ArmHand, ArmHandScenario, BASE, TIP, URDF, base_in_world, scene_boxes};

/// The topics replay reads.
pub mod topics {
    /// The SpaceMouse's axes.
    pub const PUCK_AXES: &str = "/spacemouse/axes";
    /// Its buttons.
    pub const PUCK_BUTTONS: &str = "/spacemouse/buttons";
    /// The glove's calibrated angles.
    pub const GLOVE: &str = "/glove/angles";
    /// The arm's joint velocity commands.
    pub const ARM_COMMAND: &str = "/arm/command";
    /// The hand's actuator torques.
    pub const HAND_COMMAND: &str = "/hand/command";
}

fn owned(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| (*s).to_owned()).collect()
}

/// The streams of an arm-hand run: the SpaceMouse (axes as `sensor_msgs/msg/JointState`
/// positions, buttons as `sensor_msgs/msg/Joy`) and the glove's angles as read; the TCP target
/// the puck moves, the servo's target, IK, guard verdicts, events, command, supervisor and the
/// arm's joint states with its links on `/tf`; the hand's torques (`effort`), its measured
/// state (angles, velocities, and the joint torque sensors as `effort`), its mode; the forces
/// sent to the CyberGrasp; the object's pose.
pub fn streams(a: &ArmHand) -> Vec<StreamSpec> {
    let chain = Chain::from_urdf(URDF, BASE, TIP).ok();
    let joints: Vec<String> = chain
        .as_ref()
        .map(|c| c.joint_names().to_vec())
        .unwrap_or_default();
    let dofs = a.control.model().dof_names.clone();
    let reasons: Vec<String> = std::iter::once("valid")
        .chain(HoldReason::ALL.iter().map(|r| r.name()))
        .map(str::to_owned)
        .collect();
    let bodies: Vec<String> = a.guard.checker().body_names().map(str::to_owned).collect();
    let events: Vec<String> = owned(&ServoEvent::ALL.map(|e| e.name()));
    let mut ik = joints.clone();
    ik.extend(["residual_m".to_owned(), "residual_rad".to_owned()]);
    let joint_kind = |names: Vec<String>, field| StreamKind::Joints {
        names,
        field,
        links: None,
    };
    let pose = |frame: &str, child: Option<&str>| StreamKind::Pose {
        frame_id: frame.to_owned(),
        child_frame: child.map(str::to_owned),
    };
    let mut mode = vec!["mode".to_owned()];
    mode.extend(dofs.iter().map(|d| format!("{d}_torque_control")));
    let mut streams = vec![
        StreamSpec::new(
            Stage::SpaceMouseAxes,
            topics::PUCK_AXES,
            joint_kind(
                owned(&["x", "y", "z", "rx", "ry", "rz"]),
                JointField::Position,
            ),
        ),
        StreamSpec::new(
            Stage::SpaceMouseButtons,
            topics::PUCK_BUTTONS,
            StreamKind::Buttons,
        ),
        StreamSpec::new(
            Stage::GloveAngles(0),
            topics::GLOVE,
            joint_kind(owned(&SENSOR_NAMES_22), JointField::Position),
        ),
        StreamSpec::new(
            Stage::TrackerRaw(0),
            "/arm/puck_target",
            // The TCP target the puck's twist has moved to, in the world.
            pose("world", None),
        ),
        StreamSpec::new(
            Stage::TrackerButtons(0),
            "/arm/puck_target/buttons",
            StreamKind::Buttons,
        ),
        StreamSpec::new(
            Stage::TrackerFiltered(0),
            "/arm/puck_target/filtered",
            pose("world", Some("palm_target")),
        ),
        StreamSpec::new(
            Stage::PoseTarget(0),
            "/arm/target",
            pose("arm/base_link", Some("arm/target")),
        ),
        StreamSpec::new(
            Stage::IkSolution(0),
            "/arm/ik",
            joint_kind(ik, JointField::Position),
        ),
        StreamSpec::new(
            Stage::GuardVerdict(0),
            "/arm/guard",
            StreamKind::Verdict {
                reasons: reasons.clone(),
                bodies,
            },
        ),
        StreamSpec::new(
            Stage::ServoEvent(0),
            "/arm/events",
            StreamKind::Event {
                events,
                reasons: std::iter::once(String::new())
                    .chain(reasons[1..].iter().cloned())
                    .collect(),
            },
        ),
        StreamSpec::new(
            Stage::Command(0),
            topics::ARM_COMMAND,
            joint_kind(joints.clone(), JointField::Velocity),
        ),
        StreamSpec::new(
            Stage::SupervisorDecision(0),
            "/arm/supervisor",
            StreamKind::Decision {
                names: joints.clone(),
            },
        ),
        StreamSpec::new(
            Stage::JointStates(0),
            "/arm/joint_states",
            StreamKind::Joints {
                names: joints,
                field: JointField::PositionVelocity,
                links: chain.map(|c| Links {
                    chain: c,
                    prefix: "arm/".into(),
                    base_in_world: Some(*a.servo.base_in_world()),
                }),
            },
        ),
        StreamSpec::new(
            Stage::HandCommand(0),
            topics::HAND_COMMAND,
            joint_kind(dofs.clone(), JointField::Effort),
        ),
        StreamSpec::new(
            Stage::HandState(0),
            "/hand/joint_states",
            joint_kind(dofs, JointField::PositionVelocityEffort),
        ),
        StreamSpec::new(
            Stage::HandMode(0),
            "/hand/mode",
            joint_kind(mode, JointField::Position),
        ),
        StreamSpec::new(
            Stage::HapticForces(0),
            "/cybergrasp/forces",
            joint_kind(owned(&OPERATOR_FINGERS), JointField::Effort),
        ),
        StreamSpec::new(
            Stage::Camera(0),
            "/camera",
            // 1 the hand-eye view, 0 the world view (seed 001's rule), when it changes.
            joint_kind(vec!["hand_eye".to_owned()], JointField::Position),
        ),
    ];
    let mut frames = object_frames(a.goals.len());
    if a.scene.drawer().is_some() {
        frames.push("drawer".to_owned());
    }
    streams.extend(frames.iter().enumerate().map(|(k, frame)| {
        StreamSpec::new(
            Stage::ObjectPose(k as u8),
            format!("/{frame}/pose"),
            pose("world", Some(frame)),
        )
    }));
    streams
}

/// The objects' frames (and topics): `object` alone, `block1` … for a tower.
pub(super) fn object_frames(n: usize) -> Vec<String> {
    match n {
        1 => vec!["object".to_owned()],
        _ => (1..=n).map(|k| format!("block{k}")).collect(),
    }
}

/// What a recording of an arm-hand run stores: the scenario file, the arm's description, the
/// seed (enough to replay it) and its streams.
pub fn recording_info(
    a: &ArmHand,
    text: &str,
    origin: &str,
    name: &str,
    seed: u64,
) -> RecordingInfo {
    let metadata = [
        ("scenario", name.to_owned()),
        ("scenario_kind", super::ARM_HAND.to_owned()),
        ("scenario_toml", text.to_owned()),
        ("scenario_origin", origin.to_owned()),
        ("urdf", URDF.to_owned()),
        ("hand", a.control.model().name.clone()),
        ("seed", seed.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();
    RecordingInfo {
        metadata,
        streams: streams(a),
        latched: vec![("/arm/robot_description".to_owned(), URDF.to_owned())],
    }
}

/// The live view's scene: the arm, the table, the object and the place mark, seen by the camera
/// seed 001's rule picks (recorded on `/camera`): the world view, or the hand-eye view on the
/// flange.
pub fn live_scene(s: &ArmHandScenario) -> gauntlet_view::live::Scene {
    use gauntlet_view::live::{CameraRule, Scene, ViewBox};
    let mut boxes: Vec<ViewBox> = scene_boxes(s)
        .into_iter()
        .map(|b| ViewBox {
            id: b.name.to_owned(),
            frame: "world".into(),
            locked: false,
            center: b.center,
            size: b.size,
            rgba: [0.6, 0.45, 0.3, 1.0],
        })
        .collect();
    if let Some([px, py]) = s.task.place_at {
        boxes.push(ViewBox {
            id: "place mark".into(),
            frame: "world".into(),
            locked: false,
            center: [px, py, 0.0005],
            size: [0.06, 0.06, 0.001],
            rgba: [0.2, 0.8, 0.3, 0.8],
        });
    }
    if let Some(d) = &s.task.drawer {
        boxes.extend(drawer_boxes(d));
    }
    let objects = s.task.objects().unwrap_or_default();
    for (o, frame) in objects.iter().zip(object_frames(objects.len())) {
        let w = 2.0 * o.shape.footprint_radius();
        boxes.push(ViewBox {
            id: frame.clone(),
            frame,
            locked: true,
            center: [0.0; 3],
            size: [w, w, 2.0 * o.shape.rest_height()],
            rgba: [0.85, 0.2, 0.2, 1.0],
        });
    }
    boxes.push(ViewBox {
        id: "palm".into(),
        frame: "arm/tool0".into(),
        locked: true,
        center: [0.0, 0.0, 0.05],
        size: [0.09, 0.03, 0.1],
        rgba: [0.3, 0.3, 0.35, 0.9],
    });
    let base = base_in_world(s);
    Scene {
        robots: vec![(URDF.to_owned(), "arm/".to_owned())],
        boxes,
        camera: CameraRule::Recorded {
            topic: "/camera".into(),
            world: "world".into(),
            world_at: [base.translation.x / 2.0, base.translation.y / 2.0, 0.1],
            tool: "arm/tool0".into(),
        },
    }
}

/// The drawer's tray and its handle as the live view draws them, locked to the recorded
/// `drawer` frame (the tray's inside centre on its floor); the cabinet's top is a scene box.
fn drawer_boxes(d: &gauntlet_physics::DrawerSpec) -> Vec<gauntlet_view::live::ViewBox> {
    let [ix, iy] = d.inner_half_m;
    let (w, h) = (0.005, &d.handle);
    let part = |id: &str, center: [f64; 3], size: [f64; 3]| gauntlet_view::live::ViewBox {
        id: id.into(),
        frame: "drawer".into(),
        locked: true,
        center,
        size,
        rgba: [0.55, 0.4, 0.25, 1.0],
    };
    // The post's axis from the tray's frame (closed, both at the same y).
    let post_x = d.handle_at(0.0)[0] - d.at[0];
    vec![
        part(
            "tray",
            [0.0, 0.0, (d.wall_m - 0.01) / 2.0],
            [2.0 * (ix + w), 2.0 * (iy + w), d.wall_m + 0.01],
        ),
        part(
            "handle",
            [post_x, 0.0, h.foot_z - d.floor_z + h.height / 2.0],
            [2.0 * h.radius, 2.0 * h.radius, h.height],
        ),
    ]
}
