//! `gauntlet calibrate` driven through its prompts, the glove a CyberGlove double whose posture
//! changes pose by pose; the file it writes loads as a calibration.

use std::io::{BufRead, BufReader, Write};
use std::process::{Command, Stdio};

use gauntlet_core::{Finger, FingerJoint, Hand, channel};
use gauntlet_devices::cyberglove::GloveDouble;

const ABDUCTION: [usize; 4] = [3, 10, 14, 18];

fn pose(name: &str) -> Vec<u8> {
    (0..22)
        .map(|i| match (name, ABDUCTION.contains(&i)) {
            ("fist", false) => 200,
            ("spread", true) => 150,
            _ => 50,
        })
        .collect()
}

fn run(double: &GloveDouble, out: &std::path::Path, poses: [&str; 3]) -> (bool, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args([
            "calibrate",
            "--glove",
            &format!("cyberglove:{}:right", double.path()),
            "--operator",
            "alice",
            "--out",
            out.to_str().expect("utf-8"),
            "--hold",
            "0.4",
            "--force",
        ])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let mut stdin = child.stdin.take().expect("piped");
    let mut transcript = String::new();
    let mut step = 0;
    for line in BufReader::new(child.stdout.take().expect("piped")).lines() {
        let line = line.expect("text");
        transcript.push_str(&line);
        transcript.push('\n');
        if line.starts_with("step ") {
            double.set_posture(&pose(poses[step]));
            std::thread::sleep(std::time::Duration::from_millis(50));
            step += 1;
            stdin.write_all(b"\n").expect("enter");
            stdin.flush().expect("flush");
        }
    }
    drop(stdin);
    let out = child.wait_with_output().expect("exits");
    (
        out.status.success(),
        transcript,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn three_held_poses_make_a_calibration_the_scenarios_read() {
    let double = GloveDouble::spawn(22, None).expect("pty");
    let dir = std::env::temp_dir().join(format!("gauntlet-cal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let file = dir.join("alice.toml");
    let (ok, transcript, err) = run(&double, &file, ["flat", "fist", "spread"]);
    assert!(ok, "{transcript}\n{err}");
    assert_eq!(transcript.matches("step ").count(), 3, "{transcript}");
    assert!(
        transcript.contains("samples, largest movement 0 counts"),
        "{transcript}"
    );
    let text = std::fs::read_to_string(&file).expect("written");
    let cal = gauntlet_signal::Calibration::from_toml(&text, "alice.toml").expect("loads");
    assert_eq!(cal.operator, "alice");
    let r = cal.hand(Hand::Right);
    let pip = r.range(channel(Finger::Index, FingerJoint::Pip));
    assert_eq!((pip.raw_min, pip.raw_max), (50.0, 200.0));
    let spread = r.range(channel(Finger::Little, FingerJoint::Spread));
    assert_eq!((spread.raw_min, spread.raw_max), (50.0, 150.0));
    // The left hand, not calibrated, keeps the embedded ranges.
    let embedded = gauntlet_signal::Calibration::from_toml(
        gauntlet_scenarios::config::DEFAULT_CALIBRATION,
        "embedded",
    )
    .expect("embedded");
    assert_eq!(cal.left, embedded.left);

    // Poses swapped: the sensors did not move the way the poses need; refused by channel.
    let (ok, _, err) = run(&double, &file, ["fist", "flat", "spread"]);
    assert!(!ok);
    assert!(
        err.contains("index_pip: fist read 50, not above flat 200"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
