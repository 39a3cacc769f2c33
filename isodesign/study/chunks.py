"""The unit of parallel work: one chunk of configurations, plain data in, table rows out.

A :class:`ChunkTask` holds only plain data (the robot as :meth:`RobotDescription.to_dict`,
bounds as lists, the configuration block's recipe), so it pickles to any process or Dask
worker. :func:`run_chunk` evaluates the operational terms once per design and runs the
isotropy analysis of every variant on them; it returns the formatted CSV rows (formatting
in the workers keeps the merge cheap and the bytes independent of the backend) and compact
numeric columns for the report, the plots and the requirements gate.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.columns import ISOTROPY_COLUMNS
from isodesign.analysis.faces import face_joints, joint_label
from isodesign.analysis.status import STATUSES, Status, defined_codes
from isodesign.description.robot import RobotDescription
from isodesign.description.task import Task
from isodesign.study.blocks import make_block
from isodesign.study.chunk_loads import (
    actuator_labels,
    design_loads,
    load_cells,
    load_summary,
    wrench_curve_rows,
)
from isodesign.study.outputs.chunk_summaries import Summary
from isodesign.study.outputs.csv_text import Column, TextCells, csv_cells, csv_rows

if TYPE_CHECKING:
    from isodesign.analysis.isotropy import IsotropyBatch

__all__ = ["STATUSES"]  # the numeric summaries store the index into it

SUMMARY_FLOATS = ("a_iso", "b_iso", "e_max", "kappa_Ev", "kappa_Ew")
SUMMARY_JOINTS = ("a_limit_joint", "b_limit_joint", "e_limit_joint")
_ROBOTS: dict[str, RobotDescription] = {}
"""Per-process cache of rebuilt robots, so the compiled-model cache sees one object per design."""


@dataclass(frozen=True)
class DesignTask:
    """One robot design and the torque-bound variants analysed on it.

    Attributes:
        robot: ``RobotDescription.to_dict()`` of the design.
        fingerprint: Its ``fingerprint()`` and task (the key of the per-process robot cache).
        variants: ``(name, lower, upper)`` with joint-side bounds [N*m] per joint.
    """

    robot: dict[str, Any]
    fingerprint: str
    variants: tuple[tuple[str, tuple[float, ...], tuple[float, ...]], ...]


@dataclass(frozen=True)
class ChunkTask:
    """Everything a worker needs to compute one chunk (plain, picklable data).

    Attributes:
        index: Chunk number, 0-based.
        start: First config_id.
        stop: One past the last config_id.
        configurations: Block recipe (:meth:`ConfigurationSet.block_spec`).
        designs: The designs and their variants.
        weights: (6,) velocity weights.
        ab_curve: Whether to compute the a-b curves.
        ab_curve_limit: Only configurations with ``config_id`` below this get a curve (a-b
            and wrench curves).
        float_format: printf format of the floats.
        wrench_curve: Whether to compute the a-f and b-m curves.
        payload_levels: The levels (``a_iso, b_iso, f_iso, m_iso, e_max``) the largest payload
            must allow, None for no payload column.
        together: The levels of the combined requirement, None for none.
    """

    index: int
    start: int
    stop: int
    configurations: dict[str, Any]
    designs: tuple[DesignTask, ...]
    weights: tuple[float, ...]
    ab_curve: bool
    ab_curve_limit: int | None
    float_format: str
    wrench_curve: bool = False
    payload_levels: tuple[float, ...] | None = None
    together: tuple[float, ...] | None = None


@dataclass(frozen=True)
class ChunkResult:
    """The rows and numbers of one chunk.

    Attributes:
        index: Chunk number.
        isotropy_rows: Per variant, the isotropy.csv rows (no header), UTF-8.
        ab_curve_rows: Per variant, the ab_curve.csv rows (no header), UTF-8.
        summary: Per variant, its numeric columns (:data:`~isodesign.study.outputs.chunk_summaries.Summary`).
        seconds: Compute time in the worker [s].
        wrench_curve_rows: Per variant, the wrench_curve.csv rows (no header), UTF-8.
    """

    index: int
    isotropy_rows: dict[str, bytes]
    ab_curve_rows: dict[str, bytes]
    summary: Summary = field(repr=False)
    seconds: float = 0.0
    wrench_curve_rows: dict[str, bytes] = field(default_factory=dict)


def _robot(design: DesignTask) -> RobotDescription:
    robot = _ROBOTS.get(design.fingerprint)
    if robot is None:
        robot = RobotDescription.from_dict(design.robot)
        _ROBOTS[design.fingerprint] = robot
    return robot


def _summary_columns(
    result: IsotropyBatch | None, inside: NDArray[np.intp], count: int
) -> dict[str, NDArray[Any]]:
    """Summary columns of one variant over a chunk of ``count`` rows, ``result`` holding those
    of the configurations ``inside`` the joint limits."""
    columns: dict[str, NDArray[Any]] = {k: np.full(count, np.nan) for k in SUMMARY_FLOATS}
    columns.update({k: np.zeros(count, dtype=np.int16) for k in SUMMARY_JOINTS})
    status = np.full(count, Status.OUT_OF_LIMITS.code, dtype=np.int8)
    if result is not None:
        for k in (*SUMMARY_FLOATS, *SUMMARY_JOINTS):
            columns[k][inside] = getattr(result, k)
        labels = np.asarray(result.status)
        codes = np.zeros(labels.shape[0], dtype=np.int8)
        for code, label in enumerate(STATUSES):
            codes[labels == label] = code
        status[inside] = codes
    for k in SUMMARY_JOINTS:
        columns[k][~defined_codes(status)] = 0
    columns["status"] = status
    return columns


def face_labels(robot: RobotDescription) -> tuple[str, ...]:
    """The limiting-joint labels indexed by the summaries' ``*_limit_joint`` codes (0: none)."""
    return ("0", *(joint_label(j) for j in face_joints(robot.dof, robot.task.dimension)))


def _isotropy_rows(
    name: str,
    ids: NDArray[np.int64],
    joint_values: TextCells,
    columns: dict[str, NDArray[Any]],
    fmt: str,
    labels: tuple[str, ...],
    task: Task,
    actuators: tuple[str, ...],
) -> bytes:
    """isotropy.csv rows of one variant, columns in the order of ``isotropy_columns``;
    ``actuators`` label the wrench's limiting actuators."""
    defined = defined_codes(columns["status"])
    absent = {"a_limit_joint": not task.linear_rows, "b_limit_joint": not task.angular_rows}
    table = [Column.constant(name, ids.shape[0]), Column.ints(ids), Column.text(joint_values)]
    for column in ISOTROPY_COLUMNS:
        if column == "status":
            table.append(Column.label(columns[column], [s.value for s in STATUSES]))
        elif column in SUMMARY_JOINTS:
            valid = defined & (not absent.get(column, False))
            table.append(Column.label(columns[column], labels, valid))
        else:
            table.append(Column.floats(columns[column], defined))
    table += load_cells(columns, columns["status"], actuators)
    return csv_rows(table, fmt)


def run_chunk(task: ChunkTask) -> ChunkResult:
    """Compute the chunk ``task`` (runs in a worker process; imports the dynamics lazily): its
    rows and summaries, per variant."""
    from isodesign.analysis.isotropy import isotropy_and_wrench_of_variants

    began = time.perf_counter()
    block = make_block(task.configurations, task.start, task.stop)
    count = block.q.shape[0]
    fmt = task.float_format
    inside = np.flatnonzero(block.in_limits)
    per_row = block.q if block.extra is None else np.column_stack([block.q, block.extra])
    joint_values = csv_cells([Column.floats(column) for column in per_row.T], fmt)
    weights = np.asarray(task.weights, dtype=float)

    isotropy_rows: dict[str, bytes] = {}
    ab_rows: dict[str, bytes] = {}
    wrench_rows: dict[str, bytes] = {}
    summary: dict[str, dict[str, NDArray[Any]]] = {}
    for design in task.designs:
        robot = _robot(design)
        bounds = [(np.asarray(lower), np.asarray(upper)) for _, lower, upper in design.variants]
        op = None
        results: Sequence[IsotropyBatch | None] = [None] * len(bounds)
        wrenches: list[Any] = [None] * len(bounds)
        if inside.size:
            # the torque bounds scale the forms' eigenvalues, not their vectors: the faces and
            # the eigenvalues any variant's e_max may need are computed once per design
            op, results, wrenches = isotropy_and_wrench_of_variants(
                robot, block.q[inside], bounds, weights
            )
        loads = design_loads(
            robot,
            block.q[inside],
            bounds,
            weights,
            payload_levels=task.payload_levels,
            with_rows=task.wrench_curve or task.together is not None,
        )
        labels, actuators = face_labels(robot), actuator_labels(robot)
        for k, ((name, _, _), (lo, hi), result) in enumerate(
            zip(design.variants, bounds, results, strict=True)
        ):
            summary[name] = _summary_columns(result, inside, count)
            summary[name].update(
                load_summary(
                    wrenches[k],
                    loads.payload[k],
                    loads.rows[k],
                    task.together,
                    inside,
                    count,
                    task.payload_levels is not None,
                )
            )
            isotropy_rows[name] = _isotropy_rows(
                name,
                block.config_id,
                joint_values,
                summary[name],
                fmt,
                labels,
                robot.task,
                actuators,
            )
            status = summary[name]["status"]
            if task.ab_curve:
                ab_rows[name] = _ab_curve_rows(
                    task, op, inside, status, block.config_id, name, lo, hi
                )
            if task.wrench_curve:
                local = _curve_configurations(task, inside, status, block.config_id)
                wrench_rows[name] = wrench_curve_rows(
                    loads.rows[k], local, block.config_id[inside][local], name, fmt
                )
    seconds = time.perf_counter() - began
    return ChunkResult(task.index, isotropy_rows, ab_rows, summary, seconds, wrench_rows)


def _curve_configurations(
    task: ChunkTask,
    inside: NDArray[np.intp],
    status: NDArray[np.int8],
    config_id: NDArray[np.int64],
) -> NDArray[np.intp]:
    """Indices into ``inside`` of the configurations that get curves: status ok, config_id
    below the study's curve limit."""
    local = np.flatnonzero(status[inside] == Status.OK.code)
    if task.ab_curve_limit is not None:
        local = local[config_id[inside][local] < task.ab_curve_limit]
    return local


def _ab_curve_rows(
    task: ChunkTask,
    op: Any,
    inside: NDArray[np.intp],
    status: NDArray[np.int8],
    config_id: NDArray[np.int64],
    name: str,
    lower: NDArray[np.float64],
    upper: NDArray[np.float64],
) -> bytes:
    from isodesign.analysis.ab_curve import ab_curves
    from isodesign.analysis.normalise import normalise

    if op is None:
        return b""
    local = _curve_configurations(task, inside, status, config_id)
    if local.size == 0:
        return b""
    curves = ab_curves(normalise(op.take(local), lower, upper))
    fmt = task.float_format
    lines = []
    for position, curve in zip(local.tolist(), curves, strict=True):
        cid = int(config_id[inside[position]])
        for k, vertex in enumerate(curve.vertices):
            lines.append(f"{name},{cid},{k},{fmt % vertex.b},{fmt % vertex.a},{vertex.limit_joint}")
    return ("\n".join(lines) + "\n").encode()
