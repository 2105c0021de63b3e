//! MATLAB `.fis` files: import, and export where the engine maps onto what the format can say.
//! Anything that does not map is named in the error.

use std::fmt::Write as _;

use crate::rules::Conclusion;
use crate::{
    Activation, Defuzzifier, Engine, Expr, FuzzyError, Hedge, InputVariable, OutputVariable, Rule,
    RuleBlock, SNorm, Shape, TNorm, Term, WeightedType,
};

/// A variable read from a FIS section: name, range, terms.
type FisVariable = (String, (f64, f64), Vec<Term>);

struct Section {
    name: String,
    line: usize,
    keys: Vec<(String, String, usize, usize)>,
}

/// FIS names of the norms and defuzzifiers that map both ways.
const FIS_TNORMS: [(&str, TNorm); 2] = [("min", TNorm::Minimum), ("prod", TNorm::AlgebraicProduct)];
const FIS_SNORMS: [(&str, SNorm); 3] = [
    ("max", SNorm::Maximum),
    ("probor", SNorm::AlgebraicSum),
    ("sum", SNorm::UnboundedSum),
];

fn names<T>(table: &[(&str, T)]) -> String {
    table.iter().map(|t| t.0).collect::<Vec<_>>().join(", ")
}

fn err(source: &str, line: usize, column: usize, message: impl Into<String>) -> FuzzyError {
    FuzzyError::Parse {
        source_name: source.to_owned(),
        line,
        column,
        message: message.into(),
    }
}

fn unquote(v: &str) -> &str {
    v.trim().trim_matches('\'')
}

/// `[a b c]` → numbers.
fn vector(v: &str) -> Option<Vec<f64>> {
    let v = v.trim();
    let inner = v.strip_prefix('[')?.strip_suffix(']')?;
    inner
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|t| !t.is_empty())
        .map(|t| t.parse().ok())
        .collect()
}

/// The file's `[Section]`s with their `Key=value` lines (the `[Rules]` lines as they are).
fn sections(text: &str, source: &str) -> Result<Vec<Section>, FuzzyError> {
    let mut sections: Vec<Section> = Vec::new();
    for (ln, raw) in text.lines().enumerate() {
        let ln = ln + 1;
        let line = raw.trim_end();
        let t = line.trim_start();
        if t.is_empty() || t.starts_with('%') || t.starts_with('#') {
            continue;
        }
        if t.starts_with('[') && t.ends_with(']') {
            sections.push(Section {
                name: t[1..t.len() - 1].to_owned(),
                line: ln,
                keys: Vec::new(),
            });
            continue;
        }
        let Some(sec) = sections.last_mut() else {
            return Err(err(source, ln, 1, format!("`{t}` before any [Section]")));
        };
        if sec.name == "Rules" {
            sec.keys
                .push((String::new(), t.to_owned(), ln, line.len() - t.len() + 1));
            continue;
        }
        let Some((k, v)) = t.split_once('=') else {
            return Err(err(
                source,
                ln,
                line.len() - t.len() + 1,
                format!("expected `Key=value`, found `{t}`"),
            ));
        };
        let col = line.len() - t.len() + k.len() + 2;
        sec.keys
            .push((k.trim().to_owned(), v.trim().to_owned(), ln, col));
    }
    Ok(sections)
}

fn get<'a>(sec: &'a Section, key: &str) -> Option<(&'a str, usize, usize)> {
    sec.keys
        .iter()
        .find(|k| k.0 == key)
        .map(|k| (k.1.as_str(), k.2, k.3))
}

fn need<'a>(
    source: &str,
    sec: &'a Section,
    key: &str,
) -> Result<(&'a str, usize, usize), FuzzyError> {
    get(sec, key).ok_or_else(|| {
        err(
            source,
            sec.line,
            1,
            format!("[{}] has no `{key}`", sec.name),
        )
    })
}

/// A [System] key naming one of `table`'s entries; absent → `default`, '' or 'none' → None.
fn operator<T: Copy>(
    source: &str,
    system: &Section,
    key: &str,
    table: &[(&str, T)],
    default: T,
) -> Result<Option<T>, FuzzyError> {
    let Some((v, l, c)) = get(system, key) else {
        return Ok(Some(default));
    };
    let v = unquote(v);
    if matches!(v, "" | "none") {
        return Ok(None);
    }
    match table.iter().find(|t| t.0 == v) {
        Some(t) => Ok(Some(t.1)),
        None => Err(err(
            source,
            l,
            c,
            format!("{key} `{v}` is not supported ({})", names(table)),
        )),
    }
}

/// `DefuzzMethod` of [System] (absent: centroid, or the weighted average for Sugeno).
fn defuzzifier(source: &str, system: &Section, sugeno: bool) -> Result<Defuzzifier, FuzzyError> {
    Ok(match get(system, "DefuzzMethod") {
        None => {
            if sugeno {
                Defuzzifier::WeightedAverage(WeightedType::TakagiSugeno)
            } else {
                Defuzzifier::Centroid {
                    resolution: crate::DEFAULT_RESOLUTION,
                }
            }
        }
        Some((v, l, c)) => {
            let r = crate::DEFAULT_RESOLUTION;
            match unquote(v) {
                "centroid" => Defuzzifier::Centroid { resolution: r },
                "bisector" => Defuzzifier::Bisector { resolution: r },
                "mom" => Defuzzifier::MeanOfMaximum { resolution: r },
                "lom" => Defuzzifier::LargestOfMaximum { resolution: r },
                "som" => Defuzzifier::SmallestOfMaximum { resolution: r },
                "wtaver" => Defuzzifier::WeightedAverage(WeightedType::TakagiSugeno),
                "wtsum" => Defuzzifier::WeightedSum(WeightedType::TakagiSugeno),
                other => {
                    return Err(err(
                        source,
                        l,
                        c,
                        format!(
                            "DefuzzMethod `{other}` is not supported (centroid, bisector, mom, lom, som, wtaver, wtsum)"
                        ),
                    ));
                }
            }
        }
    })
}

/// An `[InputN]` or `[OutputN]` section: name, range, terms.
fn variable(
    source: &str,
    sec: &Section,
    output: bool,
    sugeno: bool,
) -> Result<FisVariable, FuzzyError> {
    let vname = unquote(need(source, sec, "Name")?.0).to_owned();
    let (rv, rl, rc) = need(source, sec, "Range")?;
    let range = match vector(rv).as_deref() {
        Some([a, b]) if a.is_finite() && b.is_finite() && a < b => (*a, *b),
        _ => {
            return Err(err(
                source,
                rl,
                rc,
                format!("Range `{rv}` must be `[min max]` with min < max"),
            ));
        }
    };
    let mut terms = Vec::new();
    let mut k = 1;
    while let Some((v, l, c)) = get(sec, &format!("MF{k}")) {
        terms.push(membership(source, (v, l, c), k, output && sugeno)?);
        k += 1;
    }
    if let Some((n, l, c)) = get(sec, "NumMFs")
        && n.trim().parse::<usize>().ok() != Some(terms.len())
    {
        return Err(err(
            source,
            l,
            c,
            format!("NumMFs={n} but {} MFs are given", terms.len()),
        ));
    }
    Ok((vname, range, terms))
}

/// `MFk='name':'type',[params]` (at line `l`, column `c`); `constant` and `linear` only on a
/// Sugeno output.
fn membership(
    source: &str,
    (v, l, c): (&str, usize, usize),
    k: usize,
    sugeno_output: bool,
) -> Result<Term, FuzzyError> {
    // 'name':'type',[params]
    let parts: Vec<&str> = v.splitn(2, ':').collect();
    let (tname, rest) = match parts.as_slice() {
        [n, r] => (unquote(n), *r),
        _ => {
            return Err(err(
                source,
                l,
                c,
                format!("MF{k} `{v}` is not `'name':'type',[params]`"),
            ));
        }
    };
    let (ttype, params) = rest
        .split_once(',')
        .ok_or_else(|| err(source, l, c, format!("MF{k} `{v}` has no parameters")))?;
    let p = vector(params).ok_or_else(|| {
        err(
            source,
            l,
            c,
            format!("MF{k} parameters `{params}` are not `[numbers]`"),
        )
    })?;
    let ttype = unquote(ttype);
    let at = |i: usize| p.get(i).copied().unwrap_or(f64::NAN);
    let want = |n: usize| {
        if p.len() == n {
            Ok(())
        } else {
            Err(err(
                source,
                l,
                c,
                format!("{ttype} takes {n} parameters, found {}", p.len()),
            ))
        }
    };
    let shape = match ttype {
        "trimf" => want(3).map(|_| Shape::Triangle {
            a: at(0),
            b: at(1),
            c: at(2),
        })?,
        "trapmf" => want(4).map(|_| Shape::Trapezoid {
            a: at(0),
            b: at(1),
            c: at(2),
            d: at(3),
        })?,
        "gaussmf" => want(2).map(|_| Shape::Gaussian {
            mean: at(1),
            sd: at(0),
        })?,
        "gauss2mf" => want(4).map(|_| Shape::GaussianProduct {
            mean_a: at(1),
            sd_a: at(0),
            mean_b: at(3),
            sd_b: at(2),
        })?,
        "gbellmf" => want(3).map(|_| Shape::Bell {
            center: at(2),
            width: at(0),
            slope: at(1),
        })?,
        "sigmf" => want(2).map(|_| Shape::Sigmoid {
            inflection: at(1),
            slope: at(0),
        })?,
        "dsigmf" => want(4).map(|_| Shape::SigmoidDifference {
            left: at(1),
            rising: at(0),
            falling: at(2),
            right: at(3),
        })?,
        "psigmf" => want(4).map(|_| Shape::SigmoidProduct {
            left: at(1),
            rising: at(0),
            falling: at(2),
            right: at(3),
        })?,
        "pimf" => want(4).map(|_| Shape::PiShape {
            a: at(0),
            b: at(1),
            c: at(2),
            d: at(3),
        })?,
        "smf" => want(2).map(|_| Shape::SShape {
            start: at(0),
            end: at(1),
        })?,
        "zmf" => want(2).map(|_| Shape::ZShape {
            start: at(0),
            end: at(1),
        })?,
        "constant" if sugeno_output => want(1).map(|_| Shape::Constant { value: at(0) })?,
        "linear" if sugeno_output => Shape::Linear {
            coefficients: p.clone(),
        },
        other => {
            return Err(err(
                source,
                l,
                c,
                format!(
                    "membership function `{other}` is not supported here (trimf, trapmf, gaussmf, gauss2mf, gbellmf, sigmf, dsigmf, psigmf, pimf, smf, zmf; constant and linear for Sugeno outputs)"
                ),
            ));
        }
    };
    Ok(Term::new(tname, shape))
}

/// One `[Rules]` line, `1 2, 3 (1) : 1` (at line `ln`, column `col`).
fn rule(
    source: &str,
    text: &str,
    ln: usize,
    col: usize,
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
) -> Result<Rule, FuzzyError> {
    // "1 2, 3 (1) : 1"
    let (lhs, conn) = text.rsplit_once(':').ok_or_else(|| {
        err(
            source,
            ln,
            col,
            format!("rule `{text}` has no `: connection`"),
        )
    })?;
    let (body, weight) = lhs
        .rsplit_once('(')
        .ok_or_else(|| err(source, ln, col, format!("rule `{text}` has no `(weight)`")))?;
    let weight: f64 = weight
        .trim()
        .trim_end_matches(')')
        .trim()
        .parse()
        .map_err(|_| err(source, ln, col, format!("rule `{text}`: bad weight")))?;
    let (ants, cons) = body.split_once(',').ok_or_else(|| {
        err(
            source,
            ln,
            col,
            format!("rule `{text}` has no `,` between inputs and outputs"),
        )
    })?;
    let nums = |s: &str| -> Result<Vec<i64>, FuzzyError> {
        s.split_whitespace()
            .map(|t| {
                t.parse::<i64>().map_err(|_| {
                    err(
                        source,
                        ln,
                        col,
                        format!("rule `{text}`: `{t}` is not an index"),
                    )
                })
            })
            .collect()
    };
    let (a, c) = (nums(ants)?, nums(cons)?);
    if a.len() != inputs.len() || c.len() != outputs.len() {
        return Err(err(
            source,
            ln,
            col,
            format!(
                "rule `{text}` needs {} input and {} output indices",
                inputs.len(),
                outputs.len()
            ),
        ));
    }
    let or = match conn.trim() {
        "1" => false,
        "2" => true,
        other => {
            return Err(err(
                source,
                ln,
                col,
                format!("rule connection `{other}` is not 1 (and) or 2 (or)"),
            ));
        }
    };
    let mut expr: Option<Expr> = None;
    for (v, &i) in a.iter().enumerate() {
        if i == 0 {
            continue;
        }
        let t = i.unsigned_abs() as usize;
        if t > inputs[v].terms.len() {
            return Err(err(
                source,
                ln,
                col,
                format!("rule `{text}`: input {} has no MF{t}", v + 1),
            ));
        }
        let hedges = if i < 0 { vec![Hedge::Not] } else { Vec::new() };
        let p = Expr::Is {
            variable: v,
            hedges,
            term: Some(t - 1),
        };
        expr = Some(match expr {
            None => p,
            Some(e) if or => Expr::Or(Box::new(e), Box::new(p)),
            Some(e) => Expr::And(Box::new(e), Box::new(p)),
        });
    }
    let antecedent =
        expr.ok_or_else(|| err(source, ln, col, format!("rule `{text}` has no input")))?;
    let mut conclusions = Vec::new();
    for (o, &i) in c.iter().enumerate() {
        if i == 0 {
            continue;
        }
        let t = i.unsigned_abs() as usize;
        if t > outputs[o].terms.len() {
            return Err(err(
                source,
                ln,
                col,
                format!("rule `{text}`: output {} has no MF{t}", o + 1),
            ));
        }
        conclusions.push(Conclusion {
            output: o,
            hedges: if i < 0 { vec![Hedge::Not] } else { Vec::new() },
            term: t - 1,
        });
    }
    if conclusions.is_empty() {
        return Err(err(source, ln, col, format!("rule `{text}` has no output")));
    }
    Ok(Rule {
        antecedent,
        conclusions,
        weight,
    })
}

impl Engine {
    /// Read a MATLAB `.fis` file (Mamdani or Sugeno). Errors carry line and column.
    pub fn from_fis(text: &str, source: &str) -> Result<Self, FuzzyError> {
        let sections = sections(text, source)?;
        let system = sections
            .iter()
            .find(|s| s.name == "System")
            .ok_or_else(|| err(source, 1, 1, "no [System] section"))?;
        let name = unquote(need(source, system, "Name")?.0).to_owned();
        let (kind, kl, kc) = need(source, system, "Type")?;
        let sugeno = match unquote(kind) {
            "mamdani" => false,
            "sugeno" => true,
            other => {
                return Err(err(
                    source,
                    kl,
                    kc,
                    format!("Type `{other}` is not supported (mamdani, sugeno)"),
                ));
            }
        };
        let tnorm = |key: &str, default| operator(source, system, key, &FIS_TNORMS, default);
        let snorm = |key: &str, default| operator(source, system, key, &FIS_SNORMS, default);
        let conjunction = tnorm("AndMethod", TNorm::Minimum)?;
        let disjunction = snorm("OrMethod", SNorm::Maximum)?;
        let implication = if sugeno {
            None
        } else {
            tnorm("ImpMethod", TNorm::Minimum)?
        };
        let aggregation = if sugeno {
            None
        } else {
            snorm("AggMethod", SNorm::Maximum)?
        };
        let defuzzifier = defuzzifier(source, system, sugeno)?;
        let variables = |prefix: &str| -> Vec<&Section> {
            let mut v: Vec<&Section> = sections
                .iter()
                .filter(|s| {
                    s.name.starts_with(prefix) && s.name[prefix.len()..].parse::<usize>().is_ok()
                })
                .collect();
            v.sort_by_key(|s| s.name[prefix.len()..].parse::<usize>().unwrap_or(0));
            v
        };
        let mut inputs = Vec::new();
        for sec in variables("Input") {
            let (n, range, terms) = variable(source, sec, false, sugeno)?;
            inputs.push(InputVariable {
                name: n,
                description: String::new(),
                enabled: true,
                range,
                lock_range: false,
                terms,
            });
        }
        let mut outputs = Vec::new();
        for sec in variables("Output") {
            let (n, range, terms) = variable(source, sec, true, sugeno)?;
            let mut o = OutputVariable::new(n, range);
            o.terms = terms;
            o.aggregation = aggregation;
            o.defuzzifier = Some(defuzzifier);
            outputs.push(o);
        }
        let mut rules = Vec::new();
        if let Some(sec) = sections.iter().find(|s| s.name == "Rules") {
            for (_, text, ln, col) in &sec.keys {
                rules.push(rule(source, text, *ln, *col, &inputs, &outputs)?);
            }
        }
        let block = RuleBlock {
            name: "rules".into(),
            description: String::new(),
            enabled: true,
            conjunction,
            disjunction,
            implication,
            activation: Activation::General,
            rules,
        };
        let mut engine = Engine::new(name, inputs, outputs, vec![block]);
        engine.validate()?;
        Ok(engine)
    }

    /// Write the engine as a MATLAB `.fis` file, or name what the format cannot express.
    pub fn to_fis(&self) -> Result<String, FuzzyError> {
        let no = |what: String| FuzzyError::Invalid {
            engine: self.name.clone(),
            message: format!("cannot be written as FIS: {what}"),
        };
        let [block] = self.blocks.as_slice() else {
            return Err(no(format!(
                "{} rule blocks (FIS has one)",
                self.blocks.len()
            )));
        };
        if block.activation != Activation::General {
            return Err(no(format!(
                "activation {} (FIS fires every rule)",
                block.activation.to_fll()
            )));
        }
        let sugeno = self.outputs.iter().any(|o| {
            matches!(
                o.defuzzifier,
                Some(Defuzzifier::WeightedAverage(_) | Defuzzifier::WeightedSum(_))
            )
        });
        let t = |n: Option<TNorm>, what: &str| match n {
            None => Ok(""),
            Some(n) => FIS_TNORMS
                .iter()
                .find(|t| t.1 == n)
                .map(|t| t.0)
                .ok_or_else(|| no(format!("{what} {}", n.name()))),
        };
        let s = |n: Option<SNorm>, what: &str| match n {
            None => Ok(""),
            Some(n) => FIS_SNORMS
                .iter()
                .find(|t| t.1 == n)
                .map(|t| t.0)
                .ok_or_else(|| no(format!("{what} {}", n.name()))),
        };
        let first = self.outputs.first();
        let defuzz = match first.and_then(|o| o.defuzzifier) {
            Some(Defuzzifier::Centroid { .. } | Defuzzifier::CentroidExact) => "centroid",
            Some(Defuzzifier::Bisector { .. } | Defuzzifier::BisectorExact) => "bisector",
            Some(Defuzzifier::MeanOfMaximum { .. }) => "mom",
            Some(Defuzzifier::LargestOfMaximum { .. }) => "lom",
            Some(Defuzzifier::SmallestOfMaximum { .. }) => "som",
            Some(Defuzzifier::WeightedAverage(
                WeightedType::TakagiSugeno | WeightedType::Automatic,
            )) => "wtaver",
            Some(Defuzzifier::WeightedSum(
                WeightedType::TakagiSugeno | WeightedType::Automatic,
            )) => "wtsum",
            Some(d) => return Err(no(format!("defuzzifier {}", d.to_fll()))),
            None => "centroid",
        };
        if self.outputs.iter().any(|o| {
            o.defuzzifier != first.and_then(|f| f.defuzzifier)
                || o.aggregation != first.and_then(|f| f.aggregation)
        }) {
            return Err(no(
                "outputs with different defuzzifiers or aggregations".into()
            ));
        }
        let mut out = String::new();
        let _ = writeln!(
            out,
            "[System]\nName='{}'\nType='{}'\nVersion=2.0",
            self.name,
            if sugeno { "sugeno" } else { "mamdani" }
        );
        let _ = writeln!(
            out,
            "NumInputs={}\nNumOutputs={}\nNumRules={}",
            self.inputs.len(),
            self.outputs.len(),
            block.rules.len()
        );
        let _ = writeln!(
            out,
            "AndMethod='{}'\nOrMethod='{}'",
            t(block.conjunction, "conjunction")?,
            s(block.disjunction, "disjunction")?
        );
        let _ = writeln!(
            out,
            "ImpMethod='{}'\nAggMethod='{}'",
            t(block.implication, "implication")?,
            s(first.and_then(|o| o.aggregation), "aggregation")?
        );
        let _ = writeln!(out, "DefuzzMethod='{defuzz}'");
        let n = crate::number::format_number;
        let sections = self
            .inputs
            .iter()
            .enumerate()
            .map(|(k, v)| ("Input", k, &v.name, v.range, &v.terms))
            .chain(
                self.outputs
                    .iter()
                    .enumerate()
                    .map(|(k, v)| ("Output", k, &v.name, v.range, &v.terms)),
            );
        for (kind, k, name, range, terms) in sections {
            let _ = writeln!(
                out,
                "\n[{kind}{}]\nName='{name}'\nRange=[{} {}]\nNumMFs={}",
                k + 1,
                n(range.0),
                n(range.1),
                terms.len()
            );
            for (j, t) in terms.iter().enumerate() {
                let _ = writeln!(out, "MF{}={}", j + 1, fis_membership(t).map_err(no)?);
            }
        }
        let _ = writeln!(out, "\n[Rules]");
        for (r, rule) in block.rules.iter().enumerate() {
            let line = fis_rule(rule, self.inputs.len(), self.outputs.len())
                .map_err(|m| no(format!("rule {}: {m}", r + 1)))?;
            let _ = writeln!(out, "{line}");
        }
        Ok(out)
    }
}

/// A term as a FIS membership function, `'name':'type',[params]`, or what the format cannot
/// say of it.
fn fis_membership(t: &Term) -> Result<String, String> {
    let n = crate::number::format_number;
    if t.height != 1.0 {
        return Err(format!("term `{}` has height {}", t.name, t.height));
    }
    let (kind, p): (&str, Vec<f64>) = match t.shape {
        Shape::Triangle { a, b, c } => ("trimf", vec![a, b, c]),
        Shape::Trapezoid { a, b, c, d } => ("trapmf", vec![a, b, c, d]),
        Shape::Gaussian { mean, sd } => ("gaussmf", vec![sd, mean]),
        Shape::GaussianProduct {
            mean_a,
            sd_a,
            mean_b,
            sd_b,
        } => ("gauss2mf", vec![sd_a, mean_a, sd_b, mean_b]),
        Shape::Bell {
            center,
            width,
            slope,
        } => ("gbellmf", vec![width, slope, center]),
        Shape::Sigmoid { inflection, slope } => ("sigmf", vec![slope, inflection]),
        Shape::SigmoidDifference {
            left,
            rising,
            falling,
            right,
        } => ("dsigmf", vec![rising, left, falling, right]),
        Shape::SigmoidProduct {
            left,
            rising,
            falling,
            right,
        } => ("psigmf", vec![rising, left, falling, right]),
        Shape::PiShape { a, b, c, d } => ("pimf", vec![a, b, c, d]),
        Shape::SShape { start, end } => ("smf", vec![start, end]),
        Shape::ZShape { start, end } => ("zmf", vec![start, end]),
        Shape::Constant { value } => ("constant", vec![value]),
        Shape::Linear { ref coefficients } => ("linear", coefficients.clone()),
        _ => {
            return Err(format!(
                "term `{}` is a {} (no MATLAB equivalent)",
                t.name,
                t.class()
            ));
        }
    };
    if p.iter().any(|v| !v.is_finite()) {
        return Err(format!(
            "term `{}` has an infinite parameter (a shoulder); give it a finite foot outside the range",
            t.name
        ));
    }
    Ok(format!(
        "'{}':'{kind}',[{}]",
        t.name,
        p.iter().map(|v| n(*v)).collect::<Vec<_>>().join(" ")
    ))
}

/// A rule as a FIS `[Rules]` line, `1 2, 3 (1) : 1`, or what the format cannot say of it.
fn fis_rule(rule: &Rule, inputs: usize, outputs: usize) -> Result<String, String> {
    let n = crate::number::format_number;
    let mut idx = vec![0i64; inputs];
    let mut connection = None;
    flatten(&rule.antecedent, &mut idx, &mut connection)?;
    let mut cons = vec![0i64; outputs];
    for c in &rule.conclusions {
        let sign = match c.hedges.as_slice() {
            [] => 1,
            [Hedge::Not] => -1,
            _ => return Err("a consequent hedge other than `not`".into()),
        };
        cons[c.output] = sign * (c.term as i64 + 1);
    }
    let join = |v: &[i64]| v.iter().map(i64::to_string).collect::<Vec<_>>().join(" ");
    Ok(format!(
        "{}, {} ({}) : {}",
        join(&idx),
        join(&cons),
        n(rule.weight),
        if connection == Some(true) { 2 } else { 1 }
    ))
}

/// A rule antecedent as FIS indices: all `and` or all `or`, each input at most once,
/// `not` the only hedge.
fn flatten(e: &Expr, idx: &mut [i64], connection: &mut Option<bool>) -> Result<(), String> {
    match e {
        Expr::IsOutput { .. } => Err("a rule that reads an output has no FIS equivalent".into()),
        Expr::Is {
            variable,
            hedges,
            term,
        } => {
            let Some(t) = term else {
                return Err("`any` has no FIS equivalent".into());
            };
            let sign = match hedges.as_slice() {
                [] => 1,
                [Hedge::Not] => -1,
                _ => return Err("hedges other than `not`".into()),
            };
            if idx[*variable] != 0 {
                return Err("an input appears twice".into());
            }
            idx[*variable] = sign * (*t as i64 + 1);
            Ok(())
        }
        Expr::And(a, b) | Expr::Or(a, b) => {
            let or = matches!(e, Expr::Or(..));
            if connection.is_some_and(|c| c != or) {
                return Err("mixes `and` and `or`".into());
            }
            *connection = Some(or);
            flatten(a, idx, connection)?;
            flatten(b, idx, connection)
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::Engine;

    /// MATLAB's tipper example, as documented by MathWorks.
    const TIPPER: &str = "\
[System]
Name='tipper'
Type='mamdani'
Version=2.0
NumInputs=2
NumOutputs=1
NumRules=3
AndMethod='min'
OrMethod='max'
ImpMethod='min'
AggMethod='max'
DefuzzMethod='centroid'

[Input1]
Name='service'
Range=[0 10]
NumMFs=3
MF1='poor':'gaussmf',[1.5 0]
MF2='good':'gaussmf',[1.5 5]
MF3='excellent':'gaussmf',[1.5 10]

[Input2]
Name='food'
Range=[0 10]
NumMFs=2
MF1='rancid':'trapmf',[0 0 1 3]
MF2='delicious':'trapmf',[7 9 10 10]

[Output1]
Name='tip'
Range=[0 30]
NumMFs=3
MF1='cheap':'trimf',[0 5 10]
MF2='average':'trimf',[10 15 20]
MF3='generous':'trimf',[20 25 30]

[Rules]
1 1, 1 (1) : 2
2 0, 2 (1) : 1
3 2, 3 (1) : 2
";

    const TIPPER_FLL: &str = "\
Engine: tipper
InputVariable: service
  range: 0 10
  term: poor Gaussian 0 1.5
  term: good Gaussian 5 1.5
  term: excellent Gaussian 10 1.5
InputVariable: food
  range: 0 10
  term: rancid Trapezoid 0 0 1 3
  term: delicious Trapezoid 7 9 10 10
OutputVariable: tip
  range: 0 30
  aggregation: Maximum
  defuzzifier: Centroid 1000
  term: cheap Triangle 0 5 10
  term: average Triangle 10 15 20
  term: generous Triangle 20 25 30
RuleBlock: rules
  conjunction: Minimum
  disjunction: Maximum
  implication: Minimum
  activation: General
  rule: if service is poor or food is rancid then tip is cheap
  rule: if service is good then tip is average
  rule: if service is excellent or food is delicious then tip is generous
";

    #[test]
    fn tipper_imports_as_the_equivalent_fll() {
        let mut fis = Engine::from_fis(TIPPER, "tipper.fis").expect("imports");
        let mut fll = Engine::from_fll(TIPPER_FLL, "tipper.fll").expect("loads");
        let (mut a, mut b) = ([0.0], [0.0]);
        for x in [[1.0, 2.0], [5.0, 5.0], [9.0, 9.5], [2.5, 8.0]] {
            fis.process(&x, &mut a).expect("arity");
            fll.process(&x, &mut b).expect("arity");
            assert_eq!(a, b, "{x:?}");
        }
        // A mediocre meal with poor service earns a cheap tip.
        fis.process(&[1.0, 2.0], &mut a).expect("arity");
        assert!(a[0] > 4.0 && a[0] < 7.0, "{}", a[0]);
    }

    #[test]
    fn fis_round_trip() {
        let engine = Engine::from_fis(TIPPER, "tipper.fis").expect("imports");
        let text = engine.to_fis().expect("exports");
        let back = Engine::from_fis(&text, "written.fis").expect("reads back");
        assert_eq!(back, engine, "{text}");
    }

    #[test]
    fn unsupported_parts_are_named() {
        let e = Engine::from_fis(&TIPPER.replace("gaussmf", "mygaussmf"), "t.fis").unwrap_err();
        assert!(
            e.to_string().contains("t.fis:18:5") && e.to_string().contains("mygaussmf"),
            "{e}"
        );
        let e =
            Engine::from_fis(&TIPPER.replace("Type='mamdani'", "Type='tsk'"), "t.fis").unwrap_err();
        assert!(e.to_string().contains("tsk"), "{e}");
        let e = Engine::from_fis(&TIPPER.replace("1 1, 1 (1) : 2", "1 9, 1 (1) : 2"), "t.fis")
            .unwrap_err();
        assert!(e.to_string().contains("MF9"), "{e}");
        // Export names what FIS cannot say.
        let seed = Engine::from_fll(
            include_str!("../../../assets/fuzzy/seed000_joint_velocity.fll"),
            "s",
        )
        .expect("loads");
        let e = seed.to_fis().unwrap_err();
        assert!(
            e.to_string().contains("cannot be written as FIS")
                && e.to_string().contains("infinite"),
            "{e}"
        );
        let mixed =
            Engine::from_fll(include_str!("../tests/fixtures/mixed.fll"), "m").expect("loads");
        let e = mixed.to_fis().unwrap_err();
        assert!(e.to_string().contains("cannot be written as FIS"), "{e}");
    }
}
