//! A device on its own thread hands every sample over in order, and a device that vanishes is
//! an error naming it, on every poll after its last sample.

use std::time::{Duration, Instant};

use gauntlet_core::{
    DriverError, GLOVE_CHANNELS, GloveSample, GloveSource, Hand, TrackerSample, TrackerSource,
};
use gauntlet_runtime::{Device, ThreadedGlove, ThreadedTracker};

/// A glove on a port that sends `n` samples 1 ms apart, then is unplugged.
struct Unplugged {
    sent: u64,
    n: u64,
}

impl Device for Unplugged {
    type Sample = GloveSample;
    fn name(&self) -> String {
        "/dev/ttyUSB7".into()
    }
    fn read(&mut self, now: &dyn Fn() -> f64) -> Result<Option<GloveSample>, DriverError> {
        std::thread::sleep(Duration::from_millis(1));
        if self.sent == self.n {
            return Err(DriverError::Disconnected {
                device: self.name(),
                reason: "read returned 0 bytes".into(),
            });
        }
        self.sent += 1;
        Ok(Some(GloveSample::new(
            Hand::Right,
            now(),
            [self.sent as f64; GLOVE_CHANNELS],
        )))
    }
}

#[test]
fn samples_arrive_in_order_and_a_vanished_glove_is_an_error_naming_it() {
    let mut glove = ThreadedGlove::spawn(Hand::Right, Unplugged { sent: 0, n: 20 }, Instant::now())
        .expect("spawns");
    assert_eq!(glove.hand(), Hand::Right);
    let mut got = Vec::new();
    let started = Instant::now();
    let error = loop {
        assert!(started.elapsed() < Duration::from_secs(10), "no error");
        match glove.poll(0.0) {
            Ok(Some(s)) => got.push(s),
            Ok(None) => std::thread::sleep(Duration::from_micros(200)),
            Err(e) => break e,
        }
    };
    assert_eq!(got.len(), 20);
    assert!(
        got.iter()
            .enumerate()
            .all(|(k, s)| s.raw[0] == (k + 1) as f64)
    );
    assert!(got.windows(2).all(|w| w[0].t <= w[1].t), "stamped in order");
    assert!(error.to_string().contains("/dev/ttyUSB7"), "{error}");
    // Every later poll says so too.
    assert!(glove.poll(0.0).is_err());
}

/// A tracker whose reading thread just ends (a panic in a driver, say).
struct Ends;

impl Device for Ends {
    type Sample = TrackerSample;
    fn name(&self) -> String {
        "tracker@10.0.0.2".into()
    }
    fn read(&mut self, _now: &dyn Fn() -> f64) -> Result<Option<TrackerSample>, DriverError> {
        panic!("driver bug")
    }
}

#[test]
fn a_reading_thread_that_ends_is_a_disconnection() {
    let mut tracker = ThreadedTracker::spawn(Ends, Instant::now()).expect("spawns");
    let started = Instant::now();
    let error = loop {
        assert!(started.elapsed() < Duration::from_secs(10), "no error");
        match tracker.poll(0.0) {
            Ok(_) => std::thread::sleep(Duration::from_micros(200)),
            Err(e) => break e,
        }
    };
    assert!(matches!(error, DriverError::Disconnected { .. }), "{error}");
}
