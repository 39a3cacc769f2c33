"""A study's curve figures, drawn from plain data: for a few configurations, the a-b, a-e and
b-e curves of every variant (:mod:`isodesign.analysis.plots`, from the closed-form analysis
without its solver cross-check).

What the curves need of a study is a :class:`CurvePlan` (built by
:func:`isodesign.study.plots.curve_plan`): the robots of its designs, the configurations and
their titles. The plot process draws them with the analysis and the figure modules, without
the study schema.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import Status
from isodesign.description.robot import RobotDescription
from isodesign.study.result_plots import Share


@dataclass(frozen=True)
class CurveDesign:
    """One design of the curves: its robot and, per variant, its upper torque bounds [N*m]."""

    robot: RobotDescription
    variants: tuple[tuple[str, NDArray[np.float64]], ...]


@dataclass(frozen=True)
class CurvePlan:
    """The curve figures of a study.

    Attributes:
        configurations: Per figure, ``(config_id, q [rad], title)``.
        designs: The designs whose variants every figure overlays.
        weights: The velocity weights of the analysis.
    """

    configurations: tuple[tuple[int, NDArray[np.float64], str], ...]
    designs: tuple[CurveDesign, ...]
    weights: NDArray[np.float64]


def plot_curves(
    plan: CurvePlan, directory: Path, figure: Any = None, share: Share = (0, 1)
) -> list[Path]:
    """``curves_config<id>.png`` for the configurations of ``share`` where some variant has
    curves (drawn on ``figure``, a :class:`~isodesign.analysis.plots.CurveFigure`, if given)."""
    from isodesign.analysis.configuration import analyse_configuration
    from isodesign.analysis.plots import CurveFigure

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
