#!/usr/bin/env python3
"""Fixtures for the hands' kinematics from Pinocchio (PyPI `pin`): for each shipped hand,
`gauntlet kin hand-urdf NAME` is loaded into Pinocchio, and for random degree-of-freedom vectors
within the limits (coupled joints set from their <mimic> multiplier and offset) every
fingertip's position and its linear Jacobian over the degrees of freedom (a coupled joint's
column added to its master's, times the multiplier) are written to
crates/hands/tests/fixtures/pinocchio_fk.json, which crates/hands/tests/pinocchio_fk.rs compares
with gauntlet_hands::kin.

    tools/.venv-kin/bin/python tools/gen_hand_fixtures.py [--gauntlet target/debug/gauntlet] [--n 10]
"""
import argparse
import json
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "crates" / "hands" / "tests" / "fixtures" / "pinocchio_fk.json"
HANDS = ["hit-dlr", "sah", "sdh"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gauntlet", default=str(ROOT / "target" / "debug" / "gauntlet"))
    ap.add_argument("--n", type=int, default=10)
    ap.add_argument("--seed", type=int, default=7)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    out = {
        "generator": "tools/gen_hand_fixtures.py",
        "pinocchio": pin.__version__,
        "hands": {},
    }
    for hand in HANDS:
        urdf = subprocess.run(
            [a.gauntlet, "kin", "hand-urdf", hand], check=True, capture_output=True, text=True
        ).stdout
        root = ET.fromstring(urdf)
        joints = {}  # name -> (lower, upper, mimic (master, multiplier, offset) or None)
        for j in root.iter("joint"):
            if j.get("type") != "revolute":
                continue
            lim = j.find("limit")
            m = j.find("mimic")
            mimic = None
            if m is not None:
                mimic = (m.get("joint"), float(m.get("multiplier")), float(m.get("offset")))
            joints[j.get("name")] = (float(lim.get("lower")), float(lim.get("upper")), mimic)
        dofs = [n for n, v in joints.items() if v[2] is None]
        model = pin.buildModelFromXML(urdf)
        data = model.createData()
        tips = [f.name for f in model.frames if f.name.endswith("_tip")]
        samples = []
        for _ in range(a.n):
            d = {n: rng.uniform(joints[n][0], joints[n][1]) for n in dofs}
            q = np.zeros(model.nq)
            for jid in range(1, model.njoints):
                name = model.names[jid]
                lo, hi, mimic = joints[name]
                q[model.joints[jid].idx_q] = d[name] if mimic is None else mimic[1] * d[mimic[0]] + mimic[2]
            pin.computeJointJacobians(model, data, q)
            pin.framesForwardKinematics(model, data, q)
            entry = {"dofs": [d[n] for n in dofs], "tips": {}, "jacobians": {}}
            for t in tips:
                fid = model.getFrameId(t)
                entry["tips"][t[: -len("_tip")]] = data.oMf[fid].translation.tolist()
                jac = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
                jd = np.zeros((3, len(dofs)))
                for jid in range(1, model.njoints):
                    name = model.names[jid]
                    mimic = joints[name][2]
                    col = jac[:, model.joints[jid].idx_v]
                    if mimic is None:
                        jd[:, dofs.index(name)] += col
                    else:
                        jd[:, dofs.index(mimic[0])] += mimic[1] * col
                entry["jacobians"][t[: -len("_tip")]] = jd.tolist()
            samples.append(entry)
        out["hands"][hand] = {"dof_names": dofs, "samples": samples}
        print(f"{hand}: {len(dofs)} degrees of freedom, {model.njoints - 1} joints, {len(tips)} tips")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(out, separators=(",", ":")) + "\n")
    print(f"wrote {OUT.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
