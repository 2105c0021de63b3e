#!/usr/bin/env python3
"""Fixtures for the arm-hand guard's moving drawer tray, from Pinocchio and coal (hpp-fcl; PyPI
`pin` brings both): the TX60 of assets/robots/staubli_tx60.urdf at `[arm] base` of
assets/scenarios/arm-hand-drawer.toml, its collision cylinders placed by Pinocchio, and the
drawer's tray (its floor, walls, handle plate and the box round its post, as
`gauntlet_physics::DrawerSpec::tray_boxes` lays them out from `[task.drawer]`) drawn a random
amount; for random configurations the nearest link, tray part and their distance (coal's, 0 when
they overlap) are written to crates/scenarios/tests/fixtures/tray_clearance_coal.json, which the
arm-hand unit tests compare with Gauntlet's collision checker (`clearance_to`, the tray moved by
`move_body`).

    tools/.venv-kin/bin/python tools/gen_tray_fixtures.py [--n 60]
"""
import argparse
import json
import tomllib
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

ROOT = Path(__file__).resolve().parent.parent
URDF = ROOT / "assets" / "robots" / "staubli_tx60.urdf"
SCENARIO = ROOT / "assets" / "scenarios" / "arm-hand-drawer.toml"
OUT = ROOT / "crates" / "scenarios" / "tests" / "fixtures" / "tray_clearance_coal.json"
# crates/physics/src/drawer.rs: wall, floor and handle-plate thickness, m.
WALL, FLOOR, PLATE = 0.005, 0.01, 0.008


def tray_boxes(d):
    """(name, centre, half extents) in the tray's frame, as DrawerSpec::tray_boxes."""
    ix, iy = d["inner_half_m"]
    wall, h = d["wall_m"], d["handle"]
    ox, oy = ix + WALL, iy + WALL
    reach = h["gap_m"] + 2 * h["radius"]
    foot = h["foot_z"] - d["floor_z"]
    return [
        ("tray floor", [0, 0, -FLOOR / 2], [ox, oy, FLOOR / 2]),
        ("tray front wall", [-(ix + WALL / 2), 0, wall / 2], [WALL / 2, oy, wall / 2]),
        ("tray back wall", [ix + WALL / 2, 0, wall / 2], [WALL / 2, oy, wall / 2]),
        ("tray -y wall", [0, -(iy + WALL / 2), wall / 2], [ix, WALL / 2, wall / 2]),
        ("tray +y wall", [0, iy + WALL / 2, wall / 2], [ix, WALL / 2, wall / 2]),
        ("handle plate", [-ox - reach / 2, 0, foot - PLATE / 2], [reach / 2, h["radius"], PLATE / 2]),
        ("handle post", [-ox - h["gap_m"] - h["radius"], 0, foot + h["height"] / 2],
         [h["radius"], h["radius"], h["height"] / 2]),
    ]


class Station:
    """The TX60 at the drawer scenario's base and the tray's boxes, for distances by coal."""

    def __init__(self):
        scenario = tomllib.loads(SCENARIO.read_text())
        self.drawer = scenario["task"]["drawer"]
        self.base = pin.SE3(np.eye(3), np.array(scenario["arm"]["base"], dtype=float))
        self.model = pin.buildModelFromUrdf(str(URDF))
        self.geom = pin.buildGeomFromUrdf(self.model, str(URDF), pin.GeometryType.COLLISION)
        self.data, self.gdata = self.model.createData(), self.geom.createData()
        self.boxes = [(n, np.array(c, float), coal.Box(*(2 * np.array(h, float))))
                      for n, c, h in tray_boxes(self.drawer)]

    def nearest(self, q, tray):
        """The nearest (distance, link, tray part) for joints `q` and the tray's frame at
        `tray` (world); the distance is negative when they overlap."""
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateGeometryPlacements(self.model, self.data, self.geom, self.gdata)
        best = None
        for gi, go in enumerate(self.geom.geometryObjects):
            m = self.base * self.gdata.oMg[gi]
            for name, c, box in self.boxes:
                d = coal.distance(go.geometry, coal.Transform3s(m.rotation, m.translation), box,
                                  coal.Transform3s(np.eye(3), tray + c), coal.DistanceRequest(),
                                  coal.DistanceResult())
                if best is None or d < best[0]:
                    best = (d, self.model.frames[go.parentFrame].name, name)
        return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=60)
    ap.add_argument("--seed", type=int, default=5)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    st = Station()
    d, model = st.drawer, st.model
    samples = []
    while len(samples) < a.n:
        q = rng.uniform(model.lowerPositionLimit, model.upperPositionLimit)
        opening = rng.uniform(0.0, d["travel_m"])
        tray = np.array([d["at"][0] - opening, d["at"][1], d["floor_z"]])
        best = st.nearest(q, tray)
        # Near the tray only (within 0.2 m): what the guard has to tell apart.
        if best[0] < 0.2:
            samples.append({"q": q.tolist(), "tray": tray.tolist(), "distance": max(best[0], 0.0),
                            "link": best[1], "part": best[2]})
    out = {"generator": "tools/gen_tray_fixtures.py", "pinocchio": pin.__version__,
           "coal": coal.__version__, "samples": samples}
    OUT.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {OUT.relative_to(ROOT)}: {len(samples)} configurations, "
          f"{sum(s['distance'] == 0 for s in samples)} touching")


if __name__ == "__main__":
    main()
