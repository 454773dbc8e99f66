"""Time of ``smds benchmark``: 100,000 episodes x the 8 default controllers of the default
scenario (the issue's target: under 60 s on this 2-core machine), against peers measured in the
same run on a sample of the same episodes: the same fast path one episode at a time, and the
brute-force per-ms hold (brute_force.py) re-judging the sample's rows.

    python benchmarks/bench_benchmark.py [--episodes 100000] [--sample 200]

The peers must reach the same verdicts as the batch on their sample (printed).
"""

from __future__ import annotations

import argparse
import os
import resource
import time

import numpy as np

from smds_cli.control.benchmark import default_jobs, run_benchmark
from smds_cli.control.brute_force import HOLD_COLUMNS, judge_hold
from smds_cli.control.controllers import parse_controllers, reading_margin
from smds_cli.control.episodes import draw_episodes
from smds_cli.control.scenarios import load_scenario
from smds_cli.control.simulation import simulate


def one_at_a_time(controllers, scenario, sample: int, batch) -> tuple[float, bool]:
    """Seconds for every controller on ``sample`` episodes one by one (the fast path on one row),
    and whether each verdict equals the batch's."""
    episodes = draw_episodes(scenario, 1, 0, sample)
    start = time.perf_counter()
    singles = [[simulate(c, episodes.take([k]), scenario) for k in range(sample)] for c in controllers]
    elapsed = time.perf_counter() - start
    same = True
    for controller, outcomes in zip(controllers, singles):
        rows = batch[batch["controller"] == controller.label].head(sample)
        same &= bool(np.array_equal(np.concatenate([o.dropped for o in outcomes]), rows["dropped"].to_numpy()))
    return elapsed, same


def brute_force(batch, sample: int) -> tuple[float, int, bool]:
    """Seconds for the brute force on the lifted rows among the first ``sample`` episodes of every
    controller, how many rows, and whether every verdict equals the batch's."""
    rows = batch[(batch["episode"] < sample) & batch["lifted"]]
    start = time.perf_counter()
    margins = {label: reading_margin(label) for label in rows["controller"].unique()}
    verdicts = [
        judge_hold({c: row[c] for c in HOLD_COLUMNS}, margin=margins[row["controller"]])["dropped"]
        for _, row in rows.iterrows()
    ]
    return time.perf_counter() - start, len(rows), bool(np.array_equal(verdicts, rows["dropped"].to_numpy()))


def cpu_s() -> float:
    """CPU seconds used so far by this process and its finished workers (less disturbed by other
    work on the machine than the wall clock)."""
    own, workers = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + workers.ru_utime + workers.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=100_000)
    parser.add_argument("--sample", type=int, default=200, help="episodes the peers run")
    args = parser.parse_args()
    scenario = load_scenario()
    controllers = parse_controllers()
    work = args.episodes * len(controllers)
    print(f"load average before: {os.getloadavg()[0]:.2f} (other work on the machine slows every figure)")
    run_benchmark(controllers, scenario, 1000, seed=1, jobs=1)  # warm-up: imports, compiled systems
    start, cpu = time.perf_counter(), cpu_s()
    result = run_benchmark(controllers, scenario, args.episodes, seed=1, keep_episodes=False)
    batch_s, batch_cpu = time.perf_counter() - start, cpu_s() - cpu
    start, cpu = time.perf_counter(), cpu_s()
    run_benchmark(controllers, scenario, args.episodes, seed=1, jobs=1, keep_episodes=False)
    serial_s, serial_cpu = time.perf_counter() - start, cpu_s() - cpu
    rows = run_benchmark(controllers, scenario, args.sample, seed=1, jobs=1).episodes
    single_s, single_same = one_at_a_time(controllers, scenario, args.sample, rows)
    brute_s, brute_rows, brute_same = brute_force(rows, args.sample)
    per_batch = serial_s / work
    print(f"{args.episodes:,} episodes x {len(controllers)} controllers ({scenario.name}), seed 1")
    jobs = default_jobs(work)
    print(f"smds benchmark, {jobs} process(es): {batch_s:6.2f} s ({work / batch_s:,.0f} controller-episodes/s), "
          f"{batch_cpu:.1f} CPU s")  # fmt: skip
    print(f"smds benchmark, one process:    {serial_s:6.2f} s ({work / serial_s:,.0f} controller-episodes/s), "
          f"{serial_cpu:.1f} CPU s")  # fmt: skip
    print(f"under 60 s: {batch_s < 60}")
    per_single = single_s / (args.sample * len(controllers))
    print(
        f"one episode at a time ({args.sample} x {len(controllers)}): {single_s:6.2f} s, "
        f"{per_single / per_batch:,.0f} x the batch per controller-episode; same verdicts: {single_same}"
    )
    per_brute = brute_s / brute_rows
    print(
        f"brute-force hold, per ms ({brute_rows} rows): {brute_s:6.2f} s, "
        f"{per_brute / per_batch:,.0f} x the batch per controller-episode; same verdicts: {brute_same}"
    )
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    print(result.summary.to_string(index=False, float_format=lambda v: f"{v:.3f}"))


if __name__ == "__main__":
    main()
