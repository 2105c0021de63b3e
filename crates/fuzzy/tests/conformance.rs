//! fuzzylite conformance: every term class, norm, hedge, activation method and defuzzifier
//! on its own, plus random Mamdani, Larsen, Takagi–Sugeno and Tsukamoto engines, against
//! pyfuzzylite (fixtures from `tools/gen_fuzzy_conformance.py`).

use crate::common;

#[test]
fn every_feature_and_random_engines_agree_with_pyfuzzylite() {
    common::check(include_str!("fixtures/conformance.json"), 140, 0.0);
}

/// Replays a generated file (a tool, so ignored by default): `tools/gen_fuzzy_conformance.py
/// --seed N > f.json`, then `GAUNTLET_CONFORMANCE_JSON=f.json cargo test -p gauntlet-fuzzy
/// --test conformance -- --ignored`.
#[test]
#[ignore = "needs GAUNTLET_CONFORMANCE_JSON"]
fn replay_a_generated_file() {
    let path =
        std::env::var("GAUNTLET_CONFORMANCE_JSON").expect("GAUNTLET_CONFORMANCE_JSON names a file");
    common::check(&std::fs::read_to_string(&path).expect("readable"), 1, 0.0);
}
