#!/usr/bin/env python3
"""Reference results for `gauntlet mine`, from scikit-learn (PCA, KMeans) and mlxtend
(apriori, association_rules) on seeded synthetic glove data and grasp trials.

Usage: tools/.venv/bin/python tools/gen_mining_fixtures.py > crates/mining/tests/fixtures/mining.json
"""

import json
import sys

import numpy as np
import pandas as pd
import sklearn
import mlxtend
from mlxtend.frequent_patterns import apriori, association_rules
from mlxtend.preprocessing import TransactionEncoder
from sklearn.cluster import KMeans
from sklearn.decomposition import PCA

SENSORS = 22


def postures(rng, per_type=100):
    """Glove postures (rad) around three grasp archetypes: power (all fingers flexed),
    precision (thumb and index), lateral (thumb against the side of the index)."""
    power = np.full(SENSORS, 1.2)
    precision = np.r_[np.full(6, 0.8), np.full(6, 0.6), np.full(10, 0.1)]
    lateral = np.r_[np.full(4, 0.2), np.full(8, 1.0), np.full(10, 0.5)]
    rows, labels = [], []
    for k, centre in enumerate([power, precision, lateral]):
        rows.append(centre + 0.05 * rng.standard_normal((per_type, SENSORS)))
        labels += [k] * per_type
    return np.vstack(rows), labels


def trials(rng, n=80):
    rows = []
    for _ in range(n):
        weight = rng.choice(["light", "heavy"])
        texture = rng.choice(["smooth", "rough"])
        size = rng.choice(["small", "large"], p=[0.4, 0.6] if weight == "heavy" else [0.6, 0.4])
        if weight == "heavy" and size == "large":
            grasp = rng.choice(["power", "lateral"], p=[0.9, 0.1])
        elif size == "small":
            grasp = rng.choice(["precision", "lateral"], p=[0.8, 0.2])
        else:
            grasp = rng.choice(["power", "precision", "lateral"], p=[0.4, 0.3, 0.3])
        force = "high" if (weight == "heavy") != (rng.random() < 0.1) else "low"
        rows.append([str(weight), str(texture), str(size), str(grasp), str(force)])
    return ["weight", "texture", "size", "grasp", "force"], rows


def main():
    rng = np.random.default_rng(7)
    x, truth = postures(rng)
    pca = PCA(n_components=3).fit(x)
    projected = pca.transform(x)
    km = KMeans(n_clusters=3, n_init=10, random_state=0).fit(projected)

    columns, rows = trials(rng)
    items = [[f"{c}={v}" for c, v in zip(columns, r)] for r in rows]
    te = TransactionEncoder()
    df = pd.DataFrame(te.fit(items).transform(items), columns=te.columns_)
    frequent = apriori(df, min_support=0.1, use_colnames=True)
    rules = association_rules(frequent, len(df), metric="confidence", min_threshold=0.7)

    def finite(v):
        return None if not np.isfinite(v) else float(v)

    json.dump(
        {
            "generator": "tools/gen_mining_fixtures.py",
            "sklearn": sklearn.__version__,
            "mlxtend": mlxtend.__version__,
            "width": SENSORS,
            "data": x.ravel().tolist(),
            "truth": truth,
            "pca": {
                "mean": pca.mean_.tolist(),
                "components": pca.components_.ravel().tolist(),
                "explained_variance": pca.explained_variance_.tolist(),
                "explained_variance_ratio": pca.explained_variance_ratio_.tolist(),
                "projected": projected.ravel().tolist(),
            },
            "kmeans": {
                "k": 3,
                "labels": km.labels_.tolist(),
                "inertia": float(km.inertia_),
                "centers": km.cluster_centers_.ravel().tolist(),
            },
            "trials": {"columns": columns, "rows": rows},
            "min_support": 0.1,
            "min_confidence": 0.7,
            "itemsets": [
                {"items": sorted(s), "support": float(p)} for s, p in zip(frequent["itemsets"], frequent["support"])
            ],
            "rules": [
                {
                    "antecedent": sorted(r.antecedents),
                    "consequent": sorted(r.consequents),
                    "support": float(r.support),
                    "confidence": float(r.confidence),
                    "lift": float(r.lift),
                    "leverage": float(r.leverage),
                    "conviction": finite(r.conviction),
                }
                for r in rules.itertuples()
            ],
        },
        sys.stdout,
    )
    sys.stdout.write("\n")


if __name__ == "__main__":
    main()
