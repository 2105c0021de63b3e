#!/usr/bin/env python3
"""Gauntlet's IK (`gauntlet kin ik`) side by side with TRAC-IK (PyPI `pytracik`) on the same
UR3e targets, every answer of both re-checked with Pinocchio's forward kinematics (PyPI `pin`).

Targets: forward kinematics of N random configurations uniform within the URDF's joint limits.
Two kinds of start, each for both solvers:
  teleop  the true configuration plus N(0, 0.2 rad) per joint (clamped to the limits): what a
          teleoperation loop solving near the robot's current configuration sees;
  cold    every joint at 0 (exactly singular for this arm: a hard start on purpose).
Success: the answer is within the limits and Pinocchio puts its TCP within 1e-4 m and 1e-3 rad
of the target. Time: TRAC-IK per call from Python (its C++ solve with the binding's overhead,
timeout 5 ms, eps 1e-5, Speed); Gauntlet per row from `kin ik --time` (the solve only). Each
solver runs every mode --rounds times (default 3); success is the first round's, time the
fastest round's mean (the machine is shared: the minimum is the least disturbed).

    tools/.venv-kin/bin/python tools/ik_vs_tracik.py [--n 1000] [--seed 1] [--gauntlet PATH]

Prints a table; exits 1 if Gauntlet is below TRAC-IK's success in a mode or under 10x faster.
"""
import argparse
import io
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytracik

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "assets" / "robots" / "ur3e_gripper.urdf"
TOL_M, TOL_RAD = 1e-4, 1e-3


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--gauntlet", default=str(ROOT / "target" / "release" / "gauntlet"))
    a = ap.parse_args()

    urdf = URDF.read_text()
    model = pin.buildModelFromXML(urdf)
    data = model.createData()
    tcp = model.getFrameId("tcp")
    lo, hi = model.lowerPositionLimit.copy(), model.upperPositionLimit.copy()
    names = [model.names[i] for i in range(1, model.njoints)]

    def pose(q):
        pin.framesForwardKinematics(model, data, np.asarray(q, float))
        return data.oMf[tcp].copy()

    def ok(q, target):
        q = np.asarray(q, float)
        if not (np.all(np.isfinite(q)) and np.all(q >= lo - 1e-9) and np.all(q <= hi + 1e-9)):
            return False
        m = pose(q)
        dp = np.linalg.norm(m.translation - target.translation)
        dr = np.linalg.norm(pin.log3(m.rotation.T @ target.rotation))
        return dp <= TOL_M and dr <= TOL_RAD

    rng = np.random.default_rng(a.seed)
    truth = rng.uniform(lo, hi, size=(a.n, len(lo)))
    targets = [pose(q) for q in truth]
    starts = {
        "teleop": np.clip(truth + rng.normal(0.0, 0.2, size=truth.shape), lo, hi),
        "cold": np.zeros_like(truth),
    }

    solver = pytracik.TRAC_IK("base_link", "tcp", urdf, 0.005, 1e-5, pytracik.SolveType.Speed)
    results = {}
    for mode, q0 in starts.items():
        times = []
        for r in range(a.rounds):
            hits, spent = 0, 0.0
            for k, t in enumerate(targets):
                xyzw = pin.Quaternion(t.rotation).coeffs()
                t0 = time.perf_counter()
                out = pytracik.ik(solver, q0[k], *t.translation, *xyzw)
                spent += time.perf_counter() - t0
                hits += int(out[0] >= 0 and ok(out[1:], t))
            times.append(spent / a.n * 1e6)
            if r == 0:
                rate = hits / a.n
        results[("TRAC-IK", mode)] = (rate, min(times))

        rows = io.StringIO()
        rows.write(",".join(["x", "y", "z", "qx", "qy", "qz", "qw"] + [f"start_{n}" for n in names]) + "\n")
        for k, t in enumerate(targets):
            xyzw = pin.Quaternion(t.rotation).coeffs()
            vals = list(t.translation) + list(xyzw) + list(q0[k])
            rows.write(",".join(repr(float(v)) for v in vals) + "\n")
        times = []
        for r in range(a.rounds):
            run = subprocess.run(
                [a.gauntlet, "kin", "ik", "--urdf", str(URDF), "--time"],
                input=rows.getvalue(), capture_output=True, text=True, check=True,
            )
            lines = run.stdout.strip().split("\n")
            head = lines[0].split(",")
            hits, spent = 0, 0.0
            for k, line in enumerate(lines[1:]):
                cells = dict(zip(head, line.split(",")))
                q = [float(cells[n]) for n in names]
                spent += float(cells["solve_us"])
                hits += int(ok(q, targets[k]))
            times.append(spent / a.n)
            if r == 0:
                rate = hits / a.n
        results[("Gauntlet", mode)] = (rate, min(times))

    print(f"{a.n} UR3e targets within the URDF limits, seed {a.seed}; success re-checked with Pinocchio "
          f"{pin.__version__} to {TOL_M:g} m / {TOL_RAD:g} rad")
    print(f"{'':22}{'teleop start':>26}{'cold start (all 0)':>26}")
    for who in ["Gauntlet", "TRAC-IK"]:
        cells = [f"{results[(who, m)][0] * 100:6.1f} %  {results[(who, m)][1]:8.1f} us" for m in starts]
        print(f"{who:22}" + "".join(f"{c:>26}" for c in cells))
    failed = False
    for m in starts:
        g, t = results[("Gauntlet", m)], results[("TRAC-IK", m)]
        ratio = t[1] / g[1]
        print(f"{m:>8}: Gauntlet {ratio:5.1f}x faster per solve, success {g[0] * 100:.1f} % vs {t[0] * 100:.1f} %")
        failed |= g[0] < t[0] or ratio < 10.0
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
