"""`pip install ".[test]"` installs every third-party module the tests import, so that no test
is skipped or fails on a fresh clone for want of a package."""

from __future__ import annotations

import ast
import functools
import importlib.metadata
import importlib.util
import sys
import tomllib
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

REPO = Path(__file__).resolve().parents[2]
TESTS = REPO / "tests"


def _imported_modules(source: str) -> set[str]:
    """Top-level modules imported by ``source``, including ``pytest.importorskip("name")``."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Attribute)
            and node.func.attr == "importorskip"
            and node.args
            and isinstance(node.args[0], ast.Constant)
        ):
            names.add(str(node.args[0].value).split(".")[0])
    return names


def _installed_by(requirements: list[str]) -> set[str]:
    """The distributions ``requirements`` install, with their own requirements and extras."""
    found: set[str] = set()
    pending = [(Requirement(text), "") for text in requirements]
    while pending:
        requirement, parent_extra = pending.pop()
        marker = requirement.marker
        if marker is not None and not marker.evaluate({"extra": parent_extra}):
            continue
        key = (canonicalize_name(requirement.name), frozenset(requirement.extras))
        if key in found:
            continue
        found.add(key)
        try:
            requires = importlib.metadata.requires(requirement.name) or []
        except importlib.metadata.PackageNotFoundError:
            continue
        pending += [(Requirement(text), extra) for text in requires for extra in {"", *key[1]}]
    return {name for name, _ in found}


@functools.cache
def _top_level_distributions() -> dict[str, list[str]]:
    return importlib.metadata.packages_distributions()


def _distributions_of(module: str) -> set[str]:
    """The installed distributions providing top-level ``module``, also when it lives outside
    site-packages' top level (pinocchio's wheels put it under ``cmeel.prefix``)."""
    mapped = _top_level_distributions().get(module)
    if mapped:
        return {canonicalize_name(name) for name in mapped}
    spec = importlib.util.find_spec(module)
    if spec is None or spec.origin is None:
        return set()
    origin = Path(spec.origin).resolve()
    tail = origin.parts[-2:]
    return {
        canonicalize_name(distribution.metadata["Name"])
        for distribution in importlib.metadata.distributions()
        for file in distribution.files or []
        if file.parts[-2:] == tail and Path(distribution.locate_file(file)).resolve() == origin
    }


def test_the_test_extra_installs_every_module_the_tests_import():
    project = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]
    declared = _installed_by(project["dependencies"] + project["optional-dependencies"]["test"])
    local = {"isodesign"} | {path.stem for path in TESTS.rglob("*.py")}
    local |= {path.name for path in TESTS.rglob("*") if path.is_dir()}  # test folders
    imported = set().union(*(_imported_modules(p.read_text()) for p in TESTS.rglob("*.py")))
    third_party = imported - local - set(sys.stdlib_module_names)
    provided_by = {module: _distributions_of(module) for module in sorted(third_party)}
    missing = {
        module: sorted(names) for module, names in provided_by.items() if not names & declared
    }
    assert not missing, f"test imports missing from the test extra: {missing}"
