"""Files out: the one writer (whole files or nothing, a command's files together, modes from the
umask, inputs and smds's own files never overwritten) and the one CSV layout smds writes (users'
tables are read by :mod:`smds_cli.user_tables`).

Every output goes to a hidden temporary file beside its target and is renamed onto it only when
complete; a command with several outputs stages them in a hidden folder and moves them into
place together, with interrupts held off while they move, so an interrupted run leaves the old
outputs or the new ones, never a mix. Temporaries are removed on failure and on Ctrl-C (the CLI
turns SIGTERM into the same unwinding).

Each temporary belongs to its process: its name holds the process id (``.NAME.pPID.XXXX.tmp``),
and the next write of the same target removes only temporaries whose process has ended (killed
outright), never a live run's. Two commands moving their outputs into one folder take turns (an
exclusive lock on the folder while the files move), so two concurrent runs leave one whole run's
outputs, the later one's.

Targets are checked before anything is written: never inside the installed package or the
shipped data (real paths, so ``..`` or a symbolic link into them is caught too), never a
symbolic link (renaming onto it would replace the link with a file), never a FIFO or device,
never one of the command's inputs.
"""

from __future__ import annotations

import contextlib
import os
import re
import shutil
import signal
import stat
import tempfile
import threading
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path

import pandas as pd

from smds_cli.datasets import datasets_dir
from smds_cli.errors import OutputError, SmdsError

try:  # POSIX; elsewhere concurrent runs into one folder are not serialised
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

TEMPORARY_SUFFIX = ".tmp"


def current_umask() -> int:
    """The process's umask (read by setting and restoring it: os has no getter)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def protected_roots() -> dict[Path, str]:
    """The folders no output may land in, as real paths: the installed package (its code and, in
    an installed copy, its data) and the shipped data (``datasets/`` of a source tree)."""
    package = Path(__file__).resolve().parent
    return {datasets_dir().resolve(): "shipped data", package: "installed package"}


def _real(path: Path) -> Path:
    """``path`` with every symbolic link and ``..`` resolved, also where it does not exist yet."""
    try:
        return Path(os.path.realpath(path))
    except OSError as error:  # a name too long, a loop of links
        raise OutputError(f"{path}: cannot write ({error.strerror or error})") from None


def _check_not_protected(target: Path) -> None:
    real = _real(target)
    for root, what in protected_roots().items():
        if real == root or root in real.parents:
            raise OutputError(
                f"{target}: is inside smds's {what} ({root}), which is never written; choose another output"
            )


def _check_target(target: Path, kind: str) -> None:
    """Refuse a target in smds's own files, a symbolic link, or an existing path of the wrong
    kind: ``kind`` is "file" (a regular file or a new name) or "folder"."""
    _check_not_protected(target)
    # What the name will mean once its folders exist: "new/../link" is "link", though "new" is
    # not there yet to say so.
    effective = _real(target.parent) / target.name
    try:
        mode = effective.lstat().st_mode
    except (FileNotFoundError, NotADirectoryError):  # a new name (a folder in its path is checked on writing)
        return
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({error.strerror or error})") from None
    if stat.S_ISLNK(mode):
        raise OutputError(
            f"{target}: is a symbolic link (to {_real(effective)}); smds writes only to a regular file, a folder "
            "or a new name, never over a link: give the path itself"
        )
    if kind == "file" and stat.S_ISDIR(mode):
        raise OutputError(f"{target}: expected a file name for the output, but it is a folder")
    if kind == "folder" and not stat.S_ISDIR(mode):
        found = "a file" if stat.S_ISREG(mode) else "a FIFO, socket or device"
        raise OutputError(f"{target}: expected a folder for the outputs, but it is {found}")
    if kind == "file" and not stat.S_ISREG(mode):
        raise OutputError(f"{target}: expected a regular file or a new name, but it is a FIFO, socket or device")


def _alive(pid: int) -> bool:
    """Whether process ``pid`` is running (ours, or one we may not signal, counts)."""
    if pid == os.getpid() or os.name == "nt":  # Windows' os.kill would end the process, not probe it
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    except (OverflowError, ValueError):
        return False
    return True


def _prefix(name: str) -> str:
    """The start of a temporary's name for target ``name``: hidden, and naming its process."""
    return f".{name}.p{os.getpid()}."


def _remove_stale(folder: Path, name: str) -> None:
    """Remove temporaries of ``name`` in ``folder`` whose process has ended (a killed run); a
    temporary of a process still running is its live work and is left alone. Temporaries of
    earlier versions of smds (no process in the name) count as ended."""
    owned = re.compile(rf"\.{re.escape(name)}\.p(\d+)\.[^./]+{re.escape(TEMPORARY_SUFFIX)}")
    legacy = re.compile(rf"\.{re.escape(name)}\.[^./]+{re.escape(TEMPORARY_SUFFIX)}")
    with contextlib.suppress(OSError):
        for stale in folder.iterdir():
            match = owned.fullmatch(stale.name)
            if match is None and legacy.fullmatch(stale.name) is None:
                continue
            if match is not None and _alive(int(match.group(1))):
                continue
            if stale.is_dir() and not stale.is_symlink():
                shutil.rmtree(stale, ignore_errors=True)
            else:
                stale.unlink()


def _check_not_input(target: Path, protected: Iterable[Path]) -> None:
    """Refuse a target that is an input, or an existing file inside an input folder."""
    resolved = target.resolve()
    for source in map(Path, protected):
        same = resolved == source.resolve()
        if not same and target.exists() and source.exists():
            same = os.path.samefile(target, source)
        if same:
            raise OutputError(f"{target}: this is an input of the command; choose another output")
        if source.is_dir() and target.exists() and source.resolve() in resolved.parents:
            raise OutputError(f"{target}: would overwrite a file of the input folder {source}; choose another output")


def _check_not_inside_inputs(folder: Path, protected: Iterable[Path]) -> None:
    """Refuse an output folder that is, or lies inside, an input folder (known before any work)."""
    resolved = folder.resolve()
    for source in map(Path, protected):
        if source.is_dir() and (resolved == source.resolve() or source.resolve() in resolved.parents):
            raise OutputError(f"{folder}: is the input folder {source} or inside it; choose another output")


def _prepare_folder(folder: Path) -> None:
    try:
        if folder.exists() and not folder.is_dir():
            raise OutputError(f"{folder}: expected a folder for the output, but it is a file")
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(f"{folder}: cannot create the output folder ({error.strerror or error})") from None


@contextlib.contextmanager
def _naming(target: Path) -> Iterator[None]:
    """An OSError while a target is checked (a name too long, a folder without permission) is
    one OutputError naming the target."""
    try:
        yield
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({error.strerror or error})") from None


@contextlib.contextmanager
def _folder_locked(folders: Iterable[Path]) -> Iterator[None]:
    """Exclusive locks on the folders themselves (no lock file is left behind), taken in one
    order: two commands renaming outputs into one folder take turns."""
    with contextlib.ExitStack() as held:
        for folder in sorted({_real(f) for f in folders}):
            if fcntl is None:
                break
            try:
                descriptor = os.open(folder, os.O_RDONLY)
            except OSError:
                continue  # a folder that cannot be opened cannot be locked; the renames will say why
            held.callback(os.close, descriptor)
            fcntl.flock(descriptor, fcntl.LOCK_EX)
        yield


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, protected: Iterable[Path] = ()) -> Iterator[Path]:
    """Yield a hidden temporary path beside ``path``; rename it onto ``path`` (mode from the
    umask) only when the block succeeds. Errors name ``path``, never the temporary."""
    target = Path(path)
    with _naming(target):
        _check_not_protected(target)
        _check_not_input(target, protected)
        _check_target(target, "file")
        _prepare_folder(target.parent)
        _remove_stale(target.parent, target.name)
    try:
        handle, temporary = tempfile.mkstemp(prefix=_prefix(target.name), suffix=TEMPORARY_SUFFIX, dir=target.parent)
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({error.strerror or error})") from None
    os.close(handle)
    try:
        yield Path(temporary)
        os.chmod(temporary, 0o666 & ~current_umask())
        os.replace(temporary, target)
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({error.strerror or error})") from None
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)


@contextlib.contextmanager
def _signals_held() -> Iterator[None]:
    """Hold SIGINT and SIGTERM (delivered after the block) where the platform allows it."""
    held = {signal.SIGINT, signal.SIGTERM}
    if not hasattr(signal, "pthread_sigmask") or threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def _destinations(staging: Path, target: Path, protected: Iterable[Path]) -> tuple[list[Path], list[Path]]:
    """The staged files and where each goes, every destination checked before any moves: not an
    input, not in smds's own files, not a link, FIFO or folder, and not reached through a link
    inside ``target`` (which would put it elsewhere)."""
    files = sorted(p for p in staging.rglob("*") if p.is_file())
    destinations = [target / p.relative_to(staging) for p in files]
    real_target = _real(target)
    for file, destination in zip(files, destinations):
        _check_not_input(destination, protected)
        _check_target(destination, "file")
        if _real(destination) != real_target / file.relative_to(staging):
            raise OutputError(f"{destination}: lies behind a symbolic link inside {target}; choose another output")
    return files, destinations


def _move_into_place(staging: Path, target: Path, protected: Iterable[Path]) -> list[Path]:
    files, destinations = _destinations(staging, target, protected)
    file_mode = 0o666 & ~current_umask()
    with _folder_locked([target]), _signals_held():
        for source, destination in zip(files, destinations):
            destination.parent.mkdir(parents=True, exist_ok=True)
            os.chmod(source, file_mode)
            os.replace(source, destination)
    return destinations


@contextlib.contextmanager
def output_folder(path: str | os.PathLike, protected: Iterable[Path] = ()) -> Iterator[Path]:
    """Yield a hidden staging folder beside the folder ``path``; when the block succeeds, move
    every file written into it to the same place under ``path`` together (files already in
    ``path`` that the command does not write are left alone). ``protected`` paths (the command's
    inputs) are never overwritten, and ``path`` may not be one of them nor lie inside an input
    folder: both are checked on entry, before the command's work. An error raised in the block
    that names the staging folder names ``path`` instead."""
    target = check_output_folder(path, protected)
    with _naming(target):
        _prepare_folder(target.parent)
        _remove_stale(target.parent, target.name)
    try:
        staging = Path(tempfile.mkdtemp(prefix=_prefix(target.name), suffix=TEMPORARY_SUFFIX, dir=target.parent))
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({error.strerror or error})") from None
    try:
        try:
            yield staging
        except OutputError as error:
            raise OutputError(str(error).replace(str(staging), str(target))) from None
        _prepare_folder(target)
        _move_into_place(staging, target, protected)
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({error.strerror or error})") from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def write_together(writers: list[tuple[Path, Callable[[Path], None]]], protected: Iterable[Path] = ()) -> list[Path]:
    """Write several files as one: ``writer(temporary)`` for every (target, writer) first, then
    all renamed with interrupts held off (and their folders locked against another command's
    renames), so a failure or Ctrl-C leaves all the old files or all the new."""
    targets = [Path(path) for path, _ in writers]
    for target in targets:  # every target checked before anything is written
        with _naming(target):
            _check_not_protected(target)
            _check_not_input(target, protected)
            _check_target(target, "file")
    with contextlib.ExitStack() as held:
        with contextlib.ExitStack() as files:
            temporaries = [files.enter_context(atomic_path(target, protected)) for target in targets]
            for temporary, (_, writer) in zip(temporaries, writers):
                writer(temporary)
            # the renames, as `files` closes, run inside these
            held.enter_context(_folder_locked([t.parent for t in targets]))
            held.enter_context(_signals_held())
    return targets


def write_texts_together(texts: list[tuple[Path, str]], protected: Iterable[Path] = ()) -> list[Path]:
    """Write several files (path, UTF-8 text) as one (see :func:`write_together`)."""

    def writer(text: str) -> Callable[[Path], None]:
        def write(temporary: Path) -> None:
            temporary.write_text(text, encoding="utf-8", newline="\n")

        return write

    return write_together([(Path(path), writer(text)) for path, text in texts], protected)


def check_output_file(
    path: str | os.PathLike, protected: Iterable[Path] = (), option: str = "", error: type[SmdsError] = OutputError
) -> Path:
    """The checks a command makes on an output file before its work: not an input, not in
    smds's own files, not a folder, link or FIFO, and below a folder (or where one can be made);
    ``option`` names it in the ``error``."""
    target = Path(path)
    name = f"{option} {target}" if option else str(target)
    try:
        with _naming(target):
            _check_not_protected(target)
            _check_not_input(target, protected)
            _check_target(target, "file")
            folder = target.parent
            while not folder.exists() and folder != folder.parent:
                folder = folder.parent
            is_folder = folder.is_dir()
    except OutputError as problem:
        raise error(f"{option} {problem}" if option else str(problem)) from None
    if not is_folder:
        raise error(f"{name}: {folder} is not a folder")
    return target


def write_text_atomic(path: str | os.PathLike, text: str, protected: Iterable[Path] = ()) -> Path:
    """Write ``text`` (UTF-8, '\\n' line ends) to ``path`` atomically and return the path."""
    with atomic_path(path, protected) as temporary:
        temporary.write_text(text, encoding="utf-8", newline="\n")
    return Path(path)


def csv_text(table: pd.DataFrame) -> str:
    """CSV with a header, no index, full precision (``repr`` of every float), empty cells for
    missing values: the one CSV layout of every table smds writes."""
    return table.to_csv(index=False, lineterminator="\n", float_format=lambda v: repr(float(v)))


def write_csv_atomic(path: str | os.PathLike, table: pd.DataFrame) -> Path:
    """Write a table as :func:`csv_text` to ``path`` atomically and return the path."""
    return write_text_atomic(path, csv_text(table))


def check_output_folder(path: str | os.PathLike, protected: Iterable[Path] = ()) -> Path:
    """The checks :func:`output_folder` makes on entry, for a command that writes its folder
    only after long work: not a file, link or FIFO, not in smds's own files, not an input, not
    inside an input folder."""
    target = Path(path)
    with _naming(target):
        _check_not_protected(target)
        _check_not_input(target, protected)
        _check_not_inside_inputs(target, protected)
        _check_target(target, "folder")
    return target
