//! Gauntlet's UR driver against the fake UR controller, over real loopback TCP.

use std::time::{Duration, Instant};

use gauntlet_core::{ArmDriver, JointVelocityCommand};
use gauntlet_drivers::ur::rtde::{Reply, Value};
use gauntlet_drivers::ur::{FakeUr, FakeUrConfig, RtdeClient, UrOptions, UrRtdeArm, script};
use nalgebra::SVector;

fn fake() -> FakeUr {
    FakeUr::start(&FakeUrConfig {
        dashboard_port: 0,
        script_port: 0,
        rtde_port: 0,
        ..FakeUrConfig::default()
    })
    .expect("fake UR")
}

fn options(f: &FakeUr) -> UrOptions {
    let mut o = UrOptions::new("127.0.0.1");
    o.rtde_port = f.rtde_addr().port();
    o.script_port = f.script_addr().port();
    o
}

fn command(v: [f64; 6]) -> JointVelocityCommand<6> {
    JointVelocityCommand {
        t: 0.0,
        input_t: 0.0,
        velocity: SVector::from(v),
    }
}

/// Command `v` every 2 ms for `s` seconds.
fn drive(arm: &mut UrRtdeArm, v: [f64; 6], s: f64) {
    let end = Instant::now() + Duration::from_secs_f64(s);
    while Instant::now() < end {
        arm.command(&command(v)).expect("accepted");
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn the_driver_reads_the_simulation_and_moves_it_with_speedj() {
    let f = fake();
    let mut arm = UrRtdeArm::connect(options(&f)).expect("connects");
    let (q0, _) = f.joints();
    let s = arm.state();
    for j in 0..6 {
        assert!(
            (s.position[j] - q0[j]).abs() < 1e-3,
            "joint {j}: {} vs {}",
            s.position[j],
            q0[j]
        );
    }
    let deadline = Instant::now() + Duration::from_secs(2);
    while !f
        .log()
        .iter()
        .any(|l| l.contains("running Gauntlet's speedj loop"))
    {
        assert!(
            Instant::now() < deadline,
            "the script never ran: {:?}",
            f.log()
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    drive(&mut arm, [0.2, 0.0, 0.0, 0.0, 0.0, -0.1], 0.6);
    let (q1, qd1) = f.joints();
    assert!(qd1[0] > 0.15 && qd1[5] < -0.07, "velocities {qd1:?}");
    assert!(q1[0] - q0[0] > 0.05, "joint 1 moved {}", q1[0] - q0[0]);
    // The driver's view agrees with the simulation (within a few state packages of motion).
    std::thread::sleep(Duration::from_millis(20));
    let s = arm.state();
    let (q, _) = f.joints();
    assert!(
        (s.position[0] - q[0]).abs() < 0.2 * 0.02,
        "{} vs {}",
        s.position[0],
        q[0]
    );
}

#[test]
fn the_script_stops_the_arm_when_the_commands_stop() {
    let f = fake();
    let mut arm = UrRtdeArm::connect(options(&f)).expect("connects");
    drive(&mut arm, [0.3; 6], 0.5);
    assert!(f.joints().1[0] > 0.2);
    // No more commands: the sequence register stops changing, the script stops the arm.
    std::thread::sleep(Duration::from_millis(400));
    assert_eq!(f.commanded_qd(), [0.0; 6]);
    let (_, qd) = f.joints();
    assert!(qd.iter().all(|v| v.abs() < 0.02), "still moving {qd:?}");
    assert_eq!(f.watchdog_stops(), 1);
}

#[test]
fn a_dropped_link_refuses_commands_then_reconnects() {
    let f = fake();
    let mut arm = UrRtdeArm::connect(options(&f)).expect("connects");
    drive(&mut arm, [0.1; 6], 0.1);
    f.drop_rtde_clients();
    let deadline = Instant::now() + Duration::from_secs(2);
    let err = loop {
        match arm.command(&command([0.1; 6])) {
            Err(e) => break e,
            Ok(()) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(2)),
            Ok(()) => panic!("the dropped link went unnoticed"),
        }
    };
    assert!(err.to_string().contains("ur://127.0.0.1"), "{err}");
    let deadline = Instant::now() + Duration::from_secs(5);
    while arm.command(&command([0.0; 6])).is_err() {
        assert!(Instant::now() < deadline, "never reconnected");
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(arm.connections(), 2);
    assert!(arm.command(&command([f64::NAN; 6])).is_err(), "NaN refused");
}

#[test]
fn registers_held_by_one_client_are_refused_to_another_and_unknown_names_are_named() {
    let f = fake();
    let _arm = UrRtdeArm::connect(options(&f)).expect("connects");
    let mut other =
        RtdeClient::connect(&f.rtde_addr().to_string(), Duration::from_secs(2)).expect("rtde");
    assert_eq!(other.controller_version(), [5, 11, 1, 108_318]);
    let err = other
        .setup_inputs(&[script::seq_register()])
        .expect_err("in use");
    assert!(err.to_string().contains("IN_USE"), "{err}");
    let err = other
        .setup_outputs(500.0, &["actual_q", "warp_drive"])
        .expect_err("unknown");
    assert!(err.to_string().contains("warp_drive (NOT_FOUND)"), "{err}");
    let r = other
        .setup_outputs(500.0, &["timestamp", "actual_q"])
        .expect("known names");
    other.start().expect("starts");
    // Nominally 500 packages a second; a loaded machine may deliver fewer, never more.
    let (mut n, mut first, mut last) = (0, None, 0.0);
    let end = Instant::now() + Duration::from_secs(1);
    let mut values = Vec::new();
    while Instant::now() < end {
        if let Some(Reply::Data { recipe, payload }) =
            other.recv(Duration::from_millis(5)).expect("streams")
        {
            assert_eq!(recipe, r.id);
            r.unpack(&payload, &mut values).expect("unpacks");
            if let Value::Double(t) = values[0] {
                first.get_or_insert(t);
                last = t;
            }
            n += 1;
        }
    }
    let span = last - first.expect("some data");
    eprintln!("{n} state packages in 1 s, controller time {span:.3} s");
    assert!((300..=520).contains(&n), "{n} packages in 1 s");
}

#[test]
fn the_dashboard_answers_as_a_robot_does() {
    use std::io::{BufRead, BufReader, Write};
    let f = fake();
    let s = std::net::TcpStream::connect(f.dashboard_addr()).expect("dashboard");
    let mut r = BufReader::new(s.try_clone().expect("clone"));
    let mut w = s;
    let mut line = String::new();
    r.read_line(&mut line).expect("banner");
    assert_eq!(line, "Connected: Universal Robots Dashboard Server\n");
    for (cmd, want) in [
        ("robotmode", "Robotmode: RUNNING"),
        ("is in remote control", "true"),
        ("running", "Program running: false"),
        ("flux capacitor", "could not understand: 'flux capacitor'"),
    ] {
        w.write_all(format!("{cmd}\n").as_bytes()).expect("send");
        line.clear();
        r.read_line(&mut line).expect("reply");
        assert_eq!(line.trim_end(), want);
    }
}
