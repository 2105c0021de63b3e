//! The scenario registry walked: every registered scenario runs a short form through its kind,
//! records, replays bit for bit, inspects and reports; its `--fault` devices are exactly those
//! the registry (and so the help) names; a recording of an unknown kind is refused by name.

use std::collections::BTreeSet;

use gauntlet_runtime::replay::Recording;
use gauntlet_runtime::{Fault, Faults};
use gauntlet_scenarios::{self as scenarios, RunOptions, ScenarioFile};

/// `named`'s embedded file cut to `seconds` of simulated time.
fn short(named: &scenarios::Named, seconds: f64) -> ScenarioFile {
    let text = gauntlet_scenarios::config::with_values(
        named.file,
        named.name,
        &[("time_limit_s", seconds)],
    )
    .expect("a time limit");
    ScenarioFile {
        text,
        origin: format!("{} (short)", named.name),
        path: None,
    }
}

fn faults(specs: &[String]) -> Faults {
    Faults(
        specs
            .iter()
            .map(|s| Fault::parse(s).expect("a fault"))
            .collect(),
    )
}

#[test]
fn every_registered_scenario_runs_records_replays_inspects_and_reports() {
    let dir = std::env::temp_dir().join(format!("gauntlet-registry-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (kind, named) in scenarios::all() {
        let path = dir.join(format!("{}.mcap", named.name));
        // Every device the registry names takes a fault (after the run's end: it changes
        // nothing but is checked like any other).
        let specs: Vec<String> = named
            .streams
            .iter()
            .map(|d| format!("{d}:nan@1000"))
            .chain(named.arms.iter().map(|d| format!("{d}:disconnect@1000")))
            .collect();
        let opts = RunOptions {
            record: Some(path.clone()),
            faults: faults(&specs),
            ..RunOptions::default()
        };
        let ran = kind
            .run(&short(named, 1.0), opts, &mut ())
            .unwrap_or_else(|e| panic!("{}: {e:#}", named.name));
        assert!(ran.recording.is_some(), "{}", named.name);
        assert!(
            ran.text.contains(named.name),
            "{}: {}",
            named.name,
            ran.text
        );
        let json: serde_json::Value = serde_json::from_str(&ran.json).expect("JSON");
        assert_eq!(json["task_success"], ran.success, "{}", named.name);

        let rec = Recording::open(&path).expect("opens");
        let of = scenarios::kind_of(&rec).expect("a known kind");
        // Kinds are told apart by what their recordings say (they are unit structs: their
        // addresses may coincide).
        assert_eq!(of.recorded_as(), kind.recorded_as(), "{}", named.name);
        let r = of.replay(&rec).expect("replays");
        assert!(
            r.reproduced(),
            "{}: {} of {} commands, first difference {:?}",
            named.name,
            r.identical,
            r.commands,
            r.first_mismatch
        );
        let i = gauntlet_view::inspect::inspect(&rec).expect("inspects");
        assert!(!i.channels.is_empty(), "{}", named.name);
        let html = scenarios::report(&rec).expect("reports");
        assert!(
            html.contains(&format!("Gauntlet report: {}", named.name))
                && html.ends_with("</html>\n"),
            "{}",
            named.name
        );

        // A device the registry does not name is refused, and the refusal lists exactly the
        // devices it names.
        let opts = RunOptions {
            faults: faults(&["no-such-device:nan@1".into()]),
            ..RunOptions::default()
        };
        let err = format!(
            "{:#}",
            kind.run(&short(named, 0.1), opts, &mut ())
                .expect_err("an unknown device")
        );
        let listed = err
            .split("(it has ")
            .nth(1)
            .and_then(|s| s.split(')').next())
            .unwrap_or_else(|| panic!("{}: {err}", named.name));
        let accepted: BTreeSet<&str> = listed.split(", ").collect();
        let registered: BTreeSet<&str> = named
            .streams
            .iter()
            .chain(named.arms)
            .copied()
            .chain(["recording"])
            .collect();
        assert_eq!(accepted, registered, "{}", named.name);
    }
}

#[test]
fn a_recording_of_an_unknown_kind_is_refused_naming_it() {
    let path = std::env::temp_dir().join(format!("gauntlet-kind-{}.mcap", std::process::id()));
    let named = scenarios::default_scenario();
    let opts = RunOptions {
        record: Some(path.clone()),
        ..RunOptions::default()
    };
    scenarios::KINDS[0]
        .run(&short(named, 0.2), opts, &mut ())
        .expect("runs");
    let mut rec = Recording::open(&path).expect("opens");
    rec.contents
        .metadata
        .get_mut("gauntlet")
        .expect("metadata")
        .insert("scenario_kind".into(), "juggling".into());
    for err in [
        scenarios::replay(&rec).map(drop).expect_err("unknown"),
        scenarios::report(&rec).map(drop).expect_err("unknown"),
    ] {
        let e = format!("{err:#}");
        assert!(e.contains("`juggling`") && e.contains("dual-hand"), "{e}");
    }
}

#[test]
fn recordings_made_before_the_registry_replay_bit_for_bit() {
    let dir =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/before-the-registry");
    let mut kinds = Vec::new();
    for name in ["glove-fuzzy-ur3e", "dual-arm", "dual-hand", "arm-hand"] {
        let rec = Recording::open(&dir.join(format!("{name}.mcap"))).expect("a fixture");
        let kind = scenarios::kind_of(&rec).expect("a known kind");
        let r = kind.replay(&rec).expect("replays");
        assert!(r.commands >= 125, "{name}: {} commands", r.commands);
        assert!(
            r.reproduced(),
            "{name}: {} of {} commands, first difference {:?}",
            r.identical,
            r.commands,
            r.first_mismatch
        );
        kinds.push(kind);
    }
    // The three kinds there were then (a kind added since has its own recordings).
    let distinct: std::collections::BTreeSet<_> = kinds.iter().map(|k| k.recorded_as()).collect();
    assert_eq!(distinct.len(), 3, "{distinct:?}");
}
