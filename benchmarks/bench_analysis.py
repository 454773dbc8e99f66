"""Time to analyse the full demo design at 1 kHz (1,400 logs) against a plain pandas.read_csv
of the same files, measured in the same run.

    python benchmarks/bench_analysis.py [--rate-hz 1000] [--keep DIR]

The trial set is generated first (smds synth, seed 1) into a temporary folder.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import pandas as pd

from smds_cli.trials.analysis import analyse_trial_set, default_jobs
from smds_cli.trials.synth import SynthSettings, synthesize


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rate-hz", type=float, default=1000.0)
    parser.add_argument("--keep", type=Path, help="generate into this folder and keep it")
    args = parser.parse_args()
    load_before = os.getloadavg()[0]  # the machine may be shared: a ratio means little under load
    with tempfile.TemporaryDirectory() as temporary:
        folder = args.keep or Path(temporary) / "demo"
        start = time.perf_counter()
        synthesize(folder, SynthSettings(seed=1, rate_hz=args.rate_hz), force=True)
        generated = time.perf_counter() - start
        files = sorted(folder.glob("logs/*/*.csv"))
        megabytes = sum(f.stat().st_size for f in files) / 1e6
        start = time.perf_counter()
        for file in files:
            pd.read_csv(file, comment="#")
        plain = time.perf_counter() - start
        start = time.perf_counter()
        result = analyse_trial_set(folder)
        analysis = time.perf_counter() - start
        start = time.perf_counter()
        analyse_trial_set(folder, jobs=1)
        serial = time.perf_counter() - start
    counts = result.trials["status"].value_counts().to_dict()
    print(f"{len(files)} logs at {args.rate_hz:g} Hz, {megabytes:.1f} MB of CSV (generated in {generated:.1f} s)")
    print(f"plain pandas.read_csv of every log: {plain:6.2f} s  ({megabytes / plain:6.1f} MB/s)")
    jobs = default_jobs(len(files))
    print(f"smds analysis, {jobs} process(es):    {analysis:6.2f} s  ({megabytes / analysis:6.1f} MB/s)")
    print(f"smds analysis, one process:         {serial:6.2f} s  ({megabytes / serial:6.1f} MB/s)")
    print(f"analysis / plain read: {analysis / plain:.2f} ({serial / plain:.2f} in one process); by status: {counts}")
    print(f"load average (1 min) {load_before:.2f} before, {os.getloadavg()[0]:.2f} after, on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
