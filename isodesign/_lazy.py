"""Lazy re-exports for package ``__init__`` modules (PEP 562), so that importing one module of
a layer does not import the heavy dependencies of its siblings."""

from __future__ import annotations

from collections.abc import Callable
from importlib import import_module
from typing import Any


def lazy_exports(package: str, exports: dict[str, str]) -> Callable[[str], Any]:
    """A module ``__getattr__`` that imports ``package.<exports[name]>`` on first use of ``name``.

    Args:
        package: The package's ``__name__``.
        exports: Exported name -> submodule name (relative to ``package``).
    """

    def __getattr__(name: str) -> Any:
        if name not in exports:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        return getattr(import_module(f"{package}.{exports[name]}"), name)

    return __getattr__
