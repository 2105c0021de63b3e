//! The FLL reader on arbitrary text: it must return an engine or an error with a line and
//! column — never panic — and whatever it accepts must evaluate and round-trip.
#![no_main]

use gauntlet_fuzzy::{Engine, FuzzyError};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Engine::from_fll(text, "fuzz.fll") {
        Ok(mut engine) => {
            let mut y = vec![0.0; engine.outputs.len()];
            for v in [-1.0e3, -1.0, -0.25, 0.0, 0.5, 1.0, 7.0, f64::NAN] {
                let x = vec![v; engine.inputs.len()];
                engine.process(&x, &mut y).expect("arity matches");
            }
            let written = engine.to_fll();
            let again = Engine::from_fll(&written, "written").expect("what we write reads back");
            assert!(again == engine, "round trip changed the engine:\n{written}");
        }
        Err(FuzzyError::Parse { line, column, .. }) => assert!(line >= 1 && column >= 1),
        Err(_) => {}
    }
});
