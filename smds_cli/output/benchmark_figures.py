"""The benchmark's figures (``smds plot benchmark``): the trade-off between dropping and gripping
hard (and crushing), and the drop rate against the friction loss's size, the carry's peak
acceleration and the CoF band, each rate with its 95 % interval, each panel's rates scaled to
its data. Every controller keeps one colour in every panel and every line drawn has its legend
entry. Each function draws on the Axes it is given (a new
figure's when None) and returns them; nothing is shown or saved."""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib import colormaps
from matplotlib.figure import Figure

FIXED = re.compile(r"^fixed:(?P<k>[0-9.eE+-]+)$")
CURVE_COLOUR = "black"
MARKERS = ("o", "D", "^", "v", "s", "P", "X", "*", "h", "<", ">", "p")  # marks that coincide stay visible
TITLES = {"friction_loss": "friction lost", "peak_acceleration": "carry's peak acceleration", "cof_band": "CoF"}
PANELS = {
    "friction_loss": ("Friction lost (share of mu)", False),
    "peak_acceleration": ("Carry's peak acceleration (g)", False),
    "cof_band": ("CoF band (centre)", True),
}


def _axes(ax, size=(6.4, 4.4)):
    if ax is not None:
        return ax
    return Figure(figsize=size, layout="constrained").add_subplot()


def controller_styles(labels: Sequence[str]) -> dict[str, tuple[tuple, str]]:
    """One colour and one marker per controller, the same in every panel (tab10, then tab20)."""
    palette = colormaps["tab10" if len(labels) <= 10 else "tab20"]
    return {label: (palette(k % palette.N), MARKERS[k % len(MARKERS)]) for k, label in enumerate(labels)}


def fixed_margins(summary: pd.DataFrame) -> pd.DataFrame:
    """The ``fixed:K`` rows of a summary, with K in a column ``k``, in order of K."""
    k = summary["controller"].map(lambda label: FIXED.match(str(label)))
    rows = summary[k.notna()].assign(k=[float(m["k"]) for m in k.dropna()])
    return rows.sort_values("k")


def _errors(rows: pd.DataFrame, rate: str) -> np.ndarray:
    """The Wilson interval as error bar lengths below and above the rate, in %."""
    centre = rows[f"{rate}_rate"].to_numpy(float)
    low, high = rows[f"{rate}_rate_ci_low"].to_numpy(float), rows[f"{rate}_rate_ci_high"].to_numpy(float)
    return 100 * np.vstack([np.maximum(centre - low, 0.0), np.maximum(high - centre, 0.0)])


def plot_tradeoff(summary: pd.DataFrame, styles: dict[str, tuple[tuple, str]] | None = None, ax=None):
    """Drop rate (with its interval) against the mean excess grip over the oracle: the fixed:K
    margins as a curve (their crush rate dashed), every other controller as a point."""
    ax = _axes(ax)
    styles = controller_styles(list(summary["controller"])) if styles is None else styles
    fixed = fixed_margins(summary)
    if not fixed.empty:
        x = fixed["mean_excess_pct"]
        ax.errorbar(x, 100 * fixed["drop_rate"], yerr=_errors(fixed, "drop"), fmt="o-", color=CURVE_COLOUR,
                    markersize=3, capsize=2, label="fixed:K, dropped")  # fmt: skip
        ax.plot(x, 100 * fixed["crush_rate"], "s--", color=CURVE_COLOUR, markersize=3, label="fixed:K, crushed")
        for row in fixed.itertuples():
            ax.annotate(f"{row.k:g}", (row.mean_excess_pct, 100 * row.drop_rate), xytext=(3, 3),
                        textcoords="offset points", fontsize=6, color=CURVE_COLOUR)  # fmt: skip
    crushes = False
    for row in summary.itertuples():
        if row.controller in styles:
            colour, marker = styles[row.controller]
            errors = _errors(summary[summary["controller"] == row.controller], "drop")
            ax.errorbar([row.mean_excess_pct], [100 * row.drop_rate], yerr=errors, fmt=marker, color=colour,
                        markersize=6, capsize=3, label=str(row.controller))  # fmt: skip
            if not FIXED.match(str(row.controller)):  # its crush rate as an open mark of its colour
                ax.plot([row.mean_excess_pct], [100 * row.crush_rate], marker, color=colour, markerfacecolor="none",
                        markersize=6, label="_crushed")  # fmt: skip
                crushes = True
    if crushes:  # one entry for the open marks
        ax.plot([], [], "o", color="grey", markerfacecolor="none", label="open marks: crushed")
    ax.set_xlabel("Mean held grip over the oracle's (%)")
    ax.set_ylabel("Feasible episodes dropped, or crushed (%)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, loc="upper right", ncols=2)
    ax.set_title("Dropping against gripping hard")
    return ax


def _rate_limits(rows: pd.DataFrame) -> tuple[float, float]:
    """The y range of a rate panel in %: from 0 to a little above the highest interval end."""
    top = 100 * float(np.nanmax(rows["drop_rate_ci_high"], initial=0.0))
    top = min(103.0, max(5.0, 1.08 * top + 1.0))
    return -0.03 * top, top


def plot_group_rates(groups: pd.DataFrame, grouping: str, controllers: Sequence[str],
                     styles: dict[str, tuple[tuple, str]] | None = None, ax=None):  # fmt: skip
    """Drop rate (with its interval) per group of one grouping, one line per controller, at the
    group's mean value (a CoF band at its centre)."""
    ax = _axes(ax)
    styles = controller_styles(list(controllers)) if styles is None else styles
    words, logarithmic = PANELS[grouping]
    rows = groups[(groups["grouping"] == grouping) & (groups["feasible"] > 0)]
    for label in controllers:
        mine = rows[rows["controller"] == label].sort_values("high")
        if mine.empty:
            continue
        colour, marker = styles[label]
        x = mine["low"] if logarithmic else mine["x_mean"]
        ax.errorbar(x, 100 * mine["drop_rate"], yerr=_errors(mine, "drop"), fmt=f"{marker}-", color=colour,
                    markersize=4, capsize=2, label=label)  # fmt: skip
    if logarithmic:
        ax.set_xscale("log")
        centres = sorted(dict.fromkeys(rows["low"]))
        ax.set_xticks(centres, [f"{c:g}" for c in centres])
        ax.minorticks_off()
    ax.set_xlabel(words)
    ax.set_ylabel("Feasible episodes dropped (%)")
    ax.set_ylim(*_rate_limits(rows[rows["controller"].isin(list(controllers))]))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, ncols=2)
    ax.set_title(f"Drop rate against the {TITLES[grouping]}")
    return ax


def plot_benchmark(summary: pd.DataFrame, groups: pd.DataFrame, controllers: Sequence[str] | None = None, axes=None):
    """The trade-off and the three group panels on one figure (2 x 2); returns the four Axes.
    ``controllers`` (default: all) are the lines of the group panels."""
    shown = list(summary["controller"]) if controllers is None else list(controllers)
    styles = controller_styles(shown)
    if axes is None:
        figure = Figure(figsize=(12.0, 9.0), layout="constrained")
        axes = figure.subplots(2, 2).ravel()
    plot_tradeoff(summary, styles, axes[0])
    for ax, grouping in zip(axes[1:], PANELS):
        plot_group_rates(groups, grouping, shown, styles, ax)
    return axes
