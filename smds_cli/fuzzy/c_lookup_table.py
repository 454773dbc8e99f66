"""A lookup table (:mod:`smds_cli.fuzzy.lookup_table`) as a C99 file pair (``smds fis export
--to lut``): the nodes and values as static tables, each input's cell found by halving, the
multilinear interpolation of its corners; the calling convention is that of
:mod:`smds_cli.fuzzy.c_source`, an input outside its range taken at the range's nearest end."""

from __future__ import annotations

import numpy as np

from smds_cli.errors import SystemDefinitionError
from smds_cli.fuzzy.c_source import CType, comment_text, header_text, input_checks
from smds_cli.fuzzy.lookup_table import LookupTable
from smds_cli.fuzzy.system import FuzzySystem


def _lut_body(system: FuzzySystem, table: LookupTable, ct: CType) -> list[str]:
    """The function: clip and flag the inputs, find each one's cell by halving, interpolate."""
    n_in, n_out = len(system.inputs), len(system.outputs)
    body = [
        f"int smds_evaluate(const {ct.real} *inputs, {ct.real} *outputs)",
        "{",
        *input_checks(system, ct, clip=True),
        f"    int cell[{n_in}];",
        f"    {ct.real} fraction[{n_in}];",
        "    int corner, o;",
    ]
    for i, a in enumerate(table.axes):
        body += [
            f"    {{ /* input {i}: the cell holding x[{i}], by halving */",
            f"        int lo = 0, hi = {a.size - 1};",
            "        while (hi - lo > 1) {",
            "            const int mid = (lo + hi) / 2;",
            f"            if (smds_nodes{i}[mid] <= x[{i}]) lo = mid; else hi = mid;",
            "        }",
            f"        cell[{i}] = lo;",
            f"        fraction[{i}] = (x[{i}] - smds_nodes{i}[lo]) / (smds_nodes{i}[lo + 1] - smds_nodes{i}[lo]);",
            "    }",
        ]
    return body + [
        f"    for (o = 0; o < {n_out}; ++o) outputs[o] = {ct.number(0.0)};",
        f"    for (corner = 0; corner < {2**n_in}; ++corner) {{",
        f"        {ct.real} weight = {ct.number(1.0)};",
        "        int at = 0;",
        f"        for (i = 0; i < {n_in}; ++i) {{",
        f"            const int up = (corner >> ({n_in - 1} - i)) & 1;",
        f"            weight *= up ? fraction[i] : {ct.number(1.0)} - fraction[i];",
        "            at += (cell[i] + up) * smds_stride[i];",
        "        }",
        f"        for (o = 0; o < {n_out}; ++o) outputs[o] += weight * smds_values[at * {n_out} + o];",
        "    }",
        "    return status;",
        "}",
        "",
    ]


def lut_c_files(system: FuzzySystem, table: LookupTable, header_name: str, real: str = "double") -> tuple[str, str]:
    """The (.h, .c) texts of the table: nodes, values and the interpolation, in ``real``."""
    ct = CType(real)  # type: ignore[arg-type]
    for variable, nodes in zip(system.inputs, table.axes):
        if real == "float" and not (np.diff(nodes.astype(np.float32)) > 0).all():
            raise SystemDefinitionError(
                f"the lookup table's nodes of input {variable.name!r} are closer than float tells apart: use double"
            )
    strides = np.cumprod([1] + [a.size for a in table.axes[::-1]])[::-1][1:].tolist()
    axis_lines = [
        f"static const {ct.real} smds_nodes{i}[{a.size}] = {ct.numbers(a)};" for i, a in enumerate(table.axes)
    ]
    bound_text = ", ".join(
        f"{v.name} {b:g} (largest found {m:.3g})" for v, b, m in zip(system.outputs, table.bound, table.measured)
    )
    node_counts = " x ".join(str(a.size) for a in table.axes)
    what = f"a lookup table of {node_counts} nodes, multilinear; within {bound_text}; {ct.real}"
    source = "\n".join(
        [
            f"/* {comment_text(header_name[:-2])}.c: the fuzzy system '{comment_text(system.name)}' as a lookup table "
            f"(smds fis export --to lut): {comment_text(what)}. */",
            "#include <math.h>",
            "",
            f'#include "{header_name}"',
            "",
            *axis_lines,
            f"static const int smds_stride[{len(system.inputs)}] = {{{', '.join(map(str, strides))}}};",
            f"static const {ct.real} smds_values[{table.values.size}] = {ct.numbers(table.values.ravel())};",
            "",
            *_lut_body(system, table, ct),
        ]
    )
    return header_text(system, header_name, ct, what, outside="lut"), source
