"""Precision of the lift-off, margin and event detectors on analytic traces (the formulas of
tests/trials/shapes.py, independent of smds synth): the figures the README quotes.

    python benchmarks/liftoff_precision.py [--traces 300] [--seed 1]

Each row draws ``--traces`` random traces of every shape family (linear, power laws 0.5-2.5,
minimum-jerk and Gaussian-rate loads aimed past the weight; grips of their own shapes leading
or lagging by up to 80 ms), samples them with Gaussian noise on every channel, and compares the
analysis with the formulas' truth. "parallel" rows keep the grip's relative rate at lift-off
within twice the load's (people's grip and load rise roughly in proportion).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from smds_cli.trials.trial import analyse_log  # noqa: E402
from tests.trials.shapes import (  # noqa: E402
    Trace,
    event_trace,
    onsets,
    parallel_trace,
    preloaded_trace,
    random_trace,
    sample,
    truths,
)

MARGIN_ROWS = [  # rate, noise, cof, parallel
    (500, 0.0, 0.28, False),
    (1000, 0.0, 0.28, False),
    (2000, 0.0, 0.28, False),
    (1000, 0.5, 0.75, True),
    (1000, 0.5, 0.55, True),
    (1000, 0.5, 0.28, True),
    (1000, 0.5, 0.14, True),
    (1000, 0.5, 0.28, False),
    (1000, 0.5, 0.14, False),
    (100, 0.5, 0.55, True),
    (100, 0.5, 0.28, True),
    (100, 0.5, 0.14, True),
    (1000, 1.0, 0.55, True),
    (1000, 1.0, 0.28, True),
    (1000, 1.0, 0.14, True),
]


def margin_errors(rng, rate_hz: float, noise_gf: float, cof: float, parallel: bool, count: int):
    """Lift-off errors (ms) and margin errors (gf) of ``count`` random traces."""
    liftoff_ms, margin_gf = [], []
    draw = parallel_trace if parallel else random_trace
    for _ in range(count):
        weight = float(rng.choice([300.0, 500.0]))
        trace = draw(rng, weight, cof, rng.uniform(20, 150))
        trace = Trace(trace.load, trace.thumb, trace.index, weight, offsets_gf=tuple(rng.uniform(-10, 10, 3)))
        log = sample(
            trace, rate_hz, trace.liftoff_s + 0.6, noise_gf, seed=int(rng.integers(1 << 30)), phase=rng.uniform()
        )
        result = analyse_log(log, weight, cof)
        truth = float(np.mean(trace.grip_at(trace.liftoff_s))) - weight / (2.0 * cof)
        liftoff_ms.append(1000.0 * abs(result["liftoff_s"] - trace.liftoff_s))
        margin_gf.append(abs(result["sm_gf"] - truth))
    return np.array(liftoff_ms), np.array(margin_gf)


def event_errors(noise_gf: float, count: int):
    """Onset errors (ms) per family and peak-rate errors (%) of minimum-jerk traces."""
    rows = {}
    for kind, exponent in (("linear", 1.0), ("power", 0.7), ("power", 1.3), ("power", 2.0), ("minjerk", 1.0)):
        errors = []
        for seed in range(count):
            trace = event_trace(kind, exponent, lag_s=0.06 + 0.1 * seed / max(count - 1, 1))
            result = analyse_log(sample(trace, 1000, trace.liftoff_s + 0.6, noise_gf, seed=seed), 300.0, 0.55)
            errors.append(1000.0 * np.abs(onsets(result) - truths(trace)))
        rows[f"{kind} {exponent:g}"] = np.max(errors)
    return rows


def preload_errors(noise_gf: float, count: int) -> dict[str, float]:
    """Touch errors (ms, worst over both digits) of grips with a preload that levels off before
    the loading phase (80 or 150 ms to a 30 gf preload, then 0-40 ms flat), per family."""
    rows = {}
    for kind in ("linear", "power", "minjerk"):
        errors = []
        for seed in range(count):
            trace = preloaded_trace(kind, (0.08, 0.15)[seed % 2], 0.04 * seed / max(count - 1, 1))
            result = analyse_log(sample(trace, 1000, trace.liftoff_s + 0.6, noise_gf, seed=seed), 300.0, 0.55)
            touches = np.array([result["touch_thumb_s"], result["touch_index_s"]])
            errors.append(1000.0 * np.max(np.abs(touches - [trace.thumb.onset_s, trace.index.onset_s])))
        rows[kind] = max(errors)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--traces", type=int, default=300)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    print("| rate | noise | CoF | grips | lift-off p50 / max (ms) | margin p50 / p99 / max (gf) |")
    print("|---|---|---|---|---|---|")
    for rate_hz, noise_gf, cof, parallel in MARGIN_ROWS:
        liftoff_ms, margin_gf = margin_errors(rng, rate_hz, noise_gf, cof, parallel, args.traces)
        print(
            f"| {rate_hz:g} Hz | {noise_gf:g} gf | {cof:g} | {'parallel' if parallel else 'any'} | "
            f"{np.median(liftoff_ms):.2f} / {liftoff_ms.max():.2f} | "
            f"{np.median(margin_gf):.2f} / {np.quantile(margin_gf, 0.99):.2f} / {margin_gf.max():.2f} |"
        )
    for noise_gf in (0.0, 0.5):
        worst = event_errors(noise_gf, 10)
        print(
            f"onsets at 1 kHz, {noise_gf:g} gf noise, worst of 10 (ms): "
            + ", ".join(f"{k} {v:.1f}" for k, v in worst.items())
        )
    for noise_gf in (0.0, 0.5):
        worst = preload_errors(noise_gf, 10)
        print(
            f"touches after a preload, 1 kHz, {noise_gf:g} gf noise, worst of 10 (ms): "
            + ", ".join(f"{k} {v:.1f}" for k, v in worst.items())
        )


if __name__ == "__main__":
    main()
