"""Proof that no motor and gear can satisfy one joint: a per-joint convex bound, cell by cell.

IPOPT stopping without a feasible point says nothing about feasibility (the NLP is not
convex). A verdict ``infeasible`` needs a proof; this module gives one joint at a time.

Joint ``j``'s requirement rows depend on the design only through its own reflected inertia
``d_j = G_j^2 J(m_j)`` and the carried motor masses ``c`` (row ``j`` of ``R = A J^-1`` sees only
``A``'s row ``j``; gravity and the Christoffel symbols see the link masses), and each row's
demand ``a |r_v(pi)| + b |r_w(pi)| +- g(pi) + e^2 lambda+(pi)`` is *convex* in ``pi = (d, c)``
(norms and the largest eigenvalue of affine functions; ``lambda+ >= max(0, u^T Q u)`` for any unit
``u``, so eigenvector cuts under-estimate it). Over a cell ``m_j in [m_a, m_b]``,
``G_j in [G_a, G_b]`` of the joint's motor and gear ranges, ``d_j`` lies in
``[G_a^2 J(m_a), G_b^2 J(m_b)]``, the mass motor ``j`` adds to the link before it in
``[M(m_a), M(m_b)]`` and every other carried mass in its own range, while the joint's torque is at
most ``min(cap, G_b m_b)``. If the least largest demand over that box (a small SOCP) exceeds the
torque, no design in the cell works. Cells not refuted are split; when every cell of the joint's
ranges is refuted, the problem is proven infeasible. Any subset of configurations gives a valid
proof, so only the joint's worst few are used.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import cvxpy as cp
import numpy as np

from isodesign.arrays import FloatArray

if TYPE_CHECKING:
    from isodesign.sizing.nlp.program import NlpSizing

PROOF_MARGIN = 1e-4
"""A cell is refuted only when its least demand exceeds its torque by this (relative)."""
CONFIGURATIONS = 6
"""The joint's worst configurations (at the design of least violation) used in the bound."""
GRID = (8, 4)
"""Initial cells over the motor-torque and gear-ratio ranges (log spaced)."""
MAX_SOLVES = 2000
"""Most cell solves per joint before giving up (not proven)."""
MAX_DEPTH = 9
"""Most halvings of a cell in each direction."""


@dataclass(frozen=True)
class JointProof:
    """The outcome for one joint.

    Attributes:
        joint: 1-based joint.
        proven: Every cell of the joint's motor and gear ranges is refuted.
        cells: Cells solved.
        configs: The configurations (0-based rows) the bound used.
    """

    joint: int
    proven: bool
    cells: int
    configs: tuple[int, ...]


class _CellBound:
    """The SOCP ``min z`` over a box of ``pi`` for one joint (DPP: the box is a parameter)."""

    def __init__(self, nlp: NlpSizing, joint: int, configs: np.ndarray, cuts: dict):
        affine, levels = nlp.affine, nlp.levels
        base = affine.base
        size = affine.size
        self.pi = cp.Variable(size)
        self.low = cp.Parameter(size)
        self.high = cp.Parameter(size)
        z = cp.Variable()
        delta = self.pi - affine.nominal
        constraints = [self.pi >= self.low, self.pi <= self.high]
        for k in configs:
            rv = base.reflected[k, joint, :3] + affine.reflected[:, k, joint, :3].T @ delta
            rw = base.reflected[k, joint, 3:] + affine.reflected[:, k, joint, 3:].T @ delta
            gravity = base.gravity[k, joint] + affine.gravity[:, k, joint] @ delta
            accel = levels.a * cp.norm(rv) + levels.b * cp.norm(rw) + nlp.wrench[k, joint]
            for sign in (1.0, -1.0):
                velocity = 0.0
                if levels.e2 > 0:
                    t = cp.Variable(nonneg=True)
                    for u in cuts[(int(k), sign)]:
                        form0 = float(u @ nlp.q_base[k, joint] @ u)
                        form1 = np.einsum("i,pij,j->p", u, nlp.q_basis[:, k, joint], u)
                        constraints.append(t >= sign * (form0 + form1 @ delta))
                    velocity = levels.e2 * t
                constraints.append(accel + sign * gravity + velocity <= z)
        self.problem = cp.Problem(cp.Minimize(z), constraints)
        self.z = z

    def least_demand(self, low: FloatArray, high: FloatArray) -> float | None:
        """The least largest demand [N*m] over the box, or None if the solver failed."""
        self.low.value, self.high.value = low, high
        try:
            self.problem.solve(solver=cp.CLARABEL)
        except cp.SolverError:
            return None
        if self.problem.status != cp.OPTIMAL or self.z.value is None:
            return None
        return float(self.z.value)


def prove_joint(nlp: NlpSizing, joint: int, x: FloatArray) -> JointProof:
    """Try to prove that no design within the ranges satisfies ``joint`` (0-based); ``x`` is the
    design of least violation (its worst configurations and eigenvectors seed the bound)."""
    n = nlp.robot.dof
    violation, upper, lower = nlp.exact(x)
    worst = np.argsort(-np.nanmax(violation[:, joint, :], axis=-1))
    configs = worst[:CONFIGURATIONS]
    cuts = {}
    for k in configs:
        cuts[(int(k), 1.0)] = [upper[k, joint]]
        cuts[(int(k), -1.0)] = [lower[k, joint]]
    lbx, ubx = nlp.variable_bounds()
    family, motor0, gear0 = nlp.family, nlp.motor0, nlp.gear0
    # the full box of pi: every motor and gear at its range limits
    motor_lo, motor_hi = motor0 * lbx[:n], motor0 * ubx[:n]
    gear_lo, gear_hi = gear0 * lbx[n:], gear0 * ubx[n:]
    rotor_lo = family.rotor_inertia(motor_lo, motor0, nlp.rotor0)
    rotor_hi = family.rotor_inertia(motor_hi, motor0, nlp.rotor0)
    added_lo = family.added_mass(motor_lo, motor0)
    added_hi = family.added_mass(motor_hi, motor0)
    low = np.concatenate(
        [gear_lo**2 * np.minimum(rotor_lo, rotor_hi), np.minimum(added_lo, added_hi)[1:]]
    )
    high = np.concatenate(
        [gear_hi**2 * np.maximum(rotor_lo, rotor_hi), np.maximum(added_lo, added_hi)[1:]]
    )
    bound = _CellBound(nlp, joint, configs, cuts)
    cap = nlp.caps[joint]
    cells = [
        (np.log(lbx[joint]), np.log(ubx[joint]), np.log(lbx[n + joint]), np.log(ubx[n + joint]), 0)
    ]
    cells = _split(cells[0], *GRID)
    solved = 0
    while cells:
        if solved >= MAX_SOLVES:
            return JointProof(joint + 1, False, solved, tuple(int(k) for k in configs))
        m_a, m_b, g_a, g_b, depth = cells.pop()
        motor_a, motor_b = motor0[joint] * np.exp(m_a), motor0[joint] * np.exp(m_b)
        ratio_a, ratio_b = gear0[joint] * np.exp(g_a), gear0[joint] * np.exp(g_b)
        rotor = family.rotor_inertia(np.array([motor_a, motor_b]), motor0[joint], nlp.rotor0[joint])
        cell_low, cell_high = low.copy(), high.copy()
        cell_low[joint] = ratio_a**2 * float(np.min(rotor))
        cell_high[joint] = ratio_b**2 * float(np.max(rotor))
        if joint >= 1:  # motor j rides on link j-1: carried mass c_(j-1)
            added = family.added_mass(np.array([motor_a, motor_b]), motor0[joint])
            cell_low[n + joint - 1] = float(np.min(added))
            cell_high[n + joint - 1] = float(np.max(added))
        torque = min(cap, ratio_b * motor_b)
        demand = bound.least_demand(cell_low, cell_high)
        solved += 1
        if demand is not None and demand > torque * (1 + PROOF_MARGIN):
            continue
        if depth >= MAX_DEPTH:
            return JointProof(joint + 1, False, solved, tuple(int(k) for k in configs))
        cells.extend(_split((m_a, m_b, g_a, g_b, depth), 2, 2))
    return JointProof(joint + 1, True, solved, tuple(int(k) for k in configs))


def _split(cell: tuple, motors: int, gears: int) -> list[tuple]:
    m_a, m_b, g_a, g_b, depth = cell
    m_edges = np.linspace(m_a, m_b, motors + 1)
    g_edges = np.linspace(g_a, g_b, gears + 1) if g_b > g_a else np.array([g_a, g_b])
    return [
        (m_edges[i], m_edges[i + 1], g_edges[k], g_edges[k + 1], depth + 1)
        for i in range(motors)
        for k in range(g_edges.size - 1)
    ]
