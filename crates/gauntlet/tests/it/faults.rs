//! Every fault of the fault-injection layer, run through the real scenarios: what the arm did
//! (held, re-synchronised, braked to rest within its acceleration limits, or left to its own
//! controller), what was logged, and that the recording before the fault is intact and replays.

use std::path::{Path, PathBuf};

use gauntlet_record::JointStateMsg;
use gauntlet_runtime::replay::{Recording, ReplayReport};
use gauntlet_runtime::{Fault, Faults};
use gauntlet_scenarios::config::Loaded;
use gauntlet_scenarios::dual_arm::{self, DUAL_SCENARIO, DualSummary};
use gauntlet_scenarios::replay;
use gauntlet_scenarios::{RunOptions, glove_fuzzy_ur3e};

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gauntlet-faults-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(format!("{name}.mcap"))
}

fn opts(path: &Path, faults: &[&str]) -> RunOptions {
    RunOptions {
        record: Some(path.to_owned()),
        faults: Faults(faults.iter().map(|f| Fault::parse(f).expect(f)).collect()),
        ..RunOptions::default()
    }
}

/// Seed 000 for 14 s (the arm is moving from about 2 s on), with `faults`.
fn glove_run(name: &str, faults: &[&str]) -> (glove_fuzzy_ur3e::GloveSummary, PathBuf) {
    let path = temp(name);
    let loaded = Loaded::embedded()
        .and_then(|l| l.with_time_limit(14.0))
        .expect("loads");
    let s = glove_fuzzy_ur3e::run(&loaded, opts(&path, faults), &mut ()).expect("runs");
    (s, path)
}

/// Dual-arm for 6 s, with `faults`.
fn dual_run(name: &str, faults: &[&str]) -> (DualSummary, PathBuf) {
    let path = temp(name);
    let text = DUAL_SCENARIO.replacen("time_limit_s = 120.0", "time_limit_s = 6.0", 1);
    let s = dual_arm::run(&text, "embedded", opts(&path, faults), &mut ()).expect("runs");
    (s, path)
}

fn replayed(path: &Path) -> (ReplayReport, Recording) {
    let rec = Recording::open(path).expect("opens");
    (replay(&rec).expect("replays"), rec)
}

/// Every recorded command on `topic`, in order.
fn commands(path: &Path, topic: &str) -> Vec<Vec<f64>> {
    let bytes = std::fs::read(path).expect("reads");
    let mut out = Vec::new();
    gauntlet_record::walk(&bytes, |m| {
        if m.channel.topic == topic {
            out.push(JointStateMsg::decode(m.data).expect("decodes").velocity);
        }
    })
    .expect("walks");
    out
}

/// The run was not stopped by the fault: it succeeded, or its (shortened) time limit ended it.
fn ended_well_or_on_its_time_limit(failure: &Option<String>, fault: &str) {
    assert!(
        failure.as_deref().is_none_or(|f| f.contains("time limit")),
        "{fault}: {failure:?}"
    );
}

/// No command changes any joint's velocity by more than its acceleration limit allows.
fn within_acceleration(cmds: &[Vec<f64>], limits_deg_s2: [f64; 6], dt: f64) {
    for (k, w) in cmds.windows(2).enumerate() {
        for j in 0..6 {
            let step = (w[1][j] - w[0][j]).abs();
            let allowed = limits_deg_s2[j].to_radians() * dt;
            assert!(
                step <= allowed * (1.0 + 1e-9),
                "command {k}, joint {j}: {step} > {allowed}"
            );
        }
    }
}

#[test]
fn a_glove_that_vanishes_mid_motion_stops_the_run_and_the_arm_brakes_to_rest() {
    let (s, path) = glove_run("vanish", &["right-glove:vanish@3"]);
    let f = s.failure.expect("fails");
    assert!(
        f.contains("t = 3.000 s") && f.contains("right-glove: disconnected"),
        "{f}"
    );
    let halted = s.halted_in_s.expect("came to rest");
    assert!(
        halted > 0.0,
        "the arm was moving, braking takes time: {halted}"
    );
    let cmds = commands(&path, "/arm/command");
    let last = cmds.last().expect("commands");
    assert!(last.iter().all(|v| *v == 0.0), "{last:?}");
    let loaded = Loaded::embedded().expect("loads");
    within_acceleration(
        &cmds,
        loaded.scenario.robot.acceleration_limit_deg_s2,
        0.002,
    );
    let (r, rec) = replayed(&path);
    assert!(
        r.reproduced() && rec.contents.complete,
        "{:?}",
        r.first_mismatch
    );
}

#[test]
fn glove_nan_bursts_stutter_floods_and_time_jumps_are_refused_or_held_never_sent() {
    for (name, fault, check) in [
        ("nan", "right-glove:nan@3-3.5", "rejected"),
        ("stutter", "left-glove:stutter=6@2-8", "runs"),
        ("flood", "right-glove:flood=5@2-8", "rejected"),
        ("jump-back", "right-glove:jump=-2@3", "held"),
        ("jump-ahead", "left-glove:jump=5@3-4", "rejected"),
        ("silence", "right-glove:silence@3-4", "paused"),
    ] {
        let (s, path) = glove_run(name, &[fault]);
        assert_eq!(s.guard.invalid_configurations_sent, 0, "{fault}");
        ended_well_or_on_its_time_limit(&s.failure, fault);
        match check {
            "rejected" => assert!(s.rejected_samples > 0, "{fault}: nothing refused"),
            // Every sample is 2 s older than it should be: the watchdog holds the arm.
            "held" => assert!(s.supervisor.stale > 1000, "{fault}: {}", s.supervisor.stale),
            // A second without samples: the watchdog stops the arm for most of it (500 Hz,
            // 0.1 s watchdog), then the arm follows again.
            "paused" => assert!(
                (300..600).contains(&s.supervisor.stale),
                "{fault}: {}",
                s.supervisor.stale
            ),
            _ => {}
        }
        let loaded = Loaded::embedded().expect("loads");
        within_acceleration(
            &commands(&path, "/arm/command"),
            loaded.scenario.robot.acceleration_limit_deg_s2,
            0.002,
        );
        let (r, _) = replayed(&path);
        assert!(r.reproduced(), "{fault}: {:?}", r.first_mismatch);
    }
}

#[test]
fn an_arm_that_disconnects_or_stops_protectively_ends_the_run_with_its_recording_intact() {
    for fault in ["arm:disconnect@3", "arm:protective-stop@3"] {
        let (s, path) = glove_run(fault.split(':').nth(1).expect("kind"), &[fault]);
        let f = s.failure.expect("fails");
        assert!(
            f.contains("t = 3.000 s") && f.contains("own controller must stop it"),
            "{f}"
        );
        let (r, rec) = replayed(&path);
        assert!(r.reproduced() && rec.contents.complete, "{fault}");
        assert_eq!(r.commands, 1500, "every command up to the fault: {fault}");
    }
}

#[test]
fn a_full_disk_stops_the_run_safely_and_what_was_written_replays() {
    let (s, path) = glove_run("disk-full", &["recording:disk-full=1500000"]);
    let e = s.recording_error.expect("the recording failed");
    assert!(e.contains("no space left on device"), "{e}");
    assert!(
        s.failure
            .expect("stopped")
            .contains("the recording stopped")
    );
    assert!(s.halted_in_s.is_some(), "the arm was brought to rest");
    let (r, rec) = replayed(&path);
    assert!(rec.contents.damage.is_some());
    assert!(
        r.reproduced() && r.commands > 500,
        "{} commands",
        r.commands
    );
}

#[test]
fn a_tracker_that_loses_lock_holds_its_arm_and_the_link_faults_are_refused() {
    // Lost lock: no readings for a second; the watchdog stops the arm, which resumes after.
    for fault in [
        "a-tracker:lose-lock@2-3",
        "a-tracker:duplicate@2-4",
        "a-tracker:reorder@2-4",
        "b-tracker:delay=0.15@2-4",
        "b-tracker:drop=2@2-4",
        "a-tracker:nan@2-2.2",
    ] {
        let (s, path) = dual_run(fault.replace([':', '@', '=', '.'], "-").as_str(), &[fault]);
        assert_eq!(s.invalid_configurations_sent, 0, "{fault}");
        ended_well_or_on_its_time_limit(&s.failure, fault);
        if fault.contains("duplicate") || fault.contains("reorder") || fault.contains("nan") {
            assert!(s.arm_a.rejected_samples > 0, "{fault}: nothing refused");
        }
        if fault.contains("lose-lock") {
            // The watchdog stops arm A for most of the second (500 Hz, 0.1 s watchdog), and
            // the arm follows again after it.
            assert!(
                (300..600).contains(&s.stale_commands[0]),
                "{:?}",
                s.stale_commands
            );
            assert_eq!(s.stale_commands[1], 0);
        }
        let cfg = dual_arm::DualScenario::parse(DUAL_SCENARIO, "embedded").expect("parses");
        within_acceleration(
            &commands(&path, "/a/command"),
            cfg.arm_a.acceleration_limit_deg_s2,
            0.002,
        );
        within_acceleration(
            &commands(&path, "/b/command"),
            cfg.arm_b.acceleration_limit_deg_s2,
            0.002,
        );
        let (r, _) = replayed(&path);
        assert!(r.reproduced(), "{fault}: {:?}", r.first_mismatch);
    }
}

#[test]
fn a_dual_arm_protective_stop_and_a_vanished_tracker_end_the_run_with_both_arms_handled() {
    let (s, path) = dual_run("b-arm-stop", &["b-arm:protective-stop@3"]);
    assert!(s.failure.expect("fails").contains("arm b"));
    let (r, rec) = replayed(&path);
    assert!(r.reproduced() && rec.contents.complete);
    let (s, path) = dual_run("a-tracker-vanish", &["a-tracker:vanish@3"]);
    assert!(
        s.failure
            .expect("fails")
            .contains("a-tracker: disconnected")
    );
    assert!(s.halted_in_s.is_some(), "both arms braked to rest");
    let cmds = commands(&path, "/a/command");
    assert!(cmds.last().expect("commands").iter().all(|v| *v == 0.0));
    let (r, _) = replayed(&path);
    assert!(r.reproduced(), "{:?}", r.first_mismatch);
}

#[test]
fn a_fault_on_a_device_the_scenario_lacks_is_refused_naming_the_devices() {
    let path = temp("unknown");
    let loaded = Loaded::embedded().expect("loads");
    let e = glove_fuzzy_ur3e::run(&loaded, opts(&path, &["a-tracker:nan@1"]), &mut ())
        .expect_err("refused");
    assert!(
        format!("{e:#}").contains("left-glove, right-glove, arm"),
        "{e:#}"
    );
}

/// Dual-hand, the whole task, with `faults`.
fn dual_hand_run(name: &str, faults: &[&str]) -> (DualSummary, PathBuf) {
    let path = temp(name);
    let s = dual_arm::run(
        dual_arm::DUAL_HAND_SCENARIO,
        "embedded",
        opts(&path, faults),
        &mut (),
    )
    .expect("runs");
    (s, path)
}

#[test]
fn a_glove_silent_mid_carry_holds_its_arm_and_hand_and_a_vanished_one_ends_the_run_braked() {
    // Arm A's glove silent for a second while the SAH carries the prism (12.5-13.5 s): no
    // paired wrist pose reaches the servo, its watchdog stops the arm; the hand keeps its
    // posture and the prism; the glove back, the task completes.
    let (s, path) = dual_hand_run("a-glove-silence", &["a-glove:silence@12.5-13.5"]);
    assert!(s.task_success, "{:?}", s.failure);
    assert!(s.stale_commands[0] > 100, "{:?}", s.stale_commands);
    assert_eq!(s.stale_commands[1], 0);
    let h = s.hands.as_ref().expect("hands");
    assert_eq!(h.objects[0].drops, 0, "{:?}", h.objects[0]);
    let (r, _) = replayed(&path);
    assert!(r.reproduced(), "{:?}", r.first_mismatch);
    // Gone at 12.5 s: the run ends naming it, both arms braked to rest, the prism still in the
    // hand, the recording complete and replaying.
    let (s, path) = dual_hand_run("a-glove-vanish", &["a-glove:vanish@12.5"]);
    let f = s.failure.expect("fails");
    assert!(f.contains("a-glove: disconnected"), "{f}");
    assert!(s.halted_in_s.is_some(), "both arms braked to rest");
    assert!(s.hands.as_ref().expect("hands").objects[0].held);
    let cmds = commands(&path, "/a/command");
    assert!(cmds.last().expect("commands").iter().all(|v| *v == 0.0));
    let (r, rec) = replayed(&path);
    assert!(
        r.reproduced() && rec.contents.complete,
        "{:?}",
        r.first_mismatch
    );
    // A glove fault in `dual-arm` (no gloves) is refused; a time jump on a glove too.
    let e = dual_arm::run(
        DUAL_SCENARIO,
        "x",
        opts(&temp("x"), &["a-glove:nan@1"]),
        &mut (),
    )
    .expect_err("refused");
    assert!(format!("{e:#}").contains("a-glove"), "{e:#}");
    let e = dual_arm::run(
        dual_arm::DUAL_HAND_SCENARIO,
        "x",
        opts(&temp("y"), &["b-glove:jump=1@3"]),
        &mut (),
    )
    .expect_err("refused");
    assert!(format!("{e:#}").contains("time stamp"), "{e:#}");
}
