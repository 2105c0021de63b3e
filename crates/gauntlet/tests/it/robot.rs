//! `gauntlet fake-ur` and `gauntlet run --robot ur://…`: seed 000's scenario driving a UR over
//! RTDE, end to end across two processes.

use crate::common;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};

use common::gauntlet;

#[test]
fn the_scenario_drives_a_fake_ur_over_rtde() {
    // A loopback address of this test's own, so that the default ports are free.
    let ip = format!("127.0.31.{}", 1 + std::process::id() % 250);
    let mut fake = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args([
            "fake-ur",
            "--host",
            &ip,
            "--duration",
            "30",
            "--status-every",
            "0",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .expect("fake-ur starts");
    let mut lines = BufReader::new(fake.stdout.take().expect("piped")).lines();
    let banner: Vec<String> = lines.by_ref().take(5).map(|l| l.expect("line")).collect();
    assert!(banner[3].contains(&format!("{ip}:30004")), "{banner:?}");
    let short = gauntlet_scenarios::config::DEFAULT_SCENARIO
        .replace("time_limit_s = 300.0", "time_limit_s = 3.0");
    let dir = std::env::temp_dir().join(format!("gauntlet-robot-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let config = dir.join("short.toml");
    std::fs::write(&config, short).expect("config");
    let url = format!("ur://{ip}");
    let (code, out, err) = gauntlet(
        &[
            "run",
            "--config",
            config.to_str().expect("utf-8"),
            "--robot",
            &url,
            "--no-record",
            "--json",
        ],
        "",
    );
    let _ = fake.kill();
    let _ = fake.wait();
    // The task cannot finish in 3 s: the run ends on its time limit (exit 1), the robot having
    // moved under the supervisor.
    assert_eq!(code, 1, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON summary");
    let peak = v["peak_joint_velocity_deg_s"][0]
        .as_f64()
        .unwrap_or_default();
    assert!(peak > 5.0, "joint 1 did not move: {v}");
    assert_eq!(v["supervisor"]["non_finite"], 0, "{v}");
    let log: Vec<String> = lines.map_while(Result::ok).collect();
    assert!(
        log.iter()
            .any(|l| l.contains("running Gauntlet's speedj loop")),
        "{log:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_robot_that_is_not_there_or_not_one_arm_is_refused_by_name() {
    let (code, _, err) = gauntlet(&["run", "--robot", "ur://127.0.32.1", "--no-record"], "");
    assert_eq!(code, 4, "{err}");
    assert!(
        err.contains("ur://127.0.32.1") && err.contains("refused"),
        "{err}"
    );
    let (code, _, err) = gauntlet(&["run", "dual-arm", "--robot", "ur://127.0.32.1"], "");
    assert_ne!(code, 0);
    assert!(err.contains("dual-arm"), "{err}");
    let (code, _, err) = gauntlet(&["run", "--robot", "tcp://robot"], "");
    assert_ne!(code, 0);
    assert!(err.contains("ur://HOST"), "{err}");
}
