//! fuzzylite conformance: every term class, norm, hedge, activation method and defuzzifier
//! on its own, plus random Mamdani, Larsen, Takagi–Sugeno and Tsukamoto engines, against
//! pyfuzzylite (fixtures from `tools/gen_fuzzy_conformance.py`).

mod common;

#[test]
fn every_feature_and_random_engines_agree_with_pyfuzzylite() {
    common::check(include_str!("fixtures/conformance.json"), 150);
}
