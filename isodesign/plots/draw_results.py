"""A study's figures of its sweep's results, drawn from its :class:`~isodesign.plots.plans.PlotPlan`
and summaries: a grid's maps, a random study's distributions, one PNG per variant.

A map over ``(qi, qj)`` shows a_iso, b_iso and e_max with, under each, the actuator that
limits it: the answer to "which motor stops the arm here", the worst case over the other swept
joints (:mod:`isodesign.plots.worst_case`), a required value (the study's ``requirements``) as
a contour (:mod:`isodesign.plots.map_figure`). Random studies get, per variant, the
distributions of a_iso, b_iso and e_max over the sample, stacked by limiting actuator
(:mod:`isodesign.plots.distribution_figure`). Numpy, matplotlib and the figure modules only:
neither the study schema nor the analysis.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import STATUSES, Status, defined_codes
from isodesign.atomic import atomic_file
from isodesign.plots.plans import (
    LOAD_METRICS,
    MAP_METRICS,
    PANEL_LABELS,
    MapGrid,
    PlotPlan,
    Share,
)
from isodesign.plots.worst_case import worst_case_map

Columns = Mapping[str, NDArray[Any]]
"""One variant's summary columns."""
Draw = Callable[[Any, str, Columns], None]
"""``draw(stream, variant, columns)``: one variant's figure written to ``stream``."""


def empty_result_figure(plan: PlotPlan) -> Any:
    """The figure of the study's results before there are any: a map figure for a grid, a
    distribution figure for a random study; ``None`` for a study with neither."""
    if plan.grid is not None:
        from isodesign.plots.map_figure import MapFigure

        grid = plan.grid
        return MapFigure(grid.horizontal, grid.vertical, PANEL_LABELS, grid.names)
    if plan.random:
        from isodesign.plots.distribution_figure import DistributionFigure

        return DistributionFigure(PANEL_LABELS)
    return None


def plot_results(
    plan: PlotPlan,
    summaries: Mapping[str, Columns],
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
        drawn = _per_variant(
            summaries, directory / "maps", share, _map_drawing(plan, plan.grid, figure)
        )
    else:
        drawn = _per_variant(
            summaries, directory / "distributions", share, _distribution_drawing(plan, figure)
        )
    return drawn + plot_loads(plan, summaries, directory, share)


def plot_loads(
    plan: PlotPlan,
    summaries: Mapping[str, Columns],
    directory: Path,
    share: Share = (0, 1),
) -> list[Path]:
    """The load figures, one PNG per variant: a grid's maps (``loads_<variant>.png``) or a
    random study's distributions (``load_distributions_<variant>.png``) of the force and moment
    held and the largest payload, each with its limiting actuator or requirement row."""
    if not plan.loads or not plan.draws_results:
        return []
    labels = [(m, label) for m, _, label in LOAD_METRICS if m in plan.loads]
    if plan.grid is not None:
        from isodesign.plots.map_figure import MapFigure

        grid = plan.grid
        figure = MapFigure(grid.horizontal, grid.vertical, labels, grid.names)
        return _per_variant(
            summaries, directory / "loads", share, _map_drawing(plan, grid, figure, loads=True)
        )
    from isodesign.plots.distribution_figure import DistributionFigure

    drawing = _distribution_drawing(plan, DistributionFigure(labels), loads=True)
    return _per_variant(summaries, directory / "load_distributions", share, drawing)


def _panels(plan: PlotPlan, loads: bool) -> list[tuple[str, str, bool]]:
    """``(metric, limiting column, whether the codes are actuators to map to rows)`` of a
    figure's panels."""
    if not loads:
        return [(metric, joint, False) for metric, joint, _ in MAP_METRICS]
    return [(m, j, j != "payload_limit_row") for m, j, _ in LOAD_METRICS if m in plan.loads]


def _codes(plan: PlotPlan, variant: str, columns: Columns, joint: str, actuator: bool) -> Any:
    """A panel's limiting codes as indices into the figure's labels."""
    codes = np.asarray(columns[joint], dtype=np.int64)
    return np.asarray(plan.actuator_rows[variant])[codes] if actuator else codes


def _labels(plan: PlotPlan, variant: str, loads: bool) -> tuple[str, ...]:
    return plan.rows[variant] if loads else plan.faces[variant]


def _map_drawing(plan: PlotPlan, grid: MapGrid, figure: Any, *, loads: bool = False) -> Draw:
    """Draws a variant's worst-case maps on ``figure`` (a map figure); ``loads``: of the
    loads, counted at singular configurations too."""

    def draw(stream: Any, variant: str, columns: Columns) -> None:
        maps = [
            worst_case_map(
                grid,
                columns[metric],
                columns["status"],
                _codes(plan, variant, columns, joint, actuator),
                statics=loads,
            )
            for metric, joint, actuator in _panels(plan, loads)
        ]
        figure.write(
            stream,
            _map_title(plan, variant, maps[0].others),
            maps,
            _labels(plan, variant, loads),
            plan.levels.get(variant, {}),
        )

    return draw


def _distribution_drawing(plan: PlotPlan, figure: Any, *, loads: bool = False) -> Draw:
    """Draws a variant's distributions on ``figure`` (a distribution figure); ``loads``: of
    the loads, counted at singular configurations too."""

    def draw(stream: Any, variant: str, columns: Columns) -> None:
        status = columns["status"]
        defined = status != Status.OUT_OF_LIMITS.code if loads else defined_codes(status)
        values = {}
        for metric, joint, actuator in _panels(plan, loads):
            ids = np.flatnonzero(defined & ~np.isnan(columns[metric]))
            codes = _codes(plan, variant, columns, joint, actuator)
            values[metric] = (columns[metric][ids], codes[ids], ids)
        counted = np.bincount(columns["status"], minlength=len(STATUSES))
        figure.write(
            stream,
            _distribution_title(plan, variant, counted),
            values,
            _labels(plan, variant, loads),
            plan.levels.get(variant, {}),
        )

    return draw


def _per_variant(
    summaries: Mapping[str, Columns], stem: Path, share: Share, draw: Draw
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
