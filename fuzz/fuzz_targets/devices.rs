//! Any bytes into every operator-device parser: the CyberGlove stream parser (every format,
//! both record kinds), GLV1/TRK1 datagrams, spacenavd events and hidraw reports. None may
//! panic; whatever parses must be what an encoder would send back.
#![no_main]

use gauntlet_devices::cyberglove::{Event, Format, StreamParser};
use gauntlet_devices::spacemouse::{EVENT_LEN, HidLayout, PuckState, encode_event, parse_event};
use gauntlet_devices::udp::{encode_glove, encode_tracker, parse_glove, parse_tracker};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for sensors in [18, 22] {
        for (timestamp, status) in [(false, false), (true, true), (false, true)] {
            let format = Format { sensors, timestamp, status };
            for start in [b'S', b'G'] {
                let mut p = StreamParser::new(format, start);
                for &b in data {
                    if let Some(Event::Record(r)) = p.push(b) {
                        assert_eq!(r.sensors().len(), sensors);
                        assert!(r.sensors().iter().all(|&s| (1..=254).contains(&s)));
                        // What parsed re-encodes to bytes that parse to the same record.
                        let mut again = Vec::new();
                        r.encode(start, format, &mut again);
                        let mut q = StreamParser::new(format, start);
                        let back: Vec<_> = again.iter().filter_map(|&b| q.push(b)).collect();
                        assert_eq!(back, vec![Event::Record(r)]);
                    }
                }
            }
        }
    }
    let mut out = Vec::new();
    if let Ok(g) = parse_glove(data) {
        encode_glove(&g, &mut out);
        assert_eq!(parse_glove(&out), Ok(g));
    }
    if let Ok(t) = parse_tracker(data) {
        encode_tracker(&t, &mut out);
        assert!(parse_tracker(&out).is_ok());
    }
    for chunk in data.chunks_exact(EVENT_LEN) {
        let bytes: &[u8; EVENT_LEN] = chunk.try_into().expect("exact chunk");
        if let Ok(e) = parse_event(bytes) {
            assert_eq!(parse_event(&encode_event(&e)), Ok(e));
        }
    }
    for layout in [HidLayout::default(), HidLayout { six_axis_report1: true, button_bytes: 4 }] {
        let mut s = PuckState::default();
        let _ = s.apply_reports(layout, data);
        assert!(s.axes.iter().all(|a| a.abs() <= 32768.0));
    }
});
