//! Comparison of the engine with pyfuzzylite outputs, shared by the fixture and live tests.

use gauntlet_fuzzy::Engine;

/// A number, or "nan" / "inf" / "-inf" (JSON has none of those).
#[derive(serde::Deserialize)]
#[serde(untagged)]
enum Num {
    Finite(f64),
    Special(String),
}

impl Num {
    fn value(&self) -> f64 {
        match self {
            Num::Finite(x) => *x,
            Num::Special(s) => s.parse().unwrap_or(f64::NAN),
        }
    }
}

#[derive(serde::Deserialize)]
pub struct Case {
    fll: String,
    inputs: Vec<Vec<f64>>,
    outputs: Vec<Vec<Num>>,
}

#[derive(serde::Deserialize)]
pub struct Fixtures {
    cases: Vec<Case>,
}

/// Check every case; panics with the disagreements when more than `allowed` (a fraction of
/// the values compared) disagree, and prints any that do.
pub fn check(json: &str, min_cases: usize, allowed: f64) {
    let f: Fixtures = serde_json::from_str(json).expect("parses");
    assert!(f.cases.len() >= min_cases, "only {} cases", f.cases.len());
    let mut failures = Vec::new();
    let mut values = 0usize;
    for case in &f.cases {
        let name = case.fll.lines().next().unwrap_or("?").to_owned();
        let mut engine = match Engine::from_fll(&case.fll, &name) {
            Ok(e) => e,
            Err(e) => {
                failures.push(format!("{name}: does not load: {e}"));
                continue;
            }
        };
        let mut y = vec![0.0; engine.outputs.len()];
        for (k, (x, want)) in case.inputs.iter().zip(&case.outputs).enumerate() {
            engine.process(x, &mut y).expect("arity");
            for (j, (a, b)) in y.iter().zip(want).enumerate() {
                let b = &b.value();
                values += 1;
                let ok = (a.is_nan() && b.is_nan())
                    || a == b
                    || (a - b).abs() <= 1e-9 * b.abs().max(1.0);
                if ok {
                    continue;
                }
                let what = format!("{name} row {k} {x:?} output {j}: {a} vs pyfuzzylite {b}");
                // Rows where one ulp could flip an exact comparison are left out by the
                // generator (see `ambiguous` there), so everything here is compared strictly.
                failures.push(what);
            }
        }
        // Round trip: what we write reads back to the same engine.
        let again = Engine::from_fll(&engine.to_fll(), "written")
            .map_err(|e| format!("{name}: {e}\n{}", engine.to_fll()));
        match again {
            Ok(b) if b == engine => {}
            Ok(_) => failures.push(format!("{name}: FLL round trip changed the engine")),
            Err(e) => failures.push(e),
        }
    }
    if !failures.is_empty() {
        eprintln!(
            "{} of {values} values disagree:\n{}",
            failures.len(),
            failures.join("\n")
        );
    }
    assert!(
        failures.len() as f64 <= allowed * values as f64,
        "{} disagreements:\n{}",
        failures.len(),
        failures[..failures.len().min(40)].join("\n")
    );
    eprintln!("{values} values agree with pyfuzzylite to 1e-9");
}
