//! The SpaceMouse drivers against a spacenavd double (a Unix socket server) and a file of
//! hidraw reports.

use std::time::{Duration, Instant};

use gauntlet_core::SpaceMouseSample;
use gauntlet_devices::spacemouse::{HidLayout, HidRaw, Spacenav, SpacenavDouble, SpnavEvent};
use gauntlet_runtime::Device;

fn next<D: Device<Sample = SpaceMouseSample>>(d: &mut D) -> Result<SpaceMouseSample, String> {
    let deadline = Instant::now() + Duration::from_secs(2);
    while Instant::now() < deadline {
        match d.read(&|| 1.5) {
            Ok(Some(s)) => return Ok(s),
            Ok(None) => {}
            Err(e) => return Err(e.to_string()),
        }
    }
    Err("no sample within 2 s".into())
}

#[test]
fn spacenavd_motion_and_buttons_arrive_and_a_hang_up_is_named() {
    let dir = std::env::temp_dir().join(format!("gauntlet-spnav-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("spnav.sock");
    let mut daemon = SpacenavDouble::bind(&path).expect("bind");
    let mut mouse = Spacenav::connect(&path).expect("connect");
    daemon
        .send(&SpnavEvent::Motion {
            axes: [10, -20, 30, 0, 5, -350],
            period_ms: 16,
        })
        .expect("send");
    let s = next(&mut mouse).expect("motion");
    assert_eq!(s.axes, [10.0, -20.0, 30.0, 0.0, 5.0, -350.0]);
    assert_eq!(s.t, 1.5);
    daemon.send(&SpnavEvent::Press(1)).expect("send");
    daemon.send(&SpnavEvent::Press(0)).expect("send");
    daemon.send(&SpnavEvent::Release(1)).expect("send");
    let b: Vec<u32> = (0..3)
        .map(|_| next(&mut mouse).expect("button").buttons)
        .collect();
    assert_eq!(b, [0b10, 0b11, 0b01]);
    // An event split across two writes still arrives whole.
    let bytes = gauntlet_devices::spacemouse::encode_event(&SpnavEvent::Release(0));
    daemon.send_bytes(&bytes[..5]).expect("send");
    std::thread::sleep(Duration::from_millis(20));
    daemon.send_bytes(&bytes[5..]).expect("send");
    assert!(!next(&mut mouse).expect("release").pressed(0));
    // Garbage is refused by name.
    daemon.send_bytes(&[0xAB; 32]).expect("send");
    let err = next(&mut mouse).expect_err("garbage");
    assert!(err.contains("event type"), "{err}");
    daemon.hang_up();
    let err = next(&mut mouse).expect_err("hung up");
    assert!(err.contains("spnav.sock"), "{err}");
    let missing = Spacenav::connect(&dir.join("none.sock"))
        .err()
        .expect("no daemon");
    assert!(missing.to_string().contains("spacenavd"), "{missing}");
}

#[test]
fn a_file_of_hid_reports_replays_and_its_end_is_the_device_going() {
    let path = std::env::temp_dir().join(format!("gauntlet-hid-{}.bin", std::process::id()));
    let mut r = vec![1u8];
    for v in [300i16, 0, -300] {
        r.extend(v.to_le_bytes());
    }
    r.extend([3, 0b1, 0]);
    std::fs::write(&path, &r).expect("write");
    let mut mouse = HidRaw::open(&path, HidLayout::default()).expect("open");
    let s = next(&mut mouse).expect("reports");
    assert_eq!(s.axes[..3], [300.0, 0.0, -300.0]);
    assert!(s.pressed(0));
    let err = next(&mut mouse).expect_err("end");
    assert!(err.contains("end of the report stream"), "{err}");
    std::fs::write(&path, [7u8, 1, 2]).expect("write");
    let mut mouse = HidRaw::open(&path, HidLayout::default()).expect("open");
    let err = next(&mut mouse).expect_err("bad id");
    assert!(err.contains("report id 7"), "{err}");
    let _ = std::fs::remove_file(&path);
}
