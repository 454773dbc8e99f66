"""smds import way-eeg-gal: series files to a trial set that smds analyze reads as any other."""

import pandas as pd

from tests.trials.test_way_eeg_gal import COF, PLANTED, lift_window, window_lift, write_series


def test_import_then_analyze(run, tmp_path):
    lifts = [window_lift(weight, COF[surface], margin, 0.05 * k) for k, (weight, surface, margin) in enumerate(PLANTED)]
    path = tmp_path / "WS_P1_S1.mat"
    write_series(path, [lift_window(lift, surface, k) for k, (lift, (_, surface, _)) in enumerate(zip(lifts, PLANTED))])
    imported = run(
        "import", "way-eeg-gal", path, "--out", tmp_path / "set", "--cof", "sandpaper=1.0,suede=0.7,silk=0.35"
    )
    assert imported.exit_code == 0, imported.output
    assert "wrote a trial set of 4 lift(s)" in imported.stderr
    assert (tmp_path / "set" / "rig.json").exists()
    analysed = run("analyze", tmp_path / "set", "--out", tmp_path / "out", "--units", "N")
    assert analysed.exit_code == 0, analysed.output
    trials = pd.read_csv(tmp_path / "out" / "trials.csv")
    assert trials["status"].tolist() == ["ok"] * 4 and "sm_N" in trials.columns


def test_a_bad_cof_option_is_one_line(run, tmp_path):
    path = tmp_path / "WS_P1_S1.mat"
    path.write_bytes(b"")
    bad = run("import", "way-eeg-gal", path, "--out", tmp_path / "set", "--cof", "sandpaper:1")
    assert (
        bad.exit_code == 1
        and bad.stderr.strip() == "error: --cof: expected surface=number pairs, but got 'sandpaper:1'"
    )
    assert not (tmp_path / "set").exists()
