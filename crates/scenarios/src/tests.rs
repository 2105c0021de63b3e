//! The registry: names, files and devices, read from one list.

use std::collections::BTreeSet;
use std::path::Path;

use super::*;

#[test]
fn names_and_recorded_kinds_are_unique_and_the_default_is_seed_000() {
    let names: Vec<&str> = all().map(|(_, n)| n.name).collect();
    let unique: BTreeSet<&str> = names.iter().copied().collect();
    assert_eq!(names.len(), unique.len(), "{names:?}");
    let kinds: Vec<&str> = KINDS
        .iter()
        .flat_map(|k| k.recorded_as())
        .copied()
        .collect();
    let unique_kinds: BTreeSet<&str> = kinds.iter().copied().collect();
    assert_eq!(kinds.len(), unique_kinds.len(), "{kinds:?}");
    assert_eq!(default_scenario().name, glove_fuzzy_ur3e::NAME);
    // Recordings from before kinds were named are seed 000's.
    assert!(KINDS[0].recorded_as().contains(&KIND_OF_UNNAMED));
    assert!(named("no-such-scenario").is_err());
    for n in &names {
        assert_eq!(named(n).expect("registered").1.name, *n);
    }
}

#[test]
fn every_shipped_scenario_file_is_one_kinds_and_every_named_file_is_shipped() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios");
    let mut shipped = Vec::new();
    for entry in std::fs::read_dir(dir).expect("scenarios folder") {
        let path = entry.expect("entry").path();
        if path.extension().is_some_and(|e| e == "toml") {
            let text = std::fs::read_to_string(&path).expect("readable");
            let origin = path.display().to_string();
            // Unknown keys are refused, so a file parses as its own kind only.
            let kinds: Vec<_> = KINDS
                .iter()
                .filter(|k| k.check(&text, &origin).is_ok())
                .collect();
            assert_eq!(
                kinds.len(),
                1,
                "{origin}: parses as {} kinds: {:#}",
                kinds.len(),
                KINDS
                    .iter()
                    .filter_map(|k| k.check(&text, &origin).err())
                    .map(|e| format!("{e:#}"))
                    .collect::<Vec<_>>()
                    .join("; ")
            );
            shipped.push(text);
        }
    }
    for (kind, n) in all() {
        assert!(shipped.iter().any(|t| t == n.file), "{}", n.name);
        kind.check(n.file, n.name)
            .unwrap_or_else(|e| panic!("{}: {e:#}", n.name));
    }
    assert!(crate::config::Loaded::embedded().is_ok());
}

#[test]
fn the_fault_help_names_every_device_of_every_scenario() {
    let help = fault_devices_help();
    for (_, n) in all() {
        assert!(help.contains(n.name), "{help}");
        for d in n.streams.iter().chain(n.arms) {
            assert!(help.contains(&format!("`{d}`")), "{d}: {help}");
        }
    }
    assert!(help.contains("`recording`"));
}
