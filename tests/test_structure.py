"""The package's shape: no import cycles (imports inside functions count), and production code
does not import the pinocchio oracle under ``isodesign/reference``."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "isodesign"


def _imports() -> dict[str, set[str]]:
    modules = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        modules[name] = path
    graph: dict[str, set[str]] = {name: set() for name in modules}
    for name, path in modules.items():
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.ImportFrom) and node.module:
                targets = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            graph[name] |= {t for t in targets if t in modules and t != name}
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        for other in sorted(graph[node]):
            if other not in index:
                visit(other)
                low[node] = min(low[node], low[other])
            elif other in stack:
                low[node] = min(low[node], index[other])
        if low[node] == index[node]:
            component = []
            while True:
                top = stack.pop()
                component.append(top)
                if top == node:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for node in sorted(graph):
        if node not in index:
            visit(node)
    return found


def test_no_import_cycles():
    assert _cycles(_imports()) == []


def test_a_planted_cycle_is_found():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


def test_production_code_does_not_import_the_reference_oracle():
    offenders = [
        name
        for name, targets in _imports().items()
        if not name.startswith("isodesign.reference")
        and any(t.startswith("isodesign.reference") for t in targets)
    ]
    assert offenders == []


def test_the_plots_import_nothing_of_the_study_or_the_command_line():
    """The plot process draws from plain-data plans: isodesign.plots never imports the study
    layer (its schema, pydantic) or the command line, not even inside a function."""
    offenders = {
        name: sorted(t for t in targets if t.startswith(("isodesign.study", "isodesign.cli")))
        for name, targets in _imports().items()
        if name.startswith("isodesign.plots")
    }
    assert {name: found for name, found in offenders.items() if found} == {}
    assert "isodesign.plots.process" in offenders


MAX_MODULES_PER_FOLDER = 15
MAX_FUNCTION_LINES = 80


def _packages() -> list[Path]:
    return sorted(p.parent for p in PACKAGE.rglob("__init__.py"))


def _members(package: Path) -> list[str]:
    modules = [p.stem for p in package.glob("*.py") if p.stem not in ("__init__", "__main__")]
    subpackages = [p.name for p in package.iterdir() if (p / "__init__.py").is_file()]
    return sorted(modules + subpackages)


def test_every_package_map_names_each_of_its_modules():
    unnamed = {}
    for package in _packages():
        doc = ast.get_docstring(ast.parse((package / "__init__.py").read_text())) or ""
        missing = [m for m in _members(package) if f"``{m}``" not in doc and f".{m}`" not in doc]
        if missing:
            unnamed[package.relative_to(PACKAGE.parent).as_posix()] = missing
    assert unnamed == {}


def test_no_folder_holds_more_than_fifteen_modules():
    crowded = {
        package.relative_to(PACKAGE.parent).as_posix(): len(modules)
        for package in _packages()
        if len(modules := [p for p in package.glob("*.py") if p.stem != "__init__"])
        > MAX_MODULES_PER_FOLDER
    }
    assert crowded == {}


def test_no_function_runs_over_eighty_lines():
    long = [
        f"{path.relative_to(PACKAGE.parent)}:{node.name} ({node.end_lineno - node.lineno + 1})"
        for path in PACKAGE.rglob("*.py")
        for node in ast.walk(ast.parse(path.read_text()))
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef)
        and node.end_lineno - node.lineno + 1 > MAX_FUNCTION_LINES
    ]
    assert long == []
