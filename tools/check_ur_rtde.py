#!/usr/bin/env python3
"""Read a UR controller through SDU's ur_rtde (PyPI `ur-rtde`), a client nobody here wrote.

    tools/check_ur_rtde.py HOST [SECONDS]

Connects `RTDEReceiveInterface(HOST)` with its default variable list and frequency (500 Hz on an
e-Series), samples for SECONDS (default 2), and prints JSON: whether it connected, the robot,
safety and runtime modes, how many distinct states its polling saw, and the first and last (timestamp, actual q).
Used by crates/gauntlet/tests/it/ur_rtde.rs against `gauntlet fake-ur`.
"""
import json
import sys
import time

import rtde_receive


def main():
    host = sys.argv[1]
    seconds = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
    r = rtde_receive.RTDEReceiveInterface(host)
    samples = []
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        t = r.getTimestamp()
        if not samples or t != samples[-1][0]:
            samples.append([t] + list(r.getActualQ()))
        time.sleep(0.0005)
    out = {
        "connected": r.isConnected(),
        "robot_mode": r.getRobotMode(),
        "safety_mode": r.getSafetyMode(),
        "runtime_state": r.getRuntimeState(),
        "distinct_states": len(samples),
        "first": samples[0],
        "last": samples[-1],
        "increasing": all(b[0] > a[0] for a, b in zip(samples, samples[1:])),
    }
    r.disconnect()
    print(json.dumps(out))


if __name__ == "__main__":
    main()
