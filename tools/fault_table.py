"""Run every kind of fault through the scenarios with the release binary and print the README's
table of faults and outcomes: what the run ended with, how the arms were stopped, what was
refused or held, whether anything invalid was sent, and how the recording replays.

    cargo build --release && python3 tools/fault_table.py [--gauntlet target/release/gauntlet] [--only SCENARIO]
"""

import argparse
import json
import os
import subprocess
import tempfile

p = argparse.ArgumentParser()
p.add_argument("--gauntlet", default="target/release/gauntlet")
p.add_argument("--only", help="the rows of this scenario only")
a = p.parse_args()

FAULTS = [
    ("glove-fuzzy-ur3e", "right-glove:vanish@3", "glove unplugged mid-motion"),
    ("glove-fuzzy-ur3e", "right-glove:silence@3-4", "glove silent for 1 s"),
    ("glove-fuzzy-ur3e", "left-glove:stutter=6@2-12", "glove stutters (1 sample in 6)"),
    ("glove-fuzzy-ur3e", "right-glove:flood=5@2-12", "glove floods (each sample 5 times)"),
    ("glove-fuzzy-ur3e", "right-glove:nan@3-3.5", "glove NaN burst, 0.5 s"),
    ("glove-fuzzy-ur3e", "right-glove:jump=-2@3", "glove clock jumps back 2 s"),
    ("glove-fuzzy-ur3e", "left-glove:jump=5@3-4", "glove clock jumps ahead 5 s for 1 s"),
    ("glove-fuzzy-ur3e", "arm:disconnect@3", "arm connection lost mid-motion"),
    ("glove-fuzzy-ur3e", "arm:protective-stop@3", "arm protective stop mid-motion"),
    ("glove-fuzzy-ur3e", "recording:disk-full=3000000", "disk full after 3 MB"),
    ("dual-arm", "a-tracker:lose-lock@2-3", "tracker loses lock for 1 s"),
    ("dual-arm", "a-tracker:vanish@3", "tracker unplugged"),
    ("dual-arm", "a-tracker:nan@2-2.2", "tracker NaN burst"),
    ("dual-arm", "a-tracker:drop=2@2-4", "link drops every 2nd reading"),
    ("dual-arm", "b-tracker:delay=0.15@2-4", "link delays 150 ms"),
    ("dual-arm", "a-tracker:duplicate@2-4", "link duplicates"),
    ("dual-arm", "a-tracker:reorder@2-4", "link reorders"),
    ("dual-arm", "b-arm:protective-stop@3", "arm B protective stop"),
    ("arm-hand", "spacemouse:silence@2.2", "SpaceMouse silent while it moves the arm"),
    ("arm-hand", "spacemouse:vanish@2.2", "SpaceMouse unplugged"),
    ("arm-hand", "spacemouse:nan@2.2-2.6", "SpaceMouse NaN burst, 0.4 s"),
    ("arm-hand", "glove:vanish@2.2", "glove unplugged (arm-hand)"),
    ("arm-hand", "glove:silence@16.2-17", "glove silent during the teleoperated hold"),
    ("arm-hand", "glove:nan@16.2-17", "glove NaN burst during the teleoperated hold"),
    ("dual-hand", "a-glove:silence@12.5-13.5", "glove silent while the SAH carries the prism"),
    ("dual-hand", "a-glove:vanish@12.5", "glove unplugged while the SAH carries the prism"),
    ("dual-hand", "b-glove:nan@7-8", "glove NaN burst while the SDH holds the can"),
]

def held(s):
    return s["arm_a"]["steps_holding"] + s["arm_b"]["steps_holding"]


baseline = json.loads(subprocess.run([a.gauntlet, "run", "dual-arm", "--json", "--no-record"],
                                     capture_output=True, text=True).stdout)
print("| fault | `--fault` | run | arms | refused or held | invalid sent | recording |")
print("|---|---|---|---|---|---|---|")
with tempfile.TemporaryDirectory() as tmp:
    for scenario, fault, what in FAULTS:
        if a.only and scenario != a.only:
            continue
        rec = os.path.join(tmp, "f.mcap")
        r = subprocess.run([a.gauntlet, "run", scenario, "--json", "--fault", fault, "--record", rec],
                           capture_output=True, text=True)
        s = json.loads(r.stdout) if r.stdout.strip() else {}
        failure = s.get("failure") or "success"
        if s.get("halted_in_s") is not None:
            arms = f"braked to rest in {s['halted_in_s'] * 1e3:.0f} ms"
        elif s.get("hand", {}).get("stale_puck_steps"):
            arms = "held its target from the watchdog on (0.1 s): the arm settled on it"
        elif "own controller" in failure:
            arms = "its driver takes no command: the robot's own controller stops it"
        else:
            arms = "followed the operator"
        if len(failure) > 90:
            failure = failure[:87] + "…"
        if scenario == "arm-hand":
            h = s["hand"]
            refused = (f"{h['rejected_puck']} SpaceMouse and {h['rejected_glove']} glove readings refused, "
                       f"{h['stale_puck_steps']} steps the arm's target held, {h['stale_glove_steps']} the hand's")
            invalid = s.get("invalid_configurations_sent")
        elif scenario == "dual-hand":
            h = s["hands"]
            rej = s["arm_a"]["rejected_samples"] + s["arm_b"]["rejected_samples"]
            gl = sum(h["rejected_glove"])
            stale = sum(s["stale_commands"])
            objs = ", ".join(f"the {o['name']} {o['drops']} drops" + (" (still held)" if o["held"] else "")
                             for o in h["objects"])
            refused = f"{rej} tracker and {gl} glove readings refused, {stale} stale commands stopped; {objs}"
            invalid = s.get("invalid_configurations_sent")
        elif scenario == "dual-arm":
            rej = s["arm_a"]["rejected_samples"] + s["arm_b"]["rejected_samples"]
            extra = held(s) - held(baseline)
            stale = sum(s["stale_commands"])
            refused = f"{rej} readings refused, {stale} stale commands stopped, {extra:+} steps holding (vs no fault)"
            invalid = s.get("invalid_configurations_sent")
        else:
            refused = f"{s['rejected_samples']} samples refused, {s['supervisor']['stale']} stale commands stopped"
            invalid = s["guard"]["invalid_configurations_sent"]
        rp = subprocess.run([a.gauntlet, "replay", rec], capture_output=True, text=True)
        line = [l for l in rp.stdout.splitlines() if l.startswith("commands")]
        outcome = {0: "whole; replays bit for bit", 3: "readable up to the fault; replays bit for bit up to there (partial)"}.get(rp.returncode, f"replay exit {rp.returncode}")
        n = line[0].split()[1] if line else "?"
        print(f"| {what} | `{fault}` | exit {r.returncode}: {failure} | {arms} | {refused} | {invalid} | {outcome} ({n} commands) |")
