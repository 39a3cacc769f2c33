"""A study's curve figures, drawn from its :class:`~isodesign.plots.plans.CurvePlan`: for a few
configurations, the a-b, a-e and b-e curves of every variant
(:mod:`isodesign.plots.curve_figure`, from the closed-form analysis without its solver
cross-check). The analysis is imported when the curves are drawn, the study schema never.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from isodesign.analysis.status import Status
from isodesign.plots.plans import CurvePlan, Share


def plot_curves(
    plan: CurvePlan, directory: Path, figure: Any = None, share: Share = (0, 1)
) -> list[Path]:
    """``curves_config<id>.png`` for the configurations of ``share`` where some variant has
    curves (drawn on ``figure``, a :class:`~isodesign.plots.curve_figure.CurveFigure`, if given)."""
    from isodesign.analysis.configuration import analyse_configuration
    from isodesign.plots.curve_figure import CurveFigure

    chosen = plan.configurations[share[0] :: share[1]]
    if not chosen:
        return []
    figure = figure if isinstance(figure, CurveFigure) else CurveFigure()
    paths = []
    for cid, q, title in chosen:
        analyses = [
            (
                name,
                analyse_configuration(
                    design.robot,
                    q,
                    weights=plan.weights,
                    scale=upper / design.robot.torque_upper,
                    check=False,
                ),
            )
            for design in plan.designs
            for name, upper in design.variants
        ]
        if not any(analysis.status == Status.OK for _, analysis in analyses):
            continue
        path = directory / f"curves_config{cid}.png"
        figure.write(sorted(analyses, key=lambda item: item[0]), path, title=title)
        paths.append(path)
    return paths
