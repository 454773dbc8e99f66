"""Precision of each lift-off source (base cell, load force, object height) and coverage of the
stated standard errors (``liftoff_error_s``, ``sm_error_gf``) on analytic traces with known
truth, per source, noise and sampling rate: the tables in docs/trials.md.

    python benchmarks/calibration.py [--traces 200] [--seed 11]

Each cell draws ``--traces`` random traces of every shape family (tests/trials/shapes.py: linear,
power-law, minimum-jerk and Gaussian-rate loads; grips of their own shapes, leading or lagging by
up to 80 ms; CoF 0.28, 0.55, 1.0; weights 100-500 gf) at one noise (gf on every force; 20 um per
gf on a height) and rate, and prints the median and 95th-percentile lift-off and margin errors
and the share of trials whose actual error is within 2 stated errors (95.4 % for a normal error).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from smds_cli.trials.trial import analyse_log  # noqa: E402
from tests.trials.instrumented import CALIBRATION_CHANNELS as SOURCES  # noqa: E402
from tests.trials.instrumented import calibration_log, calibration_trace  # noqa: E402

NOISES = (0.0, 0.5, 1.0, 2.0)
RATES = (200.0, 500.0, 1000.0, 2000.0)


def cell(source: str, noise: float, rate: float, traces: int, seed: int) -> np.ndarray:
    """Rows of (|lift-off error| / stated, |margin error| / stated, |lift-off error| s,
    |margin error| gf) for one cell."""
    rng = np.random.default_rng(seed)
    rows = []
    for k in range(traces):
        weight, cof, margin, trace = calibration_trace(rng)
        result = analyse_log(calibration_log(trace, source, rate, noise, k), weight, cof)
        if result["status"] != "ok":
            continue
        rows.append(
            (
                abs(result["liftoff_s"] - trace.liftoff_s) / result["liftoff_error_s"],
                abs(result["sm_gf"] - margin) / result["sm_error_gf"],
                abs(result["liftoff_s"] - trace.liftoff_s),
                abs(result["sm_gf"] - margin),
            )
        )
    return np.array(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--traces", type=int, default=200)
    parser.add_argument("--seed", type=int, default=11)
    args = parser.parse_args()
    print(
        "| source | noise (gf) | rate (Hz) | trials | lift-off error median / 95 % (ms) | Sm error median / 95 % (gf) "
        "| lift-off within 2 SE | Sm within 2 SE |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for source in SOURCES:
        every = []
        for noise in NOISES:
            for rate in RATES:
                rows = cell(source, noise, rate, args.traces, args.seed)
                every.append(rows)
                time_share, margin_share = np.mean(rows[:, :2] <= 2.0, axis=0)
                time_ms = 1e3 * np.quantile(rows[:, 2], [0.5, 0.95])
                margin_gf = np.quantile(rows[:, 3], [0.5, 0.95])
                print(
                    f"| {source} | {noise:g} | {rate:g} | {len(rows)} | {time_ms[0]:.2f} / {time_ms[1]:.2f} "
                    f"| {margin_gf[0]:.2f} / {margin_gf[1]:.2f} | {time_share:.1%} | {margin_share:.1%} |"
                )
        rows = np.vstack(every)
        time_share, margin_share = np.mean(rows[:, :2] <= 2.0, axis=0)
        time_ms, margin_gf = 1e3 * np.quantile(rows[:, 2], [0.5, 0.95]), np.quantile(rows[:, 3], [0.5, 0.95])
        print(
            f"| **{source}, all** | 0-2 | 200-2000 | {len(rows)} | {time_ms[0]:.2f} / {time_ms[1]:.2f} "
            f"| {margin_gf[0]:.2f} / {margin_gf[1]:.2f} | **{time_share:.1%}** | **{margin_share:.1%}** |"
        )


if __name__ == "__main__":
    main()
