"""Christoffel symbols by automatic differentiation of the mass matrix: the check of the closed
form that :mod:`isodesign.dynamics.symbolic` builds from composite inertias (it shares none of
that closed form's algebra, only CasADi's differentiation)."""

from __future__ import annotations

import casadi as ca


def christoffel_by_differentiation(a: ca.SX, q: ca.SX) -> ca.SX:
    """Christoffel symbols by automatic differentiation of ``A`` (a check of the closed form)."""
    n = q.shape[0]
    d = ca.jacobian(ca.vec(a), q)  # row i + j n holds dA_ij/dq
    gamma = ca.SX(n, n * n)
    for i in range(n):
        for j in range(n):
            for k in range(j, n):
                value = 0.5 * (d[i + j * n, k] + d[i + k * n, j] - d[j + k * n, i])
                gamma[i, j * n + k] = value
                gamma[i, k * n + j] = value
    return gamma
