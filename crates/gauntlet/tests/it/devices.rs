//! `gauntlet devices`: the list, and a device streamed live — a CyberGlove double on a
//! pseudo-terminal, a UDP glove stream.

use crate::common;

use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::Duration;

use common::gauntlet;
use gauntlet_core::{GLOVE_CHANNELS, Hand};
use gauntlet_devices::cyberglove::GloveDouble;
use gauntlet_devices::udp::{GlovePacket, encode_glove};

#[test]
fn the_list_names_each_kind_of_device() {
    let (code, out, err) = gauntlet(&["devices"], "");
    assert_eq!(code, 0, "{err}");
    for what in ["serial ports", "spacenavd", "hidraw devices"] {
        assert!(out.contains(what), "{out}");
    }
}

#[test]
fn a_cyberglove_streams_its_readings_by_channel() {
    let double = GloveDouble::spawn(22, None).expect("pty");
    double.set_posture(&(1..=22).map(|i| i * 10).collect::<Vec<u8>>());
    let spec = format!("cyberglove:{}:left", double.path());
    let (code, out, err) = gauntlet(&["devices", "--stream", &spec, "--count", "3"], "");
    assert_eq!(code, 0, "{err}");
    let readings: Vec<&str> = out.lines().filter(|l| l.contains(" s  left")).collect();
    assert_eq!(readings.len(), 3, "{out}");
    // Index DIP is sensor 6 (the seventh byte: 70).
    assert!(readings[0].contains("index_dip=70"), "{}", readings[0]);
    assert!(err.contains("3 readings"), "{err}");
}

#[test]
fn a_udp_glove_streams_and_bad_specs_are_named() {
    let port = std::net::UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .expect("a free port")
        .port();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gauntlet"))
        .args([
            "devices",
            "--stream",
            &format!("udp-glove:127.0.0.1:{port}:left"),
            "--count",
            "2",
            "--seconds",
            "20",
        ])
        .stdout(Stdio::piped())
        .spawn()
        .expect("starts");
    let mut lines = BufReader::new(child.stdout.take().expect("piped")).lines();
    let first = lines.next().expect("a line").expect("text");
    assert!(
        first.starts_with("reading left glove udp://127.0.0.1:"),
        "{first}"
    );
    let tx = std::net::UdpSocket::bind("127.0.0.1:0").expect("sender");
    let mut b = Vec::new();
    for seq in 1..=2 {
        encode_glove(
            &GlovePacket {
                seq,
                sent_s: 0.0,
                hand: Hand::Left,
                channels: GLOVE_CHANNELS,
                values: [f64::from(seq); GLOVE_CHANNELS],
            },
            &mut b,
        );
        tx.send_to(&b, ("127.0.0.1", port)).expect("send");
        std::thread::sleep(Duration::from_millis(20));
    }
    let got: Vec<String> = lines.map_while(Result::ok).collect();
    assert!(child.wait().expect("exits").success());
    assert_eq!(got.len(), 2, "{got:?}");
    assert!(got[1].contains("thumb_spread=2"), "{got:?}");

    let (code, _, err) = gauntlet(&["devices", "--stream", "theremin:/dev/null"], "");
    assert_ne!(code, 0);
    assert!(err.contains("unknown device kind `theremin`"), "{err}");
    let (code, _, err) = gauntlet(
        &[
            "devices",
            "--stream",
            "cyberglove:/dev/ttyNONE",
            "--count",
            "1",
        ],
        "",
    );
    assert_ne!(code, 0);
    assert!(err.contains("/dev/ttyNONE"), "{err}");
}
