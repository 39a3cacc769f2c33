"""Study plots: maps of a_iso, b_iso and e_max over two swept joints, and a-b curves.

A grid usually sweeps more than two joints; a map over ``(qi, qj)`` then shows, at each
cell, the *worst* (smallest) value over the other swept joints, so a designer reads the
guaranteed level. Singular and out-of-limits cells are blank. Curves of the first few
configurations of list and random studies use :mod:`isodesign.analysis.plots`; a
configuration whose full analysis fails its solver check gets no curve figure (the tables
do not depend on it).
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.status import Status, defined_codes
from isodesign.atomic import atomic_file
from isodesign.errors import SolverError
from isodesign.study.chunks import DesignTask
from isodesign.study.loader import Study

MAP_METRICS = (("a_iso", "a_iso [m/s^2]"), ("b_iso", "b_iso [rad/s^2]"), ("e_max", "e_max [-]"))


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


def worst_case_map(
    study: Study, values: NDArray[np.float64], status: NDArray[np.int8]
) -> NDArray[np.float64]:
    """(len(axis i), len(axis j)) minimum of ``values`` over every other grid axis.

    Cells where no configuration is ok (or gravity-overloaded) are NaN; ``inf`` stays ``inf``.
    """
    axes = map_axes(study)
    assert axes is not None and study.configurations.shape is not None
    defined = defined_codes(status)
    grid = np.where(defined, values, np.nan).reshape(study.configurations.shape)
    others = tuple(k for k in range(grid.ndim) if k not in axes)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN cells stay NaN
        reduced = np.nanmin(grid, axis=others) if others else grid
    return reduced if axes[0] < axes[1] else reduced.T


def _save(figure: Any, path: Path) -> None:
    with atomic_file(path) as stream:
        figure.savefig(stream, format="png", dpi=110)


def plot_maps(
    study: Study, summaries: Mapping[str, Mapping[str, NDArray[Any]]], directory: Path
) -> list[Path]:
    """One PNG per variant with the a_iso, b_iso and e_max maps side by side."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    axes = map_axes(study)
    if axes is None:
        return []
    assert study.configurations.axes is not None
    x = np.rad2deg(study.configurations.axes[axes[1]])
    y = np.rad2deg(study.configurations.axes[axes[0]])
    paths = []
    for variant, columns in summaries.items():
        figure, panels = plt.subplots(1, 3, figsize=(15, 4.4), constrained_layout=True)
        for panel, (metric, label) in zip(panels, MAP_METRICS, strict=True):
            grid = worst_case_map(study, columns[metric], columns["status"])
            finite = grid[np.isfinite(grid)]
            shown = np.where(np.isposinf(grid), finite.max() if finite.size else np.nan, grid)
            mesh = panel.pcolormesh(x, y, shown, shading="nearest", cmap="viridis")
            figure.colorbar(mesh, ax=panel, label=label)
            panel.set_xlabel(f"q{axes[1] + 1} [deg]")
            panel.set_ylabel(f"q{axes[0] + 1} [deg]")
            panel.set_title(f"{metric} (worst over other joints)")
        figure.suptitle(f"{study.name}: variant {variant}")
        path = directory / f"maps_{variant}.png"
        _save(figure, path)
        plt.close(figure)
        paths.append(path)
    return paths


def plot_curves(study: Study, designs: Sequence[DesignTask], directory: Path) -> list[Path]:
    """a-b curves of every variant overlaid, for the first few in-limit configurations."""
    try:
        from isodesign.analysis.ab_curve import ab_curves
        from isodesign.analysis.plots import plot_ab_curves
    except ImportError:  # the analysis plots are optional for a study
        return []
    from isodesign.analysis.normalise import normalise
    from isodesign.description.robot import RobotDescription
    from isodesign.dynamics.compiled import evaluate_operational

    limit = study.spec.output.curve_plots_limit
    count = min(study.configurations.count, 10 * max(limit, 1))
    block = study.configurations.block(0, count)
    chosen = np.flatnonzero(block.in_limits)[:limit]
    if chosen.size == 0:
        return []
    curves: dict[int, list[tuple[str, Any]]] = {int(i): [] for i in chosen}
    for design in designs:
        op = evaluate_operational(RobotDescription.from_dict(design.robot), block.q[chosen])
        ok = np.flatnonzero(~op.singular)
        for name, lower, upper in design.variants:
            if ok.size == 0:
                continue
            norm = normalise(op.take(ok), np.asarray(lower), np.asarray(upper))
            for k, curve in zip(ok.tolist(), ab_curves(norm), strict=True):
                curves[int(chosen[k])].append((name, curve))
    paths = []
    for index, labelled in curves.items():
        if not labelled:
            continue
        cid = int(block.config_id[index])
        path = directory / f"ab_curve_config{cid}.png"
        path.parent.mkdir(parents=True, exist_ok=True)
        degrees = ", ".join(f"{v:.4g}" for v in np.rad2deg(block.q[index]))
        plot_ab_curves(
            sorted(labelled, key=lambda item: item[0]),
            path,
            title=f"config_id {cid}: q = [{degrees}] deg",
        )
        paths.append(path)
        paths += _isotropy_curves(study, designs, block.q[index], cid, directory)
    return paths


def _isotropy_curves(
    study: Study, designs: Sequence[DesignTask], q: NDArray[np.float64], cid: int, directory: Path
) -> list[Path]:
    """a-b, a-e and b-e curves of one configuration, one figure per variant."""
    from isodesign.analysis.configuration import analyse_configuration
    from isodesign.analysis.plots import plot_isotropy_curves
    from isodesign.description.robot import RobotDescription

    paths = []
    for design in designs:
        robot = RobotDescription.from_dict(design.robot)
        for name, _, upper in design.variants:
            scale = np.asarray(upper) / robot.torque_upper
            try:
                analysis = analyse_configuration(robot, q, weights=study.weights, scale=scale)
            except SolverError:  # the analysis' independent polytope check; tables are unaffected
                continue
            if analysis.status != Status.OK:
                continue
            path = directory / f"isotropy_curves_config{cid}_{name}.png"
            plot_isotropy_curves(
                analysis, path, title=f"{study.name}: config_id {cid}, variant {name}"
            )
            paths.append(path)
    return paths


def write_plots(
    study: Study,
    designs: Sequence[DesignTask],
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
    directory: Path,
) -> list[Path]:
    """Maps for grids, curves for list and random studies; returns the files written."""
    directory.mkdir(parents=True, exist_ok=True)
    if map_axes(study) is not None:
        return plot_maps(study, summaries, directory)
    return plot_curves(study, designs, directory)
