use super::operator::SELECT;
use super::*;
use gauntlet_runtime::Faults;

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

#[test]
fn button_4_selects_the_next_preshape_and_buttons_2_and_3_take_the_selected_one() {
    let s = ArmHandScenario::parse(ARM_HAND_SCENARIO, "embedded").expect("parses");
    let mut a = assemble(&s, 1, &Faults::default(), None).expect("assembles");
    let names: Vec<String> = a.preshapes.iter().map(|p| p.name.clone()).collect();
    assert_eq!(names, gauntlet_hands::SEED001_PRESHAPES);
    // The run starts with the scenario's `hand.preshape` selected.
    assert_eq!(a.preshape().name, "cylinder-power");
    let press = |a: &mut ArmHand, t: f64, k: usize| {
        let mut b = [false; BUTTONS];
        b[k] = true;
        a.on_buttons(t, b);
        a.on_buttons(t + 0.1, [false; BUTTONS]);
    };
    // Under full teleoperation too (selecting moves nothing), and it wraps round.
    assert_eq!(a.control.mode(), Mode::Teleoperation);
    press(&mut a, 0.0, SELECT);
    assert_eq!(a.preshape().name, "side-opposition");
    press(&mut a, 0.2, SELECT);
    assert_eq!(a.preshape().name, "large-precision");
    press(&mut a, 0.4, SELECT);
    assert_eq!(a.preshape().name, "small-precision");
    assert_eq!(a.counts.presses[SELECT], 3);
    assert_eq!(
        a.results.last().map(|r| r.3.as_str()),
        Some("selected \"small-precision\"")
    );
    // Button 1 (autonomous), button 2: the hand goes to the selected preshape, not the file's.
    press(&mut a, 0.6, 0);
    press(&mut a, 0.8, 1);
    assert_eq!(
        a.control.selected().map(|p| p.name.as_str()),
        Some("small-precision")
    );
    press(&mut a, 1.0, 2);
    assert_eq!(a.control.mode(), Mode::Grasp);
    assert_eq!(
        a.control.selected().map(|p| p.name.as_str()),
        Some("small-precision")
    );
}
