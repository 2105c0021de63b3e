#!/usr/bin/env python3
"""Regenerate crates/fuzzy/tests/fixtures/conformance.json: fuzzylite conformance cases.

Two kinds of case, each an FLL text plus pyfuzzylite's outputs for a sequence of inputs:
- feature engines: one per term class, T-norm, S-norm, hedge, activation method and
  defuzzifier, so every one of them is exercised on its own;
- random engines: inputs, terms, operators, rules, hedges, weights and defuzzifiers drawn at
  random (Mamdani, Larsen, Takagi-Sugeno and Tsukamoto outputs).

Run: tools/setup.sh && tools/.venv/bin/python tools/gen_fuzzy_conformance.py
"""
import json
import pathlib
import random

import fuzzylite as fl
import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
DEST = ROOT / "crates/fuzzy/tests/fixtures/conformance.json"

TNORMS = ["AlgebraicProduct", "BoundedDifference", "DrasticProduct", "EinsteinProduct",
          "HamacherProduct", "Minimum", "NilpotentMinimum"]
SNORMS = ["AlgebraicSum", "BoundedSum", "DrasticSum", "EinsteinSum", "HamacherSum", "Maximum",
          "NilpotentMaximum", "NormalizedSum", "UnboundedSum"]
HEDGES = ["not", "very", "somewhat", "seldom", "extremely"]
ACTIVATIONS = ["General", "First 2 0.1", "Last 2 0.0", "Highest 2", "Lowest 2", "Proportional",
               "Threshold > 0.3", "Threshold <= 0.6", "First 1 0.0", "Highest 1"]
INTEGRAL = ["Centroid", "Bisector", "LargestOfMaximum", "MeanOfMaximum", "SmallestOfMaximum"]
CLASSES = ["Triangle", "Trapezoid", "Rectangle", "Ramp", "Gaussian", "GaussianProduct", "Bell",
           "Sigmoid", "SigmoidDifference", "SigmoidProduct", "PiShape", "SShape", "ZShape", "Spike",
           "Cosine", "Concave", "Binary", "Arc", "SemiEllipse", "Discrete"]
MONOTONIC = ["Ramp", "Sigmoid", "SShape", "ZShape", "Concave", "Arc"]


def num(x: float) -> str:
    return repr(float(x))


def term(rng: random.Random, cls: str, lo: float, hi: float) -> str:
    span = hi - lo
    u = lambda a=0.0, b=1.0: lo + span * rng.uniform(a, b)  # noqa: E731
    c = u(0.1, 0.9)
    w = span * rng.uniform(0.15, 0.6)
    p: list[float]
    if cls == "Triangle":
        p = sorted([u(), u(), u()])
    elif cls in ("Trapezoid", "PiShape"):
        p = sorted([u(), u(), u(), u()])
    elif cls in ("Rectangle", "SemiEllipse"):
        p = sorted([u(), u()])
    elif cls in ("Ramp", "SShape", "ZShape", "Arc"):
        a, b = u(), u()
        while abs(a - b) < 0.05 * span:
            b = u()
        p = [a, b]
    elif cls == "Gaussian":
        p = [c, w / 2]
    elif cls == "GaussianProduct":
        a, b = sorted([u(), u()])
        p = [a, w / 3, b, w / 3]
    elif cls == "Bell":
        p = [c, w / 2, rng.uniform(1.0, 4.0)]
    elif cls == "Sigmoid":
        p = [c, rng.choice([-1, 1]) * rng.uniform(2.0, 20.0) / span]
    elif cls in ("SigmoidDifference", "SigmoidProduct"):
        a, b = sorted([u(), u()])
        s = rng.uniform(5.0, 30.0) / span
        p = [a, s, s if cls == "SigmoidDifference" else -s, b]
    elif cls in ("Spike", "Cosine"):
        p = [c, w]
    elif cls == "Concave":
        e = u(0.2, 0.8)
        p = [e + rng.choice([-1, 1]) * span * rng.uniform(0.1, 0.3), e]
    elif cls == "Binary":
        p = [c, c + rng.choice([-1, 1]) * span]
    elif cls == "Discrete":
        xs = sorted(u() for _ in range(rng.randint(2, 5)))
        p = [v for x in xs for v in (x, rng.uniform(0.0, 1.0))]
    else:
        raise ValueError(cls)
    if rng.random() < 0.2 and cls != "Discrete":
        p.append(rng.uniform(0.5, 1.0))  # height
    return f"{cls} " + " ".join(num(v) for v in p)


def proposition(rng: random.Random, var: str, terms: list[str], hedge_p: float) -> str:
    hedges = []
    while rng.random() < hedge_p and len(hedges) < 2:
        hedges.append(rng.choice(HEDGES))
    if rng.random() < 0.03:
        return f"{var} is any"
    return f"{var} is {' '.join(hedges + [rng.choice(terms)])}"


def random_engine(rng: random.Random, index: int, kind: str) -> str:
    n_in = rng.randint(1, 3)
    lines = [f"Engine: random_{index}_{kind}"]
    inputs = []
    for i in range(n_in):
        lo = rng.uniform(-5, 0)
        hi = lo + rng.uniform(1, 10)
        names = [f"t{i}{k}" for k in range(rng.randint(2, 4))]
        inputs.append((f"in{i}", names, lo, hi))
        lines += [f"InputVariable: in{i}", "  enabled: true", f"  range: {num(lo)} {num(hi)}",
                  f"  lock-range: {str(rng.random() < 0.5).lower()}"]
        for n in names:
            lines.append(f"  term: {n} {term(rng, rng.choice(CLASSES), lo, hi)}")
    outputs = []
    for o in range(rng.randint(1, 2)):
        lo = rng.uniform(-3, 0)
        hi = lo + rng.uniform(1, 6)
        names = [f"o{o}{k}" for k in range(rng.randint(2, 4))]
        outputs.append((f"out{o}", names))
        if kind == "mamdani":
            defuzz = f"{rng.choice(INTEGRAL)} {rng.choice([101, 500, 1000])}"
            # HamacherSum aggregates two memberships near 1 as (a + b − 2ab)/(1 − ab): 0/0 in
            # the limit, so one ulp upstream changes the set visibly. The feature engines test
            # it where it is well conditioned; random engines leave it out as an aggregation.
            agg = rng.choice([n for n in SNORMS if n != "HamacherSum"])
            terms = [term(rng, rng.choice(CLASSES), lo, hi) for _ in names]
        elif kind == "takagi_sugeno":
            defuzz = rng.choice(["WeightedAverage TakagiSugeno", "WeightedSum TakagiSugeno", "WeightedAverage Automatic"])
            agg = rng.choice(["none", "Maximum", "AlgebraicSum"])
            terms = []
            for _ in names:
                if rng.random() < 0.5:
                    terms.append(f"Constant {num(rng.uniform(lo, hi))}")
                else:
                    coeffs = [rng.uniform(-2, 2) for _ in range(n_in + rng.randint(0, 1))]
                    terms.append("Linear " + " ".join(num(c) for c in coeffs))
        else:  # tsukamoto
            defuzz = rng.choice(["WeightedAverage Tsukamoto", "WeightedSum Tsukamoto", "WeightedAverage Automatic"])
            agg = rng.choice(["none", "Maximum"])
            terms = [term(rng, rng.choice(MONOTONIC), lo, hi) for _ in names]
        lines += [f"OutputVariable: out{o}", "  enabled: true", f"  range: {num(lo)} {num(hi)}",
                  f"  lock-range: {str(rng.random() < 0.3).lower()}", f"  aggregation: {agg}",
                  f"  defuzzifier: {defuzz}",
                  f"  default: {rng.choice(['nan', '0.0', num(lo)])}",
                  f"  lock-previous: {str(rng.random() < 0.3).lower()}"]
        for n, t in zip(names, terms):
            lines.append(f"  term: {n} {t}")
    activation = rng.choice(ACTIVATIONS)
    if kind == "tsukamoto" and activation == "General":
        activation = "Proportional"  # General fires zero-degree rules; tsukamoto(0) is ±inf
    lines += ["RuleBlock: rules", "  enabled: true",
              f"  conjunction: {rng.choice(TNORMS)}",
              f"  disjunction: {rng.choice([n for n in SNORMS if n != 'HamacherSum'])}",
              f"  implication: {rng.choice(TNORMS) if kind == 'mamdani' else 'none'}",
              f"  activation: {activation}"]
    for _ in range(rng.randint(3, 12)):
        parts = [proposition(rng, v, t, 0.3) for v, t, _, _ in rng.sample(inputs, rng.randint(1, n_in))]
        text = parts[0]
        for p in parts[1:]:
            text += f" {rng.choice(['and', 'or'])} {p}"
        if len(parts) > 2 and rng.random() < 0.3:
            first, rest = text.split(" ", 1)[0], text
            text = f"( {parts[0]} {rng.choice(['and', 'or'])} {parts[1]} ) and {' and '.join(parts[2:])}"
        concl = []
        for name, terms in rng.sample(outputs, rng.randint(1, len(outputs))):
            hedge = f"{rng.choice(['very', 'somewhat'])} " if rng.random() < 0.15 and kind == "mamdani" else ""
            concl.append(f"{name} is {hedge}{rng.choice(terms)}")
        weight = f" with {num(rng.uniform(0.3, 1.0))}" if rng.random() < 0.25 else ""
        lines.append(f"  rule: if {text} then {' and '.join(concl)}{weight}")
    return "\n".join(lines) + "\n"


def feature_engines() -> list[str]:
    """One small engine per feature, on a 2-input, 1-output skeleton."""
    base_in = """InputVariable: a
  enabled: true
  range: 0.0 1.0
  lock-range: false
  term: lo {lo}
  term: hi {hi}
InputVariable: b
  enabled: true
  range: -1.0 1.0
  lock-range: true
  term: neg Trapezoid -1.0 -1.0 -0.5 0.2
  term: pos Triangle -0.2 0.6 1.0
"""
    out = """OutputVariable: y
  enabled: true
  range: 0.0 2.0
  lock-range: false
  aggregation: {agg}
  defuzzifier: {defuzz}
  default: nan
  lock-previous: false
  term: small {small}
  term: big {big}
"""
    block = """RuleBlock: rules
  enabled: true
  conjunction: {conj}
  disjunction: {disj}
  implication: {imp}
  activation: {act}
  rule: if a is {h}lo and b is neg then y is small
  rule: if a is hi or b is pos then y is big
  rule: if a is {h}hi and b is {h}neg then y is big with 0.7
  rule: if ( a is lo or a is hi ) and b is pos then y is small with 0.4
"""
    engines = []

    def add(name: str, lo="Triangle -0.5 0.0 0.7", hi="Triangle 0.3 1.0 1.5", agg="Maximum",
            defuzz="Centroid 1000", small="Triangle 0.0 0.5 1.2", big="Triangle 0.8 1.5 2.0",
            conj="Minimum", disj="Maximum", imp="Minimum", act="General", h=""):
        engines.append(f"Engine: feature_{name}\n" + base_in.format(lo=lo, hi=hi)
                       + out.format(agg=agg, defuzz=defuzz, small=small, big=big)
                       + block.format(conj=conj, disj=disj, imp=imp, act=act, h=h))

    rng = random.Random(7)
    for cls in CLASSES:
        add(f"term_{cls}", lo=term(rng, cls, 0.0, 1.0), hi=term(rng, cls, 0.0, 1.0),
            small=term(rng, cls, 0.0, 2.0), big=term(rng, cls, 0.0, 2.0))
    for t in TNORMS:
        add(f"conjunction_{t}", conj=t)
        add(f"implication_{t}", imp=t)
    for s in SNORMS:
        add(f"disjunction_{s}", disj=s)
        add(f"aggregation_{s}", agg=s)
    for h in HEDGES:
        add(f"hedge_{h}", h=f"{h} ")
    for i, a in enumerate(ACTIVATIONS):
        add(f"activation_{i}", act=a)
    for d in INTEGRAL:
        for r in (100, 1000):
            add(f"defuzzifier_{d}_{r}", defuzz=f"{d} {r}")
    add("larsen", imp="AlgebraicProduct")
    add("takagi_sugeno", defuzz="WeightedAverage TakagiSugeno", small="Constant 0.3", big="Linear 1.5 -0.5 0.2", imp="none")
    add("takagi_sugeno_sum", defuzz="WeightedSum TakagiSugeno", small="Constant 0.3", big="Linear 1.5 -0.5", imp="none")
    add("tsukamoto", defuzz="WeightedAverage Tsukamoto", small="Ramp 1.5 0.1", big="Sigmoid 1.0 6.0", imp="none", act="Proportional")
    add("tsukamoto_sum", defuzz="WeightedSum Tsukamoto", small="ZShape 0.2 1.6", big="SShape 0.3 1.9", imp="none", act="Highest 2")
    add("tsukamoto_concave_arc", defuzz="WeightedAverage Automatic", small="Concave 0.5 1.0", big="Arc 0.2 1.8", imp="none", act="Proportional")
    return engines


TIE_SENSITIVE = (fl.Bisector, fl.LargestOfMaximum, fl.MeanOfMaximum, fl.SmallestOfMaximum)
NEAR = 1e-9


def near_tie(a: np.ndarray, b: float) -> bool:
    """Whether values in `a` lie within NEAR (relative) of `b` without being equal to it."""
    a = a[np.isfinite(a)]
    gap = np.abs(a - b)
    return bool(np.any((gap > 0) & (gap <= NEAR * max(abs(b), 1e-300))))


def tie_defuzzify(d: fl.Defuzzifier, x: np.ndarray, y: np.ndarray) -> float:
    """Bisector and the maximum defuzzifiers on given samples, as fuzzylite computes them."""
    import warnings

    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if isinstance(d, fl.Bisector):
            area = np.nancumsum(y)
            area = np.abs(area / area[-1] - 0.5)
            return float(np.nanmean(np.where(area == area.min(), x, np.nan)))
        hit = np.where((y > 0) & (y == y.max()), x, np.nan)
        if np.all(np.isnan(hit)):
            return float("nan")
        if isinstance(d, fl.LargestOfMaximum):
            return float(np.nanmax(hit))
        if isinstance(d, fl.SmallestOfMaximum):
            return float(np.nanmin(hit))
        return float(np.nanmean(hit))


def ambiguous(engine: fl.Engine) -> str | None:
    """Why this evaluation hangs on a near tie that one ulp could flip, if it does.

    numpy's vectorised exp (and friends) may differ from libm's by one ulp. Where fuzzylite
    decides by exact comparison — which rules Highest/Lowest/First/Last/Threshold pick, and
    which samples Bisector and the maximum defuzzifiers pick — such an ulp can change the
    answer in any implementation. Those rows are left out of the fixtures (and counted), so
    the remaining rows can be compared strictly.
    """
    for block in engine.rule_blocks:
        degrees = np.array([float(r.activation_degree) for r in block.rules])
        act = block.activation
        if isinstance(act, (fl.Highest, fl.Lowest)):
            pos = degrees[degrees > 0]
            if any(near_tie(pos, d) for d in pos):
                return "near tie between rule degrees"
        if isinstance(act, (fl.First, fl.Last)) and (near_tie(degrees, act.threshold) or near_tie(degrees, 0.0)):
            return "degree near the threshold"
        if isinstance(act, fl.Threshold) and near_tie(degrees, act.threshold):
            return "degree near the threshold"
        # The drastic norms jump at exactly 1 (product) and 0 (sum).
        drastic = any(isinstance(n, (fl.DrasticProduct, fl.DrasticSum))
                      for n in (block.conjunction, block.disjunction, block.implication))
        jump = (np.abs(degrees - 1.0) <= NEAR) | ((degrees != 0.0) & (np.abs(degrees) <= NEAR))
        if drastic and np.any(jump):
            return "degree near a drastic norm's jump"
    for o in engine.output_variables:
        if isinstance(o.defuzzifier, fl.WeightedDefuzzifier) and o.fuzzy.terms:
            for g in o.fuzzy.grouped_terms().values():
                h = getattr(g.term, "height", 1.0)
                # Tsukamoto inverses take square roots and logs of (h - w): one ulp of w
                # across h turns an answer into NaN.
                if abs(float(g.degree) - h) <= NEAR * abs(h):
                    return "degree near the term height"
                # ... and divide by w (Concave) or take log(h/w - 1): w near 0 is as bad.
                tsukamoto = all(t.is_monotonic() for t in o.terms)
                if tsukamoto and 0.0 < abs(float(g.degree)) <= 1e-6:
                    return "Tsukamoto degree near 0"
        if isinstance(o.defuzzifier, TIE_SENSITIVE) and o.fuzzy.terms:
            x = fl.Op.midpoints(o.minimum, o.maximum, o.defuzzifier.resolution)
            y = o.fuzzy.membership(x)
            top = np.nanmax(y)
            if 0.0 < top < 1e-6:
                return "fuzzy output below 1e-6"
            # Nudge every sample by a few ulps: if the answer moves, it hangs on rounding
            # (ties, or a norm such as HamacherSum near 1 that amplifies ulps).
            jitter = np.random.default_rng(0).choice([-1.0, 1.0], size=y.shape) * 4e-16
            a, b = tie_defuzzify(o.defuzzifier, x, y), tie_defuzzify(o.defuzzifier, x, y * (1.0 + jitter))
            if not (np.isnan(a) and np.isnan(b)) and not abs(a - b) <= 1e-12 * max(abs(a), 1.0):
                return "answer moves with a few ulps of the fuzzy output"
    return None


def evaluate(text: str, rows: np.ndarray) -> tuple[list[list[float]], list[list[float]]]:
    engine = fl.FllImporter().from_string(text)
    kept, out = [], []
    for row in rows:
        for v, x in zip(engine.input_variables, row):
            v.value = float(x)
        engine.process()
        if ambiguous(engine):
            if any(o.lock_previous for o in engine.output_variables):
                break  # later rows depend on this one
            # A fresh engine for the next row, so the Rust side sees the same state.
            engine = fl.FllImporter().from_string(text)
            continue
        kept.append(row.tolist())
        out.append([encode(float(np.take(o.value, -1))) for o in engine.output_variables])
    return kept, out


def encode(x: float) -> float | str:
    """JSON has no NaN or infinity: write those as the strings "nan", "inf", "-inf"."""
    return x if np.isfinite(x) else repr(x)


def inputs_for(text: str, rng: np.random.Generator, n: int) -> np.ndarray:
    engine = fl.FllImporter().from_string(text)
    cols = []
    for v in engine.input_variables:
        span = v.maximum - v.minimum
        cols.append(rng.uniform(v.minimum - 0.1 * span, v.maximum + 0.1 * span, n))
    return np.stack(cols, axis=1)


def main() -> None:
    import argparse
    import sys

    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=None,
                    help="only random engines from this seed, JSON to stdout (the live test)")
    args = ap.parse_args()
    seed = 2026 if args.seed is None else args.seed
    rng = random.Random(seed)
    nrng = np.random.default_rng(seed)
    texts = feature_engines() if args.seed is None else []
    kinds = ["mamdani"] * 50 + ["takagi_sugeno"] * 15 + ["tsukamoto"] * 15
    if args.seed is not None:
        kinds = ["mamdani"] * 30 + ["takagi_sugeno"] * 9 + ["tsukamoto"] * 9
    texts += [random_engine(rng, i, k) for i, k in enumerate(kinds)]
    cases = []
    for text in texts:
        rows = inputs_for(text, nrng, 30)
        try:
            kept, outputs = evaluate(text, rows)
        except Exception as e:  # an engine pyfuzzylite refuses is not a conformance case
            print(f"skipped {text.splitlines()[0]}: {e}", file=sys.stderr)
            continue
        if kept:
            cases.append({"fll": text, "inputs": kept, "outputs": outputs})
    if args.seed is not None:
        json.dump({"pyfuzzylite": fl.__version__, "cases": cases}, sys.stdout)
        return
    DEST.write_text(json.dumps({"pyfuzzylite": fl.__version__, "cases": cases}))
    print(f"wrote {len(cases)} cases to {DEST} (pyfuzzylite {fl.__version__})")


if __name__ == "__main__":
    main()
