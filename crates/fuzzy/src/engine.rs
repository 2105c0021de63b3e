//! The inference engine: variables, rules and `process`.

use crate::defuzzify::{self, Activation, ExactScratch};
use crate::{Defuzzifier, FuzzyError, Hedge, SNorm, TNorm, Term};

/// An input linguistic variable.
#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    /// Name used in rules.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Disabled variables are ignored by fuzzylite's exporter only; kept for round trips.
    pub enabled: bool,
    /// Range of the universe.
    pub range: (f64, f64),
    /// Clip inputs to the range before fuzzifying.
    pub lock_range: bool,
    /// Terms.
    pub terms: Vec<Term>,
}

/// An output linguistic variable.
#[derive(Debug, Clone)]
pub struct OutputVariable {
    /// Name used in rules.
    pub name: String,
    /// Free text.
    pub description: String,
    /// A disabled output collects no activations and keeps its value.
    pub enabled: bool,
    /// Range of the universe (the defuzzifier integrates over it).
    pub range: (f64, f64),
    /// Clip the defuzzified value to the range.
    pub lock_range: bool,
    /// How activated terms combine.
    pub aggregation: Option<SNorm>,
    /// How the aggregated set becomes a number.
    pub defuzzifier: Option<Defuzzifier>,
    /// Value when defuzzification gives NaN (no rule fired); NaN for none.
    pub default: f64,
    /// Keep the previous value when defuzzification gives NaN.
    pub lock_previous: bool,
    /// Terms.
    pub terms: Vec<Term>,
    value: f64,
    implication: Option<TNorm>,
    acts: Vec<Activation>,
    scratch: ExactScratch,
}

impl OutputVariable {
    /// An enabled output with no terms, Maximum aggregation, Centroid 1000 and default NaN.
    pub fn new(name: impl Into<String>, range: (f64, f64)) -> Self {
        Self {
            name: name.into(),
            description: String::new(),
            enabled: true,
            range,
            lock_range: false,
            aggregation: Some(SNorm::Maximum),
            defuzzifier: Some(Defuzzifier::Centroid {
                resolution: defuzzify::DEFAULT_RESOLUTION,
            }),
            default: f64::NAN,
            lock_previous: false,
            terms: Vec::new(),
            value: f64::NAN,
            implication: None,
            acts: Vec::new(),
            scratch: ExactScratch::default(),
        }
    }

    /// The value committed by the last `process`.
    pub fn value(&self) -> f64 {
        self.value
    }

    fn defuzzify(&mut self) -> f64 {
        if !self.enabled {
            return self.value;
        }
        let raw = match (self.defuzzifier, self.aggregation, self.implication) {
            (_, _, _) if self.acts.is_empty() => f64::NAN,
            (Some(Defuzzifier::Centroid { resolution }), Some(agg), Some(imp)) => {
                defuzzify::sampled_centroid(
                    &self.terms,
                    &self.acts,
                    imp,
                    agg,
                    self.range,
                    resolution,
                )
            }
            (Some(Defuzzifier::CentroidExact), Some(_), Some(imp)) => defuzzify::exact_centroid(
                &self.terms,
                &self.acts,
                imp,
                self.range,
                &mut self.scratch,
            ),
            _ => f64::NAN,
        };
        let mut v = raw;
        if self.lock_previous && v.is_nan() {
            v = self.value;
        }
        if v.is_nan() && !self.default.is_nan() {
            v = self.default;
        }
        if self.lock_range && !v.is_nan() {
            v = v.clamp(self.range.0, self.range.1);
        }
        self.value = v;
        v
    }
}

impl PartialEq for OutputVariable {
    fn eq(&self, o: &Self) -> bool {
        let same_default =
            self.default == o.default || (self.default.is_nan() && o.default.is_nan());
        self.name == o.name
            && self.description == o.description
            && self.enabled == o.enabled
            && self.range == o.range
            && self.lock_range == o.lock_range
            && self.aggregation == o.aggregation
            && self.defuzzifier == o.defuzzifier
            && same_default
            && self.lock_previous == o.lock_previous
            && self.terms == o.terms
    }
}

/// The antecedent of a rule.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// `variable is [hedges] term`.
    Is {
        /// Input variable index.
        variable: usize,
        /// Hedges, outermost first.
        hedges: Vec<Hedge>,
        /// Term index within the variable.
        term: usize,
    },
    /// Conjunction.
    And(Box<Expr>, Box<Expr>),
    /// Disjunction.
    Or(Box<Expr>, Box<Expr>),
}

/// One `then` clause: `output is [hedges] term`.
#[derive(Debug, Clone, PartialEq)]
pub struct Conclusion {
    /// Output variable index.
    pub output: usize,
    /// Hedges, outermost first.
    pub hedges: Vec<Hedge>,
    /// Term index within the output.
    pub term: usize,
}

/// A rule: `if antecedent then conclusions [with weight]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// The condition.
    pub antecedent: Expr,
    /// What it implies.
    pub conclusions: Vec<Conclusion>,
    /// Weight multiplying the activation degree (fuzzylite's `with`).
    pub weight: f64,
}

/// A block of rules sharing operators.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBlock {
    /// Name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Disabled blocks do not fire.
    pub enabled: bool,
    /// Operator for `and`.
    pub conjunction: Option<TNorm>,
    /// Operator for `or`.
    pub disjunction: Option<SNorm>,
    /// How a rule's degree shapes its consequent term.
    pub implication: Option<TNorm>,
    /// The rules.
    pub rules: Vec<Rule>,
}

/// A fuzzy inference engine (Mamdani).
#[derive(Debug, Clone, PartialEq)]
pub struct Engine {
    /// Name.
    pub name: String,
    /// Free text.
    pub description: String,
    /// Inputs, in the order `process` takes them.
    pub inputs: Vec<InputVariable>,
    /// Outputs, in the order `process` writes them.
    pub outputs: Vec<OutputVariable>,
    /// Rule blocks.
    pub blocks: Vec<RuleBlock>,
}

impl Engine {
    /// Check the engine and prepare it for `process`: every rule's operators exist, every
    /// range is finite and non-empty, no term parameter is NaN. Called by the FLL reader;
    /// call it after building or editing an engine by hand.
    pub fn validate(&mut self) -> Result<(), FuzzyError> {
        let bad = |message: String| FuzzyError::Invalid {
            engine: self.name.clone(),
            message,
        };
        let check_terms = |kind: &str, name: &str, range: (f64, f64), terms: &[Term]| {
            if !(range.0.is_finite() && range.1.is_finite() && range.0 < range.1) {
                return Err(format!(
                    "{kind} `{name}`: range {} {} is empty or not finite",
                    range.0, range.1
                ));
            }
            for t in terms {
                if t.shape.parameters().iter().any(|p| p.is_nan()) || !t.height.is_finite() {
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
        }
        for v in &self.outputs {
            check_terms("output", &v.name, v.range, &v.terms).map_err(bad)?;
        }
        let mut implication_of: Vec<Option<TNorm>> = vec![None; self.outputs.len()];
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
                let imp = block
                    .implication
                    .ok_or_else(|| bad(format!("{place}: the block has no implication")))?;
                for c in &rule.conclusions {
                    let out = &self.outputs[c.output];
                    if out.aggregation.is_none() {
                        return Err(bad(format!("output `{}` has no aggregation", out.name)));
                    }
                    if out.defuzzifier.is_none() {
                        return Err(bad(format!("output `{}` has no defuzzifier", out.name)));
                    }
                    match implication_of[c.output] {
                        Some(other) if other != imp => {
                            return Err(bad(format!(
                                "output `{}` is implied with both {} and {}",
                                out.name,
                                other.name(),
                                imp.name()
                            )));
                        }
                        _ => implication_of[c.output] = Some(imp),
                    }
                }
            }
        }
        let rule_count: usize = self.blocks.iter().map(|b| b.rules.len()).sum();
        for (out, imp) in self.outputs.iter_mut().zip(implication_of) {
            out.implication = imp;
            out.acts = Vec::with_capacity(rule_count);
            if let Some(Defuzzifier::Centroid { resolution: 0 }) = out.defuzzifier {
                return Err(FuzzyError::Invalid {
                    engine: self.name.clone(),
                    message: format!("output `{}`: resolution must be at least 1", out.name),
                });
            }
        }
        Ok(())
    }

    /// Set every output's sampled centroid resolution.
    pub fn set_resolution(&mut self, resolution: usize) {
        for o in &mut self.outputs {
            o.defuzzifier = Some(Defuzzifier::Centroid {
                resolution: resolution.max(1),
            });
        }
    }

    /// Switch every output to the exact centroid, or say why it cannot be.
    pub fn set_exact(&mut self) -> Result<(), FuzzyError> {
        for o in &mut self.outputs {
            if o.aggregation != Some(SNorm::Maximum) {
                return Err(FuzzyError::NotExact {
                    output: o.name.clone(),
                    needs: "Maximum aggregation",
                    has: o.aggregation.map_or("none", SNorm::name).to_owned(),
                });
            }
            o.defuzzifier = Some(Defuzzifier::CentroidExact);
        }
        Ok(())
    }

    /// Names of the inputs, in `process` order.
    pub fn input_names(&self) -> impl Iterator<Item = &str> {
        self.inputs.iter().map(|v| v.name.as_str())
    }

    /// Names of the outputs, in `process` order.
    pub fn output_names(&self) -> impl Iterator<Item = &str> {
        self.outputs.iter().map(|v| v.name.as_str())
    }

    /// Evaluate the engine: `inputs` in input order, results written to `outputs` in output
    /// order. Allocates nothing (for the exact centroid: nothing once warm).
    pub fn process(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), FuzzyError> {
        if inputs.len() != self.inputs.len() {
            return Err(FuzzyError::Arity {
                what: "inputs",
                expected: self.inputs.len(),
                got: inputs.len(),
            });
        }
        if outputs.len() != self.outputs.len() {
            return Err(FuzzyError::Arity {
                what: "outputs",
                expected: self.outputs.len(),
                got: outputs.len(),
            });
        }
        for o in &mut self.outputs {
            o.acts.clear();
        }
        for block in self.blocks.iter().filter(|b| b.enabled) {
            for rule in &block.rules {
                let degree =
                    rule.weight * activation(&rule.antecedent, &self.inputs, inputs, block);
                for c in &rule.conclusions {
                    let out = &mut self.outputs[c.output];
                    if !out.enabled {
                        continue;
                    }
                    let d = c.hedges.iter().rev().fold(degree, |d, h| h.apply(d));
                    // A zero degree adds nothing under any supported norm.
                    if d != 0.0 {
                        out.acts.push((c.term, d));
                    }
                }
            }
        }
        for (o, y) in self.outputs.iter_mut().zip(outputs.iter_mut()) {
            *y = o.defuzzify();
        }
        Ok(())
    }

    /// Forget previous outputs (for `lock-previous`).
    pub fn reset(&mut self) {
        for o in &mut self.outputs {
            o.value = f64::NAN;
        }
    }
}

fn count_ops(e: &Expr) -> (usize, usize) {
    match e {
        Expr::Is { .. } => (0, 0),
        Expr::And(a, b) | Expr::Or(a, b) => {
            let (a1, o1) = count_ops(a);
            let (a2, o2) = count_ops(b);
            let here = matches!(e, Expr::And(..));
            (a1 + a2 + here as usize, o1 + o2 + (!here) as usize)
        }
    }
}

fn activation(e: &Expr, vars: &[InputVariable], x: &[f64], block: &RuleBlock) -> f64 {
    match e {
        Expr::Is {
            variable,
            hedges,
            term,
        } => {
            let v = &vars[*variable];
            let mut xi = x[*variable];
            if v.lock_range && !xi.is_nan() {
                xi = xi.clamp(v.range.0, v.range.1);
            }
            let mu = v.terms[*term].membership(xi);
            hedges.iter().rev().fold(mu, |m, h| h.apply(m))
        }
        // `validate` guarantees the operators exist for rules that use them.
        Expr::And(a, b) => block.conjunction.map_or(f64::NAN, |t| {
            t.compute(activation(a, vars, x, block), activation(b, vars, x, block))
        }),
        Expr::Or(a, b) => block.disjunction.map_or(f64::NAN, |s| {
            s.compute(activation(a, vars, x, block), activation(b, vars, x, block))
        }),
    }
}
