//! Recordings read back exactly; damage is reported with its offset and what comes before it
//! is still delivered.

use std::collections::BTreeMap;

use gauntlet_core::{Hand, Stage, Tap};
use gauntlet_record::{
    ButtonsMsg, EventMsg, FLUSH_EVERY, JointField, JointStateMsg, Overflow, PoseMsg, Recorder,
    RecordingInfo, StreamKind, StreamSpec, VerdictMsg, topic, walk,
};

fn joints(field: JointField) -> StreamKind {
    StreamKind::Joints {
        names: (1..=6).map(|j| format!("joint{j}")).collect(),
        field,
        links: None,
    }
}

fn record(path: &std::path::Path, steps: u64) -> Vec<[f64; 6]> {
    let info = RecordingInfo {
        metadata: BTreeMap::from([("scenario".to_owned(), "test".to_owned())]),
        streams: vec![
            StreamSpec::new(
                Stage::GloveRaw(Hand::Left),
                "/glove/left/raw",
                joints(JointField::Position),
            ),
            StreamSpec::new(
                Stage::Command(0),
                "/arm/command",
                joints(JointField::Velocity),
            ),
            StreamSpec::new(
                Stage::JointStates(0),
                topic::JOINT_STATES,
                joints(JointField::PositionVelocity),
            ),
        ],
        latched: Vec::new(),
    };
    let mut rec = Recorder::create(path, info, Overflow::Wait).expect("create");
    let mut sent = Vec::new();
    for k in 0..steps {
        let t = k as f64 * 0.002;
        let v: [f64; 6] = std::array::from_fn(|j| (k as f64 * 0.37 + j as f64).sin() / 3.0);
        rec.record(Stage::GloveRaw(Hand::Left), t, &[k as f64; 20]);
        rec.record(Stage::Command(0), t, &v);
        let mut state = [0.0; 12];
        state[..6].copy_from_slice(&v);
        state[6..].copy_from_slice(&v);
        rec.record(Stage::JointStates(0), t, &state);
        // Not declared: not recorded.
        rec.record(Stage::Gripper, t, &[0.0, 1.0]);
        sent.push(v);
    }
    let stats = rec.finish(Some("{\"ok\":true}".into())).expect("finish");
    assert_eq!(stats.dropped, 0);
    assert_eq!(stats.messages, steps * 3);
    sent
}

fn commands(file: &[u8]) -> (Vec<Vec<f64>>, gauntlet_record::Contents) {
    let mut out = Vec::new();
    let c = walk(file, |m| {
        if m.channel.topic == "/arm/command" {
            out.push(JointStateMsg::decode(m.data).expect("decodes").velocity);
        }
    })
    .expect("is MCAP");
    (out, c)
}

#[test]
fn a_recording_reads_back_bit_for_bit() {
    let dir = std::env::temp_dir().join(format!("gauntlet-rec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("a.mcap");
    let sent = record(&path, 3000);
    let file = std::fs::read(&path).expect("read");
    let (got, c) = commands(&file);
    assert!(c.complete, "{:?}", c.damage);
    assert_eq!(c.damage, None);
    assert_eq!(got.len(), sent.len());
    for (a, b) in got.iter().zip(&sent) {
        assert_eq!(
            a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            b.map(f64::to_bits)
        );
    }
    let meta = &c.metadata["gauntlet"];
    assert_eq!(meta["scenario"], "test");
    assert_eq!(meta["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(c.metadata["summary"]["json"], "{\"ok\":true}");
    let topics: Vec<_> = c.channels.values().map(|c| c.topic.as_str()).collect();
    assert!(topics.contains(&topic::JOINT_STATES), "{topics:?}");
    assert!(c.channels.values().all(|c| c.encoding == "cdr"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_cut_or_corrupted_file_keeps_what_came_before_the_damage() {
    let dir = std::env::temp_dir().join(format!("gauntlet-cut-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("a.mcap");
    let steps = 4 * FLUSH_EVERY;
    let sent = record(&path, steps);
    let file = std::fs::read(&path).expect("read");
    let mut previous = 0;
    for tenth in 1..10 {
        let cut = file.len() * tenth / 10;
        let (got, c) = commands(&file[..cut]);
        let d = c.damage.expect("a cut file is damaged");
        assert!(d.offset <= cut as u64 && !c.complete, "{d}");
        assert!(got.len() >= previous, "cutting later never loses more");
        previous = got.len();
        for (a, b) in got.iter().zip(&sent) {
            assert_eq!(a.as_slice(), b.as_slice());
        }
    }
    assert!(previous > 0, "chunks before the cut are readable");
    // At most the chunks after the cut are lost: cutting at 90 % keeps well over half.
    assert!(previous as u64 > steps / 2, "{previous}");

    let mut bad = file.clone();
    let mid = bad.len() / 2;
    for b in &mut bad[mid..mid + 16] {
        *b ^= 0x5a;
    }
    let (got, c) = commands(&bad);
    let d = c.damage.expect("corruption is found");
    assert!(d.offset as usize <= mid, "{d}");
    assert!(!got.is_empty() && got.len() < sent.len());

    let e = walk(b"PK\x03\x04 this is a zip file", |_| {}).expect_err("foreign");
    assert!(e.to_string().contains("not an MCAP file"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_stream_kind_decodes_to_what_was_tapped() {
    let dir = std::env::temp_dir().join(format!("gauntlet-kinds-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("a.mcap");
    let names = |v: &[&str]| v.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
    let info = RecordingInfo {
        streams: vec![
            StreamSpec::new(
                Stage::TrackerRaw(0),
                "/a/tracker/raw",
                StreamKind::Pose {
                    frame_id: "tracker".into(),
                    child_frame: Some("wrist".into()),
                },
            ),
            StreamSpec::new(
                Stage::TrackerButtons(0),
                "/a/tracker/buttons",
                StreamKind::Buttons,
            ),
            StreamSpec::new(
                Stage::GuardVerdict(0),
                "/a/guard",
                StreamKind::Verdict {
                    reasons: names(&["valid", "workspace"]),
                    bodies: names(&["a/wrist", "table"]),
                },
            ),
            StreamSpec::new(
                Stage::ServoEvent(0),
                "/a/events",
                StreamKind::Event {
                    events: names(&["hold", "view"]),
                    reasons: names(&["", "workspace"]),
                },
            ),
        ],
        latched: vec![("/robot_description".into(), "<robot/>".into())],
        ..RecordingInfo::default()
    };
    let mut rec = Recorder::create(&path, info, Overflow::Wait).expect("create");
    let pose = [0.1, -0.2, 0.3, 0.0, 0.0, 0.6, 0.8];
    rec.record(Stage::TrackerRaw(0), 1.5, &pose);
    rec.record(Stage::TrackerButtons(0), 1.5, &[1.0]);
    rec.record(Stage::GuardVerdict(0), 1.5, &[1.0, 0.0, 1.0, 0.004, 12.5]);
    rec.record(
        Stage::GuardVerdict(0),
        1.6,
        &[0.0, -1.0, -1.0, f64::NAN, 9.0],
    );
    rec.record(Stage::ServoEvent(0), 1.5, &[1.0, 0.0, 90.0, 0.5]);
    rec.finish(None).expect("finish");
    let file = std::fs::read(&path).expect("read");
    let mut seen = 0;
    let c = walk(&file, |m| {
        seen += 1;
        // Every cut of every message is an error for every decoder, never a panic or a value.
        for cut in 0..m.data.len() {
            let d = &m.data[..cut];
            assert!(PoseMsg::decode(d).is_err() || m.channel.topic != "/a/tracker/raw");
            assert!(ButtonsMsg::decode(d).is_err() || m.channel.topic != "/a/tracker/buttons");
            assert!(VerdictMsg::decode(d).is_err() || m.channel.topic != "/a/guard");
            assert!(EventMsg::decode(d).is_err() || m.channel.topic != "/a/events");
            // Decoding as the wrong type must not panic either.
            let _ = (
                PoseMsg::decode(d),
                ButtonsMsg::decode(d),
                VerdictMsg::decode(d),
                EventMsg::decode(d),
                JointStateMsg::decode(d),
            );
        }
        match m.channel.topic.as_str() {
            "/a/tracker/raw" => {
                let p = PoseMsg::decode(m.data).expect("pose");
                assert_eq!(
                    (p.stamp, p.frame_id.as_str(), p.pose),
                    (1_500_000_000, "tracker", pose)
                );
            }
            "/a/tracker/buttons" => {
                assert_eq!(ButtonsMsg::decode(m.data).expect("joy").buttons, [1]);
            }
            "/a/guard" if m.log_time == 1_600_000_000 => {
                let v = VerdictMsg::decode(m.data).expect("verdict");
                assert_eq!(
                    (v.verdict.as_str(), v.body_a.as_str(), v.body_b.as_str()),
                    ("valid", "", "")
                );
                assert!(v.distance.is_nan());
            }
            "/a/guard" => {
                let v = VerdictMsg::decode(m.data).expect("verdict");
                assert_eq!(
                    (v.verdict.as_str(), v.body_a.as_str(), v.body_b.as_str()),
                    ("workspace", "a/wrist", "table")
                );
                assert_eq!((v.distance, v.condition_number), (0.004, 12.5));
            }
            "/a/events" => {
                let e = EventMsg::decode(m.data).expect("event");
                assert_eq!((e.event.as_str(), e.reason.as_str()), ("view", ""));
                assert_eq!((e.camera_yaw_deg, e.scale), (90.0, 0.5));
            }
            "/robot_description" => assert_eq!(m.log_time, 0),
            "/tf" => {
                // The pose as a frame: one transform tracker → wrist.
                assert_eq!(m.log_time, 1_500_000_000);
                assert!(m.data.windows(5).any(|w| w == b"wrist"));
            }
            other => panic!("unexpected topic {other}"),
        }
    })
    .expect("reads");
    assert_eq!(seen, 7);
    assert!(c.complete);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_shipped_ros2_interface_package_matches_the_recorded_schemas() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../ros2/gauntlet_msgs");
    let cmake = std::fs::read_to_string(dir.join("CMakeLists.txt")).expect("CMakeLists.txt");
    for (name, text) in gauntlet_record::schema::GAUNTLET_MSGS {
        let file = dir.join("msg").join(format!("{name}.msg"));
        let shipped = std::fs::read_to_string(&file).expect("shipped .msg");
        assert_eq!(
            shipped,
            text,
            "{} differs from the recorded schema",
            file.display()
        );
        assert!(
            cmake.contains(&format!("\"msg/{name}.msg\"")),
            "{name} not built"
        );
        let schema = gauntlet_record::schema::definition(&format!("gauntlet_msgs/msg/{name}"))
            .expect("a schema");
        assert!(
            schema.starts_with(text),
            "{name}: the recording's schema starts with the .msg"
        );
    }
}

#[test]
fn a_length_that_claims_more_than_the_file_is_damage_not_an_allocation() {
    // A header record whose profile string claims 2 GiB (what the `recording` fuzz target
    // found: the MCAP parser reserved the memory before reading).
    let mut file = b"\x89MCAP0\r\n".to_vec();
    file.push(0x01);
    file.extend_from_slice(&8u64.to_le_bytes());
    file.extend_from_slice(&0x8000_0000u32.to_le_bytes());
    file.extend_from_slice(&0u32.to_le_bytes());
    let c = walk(&file, |_| {}).expect("is MCAP");
    let d = c.damage.expect("damage");
    assert_eq!(d.offset, 8, "{d}");
    assert!(d.what.contains("header profile"), "{d}");
    // The same inside a chunk: a channel whose topic claims 4 GiB.
    let mut inner = vec![0x04u8];
    let mut body = Vec::new();
    body.extend_from_slice(&1u16.to_le_bytes());
    body.extend_from_slice(&0u16.to_le_bytes());
    body.extend_from_slice(&u32::MAX.to_le_bytes());
    inner.extend_from_slice(&(body.len() as u64).to_le_bytes());
    inner.extend_from_slice(&body);
    let mut chunk = Vec::new();
    chunk.extend_from_slice(&0u64.to_le_bytes());
    chunk.extend_from_slice(&0u64.to_le_bytes());
    chunk.extend_from_slice(&(inner.len() as u64).to_le_bytes());
    chunk.extend_from_slice(&0u32.to_le_bytes());
    chunk.extend_from_slice(&0u32.to_le_bytes()); // no compression
    chunk.extend_from_slice(&(inner.len() as u64).to_le_bytes());
    chunk.extend_from_slice(&inner);
    let mut file = b"\x89MCAP0\r\n".to_vec();
    file.push(0x06);
    file.extend_from_slice(&(chunk.len() as u64).to_le_bytes());
    file.extend_from_slice(&chunk);
    let c = walk(&file, |_| {}).expect("is MCAP");
    let d = c.damage.expect("damage");
    assert!(d.what.contains("channel topic"), "{d}");
}

#[test]
fn the_inputs_the_fuzzer_found_are_damage_not_a_panic() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzzed");
    for name in ["attachment-panic.mcap", "header-2gib.mcap"] {
        let bytes = std::fs::read(dir.join(name)).expect("fixture");
        // Either not MCAP at all, or read up to a named damage: never a panic or an abort.
        if let Ok(c) = walk(&bytes, |_| {}) {
            assert!(c.damage.is_some() || c.complete, "{name}");
        }
    }
}

#[test]
fn every_flipped_byte_and_every_cut_is_damage_or_a_whole_file_never_a_panic() {
    let dir = std::env::temp_dir().join(format!("gauntlet-flip-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join("r.mcap");
    let sent = record(&path, 40);
    let bytes = std::fs::read(&path).expect("read");
    let mut damaged = 0;
    for at in 0..bytes.len() {
        let mut b = bytes.clone();
        b[at] ^= 0xFF;
        let Ok((got, c)) = std::panic::catch_unwind(|| {
            let mut got = Vec::new();
            let c = walk(&b, |m| {
                if m.channel.topic == "/arm/command" {
                    got.push(JointStateMsg::decode(m.data).map(|j| j.velocity));
                }
            });
            (got, c)
        }) else {
            panic!("flipping byte {at} panics the reader");
        };
        let Ok(c) = c else { continue };
        damaged += usize::from(c.damage.is_some());
        // Whatever is delivered is what was sent: a chunk is used only if its CRC matches.
        for (k, j) in got.iter().enumerate() {
            if let Ok(v) = j {
                assert_eq!(v.as_slice(), &sent[k][..], "byte {at}, command {k}");
            }
        }
    }
    assert!(
        damaged > bytes.len() / 2,
        "{damaged} of {} flips seen",
        bytes.len()
    );
    for cut in 0..bytes.len() {
        let c = walk(&bytes[..cut], |_| {});
        if let Ok(c) = c {
            assert!(c.damage.is_some(), "a cut at {cut} is not whole");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_zstd_file_from_the_reference_writer_reads_whole() {
    // Written by the Python `mcap` writer (tools/gen_zstd_fixture.py), zstd chunks.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/python-zstd.mcap"
    );
    let bytes = std::fs::read(path).expect("fixture");
    let mut got = Vec::new();
    let c = walk(&bytes, |m| {
        got.push(String::from_utf8_lossy(m.data).into_owned())
    })
    .expect("MCAP");
    assert!(c.complete && c.damage.is_none(), "{:?}", c.damage);
    let want: Vec<String> = (0..100).map(|k| format!("message {k}")).collect();
    assert_eq!(got, want);
    assert_eq!(
        c.metadata["written_by"]["tool"],
        "tools/gen_zstd_fixture.py"
    );
}
