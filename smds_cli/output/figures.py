"""The paper's figures, drawn with matplotlib. Each function draws on ``ax`` (a new figure's
axes when None) and returns the Axes; none shows or saves anything (Figures 7-16)."""

from __future__ import annotations

import textwrap

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from smds_cli.errors import InputDataError, brief_names
from smds_cli.fuzzy.system import FuzzySystem
from smds_cli.output.set_figures import plot_memberships as plot_memberships  # one import for every figure
from smds_cli.trials.logs import TrialLog
from smds_cli.trials.margins import lowest_weighted_average, round_half_away
from smds_cli.trials.trial import TrialMeasures


def _axes(ax, projection: str | None = None, size=(6.4, 4.0)):
    """The given Axes, or those of a new Figure (not pyplot's: nothing global is kept)."""
    if ax is not None:
        return ax
    return Figure(figsize=size, layout="constrained").add_subplot(projection=projection)


def _output_index(system: FuzzySystem, output: str | None) -> int:
    """The output a surface shows: the one named ``output``, else Sm_s or the only output."""
    names = [v.name for v in system.outputs]
    wanted = output if output is not None else ("Sm_s" if "Sm_s" in names else None)
    if wanted is None and len(names) == 1:
        return 0
    if wanted in names:
        return names.index(wanted)
    given = f"no output named {wanted!r}" if wanted is not None else "several outputs and none named Sm_s"
    raise InputDataError(f"fuzzy system {system.name!r} has {given} (its outputs: {brief_names(names)}): name one")


def surface_axes(system: FuzzySystem, inputs: tuple[str, str] | None = None) -> tuple[int, int]:
    """The positions of the two inputs a surface spans: those named, else the first two."""
    names = [v.name for v in system.inputs]
    if len(names) < 2:
        raise InputDataError(
            f"fuzzy system {system.name!r} has {len(names)} input ({brief_names(names)}): a control surface "
            "needs two (draw its sets with plot memberships)"
        )
    chosen = inputs or (names[0], names[1])
    missing = [name for name in chosen if name not in names]
    if missing or len(set(chosen)) != 2:
        raise InputDataError(
            f"expected two different inputs of {system.name!r} for the surface, but got {', '.join(chosen)} "
            f"(its inputs: {brief_names(names)})"
        )
    return names.index(chosen[0]), names.index(chosen[1])


def control_surface(
    system: FuzzySystem, resolution: int = 41, inputs: tuple[str, str] | None = None, output: str | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Inputs grid and output of a system over two of its inputs' ranges (one batch
    evaluation); any other input is held at the middle of its range."""
    first, second = surface_axes(system, inputs)
    column = _output_index(system, output)
    x = np.linspace(*system.inputs[first].range, resolution)
    y = np.linspace(*system.inputs[second].range, resolution)
    grid_x, grid_y = np.meshgrid(x, y)
    cases = np.tile([(v.range[0] + v.range[1]) / 2.0 for v in system.inputs], (grid_x.size, 1))
    cases[:, first], cases[:, second] = grid_x.ravel(), grid_y.ravel()
    z = system.evaluate(cases)[:, column].reshape(grid_x.shape)
    return grid_x, grid_y, z


def plot_control_surface(
    system: FuzzySystem,
    ax=None,
    style: str = "surface",
    resolution: int = 41,
    inputs: tuple[str, str] | None = None,
    output: str | None = None,
):
    """The control surface Sm_s(Ft_s, Fn_s) as a 3-D surface or a heat map (Figure 10): of the
    output named ``output`` (default Sm_s, or the only one) over the two ``inputs`` named (default
    the first two); the others are held at the middle of their ranges, as the title says."""
    grid_x, grid_y, z = control_surface(system, resolution, inputs, output)
    first, second = (system.inputs[k] for k in surface_axes(system, inputs))
    shown = system.outputs[_output_index(system, output)]
    label = lambda v: f"{v.name} ({v.unit})" if v.unit else v.name  # noqa: E731
    if style == "surface":
        ax = _axes(ax, projection="3d", size=(6.4, 5.0))
        ax.plot_surface(grid_x, grid_y, z, cmap="viridis", linewidth=0, antialiased=True)
        ax.set_zlabel(label(shown))
        ax.view_init(elev=28, azim=-125)
    else:
        ax = _axes(ax)
        mesh = ax.pcolormesh(grid_x, grid_y, z, cmap="viridis", shading="auto")
        ax.figure.colorbar(mesh, ax=ax, label=label(shown))
    ax.set_xlabel(label(first))
    ax.set_ylabel(label(second))
    held = len(system.inputs) - 2
    note = (
        f"\n(the other {held} input{'s' if held > 1 else ''} at the middle of {'their' if held > 1 else 'its'} range)"
    )
    named = f": {shown.name}" if len(system.outputs) > 1 else ""  # which of its outputs this is
    if held:
        ax.set_title(f"Control surface of {system.name}{named}{note}", fontsize=10)
    else:
        ax.set_title(f"Control surface of {system.name}{named}")
    return ax


MAX_SURFACE_PANELS = 6  # outputs one figure shows side by side; more must be named one at a time


def plot_every_output(
    system: FuzzySystem, style: str = "surface", resolution: int = 41, inputs: tuple[str, str] | None = None
) -> list:
    """The control surface of every output of ``system``, one panel each on one figure (at
    most MAX_SURFACE_PANELS, three to a row); returns the panels' Axes."""
    count = len(system.outputs)
    if count > MAX_SURFACE_PANELS:
        raise InputDataError(
            f"fuzzy system {system.name!r} has {count} outputs ({brief_names([v.name for v in system.outputs])}): "
            f"a figure shows at most {MAX_SURFACE_PANELS} side by side, so name one"
        )
    columns = min(count, 3)
    rows = -(-count // columns)
    figure = Figure(figsize=(5.4 * columns, (5.0 if style == "surface" else 4.0) * rows), layout="constrained")
    projection = "3d" if style == "surface" else None
    panels = [figure.add_subplot(rows, columns, k + 1, projection=projection) for k in range(count)]
    for ax, variable in zip(panels, system.outputs):
        plot_control_surface(system, ax, style, resolution, inputs, variable.name)
    return panels


PCT_AXIS_TOP = 30.0  # Figure 13's main axis: the 5-20 % the loop settles in, not its first steps


def plot_closed_loop(series: pd.DataFrame, quantity: str = "sm_gf", ax=None):
    """Sm_s (Figure 12) or Sm% (Figure 13) against time in the closed loop, one line per CoF.

    Sm% starts near 106 % (a 20 gf grip adding a 21 gf margin), which would squash the range
    that matters; the main axis stops at 30 %, says so, and a panel beside it (an inset when
    ``ax`` is given) shows the whole curves. Returns the main Axes.
    """
    shown = series.dropna(subset=[quantity])
    clipped = quantity == "sm_pct" and not shown.empty and shown[quantity].max() > PCT_AXIS_TOP
    whole = None
    if ax is None and clipped:
        figure = Figure(figsize=(10.0, 4.8), layout="constrained")
        ax, whole = figure.subplots(1, 2, width_ratios=[2.2, 1.0])
    ax = _axes(ax, size=(7.0, 4.8))
    for cof, run in shown.groupby("cof", sort=False):
        ax.plot(run["time_s"], run[quantity], linewidth=1.5, label=f"CoF {cof:g}")
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("Sm_s (gf)" if quantity == "sm_gf" else "Sm (%)")
    ax.set_title("Sm_s derivation in the closed loop" if quantity == "sm_gf" else "Sm% derivation in the closed loop")
    ax.grid(alpha=0.3)
    if clipped:
        ax.set_ylim(0, PCT_AXIS_TOP)
        ax.set_title(f"Sm% derivation in the closed loop (axis clipped at {PCT_AXIS_TOP:g} %)")
        _whole_range(whole if whole is not None else ax.inset_axes([0.55, 0.45, 0.43, 0.45]), shown, quantity)
    ax.legend(fontsize=8, ncol=5, frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.13))
    return ax


def _whole_range(ax, shown: pd.DataFrame, quantity: str) -> None:
    """The curves over their whole range, in the main axis's colours, the clipped band shaded."""
    for _, run in shown.groupby("cof", sort=False):
        ax.plot(run["time_s"], run[quantity], linewidth=1.2)
    ax.set_ylim(0, float(shown[quantity].max()) * 1.05)
    ax.axhspan(0, PCT_AXIS_TOP, color="0.5", alpha=0.12, linewidth=0)
    ax.text(0.97, PCT_AXIS_TOP, f"main axis: 0-{PCT_AXIS_TOP:g} %", transform=ax.get_yaxis_transform(),
            ha="right", va="bottom", fontsize=8, color="0.3")  # fmt: skip
    ax.set_title("The whole range", fontsize=10)
    ax.set_xlabel("Time (s)", fontsize=9)
    ax.set_ylabel("Sm (%)", fontsize=9)
    ax.tick_params(labelsize=8)
    ax.grid(alpha=0.3)


def plot_comparison(points: pd.DataFrame, quantity: str = "sm_gf", ax=None):
    """Human against SMDS bars at every point, for Sm (Figure 15) or Sm% (Figure 16); the human
    bars carry their 95 % intervals as error bars when ``points`` has them (``human_ci_*``)."""
    column, unit = ("sm_gf", "gf") if quantity == "sm_gf" else ("sm_pct", "pct")
    ax = _axes(ax, size=(max(4.0, 0.55 * len(points) + 2.0), 4.2))
    labels = [f"{w:g}\n{c:g}" for w, c in zip(points["weight_gf"], points["cof"])]
    x = np.arange(len(points))
    human = points[f"human_{column}"].to_numpy(float)
    error = None
    if f"human_ci_low_{unit}" in points.columns:
        low, high = points[f"human_ci_low_{unit}"].to_numpy(float), points[f"human_ci_high_{unit}"].to_numpy(float)
        error = np.vstack([np.clip(human - low, 0, None), np.clip(high - human, 0, None)])
        error = np.where(np.isfinite(error), error, 0.0)
    ax.bar(x - 0.2, human, width=0.4, label="Human" + (" (95 % interval)" if error is not None else ""))
    if error is not None:
        ax.errorbar(x - 0.2, human, yerr=error, fmt="none", ecolor="black", elinewidth=1.0, capsize=3)
    ax.bar(x + 0.2, points[f"smds_{column}"], width=0.4, label="SMDS")
    ax.set_xticks(x, labels, fontsize=8)
    pad = max(0.3, (3 - len(points)) / 2)  # fewer than three points: bars as wide as among three
    ax.set_xlim(-0.5 - pad, len(points) - 0.5 + pad)
    ax.set_xlabel("Weight (gf) / CoF")
    ax.set_ylabel("Sm (gf)" if column == "sm_gf" else "Sm (%)")
    ax.set_title("Human and SMDS safety margins" if column == "sm_gf" else "Human and SMDS safety margin rates")
    ax.legend(frameon=False, fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    return ax


def _trial_events(ax, values: dict) -> None:
    """Each digit's contact and the load-phase start as thin vertical lines."""
    for column, label, style in (
        ("touch_thumb_s", "contact, thumb", (0, (1, 2))),
        ("touch_index_s", "contact, index", (0, (3, 2))),
        ("load_start_s", "load phase starts", (0, (5, 2, 1, 2))),
    ):
        if np.isfinite(values.get(column, np.nan)):
            ax.axvline(
                values[column], color="0.45", linestyle=style, linewidth=1.0, label=f"{label} {values[column]:.3f} s"
            )


def force_text(value: float) -> str:
    """A force for a label: one decimal, or four digits when it is absurdly large."""
    return f"{value:.1f}" if abs(value) < 1e6 else f"{value:.4g}"


def _trial_rates_and_hold(ax, measures: TrialMeasures) -> None:
    """The instants of peak grip and load rate as markers on their curves, and the static hold
    as a shaded span with its mean grip."""
    values, forces = measures.values, measures.forces
    for name, force, marker in (("grip", forces.grip_gf, "^"), ("load", forces.load_gf, "v")):
        if force is None:  # a rig that does not see the load
            continue
        when, rate = values.get(f"peak_{name}_rate_time_s", np.nan), values.get(f"peak_{name}_rate_gfs", np.nan)
        if np.isfinite(when):
            level = float(np.interp(when, forces.time_s, force))
            label = f"peak {name} rate {rate:.0f} gf/s at {when:.3f} s"
            ax.plot([when], [level], marker, color="0.2", markersize=6, linestyle="none", label=label)
    start, end = measures.hold_window_s
    if np.isfinite(start) and end > start:
        ax.axvspan(start, end, color="tab:purple", alpha=0.10, label=f"static hold {start:.2f}-{end:.2f} s")
        hold = values.get("hold_grip_gf", np.nan)
        if np.isfinite(hold):
            label = f"hold grip {force_text(hold)} gf (hold Sm {force_text(values['hold_sm_gf'])} gf)"
            ax.plot([start, end], [hold, hold], color="tab:purple", linewidth=2.5, label=label)


OFF_SCALE = 1.3  # a slip force past this many times the largest reading is named, not drawn (axes fit the data)


def _trial_margin(ax, measures: TrialMeasures) -> None:
    """Lift-off, the slip force W / (2 mu) (eq. 3), F_nm at lift-off and the margin between (eq. 5)."""
    values, liftoff_s = measures.values, measures.liftoff.time_s
    ax.axvline(liftoff_s, color="black", linestyle="--", linewidth=1.0, label=f"lift-off {liftoff_s:.3f} s")
    forces = measures.forces
    loads = [] if forces.load_gf is None else [float(np.max(forces.load_gf))]
    highest = max(float(np.max(forces.thumb_gf)), float(np.max(forces.index_gf)), *loads, 1.0)
    # A slip force well above every reading (cells saturated low, a CoF typed as 1e-300) would stretch
    # the axis away from the traces (a saturated trial's readings stop at the limit): named instead.
    on_scale = measures.slip_gf <= OFF_SCALE * highest
    ax.axhline(
        measures.slip_gf if on_scale else np.nan,
        color="tab:red",
        linestyle=":",
        linewidth=1.2,
        label=(
            f"slip force W/(2 mu) {measures.slip_gf:.0f} gf"
            if on_scale
            else f"slip force W/(2 mu) {measures.slip_gf:.4g} gf (off the scale)"
        ),
    )
    grip = values.get("fn_liftoff_gf", np.nan)
    if np.isfinite(grip):
        ax.plot([liftoff_s], [grip], "o", color="black", markersize=5, label=f"F_nm at lift-off {grip:.1f} gf")
    if np.isfinite(grip) and on_scale:
        ax.annotate(
            "",
            xy=(liftoff_s, grip),
            xytext=(liftoff_s, measures.slip_gf),
            arrowprops={"arrowstyle": "<->", "color": "tab:red", "linewidth": 1.2},
        )
        ax.annotate(
            f" Sm {values['sm_gf']:.1f} gf",
            (liftoff_s, (grip + measures.slip_gf) / 2.0),
            color="tab:red",
            fontsize=8,
            va="center",
        )


def plot_trial(
    log: TrialLog, measures: TrialMeasures | None = None, ax=None, title: str | None = None, note: str | None = None
):
    """A trial's forces: both digits' grip (the index dashed, so neither hides the other) and the
    load the fingers carry, tared; with ``measures`` the contacts, load start, the peak grip and
    load rates, lift-off, the slip force W / (2 mu), F_nm at lift-off and the margin Sm between
    them, and the static hold with its grip. Without (a trial the
    analysis rejects) the raw readings, grips and base or load (whichever the rig has). ``note``
    (a rejection's or a warning's reason) goes in a box below the axes, not into the title."""
    ax = _axes(ax, size=(10.5, 4.5))
    if measures is None:
        ax.plot(log.time_s, log.grip_thumb_gf, label="grip, thumb", linewidth=1.4)
        ax.plot(log.time_s, log.grip_index_gf, label="grip, index", linewidth=1.2, linestyle="--")
        if log.base_gf is not None:
            ax.plot(log.time_s, log.base_gf, label="base (as read)", linewidth=1.2)
        if log.load_gf is not None:
            ax.plot(log.time_s, log.load_gf, label="load (as read)", linewidth=1.2)
    else:
        forces = measures.forces
        ax.plot(forces.time_s, forces.thumb_gf, label="grip, thumb", linewidth=1.4)
        ax.plot(forces.time_s, forces.index_gf, label="grip, index", linewidth=1.2, linestyle="--")
        if forces.load_gf is not None:
            source = "weight off the base" if measures.liftoff.source == "base" else "the load sensors' total"
            ax.plot(forces.time_s, forces.load_gf, label=f"load ({source})", linewidth=1.2)
        _trial_events(ax, measures.values)
        _trial_rates_and_hold(ax, measures)
        _trial_margin(ax, measures)
    ax.set_xlabel("Time (s)")
    ax.set_ylabel("Force (gf)")
    ax.set_title(title or "Grip-lift trial", fontsize=9)
    if note:
        _note_below(ax, note)
    ax.legend(fontsize=7, frameon=False, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # beside, not over, the lines
    ax.grid(alpha=0.3)
    return ax


def _note_below(ax, note: str) -> None:
    """A note in a box under the x label, wrapped to the axes' width."""
    columns = max(40, int(ax.figure.get_figwidth() * 0.62 * 72 / 7 / 0.6))  # 7 pt characters across the axes
    ax.annotate("\n".join(textwrap.wrap(note, columns)), xy=(0.0, 0.0), xycoords=("axes fraction", ax.xaxis.label),
                xytext=(0, -6), textcoords="offset points", ha="left", va="top", fontsize=7,
                bbox={"boxstyle": "round,pad=0.4", "facecolor": "0.96", "edgecolor": "0.7"})  # fmt: skip


def plot_margin_distribution(margins_gf: np.ndarray, lowest: int = 14, ax=None, title: str | None = None):
    """Every margin of a point (rounded, one dot per trial) with the lowest-N distinct values
    and their weighted average marked: Table 1 and Table 2 as a picture. With fewer than N
    distinct values all are averaged, and the legend says so."""
    ax = _axes(ax, size=(8.0, 2.8))
    rounded = round_half_away(np.asarray(margins_gf, dtype=float))
    optimum = lowest_weighted_average(margins_gf, lowest)
    values, counts = np.unique(rounded, return_counts=True)
    kept = np.isin(values, optimum.values_gf)
    for value, count, used in zip(values, counts, kept):
        ax.scatter(
            np.full(count, value), np.arange(1, count + 1), s=22, color="tab:orange" if used else "tab:blue", zorder=3
        )
    if optimum.short:
        used_label = f"all {values.size} distinct values (fewer than {lowest})"
    else:
        used_label = f"the {lowest} lowest distinct values"
    ax.scatter([], [], color="tab:orange", label=used_label)
    if not optimum.short:
        ax.scatter([], [], color="tab:blue", label="other margins")
    ax.axvline(optimum.average_gf, color="black", linestyle="--", label=f"weighted average {optimum.average_gf:.2f} gf")
    ax.set_xlabel("Sm (gf), rounded")
    ax.set_ylabel("Repetitions (w)")
    ax.set_ylim(0, counts.max() + 0.7)
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.set_title(title or "Margins of one measurement point")
    ax.legend(fontsize=8, frameon=False, loc="upper left", bbox_to_anchor=(1.01, 1.0))  # beside, not over, the dots
    return ax
