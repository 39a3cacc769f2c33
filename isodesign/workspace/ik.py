"""Damped-least-squares inverse kinematics, many seeds of many targets at once.

Every (target, seed) pair is one Levenberg-Marquardt iteration on the tool position and the
orientation goal (:mod:`isodesign.workspace.orientation`):

.. math::

    dq = (J^T J + \\lambda^2 I)^{-1} J^T e,\\qquad \\lambda^2 = \\tfrac12 |e|^2 + \\lambda_0^2,

with ``J`` the position rows and the projected angular rows, and the damping shrinking with the
error so the last steps are Newton steps (quadratic convergence) and a singular ``J`` costs no
stability. A step is at most :data:`MAX_STEP` long; after each step a revolute joint is brought
into its limits by whole turns where it can be and clamped where it cannot, a prismatic joint is
clamped, so every iterate is within the limits. Pairs that converge, or stall, leave the batch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import BoolArray, FloatArray, IntArray
from isodesign.workspace.kinematics import ChainKinematics
from isodesign.workspace.orientation import OrientationGoal

BASE_DAMPING = 1e-6
"""``lambda_0^2``: the damping left at zero error [m^2 or rad^2]."""

MAX_STEP = 0.5
"""Largest joint step [rad, m] of one iteration (a far seed approaches in several steps)."""

STALL_STEP = 1e-10
"""A pair whose step [rad, m] falls below this without converging has stalled (at the nearest
point of an unreachable target, or against a limit) and leaves the batch unconverged."""


@dataclass(frozen=True)
class JointWindow:
    """Where a joint's values are kept: its limits, and whether whole turns fit in them.

    Attributes:
        lower: (n,) lower limits [rad, m].
        upper: (n,) upper limits [rad, m].
        revolute: (n,) True for turning joints (values wrap by 2 pi).
    """

    lower: FloatArray
    upper: FloatArray
    revolute: BoolArray

    def project(self, q: FloatArray) -> FloatArray:
        """``q`` moved into the limits: a revolute joint by whole turns to its first value at or
        above the lower limit, and, if that is above the upper limit, to the limit nearer in
        angle; a prismatic joint clamped."""
        turns = np.where(self.revolute, np.ceil((self.lower - q) / (2 * np.pi)), 0.0)
        wrapped = q + 2 * np.pi * turns
        past_upper = wrapped - self.upper
        short_of_lower = self.lower - (wrapped - 2 * np.pi)
        nearer_lower = self.revolute & (past_upper > 0) & (short_of_lower < past_upper)
        return np.where(nearer_lower, self.lower, np.clip(wrapped, self.lower, self.upper))

    def seeds(self, rng: np.random.Generator, shape: tuple[int, int]) -> FloatArray:
        """(shape + (n,)) postures drawn uniformly in the limits (one turn at most)."""
        span = self.upper - self.lower
        span = np.where(self.revolute, np.minimum(span, 2 * np.pi), span)
        return self.lower + span * rng.random((*shape, self.lower.size))


@dataclass(frozen=True)
class Convergence:
    """The end of a batch of IK iterations.

    Attributes:
        q: (m, n) final postures [rad, m].
        converged: (m,) True where position and orientation met the tolerance.
        iterations: Iterations run on the slowest pair.
    """

    q: FloatArray
    converged: BoolArray
    iterations: int


def solve_batch(
    chain: ChainKinematics,
    goal: OrientationGoal,
    window: JointWindow,
    targets: FloatArray,
    q0: FloatArray,
    *,
    tolerance: float,
    max_iterations: int,
) -> Convergence:
    """Iterate the (m, n) seeds ``q0`` towards the (m, 3) ``targets`` [m] under ``goal``."""
    q = window.project(np.array(q0, dtype=float))
    converged = np.zeros(q.shape[0], dtype=bool)
    active: IntArray = np.arange(q.shape[0])
    iterations = 0
    eye = np.eye(chain.dof)
    while active.size and iterations <= max_iterations:
        poses = chain.poses(q[active], jacobian=True)
        assert poses.jacobian is not None
        position_error = targets[active] - poses.position
        done = (np.linalg.norm(position_error, axis=1) <= tolerance) & (
            goal.violation(poses.rotation) <= tolerance
        )
        converged[active[done]] = True
        keep = ~done
        active = active[keep]
        if not active.size or iterations == max_iterations:
            break
        angular_error, projection = goal.error(poses.rotation[keep])
        jac = poses.jacobian[keep]
        rows = np.concatenate([jac[:, :3], projection @ jac[:, 3:]], axis=1)
        error = np.concatenate([position_error[keep], angular_error], axis=1)
        damping = 0.5 * np.sum(error**2, axis=1) + BASE_DAMPING
        normal = np.einsum("mri,mrj->mij", rows, rows) + damping[:, None, None] * eye
        step = np.linalg.solve(normal, np.einsum("mri,mr->mi", rows, error)[..., None])[..., 0]
        length = np.max(np.abs(step), axis=1, keepdims=True)
        step *= np.minimum(1.0, MAX_STEP / np.maximum(length, 1e-300))
        q[active] = window.project(q[active] + step)
        active = active[length[:, 0] >= STALL_STEP]
        iterations += 1
    return Convergence(q, converged, iterations)
