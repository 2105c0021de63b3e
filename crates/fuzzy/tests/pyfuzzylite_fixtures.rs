//! The engine against pyfuzzylite on the same FLL files (fixtures from
//! `tools/gen_fuzzy_fixtures.py`), plus exact-centroid and round-trip checks.

use gauntlet_fuzzy::Engine;

#[derive(serde::Deserialize)]
struct Case {
    file: String,
    resolution: usize,
    inputs: Vec<Vec<f64>>,
    outputs: Vec<Vec<f64>>,
}

#[derive(serde::Deserialize)]
struct Fixtures {
    cases: Vec<Case>,
}

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn load(file: &str) -> Engine {
    let path = root().join(file);
    let text = std::fs::read_to_string(&path).expect("fixture FLL exists");
    Engine::from_fll(&text, file).expect("fixture FLL loads")
}

fn same(a: f64, b: f64, tol: f64) -> bool {
    (a.is_nan() && b.is_nan()) || (a - b).abs() <= tol
}

#[test]
fn sampled_centroid_agrees_with_pyfuzzylite_to_1e9() {
    let f: Fixtures =
        serde_json::from_str(include_str!("fixtures/pyfuzzylite.json")).expect("parses");
    assert!(f.cases.len() >= 9);
    for case in &f.cases {
        let mut engine = load(&case.file);
        engine.set_resolution(case.resolution);
        let mut y = vec![0.0; engine.outputs.len()];
        for (k, (x, want)) in case.inputs.iter().zip(&case.outputs).enumerate() {
            engine.process(x, &mut y).expect("arity matches");
            for (j, (a, b)) in y.iter().zip(want).enumerate() {
                assert!(
                    same(*a, *b, 1e-9),
                    "{} @ {} row {k} {x:?} output {j}: {a} vs pyfuzzylite {b}",
                    case.file,
                    case.resolution
                );
            }
        }
    }
}

#[test]
fn exact_centroid_is_the_limit_of_the_sampled_one() {
    for file in [
        "assets/fuzzy/seed000_joint_velocity.fll",
        "assets/fuzzy/seed003_e_de.fll",
    ] {
        let mut exact = load(file);
        exact
            .set_exact()
            .expect("seed controllers are piecewise linear");
        let mut fine = load(file);
        fine.set_resolution(100_000);
        let (mut ye, mut yf) = ([0.0], [0.0]);
        for i in 0..=10 {
            for j in 0..=10 {
                let x = [-1.0 + i as f64 / 5.0, -1.0 + j as f64 / 5.0 + 0.0123];
                exact.process(&x, &mut ye).expect("arity");
                fine.process(&x, &mut yf).expect("arity");
                // Midpoint-rule error at 100k samples is O(1e-9) here.
                assert!(
                    (ye[0] - yf[0]).abs() < 1e-8,
                    "{file} {x:?}: exact {} sampled {}",
                    ye[0],
                    yf[0]
                );
            }
        }
    }
}

#[test]
fn exact_centroid_of_one_clipped_triangle_matches_closed_form() {
    // Only NB fires fully at (right_x = VL, left_ring = VS): the right half of a triangle
    // peaking at -1 over [-1, -0.5]; its centroid is -1 + 0.5/3.
    let mut e = load("assets/fuzzy/seed000_joint_velocity.fll");
    e.set_exact().expect("piecewise linear");
    let mut y = [0.0];
    e.process(&[-1.0, 1.0], &mut y).expect("arity");
    assert!((y[0] - (-1.0 + 0.5 / 3.0)).abs() < 1e-14, "{}", y[0]);
}

#[test]
fn fll_round_trip_preserves_meaning() {
    for file in [
        "assets/fuzzy/seed000_joint_velocity.fll",
        "assets/fuzzy/seed003_e_de.fll",
        "crates/fuzzy/tests/fixtures/mixed.fll",
    ] {
        let a = load(file);
        let text = a.to_fll();
        let b =
            Engine::from_fll(&text, "written").unwrap_or_else(|e| panic!("{file}: {e}\n{text}"));
        assert_eq!(a, b, "{file}");
        assert_eq!(text, b.to_fll());
    }
}

#[test]
fn exact_bisector_is_the_limit_of_the_sampled_one() {
    for file in [
        "assets/fuzzy/seed000_joint_velocity.fll",
        "assets/fuzzy/seed003_e_de.fll",
    ] {
        let text = std::fs::read_to_string(root().join(file))
            .expect("exists")
            .replace("Centroid 1000", "Bisector 1000");
        let mut exact = Engine::from_fll(&text, file).expect("loads");
        exact.set_exact().expect("piecewise linear");
        let mut fine = Engine::from_fll(&text, file).expect("loads");
        fine.set_resolution(20_000);
        let (mut ye, mut yf) = ([0.0], [0.0]);
        for i in 0..=5 {
            for j in 0..=5 {
                let x = [-1.0 + i as f64 / 2.5, -1.0 + j as f64 / 2.5 + 0.0123];
                exact.process(&x, &mut ye).expect("arity");
                fine.process(&x, &mut yf).expect("arity");
                // The sampled bisector is within a sample (1e-4) of the true one.
                assert!(
                    (ye[0] - yf[0]).abs() < 2.5e-4,
                    "{file} {x:?}: exact {} sampled {}",
                    ye[0],
                    yf[0]
                );
            }
        }
    }
}

#[test]
fn batch_processing_equals_row_by_row() {
    let mut batch = load("assets/fuzzy/seed003_e_de.fll");
    let mut rows = load("assets/fuzzy/seed003_e_de.fll");
    let inputs: Vec<f64> = (0..40).map(|k| ((k * 7) as f64 * 0.31).sin()).collect();
    let mut out = vec![0.0; 20];
    batch
        .process_batch(&inputs, &mut out)
        .expect("20 rows of 2 inputs, 1 output");
    for (x, y) in inputs.chunks(2).zip(&out) {
        let mut one = [0.0];
        rows.process(x, &mut one).expect("arity");
        assert_eq!(one[0], *y);
    }
    assert!(batch.process_batch(&inputs[..39], &mut out).is_err());
    assert!(batch.process_batch(&inputs, &mut out[..19]).is_err());
}
