"""The benchmark's figures: the fixed:K margins joined into a curve in order of K with their
intervals, each other controller one mark; one line per controller in each group panel, in the
same colour in every panel, and a legend entry for every line drawn."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_hex

from smds_cli.output.benchmark_figures import fixed_margins, plot_benchmark, plot_group_rates, plot_tradeoff
from tests.output.test_figures import rendered
from tests.output.test_set_figures import laid_out


def _summary():
    drop = np.array([0.5, 0.01, 0.7, 0.25, 0.0])
    return pd.DataFrame(
        {
            "controller": ["paper", "fixed:0.4", "fixed:0.1", "fixed:0.2", "oracle"],
            "drop_rate": drop,
            "drop_rate_ci_low": drop - 0.02,
            "drop_rate_ci_high": drop + 0.03,
            "crush_rate": [0.0, 0.05, 0.0, 0.01, 0.0],
            "mean_excess_pct": [-0.2, 21.5, -3.8, 4.9, 0.0],
        }
    )


def _groups():
    rows = []
    for label, drop in (("paper", [0.8, 0.7, 0.55]), ("oracle", [0.0] * 3)):
        for grouping in ("friction_loss", "peak_acceleration", "cof_band"):
            for k, rate in enumerate(drop):
                x = [0.07, 0.28, 0.75][k] if grouping == "cof_band" else 0.1 * k
                high = x + 0.1 * (grouping != "cof_band")
                rows.append({"controller": label, "grouping": grouping, "low": x, "high": high, "x_mean": x,
                             "feasible": 100, "drop_rate": rate, "drop_rate_ci_low": max(rate - 0.05, 0),
                             "drop_rate_ci_high": rate + 0.05})  # fmt: skip
    return pd.DataFrame(rows)


def _legend(ax):
    return [text.get_text() for text in ax.get_legend().get_texts()]


def test_fixed_margins_in_order_of_k():
    assert fixed_margins(_summary())["k"].tolist() == [0.1, 0.2, 0.4]


def _crush_summary():
    summary = _summary()
    return summary.assign(
        crush_rate_ci_low=summary["crush_rate"] * 0.5, crush_rate_ci_high=summary["crush_rate"] + 0.02
    )


def test_tradeoff_curve_and_points():
    ax = plot_tradeoff(_crush_summary())
    curve = ax.containers[0].lines[0]
    crush = next(c for c in ax.containers if c.get_label() == "fixed:K, crushed")
    np.testing.assert_allclose(np.asarray(curve.get_xdata(), float), [-3.8, 4.9, 21.5])
    np.testing.assert_allclose(np.asarray(curve.get_ydata(), float), [70, 25, 1])  # percent
    np.testing.assert_allclose(np.asarray(crush.lines[0].get_ydata(), float), [0, 1, 5])
    # The crush curve's intervals (0.5 x the rate to the rate + 2 %): 0.2 -> 0.1 and 0.4 -> 2.5 - 7 %.
    np.testing.assert_allclose(crush.lines[2][0].get_segments()[2][:, 1], [2.5, 7.0])
    # Every controller a mark with its interval, the curve's too; every line in the legend; the
    # controllers off the curve (paper, oracle) their crush rate as an open mark (one entry for those).
    assert sorted(_legend(ax)) == sorted(
        ["fixed:K, dropped", "fixed:K, crushed", "open marks: crushed", *_summary()["controller"]]
    )
    open_marks = [c for c in ax.containers if c.get_label() == "_crushed"]
    assert [float(c.lines[0].get_ydata()[0]) for c in open_marks] == [0.0, 0.0]
    assert [c.lines[0].get_markerfacecolor() for c in open_marks] == ["none", "none"]
    bars = [c for c in ax.containers if c.get_label() != "_crushed"]
    assert len(bars) == 7  # the two curves' and the five marks' error bars
    paper_bar = bars[2].lines[2][0].get_segments()[0]
    np.testing.assert_allclose(paper_bar[:, 1], [48, 53])  # 50 % from 48 to 53 %
    assert plot_tradeoff(_summary()).containers[1].lines[2] == ()  # no interval in the table: none drawn
    rendered(ax)


def _display_points(ax, line):
    return ax.transData.transform(np.column_stack([line.get_xdata(), line.get_ydata()]).astype(float))


def test_marks_that_overlap_are_shown_apart_in_an_inset():
    # paper and human 0.3 % apart in excess grip and 0.3 % in drop rate on an axis 80 % wide: one
    # on the other (less than a mark apart); the inset zooms until they stand apart.
    summary = _crush_summary()
    summary = pd.concat([summary, summary.iloc[[0]].assign(controller="human")], ignore_index=True)
    summary.loc[0, ["mean_excess_pct", "drop_rate"]] = [1.0, 0.372]
    summary.loc[5, ["mean_excess_pct", "drop_rate"]] = [0.7, 0.375]
    summary.loc[1, "mean_excess_pct"] = 70.0
    ax = plot_tradeoff(summary)
    laid_out(ax)
    marks = {c.get_label(): c.lines[0] for c in ax.containers}
    apart = np.hypot(*(_display_points(ax, marks["paper"]) - _display_points(ax, marks["human"]))[0])
    assert apart < 8  # points: overlapping on the main axes
    (inset,) = ax.child_axes
    zoomed = {c.get_label(): c.lines[0] for c in inset.containers}
    apart = np.hypot(*(_display_points(inset, zoomed["_paper"]) - _display_points(inset, zoomed["_human"]))[0])
    assert apart > 2 * 7  # two marks of 7 pt apart
    assert not plot_tradeoff(_summary().iloc[:4]).child_axes  # without the oracle (on paper's crush mark): none


def test_group_panels_one_line_per_controller():
    ax = plot_group_rates(_groups(), "cof_band", ["paper", "oracle"])
    assert _legend(ax) == ["paper", "oracle"]
    np.testing.assert_allclose(np.asarray(ax.containers[0].lines[0].get_ydata(), float), [80, 70, 55])
    assert ax.get_xscale() == "log"
    rendered(ax)


def test_rate_panels_are_scaled_to_their_data():
    # Drop rates of at most 10 % (interval to 12 %): the panel ends at 1.08 x 12 + 1 = 14 %, not
    # at 100 %, so that the lines are not pressed against its floor.
    groups = _groups()
    groups["drop_rate"] /= 10
    groups["drop_rate_ci_low"] /= 10
    groups["drop_rate_ci_high"] = groups["drop_rate"] + 0.04
    ax = plot_group_rates(groups, "friction_loss", ["paper", "oracle"])
    assert ax.get_ylim() == pytest.approx((-0.03 * 13.96, 13.96))
    ax = plot_group_rates(_groups(), "friction_loss", ["paper", "oracle"])
    assert ax.get_ylim() == pytest.approx((-0.03 * 92.8, 92.8))  # up to 85 %: 1.08 x 85 + 1
    groups = _groups()
    groups["drop_rate_ci_high"] = 0.99
    ax = plot_group_rates(groups, "friction_loss", ["paper", "oracle"])
    assert ax.get_ylim() == pytest.approx((-3.09, 103.0))  # 1.08 x 99 + 1 passes 100: held at 103 %


def test_one_colour_per_controller_in_every_panel():
    # Read from the Figure: every container a controller draws has that controller's one colour
    # and mark in all four panels, and every controller is in the figure's shared legend.
    axes = plot_benchmark(_crush_summary(), _groups(), controllers=["paper", "oracle"])
    assert len({ax.figure for ax in axes}) == 1 and len(axes) == 4
    colours, marks = {}, {}
    for ax in axes:
        for container in ax.containers:
            label = container.get_label()
            if label in ("paper", "oracle"):
                colours.setdefault(label, set()).add(to_hex(container.lines[0].get_color()))
                marks.setdefault(label, set()).add(container.lines[0].get_marker())
    assert len(colours["paper"]) == 1 and len(colours["oracle"]) == 1 and colours["paper"] != colours["oracle"]
    assert len(marks["paper"]) == 1 and marks["paper"] != marks["oracle"]
    (shared,) = axes[0].figure.legends
    assert [t.get_text() for t in shared.get_texts()] == ["paper", "oracle"]
    assert all(ax.get_legend() is None for ax in axes[1:])
    assert sorted(_legend(axes[0])) == ["fixed:K, crushed", "fixed:K, dropped", "open marks: crushed"]


def test_every_line_drawn_has_a_legend_entry():
    axes = plot_benchmark(_crush_summary(), _groups(), controllers=["paper", "oracle"])
    entries = {t.get_text() for t in axes[0].figure.legends[0].get_texts()} | set(_legend(axes[0]))
    for ax in axes:
        for container in ax.containers:
            label = container.get_label()
            assert label in entries or (label == "_crushed" and "open marks: crushed" in entries), label
        drawn = [line for line in ax.lines if len(line.get_xdata()) and not line.get_label().startswith("_")]
        assert {line.get_label() for line in drawn} <= entries


def test_group_marks_stand_side_by_side():
    # Two controllers at the same group value and rate: their marks are moved apart by the dodge
    # (2 % of the x span), at least one mark (4 pt) apart on a 6.4 in figure.
    groups = _groups()
    groups.loc[groups["controller"] == "oracle", ["drop_rate", "drop_rate_ci_low", "drop_rate_ci_high"]] = groups.loc[
        groups["controller"] == "paper", ["drop_rate", "drop_rate_ci_low", "drop_rate_ci_high"]
    ].to_numpy()
    for grouping in ("friction_loss", "cof_band"):
        ax = plot_group_rates(groups, grouping, ["paper", "oracle"])
        laid_out(ax)
        first, second = (_display_points(ax, c.lines[0]) for c in ax.containers)
        assert np.all(np.abs(first[:, 0] - second[:, 0]) >= 4) and np.allclose(first[:, 1], second[:, 1])
