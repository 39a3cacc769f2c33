"""What a study's figures need of it, as plain data: the plans the plot process is sent.

A :class:`PlotPlan` holds what the figures of the sweep's results (a grid's maps, a random
study's distributions) need, a :class:`CurvePlan` what the curve figures of a few
configurations need; :mod:`isodesign.study.outputs.plot_plans` builds both from a study. Being plain
data, they let the plot process draw without importing the study schema.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from isodesign.description.robot import RobotDescription

MAP_METRICS = (
    ("a_iso", "a_limit_joint", "a_iso [m/s^2]"),
    ("b_iso", "b_limit_joint", "b_iso [rad/s^2]"),
    ("e_max", "e_limit_joint", "e_max [-]"),
)
PANEL_LABELS = tuple((metric, label) for metric, _, label in MAP_METRICS)
"""``(metric, axis label)`` of the three panels of a map or distribution figure."""
LOAD_METRICS = (
    ("f_iso", "f_limit_joint", "f_iso [N]"),
    ("m_iso", "m_limit_joint", "m_iso [N*m]"),
    ("max_payload", "payload_limit_row", "max_payload [kg]"),
)
"""The loads' panels: the force and moment held (limiting actuator) and the largest payload
(limiting requirement row), when the study has them."""
DRAWN_COLUMNS = (
    *(metric for metric, _, _ in MAP_METRICS + LOAD_METRICS),
    *(j for _, j, _ in MAP_METRICS + LOAD_METRICS),
    "status",
)
"""The summary columns the maps and distributions read (the loads' where present)."""

Levels = Mapping[str, list[tuple[str, float]]]
"""Per map quantity, the required values as ``(kind, value)``, kind ``min`` or ``max``."""

Share = tuple[int, int]
"""``(k, count)``: draw the figures k, k + count, k + 2 count... of a plot set (its share when
``count`` processes draw it); ``(0, 1)`` draws them all."""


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
        loads: The load metrics drawn (of :data:`LOAD_METRICS`); none: no load figures.
        rows: Per variant, the labels of its requirement rows, index 0 for none
            (:func:`~isodesign.study.chunk_loads.row_labels`): the load figures' codes.
        actuator_rows: Per variant, the row code of each actuator code (0, 1 ... n): the row
            that is that actuator alone.
    """

    name: str
    random: bool
    grid: MapGrid | None
    curves: int
    faces: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    levels: Mapping[str, Levels] = field(default_factory=dict)
    loads: tuple[str, ...] = ()
    rows: Mapping[str, tuple[str, ...]] = field(default_factory=dict)
    actuator_rows: Mapping[str, tuple[int, ...]] = field(default_factory=dict)

    @property
    def draws_curves(self) -> bool:
        """Whether the plots include curve figures (never a grid's, whose plots are maps)."""
        return self.grid is None and self.curves > 0

    @property
    def draws_results(self) -> bool:
        """Whether they include figures of the sweep's results: maps, or distributions."""
        return self.grid is not None or self.random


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


def drawn_columns(
    summaries: Mapping[str, Mapping[str, NDArray[Any]]],
) -> dict[str, dict[str, NDArray[Any]]]:
    """Per variant, the columns of ``summaries`` the figures read (:data:`DRAWN_COLUMNS`)."""
    return {
        variant: {name: columns[name] for name in DRAWN_COLUMNS if name in columns}
        for variant, columns in summaries.items()
    }
