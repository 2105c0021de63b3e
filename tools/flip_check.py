"""Flip one byte at N evenly spread offsets of a recording and run `gauntlet inspect`, `replay`
and `report` on each damaged copy, beside the reference MCAP reader (Python `mcap`): counts each
command's exit statuses and fails if any crashed (a signal, or Rust's panic status 101) or
took longer than a limit. Exit statuses: 0 whole, 1 replay differs, 3 partial, 4 bad input.

    tools/.venv/bin/python tools/flip_check.py RECORDING.mcap [--flips 176] [--gauntlet target/release/gauntlet]
"""

import argparse
import collections
import os
import subprocess
import sys
import tempfile

from mcap.reader import make_reader

p = argparse.ArgumentParser()
p.add_argument("recording")
p.add_argument("--flips", type=int, default=176)
p.add_argument("--gauntlet", default="target/release/gauntlet")
p.add_argument("--timeout", type=float, default=120.0)
a = p.parse_args()

data = open(a.recording, "rb").read()
counts = {c: collections.Counter() for c in ("inspect", "replay", "report", "python mcap")}
bad = []
with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "flipped.mcap")
    for i in range(a.flips):
        at = (i * len(data)) // a.flips + 17 * i % 97
        at = min(at, len(data) - 1)
        b = bytearray(data)
        b[at] ^= 0xFF
        open(path, "wb").write(b)
        for cmd in ("inspect", "replay", "report"):
            args = [a.gauntlet, cmd, path] + (["--out", os.path.join(tmp, "r.html")] if cmd == "report" else [])
            try:
                r = subprocess.run(args, capture_output=True, timeout=a.timeout)
                code = r.returncode
            except subprocess.TimeoutExpired:
                code = "timeout"
            counts[cmd][code] += 1
            if code not in (0, 1, 3, 4):
                bad.append((at, cmd, code, r.stderr[-300:] if code != "timeout" else b""))
        try:
            with open(path, "rb") as f:
                for _ in make_reader(f).iter_messages():
                    pass
            counts["python mcap"]["read"] += 1
        except Exception as e:  # the reference reader's clean refusal
            counts["python mcap"][type(e).__name__] += 1
print(f"{a.flips} single-byte flips of {a.recording} ({len(data)} bytes)")
for cmd, c in counts.items():
    print(f"  {cmd:12} " + ", ".join(f"{k}: {v}" for k, v in sorted(c.items(), key=str)))
for at, cmd, code, err in bad[:10]:
    print(f"  CRASH at byte {at}: {cmd} exited {code}: {err.decode(errors='replace')}")
sys.exit(1 if bad else 0)
