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
(:mod:`isodesign.sizing.coefficients`).

**m = n** (a non-redundant arm, the paper's case): face ``i`` is actuator ``i`` alone
(``c = e_i``), ``h`` is row ``i`` of ``R = A J_t^-1`` and ``M = Mhat_i``
(:mod:`isodesign.dynamics.operational`); :func:`faces_from_operational` makes them.

**Any m <= n** (:func:`task_faces`, from the joint-space terms): the facets of ``Z`` come from
the (m-1)-subsets ``S`` of B's columns ``b_k``. The normal ``h`` is orthogonal to the columns
in ``S`` (a generalised cross product; subsets that do not span m-1 dimensions are skipped),
so ``c_k = 0`` on ``S`` and the face saturates the n-m+1 actuators outside ``S`` (``joints``).
There are C(n, m-1) pairs: 21 for a 7-joint arm and a 6-D task, 15 for a 6-joint arm and a
position task. The normal is found in whichever space is smaller: directly, from the m-1
columns in R^m, or from the n-m null vectors ``V`` of ``B``: ``c`` restricted to the
complement ``T`` of ``S`` is orthogonal to ``V``'s rows in ``T`` (a cross product in
R^(n-m+1)), and ``h = Lambda_t J_t c`` (since ``B^T h = c``). With redundancy the joint
velocity is not fixed by the task velocity; the analysis takes the dynamically consistent
inverse ``Jbar = A^-1 J_t^T Lambda_t``, ``Lambda_t = (J_t A^-1 J_t^T)^-1``, ``qd = Jbar theta_t``
(no internal motion). Then the task acceleration is ``B (tau - g) + c(theta)`` with
``c_l(theta) = theta^T Jbar^T sym(H_l - sum_k B_lk Gamma_k) Jbar theta`` (``H``: Jacobian
Hessian, ``Gamma``: Christoffel symbols), and ``M = -sum_l h_l C_l``. For m = n this is, face by
face, the non-redundant case above (``c = e_i``, ``h`` = row i of ``A J_t^-1``).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from isodesign.arrays import BoolArray, FloatArray, row_norms
from isodesign.description.robot import RobotDescription
from isodesign.description.task import TWIST_COMPONENTS, Task
from isodesign.dynamics.operational import task_inverse
from isodesign.dynamics.spectra import eigenvalue_bounds, eigenvalue_range, singular_value_range
from isodesign.dynamics.terms import (
    SINGULARITY_TOLERANCE,
    ConfigurationBatch,
    JointSpaceTerms,
    OperationalTerms,
)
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
        jacobian_conditioning: (N,) ``sigma_min / sigma_max`` of ``J_t`` (NaN where only the
            singularity test was asked for and a cheap bound settled it).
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
        return row_norms(self.linear)

    @cached_property
    def angular_norm(self) -> FloatArray:
        """(N, F) ``|h_w|``: the face's coefficient of b."""
        return row_norms(self.angular)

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
        values: dict[str, Any] = {
            name: getattr(self, name) if name in shared else _take(getattr(self, name), select)
            for name in self.__dataclass_fields__
        }
        return Faces(**values)


def _take(array: np.ndarray | None, select: list[int] | slice | np.ndarray) -> np.ndarray | None:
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


def form_scale(weights: FloatArray | None, task: Task) -> FloatArray | None:
    """The (m,) ``W^-1/2`` over ``task``'s components, None when it is the identity."""
    scale = 1.0 / np.sqrt(velocity_weights(weights)[list(task.rows)])
    return None if np.all(scale == 1.0) else scale


def weighted_forms(forms: FloatArray, weights: FloatArray | None, task: Task) -> FloatArray:
    """``W^-1/2 M W^-1/2`` of (..., m, m) forms over ``task``'s components (W: 6 diagonal values)."""
    scale = form_scale(weights, task)
    if scale is None:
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
    return extremes_from_range(*eigenvalue_range(forms), singular)


def extremes_from_range(
    lowest: FloatArray, highest: FloatArray, singular: BoolArray
) -> tuple[FloatArray, FloatArray]:
    """:func:`form_extremes` from the forms' smallest and largest eigenvalues."""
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


def non_redundant(robot: RobotDescription, task: Task | None = None) -> bool:
    """Whether ``robot`` serves ``task`` (default: its own) as a non-redundant 6-joint arm, the
    paper's case: ``J`` square, ``R = A J^-1`` (the compiled fast path)."""
    task = robot.task if task is None else task
    return task.is_full and robot.dof == task.dimension


def evaluate_faces(robot: RobotDescription, q: FloatArray, task: Task | None = None) -> Faces:
    """The faces of ``robot`` at configurations ``q`` (N, n) [rad] for ``task`` (default: the
    robot's): the compiled non-redundant path for a 6-joint arm and the full task, the
    zonotope of :func:`task_faces` otherwise."""
    from isodesign.dynamics.compiled import compiled_model, evaluate_operational

    task = robot.task if task is None else task
    if non_redundant(robot, task):
        return faces_from_operational(evaluate_operational(robot, q), task)
    return task_faces(compiled_model(robot).evaluate(q), task)


def evaluate_faces_and_form_bounds(
    robot: RobotDescription, q: FloatArray, weights: FloatArray | None
) -> tuple[Faces, FloatArray]:
    """:func:`evaluate_faces` and the (N, F, 4) bounds of
    :func:`~isodesign.dynamics.spectra.eigenvalue_bounds` on its forms weighted by ``weights``;
    on the compiled non-redundant path the bounds come from the driver, in the same pass, and
    ``jacobian_conditioning`` is NaN where the singularity test did not need it."""
    faces, bounds, _ = evaluate_faces_bounds_and_source(robot, q, weights, statics=False)
    return faces, bounds


def evaluate_faces_bounds_and_source(
    robot: RobotDescription, q: FloatArray, weights: FloatArray | None, *, statics: bool
) -> tuple[Faces, FloatArray, FloatArray | JointSpaceTerms | None]:
    """:func:`evaluate_faces_and_form_bounds` and what the statics of the same evaluation come
    from: with ``statics``, on the non-redundant path the driver's (N, n, 3)
    :func:`~isodesign.dynamics.layout.joint_statics`, else the joint-space terms (None without
    ``statics`` on the non-redundant path)."""
    from isodesign.dynamics.compiled import compiled_model

    task = robot.task
    scale = form_scale(weights, task)
    if non_redundant(robot, task):
        model = compiled_model(robot)
        source = None
        if statics:
            op, bounds, source = model.operational_with_statics(
                q, form_scale=scale, exact_conditioning=False
            )
        else:
            op, bounds = model.operational_with_form_bounds(
                q, form_scale=scale, exact_conditioning=False
            )
        faces = faces_from_operational(op, task)
        if bounds is None:
            bounds = eigenvalue_bounds(faces.velocity_forms, scale=scale)
        return faces, bounds, source
    js = compiled_model(robot).evaluate(q)
    faces = task_faces(js, task)
    return faces, eigenvalue_bounds(faces.velocity_forms, scale=scale), js


def as_faces(terms: Faces | OperationalTerms) -> Faces:
    """``terms`` as faces (operational terms are those of a non-redundant arm, full task)."""
    return terms if isinstance(terms, Faces) else faces_from_operational(terms)


DEGENERATE_FACE = 1e-12
"""A subset of B's columns spans fewer than m-1 dimensions when its generalised cross product
is below this times the product of the vectors' norms: its face is skipped."""


def face_joints(dof: int, dimension: int) -> tuple[tuple[int, ...], ...]:
    """The actuators (from 1) of every face of an n-joint arm's zonotope in an m-D task, in
    lexicographic order: the complements of the (m-1)-subsets of the joints."""
    return tuple(
        tuple(k + 1 for k in chosen)
        for chosen in itertools.combinations(range(dof), dof - dimension + 1)
    )


def generalised_cross(vectors: FloatArray) -> FloatArray:
    """(..., k+1) vector orthogonal to the k columns of (..., k+1, k) ``vectors``.

    Component j is ``(-1)^j det(vectors without row j)`` (k = 2: the cross product); its norm
    is the k-volume the columns span, zero iff they are linearly dependent.
    """
    k = vectors.shape[-1]
    if k == 0:
        return np.ones(vectors.shape[:-1])
    if k == 1:
        return np.stack([vectors[..., 1, 0], -vectors[..., 0, 0]], axis=-1)
    if k == 2:
        return np.cross(vectors[..., 0], vectors[..., 1])
    rows = np.arange(k + 1)
    minors = np.stack([vectors[..., rows != j, :] for j in rows], axis=-3)
    return np.linalg.det(minors) * np.where(rows % 2 == 0, 1.0, -1.0)


def task_conditioning(jacobian: FloatArray) -> FloatArray:
    """(N,) ``sigma_min / sigma_max`` of (N, m, n) task Jacobians, m <= n [-] (0 if zero)."""
    if jacobian.shape[0] == 0:
        return np.zeros(0)
    finite = np.asarray(np.isfinite(jacobian).all(axis=(1, 2)))
    smallest, largest = singular_value_range(
        np.where(finite[:, None, None], np.swapaxes(jacobian, 1, 2), 0.0)
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = smallest / largest
    return np.where(finite & np.isfinite(ratio), ratio, 0.0)


def _null_vectors(
    b: FloatArray, mass: FloatArray, jt: FloatArray, torque_map: FloatArray
) -> FloatArray:
    """(R, n, n-m) vectors spanning the null space of each (m, n) ``B``.

    With one null direction it is any nonzero column of ``A - J_t^T Lambda_t J_t`` =
    ``A^1/2 (I - P) A^1/2`` (``P`` an orthogonal projector, so no cancellation beyond
    ``eps kappa(A)``): the column of the largest diagonal entry, normalised. More directions:
    the last right singular vectors.
    """
    _, m, n = b.shape
    if n - m != 1:
        return np.swapaxes(np.linalg.svd(b)[2][:, m:, :], 1, 2)
    internal = mass - torque_map @ jt  # A - J_t^T Lambda_t J_t
    pivot = np.argmax(np.einsum("rii->ri", internal), axis=1)
    column = np.take_along_axis(internal, pivot[:, None, None], axis=2)
    return column / np.linalg.norm(column, axis=1, keepdims=True)


def _normals(
    b: FloatArray,
    mass: FloatArray,
    jt: FloatArray,
    lam_jt: FloatArray,
    subsets: tuple[tuple[int, ...], ...],
) -> tuple[FloatArray, FloatArray]:
    """(R, F, m) normals ``h`` and (R, F, n) couplings ``c = B^T h`` with ``max |c| = 1``,
    zero for degenerate subsets (see the module docstring for the two routes)."""
    count, m, n = b.shape
    outside = np.array(subsets)  # (F, n-m+1)
    faces = outside.shape[0]
    if m - 1 <= n - m:
        inside = np.array([[k for k in range(n) if k not in row] for row in subsets], int)
        columns = np.moveaxis(b[:, :, inside], 1, 2)  # (R, F, m, m-1)
        normal = generalised_cross(columns)
        volume = np.prod(np.linalg.norm(columns, axis=2), axis=2)
        coupling = normal @ b
        degenerate = np.linalg.norm(normal, axis=2) <= DEGENERATE_FACE * volume
    else:
        null = _null_vectors(b, mass, jt, np.swapaxes(lam_jt, 1, 2))
        local = generalised_cross(null[:, outside, :])  # (R, F, n-m+1)
        coupling = np.zeros((count, faces, n))
        coupling[:, np.arange(faces)[:, None], outside] = local
        degenerate = np.linalg.norm(local, axis=2) <= DEGENERATE_FACE
        normal = coupling @ np.swapaxes(lam_jt, 1, 2)  # h = Lambda_t J_t c
    largest = np.max(np.abs(coupling), axis=2)
    scale = np.where(degenerate, 0.0, 1.0 / np.where(degenerate, 1.0, largest))
    return normal * scale[:, :, None], coupling * scale[:, :, None]


FACE_CHUNK = 256
"""Configurations per block of :func:`task_faces` (the blocks stay in cache and run on threads)."""


def _zonotope_block(
    mass: FloatArray,
    jt: FloatArray,
    gravity: FloatArray,
    christoffel: FloatArray,
    hessian: FloatArray,
    subsets: tuple[tuple[int, ...], ...],
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Normals, couplings, loads, velocity forms and torque maps of regular configurations."""
    count, m, n = jt.shape
    inverse = task_inverse(jt, mass)
    assert inverse.mobility is not None and inverse.inertia is not None, "given the mass"
    b = np.swapaxes(inverse.mobility, 1, 2)  # B = J_t A^-1, (R, m, n)
    lam_jt = inverse.inertia @ jt
    h, c = _normals(b, mass, jt, lam_jt, subsets)
    jbar = inverse.joint_velocity
    inner = 0.5 * (hessian + np.swapaxes(hessian, -1, -2))
    inner -= (b @ christoffel.reshape(count, n, n * n)).reshape(count, m, n, n)
    shift = np.swapaxes(jbar, 1, 2)[:, None] @ (inner @ jbar[:, None])  # (R, m, m, m)
    form = -(h @ shift.reshape(count, m, m * m)).reshape(count, len(subsets), m, m)
    load = (c @ gravity[:, :, None])[:, :, 0]
    return h, c, load, 0.5 * (form + np.swapaxes(form, -1, -2)), np.swapaxes(lam_jt, 1, 2)


def task_faces(js: JointSpaceTerms, task: Task, tolerance: float = SINGULARITY_TOLERANCE) -> Faces:
    """The faces of the zonotope of task accelerations at every configuration of ``js``.

    Args:
        js: Joint-space terms of an n-joint arm.
        task: The task (m <= n components).
        tolerance: Configurations with ``sigma_min(J_t)/sigma_max(J_t)`` below this are
            singular; their arrays are NaN.

    Raises:
        ConfigError: The task has more components than the arm has joints.
    """
    from concurrent.futures import ThreadPoolExecutor

    from isodesign.native import default_threads

    count, _, n = js.jacobian.shape
    rows, m = list(task.rows), task.dimension
    if m > n:
        raise ConfigError(f"task {task} has {m} components, the arm only {n} joints", key="task")
    subsets = tuple(tuple(j - 1 for j in joints) for joints in face_joints(n, m))
    faces, linear, angular = len(subsets), list(task.linear_rows), list(task.angular_rows)
    jt_all = js.jacobian[:, rows]
    conditioning = task_conditioning(jt_all)
    singular = ~(conditioning >= tolerance)

    normal = np.empty((count, faces, m))
    coupling = np.empty((count, faces, n))
    gravity = np.empty((count, faces))
    forms = np.empty((count, faces, m, m))
    torque_map = np.empty((count, n, m))
    outputs: tuple[FloatArray, ...] = (normal, coupling, gravity, forms, torque_map)

    def block(start: int) -> None:
        stop = min(start + FACE_CHUNK, count)
        regular = start + np.flatnonzero(~singular[start:stop])
        every = regular.size == stop - start
        if not every:
            for output in outputs:
                output[start:stop] = np.nan
        if regular.size == 0:
            return
        pick = slice(start, stop) if every else regular
        values = _zonotope_block(
            js.mass_matrix[pick],
            jt_all[pick],
            js.gravity[pick],
            js.christoffel[pick],
            js.jacobian_hessian[pick][:, rows],
            subsets,
        )
        for output, value in zip(outputs, values, strict=True):
            output[pick] = value

    starts = range(0, count, FACE_CHUNK)
    threads = min(default_threads(), len(starts))
    if threads > 1:
        with ThreadPoolExecutor(threads) as pool:
            list(pool.map(block, starts))
    else:
        for start in starts:
            block(start)
    return Faces(
        q=js.q,
        linear=normal[:, :, linear],
        angular=normal[:, :, angular],
        gravity=gravity,
        velocity_forms=forms,
        torque_map=torque_map,
        coupling=coupling,
        joints=tuple(tuple(k + 1 for k in subset) for subset in subsets),
        task=task,
        jacobian_conditioning=conditioning,
        singular=singular,
    )
