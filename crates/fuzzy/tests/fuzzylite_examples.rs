//! fuzzylite's own example engines (the 61 of `fuzzylite/examples/` that the pyfuzzylite wheel
//! ships, each with its `.fld` reference data) load and agree with their reference data.
//!
//! The examples are read from the reference environment (`tools/setup.sh` installs the
//! wheel; `.ci/run` sets `GAUNTLET_REFERENCE_PYTHON`), not copied here: fuzzylite is GPL-3.0
//! or proprietary, Gauntlet Apache-2.0. Without it the test says so and checks nothing.
//!
//! The `.fld` files print every value with 9 decimals, inputs included, so a row is evaluated
//! at inputs up to 5·10⁻¹⁰ from the ones fuzzylite used. A value agrees when it is within
//! `ABS` of the reference, or within what the rounding of the inputs can explain: the
//! output's change to the neighbouring rows times 10⁻⁶ (5·10⁻¹⁰ of input rounding over a grid
//! step of at least 10⁻³ of the range, with margin).

use std::path::{Path, PathBuf};
use std::process::Command;

use gauntlet_fuzzy::Engine;

/// Half the last printed decimal, plus a little for the reference's own rounding.
const ABS: f64 = 1e-8;

/// Examples whose `.fld` an older fuzzylite wrote and that fuzzylite 8 itself no longer
/// reproduces: (file, tolerance, why).
const OLDER: [(&str, f64, &str); 1] = [(
    "terms/discrete.fll",
    1e-4,
    "fuzzylite 8 (pyfuzzylite 8.0.6) differs from this .fld by up to 7.6e-5 (row 111), \
     Gauntlet by the same: Discrete changed to numpy's interp after the file was written",
)];

fn examples_dir() -> Option<PathBuf> {
    if let Ok(dir) = std::env::var("GAUNTLET_FUZZYLITE_EXAMPLES") {
        return Some(PathBuf::from(dir));
    }
    let python = std::env::var("GAUNTLET_REFERENCE_PYTHON").ok()?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = Command::new(root.join(python))
        .args([
            "-c",
            "import fuzzylite, os; print(os.path.join(os.path.dirname(fuzzylite.__file__), 'examples'))",
        ])
        .output()
        .expect("the reference python runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    Some(PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
}

fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("readable")
        .map(|e| e.expect("entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files(&p, out);
        } else if p.extension().is_some_and(|e| e == "fll") {
            out.push(p);
        }
    }
}

fn parse(v: &str) -> f64 {
    v.parse().unwrap_or(f64::NAN)
}

#[test]
fn every_fuzzylite_example_agrees_with_its_reference_data() {
    let Some(dir) = examples_dir() else {
        eprintln!("GAUNTLET_REFERENCE_PYTHON not set: fuzzylite examples not checked");
        return;
    };
    let mut flls = Vec::new();
    files(&dir, &mut flls);
    assert_eq!(
        flls.len(),
        61,
        "pyfuzzylite 8 ships 61 examples in {}",
        dir.display()
    );
    let mut failures = Vec::new();
    let (mut values, mut worst) = (0usize, (0.0_f64, String::new()));
    for fll in &flls {
        let name = fll.strip_prefix(&dir).unwrap_or(fll).display().to_string();
        let text = std::fs::read_to_string(fll).expect("readable");
        let mut engine = match Engine::from_fll(&text, &name) {
            Ok(e) => e,
            Err(e) => {
                failures.push(format!("{name}: does not load: {e}"));
                continue;
            }
        };
        match Engine::from_fll(&engine.to_fll(), "written") {
            Ok(again) if again == engine => {}
            Ok(_) => failures.push(format!("{name}: FLL round trip changed the engine")),
            Err(e) => failures.push(format!("{name}: what we write does not load: {e}")),
        }
        let fld = std::fs::read_to_string(fll.with_extension("fld")).expect("has a .fld");
        let mut lines = fld.lines();
        let header: Vec<&str> = lines.next().unwrap_or("").split_whitespace().collect();
        let (ni, no) = (engine.inputs.len(), engine.outputs.len());
        let names: Vec<String> = engine
            .input_names()
            .chain(engine.output_names())
            .map(str::to_owned)
            .collect();
        assert_eq!(header, names, "{name}: .fld columns");
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split_whitespace().map(parse).collect())
            .collect();
        let mut y = vec![0.0; no];
        let mut ours = Vec::with_capacity(rows.len());
        for r in &rows {
            engine.process(&r[..ni], &mut y).expect("arity");
            ours.push(y.clone());
        }
        let mut bad = 0;
        for (k, (r, got)) in rows.iter().zip(&ours).enumerate() {
            for j in 0..no {
                let (a, b) = (got[j], r[ni + j]);
                values += 1;
                if (a.is_nan() && b.is_nan()) || a == b {
                    continue;
                }
                let err = (a - b).abs();
                // The output's change to the neighbouring rows bounds what 5e-10 of input
                // rounding can do (the grid step is ≥ 1e-3 of the range).
                let slope = [k.wrapping_sub(1), k + 1]
                    .iter()
                    .filter_map(|&m| rows.get(m))
                    .map(|n| (n[ni + j] - b).abs())
                    .filter(|d| d.is_finite())
                    .fold(0.0, f64::max);
                let older = OLDER.iter().find(|o| o.0 == name).map_or(0.0, |o| o.1);
                let allowed = (ABS + slope * 1e-6).max(older);
                if err.is_nan() || err > allowed {
                    bad += 1;
                    if bad <= 3 {
                        failures.push(format!(
                            "{name} row {k} {:?} `{}`: {a} vs fuzzylite {b}",
                            &r[..ni],
                            names[ni + j]
                        ));
                    }
                } else if err > worst.0 && older == 0.0 {
                    worst = (err, format!("{name} row {k} `{}`", names[ni + j]));
                }
            }
        }
        if bad > 3 {
            failures.push(format!("{name}: {bad} values disagree in all"));
        }
    }
    assert!(
        failures.is_empty(),
        "{} disagreements:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!(
        "{} examples, {values} values agree with their .fld; largest difference outside `OLDER` {:.1e} ({})",
        flls.len(),
        worst.0,
        worst.1
    );
}
