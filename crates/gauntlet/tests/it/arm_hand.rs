//! Seed 001's arm-hand scenario: the pick and place succeeds through the seed's buttons and
//! autograsp, is recorded and replays bit for bit (a changed scenario does not), the same seed
//! records the same messages, two independent readers decode the hand's streams, and bad input
//! is refused by name.

use std::path::{Path, PathBuf};

use gauntlet_record::JointStateMsg;
use gauntlet_runtime::replay::Recording;
use gauntlet_scenarios::RunOptions;
use gauntlet_scenarios::arm_hand::{
    self, ARM_HAND_DRAWER_SCENARIO, ARM_HAND_SCENARIO, ARM_HAND_TOWER_SCENARIO, ArmHandSummary,
};
use gauntlet_scenarios::replay;

use crate::common;
use common::{gauntlet, python, tool};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gauntlet-arm-hand-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn record(text: &str, path: &Path) -> ArmHandSummary {
    let opts = RunOptions {
        record: Some(path.to_owned()),
        ..RunOptions::default()
    };
    arm_hand::run(text, "test", opts, &mut ()).expect("runs")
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

#[test]
fn the_can_is_picked_by_the_autograsp_and_placed_and_the_run_replays_bit_for_bit() {
    let dir = temp("replay");
    let path = dir.join("run.mcap");
    let s = record(ARM_HAND_SCENARIO, &path);
    assert!(s.task_success, "{:?}", s.failure);
    assert!(s.placement_error_mm < 20.0 && s.tilt_deg < 10.0, "{s:?}");
    assert_eq!((s.drops, s.invalid_configurations_sent), (0, 0));
    // The seed's buttons: 1 to the autonomous mode and back, 2 once, 3 once.
    assert_eq!(s.hand.presses, [2, 1, 1, 0]);
    assert!(
        s.hand_results
            .iter()
            .any(|(_, what, ok, _)| what == "preshape" && *ok),
        "{:?}",
        s.hand_results
    );
    // The autograsp took the object: joints switched to torque control, and it was held off
    // the table under it while it was carried.
    assert!(
        s.switched_to_torque.len() >= 4,
        "{:?}",
        s.switched_to_torque
    );
    assert!(s.longest_hold_s > 2.0);
    // Seed 001's comparison, like for like (the object held still aloft, 2 s each): the
    // autograsp regulates its joints' torques; under full teleoperation the glove's noise goes
    // through the PD.
    let (auto, teleop) = (
        s.hold_torque_std_auto_nm.expect("held under the autograsp"),
        s.hold_torque_std_teleop_nm
            .expect("held under full teleoperation"),
    );
    assert!(auto < 0.5 * teleop, "{auto} vs {teleop}");
    // Force feedback at the control rate, and the fingers that held the object felt it.
    assert_eq!(s.haptic_commands as u64, s.steps);
    assert!(s.peak_haptic_n[2] > 0.5, "{:?}", s.peak_haptic_n);
    let r = s.recording.as_ref().expect("recorded");
    assert_eq!(r.dropped, 0);

    let rec = Recording::open(&path).expect("opens");
    // Its report: Fig. 11 with every joint that switched, and the holds.
    let html = gauntlet_scenarios::report(&rec).expect("a report");
    assert!(html.contains("id=\"fig11\"") && html.contains("id=\"hold\""));
    let switched = format!(
        "<tr><th>joints switched to torque control</th><td>{} of 13</td></tr>",
        s.switched_to_torque.len()
    );
    assert!(html.contains(&switched), "{switched}");
    for (joint, _) in &s.switched_to_torque {
        assert!(html.contains(joint.as_str()), "{joint}");
    }
    // Seed 001's camera rule, as recorded: the world view first; the hand-eye view only ever
    // entered under full teleoperation (the glove moving the hand) — here twice, for the
    // teleoperated hold and the let-go — and left for the world view when the SpaceMouse moves
    // the arm again.
    let all = messages(&path);
    let decode = |d: &[u8]| JointStateMsg::decode(d).expect("decodes").position;
    let views: Vec<(u64, f64)> = all
        .iter()
        .filter(|(t, _, _)| t == "/camera")
        .map(|(_, at, d)| (*at, decode(d)[0]))
        .collect();
    let pattern: Vec<f64> = views.iter().map(|v| v.1).collect();
    assert_eq!(pattern, [0.0, 1.0, 0.0, 1.0, 0.0], "{views:?}");
    assert_eq!(views[0].0, 0);
    for (at, v) in &views {
        if *v == 1.0 {
            let mode = all
                .iter()
                .rfind(|(t, when, _)| t == "/hand/mode" && when <= at)
                .map(|(_, _, d)| decode(d)[0]);
            assert_eq!(
                mode,
                Some(0.0),
                "hand-eye at {at} ns outside full teleoperation"
            );
        }
    }
    let report = replay(&rec).expect("replays");
    assert_eq!(report.scenario, "arm-hand");
    // Every step's arm command and hand torques.
    assert_eq!(report.commands, 2 * s.steps);
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
    // (That a changed scenario does not replay is shown on the tower's short recording below.)
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_same_seed_records_the_same_arm_hand_run_and_outside_readers_decode_it() {
    // Three seconds: the mode switch and the preshape, every stream written.
    let short = ARM_HAND_SCENARIO.replace("time_limit_s = 40.0", "time_limit_s = 3.0");
    assert_ne!(short, ARM_HAND_SCENARIO);
    let dir = temp("same");
    let (a, b) = (dir.join("a.mcap"), dir.join("b.mcap"));
    let s = record(&short, &a);
    assert!(!s.task_success);
    record(&short, &b);
    let (ma, mb) = (messages(&a), messages(&b));
    assert!(!ma.is_empty());
    assert!(ma == mb, "two runs of one seed recorded different messages");
    // The hand's torques are `effort`s, its state is positions, velocities and efforts.
    let first = |topic: &str| {
        let (_, _, d) = ma.iter().find(|(t, _, _)| t == topic).expect(topic);
        JointStateMsg::decode(d).expect("decodes")
    };
    let cmd = first("/hand/command");
    assert_eq!((cmd.name.len(), cmd.effort.len()), (13, 13));
    assert!(cmd.position.is_empty() && cmd.velocity.is_empty());
    let state = first("/hand/joint_states");
    assert_eq!(
        (
            state.position.len(),
            state.velocity.len(),
            state.effort.len()
        ),
        (13, 13, 13)
    );
    assert_eq!(first("/glove/angles").position.len(), 22);
    assert_eq!(first("/spacemouse/axes").position.len(), 6);
    assert_eq!(first("/cybergrasp/forces").effort.len(), 5);
    let Some(python) = python("reference reader checks of an arm-hand recording") else {
        return;
    };
    for script in ["check_mcap.py", "check_rosbags.py"] {
        let j = tool(&python, script, &a);
        let count = |topic: &str| ma.iter().filter(|(t, _, _)| t == topic).count() as u64;
        for topic in [
            "/hand/command",
            "/hand/joint_states",
            "/hand/mode",
            "/glove/angles",
            "/spacemouse/axes",
            "/spacemouse/buttons",
            "/cybergrasp/forces",
            "/object/pose",
            "/arm/command",
        ] {
            assert_eq!(
                j["topics"][topic]["count"].as_u64(),
                Some(count(topic)),
                "{script}: {topic}"
            );
        }
        let theirs = &j["topics"]["/hand/command"]["first"]["effort"];
        let theirs: Vec<f64> = theirs
            .as_array()
            .unwrap_or_else(|| panic!("{script}: {theirs}"))
            .iter()
            .map(|v| v.as_f64().expect("number"))
            .collect();
        assert_eq!(theirs, cmd.effort, "{script}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn arm_hand_refuses_what_it_cannot_use_by_name() {
    let (code, _, err) = gauntlet(
        &[
            "run",
            "arm-hand",
            "--fault",
            "a-tracker:nan@1",
            "--no-record",
        ],
        "",
    );
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("a-tracker"), "{err}");
    let (code, _, err) = gauntlet(&["run", "arm-hand", "--controller", "fuzzy"], "");
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("--controller"), "{err}");
    let (code, out, _) = gauntlet(&["run", "arm-hand", "--show-default-config"], "");
    assert_eq!(code, 0);
    assert_eq!(out, ARM_HAND_SCENARIO);
    let (code, out, _) = gauntlet(&["run", "--list"], "");
    assert_eq!(code, 0);
    assert!(
        out.contains("arm-hand") && out.contains("seed 001"),
        "{out}"
    );
}

fn record_with_fault(text: &str, path: &Path, fault: &str) -> ArmHandSummary {
    let opts = RunOptions {
        record: Some(path.to_owned()),
        faults: gauntlet_runtime::Faults(vec![
            gauntlet_runtime::Fault::parse(fault).expect("a fault"),
        ]),
        ..RunOptions::default()
    };
    arm_hand::run(text, "test", opts, &mut ()).expect("runs")
}

/// The arm's measured joint positions from `from_s` on: the largest change of any joint, rad.
fn arm_motion_after(path: &Path, from_s: f64) -> f64 {
    let q: Vec<Vec<f64>> = messages(path)
        .into_iter()
        .filter(|(t, at, _)| t == "/arm/joint_states" && *at as f64 * 1e-9 >= from_s)
        .map(|(_, _, d)| JointStateMsg::decode(&d).expect("decodes").position)
        .collect();
    assert!(q.len() > 100, "{} joint states after {from_s} s", q.len());
    q.iter()
        .flat_map(|p| p.iter().zip(&q[0]).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max)
}

#[test]
fn a_silent_spacemouse_holds_the_arm_still_and_a_vanished_glove_stops_the_run_replayably() {
    // The operator is bringing the hand down to the can from 1.9 s on (step 3).
    let short = ARM_HAND_SCENARIO.replace("time_limit_s = 40.0", "time_limit_s = 4.0");
    let dir = temp("faults");
    // Without a fault the arm moves through the same window; a silent SpaceMouse leaves its
    // target where it was, and the arm comes to rest there instead of going on.
    let moving = dir.join("moving.mcap");
    record(&short, &moving);
    assert!(arm_motion_after(&moving, 2.7) > 0.05);
    let silent = dir.join("silent.mcap");
    let s = record_with_fault(&short, &silent, "spacemouse:silence@2.2");
    // From 2.2 s + the watchdog (0.1 s) to the end, every step.
    assert!(s.hand.stale_puck_steps >= 1690, "{:?}", s.hand);
    // The TCP target the puck moves stands exactly still from then on …
    let targets: Vec<[f64; 7]> = messages(&silent)
        .into_iter()
        .filter(|(t, at, _)| t == "/arm/puck_target" && *at as f64 * 1e-9 >= 2.31)
        .map(|(_, _, d)| gauntlet_record::PoseMsg::decode(&d).expect("decodes").pose)
        .collect();
    assert!(targets.len() > 1000 && targets.iter().all(|p| *p == targets[0]));
    // … and the arm settles on it (the servo closes the last of its lag) instead of going on.
    let (settling, settled) = (
        arm_motion_after(&silent, 2.7),
        arm_motion_after(&silent, 3.6),
    );
    assert!(
        settling < 0.1 * arm_motion_after(&moving, 2.7),
        "{settling}"
    );
    assert!(settled < 0.25 * settling, "{settled} after {settling}");
    assert_eq!(s.invalid_configurations_sent, 0);
    // NaN from the SpaceMouse: refused, the target held, the run goes on.
    let nan = dir.join("nan.mcap");
    let s = record_with_fault(&short, &nan, "spacemouse:nan@2.2-2.6");
    assert!(s.hand.rejected_puck >= 20, "{:?}", s.hand);
    assert!(
        replay(&Recording::open(&nan).expect("opens"))
            .expect("replays")
            .reproduced()
    );
    // A vanished glove stops the run by name; the arm brakes to rest, the recording is whole
    // and replays.
    let gone = dir.join("gone.mcap");
    let s = record_with_fault(&short, &gone, "glove:vanish@2.2");
    assert!(!s.task_success);
    let why = s.failure.clone().unwrap_or_default();
    assert!(why.contains("glove") && why.contains("2.2"), "{why}");
    assert!(s.halted_in_s.is_some(), "{s:?}");
    assert_eq!(s.recording.as_ref().expect("recorded").dropped, 0);
    let last = messages(&gone)
        .into_iter()
        .rfind(|(t, _, _)| t == "/arm/command")
        .map(|(_, _, d)| JointStateMsg::decode(&d).expect("decodes"))
        .expect("commands");
    // The run ends when the arm is commanded to rest.
    assert!(last.velocity.iter().all(|v| *v == 0.0), "{last:?}");
    let report = replay(&Recording::open(&gone).expect("opens")).expect("replays");
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_fingertip_mapping_drives_the_hand_in_the_scenario_and_replays_bit_for_bit() {
    // 1.5 s: the hand under full teleoperation until button 1, then the preshape.
    let short = ARM_HAND_SCENARIO.replace("time_limit_s = 40.0", "time_limit_s = 1.5");
    let tips = short.replace("teleoperation = \"joint\"", "teleoperation = \"fingertip\"");
    assert_ne!(tips, short);
    let dir = temp("fingertip");
    let (j, f) = (dir.join("joint.mcap"), dir.join("fingertip.mcap"));
    let sj = record(&short, &j);
    let sf = record(&tips, &f);
    assert_eq!(
        (sj.teleoperation.as_str(), sf.teleoperation.as_str()),
        ("joint", "fingertip")
    );
    assert!(sj.fingertip_error_mm.is_none());
    // Every glove reading went through the human hand and the per-finger IK, and the robot's
    // fingertips reached their targets.
    let e = sf.fingertip_error_mm.expect("fingertip figures");
    assert!(e.readings >= 140, "{e:?}");
    assert!(e.max_mm < 0.1, "{e:?}");
    // The operator's open hand puts the robot's fingers where the joint map puts them (the
    // preshape's open posture), but by another path: the torques differ, the angles agree.
    let states = |p: &Path, topic: &str| -> Vec<(u64, JointStateMsg)> {
        messages(p)
            .into_iter()
            .filter(|(t, _, _)| t == topic)
            .map(|(_, at, d)| (at, JointStateMsg::decode(&d).expect("decodes")))
            .collect()
    };
    let at = |v: &[(u64, JointStateMsg)], ns: u64| {
        v.iter()
            .find(|(t, _)| *t >= ns)
            .expect("a message then")
            .1
            .clone()
    };
    let (aj, af) = (
        states(&j, "/hand/joint_states"),
        states(&f, "/hand/joint_states"),
    );
    let (qj, qf) = (at(&aj, 250_000_000).position, at(&af, 250_000_000).position);
    let worst = qj
        .iter()
        .zip(&qf)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(worst < 0.01, "{worst} rad between the mappings' postures");
    let (cj, cf) = (states(&j, "/hand/command"), states(&f, "/hand/command"));
    assert!(
        cj.iter().zip(&cf).any(|(a, b)| a.1.effort != b.1.effort),
        "the fingertip mapping left every torque as the joint map's"
    );
    let report = replay(&Recording::open(&f).expect("opens")).expect("replays");
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
    // A mapping the scenario does not know is refused by name.
    let bad = short.replace("teleoperation = \"joint\"", "teleoperation = \"cartesian\"");
    let err = arm_hand::run(&bad, "test", RunOptions::default(), &mut ())
        .expect_err("refused")
        .to_string();
    assert!(
        err.contains("cartesian") && err.contains("fingertip"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn two_blocks_are_stacked_into_a_tower_and_a_tower_replays_bit_for_bit() {
    // Seed 001's tower, short: its first two blocks (unrecorded: the debug build's recording
    // and replay of 50 s of it would double the longest test of the suite), the operator
    // giving the autograsp 1.5 s instead of 3 (44.7 s simulated instead of 47.6).
    let two = ARM_HAND_TOWER_SCENARIO
        .replace("blocks = 7", "blocks = 2")
        .replace("time_limit_s = 240.0", "time_limit_s = 70.0")
        .replace("grasp_wait_s = 3.0", "grasp_wait_s = 1.5");
    assert!(two.contains("grasp_wait_s = 1.5"));
    assert_ne!(two, ARM_HAND_TOWER_SCENARIO);
    let s = arm_hand::run(&two, "test", RunOptions::default(), &mut ()).expect("runs");
    assert!(s.task_success, "{:?}", s.failure);
    assert_eq!(s.blocks_stacked, Some([2, 2]));
    assert_eq!((s.drops, s.invalid_configurations_sent), (0, 0));
    // Per block: button 1 into the autonomous mode and back to let go, 2 and 3 once.
    assert_eq!(s.hand.presses, [4, 2, 2, 0]);
    // The second block stands on the first, on the mark (0.05, 0.21), each 80 mm tall.
    let [b1, b2] = [s.objects_at_m[0], s.objects_at_m[1]];
    for b in [b1, b2] {
        assert!(
            (b[0] - 0.05).hypot(b[1] - 0.21) < 0.02,
            "{:?}",
            s.objects_at_m
        );
    }
    assert!((b2[2] - b1[2] - 0.08).abs() < 0.005, "{:?}", s.objects_at_m);
    // Recorded (its first 3 s: the buttons, the preshape, the descent begun), each block's pose
    // is on its own topic, and the run replays bit for bit with every block in the physics.
    let dir = temp("tower");
    let path = dir.join("run.mcap");
    let short = two.replace("time_limit_s = 70.0", "time_limit_s = 3.0");
    let r = record(&short, &path);
    let all = messages(&path);
    for topic in ["/block1/pose", "/block2/pose"] {
        assert_eq!(
            all.iter().filter(|(t, _, _)| t == topic).count() as u64,
            r.steps,
            "{topic}"
        );
    }
    let report = replay(&Recording::open(&path).expect("opens")).expect("replays");
    assert_eq!(report.scenario, "arm-hand");
    assert_eq!(report.commands, 2 * r.steps);
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
    // The same readings through a SpaceMouse of another speed give other commands: the
    // check can fail.
    let other =
        common::with_scenario_edited(&path, "translation_m_s = 0.12", "translation_m_s = 0.11");
    let report = replay(&other).expect("replays");
    assert!(!report.reproduced());
    let m = report.first_mismatch.expect("a mismatch");
    assert_eq!(m.topic, "/arm/command", "{m:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// The error a scenario edited from `from` to `to` is refused with.
fn refused_edit(scenario: &str, from: &str, to: &str) -> String {
    let text = scenario.replace(from, to);
    assert_ne!(text, scenario, "{from}");
    let e = arm_hand::run(&text, "test", RunOptions::default(), &mut ()).expect_err("refused");
    format!("{e:#}")
}

#[test]
fn a_tower_is_refused_what_it_cannot_stack_by_name() {
    let refused = |from: &str, to: &str| refused_edit(ARM_HAND_TOWER_SCENARIO, from, to);
    let err = refused("blocks = 7", "blocks = 0");
    assert!(
        err.contains("task.blocks") && err.contains("1 to 12"),
        "{err}"
    );
    let err = refused(
        "block_spacing_m = [0.0717, 0.0]",
        "block_spacing_m = [0.04, 0.0]",
    );
    assert!(
        err.contains("block_spacing_m") && err.contains("touch"),
        "{err}"
    );
    let err = refused(
        "shape = \"cylinder\", radius = 0.025, half_height = 0.04,",
        "shape = \"ball\", radius = 0.025,",
    );
    assert!(err.contains("ball") && err.contains("stacks"), "{err}");
    let err = refused("blocks = 7\n", "");
    assert!(err.contains("`task.blocks` is needed"), "{err}");
    // A pick-place has no blocks.
    let err = refused_edit(
        ARM_HAND_SCENARIO,
        "kind = \"pick-place\"",
        "kind = \"pick-place\"\nblocks = 3",
    );
    assert!(err.contains("`task.blocks` is for"), "{err}");
    // A tower's blocks are taken from the side.
    for from in ["above", "palm-down"] {
        let err = refused(
            "kind = \"tower\"",
            &format!("kind = \"tower\"\ngrasp_from = \"{from}\""),
        );
        assert!(
            err.contains(&format!("grasp_from = \"{from}\"")) && err.contains("pick-place"),
            "{err}"
        );
    }
    let (code, out, _) = gauntlet(&["run", "arm-hand-tower", "--show-default-config"], "");
    assert_eq!(code, 0);
    assert_eq!(out, ARM_HAND_TOWER_SCENARIO);
}

#[test]
fn the_drawer_is_drawn_by_its_handle_and_stays_drawn_and_the_run_replays_bit_for_bit() {
    // Seed 001's drawer, short: its first 11 s (the handle grasped, the drawer drawn 150 mm, the
    // handle let go; the operator gives the autograsp 1.5 s instead of 3), recorded and
    // replayed. The whole task (the ball put in, the drawer pushed closed) is measured in the
    // README over twelve seeds, in release.
    let dir = temp("drawer");
    let path = dir.join("run.mcap");
    let short = ARM_HAND_DRAWER_SCENARIO
        .replace("time_limit_s = 120.0", "time_limit_s = 11.0")
        .replace("grasp_wait_s = 3.0", "grasp_wait_s = 1.5");
    assert!(short.contains("time_limit_s = 11.0") && short.contains("grasp_wait_s = 1.5"));
    let s = record(&short, &path);
    let failure = s.failure.clone().unwrap_or_default();
    assert!(failure.contains("reached at `withdraw`"), "{failure}");
    let d = s.drawer.clone().expect("a drawer");
    // Drawn as far as the operator meant, and left there by the slide's friction.
    assert!((d.drawn_max_mm - 150.0).abs() < 5.0, "{d:?}");
    // The guard knew the tray as it moved: the arm's nearest approach to it is measured, and
    // clear of it.
    let (mm, [link, part]) = (d.arm_clearance_mm, d.arm_nearest.clone().expect("named"));
    assert!(mm.is_some_and(|mm| mm > 5.0), "{d:?}");
    assert!(
        link.starts_with("arm/") && (part.starts_with("tray") || part.starts_with("handle")),
        "{link} {part}"
    );
    assert!(d.open_at_end_mm > 140.0 && !d.object_in_tray, "{d:?}");
    assert_eq!(s.hand.presses, [2, 1, 1, 0]);
    assert!(
        s.hand_results.iter().any(|(_, what, _, _)| what == "grasp"),
        "{:?}",
        s.hand_results
    );
    assert_eq!((s.drops, s.invalid_configurations_sent), (0, 0));
    let all = messages(&path);
    for topic in ["/object/pose", "/drawer/pose"] {
        assert_eq!(
            all.iter().filter(|(t, _, _)| t == topic).count() as u64,
            s.steps,
            "{topic}"
        );
    }
    let report = replay(&Recording::open(&path).expect("opens")).expect("replays");
    assert_eq!(report.commands, 2 * s.steps);
    assert!(report.reproduced(), "{:?}", report.first_mismatch);
    std::fs::remove_dir_all(&dir).ok();
}

/// Each of `fingers` had a joint switch to torque control (closed on the object).
fn assert_switched(s: &ArmHandSummary, fingers: &[&str]) {
    for finger in fingers {
        assert!(
            s.switched_to_torque
                .iter()
                .any(|(d, _)| d.starts_with(finger)),
            "{finger}: {:?}",
            s.switched_to_torque
        );
    }
}

/// Seed 001's small precise grasp in the scenario (`gauntlet run arm-hand-pinch`).
const PINCH_SCENARIO: &str = include_str!("../../../../assets/scenarios/arm-hand-pinch.toml");

#[test]
fn the_small_bar_is_pinched_from_above_under_the_autograsp_and_lifted() {
    // Short: its first 9.9 s (the preshape, the descent with the fingers pointing down, the
    // autograsp, the lift). The whole pick and place is measured in the README over twelve
    // seeds, in release.
    let (code, out, _) = gauntlet(&["run", "arm-hand-pinch", "--show-default-config"], "");
    assert_eq!((code, out.as_str()), (0, PINCH_SCENARIO));
    let short = PINCH_SCENARIO.replace("time_limit_s = 40.0", "time_limit_s = 9.9");
    assert_ne!(short, PINCH_SCENARIO);
    let s = arm_hand::run(&short, "test", RunOptions::default(), &mut ()).expect("runs");
    let failure = s.failure.clone().unwrap_or_default();
    assert!(failure.contains("reached at `carry`"), "{failure}");
    assert_eq!(s.hand.presses, [1, 1, 1, 0]);
    // Pinched by the thumb and the index (the preshape's closing fingers), and lifted with the
    // arm: the bar's centre 40 mm up at rest.
    assert_switched(&s, &["thumb", "index"]);
    let [_, _, z] = s.objects_at_m[0];
    assert!(z > 0.04 + 0.06, "the bar is at {:?}", s.objects_at_m);
    assert!(s.tilt_deg < 10.0, "{}", s.tilt_deg);
    assert_eq!((s.drops, s.invalid_configurations_sent), (0, 0));
    assert!(s.arm.holds.values().all(|&n| n == 0), "{:?}", s.arm.holds);
}

/// Seed 001's sphere precise grasp in the scenario (`gauntlet run arm-hand-sphere`).
const SPHERE_SCENARIO: &str = include_str!("../../../../assets/scenarios/arm-hand-sphere.toml");

#[test]
fn the_ball_is_taken_in_four_fingertips_carried_set_down_and_let_go_on_its_mark() {
    // Whole: the let-go is what failed before (the open preshape caged the ball).
    let (code, out, _) = gauntlet(&["run", "arm-hand-sphere", "--show-default-config"], "");
    assert_eq!((code, out.as_str()), (0, SPHERE_SCENARIO));
    let s = arm_hand::run(SPHERE_SCENARIO, "test", RunOptions::default(), &mut ()).expect("runs");
    assert!(s.task_success, "{:?}", s.failure);
    assert_eq!(s.hand.presses, [2, 1, 1, 0]);
    // Thumb, index, middle and ring closed on it under the autograsp.
    assert_switched(&s, &["thumb", "index", "middle", "ring"]);
    // Carried in the hand (held through the carry, 0.1 m up), on the table at the end, near
    // the mark, never dropped.
    assert!(s.longest_hold_s > 3.0, "{}", s.longest_hold_s);
    let [x, y, z] = s.objects_at_m[0];
    assert!(
        (z - 0.02).abs() < 1e-3,
        "the ball is at {:?}",
        s.objects_at_m
    );
    let off = (x - 0.12).hypot(y + 0.06);
    assert!(
        off < 0.02 && (off * 1e3 - s.placement_error_mm).abs() < 1e-6,
        "{off}"
    );
    assert_eq!((s.drops, s.invalid_configurations_sent), (0, 0));
    // Without the rolling resistance's stand-in the ball, let go the same way, rolls off.
    let bare = SPHERE_SCENARIO.replace("rolling_damping = 20.0", "rolling_damping = 0.0");
    assert_ne!(bare, SPHERE_SCENARIO);
    let s = arm_hand::run(&bare, "test", RunOptions::default(), &mut ()).expect("runs");
    assert!(
        !s.task_success && s.placement_error_mm > 40.0,
        "{:?}",
        s.failure
    );
}

#[test]
fn a_drawer_is_refused_what_does_not_fit_by_name() {
    let refused = |from: &str, to: &str| refused_edit(ARM_HAND_DRAWER_SCENARIO, from, to);
    let err = refused("draw_m = 0.15", "draw_m = 0.2");
    assert!(err.contains("task.draw_m") && err.contains("0.16"), "{err}");
    let err = refused(
        "place_in_tray_m = [0.03, -0.03]",
        "place_in_tray_m = [0.05, 0.0]",
    );
    assert!(
        err.contains("place_in_tray_m") && err.contains("not fit"),
        "{err}"
    );
    let err = refused("draw_m = 0.15", "draw_m = 0.15\nplace_at = [0.1, 0.0]");
    assert!(err.contains("`task.place_at` is not for a drawer"), "{err}");
    let err = refused("gap_m = 0.045", "gap_m = 0.045, colour = 1");
    assert!(err.contains("colour"), "{err}");
    let err = refused("roof_clearance_m = 0.09", "roof_clearance_m = 0.01");
    assert!(err.contains("drawer.roof_clearance_m"), "{err}");
    // A pick-place has no drawer.
    let err = refused_edit(
        ARM_HAND_SCENARIO,
        "kind = \"pick-place\"",
        "kind = \"pick-place\"\ndraw_m = 0.1",
    );
    assert!(err.contains("`task.draw_m` is for"), "{err}");
    let (code, out, _) = gauntlet(&["run", "arm-hand-drawer", "--show-default-config"], "");
    assert_eq!(code, 0);
    assert_eq!(out, ARM_HAND_DRAWER_SCENARIO);
}
