"""The writer: targets appear whole or not at all, a command's outputs move together, modes follow
the umask, inputs are never overwritten."""

import os
import stat
from pathlib import Path

import pytest

from smds_cli.errors import OutputError
from smds_cli.files import (
    atomic_path,
    check_output_file,
    output_folder,
    write_text_atomic,
    write_texts_together,
)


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


@pytest.fixture
def umask_022():
    previous = os.umask(0o022)
    yield
    os.umask(previous)


def test_files_and_folders_take_their_mode_from_the_umask(tmp_path, umask_022):
    single = write_text_atomic(tmp_path / "one.txt", "x\n")
    with output_folder(tmp_path / "out") as staging:
        (staging / "sub").mkdir()
        (staging / "sub" / "two.csv").write_text("y\n")
        (staging / "three.md").write_text("z\n")
    assert stat.S_IMODE(single.stat().st_mode) == 0o644
    for path in (tmp_path / "out" / "sub" / "two.csv", tmp_path / "out" / "three.md"):
        assert stat.S_IMODE(path.stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "out").stat().st_mode) == 0o755
    assert stat.S_IMODE((tmp_path / "out" / "sub").stat().st_mode) == 0o755


def test_a_folder_of_outputs_moves_together_or_not_at_all(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "a.csv").write_text("old a\n")
    (out / "b.csv").write_text("old b\n")
    (out / "mine.txt").write_text("kept\n")
    with pytest.raises(KeyboardInterrupt), output_folder(out) as staging:
        (staging / "a.csv").write_text("new a\n")
        raise KeyboardInterrupt  # Ctrl-C after the first of two files
    assert (out / "a.csv").read_text() == "old a\n" and (out / "b.csv").read_text() == "old b\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no staging folder left
    with output_folder(out) as staging:
        (staging / "a.csv").write_text("new a\n")
        (staging / "b.csv").write_text("new b\n")
    assert [(out / n).read_text() for n in ("a.csv", "b.csv", "mine.txt")] == ["new a\n", "new b\n", "kept\n"]


def test_errors_name_the_target_not_the_temporary(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(OutputError, match=r"file/out.txt|it is a file") as error:
        write_text_atomic(blocker / "out.txt", "x")
    assert ".tmp" not in str(error.value)
    with pytest.raises(OutputError, match="it is a folder"):
        write_text_atomic(tmp_path, "x")


def test_temporaries_left_by_a_killed_run_are_removed(tmp_path):
    (tmp_path / ".report.md.abc123.tmp").write_text("left by kill -9")
    (tmp_path / ".other.md.abc123.tmp").write_text("not ours")
    write_text_atomic(tmp_path / "report.md", "x\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == [".other.md.abc123.tmp", "report.md"]


def test_inputs_are_never_overwritten(tmp_path):
    source = tmp_path / "set"
    source.mkdir()
    (source / "trials.csv").write_text("manifest\n")
    with pytest.raises(OutputError, match="input of the command"):
        write_text_atomic(source / "trials.csv", "results", protected=[source / "trials.csv"])
    with pytest.raises(OutputError, match="input of the command"), output_folder(source, protected=[source]):
        pass
    with pytest.raises(OutputError, match="input of the command"):
        with output_folder(tmp_path, protected=[source / "trials.csv"]) as staging:
            (staging / "set").mkdir()
            (staging / "set" / "trials.csv").write_text("results")
    assert (source / "trials.csv").read_text() == "manifest\n"


def test_files_written_together_are_all_new_or_all_old(tmp_path, monkeypatch):
    first, second = tmp_path / "a.md", tmp_path / "b.csv"
    first.write_text("old a")
    second.write_text("old b")
    assert write_texts_together([(first, "new a"), (second, "new b")]) == [first, second]
    assert (first.read_text(), second.read_text()) == ("new a", "new b")

    def failing_write(self, *args, **kwargs):  # the second temporary cannot be written
        if self.name.startswith(".b.csv."):
            raise OSError(28, "No space left on device")
        return original(self, *args, **kwargs)

    original = Path.write_text
    monkeypatch.setattr(Path, "write_text", failing_write)
    with pytest.raises(OutputError, match="b.csv: cannot write"):
        write_texts_together([(first, "newer a"), (second, "newer b")])
    assert (first.read_text(), second.read_text()) == ("new a", "new b")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.md", "b.csv"]  # no temporary left


def test_an_output_file_is_checked_before_the_work(tmp_path):
    (tmp_path / "afile").write_text("")
    with pytest.raises(OutputError, match=r"--episodes-out .*afile/e.csv: .*afile is not a folder"):
        check_output_file(tmp_path / "afile" / "e.csv", option="--episodes-out")
    with pytest.raises(OutputError, match="is a folder"):
        check_output_file(tmp_path)
    with pytest.raises(OutputError):
        check_output_file(tmp_path / "in.csv", [tmp_path / "in.csv"])
    assert check_output_file(tmp_path / "new" / "deeper" / "e.csv") == tmp_path / "new" / "deeper" / "e.csv"
