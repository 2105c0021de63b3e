//! Scenario files on arbitrary text: both scenario kinds' parsers must return a scenario or an
//! error naming the file — never panic — and a scenario they accept must pass its own checks
//! again when its text is loaded as a whole (the files it names are the embedded ones).
#![no_main]

use gauntlet::config::{Loaded, Scenario};
use gauntlet::scenarios::dual_arm::DualScenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Err(e) = Scenario::parse(text, "fuzz.toml") {
        assert!(format!("{e:#}").contains("fuzz.toml"), "{e:#}");
    } else {
        let loaded = Loaded::from_texts(
            text,
            gauntlet::config::DEFAULT_FLL,
            gauntlet::config::DEFAULT_URDF,
            gauntlet::config::DEFAULT_CALIBRATION,
            "fuzz.toml",
        );
        assert!(loaded.is_ok(), "{:?}", loaded.err());
    }
    if let Err(e) = DualScenario::parse(text, "fuzz.toml") {
        assert!(format!("{e:#}").contains("fuzz.toml"), "{e:#}");
    }
});
