"""A variable's membership functions (Figures 7-9), with every set's name readable: names
that would overlap stand upright and are spread apart along leader lines, and the axes reach
past the variable's range wherever a set does, so that no set is cut."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from smds_cli.fuzzy.membership import SUGENO_SHAPES, TRAPEZOID_SHAPES
from smds_cli.fuzzy.system import Variable

LABEL_GAP = 0.06  # share of the range two set names need side by side; closer ones stand upright
UPRIGHT_PT = 7.0  # font size of upright names
SMALLEST_PT = 5.0  # upright names shrink to this before the figure widens
NAME_SPACING = 1.45  # distance between two upright names' centres, in font sizes
OVERHANG = 0.05  # share of the range a set may show past either end of it
AXES_SHARE = 0.8  # share of the figure's width (and height) the axes take at least


def _axes(ax, size=(6.4, 4.0)):
    """The given Axes, or those of a new Figure (not pyplot's: nothing global is kept)."""
    if ax is not None:
        return ax
    return Figure(figsize=size, layout="constrained").add_subplot()


def spread_labels(centres: np.ndarray, gap: float, low: float, high: float) -> np.ndarray:
    """Positions for labels wanted at sorted ``centres``, at least ``gap`` apart and inside
    [low, high], as close to the centres as can be (least squares).

    1. Take y_i = c_i - i gap: the labels are at least ``gap`` apart exactly when y is non-decreasing.
    2. The closest non-decreasing sequence to y: pool adjacent violators (isotonic regression).
    3. Clip it into [low, high - (n - 1) gap] (a clipped non-decreasing sequence still is one).
    4. Add i gap back.
    """
    steps = gap * np.arange(centres.size)
    blocks: list[list[float]] = []  # [mean, count] of pooled runs
    for value in centres - steps:
        blocks.append([float(value), 1.0])
        while len(blocks) > 1 and blocks[-2][0] > blocks[-1][0]:
            mean, count = blocks.pop()
            blocks[-1] = [
                (blocks[-1][0] * blocks[-1][1] + mean * count) / (blocks[-1][1] + count),
                blocks[-1][1] + count,
            ]
    pooled = np.concatenate([np.full(int(count), mean) for mean, count in blocks]) if blocks else np.empty(0)
    return np.clip(pooled, low, max(low, high - steps[-1] if steps.size else high)) + steps


def _extent(variable: Variable) -> tuple[float, float]:
    """The x range drawn: the variable's range, and past it where a set's foot lies a little
    outside (within OVERHANG of the range), so that the set is drawn whole; a shoulder that goes
    on past the range is cut at the range, as the paper draws it."""
    low, high = variable.range
    reach = OVERHANG * (high - low)
    x = np.linspace(low - reach, high + reach, 2001)
    start, end = low, high
    for term in variable.terms:
        above = np.flatnonzero(term.membership(x) >= 0.01)
        if above.size == 0:
            continue
        if 0 < above[0] and x[above[0]] < low:  # a foot left of the range, not a shoulder
            start = min(start, float(x[above[0]]))
        if above[-1] < x.size - 1 and x[above[-1]] > high:
            end = max(end, float(x[above[-1]]))
    margin = 0.015 * (high - low)  # a foot past the range a little inside the axes, not on their edge
    return start - margin if start < low else low, end + margin if end > high else high


def _grid(variable: Variable, low: float, high: float, points: int) -> np.ndarray:
    """Sample points over [low, high] and every corner of a triangle or trapezoid, so that a set
    narrower than the sampling keeps its peak."""
    corners = [p for t in variable.terms if t.shape in TRAPEZOID_SHAPES for p in t.params if low <= p <= high]
    return np.unique(np.concatenate([np.linspace(low, high, points), np.asarray(corners, float)]))


def _upright_names(ax, labels, low: float, high: float) -> float:
    """Names standing upright above their sets, spread apart along leader lines where they would
    touch; returns the y where the axes must end for the longest to fit."""
    figure = ax.figure
    width_in = figure.get_figwidth() * AXES_SHARE
    size = UPRIGHT_PT
    needed_in = len(labels) * NAME_SPACING * size / 72.0
    if needed_in > width_in:
        size = max(SMALLEST_PT, size * width_in / needed_in)
        needed_in = len(labels) * NAME_SPACING * size / 72.0
        if needed_in > width_in:  # more names than the width holds even small: widen the figure
            figure.set_figwidth(needed_in / AXES_SHARE + 0.1)
            width_in = needed_in
    gap = NAME_SPACING * size / 72.0 / width_in * (high - low)
    order = np.argsort([centre for centre, _, _ in labels], kind="stable")
    centres = np.array([labels[k][0] for k in order])
    edge = 0.5 * gap
    placed = np.empty(len(labels))
    placed[order] = spread_labels(centres, gap, low + edge, high - edge)
    for (centre, name, colour), x in zip(labels, placed):
        ax.annotate(name, (centre, 1.0), xytext=(x, 1.08), ha="center", va="bottom", rotation=90, fontsize=size,
                    color=colour, arrowprops={"arrowstyle": "-", "color": colour, "linewidth": 0.6,
                    "shrinkA": 0, "shrinkB": 0, "alpha": 0.7})  # fmt: skip
    longest_in = max(len(name) for _, name, _ in labels) * 0.62 * size / 72.0
    height_in = figure.get_figheight() * 0.7
    return 1.1 / max(0.3, 1.0 - longest_in / height_in)


def plot_memberships(variable: Variable, ax=None, points: int = 601, input_names: tuple[str, ...] = ()):
    """A variable's sets over its range with their names (Figures 7-9). Names of sets closer
    than the text needs (a designed system's output spikes) are written upright and spread apart
    along leader lines, not overlapped; a set reaching past the range is drawn whole. A Sugeno
    output has no membership curves: its constant levels are drawn as spikes of height 1 (what
    each rule adds at full strength) and its linear ones written out (``input_names`` name their
    coefficients)."""
    ax = _axes(ax)
    if variable.terms and all(term.shape in SUGENO_SHAPES for term in variable.terms):
        return _plot_sugeno_output(variable, ax, input_names)
    low, high = _extent(variable)
    x = _grid(variable, low, high, points)
    inset = 0.03 * (high - low)  # keep names of sets peaking at an end inside the axes
    labels = []
    for term in variable.terms:
        mu = term.membership(x)
        (line,) = ax.plot(x, mu, linewidth=1.8)
        core = x[mu >= mu.max() - 1e-12] if mu.max() > 0 else x[:1]
        labels.append((float((core[0] + core[-1]) / 2.0), term.name, line.get_color()))
    positions = np.sort([position for position, _, _ in labels])
    upright = positions.size > 1 and float(np.diff(positions).min()) < LABEL_GAP * (high - low)
    top = 1.12
    if upright:
        top = _upright_names(ax, labels, low, high)
    else:
        for position, name, colour in labels:
            shown_at = float(np.clip(position, low + inset, high - inset))
            ax.annotate(name, (shown_at, 1.02), ha="center", va="bottom", color=colour, fontsize=9)
    unit = f" ({variable.unit})" if variable.unit else ""
    ax.set_xlabel(f"{variable.name}{unit}")
    ax.set_ylabel("Degree of membership")
    ax.set_xlim(low, high)
    ax.set_ylim(0, top)
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.set_title(f"Membership functions of {variable.name}")
    return ax


MAX_LISTED_TERMS = 12  # linear output levels written out on a Sugeno output's figure


def _linear_text(term, input_names: tuple[str, ...]) -> str:
    *slopes, constant = term.params
    names = input_names if len(input_names) == len(slopes) else [f"x{k + 1}" for k in range(len(slopes))]
    parts = [f"{a:.4g} {name}" for a, name in zip(slopes, names) if a != 0][:4]
    more = " + ..." if sum(a != 0 for a in slopes) > 4 else ""
    return f"{term.name} = " + " + ".join(parts + [f"{constant:.4g}"]) + more


def _plot_sugeno_output(variable: Variable, ax, input_names: tuple[str, ...]):
    """A Sugeno output: constants as spikes at their level, linear levels listed in a note."""
    constants = [t for t in variable.terms if t.shape == "constant"]
    linear = [t for t in variable.terms if t.shape == "linear"]
    levels = [t.params[0] for t in constants]
    top = 1.3
    low, high = min([*levels, *variable.range]), max([*levels, *variable.range])
    pad = 0.05 * (high - low) if high > low else 1.0
    if constants:
        ax.vlines(levels, 0, 1, linewidth=2.0)
        ax.plot(levels, np.ones(len(levels)), "o", markersize=4)
        labels = [(float(t.params[0]), t.name, "black") for t in constants]
        gaps = np.diff(np.sort(levels))
        if gaps.size and float(gaps.min()) < LABEL_GAP * (high - low):  # crowded: upright and spread apart
            top = _upright_names(ax, labels, low - pad, high + pad)
        else:
            for level, name, _ in labels:
                ax.annotate(name, (level, 1.03), ha="center", va="bottom", fontsize=8)
    if linear:
        listed = [_linear_text(t, input_names) for t in linear[:MAX_LISTED_TERMS]]
        if len(linear) > MAX_LISTED_TERMS:
            listed.append(f"... {len(linear) - MAX_LISTED_TERMS} more")
        ax.text(0.02, 0.95, "linear levels:\n" + "\n".join(listed), transform=ax.transAxes, va="top", fontsize=7)
    unit = f" ({variable.unit})" if variable.unit else ""
    ax.set_xlabel(f"{variable.name}{unit}")
    ax.set_ylabel("Degree (a constant level is a spike)")
    ax.set_xlim(low - pad, high + pad)
    ax.set_ylim(0, max(1.3, top))
    ax.set_yticks(np.linspace(0, 1, 6))
    ax.set_title(f"Sugeno output {variable.name}: its levels (a Sugeno output has no membership functions)", fontsize=9)
    return ax
