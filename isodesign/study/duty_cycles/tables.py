"""The duty-cycle tables of a study: ``duty_cycle.csv`` (one row per variant, cycle and joint)
and ``trajectories/<cycle>.csv`` (the samples and the joint torques).

In ``duty_cycle.csv`` every rating has its value and its utilisation (demand over rating); a
rating the drive does not state is an empty cell and is named in ``not_rated``. ``margin`` is
``1 - utilisation`` of the binding (highest-utilisation) check.

A trajectory file has the columns of a logged cycle (it reads back as one) and the joint
torques ``tau1 [N*m]`` ..; where the variants' torques differ (their tool, payload or sized
drives), one set per variant, ``tau1@<variant> [N*m]``.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from isodesign.atomic import atomic_write_text
from isodesign.duty.cycle_csv import write_trajectory_csv
from isodesign.study.duty_cycles.evaluation import StudyDuty, VariantCycle
from isodesign.study.study_file_reader import Study

STATISTICS = (
    ("peak_torque [N*m]", "peak_torque"),
    ("peak_torque_time [s]", "peak_torque_time"),
    ("rms_torque [N*m]", "rms_torque"),
    ("average_torque [N*m]", "cubic_mean_torque"),
    ("max_speed [rad/s]", "max_speed"),
    ("mean_speed [rad/s]", "mean_speed"),
    ("energy [J]", "positive_work"),
    ("regenerated_energy [J]", "regenerated_work"),
)
"""Column and :class:`~isodesign.duty.statistics.JointCycleStatistics` field of each statistic."""

RATINGS = (
    ("peak_torque", "repeated_peak_torque [N*m]", "peak_utilisation [-]"),
    ("rms_torque", "rated_torque [N*m]", "rms_utilisation [-]"),
    ("max_speed", "max_speed_rating [rad/s]", "speed_utilisation [-]"),
    ("average_torque", "average_torque_limit [N*m]", "average_torque_utilisation [-]"),
    ("voltage", "bus_voltage [V]", "voltage_utilisation [-]"),
    ("winding_temperature", "max_winding_temperature [degC]", "temperature_utilisation [-]"),
)
"""Check criterion, rating column and utilisation column."""

ELECTRICAL = (
    ("peak_current [A]", "peak_current"),
    ("rms_current [A]", "rms_current"),
    ("voltage_margin [V]", "voltage_margin"),
)

DUTY_COLUMNS = (
    "variant",
    "cycle",
    "joint",
    *(name for name, _ in STATISTICS),
    *(name for name, _ in ELECTRICAL),
    "peak_winding_temperature [degC]",
    *(column for _, rating, share in RATINGS for column in (rating, share)),
    "binding_rating",
    "utilisation [-]",
    "margin [-]",
    "not_rated",
)


def duty_rows(evaluated: Sequence[VariantCycle]) -> list[dict[str, object]]:
    """One row per variant, cycle and joint (see the module docstring); numbers in SI units,
    ``""`` where not known."""
    rows = []
    for item in evaluated:
        for joint, not_rated in zip(item.result.joints, item.not_rated, strict=True):
            s, e, th = joint.statistics, joint.electrical, joint.thermal
            row: dict[str, object] = {
                "variant": item.variant,
                "cycle": item.result.statistics.cycle,
                "joint": s.joint,
            }
            row.update({column: getattr(s, name) for column, name in STATISTICS})
            row.update(
                {column: "" if e is None else getattr(e, name) for column, name in ELECTRICAL}
            )
            row["peak_winding_temperature [degC]"] = "" if th is None else th.peak_temperature
            checks = {check.criterion: check for check in joint.checks}
            for criterion, rating, share in RATINGS:
                check = checks.get(criterion)
                row[rating] = "" if check is None else check.limit
                row[share] = "" if check is None else check.utilisation
            binding = joint.limiting
            row["binding_rating"] = "" if binding is None else binding.criterion
            row["utilisation [-]"] = "" if binding is None else binding.utilisation
            row["margin [-]"] = "" if binding is None else 1.0 - binding.utilisation
            row["not_rated"] = ";".join(not_rated)
            rows.append(row)
    return rows


def _cell(value: object, float_format: str) -> str:
    return float_format % value if isinstance(value, float) else str(value)


def write_duty_table(path: Path, evaluated: Sequence[VariantCycle], float_format: str) -> Path:
    """Write ``duty_cycle.csv`` atomically with the study's float format."""
    stream = io.StringIO()
    writer = csv.writer(stream, lineterminator="\n")
    writer.writerow(DUTY_COLUMNS)
    for row in duty_rows(evaluated):
        writer.writerow(_cell(row[column], float_format) for column in DUTY_COLUMNS)
    atomic_write_text(path, stream.getvalue())
    return path


def _torque_sets(evaluated: Sequence[VariantCycle]) -> list[tuple[str, np.ndarray]]:
    """(suffix, torque) per distinct torque of one cycle's variants: one set without a
    suffix when every variant's torque is the same."""
    first = evaluated[0].result.torques.torque
    if all(np.array_equal(item.result.torques.torque, first) for item in evaluated[1:]):
        return [("", first)]
    return [(f"@{item.variant}", item.result.torques.torque) for item in evaluated]


def write_trajectory_table(
    path: Path, evaluated: Sequence[VariantCycle], prismatic: Sequence[bool]
) -> Path:
    """Write one cycle's ``trajectories/<cycle>.csv`` (its evaluations on every variant)."""
    extra = [
        (f"tau{j}{suffix} [{'N' if sliding else 'N*m'}]", torque[:, j - 1])
        for suffix, torque in _torque_sets(evaluated)
        for j, sliding in enumerate(prismatic, start=1)
    ]
    path.parent.mkdir(parents=True, exist_ok=True)
    trajectory = evaluated[0].result.torques.trajectory
    return write_trajectory_csv(trajectory, path, np.asarray(prismatic, dtype=bool), extra)


def write_duty_tables(study: Study, duty: StudyDuty, out: Path) -> dict[str, Path]:
    """``duty_cycle.csv`` and one ``trajectories/<cycle>.csv`` per cycle, by role
    (``duty_cycle``, ``trajectory_<cycle>``); nothing without cycles."""
    if not duty.cycles:
        return {}
    files = {
        "duty_cycle": write_duty_table(
            out / "duty_cycle.csv", duty.cycles, study.spec.output.float_format
        )
    }
    for cycle in study.duty_cycles:
        evaluated = [item for item in duty.cycles if item.result.torques.trajectory is cycle]
        files[f"trajectory_{cycle.name}"] = write_trajectory_table(
            out / "trajectories" / f"{cycle.name}.csv", evaluated, study.robot.prismatic.tolist()
        )
    return files
