//! Recordings read back exactly; damage is reported with its offset and what comes before it
//! is still delivered.

use std::collections::BTreeMap;

use gauntlet_core::{Hand, Stage, Tap};
use gauntlet_record::{FLUSH_EVERY, JointStateMsg, Overflow, Recorder, RecordingInfo, topic, walk};

fn record(path: &std::path::Path, steps: u64) -> Vec<[f64; 6]> {
    let info = RecordingInfo {
        metadata: BTreeMap::from([("scenario".to_owned(), "test".to_owned())]),
        joint_names: (1..=6).map(|j| format!("joint{j}")).collect(),
        ..RecordingInfo::default()
    };
    let mut rec = Recorder::create(path, info, Overflow::Wait).expect("create");
    let mut sent = Vec::new();
    for k in 0..steps {
        let t = k as f64 * 0.002;
        let v: [f64; 6] = std::array::from_fn(|j| (k as f64 * 0.37 + j as f64).sin() / 3.0);
        rec.record(Stage::GloveRaw(Hand::Left), t, &[k as f64; 20]);
        rec.record(Stage::Command, t, &v);
        rec.record(Stage::RobotPosition, t, &v);
        rec.record(Stage::RobotVelocity, t, &v);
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
