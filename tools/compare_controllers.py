#!/usr/bin/env python3
"""Run the default scenario with both controllers over several seeds and print a table.

    tools/compare_controllers.py [--seeds 10] [--binary target/release/gauntlet]

Each run is `gauntlet run --controller C --seed S --json`; the same seed gives both controllers
the same operator, gloves and noise. Only the Python standard library is needed.
"""
import argparse
import json
import pathlib
import statistics
import subprocess

ROOT = pathlib.Path(__file__).resolve().parent.parent


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--binary", default=str(ROOT / "target/release/gauntlet"))
    args = ap.parse_args()
    if not pathlib.Path(args.binary).exists():
        subprocess.run(["cargo", "build", "--release", "-p", "gauntlet"], cwd=ROOT, check=True)
    rows = {}
    for controller in ("fuzzy", "piecewise"):
        runs = []
        for seed in range(1, args.seeds + 1):
            out = subprocess.run(
                [args.binary, "run", "--controller", controller, "--seed", str(seed), "--json", "--no-record"],
                capture_output=True,
                text=True,
            )
            runs.append(json.loads(out.stdout))
        rows[controller] = runs

    def stat(runs, f):
        v = [f(r) for r in runs]
        return f"{statistics.mean(v):8.1f} ± {statistics.stdev(v) if len(v) > 1 else 0.0:5.1f}"

    print(f"{args.seeds} seeds per controller (mean ± sd)")
    print(f"{'':28} {'fuzzy (Table 2)':>18} {'piecewise (Eq. 4)':>18}")
    print(f"{'task success':28} " + " ".join(f"{sum(r['task_success'] for r in rows[c]):>15}/{len(rows[c]):<2}" for c in rows))
    metrics = [
        ("placement error, mm", lambda r: r["placement_error_mm"]),
        ("task time, s", lambda r: r["task_time_s"]),
        ("peak joint 1 speed, deg/s", lambda r: r["peak_joint_velocity_deg_s"][0]),
        ("RMS jerk joint 1, deg/s^3", lambda r: r["rms_jerk_deg_s3"][0]),
        ("RMS jerk joint 4, deg/s^3", lambda r: r["rms_jerk_deg_s3"][3]),
        ("supervisor clamps", lambda r: r["supervisor"]["clamped"]),
    ]
    for name, f in metrics:
        print(f"{name:28} " + " ".join(f"{stat(rows[c], f):>18}" for c in rows))


if __name__ == "__main__":
    main()
