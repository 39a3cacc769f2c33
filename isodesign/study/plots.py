"""A study's plots: what they need of the study, and the curves of a few configurations.

List studies get, for their first few in-limit configurations, one figure each with the a-b,
a-e and b-e curves of every variant, random ones too if asked for; a grid gets maps, a random
study distributions. Each is drawn from plain data built here from the study: the curves from
a :class:`~isodesign.study.curve_plots.CurvePlan` (:mod:`isodesign.study.curve_plots`), the
sweep's results from a :class:`~isodesign.study.result_plots.PlotPlan`
(:mod:`isodesign.study.result_plots`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import Status
from isodesign.description.robot import RobotDescription
from isodesign.study.chunks import DesignTask, face_labels
from isodesign.study.curve_plots import CurveDesign, CurvePlan, plot_curves
from isodesign.study.loader import Study
from isodesign.study.result_plots import (
    MAP_METRICS,
    Levels,
    MapGrid,
    PlotPlan,
    empty_result_figure,
    plot_results,
)

DEFAULT_CURVE_PLOTS = 6
"""Curve figures of a list study unless ``output.curve_plots_limit`` says otherwise."""


def curve_limit(study: Study) -> int:
    """How many configurations get curve figures: ``output.curve_plots_limit``, by default
    :data:`DEFAULT_CURVE_PLOTS` for a list study and none for a random one."""
    limit = study.spec.output.curve_plots_limit
    if limit is not None:
        return limit
    return 0 if study.configurations.kind == "random" else DEFAULT_CURVE_PLOTS


def plot_plan(study: Study, variants: Iterable[str] = ()) -> PlotPlan:
    """What the plots of ``study`` need, for the ``variants`` drawn (their limiting-code labels
    and required values)."""
    names = tuple(variants)
    return PlotPlan(
        name=study.name,
        random=study.configurations.kind == "random",
        grid=_map_grid(study),
        curves=0 if map_axes(study) is not None else curve_limit(study),
        faces={name: face_labels(study.variant_robot(name)) for name in names},
        levels={name: requirement_levels(study, name) for name in names},
    )


def draws_curves(study: Study) -> bool:
    """Whether the study's plots include curve figures (never a grid's, whose plots are maps)."""
    return plot_plan(study).draws_curves


def empty_figure(study: Study) -> Any:
    """The study's figure before any results: a map figure for a grid, a distribution figure
    for a random study, else a curve figure."""
    figure = empty_result_figure(plot_plan(study))
    if figure is None:
        from isodesign.analysis.plots import CurveFigure

        return CurveFigure()
    return figure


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
    values = study.configurations.axes[joint]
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
    for metric, _, _ in MAP_METRICS:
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


def write_plots(
    study: Study,
    designs: Sequence[DesignTask],
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    directory: Path,
    figure: Any = None,
) -> list[Path]:
    """Maps for grids, curves for list studies, distributions (and curves if asked for) for
    random ones; returns the files written.

    ``figure``: the study's :func:`empty_figure`, if one was prepared
    (:class:`~isodesign.study.plot_process.PlotWorker`).
    """
    directory.mkdir(parents=True, exist_ok=True)
    plan = plot_plan(study, summaries)
    curves = plot_curves(curve_plan(study, designs), directory, figure) if plan.draws_curves else []
    return curves + plot_results(plan, summaries, directory, figure)
