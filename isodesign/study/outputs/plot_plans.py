"""The plans of a study's plots, built from the study: what its figures need of it, as plain
data for :mod:`isodesign.plots` (a :class:`~isodesign.plots.plans.PlotPlan` for the maps or
distributions of the sweep's results, a :class:`~isodesign.plots.plans.CurvePlan` for the
curves of a few configurations).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import Status
from isodesign.description.robot import RobotDescription
from isodesign.plots.plans import (
    LOAD_METRICS,
    MAP_METRICS,
    CurveDesign,
    CurvePlan,
    Levels,
    MapGrid,
    PlotPlan,
)
from isodesign.study.chunk_loads import actuator_labels, row_labels
from isodesign.study.chunks import DesignTask, face_labels
from isodesign.study.study_file_reader import Study

DEFAULT_CURVE_PLOTS = 6
"""Curve figures of a list study unless ``output.curve_plots_limit`` says otherwise."""


SAMPLED_KINDS = ("random", "workspace")
"""Configuration kinds drawn as samples: distributions, not per-configuration curves."""


def curve_limit(study: Study) -> int:
    """How many configurations get curve figures: ``output.curve_plots_limit``, by default
    :data:`DEFAULT_CURVE_PLOTS` for a list study and none for a sampled one (random or workspace)."""
    limit = study.spec.output.curve_plots_limit
    if limit is not None:
        return limit
    return 0 if study.configurations.kind in SAMPLED_KINDS else DEFAULT_CURVE_PLOTS


def plot_plan(study: Study, variants: Iterable[str] = ()) -> PlotPlan:
    """What the plots of ``study`` need, for the ``variants`` drawn (their limiting-code labels
    and required values)."""
    names = tuple(variants)
    return PlotPlan(
        name=study.name,
        random=study.configurations.kind in SAMPLED_KINDS,
        grid=_map_grid(study),
        curves=0 if map_axes(study) is not None else curve_limit(study),
        faces={name: face_labels(study.variant_robot(name)) for name in names},
        levels={name: requirement_levels(study, name) for name in names},
        loads=(
            ("f_iso", "m_iso", *(["max_payload"] if "max_payload" in study.spec.analyses else []))
            if asks_loads(study)
            else ()
        ),
        rows={name: row_labels(study.variant_robot(name)) for name in names},
        actuator_rows={name: actuator_rows(study.variant_robot(name)) for name in names},
    )


def asks_loads(study: Study) -> bool:
    """Whether ``study`` is about loads, so its load figures are drawn: a wrench curve or the
    largest payload among its analyses, or a force, moment or combined requirement in its gate
    or its sizing (the columns are written either way)."""
    spec = study.spec
    if {"wrench_curve", "max_payload"} & set(spec.analyses):
        return True
    gate = spec.requirements
    if gate is not None and (
        gate.f_iso is not None or gate.m_iso is not None or gate.together is not None
    ):
        return True
    asked = None if spec.sizing is None else spec.sizing.requirements
    return asked is not None and (asked.f_iso > 0 or asked.m_iso > 0)


def actuator_rows(robot: RobotDescription) -> tuple[int, ...]:
    """Per actuator code (0: none, 1 ... n), the code of the requirement row that is that
    actuator alone (:func:`~isodesign.study.chunk_loads.row_labels`)."""
    rows = row_labels(robot)
    return tuple(rows.index(label) for label in actuator_labels(robot))


def draws_curves(study: Study) -> bool:
    """Whether the study's plots include curve figures (never a grid's, whose plots are maps)."""
    return plot_plan(study).draws_curves


def _map_grid(study: Study) -> MapGrid | None:
    axes = map_axes(study)
    if axes is None:
        return None
    configurations = study.configurations
    assert configurations.axes is not None and configurations.shape is not None
    (vertical, vertical_name), (horizontal, horizontal_name) = (
        _map_axis(study, joint) for joint in axes
    )
    return MapGrid(
        axes=axes,
        shape=tuple(configurations.shape),
        swept=tuple(configurations.swept_joints),
        vertical=vertical,
        horizontal=horizontal,
        names=(vertical_name, horizontal_name),
    )


def _map_axis(study: Study, joint: int) -> tuple[NDArray[np.float64], str]:
    """A swept joint's values as the maps show them: degrees, or metres for a prismatic joint."""
    axes = study.configurations.axes
    assert axes is not None, "maps are drawn over a grid"
    values = np.asarray(axes[joint], dtype=float)
    if study.robot.prismatic[joint]:
        return values, f"q{joint + 1} [m]"
    return np.rad2deg(values), f"q{joint + 1} [deg]"


def map_axes(study: Study) -> tuple[int, int] | None:
    """The two 0-based joints of the maps, or ``None`` if the study has no 2-D grid."""
    configurations = study.configurations
    if configurations.kind != "grid" or len(configurations.swept_joints) < 2:
        return None
    chosen = study.spec.output.map_axes
    if chosen is None:
        first, second = configurations.swept_joints[:2]
        return first, second
    return int(chosen[0][1:]) - 1, int(chosen[1][1:]) - 1


def requirement_levels(study: Study, variant: str) -> Levels:
    """The required values of the study's requirements per map quantity, as ``(kind, value)``
    with kind ``min`` or ``max``, for the variants the requirements apply to."""
    requirements = study.spec.requirements
    if requirements is None or (
        requirements.variants is not None and variant not in requirements.variants
    ):
        return {}
    levels: dict[str, list[tuple[str, float]]] = {}
    for metric, _, _ in MAP_METRICS + LOAD_METRICS:
        bound = getattr(requirements, metric)
        if bound is not None:
            levels[metric] = [
                (kind, float(value))
                for kind, value in (("min", bound.min), ("max", bound.max))
                if value is not None
            ]
    return levels


def curve_configurations(study: Study) -> tuple[Any, NDArray[np.intp]]:
    """The configuration block the curves come from and the positions in it of the ones they
    are drawn for: the first :func:`curve_limit` in-limit configurations (its ``config_id``
    names them)."""
    limit = curve_limit(study)
    count = min(study.configurations.count, 10 * max(limit, 1))
    block = study.configurations.block(0, count)
    return block, np.flatnonzero(block.in_limits)[:limit]


def curves_not_drawn(
    study: Study, summaries: Mapping[str, Mapping[str, NDArray[Any]]]
) -> list[int]:
    """The config_ids chosen for curves that get none: no variant analyses them (singular, or
    gravity alone overloads an actuator, for every variant)."""
    if not draws_curves(study):
        return []
    block, chosen = curve_configurations(study)
    ids = block.config_id[chosen]
    drawn = np.zeros(ids.shape[0], dtype=bool)
    for columns in summaries.values():
        drawn |= columns["status"][ids] == Status.OK.code
    return [int(cid) for cid in ids[~drawn]]


def curve_plan(study: Study, designs: Sequence[DesignTask]) -> CurvePlan:
    """What the curve figures of ``study`` need: the first :func:`curve_limit` in-limit
    configurations with their titles, and every variant of ``designs``."""
    block, chosen = curve_configurations(study)
    configurations = tuple(
        (
            int(block.config_id[index]),
            block.q[index],
            f"{study.name}: config_id {int(block.config_id[index])}, "
            f"q = {study.robot.describe_configuration(block.q[index])}",
        )
        for index in chosen
    )
    return CurvePlan(
        configurations=configurations,
        designs=tuple(
            CurveDesign(
                RobotDescription.from_dict(design.robot),
                tuple((name, np.asarray(upper, dtype=float)) for name, _, upper in design.variants),
            )
            for design in designs
        ),
        weights=study.weights,
    )


def plot_plans(study: Study, designs: Sequence[DesignTask]) -> tuple[PlotPlan, CurvePlan | None]:
    """The plans of the plots of ``study`` for the variants of ``designs``: its
    :func:`plot_plan`, and its :func:`curve_plan` if it draws curves (else ``None``)."""
    plan = plot_plan(study, (name for design in designs for name, _, _ in design.variants))
    return plan, curve_plan(study, designs) if plan.draws_curves else None
