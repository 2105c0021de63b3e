//! The UDP glove and tracker over real loopback sockets: loss, duplicates, reordering, junk.

use std::net::UdpSocket;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use gauntlet_core::{GLOVE_CHANNELS, Hand};
use gauntlet_devices::udp::{
    GlovePacket, TrackerPacket, UdpGlove, UdpTracker, encode_glove, encode_tracker,
};
use gauntlet_runtime::Device;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

fn glove(seq: u32, hand: Hand) -> Vec<u8> {
    let mut b = Vec::new();
    let values: [f64; GLOVE_CHANNELS] = std::array::from_fn(|i| f64::from(seq) + i as f64);
    encode_glove(
        &GlovePacket {
            seq,
            sent_s: f64::from(seq) / 90.0,
            hand,
            channels: GLOVE_CHANNELS,
            values,
        },
        &mut b,
    );
    b
}

/// Everything the device delivers until it has been quiet for 200 ms.
fn drain<D: Device>(d: &mut D) -> Vec<D::Sample> {
    let mut out = Vec::new();
    let mut quiet = Instant::now();
    while quiet.elapsed() < Duration::from_millis(200) {
        if let Some(s) = d.read(&|| 0.0).expect("reads") {
            out.push(s);
            quiet = Instant::now();
        }
    }
    out
}

#[test]
fn only_fresh_glove_samples_pass_and_the_rest_is_counted() {
    let mut rx = UdpGlove::bind("127.0.0.1:0", Hand::Right, 5.0).expect("bind");
    let to = rx.local_addr().expect("addr");
    let tx = UdpSocket::bind("127.0.0.1:0").expect("sender");
    // 1, 2, 2 (duplicate), 5 (3 and 4 lost), 4 (late), junk, the left hand's, 6.
    for seq in [1, 2, 2, 5, 4] {
        tx.send_to(&glove(seq, Hand::Right), to).expect("send");
    }
    tx.send_to(b"GLV1 not really", to).expect("send");
    tx.send_to(&glove(9, Hand::Left), to).expect("send");
    tx.send_to(&glove(6, Hand::Right), to).expect("send");
    let got: Vec<f64> = drain(&mut rx).iter().map(|s| s.raw[0]).collect();
    assert_eq!(got, [1.0, 2.0, 5.0, 6.0]);
    let s = rx.stats();
    assert_eq!(s.lost.load(Ordering::Relaxed), 2);
    assert_eq!(s.duplicates.load(Ordering::Relaxed), 1);
    assert_eq!(s.reordered.load(Ordering::Relaxed), 1);
    assert_eq!(s.malformed.load(Ordering::Relaxed), 2);
    let last = s
        .last_error
        .lock()
        .expect("lock")
        .clone()
        .expect("an error");
    assert!(last.contains("hand"), "{last}");
    // A second sender is not mixed in.
    let other = UdpSocket::bind("127.0.0.1:0").expect("other");
    other.send_to(&glove(100, Hand::Right), to).expect("send");
    assert!(drain(&mut rx).is_empty());
    assert_eq!(s.foreign.load(Ordering::Relaxed), 1);
}

#[test]
fn a_silent_sender_is_reported_gone_and_named() {
    let mut rx = UdpGlove::bind("127.0.0.1:0", Hand::Left, 0.5).expect("bind");
    let to = rx.local_addr().expect("addr");
    // Not heard yet: no error however long it is quiet.
    for _ in 0..6 {
        assert!(rx.read(&|| 0.0).expect("waiting").is_none());
    }
    let tx = UdpSocket::bind("127.0.0.1:0").expect("sender");
    tx.send_to(&glove(1, Hand::Left), to).expect("send");
    assert!(drain(&mut rx).len() == 1);
    let deadline = Instant::now() + Duration::from_secs(2);
    let err = loop {
        match rx.read(&|| 0.0) {
            Err(e) => break e,
            Ok(_) if Instant::now() < deadline => {}
            Ok(_) => panic!("silence not reported"),
        }
    };
    assert!(err.to_string().contains(&to.to_string()), "{err}");
}

#[test]
fn tracker_poses_and_the_clutch_arrive() {
    let mut rx = UdpTracker::bind("127.0.0.1:0", 5.0).expect("bind");
    let to = rx.local_addr().expect("addr");
    let tx = UdpSocket::bind("127.0.0.1:0").expect("sender");
    let mut b = Vec::new();
    for seq in [3u32, 1, 4] {
        encode_tracker(
            &TrackerPacket {
                seq,
                sent_s: 0.0,
                id: 0,
                clutch: seq == 4,
                pose: Isometry3::from_parts(
                    Translation3::new(f64::from(seq), 0.0, 0.0),
                    UnitQuaternion::identity(),
                ),
            },
            &mut b,
        );
        tx.send_to(&b, to).expect("send");
    }
    let got = drain(&mut rx);
    let xs: Vec<(f64, bool)> = got
        .iter()
        .map(|s| (s.pose.translation.vector.x, s.clutch))
        .collect();
    assert_eq!(xs, [(3.0, false), (4.0, true)]);
    assert_eq!(rx.stats().reordered.load(Ordering::Relaxed), 1);
}
