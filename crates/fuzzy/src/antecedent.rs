//! Rule antecedents, evaluated fast: every input term's membership once per evaluation, and a
//! rule that is a plain chain of `and`s (or of `or`s) of propositions without hedges folded
//! from that cache in the order fuzzylite's left-deep tree applies the operator — the same
//! numbers as walking the tree. Anything else (hedges, `any`, parentheses that are not
//! left-deep, mixed operators, outputs in antecedents) walks the tree, also reading the cache.

use crate::function::Vars;
use crate::rules::{Expr, InputVariable, OutputVariable, Rule, RuleBlock};
use crate::{Hedge, SNorm, TNorm, Term};

/// How one rule's antecedent is evaluated.
#[derive(Debug, Clone, PartialEq)]
enum Program {
    /// Walk the tree.
    Tree,
    /// One proposition: the cached membership at this index.
    One(usize),
    /// Left fold of the conjunction over these cached memberships.
    All(Vec<usize>),
    /// Left fold of the disjunction.
    Any(Vec<usize>),
}

/// The membership cache and each rule's program, made by `prepare` (in `Engine::validate`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Antecedents {
    offsets: Vec<usize>,
    mu: Vec<f64>,
    programs: Vec<Vec<Program>>,
    /// Per block whose rules are all plain chains of `and`s: for each cached membership, the
    /// rules whose first proposition it is (ascending); `None` for other blocks.
    first: Vec<Option<Vec<Vec<usize>>>>,
    /// Per block whose every rule names one term of every input, in input order: the rules
    /// of each cell of the grid of term combinations (row-major over the inputs).
    grid: Vec<Option<Vec<Vec<usize>>>>,
    /// Per block: the outputs its rules conclude on.
    targets: Vec<Vec<usize>>,
    pub(crate) candidates: Vec<usize>,
    /// Scratch: each input's terms of non-zero membership, and where each input's list starts.
    active: Vec<usize>,
    starts: Vec<usize>,
    odometer: Vec<usize>,
    /// Terms per input.
    sizes: Vec<usize>,
}

/// Most cells a rule grid may have.
const MAX_GRID: usize = 1 << 16;

fn plain(e: &Expr, offsets: &[usize]) -> Option<usize> {
    match e {
        Expr::Is {
            variable,
            hedges,
            term: Some(t),
        } if hedges.is_empty() => Some(offsets[*variable] + t),
        _ => None,
    }
}

/// The cache indices of a left-deep chain of one operator, or `None`.
fn chain(e: &Expr, offsets: &[usize], and: bool, out: &mut Vec<usize>) -> bool {
    match (e, and) {
        (Expr::And(a, b), true) | (Expr::Or(a, b), false) => match plain(b, offsets) {
            Some(i) => {
                if !chain(a, offsets, and, out) {
                    return false;
                }
                out.push(i);
                true
            }
            None => false,
        },
        _ => match plain(e, offsets) {
            Some(i) => {
                out.push(i);
                true
            }
            None => false,
        },
    }
}

impl Antecedents {
    /// Lay out the cache for these inputs and compile every rule.
    pub(crate) fn prepare(&mut self, inputs: &[InputVariable], blocks: &[RuleBlock]) {
        self.offsets.clear();
        let mut n = 0;
        for v in inputs {
            self.offsets.push(n);
            n += v.terms.len();
        }
        self.mu = vec![0.0; n];
        self.programs = blocks
            .iter()
            .map(|b| {
                b.rules
                    .iter()
                    .map(|r| {
                        if let Some(i) = plain(&r.antecedent, &self.offsets) {
                            return Program::One(i);
                        }
                        let mut v = Vec::new();
                        if matches!(r.antecedent, Expr::And(..))
                            && chain(&r.antecedent, &self.offsets, true, &mut v)
                        {
                            return Program::All(v);
                        }
                        v.clear();
                        if matches!(r.antecedent, Expr::Or(..))
                            && chain(&r.antecedent, &self.offsets, false, &mut v)
                        {
                            return Program::Any(v);
                        }
                        Program::Tree
                    })
                    .collect()
            })
            .collect();
        self.first = self
            .programs
            .iter()
            .zip(blocks)
            .map(|(p, b)| {
                // A rule with one proposition at 0 is at 0 for Minimum and product over
                // memberships that are never negative (other T-norms, e.g. BoundedDifference,
                // need memberships at most 1 for that).
                let sparse = matches!(
                    b.conjunction,
                    Some(TNorm::Minimum | TNorm::AlgebraicProduct)
                ) && inputs
                    .iter()
                    .all(|v| v.terms.iter().all(Term::never_negative))
                    && p.iter()
                        .all(|x| matches!(x, Program::One(_) | Program::All(_)));
                sparse.then(|| {
                    let mut first = vec![Vec::new(); n];
                    for (k, x) in p.iter().enumerate() {
                        match x {
                            Program::One(i) => first[*i].push(k),
                            Program::All(v) => first[v[0]].push(k),
                            _ => {}
                        }
                    }
                    first
                })
            })
            .collect();
        let sizes: Vec<usize> = inputs.iter().map(|v| v.terms.len()).collect();
        let cells = sizes
            .iter()
            .try_fold(1usize, |a, n| a.checked_mul(*n))
            .filter(|c| *c <= MAX_GRID);
        self.grid = self
            .programs
            .iter()
            .zip(&self.first)
            .map(|(p, first)| {
                let cells = cells.filter(|_| !sizes.is_empty())?;
                first.as_ref()?;
                let mut grid = vec![Vec::new(); cells];
                for (k, x) in p.iter().enumerate() {
                    let Program::All(v) = x else { return None };
                    if v.len() != sizes.len() {
                        return None;
                    }
                    // One proposition per input, in any order.
                    let mut term = vec![None; sizes.len()];
                    for &idx in v {
                        let i = self.offsets.partition_point(|o| *o <= idx).checked_sub(1)?;
                        if term[i].replace(idx - self.offsets[i]).is_some() {
                            return None;
                        }
                    }
                    let mut cell = 0;
                    for (i, t) in term.iter().enumerate() {
                        cell = cell * sizes[i] + (*t)?;
                    }
                    grid[cell].push(k);
                }
                Some(grid)
            })
            .collect();
        self.sizes = sizes;
        self.active = Vec::with_capacity(n);
        self.starts = Vec::with_capacity(inputs.len() + 1);
        self.odometer = Vec::with_capacity(inputs.len());
        self.targets = blocks
            .iter()
            .map(|b| {
                let mut t: Vec<usize> = b
                    .rules
                    .iter()
                    .flat_map(|r| r.conclusions.iter().map(|c| c.output))
                    .collect();
                t.sort_unstable();
                t.dedup();
                t
            })
            .collect();
        let most = blocks.iter().map(|b| b.rules.len()).max().unwrap_or(0);
        self.candidates = Vec::with_capacity(most);
    }

    /// The rules of block `b` that can have a non-zero degree, ascending, when every other rule
    /// may be skipped: all its rules are plain `and` chains (a T-norm is 0 when one operand
    /// is), no input is NaN (fuzzylite's Minimum propagates NaN past a 0), and every output
    /// the block concludes on leaves zero conclusions out (`skip_zero`). `None` otherwise.
    /// Hand the list back with `give_back`.
    pub(crate) fn sparse(
        &mut self,
        b: usize,
        values: &[f64],
        outputs: &[OutputVariable],
    ) -> Option<Vec<usize>> {
        let first = self.first.get(b)?.as_ref()?;
        if values.iter().any(|v| v.is_nan()) {
            return None;
        }
        if !self.targets[b]
            .iter()
            .all(|&o| outputs.get(o).is_some_and(|o| o.skip_zero))
        {
            return None;
        }
        let mut c = std::mem::take(&mut self.candidates);
        c.clear();
        if let Some(grid) = self.grid.get(b).and_then(Option::as_ref) {
            // Only the combinations of terms that are all non-zero.
            self.active.clear();
            self.starts.clear();
            let ni = self.offsets.len();
            for i in 0..ni {
                self.starts.push(self.active.len());
                let off = self.offsets[i];
                for (t, m) in self.mu[off..off + self.sizes[i]].iter().enumerate() {
                    if *m != 0.0 {
                        self.active.push(t);
                    }
                }
            }
            self.starts.push(self.active.len());
            if (0..ni).all(|i| self.starts[i + 1] > self.starts[i]) {
                self.odometer.clear();
                self.odometer.resize(ni, 0);
                loop {
                    let mut cell = 0;
                    for i in 0..ni {
                        cell =
                            cell * self.sizes[i] + self.active[self.starts[i] + self.odometer[i]];
                    }
                    c.extend_from_slice(&grid[cell]);
                    // Next combination, last input fastest.
                    let mut i = ni;
                    loop {
                        if i == 0 {
                            break;
                        }
                        i -= 1;
                        self.odometer[i] += 1;
                        if self.starts[i] + self.odometer[i] < self.starts[i + 1] {
                            break;
                        }
                        self.odometer[i] = 0;
                        if i == 0 {
                            i = usize::MAX;
                            break;
                        }
                    }
                    if i == usize::MAX {
                        break;
                    }
                }
            }
        } else {
            for (i, rules) in first.iter().enumerate() {
                if !rules.is_empty() && self.mu[i] != 0.0 {
                    c.extend_from_slice(rules);
                }
            }
        }
        // Rule order, as fuzzylite concludes (order can matter to a non-max aggregation).
        c.sort_unstable();
        Some(c)
    }

    /// Return the list `sparse` lent.
    pub(crate) fn give_back(&mut self, c: Vec<usize>) {
        self.candidates = c;
    }

    /// What concluding every rule of block `b` would have marked: its enabled outputs fired.
    pub(crate) fn mark_fired(&self, b: usize, outputs: &mut [OutputVariable]) {
        for &o in &self.targets[b] {
            if let Some(out) = outputs.get_mut(o)
                && out.enabled
            {
                out.fired = true;
            }
        }
    }

    /// Whether `prepare` saw these inputs and rules (an engine edited without `validate` falls
    /// back to walking every tree).
    pub(crate) fn fits(&self, inputs: &[InputVariable], blocks: &[RuleBlock]) -> bool {
        self.offsets.len() == inputs.len()
            && self.mu.len() == inputs.iter().map(|v| v.terms.len()).sum::<usize>()
            && self.programs.len() == blocks.len()
            && self
                .programs
                .iter()
                .zip(blocks)
                .all(|(p, b)| p.len() == b.rules.len())
    }

    /// Every input term's membership for this evaluation (0 for a disabled input, whose
    /// propositions are 0).
    pub(crate) fn fill(&mut self, inputs: &[InputVariable], vars: Vars<'_>) {
        if self.offsets.len() != inputs.len() {
            return;
        }
        for (k, v) in inputs.iter().enumerate() {
            let off = self.offsets[k];
            let x = vars.inputs[k];
            for (t, term) in v.terms.iter().enumerate() {
                if let Some(m) = self.mu.get_mut(off + t) {
                    *m = if v.enabled {
                        term.membership_with(x, vars)
                    } else {
                        0.0
                    };
                }
            }
        }
    }

    /// The activation degree of rule `k` of block `b` (its weight included).
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn degree(
        &self,
        b: usize,
        k: usize,
        block: &RuleBlock,
        inputs: &[InputVariable],
        outputs: &[OutputVariable],
        vars: Vars<'_>,
    ) -> f64 {
        let rule = &block.rules[k];
        let program = self.programs.get(b).and_then(|p| p.get(k));
        let mu = &self.mu;
        let d = match program {
            Some(Program::One(i)) => mu[*i],
            Some(Program::All(v)) => block.conjunction.map_or(f64::NAN, |t| {
                v[1..].iter().fold(mu[v[0]], |a, i| t.compute(a, mu[*i]))
            }),
            Some(Program::Any(v)) => block.disjunction.map_or(f64::NAN, |s| {
                v[1..].iter().fold(mu[v[0]], |a, i| s.compute(a, mu[*i]))
            }),
            _ => activation(&rule.antecedent, inputs, outputs, vars, block, self),
        };
        rule.weight * d
    }
}

pub(crate) fn count_ops(e: &Expr) -> (usize, usize) {
    match e {
        Expr::Is { .. } | Expr::IsOutput { .. } => (0, 0),
        Expr::And(a, b) | Expr::Or(a, b) => {
            let (a1, o1) = count_ops(a);
            let (a2, o2) = count_ops(b);
            let here = matches!(e, Expr::And(..));
            (a1 + a2 + here as usize, o1 + o2 + (!here) as usize)
        }
    }
}

/// A fired rule's conclusions. fuzzylite's `Consequent.modify` applies each conclusion's
/// hedges to one running degree, so a hedge also weakens the conclusions after it; reproduced
/// as is.
pub(crate) fn conclude(
    rule: &Rule,
    mut d: f64,
    implication: Option<TNorm>,
    outputs: &mut [OutputVariable],
) {
    for c in &rule.conclusions {
        let out = &mut outputs[c.output];
        if out.enabled {
            d = c.hedges.iter().rev().fold(d, |d, h| h.apply(d));
            out.fired = true;
            if !(d == 0.0 && out.skip_zero) {
                out.acts.push((c.term, d, implication));
            }
        }
    }
}

fn activation(
    e: &Expr,
    inputs: &[InputVariable],
    outputs: &[OutputVariable],
    vars: Vars<'_>,
    block: &RuleBlock,
    cache: &Antecedents,
) -> f64 {
    let hedged = |hedges: &[Hedge], mu: f64| hedges.iter().rev().fold(mu, |m, h| h.apply(m));
    match e {
        Expr::Is {
            variable,
            hedges,
            term,
        } => {
            let v = &inputs[*variable];
            if !v.enabled {
                return 0.0;
            }
            // `x is any …`: fuzzylite applies the hedges to NaN (Any gives 1).
            let mu = match term {
                Some(t) if hedges.last() != Some(&Hedge::Any) => cache
                    .offsets
                    .get(*variable)
                    .and_then(|off| cache.mu.get(off + t))
                    .copied()
                    .unwrap_or_else(|| v.terms[*t].membership_with(vars.inputs[*variable], vars)),
                _ => f64::NAN,
            };
            hedged(hedges, mu)
        }
        Expr::IsOutput {
            output,
            hedges,
            term,
        } => {
            let o = &outputs[*output];
            // fuzzylite's `Aggregated.activation_degree`: the term's activations so far,
            // grouped by name with the output's aggregation (UnboundedSum for none).
            let mu = match term {
                Some(t) if hedges.last() != Some(&Hedge::Any) => {
                    let agg = o.aggregation.unwrap_or(SNorm::UnboundedSum);
                    let name = &o.terms[*t].name;
                    let mut acts = o.acts.iter().filter(|a| o.terms[a.0].name == *name);
                    match acts.next() {
                        None => 0.0,
                        Some(first) => acts.fold(first.1, |d, a| agg.compute(d, a.1)),
                    }
                }
                _ => f64::NAN,
            };
            hedged(hedges, mu)
        }
        // `validate` guarantees the operators exist for rules that use them.
        Expr::And(a, b) => block.conjunction.map_or(f64::NAN, |t| {
            t.compute(
                activation(a, inputs, outputs, vars, block, cache),
                activation(b, inputs, outputs, vars, block, cache),
            )
        }),
        Expr::Or(a, b) => block.disjunction.map_or(f64::NAN, |s| {
            s.compute(
                activation(a, inputs, outputs, vars, block, cache),
                activation(b, inputs, outputs, vars, block, cache),
            )
        }),
    }
}

#[cfg(test)]
mod tests {
    use crate::Engine;

    #[test]
    fn a_grid_rule_base_evaluates_only_the_rules_that_can_fire() {
        let text = include_str!("../../../assets/fuzzy/seed000_joint_velocity.fll");
        let mut e = Engine::from_fll(text, "seed000").expect("loads");
        let mut y = vec![0.0; e.outputs.len()];
        e.process(&[0.1, -0.25], &mut y).expect("arity");
        // Two inputs, at most two non-zero terms each: at most 4 of the 49 rules.
        let n = e.antecedents.candidates.len();
        assert!((1..=4).contains(&n), "{n} candidates");
        // The same answer as evaluating every rule (the tree, by editing the engine's
        // programs away).
        let mut full = e.clone();
        full.antecedents = Default::default();
        let mut z = vec![0.0; y.len()];
        full.process(&[0.1, -0.25], &mut z).expect("arity");
        assert_eq!(y, z);
        // A NaN input evaluates every rule (fuzzylite's Minimum propagates NaN past a 0).
        e.process(&[f64::NAN, 0.0], &mut y).expect("arity");
    }

    #[test]
    fn norms_that_can_lift_a_zero_keep_every_rule() {
        // Heights above 1 with BoundedDifference: max(0, 0 + 2 − 1) = 1, so a rule at 0 can
        // still contribute; neither shortcut may apply.
        let text = "Engine: t
InputVariable: a
  range: 0 1
  term: L Triangle -1 0 1 2
  term: H Triangle 0 1 2 2
InputVariable: b
  range: 0 1
  term: L Triangle -1 0 1 2
  term: H Triangle 0 1 2 2
OutputVariable: y
  range: 0 1
  aggregation: Maximum
  defuzzifier: Centroid 100
  default: nan
  term: L Triangle -1 0 1 2
  term: H Triangle 0 1 2 2
RuleBlock: r
  conjunction: BoundedDifference
  implication: BoundedDifference
  activation: General
  rule: if a is L and b is L then y is L
  rule: if a is H and b is H then y is H
";
        let mut e = Engine::from_fll(text, "t").expect("loads");
        assert!(!e.outputs[0].skip_zero);
        assert!(e.antecedents.first[0].is_none());
        let mut y = [0.0];
        e.process(&[0.0, 0.0], &mut y).expect("arity");
        assert!(e.antecedents.candidates.is_empty());
    }
}
