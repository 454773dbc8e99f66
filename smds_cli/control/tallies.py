"""Counting a benchmark's episodes: per controller, and per group of episodes (CoF band, size of
the friction loss, peak acceleration, bump, fragility), counts and sums that add up across units
of work, so that a run of any length needs only the counts in memory; and the tables made of
them, every rate over the feasible episodes with its Wilson interval.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from smds_cli.control.lifting import PAPER_COFS
from smds_cli.control.loads import CAUSES
from smds_cli.control.statistics import mcnemar_exact_p, wilson_interval

BAND_CENTRES = tuple(sorted(PAPER_COFS))  # the paper's five CoFs
# grouping: (the episodes' column, the upper edges of its bins; a first bin of exactly 0 is "none")
GROUPINGS: dict[str, tuple[str, tuple[float, ...]]] = {
    "friction_loss": ("friction_loss_fraction", (0.0, 0.1, 0.2, 0.3, 0.4, 0.6, 1.0)),
    "peak_acceleration": ("peak_acceleration_g", (0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.6, np.inf)),
    "bump": ("bump_gf", (0.0, 50.0, 100.0, 200.0, 400.0, np.inf)),
    "fragile": ("fragile", (0.0, 1.0)),
}
MEANS = ("margin_pct", "excess_pct", "peak_grip_gf", "grip_impulse_gfs", "liftoff_s", "steps")
COUNTS = ("episodes", "feasible", "success", "dropped", "crushed", "lifted")
PAIRED = ("only_reference_dropped", "only_controller_dropped")
RATES = ("success", "drop", "crush")
SUMMARY_COLUMNS = ["controller", "episodes", "feasible"]
SUMMARY_COLUMNS += [f"{rate}_rate{end}" for rate in RATES for end in ("", "_ci_low", "_ci_high")]
SUMMARY_COLUMNS += [f"mean_{name}" for name in MEANS]
PAIRED_COLUMNS = ["controller", "reference", *PAIRED, "mcnemar_p"]
CAUSE_COLUMNS = ["controller", "feasible", *CAUSES]
GROUP_COLUMNS = ["controller", "grouping", "group", "low", "high", "x_mean", "episodes", "feasible"]
GROUP_COLUMNS += [f"{rate}_rate{end}" for rate in ("drop", "crush") for end in ("", "_ci_low", "_ci_high")]
GROUP_COLUMNS += ["mean_excess_pct"]


def cof_band(cof: np.ndarray) -> np.ndarray:
    """The nearest of the paper's five CoFs on a log scale: the bands meet at geometric means."""
    centres = np.asarray(BAND_CENTRES)
    edges = np.sqrt(centres[:-1] * centres[1:])
    return centres[np.searchsorted(edges, np.asarray(cof), side="right")]


def _bins(values: np.ndarray, upper: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each value's bin (its upper edge's index): a first edge of 0 takes exactly 0 alone. Returns
    the bin, and its low and high ends."""
    edges = np.asarray(upper, dtype=float)
    index = np.searchsorted(edges, values, side="left")
    index = np.minimum(index, edges.size - 1)
    lows = np.concatenate([[0.0], edges[:-1]])
    return index, lows[index], edges[index]


def group_keys(rows: pd.DataFrame) -> list[tuple[str, pd.DataFrame]]:
    """For each grouping ("all", "cof_band" and GROUPINGS), the rows with columns group (the bin's
    number), low, high and x (the grouped value)."""
    n = len(rows)
    keys = [
        ("all", pd.DataFrame({"group": np.zeros(n, int), "low": np.nan, "high": np.nan, "x": np.nan}, index=rows.index))
    ]
    cof = rows["cof"].to_numpy(float)
    band = cof_band(cof)
    number = np.searchsorted(np.asarray(BAND_CENTRES), band)
    keys.append(("cof_band", pd.DataFrame({"group": number, "low": band, "high": band, "x": cof}, index=rows.index)))
    for grouping, (column, upper) in GROUPINGS.items():
        values = rows[column].to_numpy(float)
        index, low, high = _bins(values, upper)
        keys.append((grouping, pd.DataFrame({"group": index, "low": low, "high": high, "x": values}, index=rows.index)))
    return keys


def _flags(rows: pd.DataFrame) -> pd.DataFrame:
    """Per row the 0/1 counts and the sums a tally adds up (over the feasible rows)."""
    ok = rows["feasible"].to_numpy(bool)
    lifted = ok & rows["lifted"].to_numpy(bool)
    dropped, crushed = rows["dropped"].to_numpy(bool), rows["crushed"].to_numpy(bool)
    flags = {"episodes": np.ones(len(rows)), "feasible": ok, "success": ok & ~dropped & ~crushed}
    flags |= {"dropped": ok & dropped, "crushed": ok & crushed, "lifted": lifted}
    flags |= {f"sum_{name}": np.where(lifted, rows[name].to_numpy(float), 0.0) for name in MEANS}
    flags |= {cause: ok & (rows["cause"].to_numpy() == cause) for cause in CAUSES}
    return pd.DataFrame({name: np.asarray(value, dtype=float) for name, value in flags.items()}, index=rows.index)


def tally(table: pd.DataFrame, reference: str | None) -> pd.DataFrame:
    """The counts and sums of a set of episode rows (one unit's, or a saved file's), one row per
    controller, grouping and group; the "all" rows also count the episodes where only the
    ``reference`` or only the controller dropped a feasible object."""
    flags = _flags(table)
    frames = []
    for grouping, keys in group_keys(table):
        x = np.where(table["feasible"].to_numpy(bool), keys["x"].to_numpy(float), 0.0)
        joined = pd.concat([table[["controller"]], keys[["group", "low", "high"]], flags.assign(sum_x=x)], axis=1)
        counted = joined.groupby(["controller", "group", "low", "high"], sort=False, dropna=False).sum().reset_index()
        frames.append(counted.assign(grouping=grouping))
    counts = pd.concat(frames, ignore_index=True)
    return _paired(table, counts, reference)


def _paired(table: pd.DataFrame, counts: pd.DataFrame, reference: str | None) -> pd.DataFrame:
    counts = counts.assign(**{name: 0.0 for name in PAIRED})
    labels = table["controller"].to_numpy()
    if reference is None or not (labels == reference).any():
        return counts
    episode, feasible = table["episode"].to_numpy(), table["feasible"].to_numpy(bool)
    dropped = table["dropped"].to_numpy(bool) & feasible
    mine = labels == reference
    order = np.argsort(episode[mine], kind="stable")
    base_episode, base_dropped = episode[mine][order], dropped[mine][order]
    for label in dict.fromkeys(labels):
        rows = labels == label
        at = np.clip(np.searchsorted(base_episode, episode[rows]), 0, base_episode.size - 1)
        common = base_episode[at] == episode[rows]
        theirs, ours = base_dropped[at] & common, dropped[rows] & common
        where = (counts["controller"] == label) & (counts["grouping"] == "all")
        counts.loc[where, PAIRED[0]] = float((theirs & ~ours).sum())
        counts.loc[where, PAIRED[1]] = float((ours & ~theirs).sum())
    return counts


def merge(tallies: list[pd.DataFrame]) -> pd.DataFrame:
    """Several units' tallies as one, controllers and groups in first-seen order."""
    joined = pd.concat(tallies, ignore_index=True)
    keys = ["controller", "grouping", "group", "low", "high"]
    return joined.groupby(keys, sort=False, dropna=False).sum().reset_index()


def _rates(counts: pd.DataFrame, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    trials = counts["feasible"].to_numpy(float)
    columns = {}
    for rate in names:
        k = counts[{"success": "success", "drop": "dropped", "crush": "crushed"}[rate]].to_numpy(float)
        with np.errstate(divide="ignore", invalid="ignore"):
            columns[f"{rate}_rate"] = np.where(trials > 0, k / trials, np.nan)
        columns[f"{rate}_rate_ci_low"], columns[f"{rate}_rate_ci_high"] = wilson_interval(k, trials)
    return columns


def _means(counts: pd.DataFrame, names: tuple[str, ...]) -> dict[str, np.ndarray]:
    lifted = counts["lifted"].to_numpy(float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return {f"mean_{n}": np.where(lifted > 0, counts[f"sum_{n}"].to_numpy(float) / lifted, np.nan) for n in names}


def summary_table(counts: pd.DataFrame) -> pd.DataFrame:
    """One row per controller (SUMMARY_COLUMNS): rates over the feasible episodes with their
    intervals; means over the feasible episodes the controller lifted."""
    rows = counts[counts["grouping"] == "all"].reset_index(drop=True)
    table = pd.DataFrame({"controller": rows["controller"], **_rates(rows, RATES), **_means(rows, MEANS)})
    table["episodes"], table["feasible"] = rows["episodes"].astype(int), rows["feasible"].astype(int)
    return table[SUMMARY_COLUMNS]


def paired_table(counts: pd.DataFrame, reference: str) -> pd.DataFrame:
    """Each controller against ``reference`` on the same feasible episodes (PAIRED_COLUMNS)."""
    rows = counts[counts["grouping"] == "all"].reset_index(drop=True)
    b, c = rows[PAIRED[0]].astype(int), rows[PAIRED[1]].astype(int)
    return pd.DataFrame(
        {
            "controller": rows["controller"],
            "reference": reference,
            PAIRED[0]: b,
            PAIRED[1]: c,
            "mcnemar_p": mcnemar_exact_p(b, c),
        }
    )[PAIRED_COLUMNS]


def cause_table(counts: pd.DataFrame) -> pd.DataFrame:
    """Per controller, how many feasible episodes failed first by each cause (CAUSE_COLUMNS)."""
    rows = counts[counts["grouping"] == "all"].reset_index(drop=True)
    return rows[CAUSE_COLUMNS].astype({name: int for name in CAUSE_COLUMNS[1:]})


def group_table(counts: pd.DataFrame) -> pd.DataFrame:
    """Per controller and group of every grouping but "all" (GROUP_COLUMNS), groups in order."""
    rows = counts[counts["grouping"] != "all"].copy()
    order = {label: k for k, label in enumerate(dict.fromkeys(counts["controller"]))}
    rows = rows.assign(_order=rows["controller"].map(order)).sort_values(["_order", "grouping", "high"], kind="stable")
    rows = rows.reset_index(drop=True)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_mean = np.where(rows["feasible"] > 0, rows["sum_x"] / rows["feasible"], np.nan)
    table = pd.DataFrame(
        {**{k: rows[k] for k in GROUP_COLUMNS[:5]}, "x_mean": x_mean, **_rates(rows, ("drop", "crush"))}
    )
    table["mean_excess_pct"] = _means(rows, ("excess_pct",))["mean_excess_pct"]
    table["episodes"], table["feasible"] = rows["episodes"].astype(int), rows["feasible"].astype(int)
    return table[GROUP_COLUMNS]
