"""How the command line prints the warnings of loading a file: one line each, by kind."""

from __future__ import annotations

import warnings


def warning_line(warning: warnings.WarningMessage) -> str:
    """``notice: ...`` for a stated default or simplification, ``warning: ...`` otherwise."""
    from isodesign.description.robot_file_schema import RobotFileNotice  # loaded by then: it warned

    kind = "notice" if issubclass(warning.category, RobotFileNotice) else "warning"
    return f"{kind}: {warning.message}"
