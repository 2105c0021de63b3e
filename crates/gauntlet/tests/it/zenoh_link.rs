//! `gauntlet robot` over Zenoh, with an outside peer: the PyPI `eclipse-zenoh` client
//! (`tools/check_zenoh.py`, same Zenoh version). A viewer reads states and its commands never
//! arrive; a wrong password is refused; the operator's commands are taken. Then seed 000's
//! scenario drives the robot from a second process (`gauntlet run --robot zenoh://…`) and the
//! robot halts when the operator goes away. The hand's actions: the operator's preshape and
//! grasp goals run with feedback and end with their results; a viewer's goals never arrive.

use crate::common;

use std::process::{Child, Command, Stdio};

use common::gauntlet;

fn port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port")
        .port()
}

fn robot(users: &std::path::Path, listen: &str, seconds: &str) -> Child {
    robot_with(users, listen, seconds, &[])
}

fn robot_with(users: &std::path::Path, listen: &str, seconds: &str, extra: &[&str]) -> Child {
    let child = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args([
            "robot",
            "--listen",
            listen,
            "--users",
            users.to_str().expect("utf-8"),
        ])
        .args(["--duration", seconds, "--status-every", "0", "--json"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("robot starts");
    // Listening before the first peer dials (a loaded machine may take seconds to start it).
    let addr: std::net::SocketAddr = listen
        .trim_start_matches("tcp/")
        .parse()
        .expect("tcp/IP:PORT");
    let deadline = std::time::Instant::now() + std::time::Duration::from_secs(30);
    while std::net::TcpStream::connect_timeout(&addr, std::time::Duration::from_millis(200))
        .is_err()
    {
        assert!(
            std::time::Instant::now() < deadline,
            "the robot never listened on {listen}"
        );
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child
}

fn summary(child: Child) -> (serde_json::Value, String) {
    let out = child.wait_with_output().expect("robot ends");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v = serde_json::from_slice(&out.stdout).expect("JSON summary");
    (v, String::from_utf8_lossy(&out.stderr).into_owned())
}

fn peer(python: &std::path::Path, listen: &str, who: &str, command: bool) -> serde_json::Value {
    let extra: &[&str] = if command { &["--command"] } else { &[] };
    outside(python, listen, who, "1.0", extra)
}

/// `tools/check_zenoh.py LISTEN WHO SECONDS EXTRA…`, its JSON.
fn outside(
    python: &std::path::Path,
    listen: &str,
    who: &str,
    seconds: &str,
    extra: &[&str],
) -> serde_json::Value {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tools/check_zenoh.py");
    let out = Command::new(python)
        .args([script, listen, who, seconds])
        .args(extra)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn only_the_authorised_operator_commands_the_robot() {
    let dir = std::env::temp_dir().join(format!("gauntlet-zenoh-{}", std::process::id()));
    let (code, _, err) = gauntlet(&["keys", "--dir", dir.to_str().expect("utf-8")], "");
    assert_eq!(code, 0, "{err}");
    let users = dir.join("users.txt");
    let listen = format!("tcp/127.0.0.1:{}", port());

    if let Some(python) = common::python("the eclipse-zenoh peer") {
        // A viewer and a stranger: nothing may reach the robot.
        let r = robot(&users, &listen, "4");
        let viewer = peer(
            &python,
            &listen,
            dir.join("viewer.cred").to_str().expect("utf-8"),
            true,
        );
        assert_eq!(viewer["connected"], true, "{viewer}");
        assert!(viewer["states"].as_u64().expect("count") > 100, "{viewer}");
        assert!(
            viewer["commands_sent"].as_u64().expect("count") > 100,
            "{viewer}"
        );
        let home = viewer["first"][2].as_f64().expect("q3");
        assert!((home - 80f64.to_radians()).abs() < 1e-9, "{viewer}");
        let stranger = peer(&python, &listen, "operator:not-the-password", true);
        assert_eq!(stranger["connected"], false, "{stranger}");
        let (s, log) = summary(r);
        assert_eq!(
            s["accepted"], 0,
            "a viewer's command reached the robot: {s}"
        );
        assert!(
            s["refused_unauthenticated"].as_u64().expect("count") >= 1,
            "{s}\n{log}"
        );
        assert!(log.contains("refused (authentication)"), "{log}");

        // The operator's identity, from the same outside client: its commands are taken.
        let r = robot(&users, &listen, "3");
        let op = peer(
            &python,
            &listen,
            dir.join("operator.cred").to_str().expect("utf-8"),
            true,
        );
        let sent = op["commands_sent"].as_u64().expect("count");
        let (s, _) = summary(r);
        assert_eq!(s["accepted"].as_u64(), Some(sent), "{s} {op}");
        assert_eq!(
            s["halts"], 1,
            "the operator left: the robot halted once: {s}"
        );
    }

    // Seed 000's operator side in another process drives the robot's arm.
    let short = gauntlet_scenarios::config::DEFAULT_SCENARIO
        .replace("time_limit_s = 300.0", "time_limit_s = 3.0");
    let config = dir.join("short.toml");
    std::fs::write(&config, short).expect("config");
    let r = robot(&users, &listen, "6");
    let url = format!("zenoh://{}", listen.trim_start_matches("tcp/"));
    let cred = dir.join("operator.cred");
    let (code, out, err) = gauntlet(
        &[
            "run",
            "--config",
            config.to_str().expect("utf-8"),
            "--robot",
            &url,
            "--credentials",
            cred.to_str().expect("utf-8"),
            "--no-record",
            "--json",
        ],
        "",
    );
    assert_eq!(code, 1, "ends on its 3 s time limit: {err}");
    let run: serde_json::Value = serde_json::from_str(&out).expect("run summary");
    assert!(
        run["peak_joint_velocity_deg_s"][0]
            .as_f64()
            .unwrap_or_default()
            > 5.0,
        "{run}"
    );
    let (s, log) = summary(r);
    assert!(s["accepted"].as_u64().expect("count") > 500, "{s}");
    assert_eq!(s["dropped"], 0, "{s}");
    assert_eq!(s["halts"], 1, "{s}\n{log}");
    assert!(log.contains("halted: no fresh command"), "{log}");
    // Without credentials, or with a file that is not one, the operator is refused by name.
    let (code, _, err) = gauntlet(&["run", "--robot", &url, "--no-record"], "");
    assert_ne!(code, 0);
    assert!(err.contains("--credentials"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_operator_preshapes_and_grasps_with_the_robots_hand_and_a_viewer_cannot() {
    let dir = std::env::temp_dir().join(format!("gauntlet-hand-{}", std::process::id()));
    let (code, _, err) = gauntlet(&["keys", "--dir", dir.to_str().expect("utf-8")], "");
    assert_eq!(code, 0, "{err}");
    let listen = format!("tcp/127.0.0.1:{}", port());
    let r = robot_with(
        &dir.join("users.txt"),
        &listen,
        "600",
        &["--hand", "hit-dlr"],
    );
    let cred = |who: &str| dir.join(who).to_str().expect("utf-8").to_owned();
    let hand = |args: &[&str], who: &str| {
        let mut all = vec!["hand", "--connect", &listen, "--json"];
        if !args.contains(&"--timeout") {
            all.extend_from_slice(&["--timeout", "60"]);
        }
        all.extend_from_slice(args);
        let c = cred(who);
        all.extend_from_slice(&["--credentials", &c]);
        let (code, out, err) = gauntlet(&all, "");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap_or_default();
        (code, v, err)
    };
    // Seed 001's button 3 before button 2 is fine here (the hand starts in a preshape), but an
    // unknown preshape is refused by name, with the ones there are.
    let (code, v, err) = hand(&["preshape", "fist"], "operator.cred");
    assert_eq!(code, 1, "{v} {err}");
    assert_eq!(v["success"], false);
    let why = v["message"].as_str().unwrap_or_default();
    assert!(
        why.contains("\"fist\"") && why.contains("cylinder-power"),
        "{v}"
    );
    let (code, v, err) = hand(&["preshape", "cylinder-power"], "operator.cred");
    assert_eq!(code, 0, "{v} {err}");
    assert_eq!(v["status"], 4, "succeeded: {v}");
    assert!(v["feedback"].as_u64().expect("count") > 10, "{v}");
    // A viewer's goal never reaches the hand.
    let (code, _, err) = hand(&["grasp", "--timeout", "2"], "viewer.cred");
    assert_eq!(code, 4, "{err}");
    assert!(err.contains("may not send goals"), "{err}");
    let (code, v, err) = hand(&["grasp"], "operator.cred");
    assert_eq!(code, 0, "{v} {err}");
    assert!(
        v["message"]
            .as_str()
            .unwrap_or_default()
            .starts_with("holding"),
        "{v}"
    );
    let peak = v["contact_torque"]
        .as_array()
        .expect("torques")
        .iter()
        .filter_map(serde_json::Value::as_f64)
        .fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(peak > gauntlet_hands::SEED001_TAU_TH, "{v}");
    // An outside client of the action (the PyPI eclipse-zenoh client, its own CDR): the
    // operator's preshape goal — opening the grasp back to the preshape it closed from, which
    // the bottle does not block — runs with feedback to its result; a viewer's is not accepted.
    let mut goals = 3;
    if let Some(python) = common::python("the eclipse-zenoh action client") {
        let run = |who: &str, seconds: &str| {
            outside(
                &python,
                &listen,
                &cred(who),
                seconds,
                &["--preshape", "cylinder-power"],
            )
        };
        let op = run("operator.cred", "60");
        assert_eq!(op["status"], 4, "{op}");
        assert_eq!(op["message"], "reached \"cylinder-power\"", "{op}");
        assert!(op["feedback"].as_u64().expect("count") > 10, "{op}");
        assert_eq!(op["positions"], 13, "{op}");
        let viewer = run("viewer.cred", "2");
        assert_eq!(viewer["accepted"], false, "{viewer}");
        goals += 1;
    }
    // SIGINT, as Ctrl-C sends it: the robot ends and counts the hand's goals.
    let killed = Command::new("kill")
        .args(["-INT", &r.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(killed.success());
    let out = r.wait_with_output().expect("robot ends");
    let log = String::from_utf8_lossy(&out.stderr);
    let s: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON summary");
    assert_eq!(s["hand"]["goals"], goals, "{s}\n{log}");
    assert_eq!(s["hand"]["succeeded"], goals - 1, "{s}\n{log}");
    assert!(log.contains("refused: no preshape \"fist\""), "{log}");
    let _ = std::fs::remove_dir_all(&dir);
}
