//! Reading a `.fis` file into an engine: its sections, then [System], the variables and the
//! rules, each error with its line and column.

use crate::rules::Conclusion;
use crate::{
    Activation, Defuzzifier, Engine, Expr, FuzzyError, Hedge, InputVariable, OutputVariable, Rule,
    RuleBlock, SNorm, Shape, TNorm, Term, WeightedType,
};

use super::{FIS_SNORMS, FIS_TNORMS};

/// A variable read from a FIS section: name, range, terms.
type FisVariable = (String, (f64, f64), Vec<Term>);

struct Section {
    name: String,
    line: usize,
    keys: Vec<(String, String, usize, usize)>,
}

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
}
