//! Writing an engine as a `.fis` file, or naming what the format cannot say.

use std::fmt::Write as _;

use crate::{
    Activation, Defuzzifier, Engine, Expr, FuzzyError, Hedge, Rule, SNorm, Shape, TNorm, Term,
    WeightedType,
};

use super::{FIS_SNORMS, FIS_TNORMS};

impl Engine {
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
