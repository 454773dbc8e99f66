"""``smds plot trial``: a trial the analysis rejects is drawn with its status in the title and its
reason in a note below the axes, and a log that cannot be read is one error line, never a
traceback."""

import numpy as np
import pytest
from typer.testing import CliRunner

from smds_cli.cli import app
from smds_cli.errors import InputDataError
from smds_cli.paper import plot_command
from smds_cli.trials.analysis import analyse_trial_set
from smds_cli.trials.trial import AnalysisOptions
from tests.demo_sets import demo_subset


@pytest.fixture
def two_trials(tmp_path):
    return demo_subset(tmp_path, count=2, weight_gf=None, cof=None)


def test_a_rejected_trial_is_drawn_with_its_reason(two_trials, tmp_path):
    folder, manifest = two_trials
    log = folder / manifest["file"].iloc[0]
    lines = log.read_text().splitlines()
    header = [i for i, line in enumerate(lines) if line.startswith("time_s")][0]
    # Keep the first 0.9 s only: the object never leaves the base.
    kept = [line for line in lines[header + 1 :] if float(line.split(",")[0]) < 0.9]
    log.write_text("\n".join(lines[: header + 1] + kept) + "\n")
    ax = plot_command._trial_figure(folder, manifest["trial_id"].iloc[0], AnalysisOptions())
    assert ax.get_title() == f"Trial {manifest['trial_id'].iloc[0]}: no_liftoff" and len(ax.lines) == 3
    assert any("the base does not stay at its lowest level" in text.get_text() for text in ax.texts)  # a note
    written = plot_command.draw("trial", tmp_path / "t.png", trials=folder, trial_id=manifest["trial_id"].iloc[0])
    assert written[0].stat().st_size > 1000


def test_an_analysed_trial_shows_its_margin(two_trials):
    folder, manifest = two_trials
    ax = plot_command._trial_figure(folder, manifest["trial_id"].iloc[1], AnalysisOptions())
    assert ", Sm = " in ax.get_title() and np.isfinite(ax.lines[0].get_ydata()).all()


def test_a_trial_is_drawn_with_the_analysis_options_it_was_measured_with(two_trials):
    # The figure's hold and grip are those smds analyze --hold-s 0.3 --grip thumb measured.
    folder, manifest = two_trials
    trial_id = manifest["trial_id"].iloc[1]
    options = AnalysisOptions(hold_s=0.3, grip="thumb")
    ax = plot_command._trial_figure(folder, trial_id, options)
    measured = analyse_trial_set(folder, options).trials.set_index("trial_id").loc[trial_id]
    assert f"Sm = {measured['sm_gf']:.1f} gf" in ax.get_title()
    labels = [text.get_text() for text in ax.get_legend().get_texts()]
    assert f"hold grip {measured['hold_grip_gf']:.1f} gf (hold Sm {measured['hold_sm_gf']:.1f} gf)" in labels
    hold = next(label for label in labels if label.startswith("static hold"))
    first, last = (float(value) for value in hold.split()[2].split("-"))
    assert last - first == pytest.approx(0.3, abs=0.011)
    with pytest.raises(InputDataError, match="--hold-s: not used by plot surface"):
        plot_command.draw("surface", folder / "s.png", hold_s=0.3)


def test_an_unreadable_log_is_one_error(two_trials):
    folder, manifest = two_trials
    (folder / manifest["file"].iloc[0]).write_text("")
    trial_id = manifest["trial_id"].iloc[0]
    with pytest.raises(InputDataError, match=f"trial {trial_id}: empty: the log file .* is empty"):
        plot_command._trial_figure(folder, trial_id, AnalysisOptions())
    result = CliRunner().invoke(app, ["plot", "trial", "--trials", str(folder), "--out", str(folder / "t.png")])
    assert result.exit_code == 1 and result.stderr.startswith("error: ") and "Traceback" not in result.output


def test_file_names_from_variable_names_are_safe_and_distinct():
    # Issue 17: a variable named Sm/s made the figure's file name a folder that did not exist.
    assert plot_command.file_stems(["Ft_s", "Sm/s", "Sm_s", "..x", "", "a" * 100]) == [
        "Ft_s", "Sm_s_2", "Sm_s_3", "x", "variable", "a" * 60,
    ]  # fmt: skip
    assert plot_command.file_stems(["A", "a"]) == ["A_1", "a_2"]  # one file on a case-blind disk


def test_a_loop_series_with_an_infinity_is_one_error(tmp_path):
    series = tmp_path / "loop.csv"
    series.write_text("cof,step,time_s,ft_gf,fn_gf,sm_gf,sm_pct\n0.3,0,0.0,,20.0,,\n0.3,1,0.2,12.0,20.0,21.2,inf\n")
    with pytest.raises(
        InputDataError, match=r"loop.csv: row 3, column sm_pct: expected a finite number, but got 'inf'"
    ):
        plot_command.draw("loop", tmp_path / "l.png", series=series)
    assert not (tmp_path / "l.png").exists()
    with pytest.raises(InputDataError, match="--output: not used with --series"):
        plot_command.draw("loop", tmp_path / "l.png", series=series, output="Sm_s")


@pytest.mark.parametrize("kind", ["memberships", "surface", "heatmap", "loop", "comparison", "trial", "margins"])
def test_every_title_and_label_fits_its_figure(tmp_path, kind):
    # Drawn as smds plot draws it (defaults): every title, axis label and note inside the
    # figure's own box once laid out, so nothing is cut at the edge of the image.
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    drawn = plot_command._draw(kind, tmp_path / "x.png", fis="paper", variable=None, series=None, quantity="sm_pct",
                               human=None, trials=None, trial_id=None, weight_gf=None, cof=None, episodes=None,
                               analysis=AnalysisOptions(), inputs=None, output=None)  # fmt: skip
    for ax, _ in drawn:
        canvas = FigureCanvasAgg(ax.figure)
        canvas.draw()
        renderer, frame = canvas.get_renderer(), ax.figure.bbox
        for each in ax.figure.axes:
            for text in [each.title, each.xaxis.label, each.yaxis.label, *each.texts]:
                if text.get_text() and text.get_visible():
                    box = text.get_window_extent(renderer)
                    assert frame.x0 - 1 <= box.x0 and box.x1 <= frame.x1 + 1, (kind, text.get_text())
                    assert frame.y0 - 1 <= box.y0 and box.y1 <= frame.y1 + 1, (kind, text.get_text())
