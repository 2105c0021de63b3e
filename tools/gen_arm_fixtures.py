#!/usr/bin/env python3
"""Fixtures for the Staubli arms' forward kinematics from Pinocchio (PyPI `pin`): each of
assets/robots/staubli_tx90.urdf and staubli_tx60.urdf is loaded into Pinocchio and tool0's pose
for random configurations within the limits is written to
crates/kinematics/tests/fixtures/staubli_pinocchio.json, which crates/kinematics/tests/staubli.rs
compares with gauntlet_kinematics::Chain.

    tools/.venv-kin/bin/python tools/gen_arm_fixtures.py [--n 20]
"""
import argparse
import json
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "crates" / "kinematics" / "tests" / "fixtures" / "staubli_pinocchio.json"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=20)
    ap.add_argument("--seed", type=int, default=3)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    out = {"generator": "tools/gen_arm_fixtures.py", "pinocchio": pin.__version__, "arms": {}}
    for arm in ["staubli_tx90", "staubli_tx60"]:
        model = pin.buildModelFromXML((ROOT / "assets" / "robots" / f"{arm}.urdf").read_text())
        data = model.createData()
        tool = model.getFrameId("tool0")
        samples = []
        for _ in range(a.n):
            q = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit)
            pin.framesForwardKinematics(model, data, q)
            m = data.oMf[tool]
            quat = pin.Quaternion(m.rotation)
            samples.append({
                "q": q.tolist(),
                "xyz": m.translation.tolist(),
                "xyzw": [quat.x, quat.y, quat.z, quat.w],
            })
        out["arms"][arm] = samples
        print(f"{arm}: {model.nq} joints, {a.n} configurations")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(out, separators=(",", ":")) + "\n")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
