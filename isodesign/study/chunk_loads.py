"""The loads of one chunk: wrench capability, largest payload, combined requirement, a-f and
b-m curves, as summary columns and table cells (the isotropy of :mod:`isodesign.study.chunks`
comes first).

The wrench capability is static: it is written at every configuration within the joint limits,
singular ones included. The payload and the combined requirement are computed only when the
study asks for them (each needs the joint-space terms again).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.columns import PAYLOAD_COLUMNS
from isodesign.analysis.faces import face_joints, joint_label
from isodesign.analysis.status import Status
from isodesign.description.robot import RobotDescription
from isodesign.study.outputs.csv_text import Column

if TYPE_CHECKING:
    from isodesign.analysis.loads.requirement_rows import CapabilityRows
    from isodesign.analysis.loads.wrench import WrenchCapability

WRENCH_FLOATS = ("f_iso", "m_iso")
WRENCH_JOINTS = ("f_limit_joint", "m_limit_joint")
"""The wrench capability's summary columns: limiting *actuators* (not faces), defined at every
configuration within the joint limits, singular ones included (statics need no inverse)."""

PAYLOAD = "max_payload"
PAYLOAD_ROW = "payload_limit_row"
"""The payload's summary columns: the mass [kg] and the failing row just above it."""
TOGETHER = ("together_margin", "together_row")
"""The combined requirement's summary columns: the smallest row margin [-] (NaN where
singular) and its row, from 1 (:func:`row_labels`)."""

WRENCH_CURVE_HEADER = (
    "variant",
    "config_id",
    "curve",
    "vertex",
    "f [N]",
    "a [m/s^2]",
    "m [N*m]",
    "b [rad/s^2]",
    "limit_joint",
)
"""Columns of wrench_curve.csv (long form, one row per vertex): an ``a-f`` vertex fills f and a,
a ``b-m`` vertex m and b, the other pair left empty."""


def actuator_labels(robot: RobotDescription) -> tuple[str, ...]:
    """The labels of the wrench's limiting-actuator codes: ``"0"``, ``"1"`` ... ``"n"``."""
    return tuple(str(k) for k in range(robot.dof + 1))


def row_labels(robot: RobotDescription) -> tuple[str, ...]:
    """The labels of the combined requirement's row codes (0: none): the faces' actuators, then
    for a redundant arm one holding row per actuator
    (:func:`~isodesign.analysis.loads.requirement_rows.capability_rows`)."""
    joints = face_joints(robot.dof, robot.task.dimension)
    if robot.task.dimension < robot.dof:
        joints = joints + tuple((i + 1,) for i in range(robot.dof))
    return ("0", *(joint_label(j) for j in joints))


@dataclass(frozen=True, eq=False)
class DesignLoads:
    """The load results of one design's variants on a chunk's configurations within limits.

    Attributes:
        payload: Per variant, the (2, N) largest payload [kg] and its limiting row (the failing
            row just above it, :func:`row_labels`' code) (None: not asked).
        rows: Per variant, the requirement rows (None: neither curves nor a combined
            requirement asked).
    """

    payload: list[NDArray[np.float64] | None]
    rows: list[CapabilityRows | None]


def design_loads(
    robot: RobotDescription,
    q: NDArray[np.float64],
    bounds: list[tuple[NDArray[np.float64], NDArray[np.float64]]],
    weights: NDArray[np.float64],
    *,
    payload_levels: tuple[float, ...] | None,
    with_rows: bool,
) -> DesignLoads:
    """The payloads and requirement rows of ``robot`` at ``q`` (N, n) [rad] under each pair of
    bounds [N*m], evaluated once per design."""
    payload: list[NDArray[np.float64] | None] = [None] * len(bounds)
    rows: list[CapabilityRows | None] = [None] * len(bounds)
    if payload_levels is not None and q.shape[0]:
        from isodesign.analysis.loads.payload import max_payloads_of_variants
        from isodesign.analysis.loads.requirement_rows import LEVELS, Requirement

        levels = Requirement(**dict(zip(LEVELS, payload_levels, strict=True)))
        found = max_payloads_of_variants(robot, q, levels, bounds, weights=weights)
        payload = [np.stack([batch.max_payload, batch.limit_row]) for batch in found]
    if with_rows and q.shape[0]:
        from isodesign.analysis.loads.requirement_rows import rows_of_joint_space
        from isodesign.dynamics.compiled import compiled_model

        js = compiled_model(robot).evaluate(q)
        rows = [rows_of_joint_space(js, robot.task, lo, hi, weights) for lo, hi in bounds]
    return DesignLoads(payload, rows)


def load_summary(
    wrench: WrenchCapability | None,
    payload: NDArray[np.float64] | None,
    rows: CapabilityRows | None,
    together: tuple[float, ...] | None,
    inside: NDArray[np.intp],
    count: int,
    with_payload: bool,
) -> dict[str, NDArray[Any]]:
    """The load summary columns of one variant over a chunk of ``count`` rows, the results
    holding those of the configurations ``inside`` the joint limits."""
    columns: dict[str, NDArray[Any]] = {k: np.full(count, np.nan) for k in WRENCH_FLOATS}
    columns.update({k: np.zeros(count, dtype=np.int16) for k in WRENCH_JOINTS})
    if wrench is not None:
        for k in (*WRENCH_FLOATS, *WRENCH_JOINTS):
            columns[k][inside] = getattr(wrench, k)
    if with_payload:
        columns[PAYLOAD] = np.full(count, np.nan)
        columns[PAYLOAD_ROW] = np.zeros(count, dtype=np.int16)
        if payload is not None:
            columns[PAYLOAD][inside] = payload[0]
            columns[PAYLOAD_ROW][inside] = payload[1]
    if together is not None:
        columns[TOGETHER[0]] = np.full(count, np.nan)
        columns[TOGETHER[1]] = np.zeros(count, dtype=np.int16)
        if rows is not None:
            from isodesign.analysis.loads.requirement_rows import LEVELS, Requirement

            asked = Requirement(**dict(zip(LEVELS, together, strict=True)))
            margins = rows.margins(asked)
            margin = margins.min(axis=1)
            margin[rows.singular] = np.nan
            columns[TOGETHER[0]][inside] = margin
            columns[TOGETHER[1]][inside] = np.where(
                rows.singular, 0, np.argmin(np.nan_to_num(margins, nan=np.inf), axis=1) + 1
            )
    return columns


def load_cells(
    columns: dict[str, NDArray[Any]], status: NDArray[np.int8], labels: tuple[str, ...]
) -> list[Column]:
    """The load cells of isotropy.csv (after ``status``): empty outside the joint limits, where
    the task lacks the part (NaN) and where no actuator limits."""
    inside = status != Status.OUT_OF_LIMITS.code
    cells = []
    for value, joint in zip(WRENCH_FLOATS, WRENCH_JOINTS, strict=True):
        cells.append(Column.floats(columns[value], inside))
        cells.append(Column.label(columns[joint], labels, inside & (columns[joint] > 0)))
    if PAYLOAD in columns:
        cells += [Column.floats(columns[name], inside) for name in PAYLOAD_COLUMNS]
    return cells


def wrench_curve_rows(
    rows: CapabilityRows | None,
    local: NDArray[np.intp],
    config_id: NDArray[np.int64],
    name: str,
    fmt: str,
) -> bytes:
    """wrench_curve.csv rows of one variant: the a-f and b-m curves of the configurations
    ``local`` (indices into ``rows``), ``config_id`` theirs."""
    from isodesign.analysis.loads.trade_off import wrench_curves

    if rows is None or local.size == 0:
        return b""
    lines = []
    for position, cid in zip(local.tolist(), config_id.tolist(), strict=True):
        for curve in wrench_curves(rows, position):
            for k, v in enumerate(curve.vertices):
                pair = f"{fmt % v.x},{fmt % v.y}"
                cells = f"{pair},," if curve.name == "a-f" else f",,{pair}"
                lines.append(f"{name},{cid},{curve.name},{k},{cells},{v.limit_joint}")
    return ("\n".join(lines) + "\n").encode() if lines else b""
