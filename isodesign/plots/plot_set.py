"""A study's whole plot set from its plans: the figure laid out before any results, every
figure drawn, and the order of the files.

List studies get, for their first few in-limit configurations, one figure each with the a-b,
a-e and b-e curves of every variant, random ones too if asked for; a grid gets maps, a random
study distributions.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from numpy.typing import NDArray

from isodesign.plots.draw_curves import plot_curves
from isodesign.plots.draw_results import empty_result_figure, plot_results
from isodesign.plots.plans import CurvePlan, PlotPlan

PLOT_PREFIXES = ("maps_", "distributions_", "loads_", "load_distributions_")


def empty_figure(plan: PlotPlan) -> Any:
    """The study's figure before any results: a map figure for a grid, a distribution figure
    for a random study, else a curve figure."""
    figure = empty_result_figure(plan)
    if figure is None:
        from isodesign.plots.curve_figure import CurveFigure

        return CurveFigure()
    return figure


def write_plots(
    plan: PlotPlan,
    curves: CurvePlan | None,
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    directory: Path,
    figure: Any = None,
) -> list[Path]:
    """Maps for grids, curves for list studies, distributions (and curves if asked for) for
    random ones; returns the files written.

    Args:
        plan: The study's plot plan.
        curves: Its curve plan, if ``plan`` draws curves.
        summaries: Per variant, the sweep's summary columns.
        directory: Where the PNG files go.
        figure: The plan's :func:`empty_figure`, if one was prepared
            (:class:`~isodesign.plots.process.PlotWorker`).
    """
    directory.mkdir(parents=True, exist_ok=True)
    drawn = []
    if plan.draws_curves and curves is not None:
        drawn = plot_curves(curves, directory, figure)
    return drawn + plot_results(plan, summaries, directory, figure)


def plot_order(path: Path) -> tuple[int, str]:
    """Where ``path`` comes in a plot set as drawn by one process: curves by configuration,
    then maps or distributions by variant name (the order of the summaries), then the load
    figures likewise."""
    stem = path.stem
    if stem.startswith("curves_config"):
        return 0, f"{int(stem.removeprefix('curves_config')):020d}"
    for group, prefix in enumerate(PLOT_PREFIXES):
        if stem.startswith(prefix):
            return 1 + group // 2, stem.removeprefix(prefix)
    return 3, stem
