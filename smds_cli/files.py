"""Files out: the one writer (whole files or nothing, a command's files together, modes from the
umask, inputs never overwritten) and the one CSV layout smds writes (users' tables are read by
:mod:`smds_cli.user_tables`).

Every output goes to a hidden temporary file beside its target and is renamed onto it only when
complete; a command with several outputs stages them in a hidden folder and moves them into
place together, with interrupts held off while they move, so an interrupted run leaves the old
outputs or the new ones, never a mix. Temporaries are removed on failure and on Ctrl-C (the CLI
turns SIGTERM into the same unwinding); ones left by a killed run are removed by the next write.
"""

from __future__ import annotations

import contextlib
import glob
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Iterable, Iterator
from pathlib import Path

import pandas as pd

from smds_cli.errors import OutputError, SmdsError

TEMPORARY_SUFFIX = ".tmp"


def current_umask() -> int:
    """The process's umask (read by setting and restoring it: os has no getter)."""
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _remove_stale(folder: Path, name: str) -> None:
    """Remove temporaries of ``name`` a killed run left in ``folder`` (``.name.*.tmp``)."""
    with contextlib.suppress(OSError):
        for stale in folder.glob(f".{glob.escape(name)}.*{TEMPORARY_SUFFIX}"):
            if stale.is_dir():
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
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder}: expected a folder for the output, but it is a file")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputError(f"{folder}: cannot create the output folder ({error.strerror or error})") from None


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, protected: Iterable[Path] = ()) -> Iterator[Path]:
    """Yield a hidden temporary path beside ``path``; rename it onto ``path`` (mode from the
    umask) only when the block succeeds. Errors name ``path``, never the temporary."""
    target = Path(path)
    _check_not_input(target, protected)
    if target.is_dir():
        raise OutputError(f"{target}: expected a file name for the output, but it is a folder")
    _prepare_folder(target.parent)
    _remove_stale(target.parent, target.name)
    try:
        handle, temporary = tempfile.mkstemp(prefix=f".{target.name}.", suffix=TEMPORARY_SUFFIX, dir=target.parent)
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


def _move_into_place(staging: Path, target: Path, protected: Iterable[Path]) -> list[Path]:
    files = sorted(p for p in staging.rglob("*") if p.is_file())
    destinations = [target / p.relative_to(staging) for p in files]
    for destination in destinations:
        _check_not_input(destination, protected)
        if destination.is_dir():
            raise OutputError(f"{destination}: expected a file name for the output, but it is a folder")
    file_mode = 0o666 & ~current_umask()
    with _signals_held():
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
    folder: both are checked on entry, before the command's work."""
    target = Path(path)
    _check_not_input(target, protected)
    _check_not_inside_inputs(target, protected)
    if target.exists() and not target.is_dir():
        raise OutputError(f"{target}: expected a folder for the outputs, but it is a file")
    _prepare_folder(target.parent)
    _remove_stale(target.parent, target.name)
    try:
        staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=TEMPORARY_SUFFIX, dir=target.parent))
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({error.strerror or error})") from None
    try:
        yield staging
        _prepare_folder(target)
        _move_into_place(staging, target, protected)
    except OSError as error:
        raise OutputError(f"{target}: cannot write ({error.strerror or error})") from None
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def write_texts_together(texts: list[tuple[Path, str]], protected: Iterable[Path] = ()) -> list[Path]:
    """Write several files (path, UTF-8 text) as one: every temporary first, then all renamed
    with interrupts held off, so a failure or Ctrl-C leaves all the old files or all the new."""
    with contextlib.ExitStack() as held:
        with contextlib.ExitStack() as files:
            temporaries = [files.enter_context(atomic_path(path, protected)) for path, _ in texts]
            for temporary, (_, text) in zip(temporaries, texts):
                temporary.write_text(text, encoding="utf-8", newline="\n")
            held.enter_context(_signals_held())  # the renames, as `files` closes, run inside it
    return [Path(path) for path, _ in texts]


def check_output_file(
    path: str | os.PathLike, protected: Iterable[Path] = (), option: str = "", error: type[SmdsError] = OutputError
) -> Path:
    """The checks a command makes on an output file before its work: not an input, not a
    folder, and below a folder (or where one can be made); ``option`` names it in the
    ``error``."""
    target = Path(path)
    name = f"{option} {target}" if option else str(target)
    _check_not_input(target, protected)
    if target.is_dir():
        raise error(f"{name}: expected a file name for the output, but it is a folder")
    folder = target.parent
    while not folder.exists() and folder != folder.parent:
        folder = folder.parent
    if not folder.is_dir():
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
    only after long work: not a file, not an input, not inside an input folder."""
    target = Path(path)
    _check_not_input(target, protected)
    _check_not_inside_inputs(target, protected)
    if target.exists() and not target.is_dir():
        raise OutputError(f"{target}: expected a folder for the outputs, but it is a file")
    return target
