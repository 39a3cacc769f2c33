"""The one exception hierarchy of isodesign.

Every error a user can cause derives from :class:`IsodesignError`; the command line turns it
into a one-line message and exit code 2. Messages say where (file, key) and how to fix.
"""

from __future__ import annotations

from pathlib import Path


class IsodesignError(Exception):
    """Base class of every error isodesign raises on purpose."""


class ConfigError(IsodesignError):
    """A robot or study file, or a command-line value, is malformed.

    Args:
        message: What is wrong and, where possible, how to fix it.
        file: The file the value came from, if any.
        key: Dotted path of the offending key inside the file (``joints.2.mass``).
    """

    def __init__(self, message: str, *, file: str | Path | None = None, key: str | None = None):
        self.file = None if file is None else str(file)
        self.key = key
        self.detail = message
        where = ": ".join(part for part in (self.file, key) if part)
        super().__init__(f"{where}: {message}" if where else message)


class ModelError(IsodesignError):
    """A robot model cannot be built or evaluated (e.g. a chain that is not serial)."""


class SolverError(IsodesignError):
    """A numerical solver failed for a reason other than infeasibility.

    A sizing that finds no design is not an error: it returns a result whose status says why
    (``infeasible`` when proven, ``solver_error`` when the solver failed).
    """

    def __init__(self, message: str, result: object | None = None):
        self.result = result
        super().__init__(message)
