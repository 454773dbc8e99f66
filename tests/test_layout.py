"""The package's layout: dependencies point one way, no import cycles, typer and rich only in
the CLI, and no module or function too long to read.

The graph is built from the source (every ``import`` and ``from ... import`` of an smds_cli
module, at any depth); imports under ``if TYPE_CHECKING:`` are left out, as they are only read by
type checkers and never run.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "smds_cli"

# (group, layer) of each package or module: a module may import its own group and lower layers;
# groups of one layer never import each other (design, control and output are independent).
LAYERS = {
    "smds_cli.errors": ("base", 0),
    "smds_cli.files": ("base", 0),
    "smds_cli.user_tables": ("base", 0),
    "smds_cli.datasets": ("base", 0),
    "smds_cli.workers": ("base", 0),
    "smds_cli.fuzzy": ("fuzzy", 1),
    "smds_cli": ("api", 1.5),  # the package itself re-exports the engine's entry points
    "smds_cli.trials": ("trials", 2),
    "smds_cli.design": ("design", 3),
    "smds_cli.control": ("control", 3),
    "smds_cli.output": ("output", 3),
    "smds_cli.paper": ("paper", 4),
    "smds_cli.cli": ("cli", 5),
    "smds_cli.__main__": ("main", 6),
}
MAX_MODULE_LINES = 400
MAX_FUNCTION_LINES = 60


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {module_name(path): path for path in sorted(PACKAGE.rglob("*.py"))}


def _type_checking_blocks(tree: ast.AST) -> set[int]:
    """Ids of the import nodes inside ``if TYPE_CHECKING:`` blocks."""
    skipped = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and getattr(node.test, "id", getattr(node.test, "attr", "")) == "TYPE_CHECKING":
            skipped |= {id(child) for statement in node.body for child in ast.walk(statement)}
    return skipped


def imported_modules(path: Path) -> set[str]:
    """The smds_cli modules (and third-party roots) one module imports when it runs."""
    tree = ast.parse(path.read_text())
    skipped = _type_checking_blocks(tree)
    found = set()
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.Import):
            found |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
            # ``from smds_cli.output import figures`` imports the module smds_cli.output.figures
            found |= {f"{node.module}.{a.name}" for a in node.names if f"{node.module}.{a.name}" in MODULES}
    return found


GRAPH = {name: {m for m in imported_modules(path) if m in MODULES} - {name} for name, path in MODULES.items()}


def layer_of(module: str) -> tuple[str, float]:
    """The (group, layer) of a module: its own entry, or its package's (the package ``smds_cli``
    itself counts only for its ``__init__``: a new top-level module must be given a layer)."""
    for prefix in sorted(LAYERS, key=len, reverse=True):
        if module == prefix or (prefix != "smds_cli" and module.startswith(prefix + ".")):
            return LAYERS[prefix]
    raise AssertionError(f"{module} belongs to no layer: add it to LAYERS")


def test_no_import_cycles():
    state: dict[str, str] = {}

    def visit(module: str, path: list[str]) -> None:
        state[module] = "open"
        for target in sorted(GRAPH[module]):
            if state.get(target) == "open":
                cycle = path[path.index(target) :] + [target]
                pytest.fail("import cycle: " + " -> ".join(cycle))
            if target not in state:
                visit(target, path + [target])
        state[module] = "done"

    for module in sorted(GRAPH):
        if module not in state:
            visit(module, [module])


@pytest.mark.parametrize("module", sorted(MODULES))
def test_dependencies_point_down_the_pipeline(module):
    package, rank = layer_of(module)
    for target in sorted(GRAPH[module]):
        target_package, target_rank = layer_of(target)
        if target_package == package:
            continue
        assert target_rank < rank, f"{module} (layer {rank}) imports {target} (layer {target_rank})"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_only_the_cli_package_imports_typer_or_rich(module):
    roots = {name.split(".")[0] for name in imported_modules(MODULES[module])}
    in_cli = layer_of(module)[0] in ("cli", "main")
    if not in_cli:
        assert not roots & {"typer", "rich"}, f"{module} imports {sorted(roots & {'typer', 'rich'})}"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_modules_and_functions_are_short(module):
    source = MODULES[module].read_text()
    assert len(source.splitlines()) <= MAX_MODULE_LINES, f"{module}: {len(source.splitlines())} lines"
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            start = min([d.lineno for d in node.decorator_list] + [node.lineno])
            length = node.end_lineno - start + 1
            assert length <= MAX_FUNCTION_LINES, f"{module}.{node.name}: {length} lines"


def test_every_subpackage_says_what_it_is_for():
    for name, path in MODULES.items():
        if path.name == "__init__.py":
            assert ast.get_docstring(ast.parse(path.read_text())), f"{name} has no docstring"
