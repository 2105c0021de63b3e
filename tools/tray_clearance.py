#!/usr/bin/env python3
"""How near an arm-hand-drawer recording's TX60 came to the drawer's tray, measured outside
Gauntlet: the recorded /arm/joint_states and /drawer/pose (read with the `mcap` readers of
tools/.venv), every 10 ms, the arm's collision cylinders placed by Pinocchio and their distance
to the tray's boxes by coal (tools/.venv-kin; the boxes and the arm's base as
tools/gen_tray_fixtures.py takes them from assets/scenarios/arm-hand-drawer.toml).

    tools/.venv/bin/python tools/tray_clearance.py RUN.mcap

Prints the nearest link and tray part, when, and how many samples overlapped.
"""
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent


def export(path, out):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    r = make_reader(open(path, "rb"), decoder_factories=[DecoderFactory()])
    tray, nxt, n = None, 0.0, 0
    with open(out, "w") as f:
        for _, ch, msg, m in r.iter_decoded_messages(topics=["/drawer/pose", "/arm/joint_states"]):
            t = msg.log_time / 1e9
            if ch.topic == "/drawer/pose":
                p = m.pose.position
                tray = (p.x, p.y, p.z)
            elif tray is not None and t >= nxt:
                nxt = t + 0.01
                f.write(",".join(str(v) for v in (t, *tray, *m.position[:6])) + "\n")
                n += 1
    if n == 0:
        sys.exit(f"{path}: no /drawer/pose and /arm/joint_states (not an arm-hand-drawer run?)")


def measure(csv):
    import numpy as np
    sys.path.insert(0, str(HERE))
    from gen_tray_fixtures import Station
    st = Station()
    best, overlapping = (np.inf, None, None, None), 0
    for row in np.loadtxt(csv, delimiter=",", ndmin=2):
        d, link, part = st.nearest(row[4:10], row[1:4])
        overlapping += d < 0
        if d < best[0]:
            best = (d, row[0], link, part)
    d, t, link, part = best
    print(f"nearest: {d * 1e3:.1f} mm ({'overlapping' if d < 0 else 'apart'}) at {t:.2f} s, "
          f"{link} and the {part}; {overlapping} of the 10 ms samples overlapped")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--measure":
        measure(sys.argv[2])
    elif len(sys.argv) == 2:
        with tempfile.TemporaryDirectory() as d:
            csv = Path(d) / "arm_and_tray.csv"
            export(sys.argv[1], csv)
            subprocess.run([str(HERE / ".venv-kin" / "bin" / "python"), __file__, "--measure",
                            str(csv)], check=True)
    else:
        sys.exit(__doc__)
