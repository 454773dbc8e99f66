"""The writer: targets appear whole or not at all, a command's outputs move together, modes follow
the umask, inputs are never overwritten."""

import os
import stat
import subprocess
import sys
import threading
from pathlib import Path

import pytest

from smds_cli.errors import OutputError
from smds_cli.files import (
    atomic_path,
    check_output_file,
    check_output_folder,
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


# --- issue 17: smds's own files are never a target; links and FIFOs are refused ----------------

REPO = Path(__file__).resolve().parents[1]
SHIPPED_SMDS = REPO / "datasets" / "paper" / "smds.json"
DEMO_MANIFEST = REPO / "datasets" / "demo" / "trials.csv"


@pytest.fixture
def shipped_files_kept():
    """The shipped files these tests aim at, restored should a test find them writable (so a
    failing test cannot damage the checkout), and checked unchanged afterwards."""
    kept = {path: path.read_bytes() for path in (SHIPPED_SMDS, DEMO_MANIFEST)}
    yield
    changed = [path for path, data in kept.items() if path.read_bytes() != data]
    for path, data in kept.items():
        path.write_bytes(data)
    assert not changed, f"shipped files were overwritten: {changed}"


def _ways_into_the_shipped_data(tmp_path, monkeypatch):
    """The shipped paper SMDS named absolutely, relatively, through '..' and through a link."""
    monkeypatch.chdir(REPO)
    (tmp_path / "link").symlink_to(SHIPPED_SMDS.parent, target_is_directory=True)
    return [
        SHIPPED_SMDS,
        Path("datasets/paper/smds.json"),
        tmp_path / ".." / Path(*[".."] * len(tmp_path.parts)) / SHIPPED_SMDS.relative_to("/"),
        tmp_path / "link" / "smds.json",
    ]


def test_no_path_into_the_shipped_data_is_ever_a_target(tmp_path, monkeypatch, shipped_files_kept):
    # The issue: `build-fis ... --out datasets/paper/smds.json` replaced the shipped paper SMDS.
    for target in _ways_into_the_shipped_data(tmp_path, monkeypatch):
        with pytest.raises(OutputError, match="shipped data .* never written"):
            write_text_atomic(target, "{}")
        with pytest.raises(OutputError, match="shipped data"):
            check_output_file(target)
        with pytest.raises(OutputError, match="shipped data"):
            write_texts_together([(tmp_path / "fine.txt", "x"), (target, "{}")])
    assert not (tmp_path / "fine.txt").exists()  # checked before anything is written


def test_no_output_folder_lands_in_the_shipped_data_or_the_package(tmp_path, monkeypatch, shipped_files_kept):
    # The issue: `analyze SET --out datasets/demo` replaced the demo's manifest.
    monkeypatch.chdir(REPO)
    (tmp_path / "demo").symlink_to(DEMO_MANIFEST.parent, target_is_directory=True)
    for folder in (Path("datasets/demo"), tmp_path / "demo", Path("smds_cli") / "fuzzy", Path("datasets")):
        with pytest.raises(OutputError, match="(shipped data|installed package) .* never written"):
            with output_folder(folder) as staging:
                (staging / "trials.csv").write_text("results\n")
        with pytest.raises(OutputError, match="never written"):
            check_output_folder(folder)
    with pytest.raises(OutputError, match="installed package"):
        write_text_atomic(REPO / "smds_cli" / "new_module.py", "")
    assert not (REPO / "smds_cli" / "new_module.py").exists()


def test_a_symbolic_link_or_a_fifo_is_never_replaced(tmp_path):
    real = tmp_path / "real.txt"
    real.write_text("mine\n")
    link = tmp_path / "link.txt"
    link.symlink_to(real)
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    with pytest.raises(OutputError, match="link.txt: is a symbolic link"):
        write_text_atomic(link, "new\n")
    with pytest.raises(OutputError, match="fifo: expected a regular file or a new name, but it is a FIFO"):
        write_text_atomic(fifo, "new\n")
    with pytest.raises(OutputError, match="fifo: expected a folder for the outputs, but it is a FIFO"):
        check_output_folder(fifo)
    with pytest.raises(OutputError, match="is a symbolic link"):
        check_output_file(link)
    assert link.is_symlink() and real.read_text() == "mine\n" and stat.S_ISFIFO(fifo.stat().st_mode)


def test_an_output_folder_never_replaces_a_link_inside_it(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (tmp_path / "elsewhere").mkdir()
    (out / "a.csv").symlink_to(tmp_path / "elsewhere" / "kept.csv")
    (out / "figures").symlink_to(tmp_path / "elsewhere", target_is_directory=True)
    for name in ("a.csv", "figures/b.png"):
        with pytest.raises(OutputError, match="symbolic link"):
            with output_folder(out) as staging:
                (staging / "z.csv").write_text("new\n")
                (staging / name).parent.mkdir(exist_ok=True)
                (staging / name).write_text("new\n")
    assert (out / "a.csv").is_symlink() and not (out / "z.csv").exists()  # nothing moved
    assert list((tmp_path / "elsewhere").iterdir()) == []


# --- issue 17: temporaries belong to their process ---------------------------------------------


def _pid_of_ended_process() -> int:
    done = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    return int(done.stdout)


def test_a_live_run_s_temporaries_are_never_removed(tmp_path):
    # The issue: two `reproduce` runs into one --out deleted each other's live staging folder.
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        live = tmp_path / f".report.md.p{other.pid}.abcd1234.tmp"
        live_folder = tmp_path / f".paper.p{other.pid}.abcd1234.tmp"
        dead = tmp_path / f".report.md.p{_pid_of_ended_process()}.efgh5678.tmp"
        legacy = tmp_path / ".report.md.ijkl9012.tmp"  # an earlier version's, from a killed run
        for path in (live, dead, legacy):
            path.write_text("temporary")
        live_folder.mkdir()
        (live_folder / "report.md").write_text("staged")
        write_text_atomic(tmp_path / "report.md", "x\n")
        with output_folder(tmp_path / "paper") as staging:
            (staging / "t.csv").write_text("y\n")
        assert live.exists() and (live_folder / "report.md").exists()
        assert not dead.exists() and not legacy.exists()
    finally:
        other.kill()
        other.wait()


def test_two_runs_into_one_folder_leave_one_whole_run(tmp_path):
    # Both stage at once (the barrier), so without ownership the second deletes the first's
    # staging folder; both must succeed, and the folder then holds one run's files only.
    out = tmp_path / "out"
    names = [f"t{k}.csv" for k in range(5)]
    entered = threading.Barrier(2, timeout=20)
    errors = []

    def run(label: str) -> None:
        try:
            with output_folder(out) as staging:
                entered.wait()
                for name in names:
                    (staging / name).write_text(label)
                entered.wait()
        except Exception as error:  # noqa: BLE001 - reported by the assertion below
            errors.append(error)

    threads = [threading.Thread(target=run, args=(label,)) for label in "AB"]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(30)
    assert errors == []
    assert len({(out / name).read_text() for name in names}) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_moves_into_one_folder_take_turns(tmp_path, monkeypatch):
    # Run A is moving its files (after its first rename it gives B a second to cut in); B's move
    # waits for A's to end, so every file ends up B's. Without the folder lock B moves in
    # between and the folder holds a mix.
    import smds_cli.files as files

    out = tmp_path / "out"
    names = [f"t{k}.csv" for k in range(4)]
    a_moving, b_done = threading.Event(), threading.Event()
    real_replace = os.replace

    def replace(source, destination):
        real_replace(source, destination)
        if threading.current_thread().name == "A" and not a_moving.is_set():
            a_moving.set()
            b_done.wait(1.0)

    monkeypatch.setattr(files.os, "replace", replace)
    errors = []

    def run(label: str) -> None:
        try:
            with output_folder(out) as staging:
                for name in names:
                    (staging / name).write_text(label)
                if label == "B":
                    a_moving.wait(20)
        except Exception as error:  # noqa: BLE001 - reported by the assertion below
            errors.append(error)
        if label == "B":
            b_done.set()

    threads = [threading.Thread(target=run, args=(label,), name=label) for label in "AB"]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(30)
    assert errors == [] and [(out / name).read_text() for name in names] == ["B"] * len(names)


def test_a_failure_inside_an_output_folder_names_the_target_not_the_staging(tmp_path, monkeypatch):
    def full_disk(self, *args, **kwargs):
        raise OSError(28, "No space left on device")

    out = tmp_path / "reports"
    with pytest.raises(OutputError) as error:
        with output_folder(out) as staging:
            monkeypatch.setattr(Path, "write_text", full_disk)
            write_text_atomic(staging / "report.md", "x")
    assert str(error.value) == f"{out / 'report.md'}: cannot write (No space left on device)"


# --- issue 17's fuzzing campaign: hostile targets -------------------------------------------------

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

SCENE = ["file", "folder", "link_to_file", "link_to_folder", "dangling_link", "fifo", "link_into_shipped_data"]
PARTS = st.sampled_from([*SCENE, "new", "new.txt", "..", ".", "a" * 300, "odd\nname", "é ü", "-", ".hidden"])


def _scene(root: Path) -> None:
    (root / "file").write_text("a user's file\n")
    (root / "folder").mkdir()
    (root / "folder" / "inside.txt").write_text("inside\n")
    (root / "link_to_file").symlink_to(root / "file")
    (root / "link_to_folder").symlink_to(root / "folder", target_is_directory=True)
    (root / "dangling_link").symlink_to(root / "nowhere")
    os.mkfifo(root / "fifo")
    (root / "link_into_shipped_data").symlink_to(SHIPPED_SMDS.parent, target_is_directory=True)


def _scene_intact(root: Path, written: Path | None) -> None:
    """Every part of the scene as made, but the one file the write replaced (a regular file)."""
    for name in ("link_to_file", "link_to_folder", "dangling_link", "link_into_shipped_data"):
        assert (root / name).is_symlink(), name
    assert stat.S_ISFIFO((root / "fifo").lstat().st_mode)
    kept = {root / "file": "a user's file\n", root / "folder" / "inside.txt": "inside\n"}
    for path, text in kept.items():
        if written is None or path.resolve() != written.resolve():
            assert path.read_text() == text, path
    leftovers = [p for p in root.rglob("*.tmp") if not p.is_symlink()]
    assert leftovers == [], leftovers


@settings(max_examples=200, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(st.lists(PARTS, min_size=1, max_size=3), st.sampled_from(["file", "files together", "folder", "check"]))
def test_hostile_targets_are_written_whole_or_refused_in_one_line(tmp_path_factory, shipped_files_kept, parts, how):
    root = tmp_path_factory.mktemp("scene")
    _scene(root)
    target = root.joinpath(*parts)
    written = None
    try:
        if how == "file":
            written = write_text_atomic(target, "new\n")
        elif how == "files together":
            written = write_texts_together([(target, "new\n"), (root / "second.txt", "two\n")])[0]
        elif how == "folder":
            with output_folder(target) as staging:
                (staging / "t.csv").write_text("new\n")
            written = target / "t.csv"
        else:
            check_output_file(target)
    except OutputError as error:
        assert "\n" not in str(error).replace("odd\nname", "") and ".tmp" not in str(error), str(error)
        written = None
    if written is not None:
        assert written.is_file() and not written.is_symlink() and written.read_text() == "new\n"
    _scene_intact(root, written)


@pytest.mark.parametrize(
    ("parts", "message"),
    [
        (
            ("new", "..", "link_to_file"),
            "is a symbolic link",
        ),  # "new" made only on writing: then ".." leads to the link
        (("a" * 300, "..", "file"), "File name too long"),  # was an OSError from a check
        (("a" * 300,), "File name too long"),
    ],
    ids=["a link behind a folder not yet made", "a name too long before '..'", "a name too long"],
)
def test_targets_the_campaign_found(tmp_path, parts, message):
    _scene(tmp_path)
    target = tmp_path.joinpath(*parts)
    for write in (lambda: write_text_atomic(target, "new\n"), lambda: check_output_file(target)):
        with pytest.raises(OutputError, match=message):
            write()
    _scene_intact(tmp_path, None)
