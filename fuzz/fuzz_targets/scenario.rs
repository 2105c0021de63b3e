//! Scenario files on arbitrary text: both scenario kinds' parsers must return a scenario or an
//! error naming the file — never panic — and a scenario they accept must load as a whole (the
//! files it names are the embedded ones), assemble or refuse with an error, and run its first
//! control steps without a panic, however extreme its values.
#![no_main]

use gauntlet::config::{Loaded, Scenario};
use gauntlet::scenarios::dual_arm::{self, DualScenario};
use gauntlet::scenarios::glove_fuzzy_ur3e::assemble;
use gauntlet_core::NullTap;
use gauntlet_mapping::Piecewise;
use gauntlet_runtime::Scenario as Scenario_;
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
        let loaded = loaded.expect("an accepted scenario loads");
        let controller = Piecewise;
        if let Ok(mut a) = assemble(&loaded, controller, 1) {
            for k in 0..20 {
                let t = k as f64 * a.dt;
                Scenario_::world(&mut a, t, &mut NullTap);
                let _ = Scenario_::control(&mut a, t, &mut NullTap);
                Scenario_::physics(&mut a, t, &mut NullTap);
            }
        }
    }
    match DualScenario::parse(text, "fuzz.toml") {
        Err(e) => assert!(format!("{e:#}").contains("fuzz.toml"), "{e:#}"),
        Ok(s) => {
            if let Ok(mut a) = dual_arm::assemble(&s, 1) {
                let dt = 1.0 / s.control.rate_hz;
                for k in 0..20 {
                    let t = k as f64 * dt;
                    Scenario_::world(&mut a, t, &mut NullTap);
                    let _ = Scenario_::control(&mut a, t, &mut NullTap);
                    Scenario_::physics(&mut a, t, &mut NullTap);
                }
            }
        }
    }
});
