//! The live view speaks the Foxglove WebSocket protocol: a client sees the run's channels
//! advertised with their schemas, subscribes, and receives the recorder's messages.

use std::net::TcpStream;
use std::time::{Duration, Instant};

use gauntlet_core::{Stage, Tap};
use gauntlet_record::{JointStateMsg, Overflow, Recorder, RecordingInfo};
use gauntlet_scenarios::config::{ControllerKind, DEFAULT_URDF, Loaded};
use gauntlet_scenarios::{arm_hand, dual_arm, glove_fuzzy_ur3e};
use gauntlet_view::live::Scene;
use nalgebra::Point3;
use tungstenite::client::IntoClientRequest;
use tungstenite::stream::MaybeTlsStream;
use tungstenite::{Message, WebSocket};

fn read(ws: &mut WebSocket<MaybeTlsStream<TcpStream>>) -> Option<Message> {
    match ws.read() {
        Ok(m) => Some(m),
        Err(tungstenite::Error::Io(e))
            if matches!(
                e.kind(),
                std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
            ) =>
        {
            None
        }
        Err(e) => panic!("websocket: {e}"),
    }
}

/// Serve `scene`, feed it a recording of `info` whose ticks `tick` taps, and return the first
/// `JointState` received on `joints` and the first `/view` message that `view_ok` accepts, after
/// checking that every topic of `wanted` was advertised.
fn serve(
    scene: Scene,
    info: RecordingInfo,
    wanted: &[&str],
    joints: &str,
    view_ok: impl Fn(&str) -> bool,
    tick: impl Fn(&mut Recorder, f64),
) -> JointStateMsg {
    let (view, mirror) = gauntlet_view::live::start("127.0.0.1", 0, scene).expect("server starts");
    let mut request = format!("ws://127.0.0.1:{}", view.port())
        .into_client_request()
        .expect("request");
    request.headers_mut().insert(
        "Sec-WebSocket-Protocol",
        "foxglove.sdk.v1".parse().expect("header"),
    );
    let (mut ws, response) = tungstenite::connect(request).expect("connects");
    assert_eq!(
        response.headers()["sec-websocket-protocol"],
        "foxglove.sdk.v1"
    );
    if let MaybeTlsStream::Plain(s) = ws.get_mut() {
        s.set_read_timeout(Some(Duration::from_millis(50)))
            .expect("timeout");
    }
    let mut rec = Recorder::start(None, info, Overflow::Wait, Some(mirror)).expect("recorder");

    // Channels: id → (topic, schema name, encoding).
    let mut channels = std::collections::BTreeMap::new();
    let deadline = Instant::now() + Duration::from_secs(20);
    while !wanted.iter().all(|w| {
        channels
            .values()
            .any(|(t, _, _): &(String, String, String)| t == w)
    }) {
        assert!(Instant::now() < deadline, "advertised so far: {channels:?}");
        if let Some(Message::Text(text)) = read(&mut ws) {
            let j: serde_json::Value = serde_json::from_str(&text).expect("JSON");
            if j["op"] == "advertise" {
                for c in j["channels"].as_array().expect("channels") {
                    channels.insert(
                        c["id"].as_u64().expect("id"),
                        (
                            c["topic"].as_str().unwrap_or("").to_owned(),
                            c["schemaName"].as_str().unwrap_or("").to_owned(),
                            c["encoding"].as_str().unwrap_or("").to_owned(),
                        ),
                    );
                }
            }
        }
    }
    let id_of = |topic: &str| {
        channels
            .iter()
            .find(|(_, (t, _, _))| t == topic)
            .map(|(id, _)| *id)
            .expect("advertised")
    };
    assert_eq!(channels[&id_of(joints)].1, "sensor_msgs/msg/JointState");
    assert_eq!(channels[&id_of(joints)].2, "cdr");
    assert_eq!(channels[&id_of("/scene")].1, "foxglove.SceneUpdate");
    let subscribe = serde_json::json!({
        "op": "subscribe",
        "subscriptions": [
            {"id": 1, "channelId": id_of(joints)},
            {"id": 2, "channelId": id_of("/view")},
        ]
    });
    ws.send(Message::Text(subscribe.to_string().into()))
        .expect("subscribe");

    let (mut state, mut camera) = (None, None);
    let mut k = 0u64;
    while state.is_none() || camera.is_none() {
        assert!(
            Instant::now() < deadline,
            "state {state:?} camera {camera:?}"
        );
        tick(&mut rec, k as f64 * 0.002);
        rec.publish();
        k += 1;
        match read(&mut ws) {
            Some(Message::Binary(b)) if b.first() == Some(&1) && b.len() > 13 => {
                let sub = u32::from_le_bytes([b[1], b[2], b[3], b[4]]);
                let payload = &b[13..];
                if sub == 1 {
                    state = Some(JointStateMsg::decode(payload).expect("CDR JointState"));
                } else if sub == 2 {
                    let text = String::from_utf8_lossy(payload).into_owned();
                    if view_ok(&text) {
                        camera = Some(text);
                    }
                }
            }
            _ => std::thread::sleep(Duration::from_millis(2)),
        }
    }
    rec.finish(None).expect("finishes");
    view.stop();
    state.expect("received")
}

const Q: [f64; 6] = [0.1, -1.2, 1.0, -0.5, 0.2, 0.3];

fn state() -> [f64; 12] {
    let mut s = [0.0; 12];
    s[..6].copy_from_slice(&Q);
    s
}

#[test]
fn a_foxglove_client_sees_the_channels_and_receives_the_run() {
    let loaded = Loaded::embedded().expect("embedded");
    let info = glove_fuzzy_ur3e::recording_info(&loaded, ControllerKind::Fuzzy, 1).expect("info");
    let scene = Scene::single(
        DEFAULT_URDF,
        Point3::new(0.3, 0.0, 0.05),
        Point3::new(0.3, 0.2, 0.05),
    );
    let got = serve(
        scene,
        info,
        &[
            "/joint_states",
            "/tf",
            "/scene",
            "/view",
            "/glove/left/normalised",
            "/arm/supervisor",
        ],
        "/joint_states",
        |v| v.contains("\"camera\":\"world\""),
        |rec, t| {
            rec.record(Stage::JointStates(0), t, &state());
            rec.record(Stage::Gripper, t, &[0.0, 0.0]);
        },
    );
    assert_eq!(got.position, Q);
    assert_eq!(got.name[0], "shoulder_pan_joint");
}

#[test]
fn the_dual_arm_view_shows_both_arms_and_follows_the_operators_camera() {
    let s = dual_arm::DualScenario::parse(dual_arm::DUAL_SCENARIO, "embedded").expect("parses");
    let a = dual_arm::assemble(&s, 1, &Default::default(), &Default::default()).expect("assembles");
    let info = dual_arm::recording_info(&a, dual_arm::DUAL_SCENARIO, "embedded", &s.name, 1);
    let got = serve(
        dual_arm::live_scene(&s),
        info,
        &[
            "/a/joint_states",
            "/b/joint_states",
            "/a/tracker/filtered",
            "/b/guard",
            "/tf",
            "/scene",
            "/view",
        ],
        "/b/joint_states",
        // The operator switched to the side camera: the view turned with it.
        |v| v.contains("yaw 90 deg"),
        |rec, t| {
            rec.record(Stage::JointStates(1), t, &state());
            rec.record(Stage::ServoEvent(0), t, &[4.0, 0.0, 90.0, 1.0]);
        },
    );
    assert_eq!(got.position, Q);
}

#[test]
fn the_arm_hand_view_takes_the_camera_seed_001s_rule_recorded() {
    // The run decides the camera (the world view while the SpaceMouse moves the arm, hand-eye
    // while the glove moves the hand) and records it on `/camera`; the live view follows it.
    let text = arm_hand::ARM_HAND_SCENARIO;
    let s = arm_hand::ArmHandScenario::parse(text, "embedded").expect("parses");
    let a = arm_hand::assemble(&s, 1, &Default::default(), &Default::default()).expect("assembles");
    for (decided, shown) in [
        (1.0, "\"camera\":\"hand-eye\",\"active_input\":\"hand\""),
        (0.0, "\"camera\":\"world\",\"active_input\":\"arm\""),
    ] {
        let info = arm_hand::recording_info(&a, text, "embedded", &s.name, 1);
        let got = serve(
            arm_hand::live_scene(&s),
            info,
            &["/arm/joint_states", "/camera", "/tf", "/scene", "/view"],
            "/arm/joint_states",
            |v| v.contains(shown),
            |rec, t| {
                rec.record(Stage::JointStates(0), t, &state());
                rec.record(Stage::Camera(0), t, &[decided]);
            },
        );
        assert_eq!(got.position, Q);
    }
}
