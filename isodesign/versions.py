"""The installed version of a distribution, read cheaply."""

from __future__ import annotations

from importlib.metadata import distribution


def installed_version(name: str) -> str | None:
    """The ``Version`` field of an installed distribution's metadata, read from its header
    alone: ``importlib.metadata.version`` parses the whole file, long description included,
    and costs a command a few milliseconds per package.

    Raises:
        importlib.metadata.PackageNotFoundError: ``name`` is not installed.
    """
    found = distribution(name)
    text = found.read_text("METADATA") or found.read_text("PKG-INFO") or ""
    header = text.split("\n\n", 1)[0]
    for line in header.splitlines():
        key, _, value = line.partition(":")
        if key.strip().lower() == "version":
            return value.strip()
    return None
