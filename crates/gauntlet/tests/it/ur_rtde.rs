//! The fake UR controller read by a client nobody here wrote: SDU's ur_rtde
//! (`RTDEReceiveInterface`, PyPI `ur-rtde`, through `tools/check_ur_rtde.py`), while Gauntlet's
//! own driver moves the arm.

use crate::common;

use std::process::Command;
use std::time::{Duration, Instant};

use gauntlet_core::{ArmDriver, JointVelocityCommand};
use gauntlet_drivers::ur::{FakeUr, FakeUrConfig, UrOptions, UrRtdeArm};
use nalgebra::SVector;

#[test]
fn ur_rtde_reads_the_joints_gauntlet_moves() {
    let Some(python) = common::python("the ur_rtde check") else {
        return;
    };
    // ur_rtde always dials port 30004: a loopback address of this test's own keeps it apart
    // from any other fake (all of 127/8 is loopback on Linux).
    let ip = std::net::IpAddr::from([127, 0, 30, 1 + (std::process::id() % 250) as u8]);
    let fake = FakeUr::start(&FakeUrConfig {
        ip,
        dashboard_port: 0,
        script_port: 0,
        ..FakeUrConfig::default()
    })
    .expect("fake UR on port 30004");
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tools/check_ur_rtde.py");
    let child = std::thread::spawn({
        let ip = ip.to_string();
        move || Command::new(python).args([script, &ip, "2.5"]).output()
    });
    let mut o = UrOptions::new(&ip.to_string());
    o.script_port = fake.script_addr().port();
    let mut arm = UrRtdeArm::connect(o).expect("Gauntlet's driver connects");
    let q0 = fake.joints().0;
    std::thread::sleep(Duration::from_millis(500));
    let end = Instant::now() + Duration::from_secs(1);
    while Instant::now() < end {
        arm.command(&JointVelocityCommand {
            t: 0.0,
            input_t: 0.0,
            velocity: SVector::from([0.25, 0.0, 0.0, 0.0, 0.0, 0.0]),
        })
        .expect("accepted");
        std::thread::sleep(Duration::from_millis(2));
    }
    let out = child.join().expect("thread").expect("python runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    eprintln!("ur_rtde saw: {v}");
    assert_eq!(v["connected"], true);
    assert_eq!(v["robot_mode"], 7, "RUNNING");
    assert_eq!(v["safety_mode"], 1, "NORMAL");
    assert_eq!(v["increasing"], true);
    // Python polls ur_rtde's latest state as fast as it can (about 100–300 times a second
    // here), so this counts its polls that saw a new state, not the 500 Hz stream itself
    // (`crates/drivers/tests/ur.rs` counts that).
    assert!(v["distinct_states"].as_u64().expect("count") > 50, "{v}");
    let first = v["first"][1].as_f64().expect("q1");
    let last = v["last"][1].as_f64().expect("q1");
    assert!((first - q0[0]).abs() < 1e-9, "start {first} vs {}", q0[0]);
    assert!(last - first > 0.1, "joint 1 moved {} rad", last - first);
    // Read after the arm came to rest: what ur_rtde saw last is where the simulation is.
    let q = fake.joints().0;
    assert!(
        (last - q[0]).abs() < 2e-3,
        "ur_rtde {last} vs simulation {}",
        q[0]
    );
}
