#!/usr/bin/env python3
"""Regenerate crates/fuzzy/tests/fixtures/pyfuzzylite.json from pyfuzzylite.

For each FLL file (the shipped controllers under assets/fuzzy/ and the test engines under
crates/fuzzy/tests/fixtures/), evaluates pyfuzzylite on a seeded random sequence of inputs
(including points outside the ranges and exactly on term vertices) at several resolutions, in
order, so state such as lock-previous is exercised too.

Run: tools/setup.sh && tools/.venv/bin/python tools/gen_fuzzy_fixtures.py
"""
import json
import pathlib

import fuzzylite as fl
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
FILES = [
    ROOT / "assets/fuzzy/seed000_joint_velocity.fll",
    ROOT / "assets/fuzzy/seed003_e_de.fll",
    ROOT / "crates/fuzzy/tests/fixtures/mixed.fll",
]
RESOLUTIONS = [100, 1000, 3001]


def evaluate(text: str, resolution: int, rows: np.ndarray) -> list[list[float]]:
    engine = fl.FllImporter().from_string(text)
    for o in engine.output_variables:
        o.defuzzifier.resolution = resolution
    out = []
    for row in rows:
        for v, x in zip(engine.input_variables, row):
            v.value = float(x)
        engine.process()
        out.append([float(np.take(o.value, -1)) for o in engine.output_variables])
    return out


def inputs(engine: fl.Engine, rng: np.random.Generator, n: int) -> np.ndarray:
    cols = []
    for v in engine.input_variables:
        lo, hi = v.minimum, v.maximum
        span = hi - lo
        x = rng.uniform(lo - 0.1 * span, hi + 0.1 * span, n)
        # Exactly on vertices: where edge cases (x == peak) live.
        vertices = [p for t in v.terms for p in t.parameters().split() if np.isfinite(float(p))]
        k = min(len(vertices), n // 4)
        x[:k] = [float(p) for p in vertices[:k]]
        cols.append(x)
    rows = np.stack(cols, axis=1)
    rng.shuffle(rows)
    return rows


def main() -> None:
    rng = np.random.default_rng(2024)
    cases = []
    for path in FILES:
        text = path.read_text()
        rows = inputs(fl.FllImporter().from_string(text), rng, 160)
        for res in RESOLUTIONS:
            cases.append(
                {
                    "file": str(path.relative_to(ROOT)),
                    "resolution": res,
                    "inputs": rows.tolist(),
                    "outputs": evaluate(text, res, rows),
                }
            )
    dest = ROOT / "crates/fuzzy/tests/fixtures/pyfuzzylite.json"
    dest.write_text(json.dumps({"pyfuzzylite": fl.__version__, "cases": cases}))
    print(f"wrote {len(cases)} cases to {dest} (pyfuzzylite {fl.__version__})")


if __name__ == "__main__":
    main()
