#!/usr/bin/env python3
"""Two Gauntlet builds side by side on the same machine at the same time: each scenario run
--rounds times by each build, alternating, unrecorded and as fast as the machine allows; the
medians of each run's control-step p50 and p99 and their ratios (new / old), and the ratio of
the smallest p50s (the least disturbed run of each: on a shared machine the most repeatable
figure).

    python3 tools/compare_steps.py OLD_BINARY NEW_BINARY [--rounds 7]

(Build the old one from another commit in a worktree: `git worktree add /tmp/old COMMIT &&
cargo build --release --manifest-path /tmp/old/Cargo.toml`.)
"""
import argparse
import json
import statistics
import subprocess


def run(binary, scenario):
    out = subprocess.run(
        [binary, "run", scenario, "--no-record", "--json"], capture_output=True, text=True
    )
    j = json.loads(out.stdout)
    return j["control_step_us"]["p50"], j["control_step_us"]["p99"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--rounds", type=int, default=7)
    a = ap.parse_args()
    for scenario in ["glove-fuzzy-ur3e", "dual-arm"]:
        res = {"old": [], "new": []}
        for _ in range(a.rounds):
            for who in ["old", "new"]:
                res[who].append(run(getattr(a, who), scenario))
        med = {w: (statistics.median(p[0] for p in r), statistics.median(p[1] for p in r)) for w, r in res.items()}
        low = {w: min(p[0] for p in r) for w, r in res.items()}
        print(
            f"{scenario:<18} old p50 {med['old'][0]:6.1f} p99 {med['old'][1]:6.1f} us | "
            f"new p50 {med['new'][0]:6.1f} p99 {med['new'][1]:6.1f} us | "
            f"ratio p50 {med['new'][0] / med['old'][0]:.2f} p99 {med['new'][1] / med['old'][1]:.2f} | "
            f"smallest p50 {low['old']:.1f} vs {low['new']:.1f} us, ratio {low['new'] / low['old']:.2f}"
        )


if __name__ == "__main__":
    main()
