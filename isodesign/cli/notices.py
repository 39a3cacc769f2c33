"""How the command line prints the warnings of loading a file: one line each, by kind."""

from __future__ import annotations

import warnings


def warning_line(warning: warnings.WarningMessage) -> str:
    """``notice: ...`` for a stated default or simplification, ``warning: ...`` otherwise."""
    from isodesign.description.robot_file_schema import RobotFileNotice  # loaded by then: it warned

    kind = "notice" if issubclass(warning.category, RobotFileNotice) else "warning"
    return f"{kind}: {warning.message}"


def report_warnings(caught: list[warnings.WarningMessage]) -> list[str]:
    """The lines of the user warnings among ``caught`` (files read while running, e.g. a
    catalogue's rpm-looking speeds), each once; the other warnings (numpy's RuntimeWarning, a
    library's DeprecationWarning) are issued again where they arose, to the filters in force."""
    lines: list[str] = []
    for warning in caught:
        if issubclass(warning.category, UserWarning):
            lines.append(warning_line(warning))
        else:
            warnings.warn_explicit(
                warning.message, warning.category, warning.filename, warning.lineno
            )
    return list(dict.fromkeys(lines))
