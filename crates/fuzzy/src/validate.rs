//! `Engine::validate`: check an engine and prepare it for `process`.

use crate::antecedent::count_ops;
use crate::defuzzify::WeightedType;
use crate::{Defuzzifier, Engine, FuzzyError, SNorm, TNorm, Term};

impl Engine {
    /// Check the engine and prepare it for `process`: every rule's operators exist, every
    /// range is finite and non-empty, no term parameter is NaN, every output's defuzzifier
    /// fits its terms. Called by the readers; call it after building or editing an engine by
    /// hand.
    pub fn validate(&mut self) -> Result<(), FuzzyError> {
        if let Err(message) = self.resolve_functions() {
            return Err(FuzzyError::Invalid {
                engine: self.name.clone(),
                message,
            });
        }
        let bad = |message: String| FuzzyError::Invalid {
            engine: self.name.clone(),
            message,
        };
        let check_terms = |kind: &str, name: &str, range: (f64, f64), terms: &[Term]| {
            if !(range.0.is_finite() && range.1.is_finite() && range.0 <= range.1) {
                return Err(format!(
                    "{kind} `{name}`: range {} {} is reversed or not finite",
                    range.0, range.1
                ));
            }
            for t in terms {
                if t.parameters().iter().any(|p| p.is_nan()) || !t.height.is_finite() {
                    return Err(format!(
                        "{kind} `{name}`: term `{}` has a NaN parameter",
                        t.name
                    ));
                }
            }
            Ok(())
        };
        for v in &self.inputs {
            check_terms("input", &v.name, v.range, &v.terms).map_err(bad)?;
            if let Some(t) = v
                .terms
                .iter()
                .find(|t| matches!(t.shape, crate::Shape::Linear { .. }))
            {
                return Err(bad(format!(
                    "input `{}`: term `{}` is Linear, which only outputs can have",
                    v.name, t.name
                )));
            }
        }
        let n_inputs = self.inputs.len();
        for v in &mut self.outputs {
            check_terms("output", &v.name, v.range, &v.terms).map_err(bad)?;
            for t in &v.terms {
                if let crate::Shape::Linear { coefficients } = &t.shape
                    && coefficients.len() != n_inputs
                    && coefficients.len() != n_inputs + 1
                {
                    return Err(bad(format!(
                        "output `{}`: Linear term `{}` has {} coefficients; the engine has {n_inputs} inputs (give {n_inputs} or {})",
                        v.name,
                        t.name,
                        coefficients.len(),
                        n_inputs + 1
                    )));
                }
            }
            // Resolve an automatic weighted type once, from the terms (fuzzylite infers it
            // from the activated terms at each evaluation and fails there on a mix).
            if let Some(
                Defuzzifier::WeightedAverage(WeightedType::Automatic)
                | Defuzzifier::WeightedSum(WeightedType::Automatic),
            ) = v.defuzzifier
            {
                let tsk = v.terms.iter().all(Term::is_takagi_sugeno);
                let mono = v.terms.iter().all(Term::is_monotonic);
                let t = match (tsk, mono) {
                    (true, _) => WeightedType::TakagiSugeno,
                    (false, true) => WeightedType::Tsukamoto,
                    _ => {
                        return Err(bad(format!(
                            "output `{}`: a weighted defuzzifier needs all terms Constant/Linear (Takagi–Sugeno) or all monotonic (Tsukamoto)",
                            v.name
                        )));
                    }
                };
                v.defuzzifier = v.defuzzifier.map(|d| match d {
                    Defuzzifier::WeightedAverage(_) => Defuzzifier::WeightedAverage(t),
                    _ => Defuzzifier::WeightedSum(t),
                });
            }
        }
        let bad = |message: String| FuzzyError::Invalid {
            engine: self.name.clone(),
            message,
        };
        for block in &self.blocks {
            for (k, rule) in block.rules.iter().enumerate() {
                let place = format!("rule block `{}` rule {}", block.name, k + 1);
                let (ands, ors) = count_ops(&rule.antecedent);
                if ands > 0 && block.conjunction.is_none() {
                    return Err(bad(format!(
                        "{place} uses `and` but the block has no conjunction"
                    )));
                }
                if ors > 0 && block.disjunction.is_none() {
                    return Err(bad(format!(
                        "{place} uses `or` but the block has no disjunction"
                    )));
                }
                if !rule.weight.is_finite() {
                    return Err(bad(format!("{place} has weight {}", rule.weight)));
                }
                for c in &rule.conclusions {
                    let out = &self.outputs[c.output];
                    let Some(d) = out.defuzzifier else {
                        return Err(bad(format!("output `{}` has no defuzzifier", out.name)));
                    };
                    if d.is_integral() {
                        if out.range.0 >= out.range.1 {
                            return Err(bad(format!(
                                "output `{}`: range {} {} is empty, which {} cannot integrate",
                                out.name,
                                out.range.0,
                                out.range.1,
                                d.class()
                            )));
                        }
                        if out.aggregation.is_none() {
                            return Err(bad(format!(
                                "output `{}` has no aggregation for its {} defuzzifier",
                                out.name,
                                d.class()
                            )));
                        }
                        if block.implication.is_none() {
                            return Err(bad(format!(
                                "{place}: the block has no implication, which {} on `{}` needs",
                                d.class(),
                                out.name
                            )));
                        }
                    }
                }
            }
        }
        for out in &self.outputs {
            if let Some(r) = out.defuzzifier.and_then(Defuzzifier::resolution)
                && r == 0
            {
                return Err(bad(format!(
                    "output `{}`: resolution must be at least 1",
                    out.name
                )));
            }
        }
        // The sampled centroid can go piece by piece when the aggregated set is a max of
        // clipped or scaled piecewise-linear terms.
        let mut implications = self.blocks.iter().filter_map(|b| b.implication);
        let one_implication = match implications.next() {
            None => None,
            Some(first) => implications.all(|i| i == first).then_some(first),
        };
        for out in &mut self.outputs {
            out.piecewise = out.aggregation == Some(SNorm::Maximum)
                && matches!(
                    one_implication,
                    Some(TNorm::Minimum | TNorm::AlgebraicProduct)
                )
                && out
                    .terms
                    .iter()
                    .all(|t| t.is_piecewise_linear() && t.height >= 0.0);
        }
        for out in &mut self.outputs {
            // A conclusion of degree 0 adds imp(0, μ) = 0 to the aggregation: nothing, for
            // Maximum with Minimum or product implications over terms that are never negative
            // or NaN (a BoundedDifference implication or a NormalizedSum aggregation can turn
            // that 0 into something when a term's height passes 1).
            let zero_is_nothing = |i: Option<TNorm>| {
                matches!(i, None | Some(TNorm::Minimum | TNorm::AlgebraicProduct))
            };
            out.skip_zero = out.defuzzifier.is_some_and(Defuzzifier::is_integral)
                && out.aggregation == Some(SNorm::Maximum)
                && self.blocks.iter().all(|b| zero_is_nothing(b.implication))
                && out.terms.iter().all(Term::never_negative);
        }
        let rule_count: usize = self
            .blocks
            .iter()
            .map(|b| b.rules.iter().map(|r| r.conclusions.len()).sum::<usize>())
            .sum();
        let max_rules = self.blocks.iter().map(|b| b.rules.len()).max().unwrap_or(0);
        for out in &mut self.outputs {
            out.acts = Vec::with_capacity(rule_count);
        }
        self.values = vec![0.0; self.inputs.len()];
        self.out_values = self.outputs.iter().map(|o| o.value).collect();
        self.antecedents.prepare(&self.inputs, &self.blocks);
        self.degrees = vec![0.0; max_rules];
        self.order = Vec::with_capacity(max_rules);
        Ok(())
    }

    /// Bind every `Function` term's variable names to this engine's variables.
    fn resolve_functions(&mut self) -> Result<(), String> {
        let inputs: Vec<String> = self.inputs.iter().map(|v| v.name.clone()).collect();
        let outputs: Vec<String> = self.outputs.iter().map(|v| v.name.clone()).collect();
        let (i, o): (Vec<&str>, Vec<&str>) = (
            inputs.iter().map(String::as_str).collect(),
            outputs.iter().map(String::as_str).collect(),
        );
        let terms = self
            .inputs
            .iter_mut()
            .map(|v| (&v.name, &mut v.terms))
            .chain(self.outputs.iter_mut().map(|v| (&v.name, &mut v.terms)));
        for (var, terms) in terms {
            for t in terms.iter_mut() {
                if let crate::Shape::Function { formula } = &mut t.shape {
                    // fuzzylite reserves `x` for the point of evaluation.
                    if i.contains(&"x") || o.contains(&"x") {
                        return Err(format!(
                            "`{var}`: Function term `{}` cannot be used in an engine with a variable named `x`",
                            t.name
                        ));
                    }
                    formula
                        .resolve(&i, &o)
                        .map_err(|m| format!("`{var}`: Function term `{}`: {m}", t.name))?;
                }
            }
        }
        Ok(())
    }
}
