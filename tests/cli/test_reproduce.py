"""``smds plot``'s trial options on the command line: a trial drawn as ``smds analyze`` measured
it with the same options, and an option another kind uses refused (truth: the library's draw)."""

from tests.demo_sets import demo_subset


def test_plot_trial_takes_the_analysis_options(run, tmp_path):
    trial_set, manifest = demo_subset(tmp_path / "set", count=2)
    out = tmp_path / "trial.png"
    drawn = run("plot", "trial", "--trials", trial_set, "--hold-s", "0.3", "--grip", "thumb", "--out", out)
    assert drawn.exit_code == 0, drawn.output
    assert out.stat().st_size > 1000
    refused = run("plot", "surface", "--grip", "thumb", "--out", tmp_path / "surface.png")
    assert refused.exit_code == 1 and refused.stderr == "error: --grip: not used by plot surface\n"
    bad = run("plot", "trial", "--trials", trial_set, "--hold-s", "-1", "--out", out)
    assert bad.exit_code == 1 and bad.stderr.startswith("error: hold_s must be positive")
