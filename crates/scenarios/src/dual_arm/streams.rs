//! What a dual-arm run records and what its live view draws.

use gauntlet_core::Stage;
use gauntlet_kinematics::Chain;
use gauntlet_record::{JointField, Links, RecordingInfo, StreamKind, StreamSpec, topic};
use gauntlet_safety::guard::HoldReason;
use gauntlet_servo::ServoEvent;

use super::{ARMS, DualArm, DualScenario, scene_boxes};

/// The streams of a dual-arm run: per arm (`/a/…`, `/b/…`) the tracker as read and filtered
/// (`geometry_msgs/msg/PoseStamped`) and its clutch (`sensor_msgs/msg/Joy`), the coupling's
/// target, the IK solution with its residual, every guard verdict, the servo's events, the
/// command, the supervisor's decision, the joint states with the links on `/tf`; the gripper
/// and the prism.
pub fn streams(a: &DualArm) -> Vec<StreamSpec> {
    // Each arm's chain (in `dual-hand` arm A's ends at the SAH's grasp point); the joints are
    // the same six.
    let chains: Vec<Option<Chain>> = (0..ARMS.len())
        .map(|k| Chain::from_urdf(a.urdfs[k], "base_link", "tcp").ok())
        .collect();
    let joints: Vec<String> = chains[0]
        .as_ref()
        .map(|c| c.joint_names().to_vec())
        .unwrap_or_default();
    let reasons: Vec<String> = std::iter::once("valid")
        .chain(HoldReason::ALL.iter().map(|r| r.name()))
        .map(str::to_owned)
        .collect();
    let bodies: Vec<String> = a.guard.checker().body_names().map(str::to_owned).collect();
    let events: Vec<String> = ServoEvent::ALL
        .iter()
        .map(|e| e.name().to_owned())
        .collect();
    let mut ik = joints.clone();
    ik.extend(["residual_m".to_owned(), "residual_rad".to_owned()]);
    let mut out = Vec::new();
    for (k, p) in ARMS.iter().enumerate() {
        let i = k as u8;
        let joint_kind = |names: &[String], field| StreamKind::Joints {
            names: names.to_vec(),
            field,
            links: None,
        };
        let pose = |frame: String, child: Option<String>| StreamKind::Pose {
            frame_id: frame,
            child_frame: child,
        };
        // What the servo is fed: the tracker's readings, or in `dual-hand` the wrist pose
        // paired with each glove sample.
        let input = input_topic(a.hands.is_some());
        out.extend([
            StreamSpec::new(
                Stage::TrackerRaw(i),
                format!("/{p}/{input}/raw"),
                pose(format!("{p}/tracker"), None),
            ),
            StreamSpec::new(
                Stage::TrackerButtons(i),
                format!("/{p}/{input}/buttons"),
                StreamKind::Buttons,
            ),
            StreamSpec::new(
                Stage::TrackerFiltered(i),
                format!("/{p}/tracker/filtered"),
                // The wrist as a frame of the tracker's own workspace.
                pose(format!("{p}/tracker"), Some(format!("{p}/wrist"))),
            ),
            StreamSpec::new(
                Stage::PoseTarget(i),
                format!("/{p}/target"),
                // The operator's hand as the robot sees it: where the coupling puts the TCP.
                pose(format!("{p}/base_link"), Some(format!("{p}/hand"))),
            ),
            StreamSpec::new(
                Stage::IkSolution(i),
                format!("/{p}/ik"),
                joint_kind(&ik, JointField::Position),
            ),
            StreamSpec::new(
                Stage::GuardVerdict(i),
                format!("/{p}/guard"),
                StreamKind::Verdict {
                    reasons: reasons.clone(),
                    bodies: bodies.clone(),
                },
            ),
            StreamSpec::new(
                Stage::ServoEvent(i),
                format!("/{p}/events"),
                StreamKind::Event {
                    events: events.clone(),
                    reasons: std::iter::once(String::new())
                        .chain(reasons[1..].iter().cloned())
                        .collect(),
                },
            ),
            StreamSpec::new(
                Stage::Command(i),
                format!("/{p}/command"),
                joint_kind(&joints, JointField::Velocity),
            ),
            StreamSpec::new(
                Stage::SupervisorDecision(i),
                format!("/{p}/supervisor"),
                StreamKind::Decision {
                    names: joints.clone(),
                },
            ),
            StreamSpec::new(
                Stage::JointStates(i),
                format!("/{p}/joint_states"),
                StreamKind::Joints {
                    names: joints.clone(),
                    field: JointField::PositionVelocity,
                    links: chains[k].as_ref().map(|c| Links {
                        chain: c.clone(),
                        prefix: format!("{p}/"),
                        base_in_world: Some(*a.servos[k].base_in_world()),
                    }),
                },
            ),
        ]);
    }
    if let Some(h) = &a.hands {
        for (k, (p, arm)) in ARMS.iter().zip(&h.arms).enumerate() {
            let i = k as u8;
            let dofs = arm.control.model().dof_names.clone();
            let joints = |names: Vec<String>, field| StreamKind::Joints {
                names,
                field,
                links: None,
            };
            out.extend([
                StreamSpec::new(
                    Stage::TrackerReading(i),
                    format!("/{p}/tracker/raw"),
                    StreamKind::Pose {
                        frame_id: format!("{p}/tracker"),
                        child_frame: None,
                    },
                ),
                StreamSpec::new(
                    Stage::GloveAngles(i),
                    format!("/{p}/glove/angles"),
                    joints(
                        gauntlet_devices::cyberglove::layout::SENSOR_NAMES_22
                            .iter()
                            .map(|s| (*s).to_owned())
                            .collect(),
                        JointField::Position,
                    ),
                ),
                StreamSpec::new(
                    Stage::GlovePairing(i),
                    format!("/{p}/glove/pairing"),
                    joints(vec!["skew_s".into()], JointField::Position),
                ),
                StreamSpec::new(
                    Stage::HandCommand(i),
                    format!("/{p}/hand/command"),
                    joints(dofs.clone(), JointField::Effort),
                ),
                StreamSpec::new(
                    Stage::HandState(i),
                    format!("/{p}/hand/joint_states"),
                    joints(dofs, JointField::PositionVelocityEffort),
                ),
            ]);
        }
    }
    if a.hands.is_some() {
        // Arm B's can (arm A's prism is the gripper's object stream below).
        out.push(StreamSpec::new(
            Stage::ObjectPose(1),
            "/b/object/pose",
            StreamKind::Pose {
                frame_id: "world".into(),
                child_frame: Some("b/object".into()),
            },
        ));
    }
    out.extend([
        StreamSpec::new(
            Stage::Gripper,
            "/a/gripper",
            StreamKind::Joints {
                names: vec!["closure".into(), "holding".into()],
                field: JointField::Position,
                links: None,
            },
        ),
        StreamSpec::new(
            Stage::ObjectPosition,
            topic::TF,
            StreamKind::Point {
                parent: "a/base_link".into(),
                child: "prism".into(),
            },
        ),
    ]);
    out
}

/// The topic group of what the servo is fed: `tracker`, or `wrist` (the paired pose) when the
/// arms carry hands.
pub fn input_topic(hands: bool) -> &'static str {
    if hands { "wrist" } else { "tracker" }
}

/// What a recording of a dual-arm run stores: the scenario file, the robot description, the
/// seed (enough to replay it) and its streams.
pub fn recording_info(
    a: &DualArm,
    text: &str,
    origin: &str,
    name: &str,
    seed: u64,
) -> RecordingInfo {
    let metadata = [
        ("scenario", name.to_owned()),
        (
            "scenario_kind",
            if a.hands.is_some() {
                super::DUAL_HAND
            } else {
                super::DUAL_ARM
            }
            .to_owned(),
        ),
        ("scenario_toml", text.to_owned()),
        ("scenario_origin", origin.to_owned()),
        // Arm A's description (seed 002's figures draw arm A; each arm's is latched below).
        ("urdf", a.urdfs[0].to_owned()),
        ("seed", seed.to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();
    RecordingInfo {
        metadata,
        streams: streams(a),
        latched: ARMS
            .iter()
            .zip(a.urdfs)
            .map(|(p, u)| (format!("/{p}/robot_description"), u.to_owned()))
            .collect(),
    }
}

/// The live view's scene: both arms, the table, the box and the prism; the camera the
/// operator of arm A uses.
pub fn live_scene(s: &DualScenario) -> gauntlet_view::live::Scene {
    use gauntlet_view::live::{CameraRule, Scene, ViewBox};
    let mut boxes: Vec<ViewBox> = scene_boxes(&s.scene)
        .into_iter()
        .map(|b| ViewBox {
            id: b.name.to_owned(),
            frame: "world".into(),
            locked: false,
            center: b.center,
            size: b.size,
            rgba: if b.name == "table" {
                [0.6, 0.45, 0.3, 1.0]
            } else {
                [0.35, 0.35, 0.4, 0.8]
            },
        })
        .collect();
    // The operators' hands where the coupling puts them (the `{arm}/hand` frames on `/tf`).
    for p in ARMS {
        boxes.push(ViewBox {
            id: format!("{p}/hand"),
            frame: format!("{p}/hand"),
            locked: true,
            center: [0.0; 3],
            size: [0.025; 3],
            rgba: [0.2, 0.7, 0.9, 0.7],
        });
    }
    // The prism: the gripper's (its grasp point on /tf), or the hand's (its centre).
    boxes.push(ViewBox {
        id: "prism".into(),
        frame: "prism".into(),
        locked: true,
        center: [0.0; 3],
        size: s.hands.as_ref().map_or([0.03, 0.03, 0.06], |h| h.a.size_m),
        rgba: [0.85, 0.2, 0.2, 1.0],
    });
    Scene {
        robots: ARMS
            .iter()
            .enumerate()
            .map(|(k, p)| (s.urdf(k).to_owned(), format!("{p}/")))
            .collect(),
        boxes,
        camera: CameraRule::ServoView {
            events: "/a/events".into(),
            parent: "world".into(),
            at: [s.scene.table_center[0], s.scene.table_center[1], 0.1],
            yaw_deg: s.coupling.camera_yaw_deg,
        },
    }
}
