"""Warnings about results no real arm would give, for the terminal summary and report.md."""

from __future__ import annotations

from typing import TYPE_CHECKING

from isodesign.description.robot import RobotDescription

if TYPE_CHECKING:
    from isodesign.study import Study
    from isodesign.study.study_result import StudyResult


def _without_rotors(robot: RobotDescription) -> bool:
    return not robot.rotor_inertias.any()


def plausibility_warnings(study: Study, result: StudyResult) -> list[str]:
    """One line per finding (no ``warning:`` prefix): variants analysed with massless rotors
    (the study's own ones only when no catalogue selection supplies the drives)."""
    variants = [name for name in study.variant_names if _without_rotors(study.variant_robot(name))]
    if getattr(study.spec.sizing, "method", None) == "catalogue":
        variants = []  # the selection supplies the drives: the robot file's own are moot
    design = None if result.sizing is None else result.sizing.robot
    if design is not None and _without_rotors(design):  # the sizing's variant: the one added
        variants += [name for name in result.status_counts if name not in study.variant_names]
    if not variants:
        return []
    plural = "s" if len(variants) > 1 else ""
    return [
        f"variant{plural} {', '.join(variants)}: no joint of the robot states a rotor inertia "
        "(rotor_inertia 0), so a_iso and b_iso leave out the drives' reflected inertia G^2 J_m: "
        "values of massless rotors, an upper bound that real geared drives lower"
    ]


def plausibility_section(study: Study, result: StudyResult) -> list[str]:
    """report.md's section of :func:`plausibility_warnings` (none when there is none)."""
    found = plausibility_warnings(study, result)
    return ["", "## Plausibility", "", *(f"- {line}" for line in found)] if found else []
