"""How the verdicts depend on the integration step: the fast path (1 ms sub-steps, trapezoid)
against the brute force (per ms, the acceleration at each ms's start) run with the physics
divided into 1, 2, 5 and 10 steps per ms (the slip sensor still reads every ms), on the lifted
rows of a default run. Prints a Markdown table (docs/benchmark.md has it as measured).

    python benchmarks/benchmark_verdicts.py [--episodes 150] [--seed 3] [--scenario everyday]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from smds_cli.control.benchmark import run_benchmark
from smds_cli.control.brute_force import HOLD_COLUMNS, judge_hold
from smds_cli.control.controllers import DEFAULT_CONTROLLERS, parse_controllers, reading_margin
from smds_cli.control.scenarios import load_scenario

CONTROLLERS = DEFAULT_CONTROLLERS + ",fixed:0.2+reactive,reactive:gain_per_s=20,hybrid:fixed:0.2"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=150)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--scenario", default="everyday")
    args = parser.parse_args()
    rows = run_benchmark(
        parse_controllers(CONTROLLERS), load_scenario(args.scenario), args.episodes, seed=args.seed
    ).episodes
    rows = rows[rows["lifted"]]
    margins = {label: reading_margin(label) for label in CONTROLLERS.split(",")}
    records = [({c: row[c] for c in HOLD_COLUMNS}, margins[row["controller"]]) for _, row in rows.iterrows()]
    fast = rows["dropped"].to_numpy()
    slides = rows["slide_mm"].to_numpy()
    size = f"{args.episodes} episodes x {len(CONTROLLERS.split(','))} controllers, seed {args.seed}"
    print(f"{len(rows)} lifted rows ({args.scenario}, {size}); the fast path drops {fast.sum()}\n")
    print("| brute force, steps per ms | verdicts unlike the fast path's | unlike 10 steps per ms |", end="")
    print(" median slide change vs fast (kept) | s |")
    print("|---|---|---|---|---|")
    results = {}
    for substeps in (10, 1, 2, 5):
        start = time.perf_counter()
        verdicts = [judge_hold(r, substeps, m) for r, m in records]
        results[substeps] = (np.array([v["dropped"] for v in verdicts]), np.array([v["slide_mm"] for v in verdicts]),
                             time.perf_counter() - start)  # fmt: skip
    for substeps in (1, 2, 5, 10):
        dropped, slide, seconds = results[substeps]
        kept = ~fast & ~dropped & (slides > 0.01)
        change = np.median(np.abs(slide[kept] - slides[kept]) / slides[kept]) if kept.any() else float("nan")
        unlike, unlike_fine = (dropped != fast).sum(), (dropped != results[10][0]).sum()
        print(f"| {substeps} | {unlike} | {unlike_fine} | {100 * change:.2f} % | {seconds:.1f} |")


if __name__ == "__main__":
    main()
