//! Agreement with pyfuzzylite on inputs no fixture holds: a fresh random grid each run,
//! evaluated by `tools/fuzzy_reference.py` in the reference environment.
//!
//! Runs when `GAUNTLET_REFERENCE_PYTHON` names a Python with pyfuzzylite (`.ci/run` sets it
//! up with `tools/setup.sh`); without it the test says so and checks nothing.

use std::io::Write;
use std::process::{Command, Stdio};

use gauntlet_fuzzy::Engine;

use crate::common;

#[test]
fn random_grid_agrees_with_live_pyfuzzylite() {
    let Ok(python) = std::env::var("GAUNTLET_REFERENCE_PYTHON") else {
        eprintln!("GAUNTLET_REFERENCE_PYTHON not set: live pyfuzzylite comparison skipped");
        return;
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // A relative path is relative to the workspace root (where `.ci/run` sets it).
    let python = root.join(python);
    // A seed that changes every run, printed so a failure can be replayed.
    let seed = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(1);
    eprintln!("live pyfuzzylite grid seed {seed}");
    let mut state = seed | 1;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for (file, resolution) in [
        ("assets/fuzzy/seed000_joint_velocity.fll", 1000),
        ("assets/fuzzy/seed003_e_de.fll", 777),
        ("crates/fuzzy/tests/fixtures/mixed.fll", 1000),
    ] {
        let path = root.join(file);
        let mut engine = Engine::from_fll(&std::fs::read_to_string(&path).expect("exists"), file)
            .expect("loads");
        engine.set_resolution(resolution);
        let names: Vec<String> = engine.input_names().map(str::to_owned).collect();
        let rows: Vec<Vec<f64>> = (0..300)
            .map(|_| {
                engine
                    .inputs
                    .iter()
                    .map(|v| {
                        let span = v.range.1 - v.range.0;
                        v.range.0 - 0.2 * span + 1.4 * span * uniform()
                    })
                    .collect()
            })
            .collect();
        let mut csv = names.join(",") + "\n";
        for r in &rows {
            csv += &r
                .iter()
                .map(|x| format!("{x:?}"))
                .collect::<Vec<_>>()
                .join(",");
            csv += "\n";
        }
        let mut child = Command::new(&python)
            .arg(root.join("tools/fuzzy_reference.py"))
            .arg(&path)
            .arg("--resolution")
            .arg(resolution.to_string())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .expect("reference python starts");
        child
            .stdin
            .take()
            .expect("piped")
            .write_all(csv.as_bytes())
            .expect("write inputs");
        let out = child.wait_with_output().expect("reference finishes");
        assert!(out.status.success(), "reference failed");
        let text = String::from_utf8(out.stdout).expect("utf-8");
        let mut y = vec![0.0; engine.outputs.len()];
        for (k, (line, x)) in text.lines().skip(1).zip(&rows).enumerate() {
            let want: Vec<f64> = line
                .split(',')
                .skip(names.len())
                .map(|c| c.parse().expect("number"))
                .collect();
            engine.process(x, &mut y).expect("arity");
            for (a, b) in y.iter().zip(&want) {
                assert!(
                    (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-9,
                    "{file} row {k} {x:?}: {a} vs pyfuzzylite {b} (seed {seed})"
                );
            }
        }
        assert_eq!(text.lines().count(), rows.len() + 1);
    }
}

#[test]
fn fresh_random_engines_agree_with_live_pyfuzzylite() {
    let Ok(python) = std::env::var("GAUNTLET_REFERENCE_PYTHON") else {
        eprintln!("GAUNTLET_REFERENCE_PYTHON not set: live random engines skipped");
        return;
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let seed = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() % 1_000_000)
        .unwrap_or(1);
    eprintln!(
        "live random engines seed {seed} (replay: tools/gen_fuzzy_conformance.py --seed {seed})"
    );
    let out = Command::new(root.join(python))
        .arg(root.join("tools/gen_fuzzy_conformance.py"))
        .arg("--seed")
        .arg(seed.to_string())
        .output()
        .expect("reference python starts");
    assert!(
        out.status.success(),
        "generator failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    // Random engines occasionally draw an ill-conditioned combination (HamacherSum of two
    // memberships near 1 divides by 1 − ab ≈ 0 and turns numpy's one-ulp exp differences
    // into visible ones). Up to 1% of values may disagree here; they are printed. The
    // curated fixture test allows none.
    common::check(std::str::from_utf8(&out.stdout).expect("utf-8"), 20, 0.01);
}
