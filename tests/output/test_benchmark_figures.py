"""The benchmark's figures: the fixed:K margins joined into a curve in order of K with their
intervals, each other controller one mark; one line per controller in each group panel, in the
same colour in every panel, and a legend entry for every line drawn."""

import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_hex

from smds_cli.output.benchmark_figures import fixed_margins, plot_benchmark, plot_group_rates, plot_tradeoff
from tests.output.test_figures import rendered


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


def test_tradeoff_curve_and_points():
    ax = plot_tradeoff(_summary())
    curve = ax.containers[0].lines[0]
    crush = next(line for line in ax.lines if line.get_label() == "fixed:K, crushed")
    np.testing.assert_allclose(np.asarray(curve.get_xdata(), float), [-3.8, 4.9, 21.5])
    np.testing.assert_allclose(np.asarray(curve.get_ydata(), float), [70, 25, 1])  # percent
    np.testing.assert_allclose(np.asarray(crush.get_ydata(), float), [0, 1, 5])
    # Every controller a mark with its interval, the curve's too; every line in the legend; the
    # controllers off the curve (paper, oracle) their crush rate as an open mark (one entry for those).
    assert sorted(_legend(ax)) == sorted(
        ["fixed:K, dropped", "fixed:K, crushed", "open marks: crushed", *_summary()["controller"]]
    )
    open_marks = [line for line in ax.lines if line.get_label() == "_crushed"]
    assert [float(line.get_ydata()[0]) for line in open_marks] == [0.0, 0.0]
    assert [line.get_markerfacecolor() for line in open_marks] == ["none", "none"]
    bars = [c for c in ax.containers]
    assert len(bars) == 6  # the curve's and the five marks' error bars
    paper_bar = bars[1].lines[2][0].get_segments()[0]
    np.testing.assert_allclose(paper_bar[:, 1], [48, 53])  # 50 % from 48 to 53 %
    rendered(ax)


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
    axes = plot_benchmark(_summary(), _groups(), controllers=["paper", "oracle"])
    assert len({ax.figure for ax in axes}) == 1 and len(axes) == 4
    colours = {}
    for ax in axes:
        for container in ax.containers:
            colours.setdefault(container.get_label(), set()).add(to_hex(container.lines[0].get_color()))
    assert len(colours["paper"]) == 1 and len(colours["oracle"]) == 1 and colours["paper"] != colours["oracle"]
    for ax in axes[1:]:
        assert _legend(ax) == ["paper", "oracle"]
