"""The zonotope's face rows as closed-form functions of the drive parameters, for the NLP.

For a redundant arm or a reduced task the faces of the admissible set
(:mod:`isodesign.analysis.faces`) go through ``A^-1``, but every quantity a face row needs can
be written without inverting the mass matrix, from the joint-space terms, which are *affine* in
``pi = [d_1 .. d_n, c_1 .. c_{n-1}]`` (:class:`~isodesign.sizing.catalogue.coupled_rows.JointSpaceBasis`),
and the kinematics, which do not depend on it. With ``N_0`` (n x (n-m)) an orthonormal basis
of the null space of the task Jacobian ``J_t`` and ``J_t^+`` its pseudo-inverse:

* the null space of ``B = J_t A^-1`` is spanned by ``V = A N_0`` (``B A N_0 = J_t N_0 = 0``):
  affine in ``pi``;
* a face's coupling ``c`` is zero on the (m-1)-subset ``S`` and, on the complement ``T``, the
  generalised cross product of ``V``'s rows in ``T`` (orthogonal to them): a polynomial of
  degree n-m in ``pi`` (affine for a 7-joint arm and the six-component task);
* its normal is ``h = (J_t^+)^T A c``: ``c^T A N_0 = 0`` puts ``A c`` in the row space of
  ``J_t``, so ``h^T J_t A^-1 = c^T`` exactly;
* its load is ``c . g`` and its velocity form ``M = -J_bar^T [sum_l h_l H_l - sum_k c_k
  Gamma_k] J_bar`` with the dynamically consistent inverse written as
  ``J_bar = J_t^+ - N_0 (N_0^T A N_0)^-1 N_0^T A J_t^+`` (the unique inverse of ``J_t`` with
  ``N_0^T A J_bar = 0``; ``N_0^T A N_0`` is (n-m) x (n-m), a number for the Panda).

So each row ``a |h_v| + b |h_w| +- c.g + e^2 u^T Q u <= sum_k |c_k| tau_k`` is a smooth
closed-form function of the NLP's variables, as exact as the analysis's faces (which have the
same normal and coupling up to a positive or negative scale; both sides of a face pair are
rows, so the scale does not matter). ``|c_k|`` is written ``sqrt(c_k^2 + eps^2) - eps``, never
above ``|c_k|`` (the row is at most ``eps`` conservative) and smooth where ``c_k`` changes sign.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from isodesign.analysis.faces import face_joints, form_scale, generalised_cross
from isodesign.arrays import FloatArray
from isodesign.description.task import Task
from isodesign.sizing.catalogue.coupled_rows import JointSpaceBasis

SMOOTH_ABS = 1e-9
"""``eps`` of the smooth ``|c_k|``, relative to the face's coupling at the start [-]."""


def _sparse(matrix: FloatArray) -> ca.DM:
    """``matrix`` as a CasADi matrix without its zero entries (they would be nodes of every
    expression and of its derivatives otherwise)."""
    out = ca.DM(matrix)
    return ca.sparsify(out)


class FaceRows:
    """Face rows of a redundant arm at N configurations (see the module docstring).

    Args:
        basis: The joint-space terms, linear in ``pi``, at the configurations.
        task: The task (m <= n components).
        weights: The 6 diagonal velocity weights of ``W`` (None: identity).
    """

    def __init__(self, basis: JointSpaceBasis, task: Task, weights: FloatArray | None):
        self.basis, self.task = basis, task
        count, n = basis.q.shape
        m = task.dimension
        jt = basis.jacobian[:, list(task.rows)]
        _, _, vt = np.linalg.svd(jt)
        self.null = np.swapaxes(vt[:, m:, :], 1, 2)  # (N, n, n-m)
        self.pinv = np.linalg.pinv(jt)  # (N, n, m)
        self.hessian = basis.hessian[:, list(task.rows)].reshape(count, m, n * n)
        self.subsets = tuple(tuple(j - 1 for j in joints) for joints in face_joints(n, m))
        scale = form_scale(weights, task)
        self.form_scale = np.ones(m) if scale is None else scale
        self.n, self.m = n, m

    # ----- numeric: the same coupling as the symbolic rows, for orientation --------------
    def couplings(self, mass: FloatArray) -> FloatArray:
        """(N, F, n) the couplings ``c`` of the rows for (N, n, n) mass matrices."""
        v = mass @ self.null  # (N, n, n-m)
        out = np.zeros((mass.shape[0], len(self.subsets), self.n))
        for f, subset in enumerate(self.subsets):
            out[:, f, list(subset)] = generalised_cross(v[:, list(subset), :])
        return out

    # ----- symbolic ------------------------------------------------------------------------
    def configuration(self, k: int, pi) -> dict:
        """The symbolic terms shared by every face of configuration ``k`` at ``pi`` (SX)."""
        b, n = self.basis, self.n
        mass = ca.reshape(
            ca.DM(b.mass0[k].reshape(-1, order="F"))
            + _sparse(b.mass[:, k].reshape(b.size, -1, order="F").T) @ pi,
            n,
            n,
        )
        gravity = ca.DM(b.gravity0[k]) + _sparse(b.gravity[:, k].T) @ pi
        null, pinv = ca.DM(self.null[k]), ca.DM(self.pinv[k])
        inner = null.T @ mass @ null
        jbar = pinv - null @ ca.solve(inner, null.T @ mass @ pinv)
        return {"mass": mass, "gravity": gravity, "v": mass @ null, "jbar": jbar, "pi": pi}

    def christoffel(self, k: int, pi):
        """(n, n*n) SX ``Gamma`` at configuration ``k`` (row i: ``Gamma_i`` flattened)."""
        b, n = self.basis, self.n
        flat = (
            ca.DM(b.christoffel0[k].reshape(-1, order="F"))
            + ca.DM(b.christoffel[:, k].reshape(b.size, -1, order="F").T) @ pi
        )
        return ca.reshape(flat, n, n * n)

    def face(self, k: int, f: int, terms: dict) -> dict:
        """Coupling ``c`` (n), normal ``h`` (m) and load ``c . g`` of face ``f`` (SX)."""
        subset = self.subsets[f]
        v = terms["v"][list(subset), :]
        size = len(subset)
        entries = []
        for j in range(size):
            rest = [r for r in range(size) if r != j]
            minor = ca.det(v[rest, :]) if size > 1 else ca.SX(1.0)
            entries.append(minor if j % 2 == 0 else -minor)
        c = ca.SX.zeros(self.n)
        for j, joint in enumerate(subset):
            c[joint] = entries[j]
        h = ca.DM(self.pinv[k]).T @ (terms["mass"] @ c)
        return {"c": c, "h": h, "load": ca.dot(c, terms["gravity"])}

    def velocity(self, k: int, face: dict, terms: dict, gamma, u: FloatArray):
        """``u^T Q u`` of the face's ``+h`` side (SX)."""
        w = terms["jbar"] @ ca.DM(self.form_scale * u)
        ww = ca.kron(w, w)
        hessian_part = ca.dot(face["h"], _sparse(self.hessian[k]) @ ww)
        return -(hessian_part - ca.dot(face["c"], gamma @ ww))

    def demand(self, face: dict, levels, sign: float):
        """``a |h_v| + b |h_w| + sign c.g`` of a face (SX), norms made smooth at zero."""
        h = face["h"]
        demand = sign * face["load"]
        for level, rows in ((levels.a, self.task.linear_rows), (levels.b, self.task.angular_rows)):
            if level > 0 and rows:
                part = h[list(rows)]
                demand = demand + level * ca.sqrt(ca.sumsqr(part) + 1e-30)
        return demand

    def support(self, face: dict, tau, eps: float):
        """``sum_k |c_k| tau_k`` with the smooth, never larger ``|c_k|`` (SX)."""
        c = face["c"]
        return ca.dot(ca.sqrt(c**2 + eps**2) - eps, tau)
