//! Glove calibration files on arbitrary text: a calibration or an error — never a panic — and
//! a calibration that loads normalises any raw sample, NaN included, without panicking.
#![no_main]

use gauntlet_core::GLOVE_CHANNELS;
use gauntlet_core::Hand;
use gauntlet_signal::Calibration;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(c) = Calibration::from_toml(text, "fuzz.toml") {
        for v in [-1.0e9, 0.0, 511.0, 1023.0, 1.0e9, f64::NAN, f64::INFINITY] {
            let mut out = [0.0; GLOVE_CHANNELS];
            for hand in [Hand::Left, Hand::Right] {
                c.hand(hand).normalise(&[v; GLOVE_CHANNELS], &mut out);
            }
        }
    }
});
