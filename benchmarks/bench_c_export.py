"""One evaluation of an exported system in C (smds fis export, compiled with cc -O2) beside the
Python engine's single call (a controller's step), measured in the same run: the paper's SMDS,
the default design from its table and that design's Sugeno form, as C (double and float) and
as lookup tables. Run: python benchmarks/bench_c_export.py
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import timeit
from pathlib import Path

import numpy as np

from smds_cli.datasets import dataset_path
from smds_cli.design.sets import DesignSettings, design_sets, training_points
from smds_cli.design.validation import design_with
from smds_cli.fuzzy.export import export_system
from smds_cli.fuzzy.loading import load_fis
from smds_cli.trials.human_table import read_human_table

CASES = 1024  # distinct random inputs, cycled
CALLS = 2_000_000

TIMER = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "smds_system.h"
int main(void)
{
    static {real} x[%(cases)d][SMDS_INPUTS];
    {real} y[SMDS_OUTPUTS];
    const double low[SMDS_INPUTS] = %(lows)s, high[SMDS_INPUTS] = %(highs)s;
    double sink = 0.0, elapsed_us;
    struct timespec start, stop;
    long k;
    int i;
    srand(1);
    for (k = 0; k < %(cases)d; ++k)
        for (i = 0; i < SMDS_INPUTS; ++i)
            x[k][i] = ({real}) (low[i] + (high[i] - low[i]) * (rand() / (double) RAND_MAX));
    clock_gettime(CLOCK_MONOTONIC, &start);
    for (k = 0; k < %(calls)d; ++k) {
        smds_evaluate(x[k %% %(cases)d], y);
        sink += y[0];
    }
    clock_gettime(CLOCK_MONOTONIC, &stop);
    elapsed_us = (stop.tv_sec - start.tv_sec) * 1e6 + (stop.tv_nsec - start.tv_nsec) / 1e3;
    printf("%%.6f %%g\n", elapsed_us / %(calls)d, sink);
    return 0;
}
"""


def systems():
    points = training_points(read_human_table(dataset_path("paper", "human_optimum.csv")), DesignSettings())
    sets = design_sets(points, DesignSettings())
    (designed,) = design_with(points, sets, (0.5,))
    (sugeno,) = design_with(points, sets, (0.5,), "sugeno")
    return {"paper's SMDS": load_fis("paper"), "designed": designed, "designed, sugeno": sugeno}


def c_microseconds(system, folder: Path, kind: str, real: str) -> float:
    export_system(system, folder / "smds_system.c", kind, real, 1.0 if kind == "lut" else None)
    lows = "{" + ", ".join(repr(v.range[0]) for v in system.inputs) + "}"
    highs = "{" + ", ".join(repr(v.range[1]) for v in system.inputs) + "}"
    text = TIMER.replace("{real}", real) % {"cases": CASES, "calls": CALLS, "lows": lows, "highs": highs}
    (folder / "timer.c").write_text(text)
    program = folder / "timer"
    command = ["cc", "-std=c99", "-O2", str(folder / "timer.c"), str(folder / "smds_system.c"), "-lm", "-o"]
    subprocess.run([*command, str(program)], check=True)
    return float(subprocess.run([str(program)], check=True, capture_output=True, text=True).stdout.split()[0])


def python_microseconds(system) -> float:
    rng = np.random.default_rng(1)
    rows = [np.array([[rng.uniform(*v.range) for v in system.inputs]]) for _ in range(64)]
    for row in rows:
        system.evaluate(row)
    calls = 2000
    best = min(timeit.repeat(lambda: [system.evaluate(r) for r in rows], number=calls // 64, repeat=5))
    return best / calls * 1e6


def main() -> None:
    if shutil.which("cc") is None:
        sys.exit("no C compiler (cc) on PATH")
    print(f"load {os.getloadavg()[0]:.2f} (2 cores); cc -O2, {CALLS:,} calls on {CASES} inputs; tables within 1 gf")
    print("| system | Python engine, one call (us) | C double (us) | C float (us) | lookup table (us) | engine / C |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for label, system in systems().items():
            python = python_microseconds(system)
            double = c_microseconds(system, Path(folder), "c", "double")
            single = c_microseconds(system, Path(folder), "c", "float")
            table = c_microseconds(system, Path(folder), "lut", "double")
            print(f"| {label} | {python:.1f} | {double:.3f} | {single:.3f} | {table:.3f} | {python / double:,.0f} |")


if __name__ == "__main__":
    main()
