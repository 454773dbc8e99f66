"""Atomic writes: the target appears whole or not at all."""

import pytest

from smds_cli.files import atomic_path, write_text_atomic


def test_write_replaces_whole(tmp_path):
    target = write_text_atomic(tmp_path / "a" / "out.txt", "one\n")
    assert target.read_text() == "one\n"


def test_failure_leaves_nothing(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    with pytest.raises(RuntimeError), atomic_path(target) as temporary:
        temporary.write_text("half")
        raise RuntimeError("interrupted")
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.csv"]
