"""Yoshikawa's dynamic manipulability ellipsoid in the same normalisation, for comparison.

Yoshikawa bounds the normalised torque by the 2-norm ball ``|tau_tilde|_2 <= 1`` (instead of the
hypercube) and treats ``x = [vdot; wdot]`` as one vector. Without gravity the reachable set is
the ellipsoid ``{x : |E x|_2 <= 1}``, ``E = [E_v E_w]`` (n x 6), with semi-axes
``1 / sigma_j(E)``; its smallest semi-axis ``1 / sigma_max(E)`` is a conservative isotropic
acceleration, because ``|E x|_inf <= |E x|_2``.

**Gravity shift (definition used here).** With gravity the ellipsoid is
``{x : |E x + g_tilde|_2 <= 1}``, centred at ``-E^+ g_tilde``. We report the radius of the ball
*centred at zero* that ``|E x|_2 <= sigma_max |x|`` guarantees inside it,

.. math::

    r_g = \\max(1 - |\\tilde g|_2,\\ 0) / \\sigma_{max}(E),

i.e. the semi-axes scaled by ``1 - |g_tilde|``. It is a lower bound of the true distance to the
shifted ellipsoid's boundary and of the isotropic accelerations a and b.

The linear-only variant uses ``E_v`` (ellipsoid of vdot at wdot = 0); the angular-only one ``E_w``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.analysis.normalise import NormalisedTerms
from isodesign.dynamics.terms import FloatArray


@dataclass(frozen=True, eq=False)
class ManipulabilityBatch:
    """Smallest semi-axes of Yoshikawa's ellipsoids at N configurations (NaN if singular).

    Attributes:
        combined: (N,) ``1 / sigma_max([E_v E_w])`` (mixed units, as Yoshikawa).
        combined_gravity: (N,) the same scaled by ``max(1 - |g_tilde|, 0)``.
        linear: (N,) ``1 / sigma_max(E_v)`` [m/s^2].
        linear_gravity: (N,) the same scaled by ``max(1 - |g_tilde|, 0)`` [m/s^2]; <= a.
        angular: (N,) ``1 / sigma_max(E_w)`` [rad/s^2].
        angular_gravity: (N,) the same scaled by ``max(1 - |g_tilde|, 0)`` [rad/s^2]; <= b.
    """

    combined: FloatArray
    combined_gravity: FloatArray
    linear: FloatArray
    linear_gravity: FloatArray
    angular: FloatArray
    angular_gravity: FloatArray


def _largest_singular_value(matrices: FloatArray) -> FloatArray:
    gram = np.einsum("nki,nkj->nij", matrices, matrices)
    return np.sqrt(np.maximum(np.linalg.eigvalsh(gram)[:, -1], 0.0))


def dynamic_manipulability(norm: NormalisedTerms) -> ManipulabilityBatch:
    """Yoshikawa's smallest semi-axes, with and without the gravity shift (see the module)."""
    clean = ~norm.singular
    linear = np.where(clean[:, None, None], norm.torque_linear, 0.0)
    angular = np.where(clean[:, None, None], norm.torque_angular, 0.0)
    gravity = np.where(clean[:, None], norm.gravity, 0.0)
    shrink = np.maximum(1.0 - np.linalg.norm(gravity, axis=1), 0.0)
    values = {}
    for name, matrices in (
        ("combined", np.concatenate([linear, angular], axis=2)),
        ("linear", linear),
        ("angular", angular),
    ):
        with np.errstate(divide="ignore"):
            axis = 1.0 / _largest_singular_value(matrices)
        axis[norm.singular] = np.nan
        values[name] = axis
        values[f"{name}_gravity"] = axis * shrink
    return ManipulabilityBatch(**values)
