//! Rule-base tuning from tracking data (seed 003: "identify which regions of the input space
//! (e, Δe) led to poor performance. The rules governing those regions can be adjusted").
//!
//! Each scan of a recorded experiment is credited to the rule cell it fired most — the pair of
//! the `e` and `de` terms of highest membership — with its |e|·dt (its share of the IAE) and
//! its signed e. The `cells` cells with the largest share whose error has a consistent sign
//! (|mean e| ≥ half the mean |e|: the controller lags there) get a consequent one term
//! stronger in the correcting direction; cells whose error changes sign (mean e near zero:
//! it oscillates there) get one term softer, toward ZE. The rest of the table is unchanged.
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
    }
    out.sort_by(|a, b| b.1.iae.total_cmp(&a.1.iae));
    out
}

/// One change the tuning made.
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
    /// Why: "lags" or "oscillates".
    pub why: &'static str,
}

/// Adjust the consequents of the `cells` worst cells; the tuned engine and what changed.
pub fn tune_rules(
    engine: &Engine,
    scans: &[(f64, f64, f64)],
    dt: f64,
    cells: usize,
) -> Result<(Engine, Vec<Change>), MiningError> {
    let grid = grid(engine)?;
    // Output terms from most negative to most positive (by where each peaks).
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
    let stats = cell_stats(engine, scans, dt);
    let mut tuned = engine.clone();
    let mut changes = Vec::new();
    for ((te, td), s) in stats.iter().take(cells) {
        let Some(&(_, _, rule, term)) = grid.iter().find(|c| c.0 == *te && c.1 == *td) else {
            continue;
        };
        let rank = order.iter().position(|t| *t == term).unwrap_or(zero);
        let mean_e = s.sum_e / s.scans as f64;
        let mean_abs = s.sum_abs_e / s.scans as f64;
        let (new_rank, why) = if mean_e.abs() >= 0.5 * mean_abs {
            // Lagging: one term toward −sign(e) on the table's scale.
            let r = if mean_e > 0.0 {
                rank.saturating_sub(1)
            } else {
                (rank + 1).min(order.len() - 1)
            };
            (r, "lags")
        } else {
            let r = match rank.cmp(&zero) {
                std::cmp::Ordering::Greater => rank - 1,
                std::cmp::Ordering::Less => rank + 1,
                std::cmp::Ordering::Equal => rank,
            };
            (r, "oscillates")
        };
        if new_rank == rank {
            continue;
        }
        let before = engine.rule_text(&engine.blocks[0].rules[rule]);
        tuned.blocks[0].rules[rule].conclusions[0].term = order[new_rank];
        let after = tuned.rule_text(&tuned.blocks[0].rules[rule]);
        changes.push(Change {
            rule: rule + 1,
            before,
            after,
            iae: s.iae,
            why,
        });
    }
    tuned
        .validate()
        .map_err(|e| MiningError::RuleBase(e.to_string()))?;
    Ok((tuned, changes))
}

#[cfg(test)]
mod tests {
    use super::*;

    const FLL: &str = include_str!("../../../assets/fuzzy/seed003_e_de.fll");

    #[test]
    fn a_lagging_cell_gets_a_stronger_consequent_and_nothing_else_changes() {
        let engine = Engine::from_fll(FLL, "seed003").expect("loads");
        // Every scan in cell (e = PS, de = ZE) with a positive error: it lags there.
        let scans = vec![(0.5, 0.0, 0.01); 100];
        let (tuned, changes) = tune_rules(&engine, &scans, 1e-3, 3).expect("tunes");
        assert_eq!(changes.len(), 1, "{changes:?}");
        assert_eq!(changes[0].before, "if e is PS and de is ZE then du is NS");
        assert_eq!(changes[0].after, "if e is PS and de is ZE then du is NL");
        let differ = engine.blocks[0]
            .rules
            .iter()
            .zip(&tuned.blocks[0].rules)
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(differ, 1);
        // Oscillating around zero in (PS, ZE): softened toward ZE instead.
        let scans: Vec<_> = (0..100)
            .map(|i| (0.5, 0.0, if i % 2 == 0 { 0.01 } else { -0.01 }))
            .collect();
        let (_, changes) = tune_rules(&engine, &scans, 1e-3, 3).expect("tunes");
        assert_eq!(changes[0].after, "if e is PS and de is ZE then du is ZE");
        // The tuned engine writes and reads back.
        let again = Engine::from_fll(&tuned.to_fll(), "tuned").expect("reads back");
        assert_eq!(again, tuned);
    }
}
