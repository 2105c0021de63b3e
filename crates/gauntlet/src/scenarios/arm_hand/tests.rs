use super::*;

#[test]
fn the_embedded_scenario_parses_and_unknown_keys_are_refused_by_name() {
    ArmHandScenario::parse(ARM_HAND_SCENARIO, "embedded").expect("parses");
    let text = ARM_HAND_SCENARIO.replace("[glove]\n", "[glove]\nrate_hz_typo = 3\n");
    let e = format!("{:#}", ArmHandScenario::parse(&text, "x.toml").unwrap_err());
    assert!(e.contains("rate_hz_typo") && e.contains("x.toml"), "{e}");
    let text = ARM_HAND_SCENARIO.replace("preshape = \"cylinder-power\"", "preshape = \"fist\"");
    let e = format!("{:#}", ArmHandScenario::parse(&text, "x.toml").unwrap_err());
    assert!(e.contains("fist") && e.contains("sphere-power"), "{e}");
    let text =
        ARM_HAND_SCENARIO.replace("mapping = \"seed001-hit-dlr\"", "mapping = \"seed002-sah\"");
    let e = format!("{:#}", ArmHandScenario::parse(&text, "x.toml").unwrap_err());
    assert!(e.contains("hand.mapping"), "{e}");
}
