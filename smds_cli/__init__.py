"""smds: fuzzy safety-margin derivation for grip-force control (Islek & Ozdemir).

Library entry points: :func:`load_fis` returns a :class:`FuzzySystem`, whose ``evaluate``
takes inputs of shape (n, inputs) and returns outputs of shape (n, outputs). They are imported
when first used, so that ``import smds_cli`` (and the ``smds`` program's start) stays light.
"""

from __future__ import annotations

TYPE_CHECKING = False  # typing.TYPE_CHECKING without importing typing: Ctrl-C at start-up meets our handler sooner

__version__ = "0.1.0"

__all__ = ["FuzzySystem", "Rule", "SmdsError", "Term", "Variable", "__version__", "load_fis", "save_fis"]

_HOMES = {
    "FuzzySystem": "smds_cli.fuzzy.system",
    "Rule": "smds_cli.fuzzy.system",
    "Term": "smds_cli.fuzzy.system",
    "Variable": "smds_cli.fuzzy.system",
    "SmdsError": "smds_cli.errors",
    "load_fis": "smds_cli.fuzzy.loading",
    "save_fis": "smds_cli.fuzzy.loading",
}

if TYPE_CHECKING:
    from smds_cli.errors import SmdsError
    from smds_cli.fuzzy.loading import load_fis, save_fis
    from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable


def __getattr__(name: str):
    if name not in _HOMES:
        raise AttributeError(f"module 'smds_cli' has no attribute {name!r}")
    import importlib

    return getattr(importlib.import_module(_HOMES[name]), name)


def __dir__() -> list[str]:
    return sorted(__all__)
