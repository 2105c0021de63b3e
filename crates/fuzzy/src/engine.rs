//! The inference engine: variables, rules, activation methods and `process`.
//!
//! Mamdani, Larsen (Mamdani with AlgebraicProduct implication), Takagi–Sugeno (Constant and
//! Linear outputs, weighted defuzzifiers) and Tsukamoto (monotonic outputs, weighted
//! defuzzifiers) are all this one engine with different FLL settings, as in fuzzylite.

pub use crate::activation::{Activation, Comparator};
use crate::antecedent::{Antecedents, conclude};
use crate::defuzzify::{self, Activated, ExactScratch};
use crate::function::Vars;
use crate::{Defuzzifier, FuzzyError, Hedge, SNorm, TNorm, Term};

/// An input linguistic variable.
#[derive(Debug, Clone, PartialEq)]
pub struct InputVariable {
    /// Name used in rules.
    pub name: String,
    /// Free text.
    pub description: String,
    /// A disabled input makes every proposition on it 0.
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
    /// Range of the universe (integral defuzzifiers sample it).
    pub range: (f64, f64),
    /// Clip the defuzzified value to the range.
    pub lock_range: bool,
    /// How activated terms combine.
    pub aggregation: Option<SNorm>,
    /// How the fuzzy output becomes a number.
    pub defuzzifier: Option<Defuzzifier>,
    /// Value when defuzzification gives NaN (no rule fired); NaN for none.
    pub default: f64,
    /// Keep the previous value when defuzzification gives NaN.
    pub lock_previous: bool,
    /// Terms.
    pub terms: Vec<Term>,
    pub(crate) value: f64,
    pub(crate) acts: Vec<Activated>,
    pub(crate) scratch: ExactScratch,
    /// Whether the sampled centroid may be computed piece by piece (set by `validate`).
    pub(crate) piecewise: bool,
    /// Whether a conclusion of degree 0 changes nothing and may be left out (set by
    /// `validate`): an integral defuzzifier over terms that are never NaN, where any S-norm
    /// has 0 as identity and any T-norm gives 0 at degree 0.
    pub(crate) skip_zero: bool,
    /// Whether any rule concluded on this output in the evaluation (kept apart from `acts`,
    /// which may leave the zero ones out).
    pub(crate) fired: bool,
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
            acts: Vec::new(),
            scratch: ExactScratch::default(),
            piecewise: false,
            skip_zero: false,
            fired: false,
        }
    }

    /// The value committed by the last `process`.
    pub fn value(&self) -> f64 {
        self.value
    }

    fn defuzzify(&mut self, vars: Vars<'_>) -> f64 {
        if !self.enabled {
            return self.value;
        }
        let raw = match (self.defuzzifier, self.aggregation) {
            (Some(Defuzzifier::WeightedAverage(t)), agg) => defuzzify::weighted(
                &self.terms,
                &self.acts,
                agg,
                t,
                false,
                vars,
                &mut self.scratch.groups,
            ),
            (Some(Defuzzifier::WeightedSum(t)), agg) => defuzzify::weighted(
                &self.terms,
                &self.acts,
                agg,
                t,
                true,
                vars,
                &mut self.scratch.groups,
            ),
            (_, _) if !self.fired => f64::NAN,
            (Some(Defuzzifier::CentroidExact), Some(_)) => {
                defuzzify::exact_centroid(&self.terms, &self.acts, self.range, &mut self.scratch)
            }
            (Some(Defuzzifier::BisectorExact), Some(_)) => {
                defuzzify::exact_bisector(&self.terms, &self.acts, self.range, &mut self.scratch)
            }
            (Some(Defuzzifier::Centroid { resolution }), Some(agg)) if self.piecewise => {
                defuzzify::closed_form_centroid(
                    &self.terms,
                    &self.acts,
                    self.range,
                    resolution,
                    &mut self.scratch,
                )
                .unwrap_or_else(|| {
                    defuzzify::integral(
                        Defuzzifier::Centroid { resolution },
                        &self.terms,
                        &self.acts,
                        agg,
                        self.range,
                        vars,
                        &mut self.scratch.samples,
                    )
                })
            }
            (Some(kind), Some(agg)) => defuzzify::integral(
                kind,
                &self.terms,
                &self.acts,
                agg,
                self.range,
                vars,
                &mut self.scratch.samples,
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
    /// `variable is [hedges] term`, or `variable is any` (no term).
    Is {
        /// Input variable index.
        variable: usize,
        /// Hedges, outermost first.
        hedges: Vec<Hedge>,
        /// Term index within the variable (`None` after the `any` hedge).
        term: Option<usize>,
    },
    /// `output is [hedges] term`: the term's degree activated so far in this evaluation
    /// (fuzzylite's chained engines, e.g. `SimpleDimmerChained`).
    IsOutput {
        /// Output variable index.
        output: usize,
        /// Hedges, outermost first.
        hedges: Vec<Hedge>,
        /// Term index within the output (`None` after the `any` hedge).
        term: Option<usize>,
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
    /// Which rules fire.
    pub activation: Activation,
    /// The rules.
    pub rules: Vec<Rule>,
}

/// A fuzzy inference engine.
#[derive(Debug, Clone)]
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
    pub(crate) values: Vec<f64>,
    pub(crate) degrees: Vec<f64>,
    pub(crate) order: Vec<usize>,
    /// Each output's value as `Function` terms read it during an evaluation.
    pub(crate) out_values: Vec<f64>,
    pub(crate) antecedents: Antecedents,
}

impl PartialEq for Engine {
    fn eq(&self, o: &Self) -> bool {
        self.name == o.name
            && self.description == o.description
            && self.inputs == o.inputs
            && self.outputs == o.outputs
            && self.blocks == o.blocks
    }
}

impl Engine {
    /// An engine from its parts; call [`Engine::validate`] before `process`.
    pub fn new(
        name: impl Into<String>,
        inputs: Vec<InputVariable>,
        outputs: Vec<OutputVariable>,
        blocks: Vec<RuleBlock>,
    ) -> Self {
        Self {
            name: name.into(),
            description: String::new(),
            inputs,
            outputs,
            blocks,
            values: Vec::new(),
            degrees: Vec::new(),
            order: Vec::new(),
            out_values: Vec::new(),
            antecedents: Antecedents::default(),
        }
    }

    /// Set every integral defuzzifier's resolution (weighted ones are unchanged), clamped to
    /// 1..=[`crate::MAX_RESOLUTION`].
    pub fn set_resolution(&mut self, resolution: usize) {
        let r = resolution.clamp(1, defuzzify::MAX_RESOLUTION);
        for o in &mut self.outputs {
            o.defuzzifier = o.defuzzifier.map(|d| d.with_resolution(r));
        }
    }

    /// Switch every Centroid (Bisector) output to the exact centroid (bisector), or say why it
    /// cannot be.
    pub fn set_exact(&mut self) -> Result<(), FuzzyError> {
        let implications: Vec<Option<TNorm>> = self.blocks.iter().map(|b| b.implication).collect();
        for o in &mut self.outputs {
            let exact = match o.defuzzifier {
                Some(Defuzzifier::Centroid { .. } | Defuzzifier::CentroidExact) => {
                    Defuzzifier::CentroidExact
                }
                Some(Defuzzifier::Bisector { .. } | Defuzzifier::BisectorExact) => {
                    Defuzzifier::BisectorExact
                }
                _ => Defuzzifier::CentroidExact,
            };
            if !matches!(
                o.defuzzifier,
                Some(
                    Defuzzifier::Centroid { .. }
                        | Defuzzifier::CentroidExact
                        | Defuzzifier::Bisector { .. }
                        | Defuzzifier::BisectorExact
                )
            ) {
                return Err(FuzzyError::NotExact {
                    output: o.name.clone(),
                    needs: "a Centroid or Bisector defuzzifier",
                    has: o
                        .defuzzifier
                        .map_or("none".into(), |d| d.class().to_owned()),
                });
            }
            if o.aggregation != Some(SNorm::Maximum) {
                return Err(FuzzyError::NotExact {
                    output: o.name.clone(),
                    needs: "Maximum aggregation",
                    has: o.aggregation.map_or("none", SNorm::name).to_owned(),
                });
            }
            if let Some(t) = o.terms.iter().find(|t| !t.is_piecewise_linear()) {
                return Err(FuzzyError::NotExact {
                    output: o.name.clone(),
                    needs: "piecewise-linear terms (Triangle, Trapezoid, Rectangle, Discrete)",
                    has: format!("{} `{}`", t.class(), t.name),
                });
            }
            if let Some(imp) = implications
                .iter()
                .flatten()
                .find(|i| !matches!(i, TNorm::Minimum | TNorm::AlgebraicProduct))
            {
                return Err(FuzzyError::NotExact {
                    output: o.name.clone(),
                    needs: "Minimum or AlgebraicProduct implication",
                    has: imp.name().to_owned(),
                });
            }
            let mut used = implications.iter().flatten();
            if let Some(first) = used.next()
                && used.any(|i| i != first)
            {
                return Err(FuzzyError::NotExact {
                    output: o.name.clone(),
                    needs: "one implication for all rule blocks",
                    has: "several".into(),
                });
            }
            o.defuzzifier = Some(exact);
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
    /// order. Allocates nothing once warm.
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
        if self.values.len() != self.inputs.len() {
            self.values.resize(self.inputs.len(), 0.0);
        }
        for ((v, x), var) in self.values.iter_mut().zip(inputs).zip(&self.inputs) {
            *v = if var.lock_range && !x.is_nan() {
                x.clamp(var.range.0, var.range.1)
            } else {
                *x
            };
        }
        let Engine {
            inputs: in_vars,
            outputs: out_vars,
            blocks,
            values,
            degrees: all_degrees,
            order,
            out_values,
            antecedents,
            ..
        } = self;
        if out_values.len() != out_vars.len() {
            out_values.resize(out_vars.len(), f64::NAN);
        }
        for (o, v) in out_vars.iter_mut().zip(out_values.iter_mut()) {
            o.acts.clear();
            o.fired = false;
            *v = o.value;
        }
        if !antecedents.fits(in_vars, blocks) {
            // Edited since `validate`: lay the cache out again.
            antecedents.prepare(in_vars, blocks);
        }
        antecedents.fill(
            in_vars,
            Vars {
                inputs: values,
                outputs: out_values,
            },
        );
        for (b, block) in blocks.iter().enumerate().filter(|(_, b)| b.enabled) {
            let n = block.rules.len();
            if all_degrees.len() < n {
                all_degrees.resize(n, 0.0);
            }
            // Only the rules that can fire, when the rest could conclude nothing that matters
            // (`Antecedents::sparse`).
            let sparse = if block.activation == Activation::General {
                antecedents.sparse(b, values, out_vars)
            } else {
                None
            };
            let degree = |k: usize, outs: &[OutputVariable]| {
                let vars = Vars {
                    inputs: values,
                    outputs: out_values,
                };
                antecedents.degree(b, k, block, in_vars, outs, vars)
            };
            if block.activation == Activation::General {
                if let Some(candidates) = sparse {
                    for &k in &candidates {
                        let d = degree(k, out_vars);
                        conclude(&block.rules[k], d, block.implication, out_vars);
                    }
                    antecedents.mark_fired(b, out_vars);
                    antecedents.give_back(candidates);
                    continue;
                }
                // Rule by rule, as fuzzylite's General does: a rule that reads an output sees
                // the conclusions of the rules before it.
                for k in 0..n {
                    let d = degree(k, out_vars);
                    conclude(&block.rules[k], d, block.implication, out_vars);
                }
                continue;
            }
            for k in 0..n {
                all_degrees[k] = degree(k, out_vars);
            }
            let degrees = &mut all_degrees[..n];
            order.clear();
            match block.activation {
                Activation::General => {}
                Activation::First { rules, threshold } | Activation::Last { rules, threshold } => {
                    let forward = matches!(block.activation, Activation::First { .. });
                    let take = |k: usize, order: &mut Vec<usize>| {
                        if order.len() < rules && degrees[k] > 0.0 && degrees[k] >= threshold {
                            order.push(k);
                        }
                    };
                    if forward {
                        (0..degrees.len()).for_each(|k| take(k, order));
                    } else {
                        (0..degrees.len()).rev().for_each(|k| take(k, order));
                    }
                }
                Activation::Highest { rules } | Activation::Lowest { rules } => {
                    order.extend((0..degrees.len()).filter(|&k| degrees[k] > 0.0));
                    let highest = matches!(block.activation, Activation::Highest { .. });
                    // fuzzylite pops a heap of (∓degree, index): ties go to the earlier rule.
                    order.sort_by(|&a, &b| {
                        let by = if highest {
                            degrees[b].total_cmp(&degrees[a])
                        } else {
                            degrees[a].total_cmp(&degrees[b])
                        };
                        by.then(a.cmp(&b))
                    });
                    order.truncate(rules);
                }
                Activation::Proportional => {
                    let mut sum = 0.0;
                    for (k, d) in degrees.iter().enumerate() {
                        if *d > 0.0 {
                            order.push(k);
                            sum += d;
                        }
                    }
                    for &k in order.iter() {
                        degrees[k] /= sum;
                    }
                }
                Activation::Threshold {
                    comparator,
                    threshold,
                } => {
                    order.extend(
                        (0..degrees.len()).filter(|&k| comparator.holds(degrees[k], threshold)),
                    );
                }
            }
            for &k in order.iter() {
                conclude(&block.rules[k], degrees[k], block.implication, out_vars);
            }
        }
        // In declaration order: a Function term sees the outputs defuzzified before it.
        for (k, y) in outputs.iter_mut().enumerate() {
            let vars = Vars {
                inputs: values,
                outputs: out_values,
            };
            let v = out_vars[k].defuzzify(vars);
            out_values[k] = v;
            *y = v;
        }
        Ok(())
    }

    /// Evaluate many rows: `inputs` holds rows of `inputs.len() / n_inputs` values each,
    /// `outputs` receives rows of outputs.
    pub fn process_batch(&mut self, inputs: &[f64], outputs: &mut [f64]) -> Result<(), FuzzyError> {
        let (ni, no) = (self.inputs.len().max(1), self.outputs.len().max(1));
        if !inputs.len().is_multiple_of(ni) || outputs.len() != inputs.len() / ni * no {
            return Err(FuzzyError::Arity {
                what: "batch values",
                expected: inputs.len() / ni * no,
                got: outputs.len(),
            });
        }
        for (x, y) in inputs.chunks(ni).zip(outputs.chunks_mut(no)) {
            self.process(x, y)?;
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
