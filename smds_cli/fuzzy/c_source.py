"""What every exported C file shares: the number type, literals that C reads back to the same
value, the header with the calling convention, and the input checks (``smds fis export``).

The exported function is ``int smds_evaluate(const double *inputs, double *outputs)`` (``float``
with ``--float``): inputs in the system's order, outputs in its order. It returns 0, or the sum
of SMDS_OUT_OF_RANGE (an input outside its variable's range; the engine evaluates it as it
is, as MATLAB does, and a lookup table at the range's nearest end), SMDS_NO_RULE_FIRED (an
output is the middle of its range, as MATLAB gives it) and SMDS_NOT_FINITE (an input, or a
Sugeno output, is NaN or infinite: every output is NaN). Only <math.h> is included; nothing is
allocated and nothing static is written, so the function is reentrant.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Literal

from smds_cli.errors import SystemDefinitionError
from smds_cli.fuzzy.system import FuzzySystem

Real = Literal["double", "float"]
REALS: tuple[str, ...] = ("double", "float")
FLOAT_MAX = 3.4028234663852886e38
STATUS_FLAGS = (
    ("SMDS_OUT_OF_RANGE", 1, "an input lies outside its range: {outside}"),
    ("SMDS_NO_RULE_FIRED", 2, "an output is the middle of its range: no rule reached it"),
    ("SMDS_NOT_FINITE", 4, "an input (or a Sugeno output) is NaN or infinite: every output is NaN"),
)


@dataclass(frozen=True)
class CType:
    """The C number type of an export and its math functions."""

    real: Real = "double"

    @property
    def suffix(self) -> str:
        return "f" if self.real == "float" else ""

    def call(self, function: str) -> str:
        """The <math.h> function of this type: exp or expf."""
        return function + self.suffix

    def number(self, value: float, where: str = "") -> str:
        """A literal C reads back to ``value`` (repr's shortest round trip), INFINITY for
        infinities; in float, an error for a value past float's range."""
        value = float(value)
        if math.isinf(value):
            return "INFINITY" if value > 0 else "-INFINITY"
        if self.real == "float" and abs(value) > FLOAT_MAX:
            raise SystemDefinitionError(f"{where or 'a parameter'} {value!r} is past float's range (use double)")
        text = repr(value)
        if "e" not in text and "." not in text:
            text += ".0"
        return text + self.suffix

    def numbers(self, values, where: str = "", per_line: int = 6) -> str:
        """An initialiser list, a few numbers a line."""
        literals = [self.number(v, where) for v in values]
        lines = [", ".join(literals[i : i + per_line]) for i in range(0, len(literals), per_line)]
        return "{\n    " + ",\n    ".join(lines) + "\n}"


def guard_name(header_name: str) -> str:
    """An include guard from a header's file name: smds_system.h -> SMDS_SYSTEM_H."""
    return re.sub(r"[^A-Za-z0-9]", "_", header_name).upper().lstrip("_0123456789") or "SMDS_SYSTEM_H"


def comment_text(text: str) -> str:
    """Text safe inside a C comment: no comment end or start (``-Wcomment``), and no two
    question marks in a row (C99 reads ``??/`` as a backslash)."""
    return re.sub(r"\?(?=\?)", "? ", text.replace("*/", "* /").replace("/*", "/ *"))


def _variable_lines(system: FuzzySystem, ctype: CType) -> list[str]:
    lines = []
    for role, variables in (("inputs", system.inputs), ("outputs", system.outputs)):
        for index, variable in enumerate(variables):
            unit = f" ({variable.unit})" if variable.unit else ""
            low, high = variable.range
            lines.append(f" *   {role}[{index}]  {variable.name}{unit}, range [{low:g}, {high:g}]")
    return [comment_text(line) for line in lines]


OUTSIDE = {
    "c": "evaluated as it is, as MATLAB does",
    "lut": "taken at the range's nearest end",
}


def header_text(system: FuzzySystem, header_name: str, ctype: CType, what: str, outside: str = "c") -> str:
    """The .h file: what was exported, the variables in order, the status flags, the prototype
    (``outside``: what the file does with an input outside its range, c or lut)."""
    guard = guard_name(header_name)
    flags = [
        f"#define {name} {value} /* {text.format(outside=OUTSIDE[outside])} */" for name, value, text in STATUS_FLAGS
    ]
    lines = [
        f"/* {comment_text(header_name)}: the fuzzy system '{comment_text(system.name)}' as C99, "
        "written by smds fis export.",
        f" * {comment_text(what)}",
        " *",
        f" * int smds_evaluate(const {ctype.real} *inputs, {ctype.real} *outputs);",
        *_variable_lines(system, ctype),
        " * returns 0 or the sum of the SMDS_ flags below. Only <math.h> is used; nothing is",
        " * allocated and nothing static is written, so it may be called from any thread.",
        " */",
        f"#ifndef {guard}",
        f"#define {guard}",
        "",
        f"#define SMDS_INPUTS {len(system.inputs)}",
        f"#define SMDS_OUTPUTS {len(system.outputs)}",
        *flags,
        "",
        f"int smds_evaluate(const {ctype.real} *inputs, {ctype.real} *outputs);",
        "",
        f"#endif /* {guard} */",
        "",
    ]
    return "\n".join(lines)


def input_checks(system: FuzzySystem, ctype: CType, clip: bool) -> list[str]:
    """C lines that flag inputs outside their ranges (clipping them into ``x`` when ``clip``)
    and return SMDS_NOT_FINITE with NaN outputs for a NaN or infinite one."""
    lines = [f"    {ctype.real} x[{len(system.inputs)}];", "    int status = 0;", "    int i;"]
    lines.append(f"    for (i = 0; i < {len(system.inputs)}; ++i) {{")
    lines.append("        if (!isfinite(inputs[i])) {")
    lines.append(f"            for (i = 0; i < {len(system.outputs)}; ++i) outputs[i] = NAN;")
    lines.append("            return SMDS_NOT_FINITE;")
    lines.append("        }")
    lines.append("        x[i] = inputs[i];")
    lines.append("    }")
    for index, variable in enumerate(system.inputs):
        low, high = (ctype.number(v, f"input {variable.name!r} range") for v in variable.range)
        lines.append(f"    if (!(x[{index}] >= {low} && x[{index}] <= {high})) {{")
        lines.append("        status |= SMDS_OUT_OF_RANGE;")
        if clip:
            lines.append(f"        x[{index}] = x[{index}] < {low} ? {low} : {high};")
        lines.append("    }")
    return lines
