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
import io
import re
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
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


@dataclass(frozen=True, eq=False)
class _Table:
    """A cycle file as read: its header, its columns, the text of its lines and the line
    number of each data row (blank lines are skipped)."""

    header: list[str]
    frame: object
    text_lines: list[str]
    lines: list[int]


def joint_column(kind: str, joint: int, prismatic: bool) -> str:
    """The header of joint ``joint``'s (from 1) ``q``, ``qd`` or ``qdd`` column."""
    return f"{kind}{joint} [{_UNITS[kind][int(prismatic)]}]"


def _read_table(path: Path) -> _Table:
    import pandas as pd

    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise ConfigError(f"cannot read the cycle: {reason}", file=path) from None
    text_lines = text.splitlines()
    lines = [number for number, line in enumerate(text_lines, start=1) if line.strip()]
    if len(lines) < 3:
        raise ConfigError("a cycle needs a header row and at least 2 samples", file=path)
    try:
        frame = pd.read_csv(io.StringIO(text), skip_blank_lines=True)
    except (ValueError, pd.errors.ParserError) as error:
        detail = str(error).strip().splitlines()[-1]
        raise ConfigError(f"not a CSV table: {detail}", file=path) from None
    frame.columns = [str(name).strip() for name in frame.columns]
    return _Table(list(frame.columns), frame, text_lines, lines[1:])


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


def _numbers(path: Path, table: _Table, name: str) -> FloatArray:
    """Column ``name`` as finite floats, else a ConfigError naming the first bad line."""
    import pandas as pd

    index = table.header.index(name)
    column = table.frame.iloc[:, index]  # type: ignore[attr-defined]
    values = pd.to_numeric(column, errors="coerce").to_numpy(dtype=float, na_value=np.nan)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        line = table.lines[int(bad[0])]
        cells = next(csv.reader([table.text_lines[line - 1]]))
        cell = cells[index].strip() if index < len(cells) else ""
        raise ConfigError(f"line {line}: {cell!r} is not a finite number", file=path, key=name)
    return values


def _check_times(path: Path, t: FloatArray, lines: list[int]) -> None:
    steps = np.diff(t)
    if np.any(steps <= 0):
        row = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise ConfigError(
            f"line {lines[row]}: time {t[row]:g} s is not after the previous row's {t[row - 1]:g} s "
            "(times must be strictly increasing)",
            file=path,
            key=TIME_COLUMN,
        )


def _check_limits(
    path: Path, q: FloatArray, lines: list[int], robot: RobotDescription, hint: str | None
) -> None:
    """ConfigError naming the first line where a joint leaves its limits (a cycle the arm
    cannot run), with the degrees hint if the values look like degrees."""
    limits = robot.joint_limits
    outside = (q < limits[:, 0]) | (q > limits[:, 1])
    if not np.any(outside):
        return
    row, j = (int(i) for i in np.argwhere(outside)[0])
    sliding = bool(robot.prismatic[j])
    unit = "m" if sliding else "rad"
    raise ConfigError(
        f"line {lines[row]}: {q[row, j]:g} {unit} is outside joint {j + 1}'s limits "
        f"[{limits[j, 0]:g}, {limits[j, 1]:g}] {unit}" + (f"; {hint}" if hint else ""),
        file=path,
        key=joint_column("q", j + 1, sliding),
    )


def read_logged_cycle(
    path: str | Path, robot: RobotDescription, *, name: str | None = None
) -> Trajectory:
    """The cycle logged in the CSV file ``path`` (see the module docstring).

    Missing velocities are the derivative of a cubic spline through the positions, missing
    accelerations that of a spline through the velocities (logged or derived;
    :func:`~isodesign.duty.differentiation.differentiate`, with a warning if a derivative looks
    noisy); joint values beyond a full turn get a :class:`UnitWarning` (degrees?).

    Args:
        path: The file.
        robot: The arm (joint count and which joints are prismatic).
        name: The cycle's name; the file's stem if None.

    Raises:
        ConfigError: Unreadable file, missing column, wrong joint count or unit, a cell that is
            not a finite number, a joint value outside the joint's limits, or times not strictly
            increasing (file, column and line named).
    """
    path = Path(path)
    table = _read_table(path)
    header, lines = table.header, table.lines
    if TIME_COLUMN not in header:
        raise ConfigError(f"missing column {TIME_COLUMN!r}", file=path, key=TIME_COLUMN)
    columns = _joint_columns(path, header, robot)
    t = _numbers(path, table, TIME_COLUMN)
    _check_times(path, t, lines)

    def block(kind: str) -> FloatArray | None:
        names = [joint_column(kind, j, bool(s)) for j, s in enumerate(robot.prismatic, start=1)]
        if names[0] not in columns:
            return None
        return np.column_stack([_numbers(path, table, c) for c in names])

    q = block("q")
    assert q is not None
    hint = degrees_hint(robot, q, "convert them to radians")
    _check_limits(path, q, lines, robot, hint)
    if hint:
        warnings.warn(f"{path}: {hint}", UnitWarning, stacklevel=2)
    qd, qdd = block("qd"), block("qdd")
    if qd is None:
        qd = differentiate(t, q, f"{path}: q")
    if qdd is None:
        qdd = differentiate(t, qd, f"{path}: qd")
    payload = None
    if PAYLOAD_COLUMN in header:
        payload = _numbers(path, table, PAYLOAD_COLUMN)
        if np.any(payload < 0):
            row = int(np.flatnonzero(payload < 0)[0])
            raise ConfigError(
                f"line {lines[row]}: payload mass {payload[row]:g} kg must be >= 0",
                file=path,
                key=PAYLOAD_COLUMN,
            )
    return Trajectory(name or path.stem, t, q, qd, qdd, payload)


def write_trajectory_csv(
    trajectory: Trajectory,
    path: str | Path,
    prismatic: FloatArray | None = None,
    extra: Sequence[tuple[str, FloatArray]] = (),
) -> Path:
    """Write ``trajectory`` to ``path`` in the format :func:`read_logged_cycle` reads.

    Args:
        prismatic: (n,) True for the prismatic joints (their columns in m); none if None.
        extra: More ``(header, (N,) values)`` columns after those (the reader ignores them).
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
    for name, values in extra:
        header.append(name)
        blocks.append(np.asarray(values, dtype=float).reshape(-1, 1))
    table = np.hstack(blocks)
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(header)
        writer.writerows([repr(float(v)) for v in row] for row in table)
    return path
