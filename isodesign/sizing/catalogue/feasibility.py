"""Exact feasibility of a joint's candidate parts, with bounds that spare most eigenvalues.

Tests on :class:`~isodesign.sizing.catalogue.joint_requirements.JointRows` and the joint's
:class:`~isodesign.sizing.catalogue.cycle_rows.CycleRows`, of every requirement at once: the
acceleration requirement within the part's repeated peak torque; when holding is required, the
gravity torque ``|g_i|`` (the arm and its payload at rest) within its rated torque — ``g_i``
depends on the carried masses only, not on the part's inertia; and along each duty cycle the
peak ``|tau|`` within the repeated peak, the RMS torque within the rated torque and the
cubic-mean torque within the average-torque limit (the ratings of
:class:`~isodesign.sizing.catalogue.ratings.PartBounds`).

* :meth:`JointCheck.feasible` — given the masses carried beyond the joint, which parts meet
  the requirement at every configuration and along every cycle. Norms, gravity and cycle
  torques are exact and cheap; the velocity eigenvalues are bounded by Weyl's inequalities
  around eigenvalues precomputed at a reference mass vector, and computed exactly only where
  the bound exceeds the part's torque.
* :meth:`JointCheck.possible` — a *necessary* condition for a part to be feasible for some
  carried masses in a box (every mass between the lightest and heaviest part it may be): lower
  bounds of each term over the box. A part that fails it is in no feasible selection.
"""

from __future__ import annotations

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.dynamics.spectra import eigenvalue_range
from isodesign.sizing.catalogue.cycle_rows import CycleLoads, CycleRows
from isodesign.sizing.catalogue.joint_requirements import JointRows
from isodesign.sizing.catalogue.ratings import PartBounds


class JointCheck:
    """Feasibility of the parts of one joint.

    Args:
        rows: The joint's requirement coefficients.
        inertia: (P,) reflected inertias of the candidate parts [kg*m^2].
        bounds: Their ratings over their service factors.
        reference: (L,) carried masses at which the eigenvalues are precomputed [kg].
        holding: Holding within the rated torque is required.
        cycles: The joint's torque along each required duty cycle.
    """

    def __init__(
        self,
        rows: JointRows,
        inertia: FloatArray,
        bounds: PartBounds,
        reference: FloatArray,
        holding: bool = False,
        cycles: tuple[CycleRows, ...] = (),
    ):
        self.rows, self.inertia, self.bounds = rows, inertia, bounds
        self.torque = bounds.peak
        self.holding, self.cycles = holding, cycles
        self.reference = np.asarray(reference, float)
        self.exact_eigenvalues = 0
        n = rows.gravity0.shape[0]
        self.velocity = rows.levels.e > 0
        if self.velocity:
            # eigenvalues at the reference, once per distinct inertia
            distinct, index = np.unique(inertia, return_inverse=True)
            low, high = eigenvalue_range(rows.all_forms(distinct, self.reference))
            self.low_ref, self.high_ref = low[index], high[index]
            if rows.carried:
                self.basis_low, self.basis_high = eigenvalue_range(rows.form_c)  # (N, L)
            else:
                self.basis_low = self.basis_high = np.zeros((n, 0))

    def subset(self, keep: np.ndarray) -> JointCheck:
        """The same test for the parts ``keep`` (indices or a mask) only."""
        other = object.__new__(JointCheck)
        other.__dict__.update(self.__dict__)
        other.inertia, other.bounds = self.inertia[keep], self.bounds.subset(keep)
        other.torque = other.bounds.peak
        if self.velocity:
            other.low_ref, other.high_ref = self.low_ref[keep], self.high_ref[keep]
        return other

    def _eigen_bounds(self, carried: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(P, N) upper bounds of ``max(lambda_max, 0)`` and ``max(-lambda_min, 0)``."""
        delta = carried - self.reference
        up = np.where(delta >= 0, delta * self.basis_high, delta * self.basis_low).sum(axis=1)
        down = np.where(delta >= 0, delta * self.basis_low, delta * self.basis_high).sum(axis=1)
        return np.maximum(self.high_ref + up, 0.0), np.maximum(-(self.low_ref + down), 0.0)

    def feasible(self, parts: np.ndarray, carried: FloatArray) -> np.ndarray:
        """(len(parts),) which of ``parts`` meet the requirements everywhere with ``carried``."""
        acceleration, gravity = self.rows.static_terms(self.inertia[parts], carried)
        meets = self._accelerating(parts, carried, acceleration, gravity)
        if self.holding:
            meets &= np.max(np.abs(gravity)) <= self.bounds.rated[parts]
        for cycle in self.cycles:
            if not meets.any():
                break
            which = parts[meets]
            meets[meets] = self._within(which, cycle.loads(self.inertia[which], carried))
        return meets

    def _within(self, parts: np.ndarray, loads: CycleLoads) -> np.ndarray:
        """Which of ``parts`` carry the cycle ``loads`` within their ratings."""
        bounds = self.bounds
        return (
            (loads.peak <= bounds.peak[parts])
            & (loads.rms <= bounds.rated[parts])
            & (loads.average <= bounds.average[parts])
        )

    def _accelerating(
        self, parts: np.ndarray, carried: FloatArray, acceleration: FloatArray, gravity: FloatArray
    ) -> np.ndarray:
        """Which of ``parts`` meet the acceleration requirement within their repeated peak."""
        rows = self.rows
        torque = self.torque[parts][:, None]
        upper_face = acceleration + gravity
        lower_face = acceleration - gravity
        if not self.velocity:
            return np.all(np.maximum(upper_face, lower_face) <= torque, axis=1)
        bound_up, bound_down = self._eigen_bounds(carried)
        e2 = rows.levels.e2
        bound = np.maximum(upper_face + e2 * bound_up[parts], lower_face + e2 * bound_down[parts])
        unsure = bound > torque
        if not unsure.any():
            return np.ones(parts.size, dtype=bool)
        which, configs = np.nonzero(unsure)
        self.exact_eigenvalues += which.size
        lowest, highest = eigenvalue_range(rows.forms(self.inertia[parts][which], carried, configs))
        exact = np.maximum(
            upper_face[which, configs] + e2 * np.maximum(highest, 0.0),
            lower_face[which, configs] + e2 * np.maximum(-lowest, 0.0),
        )
        violated = np.zeros(parts.size, dtype=bool)
        np.logical_or.at(violated, which, exact > self.torque[parts][which])
        return ~violated

    def possible(self, low: FloatArray, high: FloatArray) -> np.ndarray:
        """(P,) parts that may be feasible for some carried masses in ``[low, high]`` (a
        necessary condition: False proves a part infeasible for every such mass vector)."""
        rows = self.rows
        mid = 0.5 * (low + high)

        def smallest(constant: FloatArray, slope: FloatArray) -> FloatArray:
            # min over the box of constant + slope . c (slope (..., L))
            return constant + np.minimum(slope * low, slope * high).sum(axis=-1)

        d = self.inertia[:, None, None]
        norms = []
        for r0, rd, rc in (
            (rows.linear0, rows.linear_d, rows.linear_c),
            (rows.angular0, rows.angular_d, rows.angular_c),
        ):
            at_mid = r0 + rc.transpose(0, 2, 1) @ mid + d * rd  # (P, N, 3)
            size = np.linalg.norm(at_mid, axis=-1, keepdims=True)
            u = np.divide(at_mid, size, out=np.zeros_like(at_mid), where=size > 0)
            constant = np.sum(u * (r0 + d * rd), axis=-1)
            slope = np.einsum("pnk,nlk->pnl", u, rc)
            norms.append(np.maximum(smallest(constant, slope), 0.0))  # |r| >= u.r
        acceleration = rows.levels.a * norms[0] + rows.levels.b * norms[1] + rows.wrench
        gravity_low = smallest(rows.gravity0, rows.gravity_c)
        gravity_high = -smallest(-rows.gravity0, -rows.gravity_c)
        up = acceleration + gravity_low
        down = acceleration - gravity_high
        if self.velocity:
            lo_delta, hi_delta = low - self.reference, high - self.reference

            def weyl(delta: FloatArray, rising: FloatArray, falling: FloatArray) -> FloatArray:
                return np.where(delta >= 0, delta * rising, delta * falling)

            # lambda_max >= lambda_max(ref) + sum of the least of each basis term over the box
            least = np.minimum(
                weyl(lo_delta, self.basis_low, self.basis_high),
                weyl(hi_delta, self.basis_low, self.basis_high),
            ).sum(axis=1)
            most = np.maximum(
                weyl(lo_delta, self.basis_high, self.basis_low),
                weyl(hi_delta, self.basis_high, self.basis_low),
            ).sum(axis=1)
            e2 = rows.levels.e2
            up = up + e2 * np.maximum(self.high_ref + least, 0.0)
            down = down + e2 * np.maximum(-(self.low_ref + most), 0.0)
        possible = np.max(np.maximum(up, down), axis=1) <= self.torque
        if self.holding:
            # |g| >= max(least g, -(largest g)) over the box
            holding = np.max(np.maximum(gravity_low, -gravity_high))
            possible &= holding <= self.bounds.rated
        everyone = np.arange(possible.size)
        for cycle in self.cycles:
            possible &= self._within(everyone, cycle.least_loads(self.inertia, low, high))
        return possible
