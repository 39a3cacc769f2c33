"""Study plots: maps over two swept joints of a grid, curves of a few configurations.

A map over ``(qi, qj)`` shows a_iso, b_iso and e_max with, under each, the actuator that
limits it: the answer to "which motor stops the arm here". When the grid sweeps more joints,
each cell shows the *worst* (smallest) value over the other swept joints, so a designer reads
the guaranteed level, and its limiting actuator is the one at that worst configuration. A
required value (the study's ``requirements``) is drawn as a contour. Cells without a value
are coloured by why: singular, outside the joint limits, or both among the configurations of
the cell. List studies get, for their first few in-limit configurations, one figure each with
the a-b, a-e and b-e curves of every variant (:mod:`isodesign.analysis.plots`, from the
closed-form analysis without its solver cross-check). Random studies get, per variant, the
distributions of a_iso, b_iso and e_max over the sample, stacked by limiting actuator
(:mod:`isodesign.study.distribution_figure`), and curves only when asked for.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import STATUSES, Status, defined_codes
from isodesign.atomic import atomic_file
from isodesign.study.chunks import DesignTask, face_labels
from isodesign.study.loader import Study

MAP_METRICS = (
    ("a_iso", "a_limit_joint", "a_iso [m/s^2]"),
    ("b_iso", "b_limit_joint", "b_iso [rad/s^2]"),
    ("e_max", "e_limit_joint", "e_max [-]"),
)
PANEL_LABELS = tuple((metric, label) for metric, _, label in MAP_METRICS)
"""``(metric, axis label)`` of the three panels of a map or distribution figure."""


DEFAULT_CURVE_PLOTS = 6
"""Curve figures of a list study unless ``output.curve_plots_limit`` says otherwise."""


def curve_limit(study: Study) -> int:
    """How many configurations get curve figures: ``output.curve_plots_limit``, by default
    :data:`DEFAULT_CURVE_PLOTS` for a list study and none for a random one."""
    limit = study.spec.output.curve_plots_limit
    if limit is not None:
        return limit
    return 0 if study.configurations.kind == "random" else DEFAULT_CURVE_PLOTS


def draws_curves(study: Study) -> bool:
    """Whether the study's plots include curve figures (never a grid's, whose plots are maps)."""
    return map_axes(study) is None and curve_limit(study) > 0


def draws_results(study: Study) -> bool:
    """Whether its plots include figures of the sweep's results: a grid's maps, a random
    study's distributions."""
    return map_axes(study) is not None or study.configurations.kind == "random"


def empty_figure(study: Study) -> Any:
    """The study's figure before any results: a map figure for a grid, a distribution figure
    for a random study, else a curve figure."""
    axes = map_axes(study)
    if axes is None and study.configurations.kind == "random":
        from isodesign.study.distribution_figure import DistributionFigure

        return DistributionFigure(PANEL_LABELS)
    if axes is None:
        from isodesign.analysis.plots import CurveFigure

        return CurveFigure()
    from isodesign.study.map_figure import MapFigure

    assert study.configurations.axes is not None
    (vertical, vertical_name), (horizontal, horizontal_name) = (
        _map_axis(study, joint) for joint in axes
    )
    return MapFigure(horizontal, vertical, PANEL_LABELS, (vertical_name, horizontal_name))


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


@dataclass(frozen=True)
class WorstCaseMap:
    """One quantity over the two map joints, worst case over the other swept joints.

    Attributes:
        values: (len(axis i), len(axis j)) minimum over the other joints; NaN where no
            configuration of the cell has a value; ``inf`` stays ``inf``.
        joints: Limiting code at the minimising configuration, as the summaries store it (an
            index into :func:`~isodesign.study.chunks.face_labels`: the actuator, or the set of
            actuators of a redundant arm's face); 0 without a value.
        blank: 0 where there is a value, else 1 + the index of why not in
            :data:`isodesign.study.map_figure.BLANK_KINDS` (singular, out of limits, both).
        others: The other swept joints (0-based) the minimum runs over; empty if none.
    """

    values: NDArray[np.float64]
    joints: NDArray[np.int64]
    blank: NDArray[np.int64]
    others: tuple[int, ...]


def worst_case_map(
    study: Study,
    values: NDArray[np.float64],
    status: NDArray[np.int8],
    joints: NDArray[Any] | None = None,
) -> WorstCaseMap:
    """The worst case of ``values`` (and its limiting ``joints``) over every other grid axis."""
    axes = map_axes(study)
    configurations = study.configurations
    assert axes is not None and configurations.shape is not None
    shape = configurations.shape
    cells = (shape[axes[0]], shape[axes[1]], -1)

    def by_cell(column: NDArray[Any]) -> NDArray[Any]:
        return np.moveaxis(np.asarray(column).reshape(shape), axes, (0, 1)).reshape(cells)

    code = by_cell(status)
    defined = defined_codes(code)
    grid = np.where(defined, by_cell(values), np.inf)
    worst = np.argmin(grid, axis=-1)[..., None]
    has_value = defined.any(axis=-1)
    reduced = np.where(has_value, np.take_along_axis(grid, worst, axis=-1)[..., 0], np.nan)
    limiting = np.zeros(reduced.shape, dtype=np.int64)
    if joints is not None:
        limiting = np.where(has_value, np.take_along_axis(by_cell(joints), worst, -1)[..., 0], 0)
    singular = (code == Status.SINGULAR.code).all(axis=-1)
    outside = (code == Status.OUT_OF_LIMITS.code).all(axis=-1)
    blank = np.where(has_value, 0, np.where(singular, 1, np.where(outside, 2, 3)))
    swept = configurations.swept_joints
    others = tuple(k for k in swept if k not in axes)
    return WorstCaseMap(reduced, limiting.astype(np.int64), blank.astype(np.int64), others)


def requirement_levels(study: Study, variant: str) -> dict[str, list[tuple[str, float]]]:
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


Share = tuple[int, int]
"""``(k, count)``: draw the figures k, k + count, k + 2 count... of a plot set (its share when
``count`` processes draw it); ``(0, 1)`` draws them all."""


def plot_maps(
    study: Study,
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    directory: Path,
    figure: Any = None,
    share: Share = (0, 1),
) -> list[Path]:
    """One PNG per variant: the a_iso, b_iso and e_max maps over their limiting actuators
    (drawn on ``figure``, an :func:`empty_figure` of the study, if given)."""
    if map_axes(study) is None:
        return []
    figure = figure or empty_figure(study)

    def draw(stream: Any, variant: str, columns: Mapping[str, NDArray[Any]]) -> None:
        maps = [
            worst_case_map(study, columns[metric], columns["status"], columns[joint])
            for metric, joint, _ in MAP_METRICS
        ]
        figure.write(
            stream,
            _map_title(study, variant, maps[0].others),
            maps,
            face_labels(study.variant_robot(variant)),
            requirement_levels(study, variant),
        )

    return _per_variant(summaries, directory / "maps", share, draw)


def _per_variant(
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    stem: Path,
    share: Share,
    draw: Any,
) -> list[Path]:
    """``stem_<variant>.png`` for the variants of ``share``, each written atomically by
    ``draw(stream, variant, columns)``."""
    paths = []
    for variant, columns in list(summaries.items())[share[0] :: share[1]]:
        path = stem.with_name(f"{stem.name}_{variant}.png")
        with atomic_file(path) as stream:
            draw(stream, variant, columns)
        paths.append(path)
    return paths


def _map_title(study: Study, variant: str, others: tuple[int, ...]) -> str:
    title = f"{study.name}: variant {variant}"
    if others:
        joints = ", ".join(f"q{k + 1}" for k in others)
        title += f" - each cell the worst over {joints}"
    return title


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


def plot_curves(
    study: Study,
    designs: Sequence[DesignTask],
    directory: Path,
    figure: Any = None,
    share: Share = (0, 1),
) -> list[Path]:
    """The a-b, a-e and b-e curves of every variant, for the first few in-limit configurations
    (drawn on ``figure``, an :func:`empty_figure` of the study, if given)."""
    from isodesign.analysis.configuration import analyse_configuration
    from isodesign.analysis.plots import CurveFigure
    from isodesign.description.robot import RobotDescription

    block, chosen = curve_configurations(study)
    chosen = chosen[share[0] :: share[1]]
    if chosen.size == 0:
        return []
    robots = [RobotDescription.from_dict(design.robot) for design in designs]
    figure = figure if isinstance(figure, CurveFigure) else CurveFigure()
    paths = []
    for index in chosen:
        q = block.q[index]
        analyses = []
        for robot, design in zip(robots, designs, strict=True):
            for name, _, upper in design.variants:
                scale = np.asarray(upper) / robot.torque_upper
                analysis = analyse_configuration(
                    robot, q, weights=study.weights, scale=scale, check=False
                )
                analyses.append((name, analysis))
        if not any(analysis.status == Status.OK for _, analysis in analyses):
            continue
        cid = int(block.config_id[index])
        path = directory / f"curves_config{cid}.png"
        figure.write(
            sorted(analyses, key=lambda item: item[0]),
            path,
            title=f"{study.name}: config_id {cid}, q = {study.robot.describe_configuration(q)}",
        )
        paths.append(path)
    return paths


def plot_distributions(
    study: Study,
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    directory: Path,
    figure: Any = None,
    share: Share = (0, 1),
) -> list[Path]:
    """One PNG per variant of a random study: the distributions of a_iso, b_iso and e_max over
    the sample, stacked by limiting actuator (drawn on ``figure``, an :func:`empty_figure` of
    the study, if given)."""
    from isodesign.study.distribution_figure import DistributionFigure

    if study.configurations.kind != "random":
        return []
    if not isinstance(figure, DistributionFigure):
        figure = DistributionFigure(PANEL_LABELS)

    def draw(stream: Any, variant: str, columns: Mapping[str, NDArray[Any]]) -> None:
        defined = defined_codes(columns["status"])
        values = {}
        for metric, joint, _ in MAP_METRICS:
            ids = np.flatnonzero(defined & ~np.isnan(columns[metric]))
            values[metric] = (columns[metric][ids], columns[joint][ids].astype(np.int64), ids)
        counted = np.bincount(columns["status"], minlength=len(STATUSES))
        figure.write(
            stream,
            _distribution_title(study, variant, counted),
            values,
            face_labels(study.variant_robot(variant)),
            requirement_levels(study, variant),
        )

    return _per_variant(summaries, directory / "distributions", share, draw)


def _distribution_title(study: Study, variant: str, counted: NDArray[np.int64]) -> str:
    others = ", ".join(
        f"{int(n)} {status.value.replace('_', ' ')}"
        for status, n in zip(STATUSES, counted, strict=True)
        if n and status != Status.OK
    )
    title = f"{study.name}: variant {variant}, {int(counted[Status.OK.code])} configurations"
    return f"{title} ({others})" if others else title


PLOT_PREFIXES = ("maps_", "distributions_")


def plot_order(path: Path) -> tuple[int, str]:
    """Where ``path`` comes in a plot set as drawn by one process: curves by configuration,
    then maps or distributions by variant name (the order of the summaries)."""
    stem = path.stem
    if stem.startswith("curves_config"):
        return 0, f"{int(stem.removeprefix('curves_config')):020d}"
    for prefix in PLOT_PREFIXES:
        if stem.startswith(prefix):
            return 1, stem.removeprefix(prefix)
    return 2, stem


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
    curves = plot_curves(study, designs, directory, figure) if draws_curves(study) else []
    return curves + plot_results(study, summaries, directory, figure)


def plot_results(
    study: Study,
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    directory: Path,
    figure: Any = None,
    share: Share = (0, 1),
) -> list[Path]:
    """The plots of the sweep's results: a grid's maps, a random study's distributions."""
    if map_axes(study) is not None:
        return plot_maps(study, summaries, directory, figure, share)
    return plot_distributions(study, summaries, directory, figure, share)
