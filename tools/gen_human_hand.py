#!/usr/bin/env python3
"""Writes assets/hands/human.toml, the operator's hand for seed 001's Cartesian fingertip
mapping, from assets/hands/sah.toml: the SAH's kinematics (about 1.4 times a human hand, its
file says) at human size, with the human finger constraints REFERENCES.md gives (Lin, Wu & Huang
2000, as cited by seed 000: MCP 0-90 deg, PIP 0-110 deg, DIP 0-90 deg, abduction -15..15 deg, the
DIP coupled to the PIP by 2/3 — that coupling marked unverified there). The thumb keeps the SAH's
ranges (the cited constraints are the fingers'). Lengths, positions and radii scale by 1/1.4,
masses by its cube, torques by its fourth power (the model is kinematic: nothing simulates it).

    python3 tools/gen_human_hand.py        (stdlib only; rewrites the file)
"""
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
K = 1.0 / 1.4
# (lower, upper) deg by joint suffix, and the distal coupling, for the four fingers.
FINGER_RANGES = {"abduction": (-15, 15), "proximal": (0, 90), "medial": (0, 110), "distal": (0, 90)}
DIP_PER_PIP = 2.0 / 3.0

HEADER = """# The operator's hand: a human hand model for Gauntlet (human.toml), written by
# tools/gen_human_hand.py from sah.toml — do not edit by hand.
# The SAH's kinematics (sah.toml: about 1.4 times a human hand) scaled by 1/1.4 to human size,
# with the human finger constraints REFERENCES.md gives (Lin, Wu & Huang 2000, as cited by
# seed 000): MCP (proximal) 0-90 deg, PIP (medial) 0-110 deg, DIP (distal) 0-90 deg, abduction
# -15..15 deg, the DIP coupled to the PIP by 2/3 (that coupling marked unverified there). The
# thumb keeps the SAH's ranges. Used for seed 001's Cartesian fingertip mapping (the glove's table
# read onto it, its fingertips the robot's targets); never simulated: masses and torques are the
# SAH's scaled (by the cube and the fourth power of the scale). Licence: Apache-2.0, as Gauntlet.
"""


def num(v):
    return repr(float(v)) if isinstance(v, float) else repr(v)


def vec(v, k=1.0):
    return "[" + ", ".join(num(round(x * k, 12)) for x in v) + "]"


def main():
    sah = tomllib.loads((ROOT / "assets" / "hands" / "sah.toml").read_text())
    out = [HEADER]
    out.append('name = "human hand (operator model)"')
    out.append('source = """' + HEADER.replace("# ", "").replace("#\n", "\n").strip() + '"""')
    p = sah["palm"]
    out += ["", "[palm]", f"half_extents = {vec(p['half_extents'], K)}", f"centre = {vec(p['centre'], K)}",
            f"mass = {num(round(p['mass'] * K**3, 12))}"]
    for f in sah["fingers"]:
        out += ["", "[[fingers]]", f'name = "{f["name"]}"', f"origin = {vec(f['origin'], K)}",
                f"rpy_deg = {vec(f.get('rpy_deg', [0, 0, 0]))}"]
        if "tip" in f:
            out.append(f"tip = {vec(f['tip'], K)}")
        for j in f["joints"]:
            lo, hi = j["lower_deg"], j["upper_deg"]
            coupled = j.get("coupled")
            suffix = j["name"].rsplit("_", 1)[1]
            if f["name"] != "thumb":
                lo, hi = FINGER_RANGES[suffix]
                if suffix == "distal":
                    coupled = dict(coupled, ratio=DIP_PER_PIP)
            out += ["", "[[fingers.joints]]", f'name = "{j["name"]}"', f"axis = {vec(j['axis'])}"]
            if "origin" in j:
                out.append(f"origin = {vec(j['origin'], K)}")
            out += [f"lower_deg = {num(lo)}", f"upper_deg = {num(hi)}",
                    f"max_torque = {num(round(j['max_torque'] * K**4, 12))}",
                    f"armature = {num(j.get('armature', 0.0))}", f"damping = {num(j.get('damping', 0.0))}",
                    f"length = {num(round(j['length'] * K, 12))}", f"radius = {num(round(j['radius'] * K, 12))}",
                    f"mass = {num(round(j['mass'] * K**3, 12))}"]
            if coupled:
                extra = f", offset_deg = {num(coupled['offset_deg'])}" if "offset_deg" in coupled else ""
                out.append(f'coupled = {{ to = "{coupled["to"]}", ratio = {num(coupled["ratio"])}{extra} }}')
    path = ROOT / "assets" / "hands" / "human.toml"
    path.write_text("\n".join(out) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
