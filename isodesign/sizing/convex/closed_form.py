"""What the convex sizing knows without a solver: the least bounds and infeasibility proofs.

Every requirement row involves one joint, and the only coupling besides the budget is a shared
motor (equal motor-side bounds). So for given requirement levels the componentwise least
feasible bounds are known in closed form — each joint's largest requirement, raised to its lower
bound and to its motor group's largest motor-side need — and the levels are feasible iff those
bounds meet the caps. For ``min_cost`` (positive costs) that point is the optimum. For
``max_scale`` it makes feasibility at scale ``t`` a monotone test, so the optimum is also found by
bisection. These are the proofs behind an ``infeasible`` verdict and the fallback when the LP
solver fails.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray

FEASIBILITY_TOLERANCE = 1e-9
"""Relative slack under which a closed-form requirement counts as exceeding a cap or budget."""
BISECTION_STEPS = 200
"""Most halvings of the ``max_scale`` bracket (ends earlier at machine precision)."""


@dataclass(frozen=True, eq=False)
class JointLimits:
    """Per-joint limits of the bounds.

    Attributes:
        gear_ratios: (n,) ``|G|`` [-] (shared motors have equal ``tau_i / |G_i|``).
        caps: (n,) largest bound [N*m] (``inf``: none).
        lower_bounds: (n,) smallest bound [N*m] (0: none).
        shared_motors: Groups of 0-based joints with one motor type.
    """

    gear_ratios: FloatArray
    caps: FloatArray
    lower_bounds: FloatArray
    shared_motors: tuple[tuple[int, ...], ...]

    def couple(self, required: FloatArray) -> FloatArray:
        """The least bounds >= ``required`` that give each motor group one motor-side bound."""
        bound = np.array(required, dtype=float)
        for group in self.shared_motors:
            index = list(group)
            motor = np.max(required[index] / self.gear_ratios[index])
            bound[index] = motor * self.gear_ratios[index]
        return bound

    def least_bounds(self, required: FloatArray) -> FloatArray:
        """``required`` raised to the lower bounds, then coupled."""
        return self.couple(np.maximum(required, self.lower_bounds))

    def excess(self, bound: FloatArray) -> FloatArray:
        """``(bound - cap) / cap`` where a cap is set, ``-inf`` elsewhere."""
        finite = np.isfinite(self.caps)
        excess = np.full(bound.shape, -np.inf)
        excess[finite] = (bound[finite] - self.caps[finite]) / np.maximum(self.caps[finite], 1e-300)
        return excess

    def fits(self, bound: FloatArray) -> bool:
        return bool(np.all(self.excess(bound) <= FEASIBILITY_TOLERANCE))

    def driver(self, joint: int, required: FloatArray) -> int:
        """The joint whose requirement sets ``joint``'s bound (itself, or its motor partner)."""
        for group in self.shared_motors:
            if joint in group:
                index = list(group)
                return index[int(np.argmax(required[index] / self.gear_ratios[index]))]
        return joint


def largest_scale(feasible, start: float = 1.0) -> float:
    """The largest ``t >= 0`` with ``feasible(t)`` for a monotone test true at 0 (``inf`` if
    it holds at every scale tried up to 1e300)."""
    low, high = 0.0, max(start, 1e-12)
    while feasible(high):
        low, high = high, 2.0 * high
        if high > 1e300:
            return np.inf
    for _ in range(BISECTION_STEPS):
        middle = 0.5 * (low + high)
        if not low < middle < high:
            break
        low, high = (middle, high) if feasible(middle) else (low, middle)
    return low
