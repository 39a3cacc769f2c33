"""A study's figures of its sweep's results, drawn from plain data: a grid's maps, a random
study's distributions.

A map over ``(qi, qj)`` shows a_iso, b_iso and e_max with, under each, the actuator that
limits it: the answer to "which motor stops the arm here". When the grid sweeps more joints,
each cell shows the *worst* (smallest) value over the other swept joints, so a designer reads
the guaranteed level, and its limiting actuator is the one at that worst configuration. A
required value (the study's ``requirements``) is drawn as a contour. Cells without a value
are coloured by why: singular, outside the joint limits, or both among the configurations of
the cell. Random studies get, per variant, the distributions of a_iso, b_iso and e_max over
the sample, stacked by limiting actuator (:mod:`isodesign.study.distribution_figure`).

What the figures need of a study is a :class:`PlotPlan` (built by
:func:`isodesign.study.plots.plot_plan`), so the plot process imports neither the study
schema nor the analysis: numpy, matplotlib and the figure modules only.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import STATUSES, Status, defined_codes
from isodesign.atomic import atomic_file

MAP_METRICS = (
    ("a_iso", "a_limit_joint", "a_iso [m/s^2]"),
    ("b_iso", "b_limit_joint", "b_iso [rad/s^2]"),
    ("e_max", "e_limit_joint", "e_max [-]"),
)
PANEL_LABELS = tuple((metric, label) for metric, _, label in MAP_METRICS)
"""``(metric, axis label)`` of the three panels of a map or distribution figure."""
DRAWN_COLUMNS = (
    *(metric for metric, _, _ in MAP_METRICS),
    *(j for _, j, _ in MAP_METRICS),
    "status",
)
"""The summary columns the maps and distributions read."""

Levels = Mapping[str, list[tuple[str, float]]]
"""Per map quantity, the required values as ``(kind, value)``, kind ``min`` or ``max``."""


@dataclass(frozen=True)
class MapGrid:
    """The grid a study's maps are drawn over.

    Attributes:
        axes: The two 0-based joints of the maps (vertical, horizontal).
        shape: The grid's shape, one entry per joint.
        swept: The 0-based joints the grid sweeps.
        vertical: The vertical joint's values as drawn (degrees, or metres if prismatic).
        horizontal: The same for the horizontal joint.
        names: ``(vertical, horizontal)`` axis labels.
    """

    axes: tuple[int, int]
    shape: tuple[int, ...]
    swept: tuple[int, ...]
    vertical: NDArray[np.float64]
    horizontal: NDArray[np.float64]
    names: tuple[str, str]


@dataclass(frozen=True)
class PlotPlan:
    """What a study's plots need to know of it, as plain data.

    Attributes:
        name: The study's name (the figures' titles).
        random: Whether its configurations are a random sample.
        grid: The grid of its maps, or ``None`` if it has no 2-D grid.
        curves: How many configurations get curve figures (none for a grid).
        faces: Per variant, the labels of its limiting codes
            (:func:`~isodesign.study.chunks.face_labels`).
        levels: Per variant, its required values (:data:`Levels`); none if it has none.
    """

    name: str
    random: bool
    grid: MapGrid | None
    curves: int
    faces: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    levels: Mapping[str, Levels] = field(default_factory=dict)

    @property
    def draws_curves(self) -> bool:
        """Whether the plots include curve figures (never a grid's, whose plots are maps)."""
        return self.grid is None and self.curves > 0

    @property
    def draws_results(self) -> bool:
        """Whether they include figures of the sweep's results: maps, or distributions."""
        return self.grid is not None or self.random


def drawn_columns(
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
) -> dict[str, dict[str, NDArray[Any]]]:
    """Per variant, the columns of ``summaries`` the figures read (:data:`DRAWN_COLUMNS`)."""
    return {
        variant: {name: columns[name] for name in DRAWN_COLUMNS}
        for variant, columns in summaries.items()
    }


def empty_result_figure(plan: PlotPlan) -> Any:
    """The figure of the study's results before there are any: a map figure for a grid, a
    distribution figure for a random study; ``None`` for a study with neither."""
    if plan.grid is not None:
        from isodesign.study.map_figure import MapFigure

        grid = plan.grid
        return MapFigure(grid.horizontal, grid.vertical, PANEL_LABELS, grid.names)
    if plan.random:
        from isodesign.study.distribution_figure import DistributionFigure

        return DistributionFigure(PANEL_LABELS)
    return None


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
    layout: MapGrid,
    values: NDArray[np.float64],
    status: NDArray[np.int8],
    joints: NDArray[Any] | None = None,
) -> WorstCaseMap:
    """The worst case of ``values`` (and its limiting ``joints``) over every other grid axis."""
    axes, shape = layout.axes, layout.shape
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
    others = tuple(k for k in layout.swept if k not in axes)
    return WorstCaseMap(reduced, limiting.astype(np.int64), blank.astype(np.int64), others)


Share = tuple[int, int]
"""``(k, count)``: draw the figures k, k + count, k + 2 count... of a plot set (its share when
``count`` processes draw it); ``(0, 1)`` draws them all."""


def plot_results(
    plan: PlotPlan,
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    directory: Path,
    figure: Any = None,
    share: Share = (0, 1),
) -> list[Path]:
    """The plots of the sweep's results: a grid's maps, a random study's distributions, one
    PNG per variant (drawn on ``figure``, the plan's :func:`empty_result_figure`, if given)."""
    if not plan.draws_results:
        return []
    figure = figure if figure is not None else empty_result_figure(plan)
    if plan.grid is not None:
        grid = plan.grid

        def draw(stream: Any, variant: str, columns: Mapping[str, NDArray[Any]]) -> None:
            maps = [
                worst_case_map(grid, columns[metric], columns["status"], columns[joint])
                for metric, joint, _ in MAP_METRICS
            ]
            figure.write(
                stream,
                _map_title(plan, variant, maps[0].others),
                maps,
                plan.faces[variant],
                plan.levels.get(variant, {}),
            )

        return _per_variant(summaries, directory / "maps", share, draw)

    def draw_distribution(stream: Any, variant: str, columns: Mapping[str, NDArray[Any]]) -> None:
        defined = defined_codes(columns["status"])
        values = {}
        for metric, joint, _ in MAP_METRICS:
            ids = np.flatnonzero(defined & ~np.isnan(columns[metric]))
            values[metric] = (columns[metric][ids], columns[joint][ids].astype(np.int64), ids)
        counted = np.bincount(columns["status"], minlength=len(STATUSES))
        figure.write(
            stream,
            _distribution_title(plan, variant, counted),
            values,
            plan.faces[variant],
            plan.levels.get(variant, {}),
        )

    return _per_variant(summaries, directory / "distributions", share, draw_distribution)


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


def _map_title(plan: PlotPlan, variant: str, others: tuple[int, ...]) -> str:
    title = f"{plan.name}: variant {variant}"
    if others:
        joints = ", ".join(f"q{k + 1}" for k in others)
        title += f" - each cell the worst over {joints}"
    return title


def _distribution_title(plan: PlotPlan, variant: str, counted: NDArray[np.int64]) -> str:
    others = ", ".join(
        f"{int(n)} {status.value.replace('_', ' ')}"
        for status, n in zip(STATUSES, counted, strict=True)
        if n and status != Status.OK
    )
    title = f"{plan.name}: variant {variant}, {int(counted[Status.OK.code])} configurations"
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
