//! Rule-base tuning from tracking data (seed 003: "identify which regions of the input space
//! (e, Δe) led to poor performance. The rules governing those regions can be adjusted").
//!
//! Each scan of a recorded experiment is credited to the rule cell it fired most — the pair of
//! the `e` and `de` terms of highest membership — with its |e|·dt (its share of the IAE) and
//! its signed e and de. For the cells with the largest share, `propose` suggests moving the
//! consequent one term: stronger in the correcting direction where the error has a consistent
//! sign and is not already closing (|mean e| ≥ half the mean |e|, mean de not opposite: the
//! controller lags there), softer toward ZE where the error changes sign (it oscillates), and
//! then the other direction as an alternative. Whether a change helps is measured, not
//! assumed: `gauntlet mine tune` keeps one only if the tracking cost falls.
//!
//! The correcting direction is −sign(e) on the table's own scale: the controller applies −Δu
//! (see `gauntlet-control`'s sign note), so a lagging positive error needs a lower term.

use gauntlet_fuzzy::{Engine, Expr};

use crate::MiningError;

/// What one cell of the (e, de) grid saw.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CellStats {
    /// Scans credited to it.
    pub scans: usize,
    /// Σ |e|·dt (rad·s).
    pub iae: f64,
    /// Σ e (rad).
    pub sum_e: f64,
    /// Σ |e| (rad).
    pub sum_abs_e: f64,
    /// Σ de (normalised).
    pub sum_de: f64,
}

fn argmax_term(engine: &Engine, input: usize, x: f64) -> usize {
    let v = &engine.inputs[input];
    (0..v.terms.len())
        .max_by(|&a, &b| {
            v.terms[a]
                .membership(x)
                .total_cmp(&v.terms[b].membership(x))
        })
        .unwrap_or(0)
}

/// The rule for each (e term, de term) and its consequent, or why the engine is not a 2-input
/// grid rule base.
fn grid(engine: &Engine) -> Result<Vec<(usize, usize, usize, usize)>, MiningError> {
    if engine.inputs.len() != 2 || engine.outputs.len() != 1 || engine.blocks.len() != 1 {
        return Err(MiningError::RuleBase(
            "tuning needs two inputs (e, de), one output (du) and one rule block".into(),
        ));
    }
    let mut cells = Vec::new();
    for (k, r) in engine.blocks[0].rules.iter().enumerate() {
        let Expr::And(a, b) = &r.antecedent else {
            return Err(MiningError::RuleBase(format!(
                "rule {}: not `e is … and de is …`",
                k + 1
            )));
        };
        let (
            Expr::Is {
                variable: 0,
                term: Some(te),
                hedges: ha,
            },
            Expr::Is {
                variable: 1,
                term: Some(td),
                hedges: hb,
            },
        ) = (a.as_ref(), b.as_ref())
        else {
            return Err(MiningError::RuleBase(format!(
                "rule {}: not `e is … and de is …`",
                k + 1
            )));
        };
        if !ha.is_empty() || !hb.is_empty() || r.conclusions.len() != 1 {
            return Err(MiningError::RuleBase(format!(
                "rule {}: hedges or several conclusions",
                k + 1
            )));
        }
        cells.push((*te, *td, k, r.conclusions[0].term));
    }
    Ok(cells)
}

/// Credit each scan `(e_norm, de_norm, e_rad)` (every `dt` seconds) to its cell: a map from
/// (e term, de term) to what it saw.
pub fn cell_stats(
    engine: &Engine,
    scans: &[(f64, f64, f64)],
    dt: f64,
) -> Vec<((usize, usize), CellStats)> {
    let mut out: Vec<((usize, usize), CellStats)> = Vec::new();
    for &(en, den, e) in scans {
        if !(en.is_finite() && den.is_finite() && e.is_finite()) {
            continue;
        }
        let cell = (argmax_term(engine, 0, en), argmax_term(engine, 1, den));
        let s = match out.iter_mut().find(|(c, _)| *c == cell) {
            Some((_, s)) => s,
            None => {
                out.push((cell, CellStats::default()));
                &mut out.last_mut().expect("just pushed").1
            }
        };
        s.scans += 1;
        s.iae += e.abs() * dt;
        s.sum_e += e;
        s.sum_abs_e += e.abs();
        s.sum_de += den;
    }
    out.sort_by(|a, b| b.1.iae.total_cmp(&a.1.iae));
    out
}

/// A proposed change: one rule's consequent moved one term.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// The rule (1-based).
    pub rule: usize,
    /// Its text before.
    pub before: String,
    /// After.
    pub after: String,
    /// The cell's share of the IAE (rad·s).
    pub iae: f64,
    /// Why: "lags" (stronger), "oscillates" (softer) or "alternative" (the other way).
    pub why: &'static str,
    /// The tuned engine with this change alone.
    pub engine: Engine,
}

/// Output terms from most negative to most positive (by where each peaks), and the index in
/// that order of the one nearest zero.
fn term_order(engine: &Engine) -> (Vec<usize>, usize) {
    let out = &engine.outputs[0];
    let peak = |t: usize| {
        let (lo, hi) = out.range;
        (0..=200)
            .map(|i| lo + (hi - lo) * f64::from(i) / 200.0)
            .max_by(|a, b| {
                out.terms[t]
                    .membership(*a)
                    .total_cmp(&out.terms[t].membership(*b))
            })
            .unwrap_or(0.0)
    };
    let mut order: Vec<usize> = (0..out.terms.len()).collect();
    order.sort_by(|&a, &b| peak(a).total_cmp(&peak(b)));
    let zero = (0..order.len())
        .min_by(|&a, &b| peak(order[a]).abs().total_cmp(&peak(order[b]).abs()))
        .unwrap_or(0);
    (order, zero)
}

/// Changes proposed for the `cells` cells with the largest share of the IAE: first the one
/// the data suggests (module docs), then the other direction, each as its own engine. Which
/// to keep is for the caller to decide by running the experiment (`gauntlet mine tune`
/// keeps a change only if it lowers the tracking cost).
pub fn propose(
    engine: &Engine,
    scans: &[(f64, f64, f64)],
    dt: f64,
    cells: usize,
) -> Result<Vec<Change>, MiningError> {
    let grid = grid(engine)?;
    let (order, zero) = term_order(engine);
    let mut out = Vec::new();
    for ((te, td), s) in cell_stats(engine, scans, dt).iter().take(cells) {
        let Some(&(_, _, rule, term)) = grid.iter().find(|c| c.0 == *te && c.1 == *td) else {
            continue;
        };
        let rank = order.iter().position(|t| *t == term).unwrap_or(zero);
        let mean_e = s.sum_e / s.scans as f64;
        let mean_abs = s.sum_abs_e / s.scans as f64;
        let closing = (s.sum_de / s.scans as f64) * mean_e < 0.0;
        // The suggested rank: stronger against a lagging error, softer where it oscillates.
        let stronger = if mean_e > 0.0 {
            rank.checked_sub(1)
        } else {
            Some(rank + 1)
        };
        let softer = match rank.cmp(&zero) {
            std::cmp::Ordering::Greater => Some(rank - 1),
            std::cmp::Ordering::Less => Some(rank + 1),
            std::cmp::Ordering::Equal => None,
        };
        let lags = mean_e.abs() >= 0.5 * mean_abs && !closing;
        let (first, why) = if lags {
            (stronger, "lags")
        } else {
            (softer, "oscillates")
        };
        let other = [rank.checked_sub(1), Some(rank + 1)]
            .into_iter()
            .flatten()
            .find(|r| Some(*r) != first);
        for (r, why) in [(first, why), (other, "alternative")] {
            let Some(r) = r.filter(|r| *r < order.len() && *r != rank) else {
                continue;
            };
            let mut tuned = engine.clone();
            tuned.blocks[0].rules[rule].conclusions[0].term = order[r];
            tuned
                .validate()
                .map_err(|e| MiningError::RuleBase(e.to_string()))?;
            out.push(Change {
                rule: rule + 1,
                before: engine.rule_text(&engine.blocks[0].rules[rule]),
                after: tuned.rule_text(&tuned.blocks[0].rules[rule]),
                iae: s.iae,
                why,
                engine: tuned,
            });
        }
    }
    Ok(out)
}

/// Apply a change's rule to another engine of the same grid (to combine kept changes).
pub fn apply(engine: &mut Engine, change: &Change) {
    let k = change.rule - 1;
    if let (Some(dst), Some(src)) = (
        engine.blocks.first_mut().and_then(|b| b.rules.get_mut(k)),
        change.engine.blocks.first().and_then(|b| b.rules.get(k)),
    ) {
        *dst = src.clone();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLL: &str = include_str!("../../../assets/fuzzy/seed003_e_de.fll");

    #[test]
    fn a_lagging_cell_is_proposed_stronger_first_and_nothing_else_changes() {
        let engine = Engine::from_fll(FLL, "seed003").expect("loads");
        // Every scan in cell (e = PS, de = ZE) with a positive error: it lags there.
        let scans = vec![(0.5, 0.0, 0.01); 100];
        let changes = propose(&engine, &scans, 1e-3, 3).expect("proposes");
        assert_eq!(changes.len(), 2, "{changes:?}");
        assert_eq!(changes[0].before, "if e is PS and de is ZE then du is NS");
        assert_eq!(changes[0].after, "if e is PS and de is ZE then du is NL");
        assert_eq!(changes[1].after, "if e is PS and de is ZE then du is ZE");
        let differ = engine.blocks[0]
            .rules
            .iter()
            .zip(&changes[0].engine.blocks[0].rules)
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(differ, 1);
        // Oscillating around zero in (PS, ZE): softened toward ZE first.
        let scans: Vec<_> = (0..100)
            .map(|i| (0.5, 0.0, if i % 2 == 0 { 0.01 } else { -0.01 }))
            .collect();
        let changes = propose(&engine, &scans, 1e-3, 3).expect("proposes");
        assert_eq!(changes[0].after, "if e is PS and de is ZE then du is ZE");
        // A change applies to another engine; the result writes and reads back.
        let mut e = engine.clone();
        apply(&mut e, &changes[0]);
        assert_eq!(e, changes[0].engine);
        let again = Engine::from_fll(&e.to_fll(), "tuned").expect("reads back");
        assert_eq!(again, e);
    }
}
