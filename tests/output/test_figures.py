"""Figures: each one renders to a non-empty image of the expected size with the expected artists."""

import io

import matplotlib.image
import numpy as np
import pytest
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from smds_cli.control.closed_loop import simulate_grasp
from smds_cli.datasets import dataset_path
from smds_cli.output import figures
from smds_cli.paper.comparison import compare
from smds_cli.trials.human_table import read_human_table
from smds_cli.trials.logs import read_log
from smds_cli.trials.trial import measure_trial


def rendered(ax) -> np.ndarray:
    buffer = io.BytesIO()
    ax.figure.savefig(buffer, format="png", dpi=50)
    buffer.seek(0)
    image = matplotlib.image.imread(buffer)
    assert image.std() > 0.01  # not blank
    return image


def test_memberships_one_line_and_label_per_set(paper_system):
    for variable in paper_system.inputs + paper_system.outputs:
        ax = figures.plot_memberships(variable)
        assert len(ax.lines) == len(variable.terms)
        assert [t.get_text() for t in ax.texts] == [t.name for t in variable.terms]
        assert "(gf)" in ax.get_xlabel() and ax.get_ylabel() == "Degree of membership"
        assert rendered(ax).shape[:2] == (200, 320)


def test_control_surface_3d_and_heatmap(paper_system):
    ax = figures.plot_control_surface(paper_system, resolution=21)
    assert sum(isinstance(c, Poly3DCollection) for c in ax.collections) == 1
    assert ax.get_zlabel() == "Sm_s (gf)"
    rendered(ax)
    heat = figures.plot_control_surface(paper_system, style="heatmap", resolution=21)
    assert len(heat.collections) == 1 and len(heat.figure.axes) == 2  # the map and its colour bar
    rendered(heat)


def test_closed_loop_one_line_per_cof(paper_system):
    series = simulate_grasp(paper_system, [0.07, 0.21, 0.75])
    for quantity in ("sm_gf", "sm_pct"):
        ax = figures.plot_closed_loop(series, quantity)
        assert len(ax.lines) == 3 and len(ax.get_legend().get_texts()) == 3
        assert ax.get_xlabel() == "Time (s)"
        rendered(ax)


def test_comparison_bars(paper_system):
    points = compare(paper_system, read_human_table(dataset_path("paper", "human_optimum.csv"))).points
    for quantity in ("sm_gf", "sm_pct"):
        ax = figures.plot_comparison(points, quantity)
        assert len(ax.patches) == 30
        assert [t.get_text() for t in ax.get_legend().get_texts()] == ["Human", "SMDS"]
        rendered(ax)


def test_comparison_error_bars_and_a_single_point(paper_system):
    human = read_human_table(dataset_path("paper", "human_optimum.csv"))
    points = compare(paper_system, human.assign(ci_low_gf=human["sm_gf"] - 5, ci_high_gf=human["sm_gf"] + 8)).points
    ax = figures.plot_comparison(points, "sm_pct")
    (bars,) = [c for c in ax.containers if type(c).__name__ == "ErrorbarContainer"]
    segments = bars.lines[2][0].get_segments()
    assert len(segments) == 15 and segments[0][1][1] - segments[0][0][1] == pytest.approx(13 * 2 * 0.75 / 300 * 100)
    one = figures.plot_comparison(points.head(1))
    low, high = one.get_xlim()
    assert high - low >= 3 and one.figure.get_figwidth() >= 4  # bars as wide as among three points
    rendered(one)


def test_trial_and_margins():
    log = read_log(dataset_path("demo", "logs", "w300_mu0.55", "E01_r1.csv"))
    ax = figures.plot_trial(log, measure_trial(log, 300.0, 0.55))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[:3] == ["grip, thumb", "grip, index", "load (weight off the base)"]
    assert any(label.startswith("lift-off") for label in labels)
    assert any(label.startswith("slip force W/(2 mu) 273 gf") for label in labels)
    assert any(label.startswith("contact, index") for label in labels)
    assert ax.lines[1].get_linestyle() == "--"  # the index dashed: the thumb never hidden under it
    measures = measure_trial(log, 300.0, 0.55)
    values = measures.values
    assert (
        f"peak grip rate {values['peak_grip_rate_gfs']:.0f} gf/s at {values['peak_grip_rate_time_s']:.3f} s" in labels
    )
    assert (
        f"peak load rate {values['peak_load_rate_gfs']:.0f} gf/s at {values['peak_load_rate_time_s']:.3f} s" in labels
    )
    start, end = measures.hold_window_s
    assert f"static hold {start:.2f}-{end:.2f} s" in labels and end - start == pytest.approx(0.2, abs=0.011)
    assert f"hold grip {values['hold_grip_gf']:.1f} gf (hold Sm {values['hold_sm_gf']:.1f} gf)" in labels
    rendered(ax)
    assert len(figures.plot_trial(log).lines) == 3  # a rejected trial: the raw readings
    import pandas as pd

    margins = pd.read_csv(dataset_path("paper", "table1_margins.csv"), comment="#")["sm_gf"].to_numpy()
    ax = figures.plot_margin_distribution(margins)
    assert sum(len(c.get_offsets()) for c in ax.collections) == 70
    assert "45.68" in ax.get_legend().get_texts()[-1].get_text()
    rendered(ax)


@pytest.mark.parametrize("kind", ["memberships", "surface", "heatmap", "loop", "comparison", "trial", "margins"])
def test_plot_command_writes_each_kind(tmp_path, kind):
    from typer.testing import CliRunner

    from smds_cli.cli import app

    out = tmp_path / f"{kind}.png"
    args = ["plot", kind, "--out", str(out)] + (["--variable", "Fn_s"] if kind == "memberships" else [])
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    assert out.stat().st_size > 5000


def test_plot_bad_suffix(tmp_path):
    from typer.testing import CliRunner

    from smds_cli.cli import app

    result = CliRunner().invoke(app, ["plot", "surface", "--out", str(tmp_path / "x.jpg")])
    assert result.exit_code == 1 and "expected a .png, .svg or .pdf" in result.stderr


def test_figure13_axis_stops_at_30_percent_and_an_inset_shows_the_rest(paper_system):
    series = simulate_grasp(paper_system, [0.21])  # its first step is 106 % (Table 6)
    ax = figures.plot_closed_loop(series, "sm_pct")
    assert ax.get_ylim() == (0.0, 30.0) and "clipped at 30 %" in ax.get_title()
    main, whole = ax.figure.axes  # the whole range a panel of its own, its labels as large as the main's
    assert main is ax and whole.get_ylim()[1] > 106 and whole.get_title() == "The whole range"
    assert [line.get_color() for line in whole.lines] == [line.get_color() for line in ax.lines]
    assert min(label.get_fontsize() for label in whole.get_yticklabels()) >= 8
    assert len(figures.plot_closed_loop(series, "sm_gf").figure.axes) == 1
    rendered(ax)
    given = Figure().add_subplot()  # on Axes given, an inset
    assert figures.plot_closed_loop(series, "sm_pct", ax=given).child_axes[0].get_title() == "The whole range"


def test_margins_fewer_than_the_lowest_count_say_all_are_averaged():
    ax = figures.plot_margin_distribution(np.array([12.0, 30.0, 30.0, 41.0]))
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[0] == "all 3 distinct values (fewer than 14)" and "other margins" not in texts
    assert "28.25" in texts[-1]  # (12 + 2 x 30 + 41) / 4


def test_crowded_set_names_stand_upright():
    # 28 spikes 4 gf apart, as a designed output has them: names side by side would overlap.
    from smds_cli.fuzzy.system import Term, Variable

    terms = tuple(Term(f"{v:g} gf", "trimf", (v - 1.0, v, v + 1.0)) for v in np.arange(20.0, 132.0, 4.0))
    ax = figures.plot_memberships(Variable("Sm_s", (0.0, 400.0), terms, "gf"))
    assert {t.get_rotation() for t in ax.texts} == {90.0} and len(ax.texts) == 28
    assert {t.get_rotation() for t in figures.plot_memberships(Variable("x", (0.0, 400.0), terms[::8])).texts} == {0.0}


def test_a_slip_force_off_every_scale_is_named_not_drawn():
    # A CoF typed as 1e-300 makes W / (2 mu) 1.5e302 gf: drawn, it would squash the traces flat
    # (matplotlib then warns that the layout collapsed); named in the legend instead.
    log = read_log(dataset_path("demo", "logs", "w300_mu0.55", "E01_r1.csv"))
    ax = figures.plot_trial(log, measure_trial(log, 300.0, 1e-300))
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "slip force W/(2 mu) 1.5e+302 gf (off the scale)" in labels
    assert ax.get_ylim()[1] < 1000 and any(label.startswith("F_nm at lift-off") for label in labels)
    rendered(ax)


# --- issue 17: systems the figures once met with a traceback -----------------------------------


def _system(n_inputs: int, outputs=("y",)):
    from smds_cli.fuzzy.system import FuzzySystem, Rule, Term, Variable

    terms = (Term("lo", "trimf", (0.0, 0.0, 10.0)), Term("hi", "trimf", (0.0, 10.0, 10.0)))
    inputs = tuple(Variable(f"x{i}", (0.0, 10.0), terms) for i in range(n_inputs))
    outs = tuple(Variable(name, (0.0, 10.0), terms) for name in outputs)
    rules = tuple(Rule(tuple(k if j == i else 0 for j in range(n_inputs)), (k,) * len(outs)) for i in range(n_inputs)
                  for k in (1, 2))  # fmt: skip
    return FuzzySystem("s", "mamdani", inputs, outs, rules)


def test_a_surface_of_many_inputs_holds_the_others_at_mid_range():
    # Truth: the grid's values are the system evaluated at (x3, x7) with every other input at 5,
    # the middle of [0, 10], as the title says.
    system = _system(10)
    grid_x, grid_y, z = figures.control_surface(system, 5, inputs=("x3", "x7"))
    cases = np.full((25, 10), 5.0)
    cases[:, 3], cases[:, 7] = grid_x.ravel(), grid_y.ravel()
    np.testing.assert_array_equal(z.ravel(), system.evaluate(cases)[:, 0])
    ax = figures.plot_control_surface(system, style="heatmap", resolution=5, inputs=("x3", "x7"))
    assert ax.get_xlabel() == "x3" and ax.get_ylabel() == "x7"
    assert "the other 8 inputs at the middle of their range" in ax.get_title()
    rendered(ax)


def test_a_surface_needs_two_inputs_and_a_named_output():
    from smds_cli.errors import InputDataError

    with pytest.raises(InputDataError, match=r"has 1 input \(x0\): a control surface needs two"):
        figures.plot_control_surface(_system(1))
    with pytest.raises(InputDataError, match="several outputs and none named Sm_s"):
        figures.plot_control_surface(_system(2, ("first", "second")))
    two = _system(2, ("first", "Sm_s"))
    _, _, z = figures.control_surface(two, 3)
    _, _, first = figures.control_surface(two, 3, output="first")
    cases = np.column_stack([a.ravel() for a in np.meshgrid(np.linspace(0, 10, 3), np.linspace(0, 10, 3))])
    np.testing.assert_array_equal(z.ravel(), two.evaluate(cases)[:, 1])  # Sm_s by name, not output 0
    np.testing.assert_array_equal(first.ravel(), two.evaluate(cases)[:, 0])
    with pytest.raises(InputDataError, match="expected two different inputs"):
        figures.control_surface(two, 3, inputs=("x0", "x0"))


def test_a_sugeno_output_shows_its_levels():
    from smds_cli.fuzzy.system import Term, Variable

    output = Variable("y", (0.0, 0.0), (Term("flat", "constant", (2.0,)), Term("up", "linear", (0.5, 1.0))))
    ax = figures.plot_memberships(output, input_names=("x",))
    assert [t.get_text() for t in ax.texts if t.get_text() == "flat"] == ["flat"]
    assert any("up = 0.5 x + 1" in t.get_text() for t in ax.texts)
    (stems,) = ax.collections
    assert stems.get_segments()[0].tolist() == [[2.0, 0.0], [2.0, 1.0]]  # a spike at the constant 2
    assert "has no membership functions" in ax.get_title()
    rendered(ax)


def test_every_output_of_a_system_of_several_is_a_panel():
    # Truth: each heat map's values are the system's own evaluation of that output, by name,
    # at the grid's points (x0 across, x1 up).
    system = _system(2, ("first", "second", "third"))
    panels = figures.plot_every_output(system, style="heatmap", resolution=5)
    assert len({ax.figure for ax in panels}) == 1 and len(panels) == 3
    grid = np.meshgrid(np.linspace(0, 10, 5), np.linspace(0, 10, 5))
    expected = system.evaluate(np.column_stack([a.ravel() for a in grid]))
    for k, ax in enumerate(panels):
        (mesh,) = ax.collections
        np.testing.assert_array_equal(np.asarray(mesh.get_array()).ravel(), expected[:, k])
        assert ax.get_title() == f"Control surface of s: {system.outputs[k].name}"
    surfaces = figures.plot_every_output(system, resolution=5)
    assert [ax.name for ax in surfaces] == ["3d"] * 3
    rendered(surfaces[0])


def test_more_outputs_than_a_figure_holds_must_be_named():
    from smds_cli.errors import InputDataError

    with pytest.raises(InputDataError, match="has 7 outputs .*: a figure shows at most 6 side by side, so name one"):
        figures.plot_every_output(_system(2, tuple(f"y{k}" for k in range(7))))


def test_a_saturated_trial_keeps_its_axis_on_the_readings():
    # The hostile corpus's index_saturated.csv read at CoF 0.2: the slip force W / (2 mu) is
    # 300 / 0.4 = 750 gf, far above the highest reading (the thumb's 468.3 gf in the file); the
    # axis stays on the readings and the legend names the slip force instead of drawing it.
    from smds_cli.trials.trial import AnalysisOptions

    log = read_log(dataset_path("demo").parents[1] / "tests" / "data" / "hostile" / "logs" / "index_saturated.csv")
    measures = measure_trial(log, 300.0, 0.2, AnalysisOptions(limit_gf=320.0))
    assert measures.values["status"] == "saturated"
    ax = figures.plot_trial(log, measures, title="Trial: saturated, no margin", note=measures.values["reason"])
    assert ax.get_ylim()[1] < 1.1 * 468.3
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert "slip force W/(2 mu) 750 gf (off the scale)" in labels


def test_a_note_goes_below_the_axes_not_into_the_title():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.text import Text

    log = read_log(dataset_path("demo", "logs", "w300_mu0.55", "E01_r1.csv"))
    reason = "the base does not stay at its lowest level for 0.2 s " * 4
    ax = figures.plot_trial(log, None, title="Trial x: no_liftoff", note=reason)
    canvas = FigureCanvasAgg(ax.figure)
    canvas.draw()
    (box,) = [t for t in ax.texts if "lowest level" in t.get_text()]
    extent, frame = Text.get_window_extent(box, canvas.get_renderer()), ax.get_window_extent(canvas.get_renderer())
    label = ax.xaxis.label.get_window_extent(canvas.get_renderer())
    assert extent.y1 < label.y0 <= frame.y0 and extent.y0 >= 0  # under the x label, inside the figure
    assert extent.x1 <= ax.figure.bbox.x1 and "\n" in box.get_text()  # wrapped to fit
    assert ax.get_title() == "Trial x: no_liftoff"
