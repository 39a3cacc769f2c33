"""Cycles as CSV files: one row per sample, units in the headers.

Columns: ``t [s]``, ``q1 [rad]`` .. ``qn [rad]`` (``[m]`` for a prismatic joint) and, optional,
``qd1 [rad/s]`` .. (``[m/s]``), ``qdd1 [rad/s^2]`` .. (``[m/s^2]``) and ``payload [kg]``; other
columns are ignored. A logged cycle is evaluated at its own samples; its rows span one period
(the last row is the first instant of the next repetition, see
:mod:`isodesign.duty.trajectory`). :func:`write_trajectory_csv` writes the same format, so a
generated cycle reads back as it was.
"""

from __future__ import annotations

import csv
import re
import warnings
from pathlib import Path

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.description.units import UnitWarning, degrees_hint
from isodesign.duty.differentiation import differentiate
from isodesign.duty.trajectory import Trajectory
from isodesign.errors import ConfigError

TIME_COLUMN = "t [s]"
PAYLOAD_COLUMN = "payload [kg]"
_UNITS = {"q": ("rad", "m"), "qd": ("rad/s", "m/s"), "qdd": ("rad/s^2", "m/s^2")}
_JOINT_COLUMN = re.compile(r"^(qdd|qd|q)(\d+)\s*\[(.*)\]$")


def joint_column(kind: str, joint: int, prismatic: bool) -> str:
    """The header of joint ``joint``'s (from 1) ``q``, ``qd`` or ``qdd`` column."""
    return f"{kind}{joint} [{_UNITS[kind][int(prismatic)]}]"


def _read_rows(path: Path) -> tuple[list[str], list[list[str]]]:
    try:
        with open(path, newline="") as stream:
            rows = list(csv.reader(stream))
    except OSError as error:
        raise ConfigError(f"cannot read the cycle: {error.strerror}", file=path) from None
    rows = [row for row in rows if any(cell.strip() for cell in row)]
    if len(rows) < 3:
        raise ConfigError("a cycle needs a header row and at least 2 samples", file=path)
    return [cell.strip() for cell in rows[0]], rows[1:]


def _joint_columns(path: Path, header: list[str], robot: RobotDescription) -> dict[str, int]:
    """Header -> column index of the joint columns, after checking their count and units."""
    found: dict[str, dict[int, tuple[str, int]]] = {kind: {} for kind in _UNITS}
    for index, name in enumerate(header):
        match = _JOINT_COLUMN.match(name)
        if match:
            kind, joint, unit = match.group(1), int(match.group(2)), match.group(3).strip()
            found[kind][joint] = (unit, index)
    columns: dict[str, int] = {}
    for kind, joints in found.items():
        if kind != "q" and not joints:
            continue
        last = max(joints, default=0)
        if last > robot.dof or (kind == "q" and last < robot.dof):
            raise ConfigError(
                f"columns {kind}1..{kind}{last} give {last} joints, robot "
                f"{robot.name!r} has {robot.dof}",
                file=path,
                key=f"{kind}{last}" if last else kind,
            )
        for joint, sliding in enumerate(robot.prismatic, start=1):
            expected = joint_column(kind, joint, bool(sliding))
            if joint not in joints:
                raise ConfigError(f"missing column {expected!r}", file=path, key=expected)
            unit, index = joints[joint]
            if f"{kind}{joint} [{unit}]" != expected:
                raise ConfigError(
                    f"unit [{unit}] given, the column must be {expected!r} (SI units, radians)",
                    file=path,
                    key=header[index],
                )
            columns[expected] = index
    return columns


def _numbers(path: Path, rows: list[list[str]], name: str, index: int) -> FloatArray:
    values = np.empty(len(rows))
    for row_number, row in enumerate(rows):
        cell = row[index].strip() if index < len(row) else ""
        try:
            values[row_number] = float(cell)
        except ValueError:
            values[row_number] = np.nan
        if not np.isfinite(values[row_number]):
            raise ConfigError(
                f"line {row_number + 2}: {cell!r} is not a finite number", file=path, key=name
            )
    return values


def _check_times(path: Path, t: FloatArray) -> None:
    steps = np.diff(t)
    if np.any(steps <= 0):
        row = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise ConfigError(
            f"line {row + 2}: time {t[row]:g} s is not after the previous row's {t[row - 1]:g} s "
            "(times must be strictly increasing)",
            file=path,
            key=TIME_COLUMN,
        )


def read_logged_cycle(
    path: str | Path, robot: RobotDescription, *, name: str | None = None
) -> Trajectory:
    """The cycle logged in the CSV file ``path`` (see the module docstring).

    Missing velocities and accelerations are differentiated
    (:func:`~isodesign.duty.differentiation.differentiate`: a cubic spline, with a warning if the
    result looks noisy); joint values beyond a full turn get a :class:`UnitWarning` (degrees?).

    Args:
        path: The file.
        robot: The arm (joint count and which joints are prismatic).
        name: The cycle's name; the file's stem if None.

    Raises:
        ConfigError: Unreadable file, missing column, wrong joint count or unit, a cell that is
            not a finite number, or times not strictly increasing (file, column and line named).
    """
    path = Path(path)
    header, rows = _read_rows(path)
    if TIME_COLUMN not in header:
        raise ConfigError(f"missing column {TIME_COLUMN!r}", file=path, key=TIME_COLUMN)
    columns = _joint_columns(path, header, robot)
    t = _numbers(path, rows, TIME_COLUMN, header.index(TIME_COLUMN))
    _check_times(path, t)

    def block(kind: str) -> FloatArray | None:
        names = [joint_column(kind, j, bool(s)) for j, s in enumerate(robot.prismatic, start=1)]
        if names[0] not in columns:
            return None
        return np.column_stack([_numbers(path, rows, c, columns[c]) for c in names])

    q = block("q")
    assert q is not None
    hint = degrees_hint(robot, q, "convert them to radians")
    if hint:
        warnings.warn(f"{path}: {hint}", UnitWarning, stacklevel=2)
    qd, qdd = block("qd"), block("qdd")
    if qd is None:
        qd = differentiate(t, q, f"{path}: q")
    if qdd is None:
        qdd = differentiate(t, qd, f"{path}: qd")
    payload = None
    if PAYLOAD_COLUMN in header:
        payload = _numbers(path, rows, PAYLOAD_COLUMN, header.index(PAYLOAD_COLUMN))
        if np.any(payload < 0):
            raise ConfigError("payload masses must be >= 0 kg", file=path, key=PAYLOAD_COLUMN)
    return Trajectory(name or path.stem, t, q, qd, qdd, payload)


def write_trajectory_csv(
    trajectory: Trajectory, path: str | Path, prismatic: FloatArray | None = None
) -> Path:
    """Write ``trajectory`` to ``path`` in the format :func:`read_logged_cycle` reads.

    Args:
        prismatic: (n,) True for the prismatic joints (their columns in m); none if None.
    """
    path = Path(path)
    sliding = np.zeros(trajectory.dof, dtype=bool) if prismatic is None else np.asarray(prismatic)
    header = [TIME_COLUMN]
    blocks = [trajectory.t[:, None]]
    for kind, values in (("q", trajectory.q), ("qd", trajectory.qd), ("qdd", trajectory.qdd)):
        header += [joint_column(kind, j, bool(s)) for j, s in enumerate(sliding, start=1)]
        blocks.append(values)
    if trajectory.payload is not None:
        header.append(PAYLOAD_COLUMN)
        blocks.append(trajectory.payload[:, None])
    table = np.hstack(blocks)
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(header)
        writer.writerows([repr(float(v)) for v in row] for row in table)
    return path
