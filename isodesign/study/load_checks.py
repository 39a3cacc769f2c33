"""Checks of a study's load keys against its tasks: the wrench levels and the payload search.

A moment (or angular acceleration) asked on a position-only task, a force on an
orientation-only one, a payload bound without the payload analysis: each is one error naming
the key.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from isodesign.description.robot import RobotDescription
from isodesign.description.task import Task
from isodesign.errors import ConfigError
from isodesign.study.study_file_schema import Levels, StudyFile

_PART_OF = {"a_iso": "linear", "f_iso": "linear", "b_iso": "angular", "m_iso": "angular"}


def level_requirement(levels: Levels | None) -> object:
    """The :class:`~isodesign.analysis.loads.requirement_rows.Requirement` of a levels block (all 0
    when absent)."""
    from isodesign.analysis.loads.requirement_rows import Requirement

    return Requirement() if levels is None else Requirement(**levels.model_dump())


def _lacking(task: Task, name: str) -> str | None:
    """The part (``"angular"``) that ``task`` lacks for level ``name``, None if it has it."""
    part = _PART_OF.get(name)
    if part is None:
        return None
    present = task.linear_rows if part == "linear" else task.angular_rows
    return None if present else part


def _check_levels(asked: Iterable[str], tasks: list[Task], prefix: str, file: Path) -> None:
    for name in asked:
        for task in tasks:
            part = _lacking(task, name)
            if part is not None:
                raise ConfigError(
                    f"the task {task} has no {part} components, so {name} cannot be required",
                    file=file,
                    key=f"{prefix}{name}",
                )


def check_loads(spec: StudyFile, robots: Iterable[RobotDescription], file: Path) -> None:
    """The load keys of ``spec`` fit the tasks of the variants' ``robots``.

    Raises:
        ConfigError: A level on a part some variant's task lacks, or a payload key without
            ``max_payload`` in ``analyses`` (the key is named).
    """
    tasks = list({str(robot.task): robot.task for robot in robots}.values())
    asks_payload = "max_payload" in spec.analyses
    if spec.max_payload is not None:
        if not asks_payload:
            raise ConfigError(
                "the levels of the payload search need max_payload in analyses",
                file=file,
                key="max_payload",
            )
        _check_levels(spec.max_payload.stated(), tasks, "max_payload.", file)
    requirements = spec.requirements
    if requirements is None:
        return
    if requirements.max_payload is not None and not asks_payload:
        raise ConfigError(
            "a bound on max_payload needs max_payload in analyses",
            file=file,
            key="requirements.max_payload",
        )
    bounded = [name for name in ("f_iso", "m_iso") if getattr(requirements, name) is not None]
    _check_levels(bounded, tasks, "requirements.", file)
    if requirements.together is not None:
        _check_levels(requirements.together.stated(), tasks, "requirements.together.", file)
