//! Association rules as mlxtend computes them: frequent itemsets by apriori (level by level,
//! candidates whose every subset is frequent), then every rule A → C that splits a frequent
//! itemset, with support(A ∪ C), confidence = support(A ∪ C)/support(A), lift =
//! confidence/support(C), leverage = support(A ∪ C) − support(A)·support(C) and conviction =
//! (1 − support(C))/(1 − confidence). Seed 003: "{Object_Weight = Heavy, …} ⇒ {Grasp_Type =
//! Power, Grip_Force_Setpoint = High}".

use crate::MiningError;

/// Transactions over named items (e.g. `weight=heavy`, `grasp=power`).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Transactions {
    /// Item names; an item is its index here.
    pub items: Vec<String>,
    /// Each transaction's items.
    pub rows: Vec<Vec<usize>>,
}

impl Transactions {
    /// From rows of categorical columns: item `column=value` for every cell.
    pub fn from_table(columns: &[String], rows: &[Vec<String>]) -> Result<Self, MiningError> {
        let mut t = Transactions::default();
        for (r, row) in rows.iter().enumerate() {
            if row.len() != columns.len() {
                return Err(MiningError::Row {
                    row: r + 1,
                    why: format!("{} values for {} columns", row.len(), columns.len()),
                });
            }
            let mut items = Vec::with_capacity(row.len());
            for (c, v) in columns.iter().zip(row) {
                if v.is_empty() {
                    continue;
                }
                let name = format!("{c}={v}");
                let k = match t.items.iter().position(|i| *i == name) {
                    Some(k) => k,
                    None => {
                        t.items.push(name);
                        t.items.len() - 1
                    }
                };
                items.push(k);
            }
            items.sort_unstable();
            items.dedup();
            t.rows.push(items);
        }
        Ok(t)
    }
}

/// A frequent itemset.
#[derive(Debug, Clone, PartialEq)]
pub struct Itemset {
    /// Item indices, ascending.
    pub items: Vec<usize>,
    /// Fraction of transactions containing all of them.
    pub support: f64,
}

/// A rule antecedent → consequent.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// If these…
    pub antecedent: Vec<usize>,
    /// … then these.
    pub consequent: Vec<usize>,
    /// support(A ∪ C).
    pub support: f64,
    /// support(A ∪ C) / support(A).
    pub confidence: f64,
    /// confidence / support(C).
    pub lift: f64,
    /// support(A ∪ C) − support(A)·support(C).
    pub leverage: f64,
    /// (1 − support(C)) / (1 − confidence); infinite when confidence is 1.
    pub conviction: f64,
}

/// Bitset of the transactions holding each item.
fn columns(t: &Transactions) -> Vec<Vec<u64>> {
    let words = t.rows.len().div_ceil(64);
    let mut cols = vec![vec![0u64; words]; t.items.len()];
    for (r, row) in t.rows.iter().enumerate() {
        for &i in row {
            if let Some(col) = cols.get_mut(i) {
                col[r / 64] |= 1 << (r % 64);
            }
        }
    }
    cols
}

fn support_of(items: &[usize], cols: &[Vec<u64>], n: usize, scratch: &mut Vec<u64>) -> f64 {
    scratch.clear();
    scratch.extend_from_slice(&cols[items[0]]);
    for &i in &items[1..] {
        for (a, b) in scratch.iter_mut().zip(&cols[i]) {
            *a &= b;
        }
    }
    scratch
        .iter()
        .map(|w| w.count_ones() as usize)
        .sum::<usize>() as f64
        / n as f64
}

/// Every itemset with support ≥ `min_support` (mlxtend's `apriori`), by size then items.
/// `max_len` bounds the itemsets' size (0: no bound).
pub fn apriori(
    t: &Transactions,
    min_support: f64,
    max_len: usize,
) -> Result<Vec<Itemset>, MiningError> {
    if !(min_support > 0.0 && min_support <= 1.0) {
        return Err(MiningError::Parameter {
            what: "min_support",
            value: min_support,
            why: "must be in (0, 1]",
        });
    }
    let n = t.rows.len();
    if n == 0 {
        return Ok(Vec::new());
    }
    let cols = columns(t);
    let mut scratch = Vec::new();
    let mut out = Vec::new();
    let mut level: Vec<Vec<usize>> = (0..t.items.len())
        .filter(|&i| support_of(&[i], &cols, n, &mut scratch) >= min_support)
        .map(|i| vec![i])
        .collect();
    let mut size = 1;
    while !level.is_empty() {
        for items in &level {
            out.push(Itemset {
                support: support_of(items, &cols, n, &mut scratch),
                items: items.clone(),
            });
        }
        if max_len != 0 && size >= max_len {
            break;
        }
        // Join itemsets sharing all but their last item; keep candidates whose every subset
        // of one size less is frequent.
        let mut next = Vec::new();
        for a in 0..level.len() {
            for b in a + 1..level.len() {
                let (x, y) = (&level[a], &level[b]);
                if x[..size - 1] != y[..size - 1] {
                    continue;
                }
                let mut c = x.clone();
                c.push(y[size - 1]);
                c.sort_unstable();
                let all_frequent = (0..c.len()).all(|drop| {
                    let sub: Vec<usize> = c
                        .iter()
                        .enumerate()
                        .filter(|(k, _)| *k != drop)
                        .map(|(_, v)| *v)
                        .collect();
                    level.binary_search(&sub).is_ok()
                });
                if all_frequent && support_of(&c, &cols, n, &mut scratch) >= min_support {
                    next.push(c);
                }
            }
        }
        next.sort();
        next.dedup();
        level = next;
        size += 1;
    }
    Ok(out)
}

/// Every rule from the frequent itemsets with confidence ≥ `min_confidence` (mlxtend's
/// `association_rules(metric="confidence")`).
pub fn association_rules(itemsets: &[Itemset], min_confidence: f64) -> Vec<Rule> {
    let support = |items: &[usize]| {
        itemsets
            .iter()
            .find(|s| s.items == items)
            .map(|s| s.support)
    };
    let mut rules = Vec::new();
    for set in itemsets.iter().filter(|s| s.items.len() >= 2) {
        let m = set.items.len();
        // Every non-empty proper subset as the antecedent.
        for mask in 1..(1u64 << m) - 1 {
            let (a, c): (Vec<usize>, Vec<usize>) = {
                let mut a = Vec::new();
                let mut c = Vec::new();
                for (k, &i) in set.items.iter().enumerate() {
                    if mask >> k & 1 == 1 {
                        a.push(i)
                    } else {
                        c.push(i)
                    }
                }
                (a, c)
            };
            // Subsets of a frequent itemset are frequent: both supports exist.
            let (Some(sa), Some(sc)) = (support(&a), support(&c)) else {
                continue;
            };
            let confidence = set.support / sa;
            if confidence < min_confidence {
                continue;
            }
            rules.push(Rule {
                support: set.support,
                confidence,
                lift: confidence / sc,
                leverage: set.support - sa * sc,
                conviction: if confidence >= 1.0 {
                    f64::INFINITY
                } else {
                    (1.0 - sc) / (1.0 - confidence)
                },
                antecedent: a,
                consequent: c,
            });
        }
    }
    rules
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shop() -> Transactions {
        let cols = vec!["a".to_owned(), "b".to_owned()];
        let rows: Vec<Vec<String>> = [["x", "y"], ["x", "y"], ["x", "z"], ["w", "y"]]
            .iter()
            .map(|r| r.iter().map(|s| (*s).to_owned()).collect())
            .collect();
        Transactions::from_table(&cols, &rows).expect("rectangular")
    }

    #[test]
    fn supports_and_rules_by_hand() {
        let t = shop();
        let sets = apriori(&t, 0.5, 0).expect("valid");
        let name = |s: &Itemset| {
            s.items
                .iter()
                .map(|i| t.items[*i].as_str())
                .collect::<Vec<_>>()
        };
        let found: Vec<(Vec<&str>, f64)> = sets.iter().map(|s| (name(s), s.support)).collect();
        assert!(found.contains(&(vec!["a=x"], 0.75)));
        assert!(found.contains(&(vec!["b=y"], 0.75)));
        assert!(found.contains(&(vec!["a=x", "b=y"], 0.5)));
        assert_eq!(found.len(), 3);
        let rules = association_rules(&sets, 0.6);
        assert_eq!(rules.len(), 2);
        let r = &rules[0];
        assert!((r.confidence - 2.0 / 3.0).abs() < 1e-12);
        assert!((r.lift - (2.0 / 3.0) / 0.75).abs() < 1e-12);
        assert!(apriori(&t, 0.0, 0).is_err());
    }
}
