#!/usr/bin/env python3
"""Side-by-side: one evaluation of seed 000's controller in Gauntlet (criterion, `cargo bench`)
and in pyfuzzylite, on the same FLL file and the same 64 inputs; prints both and the ratio.

Run: tools/setup.sh && tools/.venv/bin/python tools/bench_fuzzy.py [--skip-cargo]
"""
import argparse
import json
import math
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
FLL = ROOT / "assets/fuzzy/seed000_joint_velocity.fll"


def inputs() -> list[tuple[float, float]]:
    # The same sequence as crates/gauntlet/benches/control.rs.
    out = []
    for k in range(64):
        a = k * 0.61803398875
        frac = lambda v: v - math.floor(v)  # noqa: E731
        out.append((frac(a) * 2.0 - 1.0, frac(a * 1.7) * 2.0 - 1.0))
    return out


def criterion_ns(name: str) -> float:
    path = ROOT / f"target/criterion/fuzzy_eval_seed000/{name}/new/estimates.json"
    return json.loads(path.read_text())["mean"]["point_estimate"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--skip-cargo", action="store_true", help="reuse the last criterion results")
    args = ap.parse_args()
    if not args.skip_cargo:
        subprocess.run(
            ["cargo", "bench", "-p", "gauntlet", "--bench", "control", "--", "fuzzy_eval_seed000"],
            cwd=ROOT,
            check=True,
        )
    csv = "left_ring,right_x\n" + "".join(f"{a!r},{b!r}\n" for a, b in inputs())
    ref = subprocess.run(
        [sys.executable, str(ROOT / "tools/fuzzy_reference.py"), str(FLL), "--bench", "2000"],
        input=csv,
        capture_output=True,
        text=True,
        check=True,
    )
    py_ns = float(ref.stdout.strip()) * 1e9
    sampled = criterion_ns("centroid_resolution_1000")
    exact = criterion_ns("centroid_exact")
    print(f"{'engine':44} {'per evaluation':>16} {'pyfuzzylite / this':>20}")
    print(f"{'pyfuzzylite 8 (Centroid, resolution 1000)':44} {py_ns / 1e3:13.2f} us {1.0:20.1f}")
    print(f"{'gauntlet (Centroid, resolution 1000)':44} {sampled / 1e3:13.2f} us {py_ns / sampled:20.1f}")
    print(f"{'gauntlet (exact centroid)':44} {exact / 1e3:13.2f} us {py_ns / exact:20.1f}")


if __name__ == "__main__":
    main()
