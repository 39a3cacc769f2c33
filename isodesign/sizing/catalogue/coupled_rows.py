"""The faces of a redundant arm (or a reduced task) as functions of its drives, for the search.

When faces couple several actuators (:mod:`isodesign.analysis.faces`), each face's requirement
depends on every drive: the normals and couplings go through ``A^-1``, so the rows are not
affine in the drive parameters ``pi = [d_1 .. d_n, c_1 .. c_{n-1}]`` (reflected inertias
[kg*m^2] and carried masses [kg], :mod:`isodesign.sizing.affine`). The *joint-space* terms are:
the mass matrix, gravity and Christoffel symbols are linear in the inertial parameters, and the
Jacobian and its Hessian do not depend on them. :class:`JointSpaceBasis` reads them off ``2n``
model evaluations with unit steps; :class:`CoupledCheck` then

* decides a combination of parts exactly (:meth:`CoupledCheck.exact`): the faces of the
  zonotope at its ``pi`` (the analysis's own :func:`~isodesign.analysis.faces.task_faces`),
  every face at every configuration, and the joint speeds of the dynamically consistent
  inverse ``J_bar = A^-1 J_t^T Lambda_t`` against each part's speed limit;
* refutes boxes of ``pi`` (:meth:`CoupledCheck.possible`), a necessary condition valid for
  every ``pi`` in the box, with every joint's torque at most the strongest part it may get.

The necessary condition. At rest, meeting the requirement needs every task acceleration of the
ball (``|vdot| <= a``, ``|wdot| <= b``) to be ``B (tau - g)`` for some torque within the bounds,
``B = J_t A^-1``. For *any* vector ``h`` and ``c = B^T h = A^-1 J_t^T h`` this gives

.. math::

    a |h_v| + b |h_w| + |c \\cdot g| \\le \\sum_k |c_k| T_k,

and speed only adds to the left (``e^2 lambda^+- >= 0``). The search fixes ``h`` (the faces at
the box's centre ``pi_c``), so the left's first terms are constants; ``c`` and ``g`` move with
``pi``. With ``A(pi) = A_c + sum_p delta_p A_p`` and ``c_c = A_c^-1 J_t^T h``,
``c - c_c = -A^-1 (A - A_c) c_c``, so

.. math::

    |c - c_c| \\le \\varepsilon = \\frac{\\sum_p r_p |A_p c_c|}{\\lambda_{min}(A(\\pi_{lo}))},

``r`` the box's half-widths: every step ``A_p`` is positive semidefinite (a rotor inertia on the
diagonal, a point mass ``m J_m^T J_m``; checked when the basis is built, else Weyl's inequality
bounds ``lambda_min``), so ``A(pi) >= A(pi_lo)`` over the box. Hence
``sum |c_k| T_k <= sum |c_c,k| T_k + |T| eps`` and
``|c.g| >= |c_c.g_c| - sum_p r_p |c_c.G_p| - eps (|g_c| + sum_p r_p |G_p|)`` (``G_p`` the
gravity steps). A box is refuted only when the left's lower bound exceeds the right's upper
bound at some configuration and face; nothing else is assumed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.analysis.faces import Faces, form_scale, task_faces
from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.description.task import Task
from isodesign.dynamics.compiled import compiled_model
from isodesign.dynamics.operational import task_inverse
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.dynamics.terms import JointSpaceTerms
from isodesign.sizing.coefficients import RequirementLevels, requirement_coefficients

REFUTE_MARGIN = 1e-9
"""A box is refuted only when the necessary condition fails by more than this (relative)."""
CHUNK_ROWS = 4096
"""Most (box or combination) x configuration rows evaluated at once (memory)."""


@dataclass(frozen=True, eq=False)
class JointSpaceBasis:
    """Joint-space terms at N configurations, linear in ``pi`` (P = 2n - 1 parameters).

    Attributes:
        q: (N, n) configurations [rad].
        mass0, gravity0, christoffel0: The terms at ``pi = 0`` (no rotor, nothing carried).
        mass, gravity, christoffel: (P, N, ...) their steps per unit of each parameter.
        jacobian: (N, 6, n) operational-point Jacobian; hessian: (N, 6, n, n) its derivative.
        psd_steps: Every mass-matrix step is positive semidefinite at every configuration.
    """

    q: FloatArray
    mass0: FloatArray
    gravity0: FloatArray
    christoffel0: FloatArray
    mass: FloatArray
    gravity: FloatArray
    christoffel: FloatArray
    jacobian: FloatArray
    hessian: FloatArray
    psd_steps: bool

    @property
    def size(self) -> int:
        return int(self.mass.shape[0])

    def mass_at(self, pi: FloatArray) -> FloatArray:
        """(K, N, n, n) mass matrices at the (K, P) parameter vectors ``pi``."""
        return self.mass0[None] + _combine(pi, self.mass)

    def at(self, pi: FloatArray) -> JointSpaceTerms:
        """The terms at (K, P) ``pi``, as K*N rows (combination-major)."""
        k, (count, n) = pi.shape[0], self.q.shape
        rows = k * count

        def tile(array: FloatArray) -> FloatArray:
            return np.broadcast_to(array, (k, *array.shape)).reshape(rows, *array.shape[1:])

        return JointSpaceTerms(
            q=tile(self.q),
            mass_matrix=self.mass_at(pi).reshape(rows, n, n),
            jacobian=tile(self.jacobian),
            gravity=(self.gravity0[None] + _combine(pi, self.gravity)).reshape(rows, n),
            christoffel=(self.christoffel0[None] + _combine(pi, self.christoffel)).reshape(
                rows, n, n, n
            ),
            jacobian_hessian=tile(self.hessian),
        )


def _combine(pi: FloatArray, steps: FloatArray) -> FloatArray:
    """(K, ...) ``sum_p pi[k, p] steps[p]`` for (K, P) ``pi`` and (P, ...) ``steps``."""
    return (pi @ steps.reshape(steps.shape[0], -1)).reshape(pi.shape[0], *steps.shape[1:])


def joint_space_basis(robot: RobotDescription, q: FloatArray) -> JointSpaceBasis:
    """The basis of ``robot``'s joint-space terms at ``q`` (``2n`` evaluations).

    ``pi``'s reflected inertias enter as motor-side rotor inertias ``d / G^2`` with the robot's
    own gear ratios (only ``G^2 J`` reaches the dynamics); its carried masses sit at joint i+1's
    origin on link i, as the nonlinear sizing and the selected robot place them.
    """
    n = robot.dof
    layout, p0, model = DesignParameters(n), nominal_parameters(robot), compiled_model(robot)
    q = np.atleast_2d(np.asarray(q, dtype=float))
    ratio2 = robot.gear_ratios**2

    def evaluate(reflected: FloatArray, carried: FloatArray) -> JointSpaceTerms:
        p = p0.copy()
        p[layout.rotor_inertia] = reflected / ratio2
        p[layout.carried_mass] = carried
        return model.evaluate(q, p)

    zero = evaluate(np.zeros(n), np.zeros(n))
    steps = [evaluate(np.eye(n)[i], np.zeros(n)) for i in range(n)]
    steps += [evaluate(np.zeros(n), np.eye(n)[i]) for i in range(n - 1)]
    mass = np.stack([s.mass_matrix - zero.mass_matrix for s in steps])
    lowest = np.linalg.eigvalsh(mass)[..., 0]
    scale = np.max(np.abs(mass), axis=(-2, -1))
    return JointSpaceBasis(
        q=q,
        mass0=zero.mass_matrix,
        gravity0=zero.gravity,
        christoffel0=zero.christoffel,
        mass=mass,
        gravity=np.stack([s.gravity - zero.gravity for s in steps]),
        christoffel=np.stack([s.christoffel - zero.christoffel for s in steps]),
        jacobian=zero.jacobian,
        hessian=zero.jacobian_hessian,
        psd_steps=bool(np.all(lowest >= -1e-12 * np.maximum(scale, 1e-300))),
    )


def _chunks(total: int, rows_each: int):
    step = max(1, CHUNK_ROWS // max(rows_each, 1))
    for start in range(0, total, step):
        yield slice(start, min(start + step, total))


class CoupledCheck:
    """Exact checks of combinations and refutations of boxes (see the module docstring).

    Args:
        basis: The joint-space basis at the configurations (none singular).
        task: The robot's task.
        levels: The requirements.
        weights: The 6 diagonal velocity weights of ``W`` (None: identity).
    """

    def __init__(
        self,
        basis: JointSpaceBasis,
        task: Task,
        levels: RequirementLevels,
        weights: FloatArray | None,
    ):
        self.basis, self.task, self.levels, self.weights = basis, task, levels, weights
        scale = form_scale(weights, task)
        self.speed_scale = np.ones(task.dimension) if scale is None else scale
        self.boxes = 0
        self.combinations = 0

    def _faces(self, pi: FloatArray) -> tuple[JointSpaceTerms, Faces]:
        js = self.basis.at(pi)
        return js, task_faces(js, self.task)

    def joint_speeds(self, js: JointSpaceTerms, count: int) -> FloatArray:
        """(K, n) the largest joint speed [rad/s] over the configurations that operational
        speed ``e`` needs with ``qd = J_bar theta`` (the analysis's inverse)."""
        n = js.q.shape[1]
        if self.levels.e == 0:
            return np.zeros((count, n))
        jbar = task_inverse(js.jacobian[:, list(self.task.rows)], js.mass_matrix).joint_velocity
        rows = np.linalg.norm(jbar * self.speed_scale, axis=-1).reshape(count, -1, n)
        return self.levels.e * np.max(rows, axis=1)

    def exact(
        self, pi: FloatArray, torque: FloatArray, speed: FloatArray
    ) -> tuple[np.ndarray, FloatArray]:
        """Which of the K combinations (``pi`` (K, P), symmetric ``torque`` and ``speed``
        limits (K, n)) meet every requirement at every configuration and face, and the (K, n)
        joint speeds they need [rad/s]."""
        count, n = self.basis.q.shape
        feasible = np.zeros(pi.shape[0], bool)
        needed = np.zeros((pi.shape[0], n))
        for part in _chunks(pi.shape[0], count):
            js, faces = self._faces(pi[part])
            k = pi[part].shape[0]
            self.combinations += k
            c = requirement_coefficients(faces, self.weights)
            assert c.coupling is not None
            coupling = np.abs(c.coupling).reshape(k, count, -1, n)
            offered = np.einsum("kcfj,kj->kcf", coupling, torque[part])
            required = np.maximum(
                c.required_upper(self.levels), c.required_lower(self.levels)
            ).reshape(offered.shape)
            absent = ~np.any(coupling > 0, axis=-1)
            met = np.all((required <= offered) | absent, axis=(1, 2))
            needed[part] = self.joint_speeds(js, k)
            feasible[part] = met & np.all(needed[part] <= speed[part], axis=1)
        return feasible, needed

    def possible(self, low: FloatArray, high: FloatArray, strongest: FloatArray) -> np.ndarray:
        """(K,) False where no ``pi`` in the box ``[low, high]`` (K, P) with joint torques at
        most ``strongest`` (K, n) [N*m] can meet the requirements (a proof); True: maybe."""
        count = self.basis.q.shape[0]
        result = np.ones(low.shape[0], bool)
        for part in _chunks(low.shape[0], count * 8):
            result[part] = self._possible(low[part], high[part], strongest[part])
        return result

    def _possible(self, low: FloatArray, high: FloatArray, strongest: FloatArray) -> np.ndarray:
        b, levels, task = self.basis, self.levels, self.task
        k, (count, n) = low.shape[0], b.q.shape
        self.boxes += k
        centre, radius = 0.5 * (low + high), 0.5 * (high - low)
        js, faces = self._faces(centre)
        normal = np.zeros((*faces.linear.shape[:2], task.dimension))
        normal[..., list(task.linear_rows)] = faces.linear
        normal[..., list(task.angular_rows)] = faces.angular
        normal = np.nan_to_num(normal)
        jt = js.jacobian[:, list(task.rows)]  # (K*N, m, n)
        load = np.einsum("rmj,rfm->rjf", jt, normal)  # J_t^T h, (K*N, n, F)
        c = np.swapaxes(np.linalg.solve(js.mass_matrix, load), 1, 2).reshape(k, count, -1, n)
        step = np.linalg.norm(np.einsum("pcij,kcfj->kcfpi", b.mass, c, optimize=True), axis=-1)
        spread = np.einsum("kcfp,kp->kcf", step, radius)
        if b.psd_steps:
            smallest = np.linalg.eigvalsh(b.mass_at(low))[..., 0]  # (K, N)
        else:
            norms = np.linalg.norm(b.mass, ord=2, axis=(-2, -1))  # (P, N)
            smallest = np.linalg.eigvalsh(b.mass_at(centre))[..., 0] - radius @ norms
        with np.errstate(divide="ignore", invalid="ignore"):
            eps = np.where(smallest[..., None] > 0, spread / smallest[..., None], np.inf)
        gravity = js.gravity.reshape(k, count, n)
        load_c = np.einsum("kcfj,kcj->kcf", c, gravity)
        load_moves = np.einsum(
            "kcfp,kp->kcf", np.abs(np.einsum("kcfj,pcj->kcfp", c, b.gravity)), radius
        )
        gravity_size = np.linalg.norm(gravity, axis=-1) + np.einsum(
            "pc,kp->kc", np.linalg.norm(b.gravity, axis=-1), radius
        )
        with np.errstate(invalid="ignore"):
            least_load = np.abs(load_c) - load_moves - eps * gravity_size[..., None]
            need = levels.a * faces.linear_norm + levels.b * faces.angular_norm
            need = np.nan_to_num(need).reshape(k, count, -1) + np.maximum(least_load, 0.0)
            offered = np.einsum("kcfj,kj->kcf", np.abs(c), strongest)
            offered = offered + np.linalg.norm(strongest, axis=1)[:, None, None] * eps
            refuted = need > offered * (1 + REFUTE_MARGIN) + REFUTE_MARGIN * 1e-3
        return ~np.any(refuted, axis=(1, 2))
