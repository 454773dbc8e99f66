"""Mutations of valid ``.fis`` and JSON texts, for the loaders' fuzz tests.

Each mutation is what a damaged or hand-edited file looks like: a character changed, a line
dropped, doubled or moved, a number replaced by an awkward one (inf, nan, 1e400, 2**62, a
subnormal), a section header doubled, the text cut short, a line or a number list blown up to
tens of thousands of entries, a name of a hundred thousand characters; JSON documents also get
a value of the wrong kind or size put at a random place in the tree.

Run as a script to count how many mutations end in anything but an ``SmdsError``::

    python -m tests.fuzzy.mutations [--n 30000] [--seed 0] [--evaluate] [--memory-gb 4] [FILE ...]

``--evaluate`` also evaluates every system that loads (one row, a batch across and past its
ranges, by name from a DataFrame, with firing strengths) and writes and reads it back as
.fis and JSON; ``--memory-gb`` caps the process's memory, so an unbounded allocation shows as a
MemoryError instead of swapping.
"""

from __future__ import annotations

import argparse
import json
import random
import re
import signal
import sys
import time
import traceback
import warnings
from collections import Counter
from pathlib import Path

AWKWARD_NUMBERS = (
    "inf",
    "-inf",
    "Inf",
    "nan",
    "NaN",
    "1e308",
    "1e400",
    "-1e400",
    "1e-320",
    "0",
    "-0",
    "-1",
    "0.5",
    "1e7",
    "1e9",
    "4611686018427387904",
    "1" + "0" * 400,
    "3.000000001",
    "2",
    "100001",
    "pi",
    "-pi/4",
    "1/0",
    "",
)
CHARACTERS = "[]'=,:()%#\n-.0123456789eE+ \t;\"{}/*\\\x00é"
NUMBER = re.compile(r"-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|-?Inf|-?inf")
JSON_VALUES = (None, True, 0, -1, 2**62, 10**400, 1e308, float("inf"), float("nan"), "", "inf", "x", [], {}, [1, 2])


def _character(text: str, rng: random.Random) -> str:
    position = rng.randrange(len(text) + 1)
    new = rng.choice(CHARACTERS)
    kind = rng.randrange(3)
    if kind == 0:  # replace
        return text[:position] + new + text[position + 1 :]
    if kind == 1:  # insert
        return text[:position] + new + text[position:]
    return text[:position] + text[position + 1 :]  # delete


def _line(text: str, rng: random.Random) -> str:
    lines = text.split("\n")
    k = rng.randrange(len(lines))
    kind = rng.randrange(4)
    if kind == 0:
        del lines[k]
    elif kind == 1:
        lines.insert(k, lines[k])
    elif kind == 2:
        lines.insert(rng.randrange(len(lines) + 1), lines.pop(k))
    else:
        lines[k] = lines[k] + " " + rng.choice(lines)
    return "\n".join(lines)


def _number(text: str, rng: random.Random) -> str:
    found = list(NUMBER.finditer(text))
    if not found:
        return _character(text, rng)
    match = rng.choice(found)
    return text[: match.start()] + rng.choice(AWKWARD_NUMBERS) + text[match.end() :]


def _section(text: str, rng: random.Random) -> str:
    """A section (header to the next header) copied to another place: a header used twice."""
    starts = [m.start() for m in re.finditer(r"^\[", text, flags=re.M)]
    if not starts:
        return _line(text, rng)
    k = rng.randrange(len(starts))
    block = text[starts[k] : starts[k + 1] if k + 1 < len(starts) else len(text)]
    where = rng.choice(starts + [len(text)])
    return text[:where] + block.rstrip("\n") + "\n" + text[where:]


def _truncate(text: str, rng: random.Random) -> str:
    return text[: rng.randrange(len(text) + 1)]


# The sizes a blow-up picks from; the test suite's campaign uses the small ones only (SMALL_BLOW_UP).
BLOW_UP = {"lines": (100, 5000, 30000), "numbers": (50, 20000), "name": (300, 100000)}
SMALL_BLOW_UP = {"lines": (100, 2000), "numbers": (50, 2000), "name": (201, 300)}


def _blow_up(text: str, rng: random.Random) -> str:
    """A line repeated, a bracketed list grown, or a name made long: sizes a hostile file has
    (once: a text already past 200 kB is mutated otherwise, so the tool's own memory is bounded)."""
    if len(text) > 200_000:
        return _line(text, rng)
    kind = rng.randrange(3)
    if kind == 0:
        lines = text.split("\n")
        k = rng.randrange(len(lines))
        copies = min(rng.choice(BLOW_UP["lines"]), max(1, 2_000_000 // (len(lines[k]) + 1)))  # <= 2 MB
        lines[k : k + 1] = [lines[k]] * copies
        return "\n".join(lines)
    if kind == 1:
        closing = [m.start() for m in re.finditer(r"\]", text)]
        if not closing:
            return _line(text, rng)
        where = rng.choice(closing)
        return (
            text[:where]
            + (" " + rng.choice(AWKWARD_NUMBERS[:12] + ("0", "1"))) * rng.choice(BLOW_UP["numbers"])
            + text[where:]
        )
    quotes = [m.start() for m in re.finditer("['\"]", text)]
    if not quotes:
        return _line(text, rng)
    where = rng.choice(quotes) + 1
    return text[:where] + "n" * rng.choice(BLOW_UP["name"]) + text[where:]


TEXT_MUTATIONS = (_character, _line, _number, _number, _section, _truncate, _blow_up)


def mutate_text(text: str, rng: random.Random, rounds: int | None = None) -> str:
    """The text after one to three random mutations."""
    for _ in range(rounds or rng.randint(1, 3)):
        text = rng.choice(TEXT_MUTATIONS)(text, rng)
    return text


def _nodes(data, path=()):
    yield path, data
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _nodes(value, (*path, key))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield from _nodes(value, (*path, index))


def mutate_document(data, rng: random.Random):
    """A copy of a JSON document with one node replaced, removed or duplicated."""
    data = json.loads(json.dumps(data))
    path, _ = rng.choice(list(_nodes(data))[1:])
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    key = path[-1]
    kind = rng.randrange(3)
    if kind == 0:
        parent[key] = rng.choice(JSON_VALUES)
    elif kind == 1:
        del parent[key]
    elif isinstance(parent, list):
        parent.insert(key, parent[key])
    else:
        parent[key] = [parent[key], parent[key]]
    return data


def mutate_json_text(text: str, rng: random.Random) -> str:
    """A JSON text mutated in its tree (half the time) or as text."""
    if rng.random() < 0.5:
        return json.dumps(mutate_document(json.loads(text), rng))
    return mutate_text(text, rng)


class _Timeout(Exception):
    pass


def _alarm(signum, frame):
    raise _Timeout


def exercise(system) -> None:
    """What a user does with a system that loaded: evaluate one row, a batch across and past its
    ranges, by name from a DataFrame, with firing strengths, and write it back as .fis and JSON
    (both must read back as the same system)."""
    import numpy as np
    import pandas as pd

    from smds_cli.fuzzy import fis_file, json_file

    low = np.array([v.range[0] for v in system.inputs])
    high = np.array([v.range[1] for v in system.inputs])
    middle = (low + high) / 2
    system.evaluate(middle[None, :])
    batch = np.linspace(low - (high - low), high + (high - low), 7)
    outputs = system.evaluate(batch)
    named = pd.DataFrame(batch[:, ::-1], columns=[v.name for v in system.inputs][::-1])
    if not np.array_equal(system.evaluate(named), outputs, equal_nan=True):
        raise AssertionError("a DataFrame by name gave other outputs than the array")
    system.evaluate_detailed(batch[:2])
    if json_file.loads(json_file.dumps(system), "again") != system:
        raise AssertionError("JSON did not read back what it wrote")
    if fis_file.loads(fis_file.dumps(system), "again") != _as_fis_holds_it(system):
        raise AssertionError(".fis did not read back what it wrote")


def _as_fis_holds_it(system):
    """The system without what a .fis file has no place for: labels, units, the sample count."""
    import dataclasses

    def plain(variable):
        terms = tuple(dataclasses.replace(term, label="") for term in variable.terms)
        return dataclasses.replace(variable, unit="", terms=terms)

    inputs, outputs = tuple(map(plain, system.inputs)), tuple(map(plain, system.outputs))
    return dataclasses.replace(system, inputs=inputs, outputs=outputs, points=101)


def main(argv: list[str] | None = None) -> int:
    from smds_cli.errors import SmdsError
    from smds_cli.fuzzy.fis_file import loads as fis_loads
    from smds_cli.fuzzy.json_file import dumps as json_dumps
    from smds_cli.fuzzy.json_file import loads as json_loads
    from smds_cli.fuzzy.loading import load_fis

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", type=Path)
    parser.add_argument("--n", type=int, default=30000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--evaluate", action="store_true", help="also evaluate and write back each system that loads")
    parser.add_argument("--memory-gb", type=float, default=0, help="cap the process's memory (0: no cap)")
    args = parser.parse_args(argv)
    if args.memory_gb:
        import resource

        limit = int(args.memory_gb * (1 << 30))
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    paper = load_fis("paper")
    texts = [("fis", p.read_text()) for p in args.files if p.suffix == ".fis"]
    texts += [("json", p.read_text()) for p in args.files if p.suffix == ".json"]
    texts += [("json", json_dumps(paper))]
    rng = random.Random(args.seed)
    outcomes: Counter[str] = Counter()
    examples: dict[str, str] = {}
    signal.signal(signal.SIGPROF, _alarm)  # CPU time, not the wall clock: the machine may be shared
    start = time.perf_counter()
    for _ in range(args.n):
        kind, text = rng.choice(texts)
        mutated = mutate_json_text(text, rng) if kind == "json" else mutate_text(text, rng)
        signal.setitimer(signal.ITIMER_PROF, 10 + len(mutated) // 100_000)  # 10 s of CPU, 1 s more per 100 kB
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                system = (json_loads if kind == "json" else fis_loads)(mutated, "mutated")
                if args.evaluate:
                    exercise(system)
            outcomes["loaded"] += 1
        except SmdsError as error:
            outcomes["error"] += 1
            if "\n" in str(error) or len(str(error)) > 1000:
                outcomes["error not one short line"] += 1
                examples.setdefault("error not one short line", str(error)[:3000])
        except _Timeout:
            outcomes["timeout"] += 1
            examples.setdefault("timeout", mutated[:5000])
        except Exception as error:  # noqa: BLE001 - counting what escapes is the point
            name = f"traceback {type(error).__name__}"
            outcomes[name] += 1
            examples.setdefault(name, mutated[:5000] + "\n---\n" + traceback.format_exc(limit=3))
        finally:
            signal.setitimer(signal.ITIMER_PROF, 0)
    print(f"{args.n} mutations in {time.perf_counter() - start:.1f} s: {dict(outcomes)}")
    for name, text in examples.items():
        print(f"=== first {name}:\n{text[-1500:]}\n")
    return 0 if all(not k.startswith(("traceback", "timeout", "error not")) for k in outcomes) else 1


if __name__ == "__main__":
    sys.exit(main())
