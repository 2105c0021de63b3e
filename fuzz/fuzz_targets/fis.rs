//! The MATLAB FIS reader on arbitrary text: an engine or an error with a line and column,
//! never a panic; what it accepts evaluates, and FIS it can write reads back.
#![no_main]

use gauntlet_fuzzy::{Engine, FuzzyError};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Engine::from_fis(text, "fuzz.fis") {
        Ok(mut engine) => {
            let mut y = vec![0.0; engine.outputs.len()];
            for v in [-1.0e3, -1.0, 0.0, 0.5, 3.0, f64::NAN] {
                let x = vec![v; engine.inputs.len()];
                engine.process(&x, &mut y).expect("arity matches");
            }
            if let Ok(written) = engine.to_fis() {
                let again = Engine::from_fis(&written, "written").expect("what we write reads back");
                assert!(again == engine, "round trip changed the engine:\n{written}");
            }
        }
        Err(FuzzyError::Parse { line, column, .. }) => assert!(line >= 1 && column >= 1),
        Err(_) => {}
    }
});
