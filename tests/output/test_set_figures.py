"""Membership figures: every set's name readable (no two names' boxes overlap, all inside the
axes) and every set drawn whole, also for a designed output of 28 spikes 2 gf wide, whose last
peak is the range's end (the layout build-fis wrote before issue 20)."""

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.text import Text

from smds_cli.fuzzy.loading import load_fis
from smds_cli.fuzzy.system import Term, Variable
from smds_cli.output.set_figures import plot_memberships, spread_labels

# The 28 distinct rule values of the paper's table as build-fis once laid them out: a spike
# (a triangle 1.88 gf to either side) at each, on the range [0, 376.5625] that ends at the last.
SPIKE_CENTRES = [26.359375, 30.125, 33.890625, 45.1875, 48.953125, 56.484375, 60.25, 64.015625, 71.546875, 75.3125,
                 79.078125, 82.84375, 90.375, 101.671875, 112.96875, 131.796875, 135.5625, 150.625, 165.6875,
                 173.21875, 195.8125, 203.34375, 222.171875, 233.46875, 271.125, 274.890625, 312.546875,
                 376.5625]  # fmt: skip


def _spikes():
    terms = tuple(Term(f"{c:.1f} gf", "trimf", (c - 1.8828125, c, c + 1.8828125)) for c in SPIKE_CENTRES)
    return Variable("Sm_s", (0.0, 376.5625), terms, "gf")


def laid_out(ax):
    """The renderer of the Axes' figure drawn once (its constrained layout done)."""
    canvas = FigureCanvasAgg(ax.figure)
    canvas.draw()
    return canvas.get_renderer()


def _boxes(ax):
    renderer = laid_out(ax)
    # Text's own extent: an Annotation's would include its leader line.
    return [Text.get_window_extent(text, renderer) for text in ax.texts], ax.get_window_extent(renderer)


def test_spread_labels_by_hand():
    # Centres 0, 0.1, 0.2 a gap of 1 apart at least: the least-squares answer keeps their mean
    # (0.1) and spaces them by 1: -0.9, 0.1, 1.1. Against a floor at 0 they start at it.
    np.testing.assert_allclose(spread_labels(np.array([0.0, 0.1, 0.2]), 1.0, -10, 10), [-0.9, 0.1, 1.1])
    np.testing.assert_allclose(spread_labels(np.array([0.0, 0.1, 0.2]), 1.0, 0, 10), [0.0, 1.0, 2.0])
    np.testing.assert_allclose(spread_labels(np.array([9.9, 10.0]), 1.0, 0, 10), [9.0, 10.0])
    np.testing.assert_allclose(spread_labels(np.array([1.0, 5.0]), 1.0, 0, 10), [1.0, 5.0])  # far apart: kept


def test_28_crowded_names_do_not_overlap_and_stay_inside():
    ax = plot_memberships(_spikes())
    boxes, frame = _boxes(ax)
    assert [t.get_text() for t in ax.texts] == [f"{c:.1f} gf" for c in SPIKE_CENTRES]
    for k, box in enumerate(boxes):
        assert frame.x0 - 0.5 <= box.x0 and box.x1 <= frame.x1 + 0.5 and box.y1 <= frame.y1 + 0.5, ax.texts[k]
        for other in boxes[k + 1 :]:
            assert not box.overlaps(other)


def test_a_set_past_the_range_is_drawn_whole():
    ax = plot_memberships(_spikes())
    low, high = ax.get_xlim()
    # The last spike's right foot is 376.5625 + 1.88 = 378.45 gf, past the range's end.
    assert low == 0.0 and high > 378.45
    last = ax.lines[-1]
    x, mu = np.asarray(last.get_xdata()), np.asarray(last.get_ydata())
    assert mu.max() == 1.0 and x[mu == 1.0][0] == pytest.approx(376.5625)  # its peak drawn, not sampled past


def test_the_papers_shoulders_end_at_the_range(paper_system):
    # Figures 7-9 stop at each range's end; the shoulders (to +inf) are not drawn on past it.
    for variable in paper_system.inputs + paper_system.outputs:
        assert plot_memberships(variable).get_xlim() == variable.range


def test_the_papers_names_do_not_overlap(paper_system):
    for variable in (*paper_system.inputs, *paper_system.outputs, *load_fis("paper").outputs):
        boxes, frame = _boxes(plot_memberships(variable))
        assert not any(a.overlaps(b) for k, a in enumerate(boxes) for b in boxes[k + 1 :])
        assert all(frame.x0 <= box.x0 and box.x1 <= frame.x1 for box in boxes)


def test_28_crowded_sugeno_levels_do_not_overlap():
    # The same 28 values as a Sugeno output's constant levels (build-fis --type sugeno of the spike layout).
    terms = tuple(Term(f"{c:.1f} gf", "constant", (c,)) for c in SPIKE_CENTRES)
    ax = plot_memberships(Variable("Sm_s", (0.0, 376.5625), terms, "gf"))
    boxes, frame = _boxes(ax)
    assert len(boxes) == 28 and not any(a.overlaps(b) for k, a in enumerate(boxes) for b in boxes[k + 1 :])
    assert all(frame.x0 <= box.x0 and box.x1 <= frame.x1 and box.y1 <= frame.y1 for box in boxes)
