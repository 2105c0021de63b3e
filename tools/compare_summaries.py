#!/usr/bin/env python3
"""Two builds of Gauntlet on the same runs: every scenario the new build lists, seeds given
(default 1-3), `gauntlet run NAME --seed N --json --no-record`; the JSON summaries compared
field by field, the wall-clock ones left out (control-step, physics-step and recording
hand-off times in µs, latency that includes compute time, wall time, deadline misses).

    tools/compare_summaries.py OLD_BINARY NEW_BINARY [--seeds 1 2 3] [--jobs 2]

Exit status 0 if every summary agrees, 1 if one differs (the first differences are printed).
Uses only the standard library.
"""

import argparse
import concurrent.futures
import json
import subprocess
import sys

WALL_CLOCK = ("_us", "wall_time", "latency_ms", "deadline_misses", "worst_at_s")


def wall_clock(key):
    return any(w in key for w in WALL_CLOCK)


def flatten(v, path=""):
    if isinstance(v, dict):
        for k, x in v.items():
            if not wall_clock(k):
                yield from flatten(x, f"{path}.{k}")
    elif isinstance(v, list):
        for i, x in enumerate(v):
            yield from flatten(x, f"{path}[{i}]")
    else:
        yield path, v


def run(binary, name, seed):
    out = subprocess.run(
        [binary, "run", name, "--seed", str(seed), "--json", "--no-record"],
        capture_output=True,
        text=True,
    )
    try:
        return out.returncode, dict(flatten(json.loads(out.stdout)))
    except json.JSONDecodeError:
        return out.returncode, {"error": out.stderr.strip().splitlines()[-1:]}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    p.add_argument("--jobs", type=int, default=2)
    a = p.parse_args()
    listed = subprocess.run([a.new, "run", "--list"], capture_output=True, text=True, check=True)
    names = [line.split()[0] for line in listed.stdout.splitlines() if line.strip()]
    cases = [(n, s) for n in names for s in a.seeds]
    with concurrent.futures.ThreadPoolExecutor(a.jobs) as pool:
        old = list(pool.map(lambda c: run(a.old, *c), cases))
        new = list(pool.map(lambda c: run(a.new, *c), cases))
    differ = 0
    print(f"{'scenario':<18} {'seed':>4} {'fields':>6}  result")
    for (name, seed), (rc_o, o), (rc_n, n) in zip(cases, old, new):
        diffs = [k for k in sorted(set(o) | set(n)) if o.get(k) != n.get(k)]
        if rc_o != rc_n:
            diffs.insert(0, f"exit status {rc_o} -> {rc_n}")
        result = "same" if not diffs else f"DIFFERS in {len(diffs)}: " + ", ".join(
            f"{d} {o.get(d)!r} -> {n.get(d)!r}" for d in diffs[:4]
        )
        differ += bool(diffs)
        print(f"{name:<18} {seed:>4} {len(n):>6}  {result}")
    print(f"{len(cases) - differ} of {len(cases)} summaries the same")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
