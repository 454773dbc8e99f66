"""Rig descriptions: what a rig file declares, and one line naming the key for each bad one."""

import json

import numpy as np
import pytest

from smds_cli.errors import TrialRejected, TrialSetError
from smds_cli.trials.logs import read_log
from smds_cli.trials.rig import GF_PER_NEWTON, PAPER_RIG, read_rig, rig_from_dict, trial_set_rig
from tests.demo_sets import INSTRUMENTED_RIG

# The demo sets' instrumented rig (tests/demo_sets.py), its time column named "t" here.
INSTRUMENTED = {"format": "smds-rig", **INSTRUMENTED_RIG, "name": "two plates and a height sensor",
                "time": {"column": "t", "units": "ms"}}  # fmt: skip


def with_channel(number: int, **changes) -> dict:
    rig = json.loads(json.dumps(INSTRUMENTED))
    rig["channels"][number].update(changes)
    return rig


def test_an_instrumented_rig_reads_any_column_names_with_sign_and_units(tmp_path):
    # Truth: the values written, negated where the sign says so, times 101.9716 gf per N (1 N =
    # 1 / 9.80665 kgf), cm to m, ms to s, and the two plates' loads summed by hand.
    rig = rig_from_dict(INSTRUMENTED)
    assert rig.liftoff == "position" and rig.has("load") and not rig.has("base")
    path = tmp_path / "log.csv"
    path.write_text("note,Pz1,FX2,FX1,FZ2,FZ1,t\nx,2.5,1.0,0.5,-3.0,-2.0,0\ny,2.5,1.5,0.25,-3.5,-2.5,2\n")
    log = read_log(path, rig)
    assert log.time_s.tolist() == [0.0, 0.002]
    assert log.grip_index_gf == pytest.approx(np.array([2.0, 2.5]) * GF_PER_NEWTON)
    assert log.grip_thumb_gf == pytest.approx(np.array([3.0, 3.5]) * GF_PER_NEWTON)
    assert log.load_gf == pytest.approx(np.array([1.5, 1.75]) * GF_PER_NEWTON)
    assert log.position_m == pytest.approx([0.025, 0.025])
    assert log.base_gf is None
    assert GF_PER_NEWTON == pytest.approx(1000.0 / 9.80665, rel=1e-6)


def test_a_set_without_a_rig_file_is_the_papers_layout(tmp_path):
    assert trial_set_rig(tmp_path) is PAPER_RIG
    (tmp_path / "rig.json").write_text(json.dumps(INSTRUMENTED))
    assert trial_set_rig(tmp_path).name == "two plates and a height sensor"


@pytest.mark.parametrize(
    ("rig", "message"),
    [
        pytest.param(with_channel(0, kind="torque"), "channels[0].kind: expected one of", id="unknown-kind"),
        pytest.param(with_channel(4, units="N"), "channels[4].units: expected a length", id="force-units-on-position"),
        pytest.param(with_channel(2, units="cm"), "channels[2].units: expected a force", id="length-units-on-load"),
        pytest.param(with_channel(0, sign=2), "channels[0].sign: expected 1 or -1", id="bad-sign"),
        pytest.param(with_channel(0, colour="red"), "channels[0].colour: unknown key", id="unknown-channel-key"),
        pytest.param(with_channel(1, digit="index"), "channels[1]: a second grip index channel", id="digit-twice"),
        pytest.param(
            with_channel(1, column="FZ1"), "channels[1].column: 'FZ1' is channels[0].column", id="column-twice"
        ),
        pytest.param({**INSTRUMENTED, "liftoff": "base"}, "liftoff: 'base' needs a base channel", id="liftoff-absent"),
        pytest.param({**INSTRUMENTED, "colour": 1}, "colour: unknown key", id="unknown-top-key"),
        pytest.param({**INSTRUMENTED, "channels": []}, "channels: expected a list of channels", id="no-channels"),
        pytest.param(
            {**INSTRUMENTED, "channels": INSTRUMENTED["channels"][1:]},
            "channels: expected a grip channel for the thumb and one for the index",
            id="one-grip",
        ),
    ],
)
def test_a_bad_rig_is_one_line_naming_its_key(tmp_path, rig, message):
    path = tmp_path / "rig.json"
    path.write_text(json.dumps(rig))
    with pytest.raises(TrialSetError) as error:
        read_rig(path)
    text = str(error.value)
    assert message in text and "\n" not in text and str(path) in text


def test_a_key_given_twice_and_a_nan_are_refused(tmp_path):
    path = tmp_path / "rig.json"
    path.write_text('{"name": "a", "name": "b", "channels": []}')
    with pytest.raises(TrialSetError, match="name: given twice"):
        read_rig(path)
    path.write_text('{"channels": [{"kind": "grip", "digit": "both", "column": "g", "units": "N", "sign": NaN}]}')
    with pytest.raises(TrialSetError, match="not a JSON rig description"):
        read_rig(path)


def test_a_column_the_rig_declares_and_the_log_lacks_names_the_key(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t,FZ1,FZ2,FX1,FX2\n0,1,1,1,1\n")
    with pytest.raises(TrialRejected) as rejected:
        read_log(path, rig_from_dict(INSTRUMENTED, "rig.json"))
    assert rejected.value.status == "bad_columns"
    assert "no column 'Pz1' (rig.json: channels[4].column" in rejected.value.reason
