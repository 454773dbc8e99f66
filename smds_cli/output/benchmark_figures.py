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


def _errors(rows: pd.DataFrame, rate: str) -> np.ndarray | None:
    """The Wilson interval as error bar lengths below and above the rate, in %; None when the
    table has no interval for it."""
    if f"{rate}_rate_ci_low" not in rows.columns or f"{rate}_rate_ci_high" not in rows.columns:
        return None
    centre = rows[f"{rate}_rate"].to_numpy(float)
    low, high = rows[f"{rate}_rate_ci_low"].to_numpy(float), rows[f"{rate}_rate_ci_high"].to_numpy(float)
    return 100 * np.vstack([np.maximum(centre - low, 0.0), np.maximum(high - centre, 0.0)])


def plot_tradeoff(summary: pd.DataFrame, styles: dict[str, tuple[tuple, str]] | None = None, ax=None):
    """Drop rate (with its interval) against the mean excess grip over the oracle: the fixed:K
    margins as a curve (their crush rate dashed), every other controller as a point (its crush
    rate an open mark); where marks would sit on one another, an inset zooms on them."""
    ax = _axes(ax)
    styles = controller_styles(list(summary["controller"])) if styles is None else styles
    if _tradeoff_marks(ax, summary, styles):  # one entry for the open marks
        ax.plot([], [], "o", color="grey", markerfacecolor="none", label="open marks: crushed")
    ax.set_xlabel("Mean held grip over the oracle's (%)")
    ax.set_ylabel("Feasible episodes dropped, or crushed (%)")
    ax.grid(alpha=0.3)
    ax.set_title("Dropping against gripping hard")
    crowded = _crowded_marks(ax, summary, styles)
    if crowded is not None:
        _zoom(ax, summary, styles, crowded)
    ax.legend(**TRADEOFF_LEGEND)
    return ax


def _tradeoff_marks(ax, summary: pd.DataFrame, styles, named: bool = True) -> bool:
    """The fixed:K curves and every styled controller's marks; True if any crush mark was drawn."""
    name = (lambda text: text) if named else (lambda text: f"_{text}")  # an inset's marks take no entries
    fixed = fixed_margins(summary)
    if not fixed.empty:
        x = fixed["mean_excess_pct"]
        ax.errorbar(x, 100 * fixed["drop_rate"], yerr=_errors(fixed, "drop"), fmt="o-", color=CURVE_COLOUR,
                    markersize=3, capsize=2, label=name("fixed:K, dropped"))  # fmt: skip
        ax.errorbar(x, 100 * fixed["crush_rate"], yerr=_errors(fixed, "crush"), fmt="s--", color=CURVE_COLOUR,
                    markersize=3, capsize=2, label=name("fixed:K, crushed"))  # fmt: skip
        for row in fixed.itertuples():
            ax.annotate(f"{row.k:g}", (row.mean_excess_pct, 100 * row.drop_rate), xytext=(3, 3),
                        textcoords="offset points", fontsize=6, color=CURVE_COLOUR, annotation_clip=True)  # fmt: skip
    crushes = False
    for row in summary.itertuples():
        if row.controller not in styles:
            continue
        colour, marker = styles[row.controller]
        mine = summary[summary["controller"] == row.controller]
        # A see-through face: a mark on another (controllers alike in both rates) leaves both visible.
        ax.errorbar([row.mean_excess_pct], [100 * row.drop_rate], yerr=_errors(mine, "drop"), fmt=marker,
                    color=colour, markerfacecolor=(*colour[:3], 0.35), markersize=7, capsize=3,
                    label=name(str(row.controller)))  # fmt: skip
        if not FIXED.match(str(row.controller)):  # its crush rate as an open mark of its colour
            ax.errorbar([row.mean_excess_pct], [100 * row.crush_rate], yerr=_errors(mine, "crush"), fmt=marker,
                        color=colour, markerfacecolor="none", markersize=6, capsize=2, elinewidth=0.8,
                        label="_crushed")  # fmt: skip
            crushes = True
    return crushes


TRADEOFF_LEGEND = {"fontsize": 6, "loc": "upper left", "bbox_to_anchor": (0.13, 0.97)}  # off the curve, off the inset
MARK_PT = 8.0  # two marks' centres closer than this (points) overlap


def _mark_points(summary: pd.DataFrame, styles) -> np.ndarray:
    """(x, y) of every controller's drop mark and crush mark on the trade-off, in data units."""
    mine = summary[summary["controller"].isin(list(styles))]
    off = mine[~mine["controller"].map(lambda c: bool(FIXED.match(str(c))))]
    drop = np.column_stack([mine["mean_excess_pct"], 100 * mine["drop_rate"]])
    crush = np.column_stack([off["mean_excess_pct"], 100 * off["crush_rate"]])
    return np.vstack([drop, crush]).astype(float)


def _crowded_marks(ax, summary: pd.DataFrame, styles) -> tuple[float, float, float, float] | None:
    """The data box (x0, x1, y0, y1) around every group of marks that overlap on the axes as
    drawn (chained: a mark within MARK_PT of one in a group joins it); None if none do."""
    points = _mark_points(summary, styles)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    box = ax.get_position()
    width_pt, height_pt = box.width * ax.figure.get_figwidth() * 72, box.height * ax.figure.get_figheight() * 72
    scaled = (points - [x0, y0]) / [x1 - x0, y1 - y0] * [width_pt, height_pt]
    near = np.hypot(*(scaled[:, None, :] - scaled[None, :, :]).transpose(2, 0, 1)) < MARK_PT
    group = np.zeros(len(points), dtype=int) - 1
    for start in range(len(points)):  # connected groups of overlapping marks
        if group[start] >= 0:
            continue
        group[start], frontier = start, [start]
        while frontier:
            for other in np.flatnonzero(near[frontier.pop()] & (group < 0)):
                group[other] = start
                frontier.append(int(other))
    sizes = np.bincount(group, minlength=len(points))
    if sizes.max(initial=0) < 2:
        return None
    chosen = points[sizes[group] >= 2]  # every group of two or more
    pad_x = 0.15 * np.ptp(chosen[:, 0]) + 0.01 * (x1 - x0)
    pad_y = 0.08 * np.ptp(chosen[:, 1]) + 0.02 * (y1 - y0)
    return (max(x0, chosen[:, 0].min() - pad_x), min(x1, chosen[:, 0].max() + pad_x),
            max(y0, chosen[:, 1].min() - pad_y), min(y1, chosen[:, 1].max() + pad_y))  # fmt: skip


def _zoom(ax, summary: pd.DataFrame, styles, region: tuple[float, float, float, float]) -> None:
    """An inset in the upper right showing ``region`` magnified, with the same marks."""
    inset = ax.inset_axes([0.42, 0.47, 0.56, 0.45])
    _tradeoff_marks(inset, summary, styles, named=False)
    inset.set_xlim(region[0], region[1])
    inset.set_ylim(region[2], region[3])
    inset.tick_params(labelsize=7)
    inset.grid(alpha=0.3)
    inset.set_title("marks that overlap, magnified", fontsize=7, pad=2)
    ax.indicate_inset_zoom(inset, edgecolor="0.4")


def _rate_limits(rows: pd.DataFrame) -> tuple[float, float]:
    """The y range of a rate panel in %: from 0 to a little above the highest interval end."""
    top = 100 * float(np.nanmax(rows["drop_rate_ci_high"], initial=0.0))
    top = min(103.0, max(5.0, 1.08 * top + 1.0))
    return -0.03 * top, top


DODGE = 0.02  # share of a group panel's x span between two controllers' marks in one group (at most)


def _dodge_step(values: np.ndarray, count: int) -> float:
    """The x step between two controllers in a group: DODGE of the span, less where the groups
    are so close that ``count`` controllers side by side would reach the next group."""
    centres = np.unique(values)
    span = float(np.ptp(centres)) if centres.size else 0.0
    if centres.size < 2 or count < 2:
        return DODGE * span
    return min(DODGE * span, 0.8 * float(np.diff(centres).min()) / (count - 1))


def _dodged(x: pd.Series, k: int, count: int, step: float, logarithmic: bool) -> np.ndarray:
    """A controller's x within each group, moved aside by its place among ``count`` (centred on
    the group's value) so that no two controllers' marks and intervals sit on one another."""
    shift = (k - (count - 1) / 2.0) * step
    return np.asarray(x, float) * 10.0**shift if logarithmic else np.asarray(x, float) + shift


def plot_group_rates(groups: pd.DataFrame, grouping: str, controllers: Sequence[str],
                     styles: dict[str, tuple[tuple, str]] | None = None, ax=None):  # fmt: skip
    """Drop rate (with its interval) per group of one grouping, one line per controller, at the
    group's mean value (a CoF band at its centre), the controllers side by side within a group
    (DODGE of the span apart, in their order)."""
    ax = _axes(ax)
    styles = controller_styles(list(controllers)) if styles is None else styles
    words, logarithmic = PANELS[grouping]
    rows = groups[(groups["grouping"] == grouping) & (groups["feasible"] > 0)]
    values = np.asarray(rows["low"] if logarithmic else rows["x_mean"], float)
    step = _dodge_step(np.log10(values[values > 0]) if logarithmic else values, len(controllers))
    for k, label in enumerate(controllers):
        mine = rows[rows["controller"] == label].sort_values("high")
        if mine.empty:
            continue
        colour, marker = styles[label]
        x = _dodged(mine["low"] if logarithmic else mine["x_mean"], k, len(controllers), step, logarithmic)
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
    ``controllers`` (default: all) are the lines of the group panels. On a figure of its own
    the controllers share one legend below the panels (one colour and mark each, in every
    panel), and the trade-off's legend keeps its curve's entries."""
    shown = list(summary["controller"]) if controllers is None else list(controllers)
    styles = controller_styles(shown)
    own = axes is None
    if own:
        figure = Figure(figsize=(12.0, 9.5), layout="constrained")
        axes = figure.subplots(2, 2).ravel()
    plot_tradeoff(summary, styles, axes[0])
    for ax, grouping in zip(axes[1:], PANELS):
        plot_group_rates(groups, grouping, shown, styles, ax)
    if own:
        _shared_legend(axes, shown)
    return axes


def _shared_legend(axes, shown: list[str]) -> None:
    """One legend of the controllers below the panels; the trade-off's own entries stay on it."""
    handles, labels = axes[1].get_legend_handles_labels()
    for ax in axes[1:]:
        ax.get_legend().remove()
    curve = [(h, label) for h, label in zip(*axes[0].get_legend_handles_labels()) if label not in shown]
    if curve:
        axes[0].legend(*zip(*curve), **TRADEOFF_LEGEND)
    else:
        axes[0].get_legend().remove()
    axes[0].figure.legend(handles, labels, loc="outside lower center", ncols=min(len(labels), 8), fontsize=8,
                          title="controllers (side by side within each group)", title_fontsize=8)  # fmt: skip
