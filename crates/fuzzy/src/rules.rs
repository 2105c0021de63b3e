//! The parts an engine is made of: its input and output variables, and its rule blocks of
//! rules (antecedent expressions and conclusions).

use crate::activation::Activation;
use crate::defuzzify::{self, Activated};
use crate::envelope::{self, ExactScratch};
use crate::function::Vars;
use crate::{Defuzzifier, Hedge, SNorm, TNorm, Term};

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

    pub(crate) fn defuzzify(&mut self, vars: Vars<'_>) -> f64 {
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
                envelope::exact_centroid(&self.terms, &self.acts, self.range, &mut self.scratch)
            }
            (Some(Defuzzifier::BisectorExact), Some(_)) => {
                envelope::exact_bisector(&self.terms, &self.acts, self.range, &mut self.scratch)
            }
            (Some(Defuzzifier::Centroid { resolution }), Some(agg)) if self.piecewise => {
                envelope::closed_form_centroid(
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
