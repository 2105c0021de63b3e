#!/usr/bin/env python3
"""Regenerate crates/signal/tests/fixtures/butterworth.json from scipy.

Each case: a Butterworth low-pass design (scipy.signal.butter(..., output='sos')) and the
response of scipy.signal.sosfilt to a fixed test signal (steps, a chirp and noise), so the Rust
design and streaming filter can be checked section by section and sample by sample.

Run: tools/setup.sh && tools/.venv/bin/python tools/gen_signal_fixtures.py
"""
import json
import pathlib

import numpy as np
import scipy
from scipy import signal

CASES = [
    # (order, cutoff_hz, rate_hz): seed 000's 90 Hz / 5 Hz at several orders, plus other
    # glove rates and cut-offs close to DC and to Nyquist.
    (1, 5.0, 90.0),
    (2, 5.0, 90.0),
    (3, 5.0, 90.0),
    (4, 5.0, 90.0),
    (5, 5.0, 90.0),
    (6, 5.0, 90.0),
    (8, 5.0, 90.0),
    (2, 10.0, 120.0),
    (3, 0.5, 100.0),
    (4, 40.0, 90.0),
    (7, 30.0, 90.0),
    (2, 250.0, 1000.0),
    (10, 12.0, 500.0),
]


def test_signal(rate_hz: float, n: int = 400) -> np.ndarray:
    rng = np.random.default_rng(42)
    t = np.arange(n) / rate_hz
    x = np.where(t > n / rate_hz / 4, 300.0, 100.0)  # a step, like a finger bending
    x = x + 40.0 * np.sin(2 * np.pi * (0.5 + 10.0 * t) * t)  # chirp
    return x + rng.normal(0.0, 5.0, n)  # sensor noise


def main() -> None:
    out = []
    for order, cutoff, rate in CASES:
        sos = signal.butter(order, cutoff, fs=rate, output="sos")
        x = test_signal(rate)
        y = signal.sosfilt(sos, x)
        out.append(
            {
                "order": order,
                "cutoff_hz": cutoff,
                "rate_hz": rate,
                "sos": sos.tolist(),
                "input": x.tolist(),
                "output": y.tolist(),
            }
        )
    path = pathlib.Path(__file__).resolve().parent.parent / "crates/signal/tests/fixtures/butterworth.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"scipy": scipy.__version__, "cases": out}))
    print(f"wrote {len(out)} cases to {path} (scipy {scipy.__version__})")


if __name__ == "__main__":
    main()
