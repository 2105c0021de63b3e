//! Malformed FLL: every error names the place (source:line:column) and the offending text.

use gauntlet_fuzzy::{Engine, FuzzyError};

const GOOD: &str = "\
Engine: t
InputVariable: e
  range: -1 1
  term: N Triangle -2 -1 1
  term: P Triangle -1 1 2
OutputVariable: u
  range: -1 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: 0
  term: N Triangle -2 -1 1
  term: P Triangle -1 1 2
RuleBlock: r
  conjunction: Minimum
  implication: Minimum
  activation: General
  rule: if e is N then u is P
";

fn err_of(text: &str) -> (usize, usize, String) {
    match Engine::from_fll(text, "t.fll") {
        Err(FuzzyError::Parse {
            line,
            column,
            message,
            ..
        }) => (line, column, message),
        Err(other) => (0, 0, other.to_string()),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

#[test]
fn good_engine_loads() {
    assert!(Engine::from_fll(GOOD, "t.fll").is_ok());
}

#[test]
fn unknown_term_in_rule_is_located() {
    let (line, col, msg) = err_of(&GOOD.replace("then u is P", "then u is Q"));
    assert_eq!(line, 17);
    assert_eq!(col, 29, "{msg}");
    assert!(msg.contains("`Q`") && msg.contains("N, P"), "{msg}");
}

#[test]
fn unknown_variable_and_missing_then() {
    let (line, _, msg) = err_of(&GOOD.replace("if e is N", "if x is N"));
    assert_eq!(line, 17);
    assert!(msg.contains("`x`"), "{msg}");
    let (_, _, msg) = err_of(&GOOD.replace("then u is P", "u is P"));
    assert!(msg.contains("then"), "{msg}");
}

#[test]
fn bad_numbers_ranges_and_classes() {
    let (line, col, msg) = err_of(&GOOD.replace(
        "term: N Triangle -2 -1 1\n  term: P",
        "term: N Triangle -2 x 1\n  term: P",
    ));
    assert_eq!((line, col), (4, 23), "{msg}");
    let (line, _, msg) = err_of(&GOOD.replacen("range: -1 1", "range: 1 -1", 1));
    assert_eq!(line, 3);
    assert!(msg.contains("1 -1"), "{msg}");
    let (_, _, msg) = err_of(&GOOD.replacen("Triangle -2 -1 1", "Gauss 0 1", 1));
    assert!(
        msg.contains("`Gauss`") && msg.contains("GaussianProduct"),
        "{msg}"
    );
    let (line, _, msg) = err_of(&GOOD.replacen("Triangle -2 -1 1", "Triangle -2 nan 1", 1));
    assert_eq!(line, 4);
    assert!(msg.contains("NaN"), "{msg}");
    let (_, _, msg) =
        err_of(&GOOD.replace("Triangle -1 1 2\nRuleBlock", "Triangle -1 1\nRuleBlock"));
    assert!(msg.contains("3 parameters"), "{msg}");
}

#[test]
fn unknown_keys_and_garbage_lines() {
    let (line, _, msg) = err_of(&GOOD.replace("  default: 0", "  defualt: 0"));
    assert_eq!(line, 10);
    assert!(msg.contains("defualt"), "{msg}");
    let (line, _, msg) = err_of(&GOOD.replace("  default: 0", "  default 0"));
    assert_eq!(line, 10);
    assert!(msg.contains("key: value"), "{msg}");
    let (_, _, msg) = err_of(&GOOD.replace("implication: Minimum", "implication: Einstein"));
    assert!(msg.contains("Einstein"), "{msg}");
}

#[test]
fn structural_problems_are_caught_at_load() {
    let e = Engine::from_fll(
        &GOOD
            .replace("  conjunction: Minimum\n", "")
            .replace("if e is N", "if e is N and e is P"),
        "t.fll",
    )
    .unwrap_err();
    assert!(e.to_string().contains("conjunction"), "{e}");
    let e = Engine::from_fll(&GOOD.replace("  implication: Minimum\n", ""), "t.fll").unwrap_err();
    assert!(e.to_string().contains("implication"), "{e}");
    let e = Engine::from_fll(
        &GOOD.replace("  range: -1 1\n  term: N", "  term: N"),
        "t.fll",
    )
    .unwrap_err();
    assert!(e.to_string().contains("range"), "{e}");
    assert!(Engine::from_fll("", "t.fll").is_err());
}

#[test]
fn arbitrary_text_never_panics() {
    // A cheap stand-in for the fuzz target: mutate the good file byte by byte.
    let bytes = GOOD.as_bytes();
    for i in 0..bytes.len() {
        for b in [b' ', b'(', b')', b'#', b':', b'x', b'\n', b'9'] {
            let mut m = bytes.to_vec();
            m[i] = b;
            if let Ok(text) = std::str::from_utf8(&m) {
                let _ = Engine::from_fll(text, "m.fll").map(|mut e| {
                    let n = e.inputs.len();
                    let mut y = vec![0.0; e.outputs.len()];
                    e.process(&vec![0.3; n], &mut y)
                });
            }
        }
    }
}

#[test]
fn resource_limits_are_errors_not_hangs() {
    let (_, _, msg) = err_of(&GOOD.replace("Centroid 100", "Centroid 99999999999"));
    assert!(msg.contains("99999999999"), "{msg}");
    let deep = format!(
        "if {}e is N{} then u is P",
        "( ".repeat(40),
        " )".repeat(40)
    );
    let (line, _, msg) = err_of(&GOOD.replace("if e is N then u is P", &deep));
    assert_eq!(line, 17);
    assert!(msg.contains("nested"), "{msg}");
    let ok = format!(
        "if {}e is N{} then u is P",
        "( ".repeat(10),
        " )".repeat(10)
    );
    assert!(Engine::from_fll(&GOOD.replace("if e is N then u is P", &ok), "t.fll").is_ok());
}

#[test]
fn malformed_or_unbound_function_terms_are_refused_by_name() {
    let (line, col, msg) = err_of(&GOOD.replacen("Triangle -2 -1 1", "Function sin(e + 1", 1));
    assert_eq!((line, col), (4, 11), "{msg}");
    assert!(
        msg.contains("term `N`") && msg.contains("parentheses"),
        "{msg}"
    );
    let (_, _, msg) = err_of(&GOOD.replacen("Triangle -2 -1 1", "Function sin(speed)", 1));
    assert!(
        msg.contains("unknown variable `speed`") && msg.contains("x, e, u"),
        "{msg}"
    );
    // A formula that reads the engine's variables loads and evaluates.
    let text = GOOD.replacen("Triangle -2 -1 1", "Function max(0, 0 - e)", 1);
    let mut engine = Engine::from_fll(&text, "t.fll").expect("loads");
    let mut y = [0.0];
    engine.process(&[-0.5], &mut y).expect("arity");
    assert!(y[0] > 0.0, "{y:?}");
}
