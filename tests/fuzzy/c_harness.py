"""Compile an exported system with the machine's C compiler and run it on many inputs: the
export's checks call it as a function of a numpy array."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from smds_cli.fuzzy.export import Export, export_system
from smds_cli.fuzzy.system import FuzzySystem

CC = shutil.which("cc")
WARNINGS = ["-Wall", "-Wextra", "-std=c99", "-pedantic", "-O2"]  # -O2: some warnings need the optimiser's analysis
# In float, a literal without its f suffix or a double function (exp for expf) promotes the
# arithmetic to double: these two flags name every such place.
FLOAT_WARNINGS = ["-Wdouble-promotion", "-Wfloat-conversion"]
NO_COMPILER = "no C compiler (cc) on PATH: the exported C is not compiled or checked"

# Reads rows of float64 inputs from argv[1], writes each row's outputs and status (float64) to argv[2].
DRIVER = r"""
#include <stdio.h>
#include "{header}"
int main(int argc, char **argv)
{{
    double row[SMDS_INPUTS], result[SMDS_OUTPUTS + 1];
    {real} x[SMDS_INPUTS], y[SMDS_OUTPUTS];
    FILE *in, *out;
    int i;
    if (argc != 3 || !(in = fopen(argv[1], "rb")) || !(out = fopen(argv[2], "wb"))) return 2;
    while (fread(row, sizeof(double), SMDS_INPUTS, in) == SMDS_INPUTS) {{
        for (i = 0; i < SMDS_INPUTS; ++i) x[i] = ({real}) row[i];
        result[SMDS_OUTPUTS] = smds_evaluate(x, y);
        for (i = 0; i < SMDS_OUTPUTS; ++i) result[i] = y[i];
        fwrite(result, sizeof(double), SMDS_OUTPUTS + 1, out);
    }}
    fclose(in);
    fclose(out);
    return 0;
}}
"""


def require_compiler() -> str:
    if CC is None:
        pytest.skip(NO_COMPILER)
    return CC


@dataclass(frozen=True)
class Compiled:
    """An exported system, compiled: ``run(inputs)`` gives (outputs, status) per row."""

    export: Export
    warnings: str
    program: Path

    def run(self, inputs: np.ndarray, n_outputs: int) -> tuple[np.ndarray, np.ndarray]:
        folder = self.program.parent
        np.ascontiguousarray(inputs, dtype=np.float64).tofile(folder / "in.bin")
        subprocess.run([str(self.program), str(folder / "in.bin"), str(folder / "out.bin")], check=True)
        result = np.fromfile(folder / "out.bin", dtype=np.float64).reshape(len(inputs), n_outputs + 1)
        return result[:, :n_outputs], result[:, n_outputs].astype(int)


SANITIZERS = ["-O1", "-fsanitize=address,undefined", "-fno-sanitize-recover=all"]


def compile_export(
    folder: Path, system: FuzzySystem, kind: str = "c", real: str = "double", sanitize: bool = False, **options
) -> Compiled:
    """Export ``system`` into ``folder``, compile the .c alone with -Wall -Wextra -std=c99
    -pedantic (and, in float, the promotion warnings; its warnings kept), then link it with the
    driver."""
    compiler = require_compiler()
    export = export_system(system, folder / "smds_system.c", kind, real, **options)
    source, header = export.paths
    checked = subprocess.run(
        [
            compiler,
            *WARNINGS,
            *(FLOAT_WARNINGS if real == "float" else []),
            "-c",
            str(source),
            "-o",
            str(folder / "smds_system.o"),
        ],
        capture_output=True,
        text=True,
    )
    assert checked.returncode == 0, checked.stderr
    (folder / "driver.c").write_text(DRIVER.format(header=header.name, real=real))
    program = folder / "run"
    linked = subprocess.run(
        [compiler, "-std=c99", *(SANITIZERS if sanitize else ["-O2"]), str(folder / "driver.c"), str(source), "-lm"]
        + ["-o", str(program)],
        capture_output=True,
        text=True,
    )
    if sanitize and linked.returncode != 0:
        pytest.skip(f"{compiler} cannot build with -fsanitize=address,undefined here: {linked.stderr.strip()[:200]}")
    assert linked.returncode == 0, linked.stderr
    return Compiled(export, checked.stderr, program)


def edge_values(system: FuzzySystem) -> list[np.ndarray]:
    """Per input: its range's ends and every finite set parameter inside the range (where the
    membership functions change branch)."""
    values = []
    for variable in system.inputs:
        low, high = variable.range
        params = [p for t in variable.terms for p in t.params if np.isfinite(p) and low <= p <= high]
        values.append(np.unique(np.r_[low, high, params]))
    return values


def outside_inputs(system: FuzzySystem) -> np.ndarray:
    """Rows at the middle of every range but one input: half a range below or above it, just
    past either end, NaN, an infinity or 1e300."""
    middle = np.array([(low + high) / 2 for low, high in (v.range for v in system.inputs)])
    rows = []
    for i, variable in enumerate(system.inputs):
        low, high = variable.range
        width, tiny = high - low, 1e-9 * max(1.0, abs(low), abs(high))
        for value in (low - width / 2, high + width / 2, low - tiny, high + tiny, np.nan, np.inf, -np.inf, 1e300):
            row = middle.copy()
            row[i] = value
            rows.append(row)
    return np.array(rows)


def random_inputs(system: FuzzySystem, count: int, seed: int = 0) -> np.ndarray:
    """``count`` inputs: uniform in the input box, and a fifth with some inputs on an edge."""
    rng = np.random.default_rng(seed)
    inputs = np.column_stack([rng.uniform(*v.range, count) for v in system.inputs])
    edges = edge_values(system)
    chosen = rng.random(inputs.shape) < 0.5
    chosen[: count * 4 // 5] = False
    for i, values in enumerate(edges):
        inputs[chosen[:, i], i] = rng.choice(values, int(chosen[:, i].sum()))
    return inputs
