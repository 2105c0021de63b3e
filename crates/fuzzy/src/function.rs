//! fuzzylite's `Function` term: a formula over `x` and the engine's variables, parsed and
//! evaluated as `fuzzylite/term.py` (`Function.format_infix`, `infix_to_postfix`, `parse`)
//! and `fuzzylite/factory.py` (`FunctionFactory`) do, quirks included: `-` and `+` are only
//! binary (`.-` and `~` negate), `eq`/`ge`/`le` treat two NaNs as equal, `%` is numpy's
//! remainder (the sign of the divisor), `round` rounds half to even, `min`/`max` are Python's.

/// The values a formula can read: the engine's inputs and outputs in their declared order.
#[derive(Debug, Clone, Copy, Default)]
pub struct Vars<'a> {
    /// Input values of this evaluation.
    pub inputs: &'a [f64],
    /// Output values: those defuzzified so far in this evaluation, the previous ones after.
    pub outputs: &'a [f64],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Operator,
    Function,
}

/// One element of fuzzylite's function factory.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Element {
    name: &'static str,
    kind: Kind,
    arity: usize,
    precedence: i32,
    /// 1 right-associative, -1 left.
    associativity: i32,
}

const fn op(name: &'static str, arity: usize, precedence: i32, associativity: i32) -> Element {
    Element {
        name,
        kind: Kind::Operator,
        arity,
        precedence,
        associativity,
    }
}

const fn fun(name: &'static str, arity: usize) -> Element {
    Element {
        name,
        kind: Kind::Function,
        arity,
        precedence: 100,
        associativity: -1,
    }
}

/// fuzzylite 8's `FunctionFactory`, with its precedences (`100 - 10·importance`).
const ELEMENTS: [Element; 48] = [
    op("!", 1, 100, 1),
    op("~", 1, 100, 1),
    op("^", 2, 90, 1),
    op("**", 2, 90, 1),
    op(".-", 1, 90, 1),
    op(".+", 1, 90, 1),
    op("*", 2, 80, -1),
    op("/", 2, 80, -1),
    op("%", 2, 80, -1),
    op("+", 2, 70, -1),
    op("-", 2, 70, -1),
    op("and", 2, 60, -1),
    op("or", 2, 50, -1),
    fun("gt", 2),
    fun("ge", 2),
    fun("eq", 2),
    fun("neq", 2),
    fun("le", 2),
    fun("lt", 2),
    fun("min", 2),
    fun("max", 2),
    fun("acos", 1),
    fun("asin", 1),
    fun("atan", 1),
    fun("ceil", 1),
    fun("cos", 1),
    fun("cosh", 1),
    fun("exp", 1),
    fun("abs", 1),
    fun("fabs", 1),
    fun("floor", 1),
    fun("log", 1),
    fun("log10", 1),
    fun("round", 1),
    fun("sin", 1),
    fun("sinh", 1),
    fun("sqrt", 1),
    fun("tan", 1),
    fun("tanh", 1),
    fun("log1p", 1),
    fun("acosh", 1),
    fun("asinh", 1),
    fun("atanh", 1),
    fun("pow", 2),
    fun("atan2", 2),
    fun("fmod", 2),
    fun("pi", 0),
    // Not an element of fuzzylite's factory: a placeholder so the table's length is fixed.
    fun("", usize::MAX),
];

fn element(token: &str) -> Option<&'static Element> {
    ELEMENTS
        .iter()
        .find(|e| e.name == token && e.arity != usize::MAX)
}

/// Deepest formula tree a term may have (evaluation recurses).
const MAX_DEPTH: usize = 64;

/// Longest formula accepted, in bytes.
pub const MAX_FORMULA_BYTES: usize = 4096;

#[derive(Debug, Clone, PartialEq)]
enum Node {
    Constant(f64),
    /// `x`, the point the membership is evaluated at.
    X,
    /// A variable not yet resolved against an engine.
    Name(String),
    Input(usize),
    Output(usize),
    Apply(&'static Element, Vec<Node>),
}

/// A parsed formula. Two formulas are equal when their texts are.
#[derive(Debug, Clone)]
pub struct Formula {
    text: String,
    root: Node,
}

impl PartialEq for Formula {
    fn eq(&self, o: &Self) -> bool {
        self.text == o.text
    }
}

/// fuzzylite's `Function.format_infix`: spaces around every operator symbol (longest first,
/// `and`/`or` excepted), then split on whitespace.
fn tokens(formula: &str) -> Vec<String> {
    let mut symbols: Vec<&str> = ELEMENTS
        .iter()
        .filter(|e| e.kind == Kind::Operator && e.name != "and" && e.name != "or")
        .map(|e| e.name)
        .chain(["(", ")", ","])
        .collect();
    // Python's regex alternation tries them in reverse-sorted order.
    symbols.sort_unstable_by(|a, b| b.cmp(a));
    let mut spaced = String::with_capacity(formula.len() * 2);
    let mut rest = formula;
    'outer: while let Some(c) = rest.chars().next() {
        for s in &symbols {
            if rest.starts_with(s) {
                spaced.push(' ');
                spaced.push_str(s);
                spaced.push(' ');
                rest = &rest[s.len()..];
                continue 'outer;
            }
        }
        spaced.push(c);
        rest = &rest[c.len_utf8()..];
    }
    spaced.split_whitespace().map(str::to_owned).collect()
}

/// fuzzylite's `to_float`: Python's `float` plus its spellings of NaN and infinity.
fn number(token: &str) -> Option<f64> {
    match token {
        "nan" | "NaN" => Some(f64::NAN),
        "inf" | "infinity" => Some(f64::INFINITY),
        "-inf" | "-infinity" => Some(f64::NEG_INFINITY),
        _ => token
            .parse::<f64>()
            .ok()
            .filter(|_| token.bytes().any(|b| b.is_ascii_digit())),
    }
}

impl Formula {
    /// Parse a formula (names are resolved later, against an engine).
    pub fn parse(text: &str) -> Result<Self, String> {
        if text.len() > MAX_FORMULA_BYTES {
            return Err(format!(
                "formula is {} bytes (at most {MAX_FORMULA_BYTES})",
                text.len()
            ));
        }
        let postfix = infix_to_postfix(text)?;
        let mut stack: Vec<Node> = Vec::new();
        for token in postfix {
            if let Some(e) = element(&token) {
                if e.arity > stack.len() {
                    return Err(format!(
                        "`{}` takes {} operand(s) but has {} in `{text}`",
                        e.name,
                        e.arity,
                        stack.len()
                    ));
                }
                let args = stack.split_off(stack.len() - e.arity);
                stack.push(Node::Apply(e, args));
            } else {
                stack.push(match number(&token) {
                    Some(v) => Node::Constant(v),
                    None if token == "x" => Node::X,
                    None => Node::Name(token),
                });
            }
        }
        let [root] =
            <[Node; 1]>::try_from(stack).map_err(|_| format!("invalid formula `{text}`"))?;
        if depth(&root) > MAX_DEPTH {
            return Err(format!("formula nested deeper than {MAX_DEPTH}: `{text}`"));
        }
        Ok(Self {
            text: text.to_owned(),
            root,
        })
    }

    /// The formula as written.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// Bind variable names to the engine's inputs and outputs (an output wins a shared name,
    /// as fuzzylite's dictionary of engine variables does).
    pub fn resolve(&mut self, inputs: &[&str], outputs: &[&str]) -> Result<(), String> {
        fn walk(n: &mut Node, inputs: &[&str], outputs: &[&str]) -> Result<(), String> {
            match n {
                Node::Name(name) => {
                    *n = if let Some(k) = outputs.iter().position(|o| o == name) {
                        Node::Output(k)
                    } else if let Some(k) = inputs.iter().position(|i| i == name) {
                        Node::Input(k)
                    } else {
                        return Err(format!(
                            "unknown variable `{name}` (variables: x, {})",
                            inputs
                                .iter()
                                .chain(outputs)
                                .copied()
                                .collect::<Vec<_>>()
                                .join(", ")
                        ));
                    };
                    Ok(())
                }
                Node::Apply(_, args) => args.iter_mut().try_for_each(|a| walk(a, inputs, outputs)),
                _ => Ok(()),
            }
        }
        // From the text again, so an engine whose variables changed rebinds by name.
        let fresh = Self::parse(&self.text)?;
        self.root = fresh.root;
        walk(&mut self.root, inputs, outputs)
    }

    /// Whether the formula reads an output at index `first` or later.
    pub fn reads_output_from(&self, first: usize) -> bool {
        fn walk(n: &Node, first: usize) -> bool {
            match n {
                Node::Output(k) => *k >= first,
                Node::Apply(_, args) => args.iter().any(|a| walk(a, first)),
                _ => false,
            }
        }
        walk(&self.root, first)
    }

    /// f(x) with the engine's values. An unresolved name evaluates to NaN.
    #[inline]
    pub fn evaluate(&self, x: f64, vars: Vars<'_>) -> f64 {
        eval(&self.root, x, vars)
    }
}

fn depth(n: &Node) -> usize {
    match n {
        Node::Apply(_, args) => 1 + args.iter().map(depth).max().unwrap_or(0),
        _ => 1,
    }
}

fn infix_to_postfix(formula: &str) -> Result<Vec<String>, String> {
    let mismatch = || format!("mismatching parentheses in `{formula}`");
    let mut queue = Vec::new();
    let mut stack: Vec<String> = Vec::new();
    for token in tokens(formula) {
        let e = element(&token);
        match e {
            None if !matches!(token.as_str(), "(" | ")" | ",") => queue.push(token),
            Some(e) if e.kind == Kind::Function => stack.push(token),
            Some(e) => {
                while let Some(top) = stack.last().and_then(|t| element(t)) {
                    let pops = (e.associativity < 0 && e.precedence <= top.precedence)
                        || (e.associativity > 0 && e.precedence < top.precedence);
                    if !pops {
                        break;
                    }
                    queue.extend(stack.pop());
                }
                stack.push(token);
            }
            None if token == "," => {
                while stack.last().is_some_and(|t| t != "(") {
                    queue.extend(stack.pop());
                }
                if stack.last().is_none() {
                    return Err(mismatch());
                }
            }
            None if token == "(" => stack.push(token),
            None => {
                while stack.last().is_some_and(|t| t != "(") {
                    queue.extend(stack.pop());
                }
                if stack.pop().is_none() {
                    return Err(mismatch());
                }
                if stack
                    .last()
                    .and_then(|t| element(t))
                    .is_some_and(|e| e.kind == Kind::Function)
                {
                    queue.extend(stack.pop());
                }
            }
        }
    }
    while let Some(t) = stack.pop() {
        if t == "(" || t == ")" {
            return Err(mismatch());
        }
        queue.push(t);
    }
    Ok(queue)
}

fn truth(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

/// numpy's `isclose(a, b, rtol=0, atol=0, equal_nan=True)`.
fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

/// numpy's `remainder`: the result has the sign of the divisor.
fn remainder(a: f64, b: f64) -> f64 {
    let m = a % b;
    if b == 0.0 || m.is_nan() {
        return m;
    }
    if m != 0.0 {
        if (b < 0.0) != (m < 0.0) { m + b } else { m }
    } else {
        0.0_f64.copysign(b)
    }
}

fn eval(n: &Node, x: f64, v: Vars<'_>) -> f64 {
    match n {
        Node::Constant(c) => *c,
        Node::X => x,
        Node::Name(_) => f64::NAN,
        Node::Input(k) => v.inputs.get(*k).copied().unwrap_or(f64::NAN),
        Node::Output(k) => v.outputs.get(*k).copied().unwrap_or(f64::NAN),
        Node::Apply(e, args) => {
            let a = |i: usize| args.get(i).map_or(f64::NAN, |n| eval(n, x, v));
            match (e.name, args.len()) {
                ("pi", _) => std::f64::consts::PI,
                (_, 1) => {
                    let a = a(0);
                    match e.name {
                        "!" => truth(a == 0.0),
                        "~" | ".-" => -a,
                        ".+" => a,
                        "acos" => a.acos(),
                        "asin" => a.asin(),
                        "atan" => a.atan(),
                        "ceil" => a.ceil(),
                        "cos" => a.cos(),
                        "cosh" => a.cosh(),
                        "exp" => a.exp(),
                        "abs" | "fabs" => a.abs(),
                        "floor" => a.floor(),
                        "log" => a.ln(),
                        "log10" => a.log10(),
                        "round" => a.round_ties_even(),
                        "sin" => a.sin(),
                        "sinh" => a.sinh(),
                        "sqrt" => a.sqrt(),
                        "tan" => a.tan(),
                        "tanh" => a.tanh(),
                        "log1p" => a.ln_1p(),
                        "acosh" => a.acosh(),
                        "asinh" => a.asinh(),
                        "atanh" => a.atanh(),
                        _ => f64::NAN,
                    }
                }
                (_, 2) => {
                    let (a, b) = (a(0), a(1));
                    match e.name {
                        "^" | "**" | "pow" => a.powf(b),
                        "*" => a * b,
                        "/" => a / b,
                        "%" => remainder(a, b),
                        "+" => a + b,
                        "-" => a - b,
                        "and" => truth(a != 0.0 && b != 0.0),
                        "or" => truth(a != 0.0 || b != 0.0),
                        "gt" => truth(a > b),
                        "ge" => truth(a >= b || same(a, b)),
                        "eq" => truth(same(a, b)),
                        "neq" => truth(!same(a, b)),
                        "le" => truth(a <= b || same(a, b)),
                        "lt" => truth(a < b),
                        "min" => {
                            if b < a {
                                b
                            } else {
                                a
                            }
                        }
                        "max" => {
                            if b > a {
                                b
                            } else {
                                a
                            }
                        }
                        "atan2" => a.atan2(b),
                        "fmod" => a % b,
                        _ => f64::NAN,
                    }
                }
                _ => f64::NAN,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn f(text: &str, x: f64) -> f64 {
        Formula::parse(text)
            .expect("parses")
            .evaluate(x, Vars::default())
    }

    #[test]
    fn precedence_and_associativity_follow_fuzzylite() {
        assert_eq!(f("1 + 2 * 3", 0.0), 7.0);
        assert_eq!(f("2 ^ 3 ^ 2", 0.0), 512.0);
        assert_eq!(f("8 - 4 - 2", 0.0), 2.0);
        assert_eq!(f("(1+2)*3", 0.0), 9.0);
        assert_eq!(f(".-x ^ 2", 3.0), -9.0);
        assert_eq!(f("~x + 1", 3.0), -2.0);
        assert!(f("pow(x, 2) + max(1, 5) - min(nan, 1)", 3.0).is_nan());
        assert_eq!(f("max(1, nan) + 0", 0.0), 1.0);
        assert_eq!(f("eq(x, 0.333) + lt(x, 1) + gt(x, 1)", 0.333), 2.0);
        assert_eq!(f("1 and 0 or 1", 0.0), 1.0);
    }

    #[test]
    fn numpy_remainder_round_and_pi() {
        assert_eq!(f("(0 - 7) % 3", 0.0), 2.0);
        assert_eq!(f("7 % (0 - 3)", 0.0), -2.0);
        assert_eq!(f("fmod(0 - 7, 3)", 0.0), -1.0);
        assert_eq!(f("round(2.5) + round(0.5)", 0.0), 2.0);
        assert_eq!(f("pi", 0.0), std::f64::consts::PI);
        assert_eq!(f("sin(x)/x", 2.0), 2f64.sin() / 2.0);
    }

    #[test]
    fn malformed_formulas_are_refused() {
        // `-` is only binary in fuzzylite: `-7 % 3` has no left operand.
        for bad in ["", "(", "1 +", "sin(1", "1 2", ")", "1,2", "- 1", "-7 % 3"] {
            assert!(Formula::parse(bad).is_err(), "{bad:?} parsed");
        }
        let deep = "(".repeat(100) + "1" + &")".repeat(100);
        assert!(Formula::parse(&deep).is_ok(), "parentheses add no depth");
        let deep = "sin(".repeat(100) + "1" + &")".repeat(100);
        assert!(Formula::parse(&deep).is_err());
    }

    #[test]
    fn names_resolve_against_the_engine() {
        let mut g = Formula::parse("fabs(a - b) + x").expect("parses");
        assert!(g.resolve(&["a"], &["c"]).is_err());
        g.resolve(&["a"], &["b"]).expect("resolves");
        let v = Vars {
            inputs: &[1.0],
            outputs: &[4.0],
        };
        assert_eq!(g.evaluate(0.5, v), 3.5);
        // Resolving again against a changed engine rebinds by name.
        g.resolve(&["z", "b"], &["a"]).expect("resolves");
        let v = Vars {
            inputs: &[0.0, 4.0],
            outputs: &[1.0],
        };
        assert_eq!(g.evaluate(0.5, v), 3.5);
    }
}
