#!/usr/bin/env python3
"""Side-by-side: one evaluation of each benchmark engine in Gauntlet (criterion, `cargo bench`)
and in pyfuzzylite, on the same FLL files and the same 64 input rows; prints the ratios.

Run: tools/setup.sh && tools/.venv/bin/python tools/bench_fuzzy.py [--skip-cargo]
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
ENGINES = ["seed000_joint_velocity", "seed003_e_de", "bench_5in"]
STEP = [0.61803398875, 1.7, 2.3, 2.9, 3.7]


def inputs(n: int) -> list[list[float]]:
    # The same rows as crates/gauntlet/benches/control.rs.
    frac = lambda v: v - math.floor(v)  # noqa: E731
    rows = []
    for k in range(64):
        a = k * STEP[0]
        rows.append([frac(a * (1.0 if d == 0 else STEP[d])) * 2.0 - 1.0 for d in range(n)])
    return rows


def criterion_ns(group: str, name: str) -> float | None:
    path = ROOT / f"target/criterion/{group}/{name}/new/estimates.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())["mean"]["point_estimate"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-cargo", action="store_true", help="reuse the last criterion results")
    args = ap.parse_args()
    if not args.skip_cargo:
        subprocess.run(["cargo", "bench", "-p", "gauntlet", "--bench", "control", "--", "fuzzy_eval"],
                       cwd=ROOT, check=True)
    print(f"{'engine':26} {'method':28} {'per evaluation':>16} {'pyfuzzylite / this':>20}")
    for name in ENGINES:
        fll = ROOT / f"assets/fuzzy/{name}.fll"
        header = [ln.split(":", 1)[1].strip() for ln in fll.read_text().splitlines() if ln.startswith("InputVariable:")]
        rows = inputs(len(header))
        csv = ",".join(header) + "\n" + "".join(",".join(repr(v) for v in r) + "\n" for r in rows)
        n = 200 if name == "bench_5in" else 1000
        ref = subprocess.run([sys.executable, str(ROOT / "tools/fuzzy_reference.py"), str(fll), "--bench", str(n)],
                             input=csv, capture_output=True, text=True, check=True)
        py_ns = float(ref.stdout.strip()) * 1e9
        print(f"{name:26} {'pyfuzzylite 8, Centroid 1000':28} {py_ns / 1e3:13.2f} us {1.0:20.1f}")
        for method, label in [("centroid_resolution_1000", "gauntlet, Centroid 1000"),
                              ("centroid_exact", "gauntlet, exact centroid"),
                              ("compiled_65", "gauntlet, compiled 65/input")]:
            ns = criterion_ns(f"fuzzy_eval_{name}", method)
            if ns is not None:
                print(f"{'':26} {label:28} {ns / 1e3:13.3f} us {py_ns / ns:20.1f}")


if __name__ == "__main__":
    main()
