"""The synthetic trial set: deterministic, labelled synthetic, planted from the paper's tables."""

import filecmp
import re

import numpy as np
import pandas as pd
import pytest

from smds_cli.datasets import dataset_path
from smds_cli.errors import InputDataError
from smds_cli.trials.margins import lowest_weighted_average
from smds_cli.trials.synth import SynthSettings, planted_points, synthesize, table1_matrix
from smds_cli.trials.traces import grip_lift_trace


def test_planted_points():
    points = planted_points()
    assert len(points) == 20 and (points["paper_status"] == "OL").sum() == 5
    table1 = points[(points["weight_gf"] == 300) & (points["cof"] == 0.55)].iloc[0]
    assert table1["factor"] == 1.0 and table1["planted_optimum_gf"] == pytest.approx(45.68, abs=0.01)
    for point in points[points["paper_status"] == "ok"].itertuples():
        average = lowest_weighted_average(np.round(table1_matrix() * point.factor)).average_gf
        assert abs(average - point.planted_optimum_gf) < 0.5


def test_same_seed_same_files(tmp_path, monkeypatch):
    import smds_cli.trials.synth as synth

    few = planted_points().head(1)
    monkeypatch.setattr(synth, "planted_points", lambda: few)
    first = synthesize(tmp_path / "a", SynthSettings(seed=4, rate_hz=100))
    second = synthesize(tmp_path / "b", SynthSettings(seed=4, rate_hz=100))
    files = sorted(p.relative_to(first) for p in first.rglob("*.csv"))
    assert len(files) == 71
    assert all(filecmp.cmp(first / f, second / f, shallow=False) for f in files)
    assert (first / "logs/w300_mu0.75/E01_r1.csv").read_text().startswith("# synthetic data")


def test_shipped_demo_is_labelled_and_small():
    demo = dataset_path("demo")
    assert "NOT measured" in (demo / "README.md").read_text()
    manifest = pd.read_csv(demo / "trials.csv", comment="#")
    assert len(manifest) == 1400 and (demo / "trials.csv").read_text().startswith("# synthetic data")
    assert sum(p.stat().st_size for p in demo.rglob("*")) < 15e6
    assert "--rate-hz 100 --noise-gf 0.02 --putdown" in (demo / "README.md").read_text()


def test_refuses_to_overwrite_a_trial_set_without_force(tmp_path, monkeypatch):
    import smds_cli.trials.synth as synth

    monkeypatch.setattr(synth, "planted_points", lambda: planted_points().head(1))
    synthesize(tmp_path, SynthSettings(rate_hz=50))
    with pytest.raises(InputDataError, match="already holds a trial set"):
        synthesize(tmp_path, SynthSettings(rate_hz=50))
    synthesize(tmp_path, SynthSettings(rate_hz=50, seed=2), force=True)


@pytest.mark.parametrize("shape", ["bell", "ramp"])
def test_traces_lift_off_with_the_planted_grip_while_the_load_still_rises(shape):
    # The generator's own bookkeeping: at its lift-off the base reaches the in-air level, both
    # digits read the planted F_nm, and (bell) the load was still rising; a put-down follows.
    rng = np.random.default_rng(3)
    for _ in range(10):
        time_s, channels, times = grip_lift_trace(rng, 500.0, 0.28, 1000.0, 2000.0, shape=shape, putdown=True)
        at = np.searchsorted(time_s, times.liftoff_s)
        assert channels["base_gf"][at] == pytest.approx(0.0, abs=1e-9) and channels["base_gf"][at - 2] > 0.0
        for digit in ("grip_thumb_gf", "grip_index_gf"):
            assert np.interp(times.liftoff_s, time_s, channels[digit]) == pytest.approx(1000.0, abs=3.0)
        assert channels["base_gf"][-1] == pytest.approx(500.0)  # put back down
        if shape == "bell":
            rate_gfs = (channels["base_gf"][at - 3] - channels["base_gf"][at - 2]) * 2000.0
            mean_rate_gfs = 500.0 / (times.liftoff_s - times.load_start_s)
            assert rate_gfs > 0.25 * mean_rate_gfs  # the load still rises at lift-off
        assert times.contact_s < times.load_start_s < times.liftoff_s < times.end_s


@pytest.mark.parametrize(
    ("settings", "message"),
    [
        ({"noise_gf": float("nan")}, "noise_gf must be a number from 0 to 1000 gf, but got nan"),
        ({"noise_gf": float("inf")}, "noise_gf must be a number from 0 to 1000 gf, but got inf"),
        ({"max_offset_gf": float("nan")}, "max_offset_gf must be a number from 0 to 1000 gf, but got nan"),
        ({"noise_gf": -1.0}, "noise_gf must be a number from 0 to 1000 gf, but got -1.0"),
        ({"rate_hz": float("nan")}, "rate_hz must be between 10 and 100000, but got nan"),
        ({"hold_s": float("nan")}, "hold_s must be positive and finite, but got nan"),
    ],
)
def test_settings_that_would_write_nan_logs_are_refused(settings, message):
    # `synth --noise-gf nan` wrote 1,400 logs of NaN (nan < 0 is False); now one line, no file.
    with pytest.raises(InputDataError, match=re.escape(message)):
        SynthSettings(**settings)


@pytest.fixture
def one_point(monkeypatch):
    import smds_cli.trials.synth as synth

    monkeypatch.setattr(synth, "planted_points", lambda: planted_points().head(1))


def test_only_synths_own_files_are_written(tmp_path, one_point):
    # A user's README.md (or notes beside it) in the folder is never overwritten, even with
    # --force; a trial set synth did not write is not replaced either; synth's own set is.
    folder = tmp_path / "set"
    folder.mkdir()
    (folder / "README.md").write_text("my notes\n")
    with pytest.raises(InputDataError, match=r"README.md: already exists and was not written by smds synth"):
        synthesize(folder, SynthSettings(rate_hz=50), force=True)
    assert (folder / "README.md").read_text() == "my notes\n" and sorted(p.name for p in folder.iterdir()) == [
        "README.md"
    ]
    (folder / "README.md").unlink()
    (folder / "notes.txt").write_text("kept\n")
    synthesize(folder, SynthSettings(rate_hz=50))
    synthesize(folder, SynthSettings(rate_hz=50, seed=2), force=True)  # its own files: replaced
    assert (folder / "notes.txt").read_text() == "kept\n" and "seed 2" in (folder / "trials.csv").read_text()
    measured = tmp_path / "measured"
    measured.mkdir()
    (measured / "trials.csv").write_text("trial_id,subject,weight_gf,cof,repetition,file\n")
    with pytest.raises(InputDataError, match=r"trials.csv: already exists and was not written by smds synth"):
        synthesize(measured, SynthSettings(rate_hz=50), force=True)


def test_an_interrupted_run_leaves_the_old_set_whole(tmp_path, one_point):
    # `synth --force` stopped by SIGTERM after 30 logs left 30 new logs beside the old manifest;
    # the set is staged and moved into place together, so the old set stays as it was. (The CLI
    # turns SIGTERM into the same unwinding as the KeyboardInterrupt raised here.)
    folder = tmp_path / "set"
    synthesize(folder, SynthSettings(rate_hz=50, seed=1))
    before = {p: p.read_bytes() for p in folder.rglob("*") if p.is_file()}

    def stop(done: int, total: int) -> None:
        if done == 30:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        synthesize(folder, SynthSettings(rate_hz=50, seed=2), progress=stop, force=True)
    assert {p: p.read_bytes() for p in folder.rglob("*") if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["set"]  # no staging folder left behind
