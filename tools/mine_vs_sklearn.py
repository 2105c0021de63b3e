#!/usr/bin/env python3
"""PCA + k-means on 1 M glove postures × 22 sensors: Gauntlet (`gauntlet-mining`, the example
`grasps_timing`) and scikit-learn on the same data, side by side; prints both times and the
ratio. Compute only (loading excluded on both sides); scikit-learn uses its defaults
(PCA's solver chosen by "auto", KMeans with k-means++ and n_init="auto", i.e. one run).

Usage: tools/.venv/bin/python tools/mine_vs_sklearn.py [ROWS] [REPEATS]
"""

import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from sklearn.cluster import KMeans
from sklearn.decomposition import PCA

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
WIDTH, COMPONENTS, K = 22, 3, 3


def data(rows, seed=3):
    rng = np.random.default_rng(seed)
    centres = np.stack(
        [
            np.full(WIDTH, 1.2),
            np.r_[np.full(6, 0.8), np.full(6, 0.6), np.full(10, 0.1)],
            np.r_[np.full(4, 0.2), np.full(8, 1.0), np.full(10, 0.5)],
        ]
    )
    labels = rng.integers(0, 3, rows)
    return centres[labels] + 0.08 * rng.standard_normal((rows, WIDTH))


def main():
    rows = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 3
    x = np.ascontiguousarray(data(rows))
    subprocess.run(
        ["cargo", "build", "--release", "-q", "-p", "gauntlet-mining", "--example", "grasps_timing"],
        cwd=ROOT,
        check=True,
    )
    exe = os.path.join(ROOT, "target", "release", "examples", "grasps_timing")
    with tempfile.NamedTemporaryFile(suffix=".f64", delete=False) as f:
        x.astype("<f8").tofile(f)
        path = f.name
    ours, theirs = [], []
    try:
        for _ in range(repeats):
            out = subprocess.run([exe, path, str(WIDTH), str(COMPONENTS), str(K)], check=True, capture_output=True, text=True)
            r = json.loads(out.stdout)
            ours.append((r["pca_fit_s"] + r["transform_s"] + r["kmeans_s"], r))
            t = time.perf_counter()
            pca = PCA(n_components=COMPONENTS)
            y = pca.fit_transform(x)
            t_pca = time.perf_counter() - t
            t = time.perf_counter()
            km = KMeans(n_clusters=K, n_init="auto", random_state=0).fit(y)
            t_km = time.perf_counter() - t
            theirs.append((t_pca + t_km, t_pca, t_km, km.inertia_, pca.explained_variance_ratio_))
    finally:
        os.unlink(path)
    best_ours = min(ours, key=lambda o: o[0])
    best_theirs = min(theirs, key=lambda o: o[0])
    r = best_ours[1]
    print(f"{rows} rows x {WIDTH} sensors -> {COMPONENTS} components, k = {K}; best of {repeats}")
    print(f"  Gauntlet      {best_ours[0]:.3f} s  (PCA fit {r['pca_fit_s']:.3f}, project {r['transform_s']:.3f}, k-means {r['kmeans_s']:.3f}; inertia {r['inertia']:.6g})")
    print(f"  scikit-learn  {best_theirs[0]:.3f} s  (PCA {best_theirs[1]:.3f}, k-means {best_theirs[2]:.3f}; inertia {best_theirs[3]:.6g})")
    print(f"  explained variance ratio: Gauntlet {np.round(r['explained_variance_ratio'], 6).tolist()}, scikit-learn {np.round(best_theirs[4], 6).tolist()}")
    print(f"  ratio scikit-learn / Gauntlet: {best_theirs[0] / best_ours[0]:.2f}x")


if __name__ == "__main__":
    main()
