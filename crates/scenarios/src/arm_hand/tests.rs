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
    let mut a = assemble(&s, 1, &Faults::default(), &Default::default()).expect("assembles");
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

#[test]
fn the_guard_sees_the_drawer_tray_where_it_is_as_pinocchio_and_coal_do() {
    // tools/gen_tray_fixtures.py: the TX60's collision cylinders placed by Pinocchio, the tray's
    // boxes by the drawer's own numbers, the nearest pair and its distance by coal (hpp-fcl).
    let fixture: serde_json::Value = serde_json::from_str(include_str!(
        "../../tests/fixtures/tray_clearance_coal.json"
    ))
    .expect("fixture");
    let s = ArmHandScenario::parse(ARM_HAND_DRAWER_SCENARIO, "embedded").expect("parses");
    let mut a = assemble(&s, 1, &Faults::default(), &Default::default()).expect("assembles");
    assert_eq!(a.tray.parts.len(), 7);
    let samples = fixture["samples"].as_array().expect("samples");
    assert!(samples.len() >= 50);
    let f = |v: &serde_json::Value| v.as_f64().expect("a number");
    let mut touching = 0;
    for (k, sample) in samples.iter().enumerate() {
        let q: Vec<f64> = sample["q"].as_array().expect("q").iter().map(f).collect();
        let t: Vec<f64> = sample["tray"]
            .as_array()
            .expect("tray")
            .iter()
            .map(f)
            .collect();
        let tray = Isometry3::translation(t[0], t[1], t[2]);
        let checker = a.guard.checker_mut();
        for &i in &a.tray.parts {
            assert!(checker.move_body(i, tray));
        }
        let c = checker
            .clearance_to(&[&q], 0, &a.tray.parts)
            .expect("a nearest pair");
        let want = f(&sample["distance"]);
        assert!(
            (c.distance - want).abs() < 1e-4,
            "sample {k}: {} mm against coal's {} mm",
            c.distance * 1e3,
            want * 1e3
        );
        if want > 1e-3 {
            // The same pair (two pairs may tie when touching).
            let (link, part) = (checker.body_name(c.a), checker.body_name(c.b));
            let expected = format!("arm/{}", sample["link"].as_str().expect("link"));
            assert_eq!(
                (link, part),
                (expected.as_str(), sample["part"].as_str().expect("part")),
                "sample {k}"
            );
        } else {
            touching += 1;
            // Touching is what the guard refuses: the configuration collides with the tray.
            assert!(checker.check(&[&q]).is_some(), "sample {k}");
        }
    }
    assert!(touching > 0, "no sample touches the tray");
}
