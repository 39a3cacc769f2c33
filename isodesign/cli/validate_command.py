"""``isodesign validate FILE...``: check robot, study and catalogue files without running anything.

A robot file has a ``joints``, ``dh`` or ``urdf`` key, a study file ``configurations`` or
``analyses``, a catalogue is a ``.csv`` file; a built-in robot name (``puma560``) is checked
too. Each bad
file gives one line ``error: FILE: key.path: what is wrong`` on stderr; exit 2 if any is bad
(the last error is raised, so the command line prints it and sets the code).
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from typing import Annotated

import typer

from isodesign.cli.notices import warning_line
from isodesign.cli.wording import counted
from isodesign.errors import ConfigError


def validate_file(path: Path) -> str:
    """Validate one robot, study or catalogue file; a one-line description of it.

    Raises:
        ConfigError: The file is invalid or of neither kind.
    """
    from isodesign.description import builtin_robot_names, validate_robot_file
    from isodesign.study.study_file_reader import load_study, read_yaml  # the schemas: pydantic

    if not path.exists() and str(path) in builtin_robot_names():
        robot = validate_robot_file(str(path))
        return f"built-in robot {robot.name!r}, {robot.dof} joints"
    if path.suffix.lower() == ".csv":
        from isodesign.sizing.catalogue.parts import check_catalogue_file

        return check_catalogue_file(path)
    data = read_yaml(path)
    # a URDF robot file may leave out `joints` (the actuators then default to the URDF's)
    if isinstance(data, dict) and ("joints" in data or "dh" in data or "urdf" in data):
        robot = validate_robot_file(path)
        return f"robot {robot.name!r}, {counted(robot.dof, 'joint')}"
    if isinstance(data, dict) and ("configurations" in data or "analyses" in data):
        study = load_study(path)
        return (
            f"study {study.name!r}, {counted(study.configurations.count, 'configuration')}, "
            f"variants {', '.join(study.variant_names)}"
        )
    raise ConfigError(
        "neither a robot file (has `joints`) nor a study file (has `configurations`)", file=path
    )


def validate(
    files: Annotated[
        list[Path],
        typer.Argument(help="Robot and study files (YAML), catalogues (CSV)."),
    ],
) -> None:
    """Check robot, study and catalogue files; exit 0 when all are valid, 2 otherwise."""
    failures: list[ConfigError] = []
    for path in files:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            try:
                text = validate_file(path)
            except ConfigError as error:
                failures.append(error)
                if len(failures) > 1:
                    print(f"error: {failures[-2]}", file=sys.stderr)
                continue
        for warning in caught:
            print(warning_line(warning), file=sys.stderr)
        print(f"{path}: ok ({text})")
    if failures:
        # the command line prints the last one and exits with code 2
        raise failures[-1]
