//! Any text as a fuzzylite `Function` formula: parsed or refused, evaluated without a panic.
#![no_main]

use gauntlet_fuzzy::{Formula, Vars};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(mut f) = Formula::parse(text) {
        let _ = f.evaluate(0.5, Vars::default());
        if f.resolve(&["a", "b"], &["c"]).is_ok() {
            let _ = f.evaluate(0.5, Vars { inputs: &[1.0, 2.0], outputs: &[3.0] });
        }
    }
});
