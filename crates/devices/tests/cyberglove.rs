//! The CyberGlove driver against its double, over a real pseudo-terminal.

use std::time::{Duration, Instant};

use gauntlet_core::{DriverError, Finger, FingerJoint, GloveSource, Hand, channel};
use gauntlet_devices::cyberglove::{CyberGlove, Fault, GloveDouble, Mode, Options};
use gauntlet_runtime::{Device, ThreadedGlove};

fn posture(sensors: usize, k: u8) -> Vec<u8> {
    (0..sensors as u8).map(|i| 10 + i * 5 + k).collect()
}

fn next(glove: &mut CyberGlove) -> gauntlet_core::GloveSample {
    let deadline = Instant::now() + Duration::from_secs(2);
    while Instant::now() < deadline {
        if let Some(s) = glove.read(&|| 0.0).expect("reads") {
            return s;
        }
    }
    panic!("no sample within 2 s");
}

#[test]
fn a_streaming_22_sensor_glove_is_set_up_and_read() {
    let double = GloveDouble::spawn(22, None).expect("pty");
    double.set_posture(&posture(22, 0));
    double.wrist_switch(true);
    let mut glove = CyberGlove::open(double.path(), Options::new(Hand::Right)).expect("set up");
    assert_eq!(glove.format().sensors, 22);
    let s = next(&mut glove);
    assert_eq!(s.hand, Hand::Right);
    // Index DIP is sensor 6: 10 + 6·5.
    assert_eq!(s.raw[channel(Finger::Index, FingerJoint::Dip)], 40.0);
    assert!(
        glove
            .stats()
            .wrist_switch
            .load(std::sync::atomic::Ordering::Relaxed)
    );
    // The handshake the driver sent: stop, ? S, N 22, U 1, D 0, T (100 Hz), S.
    let c = double.commands();
    assert_eq!(
        c[..14],
        [
            0x03, b'?', b'S', b'N', 22, b'U', 1, b'D', 0, b'T', 0x80, 0x04, 1, 0
        ]
    );
    assert_eq!(c[14], b'S');
}

#[test]
fn an_18_sensor_glove_in_polled_mode_answers_each_g() {
    let double = GloveDouble::spawn(18, None).expect("pty");
    double.set_posture(&posture(18, 1));
    let mut opts = Options::new(Hand::Left);
    opts.mode = Mode::Poll;
    opts.timestamp = true;
    let mut glove = CyberGlove::open(double.path(), opts).expect("set up");
    for _ in 0..5 {
        let s = next(&mut glove);
        // Sensor 5 is index PIP on an 18-sensor glove; DIP repeats it.
        assert_eq!(s.raw[channel(Finger::Index, FingerJoint::Pip)], 36.0);
        assert_eq!(s.raw[channel(Finger::Index, FingerJoint::Dip)], 36.0);
    }
    assert!(double.commands().iter().filter(|&&b| b == b'G').count() >= 5);
}

#[test]
fn garbage_and_a_dropped_byte_cost_records_not_the_stream() {
    let double = GloveDouble::spawn(22, None).expect("pty");
    let mut glove = CyberGlove::open(double.path(), Options::new(Hand::Right)).expect("set up");
    next(&mut glove);
    double.inject(Fault::Garbage(vec![0xFF, 0x00, b'S', 7, 9]));
    double.inject(Fault::DropByte(5));
    double.inject(Fault::DropByte(23));
    double.set_posture(&posture(22, 3));
    let want = f64::from(10 + 6 * 5 + 3u8);
    let mut good = 0;
    let deadline = Instant::now() + Duration::from_secs(3);
    while good < 10 && Instant::now() < deadline {
        let s = next(&mut glove);
        let v = s.raw[channel(Finger::Index, FingerJoint::Dip)];
        // Never a value that was not sent (a record shifted by the dropped byte).
        assert!(v == 40.0 || v == want, "invented value {v}");
        if v == want {
            good += 1;
        }
    }
    assert_eq!(good, 10);
    let stats = glove.stats();
    let bad = stats.bad_records.load(std::sync::atomic::Ordering::Relaxed);
    let garbage = stats
        .garbage_bytes
        .load(std::sync::atomic::Ordering::Relaxed);
    assert!(bad + garbage > 0, "the damage was counted");
}

#[test]
fn a_refused_command_names_the_command_and_the_port() {
    let double = GloveDouble::spawn(22, Some(b'U')).expect("pty");
    let err = CyberGlove::open(double.path(), Options::new(Hand::Right))
        .err()
        .expect("refused");
    let text = err.to_string();
    assert!(matches!(err, DriverError::Refused { .. }), "{text}");
    assert!(
        text.contains(double.path()) && text.contains("`U`"),
        "{text}"
    );
}

#[test]
fn a_missing_port_is_named() {
    let err = CyberGlove::open("/dev/ttyGAUNTLET-none", Options::new(Hand::Right))
        .err()
        .expect("no such port");
    assert!(err.to_string().contains("/dev/ttyGAUNTLET-none"), "{err}");
}

#[test]
fn an_unplugged_glove_and_a_vanished_device_end_the_thread_with_the_port_named() {
    let mut double = GloveDouble::spawn(22, None).expect("pty");
    let path = double.path().to_owned();
    let glove = CyberGlove::open(&path, Options::new(Hand::Right)).expect("set up");
    let mut threaded = ThreadedGlove::spawn(Hand::Right, glove, Instant::now()).expect("thread");
    let deadline = Instant::now() + Duration::from_secs(2);
    let mut got = 0;
    while got < 3 && Instant::now() < deadline {
        if threaded.poll(0.0).expect("streaming").is_some() {
            got += 1;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    assert_eq!(got, 3);
    double.vanish();
    let deadline = Instant::now() + Duration::from_secs(3);
    let err = loop {
        match threaded.poll(0.0) {
            Err(e) => break e,
            Ok(_) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(5)),
            Ok(_) => panic!("the vanished glove was not reported"),
        }
    };
    assert!(err.to_string().contains(&path), "{err}");

    let double = GloveDouble::spawn(22, None).expect("pty");
    let mut glove = CyberGlove::open(double.path(), Options::new(Hand::Right)).expect("set up");
    next(&mut glove);
    double.unplug(true);
    let deadline = Instant::now() + Duration::from_secs(2);
    let err = loop {
        match glove.read(&|| 0.0) {
            Err(e) => break e,
            Ok(_) if Instant::now() < deadline => {}
            Ok(_) => panic!("the unplugged glove was not reported"),
        }
    };
    assert!(err.to_string().contains("e g"), "{err}");
}
