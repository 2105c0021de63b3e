//! Reading FuzzyLite Language text into an engine, with the line and column in every error.

use crate::activation::{Activation, Comparator};
use crate::number::parse_number;
use crate::rules::Conclusion;
use crate::{
    Defuzzifier, Engine, Expr, FuzzyError, Hedge, InputVariable, OutputVariable, Rule, RuleBlock,
    SNorm, TNorm, Term,
};

struct Ctx<'a> {
    source: &'a str,
}

impl Ctx<'_> {
    fn err(&self, line: usize, column: usize, message: impl Into<String>) -> FuzzyError {
        FuzzyError::Parse {
            source_name: self.source.to_owned(),
            line,
            column,
            message: message.into(),
        }
    }
}

/// A word of a line with its 1-based column.
#[derive(Clone, Copy)]
struct Tok<'a> {
    text: &'a str,
    col: usize,
}

fn tokens(s: &str, base_col: usize) -> Vec<Tok<'_>> {
    let mut out = Vec::new();
    let mut start: Option<usize> = None;
    for (i, ch) in s.char_indices() {
        let split = ch.is_whitespace() || ch == '(' || ch == ')';
        if split {
            if let Some(b) = start.take() {
                out.push(Tok {
                    text: &s[b..i],
                    col: base_col + b,
                });
            }
            if ch != ' ' && !ch.is_whitespace() {
                out.push(Tok {
                    text: &s[i..i + 1],
                    col: base_col + i,
                });
            }
        } else if start.is_none() {
            start = Some(i);
        }
    }
    if let Some(b) = start {
        out.push(Tok {
            text: &s[b..],
            col: base_col + b,
        });
    }
    out
}

enum Section {
    None,
    Engine,
    Input(usize),
    Output(usize),
    Block(usize),
}

struct PendingRule {
    block: usize,
    line: usize,
    col: usize,
    text: String,
}

/// One `key: value` line of a section, with what reading its value needs.
struct Line<'a> {
    cx: &'a Ctx<'a>,
    ln: usize,
    /// The value's column.
    vcol: usize,
    key: &'a str,
    value: &'a str,
}

impl Line<'_> {
    fn err(&self, m: String) -> FuzzyError {
        self.cx.err(self.ln, self.vcol, m)
    }

    fn unknown(&self) -> FuzzyError {
        self.err(format!("unknown key `{}` here", self.key))
    }

    fn boolean(&self) -> Result<bool, FuzzyError> {
        match self.value {
            "true" => Ok(true),
            "false" => Ok(false),
            v => Err(self.err(format!("`{}` must be true or false, found `{v}`", self.key))),
        }
    }

    fn num(&self, t: Tok<'_>) -> Result<f64, FuzzyError> {
        parse_number(t.text).ok_or_else(|| {
            self.cx.err(
                self.ln,
                t.col,
                format!("expected a number, found `{}`", t.text),
            )
        })
    }

    fn range(&self) -> Result<(f64, f64), FuzzyError> {
        let value = self.value;
        let t = tokens(value, self.vcol);
        if t.len() != 2 {
            return Err(self.err(format!("`range` needs two numbers, found `{value}`")));
        }
        let (a, b) = (self.num(t[0])?, self.num(t[1])?);
        // An empty range (`0 0`) is fuzzylite's for outputs that only weighted defuzzifiers
        // read (e.g. its `juggler` example).
        if !(a.is_finite() && b.is_finite() && a <= b) {
            return Err(self.err(format!(
                "range `{value}` must be finite with minimum not above maximum"
            )));
        }
        Ok((a, b))
    }

    fn term(&self) -> Result<Term, FuzzyError> {
        let (value, vcol, ln) = (self.value, self.vcol, self.ln);
        let t = tokens(value, vcol);
        let (Some(name), Some(class)) = (t.first(), t.get(1)) else {
            return Err(self.err(format!(
                "`term` needs a name, a class and parameters, found `{value}`"
            )));
        };
        if !Term::CLASSES.contains(&class.text) {
            // Checked before the parameters, so `Function sin(x)` names the class.
            return Err(self.cx.err(
                ln,
                class.col,
                format!(
                    "term class `{}` is not supported (supported: {})",
                    class.text,
                    Term::CLASSES.join(", ")
                ),
            ));
        }
        if class.text == "Function" {
            // The rest of the line is the formula, as fuzzylite reads it.
            let formula = value[class.col - vcol + class.text.len()..].trim();
            return Term::function(name.text, formula).map_err(|m| {
                self.cx
                    .err(ln, class.col, format!("term `{}`: {m}", name.text))
            });
        }
        let params = t[2..]
            .iter()
            .map(|p| self.num(*p))
            .collect::<Result<Vec<_>, _>>()?;
        if let Some((i, _)) = params.iter().enumerate().find(|(_, p)| p.is_nan()) {
            return Err(self.cx.err(
                ln,
                t[2 + i].col,
                format!("term `{}` has a NaN parameter", name.text),
            ));
        }
        Term::from_parameters(name.text, class.text, &params)
            .map_err(|m| self.cx.err(ln, class.col, m))
    }

    fn tnorm(&self) -> Result<Option<TNorm>, FuzzyError> {
        let value = self.value;
        if value == "none" || value.is_empty() {
            return Ok(None);
        }
        TNorm::from_name(value).map(Some).ok_or_else(|| {
            let all: Vec<&str> = TNorm::ALL.iter().map(|t| t.name()).collect();
            self.err(format!(
                "unknown T-norm `{value}` (supported: {}, none)",
                all.join(", ")
            ))
        })
    }

    fn snorm(&self) -> Result<Option<SNorm>, FuzzyError> {
        let value = self.value;
        if value == "none" || value.is_empty() {
            return Ok(None);
        }
        SNorm::from_name(value).map(Some).ok_or_else(|| {
            let all: Vec<&str> = SNorm::ALL.iter().map(|t| t.name()).collect();
            self.err(format!(
                "unknown S-norm `{value}` (supported: {}, none)",
                all.join(", ")
            ))
        })
    }

    fn defuzzifier(&self) -> Result<Option<Defuzzifier>, FuzzyError> {
        let mut parts = self.value.split_whitespace();
        Ok(match parts.next() {
            None | Some("none") => None,
            Some(class) => {
                let parameter = parts.next();
                if let Some(extra) = parts.next() {
                    return Err(self.err(format!("unexpected `{extra}` after the defuzzifier")));
                }
                Some(Defuzzifier::from_fll(class, parameter).map_err(|m| self.err(m))?)
            }
        })
    }

    /// A key of an `InputVariable:` section.
    fn input(&self, v: &mut InputVariable) -> Result<(), FuzzyError> {
        match self.key {
            "description" => v.description = self.value.to_owned(),
            "enabled" => v.enabled = self.boolean()?,
            "range" => v.range = self.range()?,
            "lock-range" => v.lock_range = self.boolean()?,
            "term" => v.terms.push(self.term()?),
            _ => return Err(self.unknown()),
        }
        Ok(())
    }

    /// A key of an `OutputVariable:` section.
    fn output(&self, v: &mut OutputVariable) -> Result<(), FuzzyError> {
        let value = self.value;
        match self.key {
            "description" => v.description = value.to_owned(),
            "enabled" => v.enabled = self.boolean()?,
            "range" => v.range = self.range()?,
            "lock-range" => v.lock_range = self.boolean()?,
            "lock-previous" => v.lock_previous = self.boolean()?,
            "term" => v.terms.push(self.term()?),
            "aggregation" => v.aggregation = self.snorm()?,
            "default" => {
                v.default = parse_number(value).ok_or_else(|| {
                    self.err(format!("`default` must be a number, found `{value}`"))
                })?
            }
            "defuzzifier" => v.defuzzifier = self.defuzzifier()?,
            _ => return Err(self.unknown()),
        }
        Ok(())
    }

    /// A key of a `RuleBlock:` section (block `b`); its rules wait in `pending` until every
    /// variable is known.
    fn block(
        &self,
        b: usize,
        block: &mut RuleBlock,
        pending: &mut Vec<PendingRule>,
    ) -> Result<(), FuzzyError> {
        match self.key {
            "description" => block.description = self.value.to_owned(),
            "enabled" => block.enabled = self.boolean()?,
            "conjunction" => block.conjunction = self.tnorm()?,
            "disjunction" => block.disjunction = self.snorm()?,
            "implication" => block.implication = self.tnorm()?,
            "activation" => {
                block.activation = parse_activation(self.value).map_err(|m| self.err(m))?
            }
            "rule" => pending.push(PendingRule {
                block: b,
                line: self.ln,
                col: self.vcol,
                text: self.value.to_owned(),
            }),
            _ => return Err(self.unknown()),
        }
        Ok(())
    }
}

impl Engine {
    /// Read an engine from FLL text. `source_name` (usually the path) prefixes errors, which
    /// carry a line and column.
    pub fn from_fll(text: &str, source_name: &str) -> Result<Self, FuzzyError> {
        let cx = Ctx {
            source: source_name,
        };
        let mut engine = Engine::new(String::new(), Vec::new(), Vec::new(), Vec::new());
        let mut section = Section::None;
        let mut pending = Vec::new();
        for (ln, raw_line) in text.lines().enumerate() {
            let ln = ln + 1;
            let line = raw_line.split('#').next().unwrap_or("");
            if line.trim().is_empty() {
                continue;
            }
            let indent = line.len() - line.trim_start().len();
            let Some((key, value)) = line.trim_start().split_once(':') else {
                return Err(cx.err(
                    ln,
                    indent + 1,
                    format!("expected `key: value`, found `{}`", line.trim()),
                ));
            };
            let key = key.trim();
            let vcol = indent + key.len() + 2 + (value.len() - value.trim_start().len());
            let value = value.trim();
            let need_name = |what: &str| {
                if value.is_empty() || value.contains(char::is_whitespace) {
                    Err(cx.err(
                        ln,
                        vcol,
                        format!("{what} needs a one-word name, found `{value}`"),
                    ))
                } else {
                    Ok(value.to_owned())
                }
            };
            let l = Line {
                cx: &cx,
                ln,
                vcol,
                key,
                value,
            };
            match (key, &section) {
                ("Engine", _) => {
                    engine.name = value.to_owned();
                    section = Section::Engine;
                }
                ("InputVariable", _) => {
                    engine.inputs.push(InputVariable {
                        name: need_name("an input variable")?,
                        description: String::new(),
                        enabled: true,
                        range: (f64::NEG_INFINITY, f64::INFINITY),
                        lock_range: false,
                        terms: Vec::new(),
                    });
                    section = Section::Input(engine.inputs.len() - 1);
                }
                ("OutputVariable", _) => {
                    let mut o = OutputVariable::new(
                        need_name("an output variable")?,
                        (f64::NEG_INFINITY, f64::INFINITY),
                    );
                    o.aggregation = None;
                    o.defuzzifier = None;
                    engine.outputs.push(o);
                    section = Section::Output(engine.outputs.len() - 1);
                }
                ("RuleBlock", _) => {
                    engine.blocks.push(RuleBlock {
                        name: value.to_owned(),
                        description: String::new(),
                        enabled: true,
                        conjunction: None,
                        disjunction: None,
                        implication: None,
                        activation: Activation::General,
                        rules: Vec::new(),
                    });
                    section = Section::Block(engine.blocks.len() - 1);
                }
                (_, Section::None) => {
                    return Err(cx.err(ln, indent + 1, format!("`{key}` before `Engine:`")));
                }
                ("description", Section::Engine) => engine.description = value.to_owned(),
                (_, Section::Engine) => return Err(l.unknown()),
                (_, Section::Input(i)) => l.input(&mut engine.inputs[*i])?,
                (_, Section::Output(i)) => l.output(&mut engine.outputs[*i])?,
                (_, Section::Block(b)) => l.block(*b, &mut engine.blocks[*b], &mut pending)?,
            }
        }
        if matches!(section, Section::None) {
            return Err(cx.err(1, 1, "no `Engine:` found"));
        }
        for (kind, range, name) in engine
            .inputs
            .iter()
            .map(|v| ("input", v.range, &v.name))
            .chain(engine.outputs.iter().map(|v| ("output", v.range, &v.name)))
        {
            if !range.0.is_finite() {
                return Err(FuzzyError::Invalid {
                    engine: engine.name.clone(),
                    message: format!("{kind} `{name}` has no `range`"),
                });
            }
        }
        for p in pending {
            let rule = parse_rule(&cx, &engine, &p)?;
            engine.blocks[p.block].rules.push(rule);
        }
        engine.validate()?;
        Ok(engine)
    }
}

/// Parse an `activation:` value: `General`, `First 2 0.1`, `Highest 3`, `Threshold >= 0.5`, …
fn parse_activation(value: &str) -> Result<Activation, String> {
    let parts: Vec<&str> = value.split_whitespace().collect();
    let int = |i: usize, default: usize| -> Result<usize, String> {
        parts.get(i).map_or(Ok(default), |p| {
            p.parse().map_err(|_| format!("`{p}` is not a rule count"))
        })
    };
    let num_at = |i: usize, default: f64| -> Result<f64, String> {
        parts.get(i).map_or(Ok(default), |p| {
            parse_number(p).ok_or_else(|| format!("`{p}` is not a number"))
        })
    };
    let arity = |n: usize| {
        if parts.len() > n + 1 {
            Err(format!(
                "activation `{}` takes {n} parameters, found `{value}`",
                parts[0]
            ))
        } else {
            Ok(())
        }
    };
    let a = match parts.first().copied() {
        None | Some("none") | Some("General") => Activation::General,
        Some("First") => Activation::First {
            rules: int(1, 1)?,
            threshold: num_at(2, 0.0)?,
        },
        Some("Last") => Activation::Last {
            rules: int(1, 1)?,
            threshold: num_at(2, 0.0)?,
        },
        Some("Highest") => Activation::Highest { rules: int(1, 1)? },
        Some("Lowest") => Activation::Lowest { rules: int(1, 1)? },
        Some("Proportional") => Activation::Proportional,
        Some("Threshold") => Activation::Threshold {
            comparator: match parts.get(1) {
                None => Comparator::Greater,
                Some(c) => Comparator::from_symbol(c)
                    .ok_or_else(|| format!("`{c}` is not a comparator (<, <=, ==, !=, >=, >)"))?,
            },
            threshold: num_at(2, 0.0)?,
        },
        Some(other) => {
            return Err(format!(
                "activation `{other}` is not supported (supported: General, First, Last, Highest, Lowest, Proportional, Threshold)"
            ));
        }
    };
    let n = match a {
        Activation::General | Activation::Proportional => 0,
        Activation::Highest { .. } | Activation::Lowest { .. } => 1,
        _ => 2,
    };
    arity(n)?;
    Ok(a)
}

fn parse_rule(cx: &Ctx<'_>, engine: &Engine, p: &PendingRule) -> Result<Rule, FuzzyError> {
    let toks = tokens(&p.text, p.col);
    let err = |col: usize, m: String| cx.err(p.line, col, m);
    let end_col = p.col + p.text.len();
    if toks.first().map(|t| t.text) != Some("if") {
        return Err(err(
            p.col,
            format!("a rule starts with `if`, found `{}`", p.text),
        ));
    }
    let then = toks
        .iter()
        .position(|t| t.text == "then")
        .ok_or_else(|| err(end_col, "rule has no `then`".into()))?;
    let mut pos = 1;
    let antecedent = parse_or(cx, engine, p, &toks[..then], &mut pos)?;
    if pos != then {
        return Err(err(
            toks[pos].col,
            format!("unexpected `{}` in the antecedent", toks[pos].text),
        ));
    }
    let mut rest = &toks[then + 1..];
    let mut weight = 1.0;
    if let Some(w) = rest.iter().position(|t| t.text == "with") {
        let wt = rest
            .get(w + 1)
            .ok_or_else(|| err(rest[w].col, "`with` needs a weight".into()))?;
        weight = parse_number(wt.text)
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                err(
                    wt.col,
                    format!("weight must be a finite number, found `{}`", wt.text),
                )
            })?;
        if rest.len() > w + 2 {
            return Err(err(
                rest[w + 2].col,
                format!("unexpected `{}` after the weight", rest[w + 2].text),
            ));
        }
        rest = &rest[..w];
    }
    let mut conclusions = Vec::new();
    let mut i = 0;
    loop {
        let (var, hedges, term, next) = proposition(
            cx,
            p,
            rest,
            i,
            |name| {
                engine
                    .outputs
                    .iter()
                    .position(|o| o.name == name)
                    .map(|k| (k, &engine.outputs[k].terms[..]))
            },
            "output",
        )?;
        let Some(term) = term else {
            return Err(cx.err(p.line, rest[i].col, "a conclusion needs a term, not `any`"));
        };
        conclusions.push(Conclusion {
            output: var,
            hedges,
            term,
        });
        i = next;
        match rest.get(i) {
            None => break,
            Some(t) if t.text == "and" => i += 1,
            Some(t) => {
                return Err(err(
                    t.col,
                    format!("expected `and` or `with`, found `{}`", t.text),
                ));
            }
        }
    }
    Ok(Rule {
        antecedent,
        conclusions,
        weight,
    })
}

type Prop = (usize, Vec<Hedge>, Option<usize>, usize);

/// `variable is [hedges] term` at `toks[i..]`; returns indices and the position after it.
fn proposition<'t>(
    cx: &Ctx<'_>,
    p: &PendingRule,
    toks: &[Tok<'_>],
    mut i: usize,
    lookup: impl Fn(&str) -> Option<(usize, &'t [Term])>,
    kind: &str,
) -> Result<Prop, FuzzyError> {
    let err = |col: usize, m: String| cx.err(p.line, col, m);
    let end_col = p.col + p.text.len();
    let v = toks
        .get(i)
        .ok_or_else(|| err(end_col, format!("expected an {kind} variable")))?;
    let (var, terms) = lookup(v.text)
        .ok_or_else(|| err(v.col, format!("unknown {kind} variable `{}`", v.text)))?;
    i += 1;
    match toks.get(i) {
        Some(t) if t.text == "is" => i += 1,
        Some(t) => return Err(err(t.col, format!("expected `is`, found `{}`", t.text))),
        None => return Err(err(end_col, "expected `is`".into())),
    }
    let mut hedges = Vec::new();
    while let Some(h) = toks.get(i).and_then(|t| Hedge::from_name(t.text)) {
        hedges.push(h);
        i += 1;
        if h == Hedge::Any {
            // `x is [hedges] any`: no term follows.
            return Ok((var, hedges, None, i));
        }
    }
    let t = toks
        .get(i)
        .ok_or_else(|| err(end_col, format!("expected a term of `{}`", v.text)))?;
    // The last term of that name, as fuzzylite's `{t.name: t for t in terms}` picks it.
    let term = terms
        .iter()
        .rposition(|x| x.name == t.text)
        .ok_or_else(|| {
            let names: Vec<&str> = terms.iter().map(|x| x.name.as_str()).collect();
            err(
                t.col,
                format!(
                    "`{}` has no term `{}` (terms: {})",
                    v.text,
                    t.text,
                    names.join(", ")
                ),
            )
        })?;
    Ok((var, hedges, Some(term), i + 1))
}

/// Deepest parenthesis nesting a rule may use.
const MAX_NESTING: usize = 32;

type Level =
    fn(&Ctx<'_>, &Engine, &PendingRule, &[Tok<'_>], &mut usize) -> Result<Expr, FuzzyError>;

/// One left-associative level of the antecedent grammar: `sub (word sub)*`. `or` binds
/// looser than `and`, as in fuzzylite.
#[allow(clippy::too_many_arguments)]
fn parse_level(
    cx: &Ctx<'_>,
    e: &Engine,
    p: &PendingRule,
    toks: &[Tok<'_>],
    pos: &mut usize,
    word: &str,
    sub: Level,
    join: fn(Box<Expr>, Box<Expr>) -> Expr,
) -> Result<Expr, FuzzyError> {
    let mut left = sub(cx, e, p, toks, pos)?;
    while toks.get(*pos).is_some_and(|t| t.text == word) {
        *pos += 1;
        let right = sub(cx, e, p, toks, pos)?;
        left = join(Box::new(left), Box::new(right));
    }
    Ok(left)
}

fn parse_or(
    cx: &Ctx<'_>,
    e: &Engine,
    p: &PendingRule,
    toks: &[Tok<'_>],
    pos: &mut usize,
) -> Result<Expr, FuzzyError> {
    parse_level(cx, e, p, toks, pos, "or", parse_and, Expr::Or)
}

fn parse_and(
    cx: &Ctx<'_>,
    e: &Engine,
    p: &PendingRule,
    toks: &[Tok<'_>],
    pos: &mut usize,
) -> Result<Expr, FuzzyError> {
    parse_level(cx, e, p, toks, pos, "and", parse_atom, Expr::And)
}

fn parse_atom(
    cx: &Ctx<'_>,
    e: &Engine,
    p: &PendingRule,
    toks: &[Tok<'_>],
    pos: &mut usize,
) -> Result<Expr, FuzzyError> {
    if toks.get(*pos).is_some_and(|t| t.text == "(") {
        let open = toks[*pos].col;
        // Bound the recursion (parser and evaluation) whatever the file says.
        let depth = toks[..*pos].iter().filter(|t| t.text == "(").count()
            - toks[..*pos].iter().filter(|t| t.text == ")").count();
        if depth >= MAX_NESTING {
            return Err(cx.err(
                p.line,
                open,
                format!("parentheses nested deeper than {MAX_NESTING}"),
            ));
        }
        *pos += 1;
        let inner = parse_or(cx, e, p, toks, pos)?;
        if toks.get(*pos).is_some_and(|t| t.text == ")") {
            *pos += 1;
            return Ok(inner);
        }
        return Err(cx.err(p.line, open, "unclosed `(`"));
    }
    // An output in an antecedent chains engines (fuzzylite reads inputs first, then outputs).
    let name = toks.get(*pos).map_or("", |t| t.text);
    let reads_output =
        !e.inputs.iter().any(|v| v.name == name) && e.outputs.iter().any(|v| v.name == name);
    let (variable, hedges, term, next) = proposition(
        cx,
        p,
        toks,
        *pos,
        |name| {
            if reads_output {
                let k = e.outputs.iter().position(|v| v.name == name)?;
                return Some((k, &e.outputs[k].terms[..]));
            }
            e.inputs
                .iter()
                .position(|v| v.name == name)
                .map(|k| (k, &e.inputs[k].terms[..]))
        },
        "input or output",
    )?;
    *pos = next;
    Ok(if reads_output {
        Expr::IsOutput {
            output: variable,
            hedges,
            term,
        }
    } else {
        Expr::Is {
            variable,
            hedges,
            term,
        }
    })
}
