"""The faces of the admissible set: every per-actuator (per-facet) coefficient, in one place.

At rest, the task accelerations an arm can produce with ``tau_lo <= tau <= tau_hi`` are the
zonotope ``Z = {B (tau - g)}``, ``B = J_t A^-1`` (m x n, ``J_t`` the task rows of the
Jacobian). Each face of ``Z`` comes as a pair ``+-h``, and everything the analysis and the
sizing say about isotropy is read off these pairs. For a face with normal ``h`` (m-vector,
split into its linear part ``h_v`` and angular part ``h_w`` over the task's components),
coupling ``c_k = h . b_k`` with the actuators, load ``gamma = h . B g`` and velocity form
``M`` (``theta_t^T M theta_t`` is the velocity torque against ``+h``):

.. math::

    a |h_v| + b |h_w| + e^2 \\lambda^+ \\le \\sum_k c_k^+ \\tau_{hi,k} - c_k^- \\tau_{lo,k} - \\gamma,
    \\qquad
    a |h_v| + b |h_w| + e^2 \\lambda^- \\le \\sum_k c_k^- \\tau_{hi,k} - c_k^+ \\tau_{lo,k} + \\gamma,

for all ``|vdot| <= a``, ``|wdot| <= b`` and speeds ``theta^T W theta <= e^2``, with
``lambda+ = max(lambda_max(Q), 0)``, ``lambda- = -min(lambda_min(Q), 0)``,
``Q = W^-1/2 M W^-1/2`` and ``c+ = max(c, 0)``, ``c- = max(-c, 0)``. The left-hand sides do not
depend on the torque bounds and the right-hand sides are linear in them: the analysis divides
each face by its support ``sum_k |c_k| (tau_hi,k - tau_lo,k) / 2``
(:func:`isodesign.analysis.normalise.normalise`), the sizing keeps them as LP rows
(:mod:`isodesign.sizing.requirements`).

**m = n** (a non-redundant arm, the paper's case): face ``i`` is actuator ``i`` alone
(``c = e_i``), ``h`` is row ``i`` of ``R = A J_t^-1`` and ``M = Mhat_i``
(:mod:`isodesign.dynamics.operational`); :func:`faces_from_operational` makes them.

**m < n** (redundant arm, or a reduced task): see :mod:`isodesign.analysis.zonotope`, which
builds the same object from the joint-space terms.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from isodesign.arrays import BoolArray, FloatArray
from isodesign.description.task import TWIST_COMPONENTS, Task
from isodesign.dynamics.spectra import eigenvalue_range
from isodesign.dynamics.terms import ConfigurationBatch, OperationalTerms
from isodesign.errors import ConfigError


def joint_label(joints: tuple[int, ...]) -> str:
    """The actuators a face saturates as written in tables: ``"2"``, or ``"2+4"``."""
    return "+".join(str(j) for j in joints)


def joint_value(joints: tuple[int, ...]) -> int | str:
    """The same for JSON: a number for one actuator (as for every non-redundant arm), else text."""
    return joints[0] if len(joints) == 1 else joint_label(joints)


@dataclass(frozen=True, eq=False)
class Faces(ConfigurationBatch):
    """The F face pairs ``+-h`` of the admissible set at N configurations (torque units).

    Attributes:
        q: (N, n) configurations [rad].
        linear: (N, F, m_v) ``h_v``, the normal over the task's linear components
            [N*m per m/s^2, up to the face's scale].
        angular: (N, F, m_w) ``h_w`` over the angular components [N*m per rad/s^2].
        gravity: (N, F) ``h . B g`` [N*m].
        velocity_forms: (N, F, m, m) symmetric ``M`` of each face's ``+h`` side, un-weighted
            (the ``-h`` side's is ``-M``).
        torque_map: (N, n, m) ``J_t^T Lambda_t`` (``= A J_t^-1`` when m = n): the joint
            torque of a task acceleration without internal motion; its normalised columns are
            ``E_v``, ``E_w`` of the condition numbers.
        coupling: (N, F, n) ``c_k = h . b_k``; None when face f is actuator f alone (m = n).
        joints: Per face, the actuators (from 1) it saturates.
        task: The task whose components the rows of ``h`` are.
        jacobian_conditioning: (N,) ``sigma_min / sigma_max`` of ``J_t``.
        singular: (N,) rank-deficient ``J_t`` (the other arrays are NaN there).
    """

    q: FloatArray
    linear: FloatArray
    angular: FloatArray
    gravity: FloatArray
    velocity_forms: FloatArray
    torque_map: FloatArray
    coupling: FloatArray | None
    joints: tuple[tuple[int, ...], ...]
    task: Task
    jacobian_conditioning: FloatArray
    singular: BoolArray

    @property
    def face_count(self) -> int:
        """F, the number of face pairs."""
        return len(self.joints)

    @cached_property
    def linear_norm(self) -> FloatArray:
        """(N, F) ``|h_v|``: the face's coefficient of a."""
        return np.linalg.norm(self.linear, axis=-1)

    @cached_property
    def angular_norm(self) -> FloatArray:
        """(N, F) ``|h_w|``: the face's coefficient of b."""
        return np.linalg.norm(self.angular, axis=-1)

    @property
    def labels(self) -> tuple[str, ...]:
        """Per face, its actuators as ``"2+4"``."""
        return tuple(joint_label(j) for j in self.joints)

    def support(self, half_width: FloatArray) -> FloatArray:
        """(N, F) ``sum_k |c_k| tau_bar_k`` for (N, n) torque half-widths ``tau_bar``."""
        if self.coupling is None:
            return half_width
        return np.einsum("nfk,nk->nf", np.abs(self.coupling), half_width)

    def centre_load(self, centre: FloatArray) -> FloatArray:
        """(N, F) ``sum_k c_k tau_c,k`` for (N, n) torque centres ``tau_c``."""
        if self.coupling is None:
            return centre
        return np.einsum("nfk,nk->nf", self.coupling, centre)

    def weighted_forms(self, weights: FloatArray | None) -> FloatArray:
        """(N, F, m, m) ``Q = W^-1/2 M W^-1/2`` (``weights``: the 6 diagonal entries of W)."""
        return weighted_forms(self.velocity_forms, weights, self.task)

    def velocity_extremes(self, weights: FloatArray | None) -> tuple[FloatArray, FloatArray]:
        """(N, F) ``lambda+`` and ``lambda-`` of the weighted forms [N*m per squared speed]."""
        return form_extremes(self.weighted_forms(weights), self.singular)

    def take(self, index: int | slice | np.ndarray) -> Faces:
        """The subset of configurations selected by ``index`` (an int keeps a batch of one)."""
        select = [index] if isinstance(index, int | np.integer) else index
        shared = ("joints", "task")
        values = {
            name: getattr(self, name) if name in shared else _take(getattr(self, name), select)
            for name in self.__dataclass_fields__
        }
        return Faces(**values)


def _take(array: np.ndarray | None, select: object) -> np.ndarray | None:
    return None if array is None else array[select]


def velocity_weights(weights: FloatArray | None) -> FloatArray:
    """The validated diagonal of ``W`` over ``[vx, vy, vz, wx, wy, wz]`` (identity by default).

    Raises:
        ConfigError: Not 6 finite positive numbers.
    """
    count = len(TWIST_COMPONENTS)
    if weights is None:
        return np.ones(count)
    values = np.asarray(weights, dtype=float).reshape(-1)
    if values.shape != (count,):
        raise ConfigError(
            f"weights needs {count} values ({', '.join(TWIST_COMPONENTS)}), got {values.size}",
            key="weights",
        )
    if not np.all(np.isfinite(values) & (values > 0)):
        raise ConfigError(
            f"weights must be finite and positive, got {values.tolist()}", key="weights"
        )
    return values


def weighted_forms(forms: FloatArray, weights: FloatArray | None, task: Task) -> FloatArray:
    """``W^-1/2 M W^-1/2`` of (..., m, m) forms over ``task``'s components (W: 6 diagonal values)."""
    scale = 1.0 / np.sqrt(velocity_weights(weights)[list(task.rows)])
    if np.all(scale == 1.0):
        return forms
    return forms * (scale[:, None] * scale[None, :])


def form_extremes(forms: FloatArray, singular: BoolArray) -> tuple[FloatArray, FloatArray]:
    """(N, F) ``max(lambda_max, 0)`` and ``-min(lambda_min, 0)`` of (N, F, m, m) symmetric
    forms, in their own units; NaN at singular configurations.

    Only the extreme eigenvalues are needed, which the compiled kernel gives several times
    faster than ``np.linalg.eigvalsh``.
    """
    if singular.any():
        forms = forms.copy()
        forms[singular] = 0.0
    lowest, highest = eigenvalue_range(forms)
    upper = np.maximum(highest, 0.0)
    lower = -np.minimum(lowest, 0.0)
    upper[singular] = np.nan
    lower[singular] = np.nan
    return upper, lower


def actuator_faces(dof: int) -> tuple[tuple[int, ...], ...]:
    """The faces of a non-redundant arm: face i is actuator i alone."""
    return tuple((i + 1,) for i in range(dof))


def faces_from_operational(op: OperationalTerms, task: Task | None = None) -> Faces:
    """The faces of a non-redundant arm (m = n) from its operational terms.

    Args:
        op: Operational terms, ``R = A J_t^-1`` of shape (N, n, m) with m = n.
        task: The task of ``op``'s columns (all six components by default).
    """
    task = Task() if task is None else task
    linear = list(task.linear_rows)
    angular = list(task.angular_rows)
    reflected = op.reflected
    full = task.is_full
    return Faces(
        q=op.q,
        linear=reflected[:, :, :3] if full else reflected[:, :, linear],
        angular=reflected[:, :, 3:] if full else reflected[:, :, angular],
        gravity=op.gravity,
        velocity_forms=op.velocity_forms,
        torque_map=reflected,
        coupling=None,
        joints=actuator_faces(op.dof),
        task=task,
        jacobian_conditioning=op.jacobian_conditioning,
        singular=op.singular,
    )


def as_faces(terms: Faces | OperationalTerms) -> Faces:
    """``terms`` as faces (operational terms are those of a non-redundant arm, full task)."""
    return terms if isinstance(terms, Faces) else faces_from_operational(terms)
