"""The public API: every exported name documented (numpydoc sections) and its examples run."""

from __future__ import annotations

import doctest
import inspect

import pytest

import smds_cli
from smds_cli.fuzzy import loading

DOCUMENTED = [name for name in smds_cli.__all__ if name not in ("__version__", "SmdsError")]


@pytest.mark.parametrize("name", DOCUMENTED)
def test_every_exported_name_has_numpydoc_parameters(name):
    docstring = inspect.getdoc(getattr(smds_cli, name)) or ""
    assert "Parameters\n----------" in docstring, name


def test_evaluate_documents_its_parameters_returns_and_errors():
    docstring = inspect.getdoc(smds_cli.FuzzySystem.evaluate)
    for section in ("Parameters", "Returns", "Raises"):
        assert f"{section}\n{'-' * len(section)}" in docstring


def test_the_docstring_examples_run():
    # The example's 57.31 is the paper's SMDS at Ft_s 300 / Fn_s 400, the value the README and
    # the DataFrame-by-name test give (computed by hand from Figures 7-9 in tests/fuzzy).
    failures, tried = doctest.testmod(loading, extraglobs={"load_fis": loading.load_fis})
    assert tried > 0 and failures == 0
