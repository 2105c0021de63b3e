#!/usr/bin/env python3
"""Write assets/fuzzy/bench_5in.fll: a large Mamdani engine for benchmarks — five inputs of
three terms each, the full 3^5 = 243-rule table, one output of five terms, centroid 1000.
The consequent of each rule is the rounded mean of its input term indices, so the surface is
smooth and every rule matters. Only the standard library is needed."""
import itertools
import pathlib

TERMS = ["N", "Z", "P"]
OUT = ["NB", "NS", "ZE", "PS", "PB"]


def main() -> None:
    lines = ["# Benchmark engine: 5 inputs x 3 terms, 243 rules (tools/gen_bench_engine.py).",
             "Engine: bench_5in"]
    for i in range(5):
        lines += [f"InputVariable: x{i}", "  enabled: true", "  range: -1.0 1.0", "  lock-range: true",
                  "  term: N Triangle -2.0 -1.0 0.0", "  term: Z Triangle -1.0 0.0 1.0",
                  "  term: P Triangle 0.0 1.0 2.0"]
    lines += ["OutputVariable: y", "  enabled: true", "  range: -1.0 1.0", "  lock-range: false",
              "  aggregation: Maximum", "  defuzzifier: Centroid 1000", "  default: 0.0",
              "  lock-previous: false"]
    for k, name in enumerate(OUT):
        peak = -1.0 + 0.5 * k
        lines.append(f"  term: {name} Triangle {peak - 0.5!r} {peak!r} {peak + 0.5!r}")
    lines += ["RuleBlock: table", "  enabled: true", "  conjunction: Minimum", "  disjunction: Maximum",
              "  implication: Minimum", "  activation: General"]
    for combo in itertools.product(range(3), repeat=5):
        mean = sum(combo) / 5.0  # 0 .. 2
        out = OUT[round(mean * 2)]
        ante = " and ".join(f"x{i} is {TERMS[t]}" for i, t in enumerate(combo))
        lines.append(f"  rule: if {ante} then y is {out}")
    path = pathlib.Path(__file__).resolve().parent.parent / "assets/fuzzy/bench_5in.fll"
    path.write_text("\n".join(lines) + "\n")
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
