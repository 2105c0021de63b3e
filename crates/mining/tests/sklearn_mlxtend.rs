//! `gauntlet mine`'s numerics against scikit-learn and mlxtend (fixtures from
//! `tools/gen_mining_fixtures.py`): PCA's explained variance and components (up to sign),
//! k-means' assignments (up to relabelling) and inertia, apriori's itemsets and the
//! association rules' support, confidence, lift, leverage and conviction.

use gauntlet_mining::{Pca, Transactions, apriori, association_rules, kmeans_n};

#[derive(serde::Deserialize)]
struct PcaRef {
    mean: Vec<f64>,
    components: Vec<f64>,
    explained_variance: Vec<f64>,
    explained_variance_ratio: Vec<f64>,
    projected: Vec<f64>,
}

#[derive(serde::Deserialize)]
struct KMeansRef {
    k: usize,
    labels: Vec<usize>,
    inertia: f64,
}

#[derive(serde::Deserialize)]
struct Trials {
    columns: Vec<String>,
    rows: Vec<Vec<String>>,
}

#[derive(serde::Deserialize)]
struct ItemsetRef {
    items: Vec<String>,
    support: f64,
}

#[derive(serde::Deserialize)]
struct RuleRef {
    antecedent: Vec<String>,
    consequent: Vec<String>,
    support: f64,
    confidence: f64,
    lift: f64,
    leverage: f64,
    conviction: Option<f64>,
}

#[derive(serde::Deserialize)]
struct Fixture {
    width: usize,
    data: Vec<f64>,
    pca: PcaRef,
    kmeans: KMeansRef,
    trials: Trials,
    min_support: f64,
    min_confidence: f64,
    itemsets: Vec<ItemsetRef>,
    rules: Vec<RuleRef>,
}

fn fixture() -> Fixture {
    serde_json::from_str(include_str!("fixtures/mining.json")).expect("parses")
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

#[test]
fn pca_agrees_with_scikit_learn_up_to_sign() {
    let f = fixture();
    let k = f.pca.explained_variance.len();
    let p = Pca::fit(&f.data, f.width, k).expect("fits");
    for (a, b) in p.mean.iter().zip(&f.pca.mean) {
        assert!(close(*a, *b, 1e-12), "mean {a} vs {b}");
    }
    for c in 0..k {
        assert!(close(
            p.explained_variance[c],
            f.pca.explained_variance[c],
            1e-9
        ));
        assert!(close(
            p.explained_variance_ratio[c],
            f.pca.explained_variance_ratio[c],
            1e-9
        ));
        let ours = &p.components[c * f.width..(c + 1) * f.width];
        let theirs = &f.pca.components[c * f.width..(c + 1) * f.width];
        let dot: f64 = ours.iter().zip(theirs).map(|(a, b)| a * b).sum();
        let sign = dot.signum();
        for (a, b) in ours.iter().zip(theirs) {
            assert!((sign * a - b).abs() < 1e-7, "component {c}: {a} vs {b}");
        }
    }
    // The projection, column by column up to the same signs.
    let y = p.transform(&f.data).expect("same width");
    for c in 0..k {
        let sign = (y[c] * f.pca.projected[c]).signum();
        for (a, b) in y
            .iter()
            .skip(c)
            .step_by(k)
            .zip(f.pca.projected.iter().skip(c).step_by(k))
        {
            assert!((sign * a - b).abs() < 1e-6, "{a} vs {b}");
        }
    }
}

#[test]
fn kmeans_agrees_with_scikit_learn_up_to_relabelling() {
    let f = fixture();
    let k = f.pca.explained_variance.len();
    let p = Pca::fit(&f.data, f.width, k).expect("fits");
    let y = p.transform(&f.data).expect("same width");
    let ours = kmeans_n(&y, k, f.kmeans.k, 0, 300, 10).expect("clusters");
    // A one-to-one map from our labels to theirs that explains every row.
    let mut map = vec![None; f.kmeans.k];
    for (a, b) in ours.labels.iter().zip(&f.kmeans.labels) {
        match map[*a] {
            None => map[*a] = Some(*b),
            Some(m) => assert_eq!(m, *b, "our cluster {a} splits theirs"),
        }
    }
    let mut targets: Vec<_> = map.iter().flatten().collect();
    targets.sort();
    targets.dedup();
    assert_eq!(targets.len(), f.kmeans.k);
    assert!(
        close(ours.inertia, f.kmeans.inertia, 1e-9),
        "{} vs {}",
        ours.inertia,
        f.kmeans.inertia
    );
}

#[test]
fn itemsets_and_rules_agree_with_mlxtend() {
    let f = fixture();
    let t = Transactions::from_table(&f.trials.columns, &f.trials.rows).expect("rectangular");
    let names = |items: &[usize]| {
        let mut v: Vec<String> = items.iter().map(|i| t.items[*i].clone()).collect();
        v.sort();
        v
    };
    let sets = apriori(&t, f.min_support, 0).expect("valid");
    assert_eq!(sets.len(), f.itemsets.len());
    for want in &f.itemsets {
        let got = sets
            .iter()
            .find(|s| names(&s.items) == want.items)
            .unwrap_or_else(|| panic!("itemset {:?} missing", want.items));
        assert!(close(got.support, want.support, 1e-12));
    }
    let rules = association_rules(&sets, f.min_confidence);
    assert_eq!(rules.len(), f.rules.len());
    for want in &f.rules {
        let got = rules
            .iter()
            .find(|r| {
                names(&r.antecedent) == want.antecedent && names(&r.consequent) == want.consequent
            })
            .unwrap_or_else(|| {
                panic!("rule {:?} → {:?} missing", want.antecedent, want.consequent)
            });
        assert!(close(got.support, want.support, 1e-12));
        assert!(close(got.confidence, want.confidence, 1e-12));
        assert!(close(got.lift, want.lift, 1e-12));
        assert!(close(got.leverage, want.leverage, 1e-12));
        match want.conviction {
            Some(c) => assert!(close(got.conviction, c, 1e-9), "{} vs {c}", got.conviction),
            None => assert!(got.conviction.is_infinite()),
        }
    }
}
