"""The hostile corpus (tests/data/hostile/): every log, manifest and human table listed in its
folder's README.md is read and checked against what the README says must hold. The truths are
the formulas the logs were written from (make_logs.py) and the values written in the files."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from smds_cli.errors import InputDataError, SmdsError, TrialRejected
from smds_cli.trials.analysis import analyse_trial_set
from smds_cli.trials.human_table import read_human_table
from smds_cli.trials.logs import read_log
from smds_cli.trials.trial import AnalysisOptions, analyse_log

HOSTILE = Path(__file__).resolve().parents[1] / "data" / "hostile"


def listed(kind: str) -> list[list[str]]:
    """The rows of the table in ``kind``/README.md (cells split at unescaped '|', '\\|' kept)."""
    rows = []
    for line in (HOSTILE / kind / "README.md").read_text().splitlines():
        if not line.startswith("| ") or line.startswith("| file "):
            continue
        cells = [cell.strip().replace("\\|", "|") for cell in re.split(r"(?<!\\)\|", line)[1:-1]]
        rows.append(cells)
    return rows


def check(found: dict, wanted: str) -> None:
    """One README check against a result: ``column = value ±tol``, ``column = a|b`` (row by row,
    for tables) or ``column ~ "text"`` / ``column[k] ~ "text"``."""
    for part in (p.strip() for p in wanted.split("; ") if p.strip()):
        if " ~ " in part:
            name, text = part.split(" ~ ", 1)
            match = re.fullmatch(r"(.+)\[(\d+)\]", name)
            value = found[match.group(1)][int(match.group(2))] if match else found[name]
            assert text.strip('"') in str(value), (part, value)
            continue
        name, value = part.split(" = ", 1)
        if " ±" in value:
            expected, tolerance = (float(v) for v in value.split(" ±"))
            assert found[name] == pytest.approx(expected, abs=tolerance), (part, found[name])
        elif name == "rows":
            assert len(found["table"]) == int(value)
        else:
            cells = ["" if pd.isna(v) else str(v) for v in found[name]]
            assert cells == value.split("|"), (part, cells)


LOGS = listed("logs")


def test_every_log_in_the_folder_is_listed():
    assert sorted(row[0] for row in LOGS) == sorted(p.name for p in (HOSTILE / "logs").glob("*.csv"))


@pytest.mark.parametrize(("name", "what", "options", "status", "wanted"), LOGS, ids=[row[0] for row in LOGS])
def test_hostile_log(name, what, options, status, wanted):
    settings = dict(option.split("=") for option in options.split(", ") if option)
    analysis = AnalysisOptions(**{key: float(value) for key, value in settings.items()})
    try:
        found = analyse_log(read_log(HOSTILE / "logs" / name), 300.0, 0.55, analysis)
    except TrialRejected as rejected:
        found = {"status": rejected.status, "reason": rejected.reason}
    assert found["status"] == status, (what, found.get("reason"))
    check(found, wanted)


MANIFESTS = listed("manifests")


def test_every_manifest_in_the_folder_is_listed():
    assert sorted(row[0] for row in MANIFESTS) == sorted(p.name for p in (HOSTILE / "manifests").glob("*.csv"))


def trial_set(folder: Path, manifest: Path) -> Path:
    """A trial set of the manifest: every log it names inside the folder is the reference log."""
    folder.mkdir()
    shutil.copy(manifest, folder / "trials.csv")
    for line in manifest.read_text(encoding="utf-8-sig").splitlines():
        for name in re.findall(r"[\w./]*logs/[\w./]*\.csv", line):
            path = (folder / name).resolve()
            path.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(HOSTILE / "logs" / "reference.csv", path)
    return folder


@pytest.mark.parametrize(("name", "what", "wanted"), MANIFESTS, ids=[row[0] for row in MANIFESTS])
def test_hostile_manifest(tmp_path, name, what, wanted):
    folder = trial_set(tmp_path / "set", HOSTILE / "manifests" / name)
    try:
        found = analyse_trial_set(folder, jobs=1).trials.to_dict(orient="list")
    except SmdsError as refused:
        assert "\n" not in str(refused)
        found = {"error": str(refused)}
    check(found, wanted)
    if "status" in found:  # the margins come through: the reference log's 40 gf
        ok = [m for s, m in zip(found["status"], found["sm_gf"]) if s == "ok"]
        assert np.allclose(ok, 40.0, atol=0.5), what


TABLES = listed("tables")


def test_every_table_in_the_folder_is_listed():
    assert sorted(row[0] for row in TABLES) == sorted(p.name for p in (HOSTILE / "tables").glob("*.csv"))


@pytest.mark.parametrize(("name", "what", "wanted"), TABLES, ids=[row[0] for row in TABLES])
def test_hostile_table(name, what, wanted):
    try:
        table = read_human_table(HOSTILE / "tables" / name)
        found = {"table": table, **table.to_dict(orient="list")}
    except InputDataError as refused:
        assert "\n" not in str(refused)
        found = {"error": str(refused)}
    check(found, wanted)
