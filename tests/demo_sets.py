"""Small trial sets made from the shipped demo for tests: a few of its logs copied into a folder
with a manifest of their own (tests may then break a log or edit the manifest)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd

from smds_cli.datasets import dataset_path


def demo_subset(
    folder: Path, count: int = 5, weight_gf: float | None = 300, cof: float | None = 0.55, **columns
) -> tuple[Path, pd.DataFrame]:
    """The first ``count`` demo trials (of the point ``weight_gf`` / ``cof``; None: any) copied
    into ``folder``, with extra manifest ``columns``; returns the folder and its manifest."""
    source = dataset_path("demo")
    manifest = pd.read_csv(source / "trials.csv", comment="#")
    if weight_gf is not None:
        manifest = manifest[manifest["weight_gf"] == weight_gf]
    if cof is not None:
        manifest = manifest[manifest["cof"] == cof]
    chosen = manifest.head(count).copy()
    for file in chosen["file"]:
        (folder / file).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(source / file, folder / file)
    for name, values in columns.items():
        chosen[name] = values
    chosen.to_csv(folder / "trials.csv", index=False)
    return folder, chosen


def write_log(path: Path, log, header: str = "time_s,grip_thumb_gf,grip_index_gf,base_gf") -> Path:
    """A TrialLog written as a log file (CSV, 6 decimals) with the given header."""
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [header] + [
        f"{t:.6f},{a:.6f},{b:.6f},{c:.6f}"
        for t, a, b, c in zip(log.time_s, log.grip_thumb_gf, log.grip_index_gf, log.base_gf)
    ]
    path.write_text("\n".join(lines) + "\n")
    return path


def formula_set(folder: Path, trials: list[tuple[str, str, float, float, float, float]]) -> Path:
    """A trial set written from formulas (tests/trials/shapes.py): one log per (trial_id, subject,
    weight_gf, cof, thumb margin, index margin), each digit reading the slip grip W / (2 mu) plus
    its margin at lift-off, at 500 Hz with 0.05 gf of noise."""
    from tests.trials.shapes import Profile, Trace, grip_scaled, sample

    rows = []
    for k, (trial_id, subject, weight, cof, thumb_margin, index_margin) in enumerate(trials):
        load = Profile("minjerk", 0.45, 0.8, 1.3 * weight)
        liftoff_s = load.when(weight)
        slip = weight / (2.0 * cof)
        thumb = grip_scaled(Profile("minjerk", 0.40, 1.0, 1.0), liftoff_s, slip + thumb_margin)
        index = grip_scaled(Profile("minjerk", 0.41, 0.99, 1.0), liftoff_s, slip + index_margin)
        log = sample(Trace(load, thumb, index, weight), 500, 2.0, 0.05, seed=k)
        write_log(folder / "logs" / f"{trial_id}.csv", log)
        rows.append((trial_id, subject, weight, cof, k + 1, f"logs/{trial_id}.csv"))
    pd.DataFrame(rows, columns=["trial_id", "subject", "weight_gf", "cof", "repetition", "file"]).to_csv(
        folder / "trials.csv", index=False
    )
    return folder
