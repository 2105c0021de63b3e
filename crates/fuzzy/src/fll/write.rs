//! Writing an engine as FuzzyLite Language text that fuzzylite (and [`Engine::from_fll`]) read
//! back.

use std::fmt::Write as _;

use crate::number::format_number;
use crate::{Defuzzifier, Engine, Expr, Hedge, Rule, SNorm, TNorm, Term};

impl Engine {
    /// The engine as FLL text that [`Engine::from_fll`] (and fuzzylite) read back.
    pub fn to_fll(&self) -> String {
        let mut s = String::new();
        let b = |x: bool| if x { "true" } else { "false" };
        // Writing to a String cannot fail.
        let _ = writeln!(s, "Engine: {}", self.name);
        if !self.description.is_empty() {
            let _ = writeln!(s, "description: {}", self.description);
        }
        let term = |s: &mut String, t: &Term| {
            if let crate::Shape::Function { formula } = &t.shape {
                let _ = writeln!(s, "  term: {} Function {}", t.name, formula.text());
                return;
            }
            let mut params: Vec<String> = t.parameters().into_iter().map(format_number).collect();
            if t.height != 1.0 && !t.is_takagi_sugeno() {
                params.push(format_number(t.height));
            }
            let _ = writeln!(s, "  term: {} {} {}", t.name, t.class(), params.join(" "));
        };
        // What input and output variables share.
        let header = |s: &mut String,
                      kind: &str,
                      name: &str,
                      description: &str,
                      enabled: bool,
                      range: (f64, f64),
                      lock_range: bool| {
            let _ = writeln!(s, "{kind}: {name}");
            let _ = writeln!(s, "  description: {description}");
            let _ = writeln!(s, "  enabled: {}", b(enabled));
            let _ = writeln!(
                s,
                "  range: {} {}",
                format_number(range.0),
                format_number(range.1)
            );
            let _ = writeln!(s, "  lock-range: {}", b(lock_range));
        };
        for v in &self.inputs {
            header(
                &mut s,
                "InputVariable",
                &v.name,
                &v.description,
                v.enabled,
                v.range,
                v.lock_range,
            );
            v.terms.iter().for_each(|t| term(&mut s, t));
        }
        for v in &self.outputs {
            header(
                &mut s,
                "OutputVariable",
                &v.name,
                &v.description,
                v.enabled,
                v.range,
                v.lock_range,
            );
            let _ = writeln!(
                s,
                "  aggregation: {}",
                v.aggregation.map_or("none", SNorm::name)
            );
            let d = v.defuzzifier.map_or("none".to_owned(), Defuzzifier::to_fll);
            let _ = writeln!(s, "  defuzzifier: {d}");
            let _ = writeln!(s, "  default: {}", format_number(v.default));
            let _ = writeln!(s, "  lock-previous: {}", b(v.lock_previous));
            v.terms.iter().for_each(|t| term(&mut s, t));
        }
        for block in &self.blocks {
            let _ = writeln!(s, "RuleBlock: {}", block.name);
            let _ = writeln!(s, "  description: {}", block.description);
            let _ = writeln!(s, "  enabled: {}", b(block.enabled));
            let _ = writeln!(
                s,
                "  conjunction: {}",
                block.conjunction.map_or("none", TNorm::name)
            );
            let _ = writeln!(
                s,
                "  disjunction: {}",
                block.disjunction.map_or("none", SNorm::name)
            );
            let _ = writeln!(
                s,
                "  implication: {}",
                block.implication.map_or("none", TNorm::name)
            );
            let _ = writeln!(s, "  activation: {}", block.activation.to_fll());
            for r in &block.rules {
                let _ = writeln!(s, "  rule: {}", self.rule_text(r));
            }
        }
        s
    }

    /// A rule as FLL text.
    pub fn rule_text(&self, r: &Rule) -> String {
        let mut s = format!("if {} then ", self.expr_text(&r.antecedent, false));
        let parts: Vec<String> = r
            .conclusions
            .iter()
            .map(|c| {
                let o = &self.outputs[c.output];
                format!(
                    "{} is {}{}",
                    o.name,
                    hedge_text(&c.hedges),
                    o.terms[c.term].name
                )
            })
            .collect();
        s.push_str(&parts.join(" and "));
        if r.weight != 1.0 {
            let _ = write!(s, " with {}", format_number(r.weight));
        }
        s
    }

    fn expr_text(&self, e: &Expr, inside_and: bool) -> String {
        match e {
            Expr::Is {
                variable,
                hedges,
                term,
            } => {
                let v = &self.inputs[*variable];
                proposition_text(&v.name, &v.terms, hedges, *term)
            }
            Expr::IsOutput {
                output,
                hedges,
                term,
            } => {
                let v = &self.outputs[*output];
                proposition_text(&v.name, &v.terms, hedges, *term)
            }
            Expr::And(a, b) => format!(
                "{} and {}",
                self.expr_text(a, true),
                self.expr_text(b, true)
            ),
            Expr::Or(a, b) => {
                let t = format!(
                    "{} or {}",
                    self.expr_text(a, false),
                    self.expr_text(b, false)
                );
                if inside_and { format!("( {t} )") } else { t }
            }
        }
    }
}

fn hedge_text(h: &[Hedge]) -> String {
    h.iter().map(|h| format!("{} ", h.name())).collect()
}

/// `variable is [hedges] term` (no term after `any`).
fn proposition_text(name: &str, terms: &[Term], hedges: &[Hedge], term: Option<usize>) -> String {
    let term = term.map_or("", |t| terms[t].name.as_str());
    format!("{name} is {}{term}", hedge_text(hedges))
        .trim_end()
        .to_owned()
}
