#!/usr/bin/env python3
"""The 95 % Wilson score intervals `gauntlet sweep` reports, from scipy
(`scipy.stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")`), for the
unit test of `gauntlet_lab::sweep::wilson_95`. Writes crates/lab/tests/fixtures/wilson.json.

    tools/.venv/bin/python tools/gen_sweep_fixtures.py
"""

import json
import pathlib

import scipy
from scipy.stats import binomtest

CASES = [(18, 28), (0, 10), (10, 10), (100, 100), (98, 100), (1, 1), (0, 1), (5, 6), (64, 100), (999, 1000)]

out = []
for k, n in CASES:
    ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    out.append({"k": k, "n": n, "low": ci.low, "high": ci.high})
path = pathlib.Path(__file__).resolve().parent.parent / "crates" / "lab" / "tests" / "fixtures" / "wilson.json"
path.write_text(json.dumps({"scipy": scipy.__version__, "cases": out}, indent=1) + "\n")
print(f"wrote {path} ({len(out)} cases, scipy {scipy.__version__})")
