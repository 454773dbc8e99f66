"""Every example in README.md and docs/*.md runs as shown, so none can rot.

The convention (docs/development.md, "The guide and its examples"): in a fenced block of
language ``console`` each line starting with ``$ `` is a command and the lines after it are what
it prints (``...`` for lines left out); a ``python`` block is run; ``<!-- example: file NAME -->``
before a block writes it to NAME; ``<!-- example: not run: REASON -->`` before a block leaves it
out. Each page runs in its own empty folder holding a link to the checkout's ``datasets/``.
The truth checked is what the page itself shows: an exit code of 0 and the printed lines.
"""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest
from typer.testing import CliRunner

from smds_cli.cli import app

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

FENCE = re.compile(r"^(`{3,})(\S*)\s*$")
MARKER = re.compile(r"^<!-- example: (?:file (?P<file>[\w.-]+)|not run: (?P<reason>\S.*?)) -->$")
ELLIPSIS = "..."
# A page that another line of work brings: README may link to it before it arrives.
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


@dataclass(frozen=True, kw_only=True)
class Block:
    """One fenced block of a page: its language, text, first line's number and marker."""

    language: str
    text: str
    line: int
    file: str | None = None
    not_run: str | None = None


@dataclass(frozen=True, kw_only=True)
class Command:
    """One ``$ `` line of a console block and the lines shown after it."""

    text: str
    line: int
    shown: tuple[str, ...]


def page_blocks(page: Path) -> list[Block]:
    """The fenced blocks of ``page`` in order, each with the marker on the line before it."""
    return markdown_blocks(page.read_text(encoding="utf-8"), page.name)


def markdown_blocks(text: str, name: str) -> list[Block]:
    """The fenced blocks of Markdown ``text`` (of the page ``name``) in order."""
    lines = text.splitlines()
    blocks, index = [], 0
    while index < len(lines):
        opening = FENCE.match(lines[index])
        if not opening:
            index += 1
            continue
        end = next(
            (i for i in range(index + 1, len(lines)) if lines[i].strip() == opening.group(1)),
            None,
        )
        assert end is not None, f"{name}:{index + 1}: a fenced block that is never closed"
        marker = MARKER.match(lines[index - 1].strip()) if index else None
        blocks.append(
            Block(
                language=opening.group(2),
                text="\n".join(lines[index + 1 : end]) + "\n",
                line=index + 1,
                file=marker.group("file") if marker else None,
                not_run=marker.group("reason") if marker else None,
            )
        )
        index = end + 1
    return blocks


def console_commands(block: Block) -> list[Command]:
    """The commands of a console block, each with the lines shown up to the next command."""
    commands: list[Command] = []
    text, line, shown = None, 0, []
    for offset, row in enumerate(block.text.splitlines()):
        if row.startswith("$ "):
            if text is not None:
                commands.append(Command(text=text, line=line, shown=tuple(shown)))
            text, line, shown = row[2:], block.line + 1 + offset, []
        else:
            assert text is not None, f"line {block.line + 1 + offset}: output before any command"
            shown.append(row.rstrip())
    if text is not None:
        commands.append(Command(text=text, line=line, shown=tuple(shown)))
    return commands


def missing_output(shown: tuple[str, ...], output: str) -> str | None:
    """None when every shown line is in ``output`` in order (lines between two ``...`` parts
    consecutive), else the first shown line not found there."""
    printed = [row.rstrip() for row in output.splitlines()]
    parts: list[list[str]] = [[]]
    for row in shown:
        if row == ELLIPSIS:
            parts.append([])
        elif row:
            parts[-1].append(row)
    start = 0
    for part in filter(None, parts):
        found = next(
            (i for i in range(start, len(printed) - len(part) + 1) if printed[i : i + len(part)] == part),
            None,
        )
        if found is None:
            return part[0] if part[0] not in printed[start:] else f"{part!r} as consecutive lines"
        start = found + len(part)
    return None


def run_command(command: Command, folder: Path, where: str) -> str:
    """Run one command in ``folder``: ``smds`` in-process, anything else in bash."""
    words = shlex.split(command.text)
    if words[0] == "smds":
        result = CliRunner().invoke(app, words[1:], prog_name="smds")
        output, code = result.output, result.exit_code
        if result.exception is not None and not isinstance(result.exception, SystemExit):
            raise AssertionError(f"{where}: {command.text!r} raised {result.exception!r}\n{output}")
    else:
        program = words[0]
        if not program.startswith("./") and shutil.which(program) is None:
            pytest.skip(f"{where}: {program} is not installed here")
        completed = subprocess.run(
            ["bash", "-c", command.text], cwd=folder, capture_output=True, text=True, timeout=300
        )
        output, code = completed.stdout + completed.stderr, completed.returncode
    assert code == 0, f"{where}: {command.text!r} exited with {code}:\n{output}"
    return output


def runnable(page: Path) -> bool:
    return any(b.language in ("console", "python") and b.not_run is None for b in page_blocks(page))


@pytest.mark.parametrize("page", [p for p in PAGES if runnable(p)], ids=lambda p: p.relative_to(ROOT).as_posix())
def test_examples_run_as_shown(page, tmp_path, monkeypatch):
    (tmp_path / "datasets").symlink_to(ROOT / "datasets", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    for block in page_blocks(page):
        where = f"{page.name}:{block.line}"
        if block.not_run is not None:
            continue
        if block.file is not None:
            (tmp_path / block.file).write_text(block.text, encoding="utf-8")
        elif block.language == "python":
            exec(compile(block.text, where, "exec"), {"__name__": "__docs_example__"})
        elif block.language == "console":
            for command in console_commands(block):
                output = run_command(command, tmp_path, f"{page.name}:{command.line}")
                missing = missing_output(command.shown, output)
                assert missing is None, f"{page.name}:{command.line}: {missing!r} not printed by:\n{output}"
    assert not unignored(tmp_path), f"{page.name}: examples write files .gitignore does not cover"


def unignored(folder: Path) -> list[str]:
    """The files the examples wrote into ``folder`` that git would not ignore in the checkout
    (none without git or outside a checkout)."""
    written = [
        path.relative_to(folder).as_posix()
        for path in folder.rglob("*")
        if path.is_file() and not path.is_symlink() and path.relative_to(folder).parts[0] != "datasets"
    ]
    if not written or shutil.which("git") is None or not (ROOT / ".git").exists():
        return []
    ignored = subprocess.run(
        ["git", "check-ignore", "--no-index", "--stdin"],
        cwd=ROOT,
        input="\n".join(written) + "\n",
        capture_output=True,
        text=True,
    ).stdout.splitlines()
    return sorted(set(written) - set(ignored))


def test_markers_name_a_block_and_a_reason():
    """A marker must stand right before a fenced block, or it marks nothing."""
    for page in PAGES:
        lines = page.read_text(encoding="utf-8").splitlines()
        for number, line in enumerate(lines, 1):
            if line.strip().startswith("<!-- example:"):
                assert MARKER.match(line.strip()), f"{page.name}:{number}: unknown marker {line.strip()!r}"
                following = lines[number] if number < len(lines) else ""
                assert FENCE.match(following), f"{page.name}:{number}: a marker not followed by a fenced block"


def test_readme_links_resolve():
    """Every relative link in README.md names a file or folder of the checkout."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    for target in LINK.findall(text):
        path = target.split("#", 1)[0]
        if not path or re.match(r"^[a-z]+:", path):
            continue
        assert (ROOT / path).exists(), f"README.md links to {target}, which is not in the checkout"


# The parser's own laws, on hand-written pages (their truth: the convention as written above).
def test_console_blocks_split_into_commands_and_their_output(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(
        "text\n<!-- example: not run: too slow -->\n```console\n$ smds reproduce\n```\n\n"
        "```console\n$ smds fis convert paper a.fis\nwrote a.fis\n$ ls\n...\n```\n",
        encoding="utf-8",
    )
    slow, fast = page_blocks(page)
    assert (slow.not_run, fast.not_run) == ("too slow", None)
    assert console_commands(fast) == [
        Command(text="smds fis convert paper a.fis", line=8, shown=("wrote a.fis",)),
        Command(text="ls", line=10, shown=("...",)),
    ]


@pytest.mark.parametrize(
    ("shown", "found"),
    [
        (("a", "b"), True),
        (("b", "a"), False),  # out of order
        (("a", "...", "c"), True),
        (("a", "c"), False),  # not consecutive without "..." between them
        (("...",), True),
        (("x",), False),
    ],
    ids=["in-order", "out-of-order", "ellipsis", "gap-without-ellipsis", "only-ellipsis", "absent"],
)
def test_shown_lines_must_be_printed_in_order(shown, found):
    assert (missing_output(shown, "a\nb\nc\n") is None) is found


def test_ci_runs_the_readme_test_command():
    """.ci/run runs README's test command ("Tests"), each of its steps, in the same order."""
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme.split("\n## Tests\n", 1)[1].split("\n## ", 1)[0]
    command = next(b.text for b in markdown_blocks(section, "README.md") if b.language == "bash").strip()
    steps = [step.strip() for step in command.split("&&")]
    ci_lines = [line.strip() for line in (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()]
    positions = [ci_lines.index(step) if step in ci_lines else -1 for step in steps]
    assert -1 not in positions and positions == sorted(positions), (steps, ci_lines)
