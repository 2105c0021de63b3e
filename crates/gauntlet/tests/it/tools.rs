//! `gauntlet fuzzy eval` and `gauntlet signal lowpass`, including their bad-input errors.

use gauntlet_lab::tools::{fuzzy_eval, lowpass};

fn root(p: &str) -> String {
    format!("{}/../../{p}", env!("CARGO_MANIFEST_DIR"))
}

fn eval(csv: &str, resolution: Option<usize>, exact: bool) -> anyhow::Result<String> {
    let mut out = Vec::new();
    fuzzy_eval(
        std::path::Path::new(&root("assets/fuzzy/seed000_joint_velocity.fll")),
        resolution,
        exact,
        csv.as_bytes(),
        &mut out,
    )?;
    Ok(String::from_utf8(out).expect("utf-8"))
}

#[test]
fn fuzzy_eval_writes_inputs_then_outputs_round_trippably() {
    // Columns in another order than the engine's inputs are matched by name.
    let out = eval("right_x,left_ring\n1,-1\n-1,1\n0.3,0.7\n", None, false).expect("evaluates");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "left_ring,right_x,vel");
    assert_eq!(lines.len(), 4);
    let v: Vec<f64> = lines[1]
        .split(',')
        .map(|c| c.parse().expect("number"))
        .collect();
    assert_eq!(&v[..2], &[-1.0, 1.0]);
    assert!(v[2] < -0.8);
    // Every printed number parses back to the value the engine produced.
    let mut e = gauntlet_fuzzy::Engine::from_fll(
        &std::fs::read_to_string(root("assets/fuzzy/seed000_joint_velocity.fll")).expect("exists"),
        "x",
    )
    .expect("loads");
    let mut y = [0.0];
    e.process(&[0.7, 0.3], &mut y).expect("arity");
    let printed: f64 = lines[3]
        .split(',')
        .nth(2)
        .expect("3 cells")
        .parse()
        .expect("number");
    assert_eq!(printed, y[0]);
}

#[test]
fn exact_and_resolution_options_change_the_answer() {
    let a = eval("left_ring,right_x\n0.61,0.37\n", Some(50), false).expect("ok");
    let b = eval("left_ring,right_x\n0.61,0.37\n", None, true).expect("ok");
    assert_ne!(a, b);
}

#[test]
fn fuzzy_eval_errors_name_the_place() {
    let e = eval("left_ring\n0.5\n", None, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("right_x"), "{e}");
    let e = eval("left_ring,right_x\n0.5,abc\n", None, false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 2") && e.contains("right_x") && e.contains("abc"),
        "{e}"
    );
    let e = eval("left_ring,right_x\n0.5\n", None, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 2"), "{e}");
    let e = eval("left_ring,right_x,extra\n0.5,0.5,1\n", None, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("extra"), "{e}");
    let mut out = Vec::new();
    let e = fuzzy_eval(
        std::path::Path::new("/nonexistent.fll"),
        None,
        false,
        "a\n".as_bytes(),
        &mut out,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("/nonexistent.fll"), "{e}");
}

#[test]
fn lowpass_matches_the_scipy_fixture() {
    #[derive(serde::Deserialize)]
    struct Case {
        order: usize,
        cutoff_hz: f64,
        rate_hz: f64,
        input: Vec<f64>,
        output: Vec<f64>,
    }
    #[derive(serde::Deserialize)]
    struct Fixtures {
        cases: Vec<Case>,
    }
    let f: Fixtures = serde_json::from_str(
        &std::fs::read_to_string(root("crates/signal/tests/fixtures/butterworth.json"))
            .expect("fixture"),
    )
    .expect("parses");
    let c = &f.cases[2];
    let csv: String = std::iter::once("x".to_owned())
        .chain(c.input.iter().map(|x| format!("{x:?}")))
        .collect::<Vec<_>>()
        .join("\n");
    let mut out = Vec::new();
    lowpass(
        c.order,
        c.cutoff_hz,
        c.rate_hz,
        false,
        csv.as_bytes(),
        &mut out,
    )
    .expect("filters");
    let text = String::from_utf8(out).expect("utf-8");
    let got: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.parse().expect("number"))
        .collect();
    assert_eq!(got.len(), c.output.len());
    for (g, w) in got.iter().zip(&c.output) {
        assert!((g - w).abs() < 1e-9, "{g} vs {w}");
    }
}

#[test]
fn lowpass_refuses_bad_input() {
    let run = |csv: &str, cutoff: f64| {
        let mut out = Vec::new();
        lowpass(2, cutoff, 90.0, false, csv.as_bytes(), &mut out).map(|_| ())
    };
    let e = run("a,b\n1,2\n", 45.0).unwrap_err();
    assert!(format!("{e:#}").contains("45"), "{e:#}");
    let e = run("a,b\n1,nan\n", 5.0).unwrap_err().to_string();
    assert!(e.contains("`b`") && e.contains("NaN"), "{e}");
    let e = run("a,b\n1,x\n", 5.0).unwrap_err().to_string();
    assert!(e.contains("`x`"), "{e}");
    assert!(run("a,b\n1,2\n3,4\n", 5.0).is_ok());
}

#[test]
fn an_endless_line_is_refused_not_held_in_memory() {
    let long = format!(
        "left_ring,right_x\n0.5,{}\n",
        "1".repeat(gauntlet_lab::tools::MAX_LINE_BYTES + 10)
    );
    let e = format!("{:#}", eval(&long, None, false).expect_err("refused"));
    assert!(e.contains("longer than"), "{e}");
    // A long line under the cap is read.
    let ok = format!("left_ring,right_x\n0.5,0.{}\n", "1".repeat(1000));
    assert!(eval(&ok, None, false).is_ok());
}
