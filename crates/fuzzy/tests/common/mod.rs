//! Comparison of the engine with pyfuzzylite outputs, shared by the fixture and live tests.

use gauntlet_fuzzy::{Defuzzifier, Engine};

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

/// Check every case; panics with the disagreements.
pub fn check(json: &str, min_cases: usize) {
    let f: Fixtures = serde_json::from_str(json).expect("parses");
    assert!(f.cases.len() >= min_cases, "only {} cases", f.cases.len());
    let mut failures = Vec::new();
    let (mut values, mut tie_flips) = (0usize, Vec::new());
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
                // numpy's vectorised exp can differ from libm's by one ulp. Bisector and the
                // maximum defuzzifiers decide by exact equality of samples, so that ulp can move
                // their answer to a nearby sample. Such flips are allowed within 2% of the
                // range, counted and printed, and bounded to 1 in 1000 values.
                let out = &engine.outputs[j];
                let dx = out
                    .defuzzifier
                    .and_then(|d| d.resolution())
                    .map(|_| (out.range.1 - out.range.0) / 100.0);
                let tie_sensitive = matches!(
                    out.defuzzifier,
                    Some(
                        Defuzzifier::Bisector { .. }
                            | Defuzzifier::LargestOfMaximum { .. }
                            | Defuzzifier::MeanOfMaximum { .. }
                            | Defuzzifier::SmallestOfMaximum { .. }
                    )
                );
                match dx {
                    Some(window) if tie_sensitive && (a - b).abs() <= 2.0 * window => {
                        tie_flips.push(what)
                    }
                    _ => failures.push(what),
                }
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
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures[..failures.len().min(40)].join("\n")
    );
    eprintln!(
        "{values} values compared; {} tie flips within 2% of the range:\n{}",
        tie_flips.len(),
        tie_flips.join("\n")
    );
    assert!(
        tie_flips.len() * 1000 <= values,
        "too many tie flips: {}",
        tie_flips.len()
    );
}
