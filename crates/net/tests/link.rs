//! The robot's link and the operator's arm across two Zenoh sessions on loopback: commands
//! arrive from the operator, never from a viewer or a stranger.

use std::time::{Duration, Instant};

use gauntlet_core::{ArmDriver, JointVelocityCommand};
use gauntlet_net::msg::{CommandMsg, JointStateMsg, StatusMsg, wall_ns};
use gauntlet_net::{Credentials, RobotLink, ZenohArm, make_keys};
use nalgebra::SVector;

fn port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .expect("a free port")
        .port()
}

/// A robot that publishes its state and status every 2 ms until `stop`, counting commands.
fn robot(
    listen: &str,
    dict: &std::path::Path,
    stop: std::sync::Arc<std::sync::atomic::AtomicBool>,
) -> std::thread::JoinHandle<Vec<CommandMsg>> {
    let mut link = RobotLink::open(listen, dict, |q| {
        (q.iter().all(|x| x.abs() < 3.0), "joint limit".into())
    })
    .expect("robot link");
    std::thread::spawn(move || {
        let mut got = Vec::new();
        while !stop.load(std::sync::atomic::Ordering::Relaxed) {
            while let Some((c, _)) = link.poll_command() {
                got.push(c);
            }
            let s = JointStateMsg {
                stamp_ns: wall_ns(),
                names: (1..=6).map(|j| format!("joint_{j}")).collect(),
                position: vec![0.5; 6],
                velocity: vec![0.0; 6],
            };
            link.publish_state(&s).expect("state");
            link.publish_status(&StatusMsg {
                stamp_ns: wall_ns(),
                epoch: 1,
                halted: false,
                accepted: got.len() as u32,
                dropped: 0,
                reason: String::new(),
            })
            .expect("status");
            std::thread::sleep(Duration::from_millis(2));
        }
        got
    })
}

fn command(v: f64) -> JointVelocityCommand<6> {
    JointVelocityCommand {
        t: 1.0,
        input_t: 0.99,
        velocity: SVector::from([v; 6]),
    }
}

#[test]
fn only_the_operator_commands_and_strangers_are_refused() {
    let dir = std::env::temp_dir().join(format!("gauntlet-net-{}", std::process::id()));
    let keys = make_keys(&dir).expect("keys");
    let listen = format!("tcp/127.0.0.1:{}", port());
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    let robot = robot(&listen, &keys.dictionary, stop.clone());

    let operator = Credentials::from_file(&keys.operator).expect("operator");
    let mut arm =
        ZenohArm::connect(&listen, &operator, Duration::from_secs(5)).expect("operator connects");
    assert_eq!(arm.state().position[0], 0.5);
    for _ in 0..20 {
        arm.command(&command(0.25)).expect("sent");
        std::thread::sleep(Duration::from_millis(2));
    }
    // The collision-check service answers.
    let (ok, _) = arm
        .check(&[0.0; 6], Duration::from_secs(2))
        .expect("answer");
    assert!(ok);
    let (ok, why) = arm
        .check(&[5.0; 6], Duration::from_secs(2))
        .expect("answer");
    assert!(!ok && why == "joint limit");

    // A viewer reads states but its commands never arrive.
    let viewer = Credentials::from_file(&keys.viewer).expect("viewer");
    let mut watcher =
        ZenohArm::connect(&listen, &viewer, Duration::from_secs(5)).expect("viewer reads states");
    for _ in 0..20 {
        watcher.command(&command(-9.0)).expect("sent into the void");
        std::thread::sleep(Duration::from_millis(2));
    }
    // A stranger (wrong password) is not let in at all.
    let stranger = Credentials {
        user: "operator".into(),
        password: "guess".into(),
    };
    let refused = ZenohArm::connect(&listen, &stranger, Duration::from_millis(500));
    assert!(refused.is_err(), "a wrong password was let in");

    std::thread::sleep(Duration::from_millis(100));
    stop.store(true, std::sync::atomic::Ordering::Relaxed);
    let got = robot.join().expect("robot");
    assert!(got.len() >= 15, "operator commands arrived: {}", got.len());
    assert!(
        got.iter().all(|c| c.velocity == vec![0.25; 6]),
        "a viewer's command reached the robot"
    );
    let seqs: Vec<u32> = got.iter().map(|c| c.seq).collect();
    assert!(seqs.windows(2).all(|w| w[1] > w[0]), "{seqs:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_robot_that_is_not_there_is_named() {
    let listen = format!("tcp/127.0.0.1:{}", port());
    let c = Credentials {
        user: "operator".into(),
        password: "x".into(),
    };
    let start = Instant::now();
    let err = ZenohArm::connect(&listen, &c, Duration::from_millis(300))
        .err()
        .expect("nobody there");
    assert!(err.to_string().contains(&listen), "{err}");
    assert!(start.elapsed() < Duration::from_secs(10));
}
