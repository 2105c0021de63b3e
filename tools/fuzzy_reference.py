#!/usr/bin/env python3
"""pyfuzzylite's batch evaluation, for tests and benchmarks: the reference side of
`gauntlet fuzzy eval`.

    fuzzy_reference.py FILE.fll [--resolution N] < inputs.csv > outputs.csv
    fuzzy_reference.py FILE.fll --bench N < inputs.csv    # prints seconds per evaluation

Input CSV: a header of input variable names, then rows. Output CSV: inputs then outputs,
numbers in repr() form so they round-trip.
"""
import argparse
import csv
import sys
import time

import fuzzylite as fl
import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("fll")
    ap.add_argument("--resolution", type=int, default=None)
    ap.add_argument("--bench", type=int, default=0, help="time N evaluations of the rows, print s/eval")
    args = ap.parse_args()
    engine = fl.FllImporter().from_string(open(args.fll).read())
    if args.resolution:
        for o in engine.output_variables:
            o.defuzzifier.resolution = args.resolution
    reader = csv.reader(sys.stdin)
    header = next(reader)
    inputs = [engine.input_variable(name) for name in header]
    rows = [[float(x) for x in r] for r in reader if r]
    if args.bench:
        start = time.perf_counter()
        n = 0
        while n < args.bench:
            for row in rows:
                for v, x in zip(inputs, row):
                    v.value = x
                engine.process()
                n += 1
        print((time.perf_counter() - start) / n)
        return
    out = csv.writer(sys.stdout, lineterminator="\n")
    out.writerow(header + [o.name for o in engine.output_variables])
    for row in rows:
        for v, x in zip(inputs, row):
            v.value = x
        engine.process()
        out.writerow([repr(x) for x in row] + [repr(float(np.take(o.value, -1))) for o in engine.output_variables])


if __name__ == "__main__":
    main()
