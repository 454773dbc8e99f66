"""smds analyze and smds synth on small trial sets."""

import numpy as np
import pandas as pd
import pytest

from tests.demo_sets import demo_subset, formula_set, instrumented_set


def small_trial_set(folder, broken: bool = False):
    folder, point = demo_subset(folder)
    if broken:
        (folder / point["file"].iloc[0]).write_text("")
    return folder


def test_analyze_writes_tables_and_prints_table3(run, tmp_path):
    trial_set = small_trial_set(tmp_path / "set", broken=True)
    out = tmp_path / "out"
    result = run("analyze", trial_set, "--out", out)
    assert result.exit_code == 0, result.output
    assert "Table 3" in result.stdout and "Table 4" in result.stdout
    assert "rejected w300_mu0.55_E01_r1: empty" in result.stderr
    optimum = pd.read_csv(out / "optimum.csv")
    assert optimum[["status", "n_trials", "n_used"]].values.tolist() == [["ok", 5, 4]]
    assert pd.read_csv(out / "trials.csv")["status"].tolist()[0] == "empty"
    strict = run("analyze", trial_set, "--out", out, "--strict")
    assert strict.exit_code == 1 and "--strict" in strict.stderr


def test_analyze_csv_format_and_bad_manifest(run, tmp_path):
    trial_set = small_trial_set(tmp_path / "set")
    result = run("analyze", trial_set, "--out", tmp_path / "out", "--format", "csv")
    assert result.exit_code == 0 and result.stdout.startswith("weight_gf,cof,status,n_trials,n_used,sm_gf,sm_pct")
    (trial_set / "trials.csv").write_text("trial_id,subject,weight_gf,cof,repetition,file\na,E1,300,-1,1,x.csv\n")
    bad = run("analyze", trial_set, "--out", tmp_path / "out2")
    assert bad.exit_code == 1 and "row 2, column cof" in bad.stderr
    assert not (tmp_path / "out2").exists()


def test_synth_writes_a_trial_set(run, tmp_path, monkeypatch):
    import smds_cli.trials.synth as synth

    few = synth.planted_points().head(1)
    monkeypatch.setattr(synth, "planted_points", lambda: few)
    result = run("synth", tmp_path / "demo", "--rate-hz", "100", "--seed", "3")
    assert result.exit_code == 0, result.output
    assert (tmp_path / "demo" / "trials.csv").exists() and (tmp_path / "demo" / "README.md").exists()


def test_analyze_summarises_warnings_and_takes_the_new_options(run, tmp_path):
    trial_set = small_trial_set(tmp_path / "set")
    manifest = pd.read_csv(trial_set / "trials.csv")
    manifest["weight_gf"] = 310.0  # the base measures 300 gf: a weight warning on every trial
    manifest.to_csv(trial_set / "trials.csv", index=False)
    result = run("analyze", trial_set, "--out", tmp_path / "out", "--hold-s", "0.3")
    assert result.exit_code == 0, result.output
    assert "warning: 5 trial(s), first w300_mu0.55_E01_r1: weight: the base measured" in result.stderr
    strict = run("analyze", trial_set, "--out", tmp_path / "out", "--weight-tolerance", "0.01")
    assert strict.exit_code == 1 and "no trial could be analysed" in strict.stderr
    assert "1% or more short of the nominal weight 310 gf" in strict.stderr
    manifest["weight_gf"], manifest["cof"] = 300.0, 1e-300
    manifest.to_csv(trial_set / "trials.csv", index=False)
    implausible = run("analyze", trial_set, "--out", tmp_path / "out", "--format", "csv")
    assert implausible.exit_code == 0 and "implausible: Sm = " in implausible.stderr
    assert ",insufficient," in implausible.stdout
    kept = run("analyze", trial_set, "--out", tmp_path / "out", "--format", "csv", "--keep-implausible")
    assert kept.exit_code == 0 and ",ok,5,5," in kept.stdout


def test_synth_refuses_to_overwrite_without_force(run, tmp_path, monkeypatch):
    import smds_cli.trials.synth as synth

    few = synth.planted_points().head(1)
    monkeypatch.setattr(synth, "planted_points", lambda: few)
    assert run("synth", tmp_path / "demo", "--rate-hz", "50", "--shape", "ramp").exit_code == 0
    again = run("synth", tmp_path / "demo", "--rate-hz", "50")
    assert again.exit_code == 1 and "already holds a trial set" in again.stderr and "--force" in again.stderr
    assert run("synth", tmp_path / "demo", "--rate-hz", "50", "--putdown", "--force").exit_code == 0
    assert "--putdown" in (tmp_path / "demo" / "README.md").read_text()


def test_strict_writes_nothing_when_it_fails(run, tmp_path):
    trial_set = small_trial_set(tmp_path / "set", broken=True)
    result = run("analyze", trial_set, "--out", tmp_path / "out", "--strict")
    assert result.exit_code == 1 and "--strict given; nothing written" in result.stderr
    assert not (tmp_path / "out").exists()


def test_the_trial_set_is_never_the_output_folder(run, tmp_path):
    trial_set = small_trial_set(tmp_path / "set")
    manifest = (trial_set / "trials.csv").read_bytes()
    result = run("analyze", trial_set, "--out", trial_set)
    assert result.exit_code == 1 and "is an input of the command" in result.stderr
    inside = run("analyze", trial_set, "--out", trial_set / "results")
    assert inside.exit_code == 1 and "or inside it" in inside.stderr
    assert (trial_set / "trials.csv").read_bytes() == manifest


def test_a_manifest_without_rows_is_one_line(run, tmp_path):
    (tmp_path / "set").mkdir()
    (tmp_path / "set" / "trials.csv").write_text("trial_id,subject,weight_gf,cof,repetition,file\n")
    result = run("analyze", tmp_path / "set", "--out", tmp_path / "out")
    assert result.exit_code == 1 and result.stderr.strip().endswith("lists no trials (a header and no rows)")


@pytest.mark.parametrize(("grip", "margin"), [("thumb", 60.0), ("index", 20.0), ("mean", 40.0), ("min", 20.0)])
def test_grip_names_the_digit_it_reads(run, tmp_path, grip, margin):
    # Every log's thumb reads the slip grip + 60 gf at lift-off, its index + 20 gf (formulas):
    # `--grip thumb` returning the index, or the columns swapped, passed every test before.
    trial_set = formula_set(tmp_path / "set", [(f"t{k}", f"E{k}", 300.0, 0.55, 60.0, 20.0) for k in range(3)])
    result = run("analyze", trial_set, "--out", tmp_path / "out", "--grip", grip)
    assert result.exit_code == 0, result.output
    trials = pd.read_csv(tmp_path / "out" / "trials.csv")
    assert np.allclose(trials["fn_thumb_gf"], 300.0 / 1.1 + 60.0, atol=0.3)
    assert np.allclose(trials["fn_index_gf"], 300.0 / 1.1 + 20.0, atol=0.3)
    assert np.allclose(trials["sm_gf"], margin, atol=0.3)


def test_lowest_reaches_the_optimum(run, tmp_path):
    # Planted margins 10, 14, 14, 16, 18 gf (both digits): `--lowest 2` averages the two lowest
    # distinct whole-gf margins weighted by their counts, (10 + 2 x 14) / 3 (Table 2's rule by
    # hand); the lowest 14 (all) give 72 / 5. A hard-coded 14 passed every test before.
    margins = [10.0, 14.0, 14.0, 16.0, 18.0]
    trial_set = formula_set(tmp_path / "set", [(f"t{k}", f"E{k}", 300.0, 0.55, m, m) for k, m in enumerate(margins)])
    for lowest, expected in (("2", 38.0 / 3.0), ("14", 14.4)):
        result = run("analyze", trial_set, "--out", tmp_path / "out", "--lowest", lowest, "--format", "csv")
        assert result.exit_code == 0, result.output
        assert pd.read_csv(tmp_path / "out" / "optimum.csv")["sm_gf"].iloc[0] == pytest.approx(expected, abs=1e-9)


def test_a_huge_bootstrap_is_one_line_before_any_work(run, tmp_path):
    trial_set = small_trial_set(tmp_path / "set")
    result = run("analyze", trial_set, "--out", tmp_path / "out", "--bootstrap", "1000000000")
    assert result.exit_code == 1 and not (tmp_path / "out").exists()
    assert result.stderr.strip() == (
        "error: --bootstrap must be at most 100000 resamples (1000 is usual; the interval's ends are steady "
        "long before), but got 1000000000"
    )


def test_synth_never_overwrites_a_users_readme(run, tmp_path, monkeypatch):
    import smds_cli.trials.synth as synth

    few = synth.planted_points().head(1)
    monkeypatch.setattr(synth, "planted_points", lambda: few)
    (tmp_path / "demo").mkdir()
    (tmp_path / "demo" / "README.md").write_text("my notes\n")
    result = run("synth", tmp_path / "demo", "--rate-hz", "50", "--force")
    assert result.exit_code == 1 and "was not written by smds synth" in result.stderr
    assert (tmp_path / "demo" / "README.md").read_text() == "my notes\n"
    nan = run("synth", tmp_path / "other", "--noise-gf", "nan")
    assert nan.exit_code == 1 and "noise_gf must be a number from 0 to 1000 gf, but got nan" in nan.stderr
    assert not (tmp_path / "other").exists()


RIG_TRIALS = [(f"t{k}", f"E{k}", 300.0, 0.55, 20.0 + 3 * k, 14.0 + 2 * k) for k in range(4)]


@pytest.mark.parametrize("liftoff", ["position", "load"])
def test_an_instrumented_rig_goes_through_analyze_as_the_base_cell_rig(run, tmp_path, liftoff):
    """The same formula trials recorded by a base cell and by an instrumented object (columns
    FZ1, FZ2, FX1, FX2, Pz1 in N and cm, time in ms, a rig.json): the same margins (truth: the
    planted mean margin, (thumb + index) / 2) and the lift-off's source named in trials.csv."""
    base = formula_set(tmp_path / "base", RIG_TRIALS)
    instrumented = instrumented_set(tmp_path / "rig", RIG_TRIALS, liftoff)
    tables = {}
    for name, folder in (("base", base), ("rig", instrumented)):
        result = run("analyze", folder, "--out", tmp_path / f"out-{name}")
        assert result.exit_code == 0, result.output
        tables[name] = pd.read_csv(tmp_path / f"out-{name}" / "trials.csv")
    planted = [(thumb + index) / 2 for *_, thumb, index in RIG_TRIALS]
    assert tables["base"]["liftoff_source"].tolist() == ["base"] * 4
    assert tables["rig"]["liftoff_source"].tolist() == [liftoff] * 4
    for table in tables.values():
        assert table["status"].tolist() == ["ok"] * 4
        assert table["sm_gf"].to_numpy() == pytest.approx(planted, abs=0.3)
    figure = run("plot", "trial", "--trials", instrumented, "--out", tmp_path / "trial.png")
    assert figure.exit_code == 0, figure.output
    assert (tmp_path / "trial.png").stat().st_size > 0


def test_units_n_writes_every_force_in_newtons(run, tmp_path):
    """--units N: trials.csv and optimum.csv name their forces _N and hold gf / 101.9716 (1 N =
    1000 / 9.80665 gf); Sm% has no unit and is unchanged."""
    folder = instrumented_set(tmp_path / "rig", RIG_TRIALS)
    grams = run("analyze", folder, "--out", tmp_path / "gf", "--format", "csv")
    newtons = run("analyze", folder, "--out", tmp_path / "N", "--units", "N", "--format", "csv")
    assert grams.exit_code == 0 and newtons.exit_code == 0, newtons.output
    for name in ("trials.csv", "optimum.csv"):
        in_gf, in_n = pd.read_csv(tmp_path / "gf" / name), pd.read_csv(tmp_path / "N" / name)
        assert "sm_N" in in_n.columns and "sm_gf" not in in_n.columns
        assert in_n["sm_N"].to_numpy() == pytest.approx(in_gf["sm_gf"].to_numpy() * 9.80665 / 1000.0, rel=1e-6)
        assert in_n["sm_pct"].to_numpy() == pytest.approx(in_gf["sm_pct"].to_numpy())
    assert "sm_N" in newtons.stdout.splitlines()[0]
    shown = run("analyze", folder, "--out", tmp_path / "N2", "--units", "N")
    assert "Sm (N)" in shown.stdout and "2.942 N" in shown.stdout
