//! Recordings: every stream to MCAP, a bit-for-bit replay, inspection, and damage that names
//! its offset while everything before it stays readable.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use gauntlet_runtime::replay::Recording;
use gauntlet_scenarios::RunOptions;
use gauntlet_scenarios::config::Loaded;
use gauntlet_scenarios::glove_fuzzy_ur3e::run;
use gauntlet_scenarios::replay;
use gauntlet_view::inspect::inspect;

use crate::common;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gauntlet-record-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The default scenario cut to `seconds` of simulated time.
fn short(seconds: f64) -> Loaded {
    Loaded::embedded()
        .and_then(|l| l.with_time_limit(seconds))
        .expect("loads")
}

fn record(loaded: &Loaded, path: &Path) -> gauntlet_scenarios::glove_fuzzy_ur3e::GloveSummary {
    let opts = RunOptions {
        record: Some(path.to_owned()),
        ..RunOptions::default()
    };
    run(loaded, opts, &mut ()).expect("runs")
}

#[test]
fn a_recorded_run_replays_bit_for_bit_and_a_changed_pipeline_does_not() {
    let dir = temp("replay");
    let path = dir.join("run.mcap");
    let summary = record(&short(8.0), &path);
    let r = summary.recording.as_ref().expect("recorded");
    assert_eq!(r.dropped, 0);
    assert!(r.messages > 8 * 500 * 5, "{}", r.messages);

    let rec = Recording::open(&path).expect("opens");
    assert!(rec.contents.complete && rec.contents.damage.is_none());
    let report = replay(&rec).expect("replays");
    assert_eq!(report.commands, summary.steps);
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
    assert!(report.samples > 2 * 8 * 85);

    // The same samples through the other controller give other commands: the check can fail.
    let mut other = Recording::open(&path).expect("opens");
    other
        .contents
        .metadata
        .get_mut("gauntlet")
        .expect("metadata")
        .insert("controller".into(), "piecewise".into());
    let report = replay(&other).expect("replays");
    assert!(!report.reproduced());
    assert!(report.first_mismatch.is_some());

    // A recording of another format version is refused, saying so.
    other
        .contents
        .metadata
        .get_mut("gauntlet")
        .expect("metadata")
        .insert("format".into(), "99".into());
    let e = format!("{:#}", replay(&other).expect_err("refused"));
    assert!(
        e.contains("format 99") && e.contains("replays format 1"),
        "{e}"
    );

    let i = inspect(&rec).expect("inspects");
    let topic = |name: &str| i.channels.iter().find(|c| c.topic == name).expect(name);
    assert!((topic("/arm/command").rate_hz - 500.0).abs() < 1.0);
    assert!((topic("/glove/left/raw").rate_hz - 90.0).abs() < 1.0);
    assert_eq!(topic("/joint_states").schema, "sensor_msgs/msg/JointState");
    assert!(i.summary.is_some());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_reference_mcap_reader_decodes_the_recording() {
    let Some(python) = common::python("reference MCAP check") else {
        return;
    };
    let dir = temp("reference");
    let path = dir.join("run.mcap");
    record(&short(3.0), &path);
    let j = common::tool(&python, "check_mcap.py", &path);
    // Our reader and the reference agree on every command, to the last bit.
    let rec = Recording::open(&path).expect("opens");
    let mut ours = Vec::new();
    gauntlet_record::walk(&rec.bytes, |m| {
        if m.channel.topic == "/arm/command" {
            ours.push(
                gauntlet_record::JointStateMsg::decode(m.data)
                    .expect("decodes")
                    .velocity,
            );
        }
    })
    .expect("walks");
    let theirs = j["commands"]["/arm/command"].as_array().expect("commands");
    assert_eq!(theirs.len(), ours.len());
    for (t, o) in theirs.iter().zip(&ours) {
        let t: Vec<f64> = t
            .as_array()
            .expect("row")
            .iter()
            .map(|v| v.as_str().expect("repr").parse().expect("float"))
            .collect();
        assert_eq!(
            t.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            o.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
    for topic in [
        "/joint_states",
        "/tf",
        "/arm/supervisor",
        "/glove/right/normalised",
        "/robot_description",
    ] {
        assert!(
            j["topics"][topic]["count"].as_u64().unwrap_or(0) > 0,
            "{topic}: {}",
            j["topics"]
        );
    }
    assert_eq!(
        j["topics"]["/joint_states"]["first"]["name"][0],
        "shoulder_pan_joint"
    );
    std::fs::remove_dir_all(&dir).ok();
}

fn gauntlet(args: &[&std::ffi::OsStr]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args(args)
        .output()
        .expect("runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_killed_run_leaves_a_readable_recording_up_to_its_last_chunk() {
    let dir = temp("killed");
    let path = dir.join("killed.mcap");
    let mut child = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args(["run", "--realtime", "--record"])
        .arg(&path)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("starts");
    std::thread::sleep(std::time::Duration::from_millis(3500));
    child.kill().expect("killed");
    child.wait().expect("reaped");

    let (code, out, err) = gauntlet(&["inspect".as_ref(), path.as_os_str()]);
    assert_eq!(code, 3, "partial: {err}");
    assert!(
        out.contains("DAMAGED at byte") && out.contains("did not finish"),
        "{out}"
    );
    let (code, out, err) = gauntlet(&["replay".as_ref(), path.as_os_str()]);
    assert_eq!(code, 3, "partial: {out}{err}");
    assert!(
        out.contains("reproduced bit for bit up to the damage") && out.contains("damage"),
        "{out}"
    );
    let commands: u64 = out
        .lines()
        .find_map(|l| l.strip_prefix("commands"))
        .and_then(|l| l.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .expect("a commands line");
    // At least the chunks older than a second reached the disk.
    assert!(commands > 500, "{out}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn ctrl_c_brings_the_arm_to_rest_closes_the_recording_and_prints_the_summary() {
    let dir = temp("interrupted");
    let path = dir.join("interrupted.mcap");
    let child = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args(["run", "dual-arm", "--realtime", "--json", "--record"])
        .arg(&path)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    std::thread::sleep(std::time::Duration::from_millis(2500));
    // SIGINT, as Ctrl-C sends it.
    let killed = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let out = child.wait_with_output().expect("finishes");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(130), "{stdout}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).expect("a JSON summary");
    assert_eq!(summary["interrupted"], true);
    assert!(summary["halted_in_s"].as_f64().is_some(), "{summary}");
    // The file is closed properly, with the summary in it, and replays whole.
    let (code, out, err) = gauntlet(&["inspect".as_ref(), path.as_os_str()]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("state           complete"), "{out}");
    assert!(out.contains("stopped on request"), "{out}");
    let (code, out, err) = gauntlet(&["replay".as_ref(), path.as_os_str()]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("result              reproduced bit for bit"),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_foreign_or_cut_file_gets_a_clear_error() {
    let dir = temp("bad");
    let foreign = dir.join("foreign.mcap");
    std::fs::write(&foreign, b"%PDF-1.7 not a recording").expect("write");
    let (code, _, err) = gauntlet(&["replay".as_ref(), foreign.as_os_str()]);
    assert_eq!(code, 4, "bad input");
    assert!(
        err.contains("foreign.mcap") && err.contains("not an MCAP file"),
        "{err}"
    );

    let path = dir.join("run.mcap");
    record(&short(3.0), &path);
    let bytes = std::fs::read(&path).expect("read");
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).expect("write");
    let (code, out, _) = gauntlet(&["inspect".as_ref(), cut.as_os_str()]);
    assert_eq!(code, 3, "partial");
    assert!(out.contains("DAMAGED at byte"), "{out}");
    // A replay of the part before the cut reproduces, but says (and exits) partial.
    let (code, out, _) = gauntlet(&["replay".as_ref(), cut.as_os_str()]);
    assert_eq!(code, 3, "partial: {out}");
    assert!(out.contains("PARTIAL"), "{out}");
    let missing = dir.join("missing.mcap");
    let (code, _, err) = gauntlet(&["inspect".as_ref(), missing.as_os_str()]);
    assert_eq!(code, 4, "bad input");
    assert!(err.contains("missing.mcap"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_recording_made_before_the_runtime_still_replays_bit_for_bit() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/recorded-before-the-runtime.mcap");
    let rec = Recording::open(&path).expect("opens");
    let report = replay(&rec).expect("replays");
    assert_eq!(report.scenario, "glove-fuzzy-ur3e");
    assert_eq!(report.commands, 1000);
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
}
