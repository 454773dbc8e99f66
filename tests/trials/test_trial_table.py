"""Reading back the trials.csv that smds analyze writes: every bad cell named by row and column
(the tables are built in the test, a tidy 3-point trial set written by hand)."""

import re

import pandas as pd
import pytest

from smds_cli.errors import InputDataError
from smds_cli.trials.trial_table import read_trial_table, validate_trial_table


def hand_trials() -> pd.DataFrame:
    """Two subjects x two repetitions at three points, all ok."""
    rows = [
        (f"t{k}", f"E{s}", weight, cof, r, "ok", 40.0 + k)
        for k, (weight, cof, s, r) in enumerate(
            (w, c, s, r) for w, c in ((300.0, 0.75), (300.0, 0.55), (500.0, 0.75)) for s in (1, 2) for r in (1, 2)
        )
    ]
    return pd.DataFrame(rows, columns=["trial_id", "subject", "weight_gf", "cof", "repetition", "status", "sm_gf"])


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda t: t.drop(columns="subject"), "missing column(s) subject"),
        (lambda t: t.assign(status="saturated"), "no trial has status ok"),
        (
            lambda t: t.assign(weight_gf=t["weight_gf"].where(t.index != 3, -300)),
            "row 5, column weight_gf: expected a positive number, but got -300",
        ),
        (
            lambda t: t.assign(cof=t["cof"].astype(object).where(t.index != 0, "slippery")),
            "row 2, column cof: expected a positive number, but got 'slippery'",
        ),
        (
            lambda t: t.assign(sm_gf=t["sm_gf"].where(t.index != 1)),
            "row 3, column sm_gf: expected a finite number (an ok trial's margin), but got an empty cell",
        ),
        (
            lambda t: t.assign(subject=t["subject"].where(t.index != 2)),
            "row 4, column subject: an ok trial needs a subject",
        ),
    ],
)
def test_bad_trial_tables_name_the_row(change, message):
    with pytest.raises(InputDataError, match=re.escape(message)):
        validate_trial_table(change(hand_trials()), "t.csv")


def test_a_trials_file_is_read_with_the_table_reader(tmp_path):
    path = tmp_path / "trials.csv"
    path.write_text("# made by hand\n" + hand_trials().to_csv(index=False))
    read = read_trial_table(path)
    assert read.source == str(path) and len(read.ok) == 12 and read.trials["subject"].iloc[0] == "E1"
    with pytest.raises(InputDataError, match="no such file"):
        read_trial_table(tmp_path / "absent.csv")
