//! The inference engine: variables, rules, activation methods and `process`.
//!
//! Mamdani, Larsen (Mamdani with AlgebraicProduct implication), Takagi–Sugeno (Constant and
//! Linear outputs, weighted defuzzifiers) and Tsukamoto (monotonic outputs, weighted
//! defuzzifiers) are all this one engine with different FLL settings, as in fuzzylite.

use crate::activation::Activation;
use crate::antecedent::{Antecedents, conclude};
use crate::defuzzify;
use crate::function::Vars;
use crate::rules::{InputVariable, OutputVariable, RuleBlock};
use crate::{Defuzzifier, FuzzyError, SNorm, TNorm};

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
