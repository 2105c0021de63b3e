//! Dual-arm recordings: the same seed records the same run (every message, to the byte), a
//! recording replays bit for bit through the rebuilt servos and a changed scenario does not,
//! and two independent readers — the reference MCAP reader and `rosbags` — decode every
//! message and read the same commands.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gauntlet_record::JointStateMsg;
use gauntlet_runtime::replay::Recording;
use gauntlet_scenarios::RunOptions;
use gauntlet_scenarios::dual_arm::{self, DUAL_SCENARIO, DualSummary};
use gauntlet_scenarios::replay;
use gauntlet_view::inspect::inspect;

use crate::common;
use common::{python, tool};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gauntlet-dual-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn record(path: &Path, seed: u64) -> DualSummary {
    record_text(DUAL_SCENARIO, path, seed)
}

fn record_text(text: &str, path: &Path, seed: u64) -> DualSummary {
    let opts = RunOptions {
        record: Some(path.to_owned()),
        seed: Some(seed),
        ..RunOptions::default()
    };
    dual_arm::run(text, "embedded", opts, &mut ()).expect("runs")
}

/// Every message of a file: topic, log time, bytes.
fn messages(path: &Path) -> Vec<(String, u64, Vec<u8>)> {
    let bytes = std::fs::read(path).expect("reads");
    let mut out = Vec::new();
    gauntlet_record::walk(&bytes, |m| {
        out.push((m.channel.topic.clone(), m.log_time, m.data.to_vec()));
    })
    .expect("walks");
    out
}

/// Every command of each arm as our reader decodes it.
fn commands(path: &Path) -> BTreeMap<String, Vec<Vec<f64>>> {
    let mut out: BTreeMap<String, Vec<Vec<f64>>> = BTreeMap::new();
    for (topic, _, data) in messages(path) {
        if topic.ends_with("/command") {
            let v = JointStateMsg::decode(&data).expect("decodes").velocity;
            out.entry(topic).or_default().push(v);
        }
    }
    out
}

#[test]
fn the_same_seed_records_the_same_run_and_it_replays_bit_for_bit() {
    let dir = temp("replay");
    let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
    let s = record(&a, 3);
    assert!(s.task_success, "{:?}", s.failure);
    let r = s.recording.as_ref().expect("recorded");
    assert_eq!(r.dropped, 0);
    record(&b, 3);
    // The determinism contract: recording A equals recording B, message for message.
    let (ma, mb) = (messages(&a), messages(&b));
    assert_eq!(ma.len(), mb.len());
    assert!(ma == mb, "two runs of seed 3 recorded different messages");

    let rec = Recording::open(&a).expect("opens");
    let report = replay(&rec).expect("replays");
    assert_eq!(report.scenario, "dual-arm");
    assert_eq!(report.commands, 2 * s.steps);
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
    assert!(report.samples > 17 * (120 + 144));

    // The same readings through a servo with another scale give other commands: the check can
    // fail.
    let other = common::with_scenario_edited(&a, "scale = 1.0", "scale = 0.9");
    let report = replay(&other).expect("replays");
    assert!(!report.reproduced());
    assert!(report.first_mismatch.is_some());

    let i = inspect(&rec).expect("inspects");
    let topic = |name: &str| i.channels.iter().find(|c| c.topic == name).expect(name);
    assert!((topic("/a/command").rate_hz - 500.0).abs() < 1.0);
    assert!((topic("/a/tracker/raw").rate_hz - 120.0).abs() < 1.0);
    assert!((topic("/b/tracker/raw").rate_hz - 144.0).abs() < 1.0);
    assert_eq!(
        topic("/a/tracker/raw").schema,
        "geometry_msgs/msg/PoseStamped"
    );
    assert_eq!(topic("/b/guard").schema, "gauntlet_msgs/msg/GuardVerdict");
    assert!(
        topic("/a/events").messages >= 4,
        "holds, re-syncs, clutch, views"
    );
    assert!(i.peak_joint_speed_deg_s.contains_key("/b/joint_states"));
    // The hands and wrists are frames on /tf, for viewers.
    let tf: Vec<Vec<u8>> = ma
        .iter()
        .filter(|(t, _, _)| t == "/tf")
        .map(|(_, _, d)| d.clone())
        .collect();
    for frame in ["a/hand", "b/hand", "a/wrist", "a/base_link", "b/link_6"] {
        assert!(
            tf.iter()
                .any(|d| d.windows(frame.len()).any(|w| w == frame.as_bytes())),
            "no {frame} on /tf"
        );
    }
    assert!(i.summary.is_some());
    std::fs::remove_dir_all(&dir).ok();
}

fn same_commands(theirs: &serde_json::Value, ours: &BTreeMap<String, Vec<Vec<f64>>>, who: &str) {
    for (topic, ours) in ours {
        let theirs = theirs[topic].as_array().expect("commands");
        assert_eq!(theirs.len(), ours.len(), "{who}: {topic}");
        for (t, o) in theirs.iter().zip(ours) {
            let t: Vec<u64> = t
                .as_array()
                .expect("row")
                .iter()
                .map(|v| {
                    v.as_str()
                        .expect("repr")
                        .parse::<f64>()
                        .expect("float")
                        .to_bits()
                })
                .collect();
            assert_eq!(
                t,
                o.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                "{who}"
            );
        }
    }
}

#[test]
fn two_independent_readers_decode_a_dual_arm_recording() {
    let Some(python) = python("reference reader checks") else {
        return;
    };
    let dir = temp("readers");
    let path = dir.join("run.mcap");
    // The first 6 s (the reach, the grasp and the start of the lift: every stream written);
    // the Python readers take most of this test's time, in proportion to the messages.
    let short = DUAL_SCENARIO.replace("time_limit_s = 120.0", "time_limit_s = 6.0");
    assert_ne!(short, DUAL_SCENARIO);
    record_text(&short, &path, 7);
    let ours = commands(&path);
    assert_eq!(ours.len(), 2);
    let ours_topics: BTreeMap<String, usize> =
        messages(&path)
            .into_iter()
            .fold(BTreeMap::new(), |mut m, (t, _, _)| {
                *m.entry(t).or_default() += 1;
                m
            });
    let mut rosbags = serde_json::Value::Null;
    for script in ["check_mcap.py", "check_rosbags.py"] {
        let j = tool(&python, script, &path);
        // Every topic, every message decoded.
        for (topic, n) in &ours_topics {
            assert_eq!(
                j["topics"][topic]["count"].as_u64(),
                Some(*n as u64),
                "{script}: {topic}"
            );
        }
        same_commands(&j["commands"], &ours, script);
        if script == "check_rosbags.py" {
            rosbags = j;
        }
    }
    // What rosbags read of our own message types and of the latched description (its reading
    // above: the script takes most of this test's time).
    let j = rosbags;
    let verdict = &j["topics"]["/a/guard"]["first"];
    assert!(verdict["condition_number"].as_f64().is_some(), "{verdict}");
    assert_eq!(
        j["qos"]["/a/robot_description"].as_str(),
        Some("transient_local"),
        "{}",
        j["qos"]
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dual_arm_runs_in_real_time_with_its_deadlines_counted() {
    let short = DUAL_SCENARIO.replace("time_limit_s = 120.0", "time_limit_s = 1.0");
    assert_ne!(
        short, DUAL_SCENARIO,
        "the time limit moved: update the test"
    );
    let opts = RunOptions {
        realtime: true,
        ..RunOptions::default()
    };
    let s = dual_arm::run(&short, "short", opts, &mut ()).expect("runs");
    // Cut at 1 s: the task is unfinished, which the summary says.
    assert!(!s.task_success && s.failure.is_some());
    assert_eq!(s.steps, 500);
    // Paced to the wall clock: 500 steps of 2 ms take about a second, not 25 ms.
    assert!(s.wall_time_s >= 0.95, "{} s", s.wall_time_s);
    assert!(s.deadline_misses <= s.steps);
    // The worst step is named by its time on the scenario clock, within the run.
    let worst = s.control_step_us.worst_at_s.expect("a worst step");
    assert!((0.0..1.0).contains(&worst), "{worst}");
    assert_eq!(
        worst,
        gauntlet_core::clock::on_clock(worst),
        "on the ns grid"
    );
}

#[test]
fn dual_hand_pairs_each_glove_with_its_tracker_both_hands_place_their_objects_and_it_replays() {
    // The whole of seed 002 with its hands (19 s simulated): arm A's SAH takes the prism and
    // sets it in the box, arm B's SDH carries the can to its mark; every glove sample paired
    // with its wrist tracker.
    let dir = temp("hands");
    let path = dir.join("run.mcap");
    let opts = RunOptions {
        record: Some(path.clone()),
        ..RunOptions::default()
    };
    let text = dual_arm::DUAL_HAND_SCENARIO;
    let s = dual_arm::run(text, "dual-hand", opts, &mut ()).expect("runs");
    assert_eq!(s.scenario, "dual-hand");
    assert!(s.task_success, "{:?}", s.failure);
    assert_eq!(s.invalid_configurations_sent, 0);
    // Fig. 5: the push into the table (the hand empty, beside the prism) and the reach past
    // the workspace edge hold the arm.
    assert!(
        s.arm_a
            .holds
            .get("environment_collision")
            .is_some_and(|n| *n >= 1),
        "{:?}",
        s.arm_a.holds
    );
    assert_eq!(
        s.arm_a.holds.get("workspace"),
        Some(&1),
        "{:?}",
        s.arm_a.holds
    );
    let h = s.hands.as_ref().expect("hands");
    assert_eq!(h.hands, ["Schunk SAH".to_owned(), "Schunk SDH".to_owned()]);
    assert_eq!(h.diverged_at_s, [None, None]);
    // Carried from the table to the box (more than 4 s in the hand), and the can to its mark
    // (more than 1.5 s), never dropped, standing.
    let [p, c] = &h.objects;
    assert_eq!((p.name.as_str(), c.name.as_str()), ("prism", "can"));
    for (o, held_s, goal_mm) in [(p, 4.0, 30.0), (c, 1.5, 15.0)] {
        assert_eq!(o.drops, 0, "{o:?}");
        assert!(!o.held && o.longest_hold_s > held_s, "{o:?}");
        assert!(o.tilt_deg < 5.0, "{o:?}");
        assert!(o.from_goal_mm < goal_mm, "{o:?}");
    }
    assert!((s.placement_error_mm - p.from_goal_mm).abs() < 1e-9);
    let gloves = (s.task_time_s * 100.0) as u64;
    for c in &h.sync {
        // 100 Hz gloves, every sample paired within the bound.
        assert!(c.paired + 5 >= gloves, "{c:?} of {gloves}");
        assert!(c.max_skew_s <= 0.02, "{c:?}");
    }
    let ms = messages(&path);
    let count = |topic: &str| ms.iter().filter(|(t, _, _)| t == topic).count();
    // The servo is fed one paired wrist pose per glove sample; the tracker's own readings are
    // recorded beside them.
    assert_eq!(count("/a/wrist/raw"), count("/a/glove/angles"));
    let rate = |topic: &str| count(topic) as f64 / s.task_time_s;
    assert!(
        (rate("/a/tracker/raw") - 120.0).abs() < 3.0,
        "Fastrak 120 Hz"
    );
    assert!(
        (rate("/b/tracker/raw") - 144.0).abs() < 3.0,
        "Flock of Birds 144 Hz"
    );
    // The SAH closed on the prism as the operator's hand did (Table 1: the index MCP sensor to
    // its proximal joint) and opened again; the SDH's fingers (Table 2: the index MCP to all
    // three proximal joints) went from spread to closed on the can and back.
    let states = |topic: &str| -> Vec<JointStateMsg> {
        ms.iter()
            .filter(|(t, _, _)| t == topic)
            .map(|(_, _, d)| JointStateMsg::decode(d).expect("decodes"))
            .collect()
    };
    // A joint's column in a hand's states.
    let column = |msgs: &[JointStateMsg], joint: &str| {
        msgs[0].name.iter().position(|n| n == joint).expect(joint)
    };
    let sah = states("/a/hand/joint_states");
    let i = column(&sah, "index_proximal");
    assert_eq!(sah[0].position.len(), 13);
    let most = sah.iter().map(|m| m.position[i]).fold(f64::MIN, f64::max);
    assert!(most > 0.8, "{most}");
    assert!(sah.last().expect("states").position[i] < 0.3);
    let sdh = states("/b/hand/joint_states");
    let j = column(&sdh, "finger_12");
    let closed = sdh.iter().map(|m| m.position[j]).fold(f64::MIN, f64::max);
    assert!(
        sdh[0].position[j] < -0.2 && closed > 0.0,
        "{} {closed}",
        sdh[0].position[j]
    );
    // `/a/gripper` is the operator's hand closure and whether the SAH holds the prism: not at
    // first, then for a stretch, not at the end.
    let grip = states("/a/gripper");
    let held: Vec<bool> = grip.iter().map(|m| m.position[1] > 0.5).collect();
    assert!(!held[0] && !held[held.len() - 1]);
    let held_s = held.iter().filter(|h| **h).count() as f64 / s.steps as f64 * s.task_time_s;
    assert!(held_s > 4.0, "{held_s}");
    // Seed 002's figures of the arms, as for `dual-arm`.
    let page = gauntlet_scenarios::report(&Recording::open(&path).expect("opens")).expect("report");
    assert!(page.contains("Fig. 5"), "no Fig. 5");
    let report = replay(&Recording::open(&path).expect("opens")).expect("replays");
    assert_eq!(report.scenario, "dual-hand");
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
    // Every arm command and every hand torque command, both hands re-simulated from the
    // recorded gloves with their palms on the replayed arms.
    let commands: usize = [
        "/a/command",
        "/b/command",
        "/a/hand/command",
        "/b/hand/command",
    ]
    .iter()
    .map(|t| count(t))
    .sum();
    assert_eq!(report.commands as usize, commands);
    // Hands that start from another posture give other torques while the arms' commands stay
    // the same: the hands' check can fail on its own.
    let other =
        common::with_scenario_edited(&path, "mcp_deg = [5.0, 80.0]", "mcp_deg = [6.0, 80.0]");
    let report = replay(&other).expect("replays");
    let m = report.first_mismatch.expect("a mismatch");
    assert_eq!(m.topic, "/a/hand/command", "{m:?}");
    std::fs::remove_dir_all(&dir).ok();
}
