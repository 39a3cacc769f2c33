"""Independent references for the load analyses: pinocchio's A, J, g and a zonotope built here.

Nothing is shared with :mod:`isodesign.analysis` beyond the robot description: the facets come
from an SVD null vector of each (m-1)-subset of ``B = J_t A^-1``'s columns.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from isodesign.description.robot import RobotDescription
from isodesign.description.task import Task
from isodesign.reference.pinocchio_model import build_pinocchio_model


@dataclass(frozen=True)
class Reference:
    """Pinocchio's terms at one configuration, the task rows of the Jacobian."""

    mass: np.ndarray
    jacobian: np.ndarray  # (6, n)
    gravity: np.ndarray
    task: Task

    @property
    def task_jacobian(self) -> np.ndarray:
        return self.jacobian[list(self.task.rows)]

    @property
    def mobility(self) -> np.ndarray:
        """``B = J_t A^-1``."""
        return self.task_jacobian @ np.linalg.inv(self.mass)

    def wrench_jacobian(self) -> tuple[np.ndarray, np.ndarray]:
        """The task's linear and angular rows of ``J_t`` (the wrench's components)."""
        jt = self.task_jacobian
        return jt[list(self.task.linear_rows)], jt[list(self.task.angular_rows)]


def reference(robot: RobotDescription, q: np.ndarray, task: Task | None = None) -> Reference:
    ref = build_pinocchio_model(robot)
    mass = np.array(pin.crba(ref.model, ref.data, q))
    mass = np.triu(mass) + np.triu(mass, 1).T
    gravity = np.array(pin.computeGeneralizedGravity(ref.model, ref.data, q))
    return Reference(mass, ref.tool_jacobian(q), gravity, robot.task if task is None else task)


def facets(ref: Reference) -> list[np.ndarray]:
    """Unit normals (one per pair ``+-h``) of the zonotope ``B box``, from SVD null vectors."""
    b = ref.mobility
    m, n = b.shape
    normals = []
    for subset in itertools.combinations(range(n), m - 1):
        columns = b[:, list(subset)]
        u, sigma, _ = np.linalg.svd(columns, full_matrices=True)
        if m > 1 and sigma[-1] < 1e-10 * sigma[0]:
            continue
        normals.append(u[:, -1])
    return normals


def margin(
    robot: RobotDescription,
    ref: Reference,
    a: float = 0.0,
    b_level: float = 0.0,
    force: float = 0.0,
    moment: float = 0.0,
) -> float:
    """The smallest normalised margin of every facet and holding row (no speed) [-]."""
    lower, upper = robot.torque_lower, robot.torque_upper
    half, centre = 0.5 * (upper - lower), 0.5 * (upper + lower)
    jv, jw = ref.wrench_jacobian()
    linear, angular = list(ref.task.linear_rows), list(ref.task.angular_rows)
    smallest = np.inf
    mobility = ref.mobility
    for h in facets(ref):
        coupling = mobility.T @ h
        support = np.abs(coupling) @ half
        load = h @ mobility @ (centre - ref.gravity)
        demand = (
            a * np.linalg.norm(h[linear])
            + b_level * np.linalg.norm(h[angular])
            + force * np.linalg.norm(jv @ coupling)
            + moment * np.linalg.norm(jw @ coupling)
        )
        smallest = min(smallest, (support - abs(load) - demand) / support)
    slack = 1.0 - np.abs((ref.gravity - centre) / half)
    hold = (force * np.linalg.norm(jv, axis=0) + moment * np.linalg.norm(jw, axis=0)) / half
    if ref.task.dimension < robot.dof:
        smallest = min(smallest, float(np.min(slack - hold)))
    return float(smallest)
