#!/usr/bin/env python3
"""Gauntlet's Cartesian fingertip mapping (`gauntlet kin retarget`) side by side with
dex-retargeting's PositionOptimizer (PyPI `dex-retargeting`: nlopt's SLSQP over Pinocchio's
kinematics, a Huber loss on the fingertip positions plus a pull toward the last solution) on the
same fingertip targets, both answers re-checked with Pinocchio's forward kinematics of the hand's
URDF (`gauntlet kin hand-urdf`, the coupled joints as <mimic>).

The targets: a human hand (Gauntlet's `human` model: the SAH's kinematics at human size with
human finger ranges, `kin retarget`'s default) closing and
opening its fingers with abduction, at 1 kHz (--n rows), mapped by Gauntlet to robot-fingertip
targets in the palm frame (each human tip relative to its finger's base, scaled by the two
fingers' lengths). Both solvers run the rows in order, each warm-started from its last answer,
neither low-passed. The thumb is redundant for a tip position: Gauntlet takes its base rotation
from the human's joint to joint, and the peer is given that value as a fixed joint, so both place
each tip with the same three joints. Time per step: Gauntlet's from `kin retarget --time` (the step alone), the
peer's around `SeqRetargeting.retarget` in Python (its nlopt solve with the binding's overhead).
Each side runs --rounds times; time is the fastest round's (the machine is shared).

dex-retargeting needs torch and nlopt: this script is not part of CI. It makes its own venv:

    python3 tools/retarget_vs_dex.py [--robot hit-dlr] [--n 2000] [--gauntlet PATH]

(first run: creates tools/.venv-dex with tools/requirements-dex.txt, then re-runs itself in it).
Prints a table; exits 1 if Gauntlet's tips are farther from the targets than the peer's (p99)
or its step is over 50 µs (the issue's goal) at the median.
"""
import argparse
import io
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / "tools" / ".venv-dex"


def ensure_venv():
    """Re-run inside tools/.venv-dex, creating it first if needed."""
    py = VENV / "bin" / "python"
    if Path(sys.prefix).resolve() == VENV.resolve():
        return
    if not py.exists():
        print(f"creating {VENV} (dex-retargeting, torch, Pinocchio; a few minutes)", file=sys.stderr)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run(
            [str(py), "-m", "pip", "install", "-q", "-r", str(ROOT / "tools" / "requirements-dex.txt")],
            check=True,
        )
    os.execv(str(py), [str(py), *sys.argv])


def human_postures(names, n, seed):
    """The human hand's degrees of freedom over n steps: two slow closings and openings of every
    flexion with a spread of the abductions and a little noise (what a glove gives)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    k = np.arange(n)
    s = 0.5 - 0.5 * np.cos(2 * np.pi * 2 * k / n)  # 0 → 1 → 0, twice
    rows = np.zeros((n, len(names)))
    for d, name in enumerate(names):
        phase = 0.3 * d
        if name.endswith("proximal") or name.endswith("medial"):
            rows[:, d] = 1.2 * s * (0.8 + 0.2 * np.sin(2 * np.pi * k / n + phase))
        elif name.endswith("abduction"):
            rows[:, d] = 0.25 * np.sin(2 * np.pi * 3 * k / n + phase)
        elif name == "thumb_base":
            rows[:, d] = 0.8 * s
        else:
            rows[:, d] = 0.0
        rows[:, d] += rng.normal(0.0, 0.003, n)
    return rows


def run_gauntlet(exe, robot, names, postures):
    import numpy as np

    buf = io.StringIO()
    buf.write(",".join(names) + "\n")
    for r in postures:
        buf.write(",".join(f"{v:.9g}" for v in r) + "\n")
    p = subprocess.run(
        [exe, "kin", "retarget", robot, "--time"],
        input=buf.getvalue(),
        capture_output=True,
        text=True,
    )
    if p.returncode != 0:
        sys.exit(f"gauntlet kin retarget failed: {p.stderr.strip()}")
    lines = p.stdout.strip().split("\n")
    head = lines[0].split(",")
    data = np.array([[float(x) for x in l.split(",")] for l in lines[1:]])
    return head, data


def main():
    ensure_venv()
    import numpy as np
    import pinocchio as pin
    from dex_retargeting.retargeting_config import RetargetingConfig

    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robot", default="hit-dlr", help="hit-dlr or sah (the SDH pairs only its thumb)")
    ap.add_argument("--n", type=int, default=2000, help="steps (rows)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--gauntlet", default=str(ROOT / "target" / "release" / "gauntlet"))
    a = ap.parse_args()
    exe = a.gauntlet
    if not Path(exe).exists():
        sys.exit(f"{exe}: not built (cargo build --release, or give --gauntlet)")

    # The human model's degrees of freedom: the independent joints of its URDF.
    import xml.etree.ElementTree as ET

    def independent_joints(hand):
        text = subprocess.run([exe, "kin", "hand-urdf", hand], capture_output=True, text=True, check=True).stdout
        joints = [j for j in ET.fromstring(text).iter("joint") if j.get("type") != "fixed"]
        return text, [j.get("name") for j in joints if j.find("mimic") is None]

    _, names = independent_joints("human")
    postures = human_postures(names, a.n, a.seed)

    g_times = []
    for _ in range(a.rounds):
        head, g = run_gauntlet(exe, a.robot, names, postures)
        g_times.append(g[:, head.index("step_us")])
    g_us = min(g_times, key=lambda t: np.median(t))
    fingers = [h[: -len("_error_m")] for h in head if h.endswith("_error_m")]
    robot_dofs = head[: head.index(f"{fingers[0]}_x")]
    targets = np.stack(
        [g[:, [head.index(f"{f}_{c}") for c in "xyz"]] for f in fingers], axis=1
    )  # (n, fingers, 3)

    urdf, _ = independent_joints(a.robot)
    tmp = Path(tempfile.mkdtemp(prefix="retarget-vs-dex-"))
    urdf_path = tmp / f"{a.robot}.urdf"
    urdf_path.write_text(urdf)
    model = pin.buildModelFromUrdf(str(urdf_path))
    data = model.createData()
    tip_frames = [model.getFrameId(f"{f}_tip") for f in fingers]

    # The URDF's joints: the mimic joints follow their sources; the rest are Gauntlet's DOFs.
    mimic = {}
    for j in ET.fromstring(urdf).iter("joint"):
        m = j.find("mimic")
        if m is not None:
            mimic[j.get("name")] = (m.get("joint"), float(m.get("multiplier", 1)), float(m.get("offset", 0)))
    active = [n for n in model.names[1:] if n not in mimic]
    if sorted(active) != sorted(robot_dofs):
        sys.exit(f"the URDF's independent joints {active} are not Gauntlet's DOFs {robot_dofs}")

    def q_of(dofs_by_name):
        q = np.zeros(model.nq)
        for i, n in enumerate(model.names[1:]):
            if n in mimic:
                src, k, off = mimic[n]
                q[model.joints[i + 1].idx_q] = k * dofs_by_name[src] + off
            else:
                q[model.joints[i + 1].idx_q] = dofs_by_name[n]
        return q

    def tips(q):
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        return np.array([data.oMf[f].translation for f in tip_frames])

    # Gauntlet's answers through Pinocchio.
    g_err = np.zeros((a.n, len(fingers)))
    for k in range(a.n):
        q = q_of({n: g[k, head.index(n)] for n in robot_dofs})
        g_err[k] = np.linalg.norm(tips(q) - targets[k], axis=1)
    g_own = g[:, [head.index(f"{f}_error_m") for f in fingers]]
    own_vs_pin = np.abs(g_own - g_err).max()

    if len(fingers) < 2:
        sys.exit(
            f"{a.robot} pairs {len(fingers)} finger(s) with the human hand; dex-retargeting 0.5.0's "
            "position retargeting needs two or more target links (it squeezes their index array)"
        )
    # Gauntlet's redundant fingers (more than three independent joints: the thumb) take their
    # leading joints from the human's, joint to joint; the peer gets the same values as fixed
    # joints, so both place each tip with the same three.
    fixed = []
    for f in fingers:
        own = [n for n in active if n.startswith(f"{f}_")]
        fixed += own[: max(0, len(own) - 3)]
    solved = [n for n in active if n not in fixed]
    cfg = RetargetingConfig.from_dict(
        {
            "type": "position",
            "urdf_path": str(urdf_path),
            "target_link_names": [f"{f}_tip" for f in fingers],
            "target_joint_names": solved,
            "target_link_human_indices": np.arange(len(fingers)),
            "low_pass_alpha": -1,
        }
    )
    d_times, d_err = [], None
    for r in range(a.rounds):
        ret = cfg.build()
        if list(ret.optimizer.robot.model.names) != list(model.names):
            sys.exit("dex-retargeting's model orders the joints differently from the URDF's: map them")
        ret.reset()
        ret.last_qpos = np.clip(np.zeros(len(solved)), ret.joint_limits[:, 0], ret.joint_limits[:, 1]).astype(np.float32)
        fixed_names = ret.optimizer.fixed_joint_names
        if sorted(fixed_names) != sorted(fixed):
            sys.exit(f"dex-retargeting fixes {fixed_names}, expected {fixed}")
        us = np.zeros(a.n)
        err = np.zeros((a.n, len(fingers)))
        for k in range(a.n):
            t0 = time.perf_counter()
            fixed_q = np.array([g[k, head.index(n)] for n in fixed_names])
            qd = ret.retarget(targets[k], fixed_q)
            us[k] = (time.perf_counter() - t0) * 1e6
            err[k] = np.linalg.norm(tips(qd) - targets[k], axis=1)
        d_times.append(us)
        if d_err is None:
            d_err = err
    d_us = min(d_times, key=lambda t: np.median(t))

    def row(name, us, err):
        e = err.ravel() * 1e3
        return (
            f"{name:<18} {np.median(us):9.1f} {np.percentile(us, 99):9.1f} "
            f"{e.mean():9.3f} {np.percentile(e, 99):9.3f} {e.max():9.3f}"
        )

    print(f"{a.robot}: {a.n} steps, fingers {', '.join(fingers)}; tip errors by Pinocchio's FK")
    print(f"{'':<18} {'p50 µs':>9} {'p99 µs':>9} {'mean mm':>9} {'p99 mm':>9} {'max mm':>9}")
    print(row("gauntlet", g_us, g_err))
    print(row("dex-retargeting", d_us, d_err))
    ratio = np.median(d_us) / np.median(g_us)
    print(f"step time ratio (dex-retargeting / gauntlet, p50): {ratio:.0f}x")
    print(f"gauntlet's own tip error vs Pinocchio's: largest difference {own_vs_pin:.2e} m")
    ok = True
    if np.percentile(g_err, 99) > np.percentile(d_err, 99) + 1e-4:
        print("FAIL: gauntlet's p99 tip error is above dex-retargeting's", file=sys.stderr)
        ok = False
    if np.median(g_us) > 50.0:
        print("FAIL: gauntlet's median step is over 50 µs", file=sys.stderr)
        ok = False
    if own_vs_pin > 1e-6:
        print("FAIL: gauntlet's tip errors disagree with Pinocchio's forward kinematics", file=sys.stderr)
        ok = False
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
