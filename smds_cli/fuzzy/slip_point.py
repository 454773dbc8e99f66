"""Which of a system's variables are an SMDS's slip-point forces and its margin.

An SMDS reads Ft_s and Fn_s (eq. 6) and gives Sm_s. A system that lists its inputs in another
order, or has more than one output, must still get each force in its own input and be read at
its margin output, so every user of an SMDS (the lifting derivation, the closed loop, the
benchmark's controllers, the error figures) matches them by name, never by position.
"""

from __future__ import annotations

import numpy as np

from smds_cli.errors import InputDataError
from smds_cli.fuzzy.system import FuzzySystem

# The input names an SMDS must use, and what each is (matched without regard to case).
SLIP_POINT_INPUTS = {
    "Ft_s": "the local tangential force at the slip point, Ft_s = 2 mu Fn_s (eq. 6), in gf",
    "Fn_s": "the local normal (grip) force at the slip point, in gf",
}
# The output an SMDS's margin is read from, unless the caller names another.
MARGIN_OUTPUT = "Sm_s"


def slip_point_columns(system: FuzzySystem) -> tuple[int, int]:
    """The positions of Ft_s and Fn_s among the system's inputs, or an error saying how to name them."""
    names = [variable.name for variable in system.inputs]
    folded = [name.casefold() for name in names]
    wanted = [name.casefold() for name in SLIP_POINT_INPUTS]
    if sorted(folded) != sorted(wanted) or len(set(folded)) != len(folded):
        meaning = "; ".join(f"{name}: {what}" for name, what in SLIP_POINT_INPUTS.items())
        raise InputDataError(
            f"fuzzy system {system.name!r}: expected two inputs named Ft_s and Fn_s, but got "
            f"{', '.join(names) or 'none'} ({meaning})"
        )
    return folded.index(wanted[0]), folded.index(wanted[1])


def slip_point_inputs(system: FuzzySystem, ft_gf: np.ndarray, fn_gf: np.ndarray) -> np.ndarray:
    """The (n, 2) input array for ``system``: each force in the column of the input it names."""
    ft_column, fn_column = slip_point_columns(system)
    inputs = np.empty((np.size(ft_gf), 2))
    inputs[:, ft_column] = ft_gf
    inputs[:, fn_column] = fn_gf
    return inputs


def margin_output_index(system: FuzzySystem, output: str | None = None) -> int:
    """The position of the system's margin output.

    ``output`` names it (without regard to case); by default it is the output named Sm_s, or the
    system's only output. A system with several outputs and none named Sm_s is refused rather
    than read at its first.
    """
    names = [variable.name for variable in system.outputs]
    folded = [name.casefold() for name in names]
    wanted = (output or MARGIN_OUTPUT).casefold()
    if folded.count(wanted) == 1:
        return folded.index(wanted)
    if output is None and len(names) == 1:
        return 0
    listed = ", ".join(names) or "none"
    if folded.count(wanted) > 1:
        raise InputDataError(f"fuzzy system {system.name!r}: two outputs are named {output or MARGIN_OUTPUT!r}")
    if output is not None:
        raise InputDataError(f"fuzzy system {system.name!r}: no output named {output!r} (its outputs: {listed})")
    raise InputDataError(
        f"fuzzy system {system.name!r}: expected an output named {MARGIN_OUTPUT} (the safety margin) "
        f"or a single output, but got {listed}: name the margin output"
    )
