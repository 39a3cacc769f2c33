"""CasADi symbolic dynamics of a serial arm as functions of ``q``, ``qd`` and the design parameters.

The model is isodesign's own (the ``pin`` wheel has no ``pinocchio.casadi``), for revolute
and prismatic joints: base-frame forward kinematics, a composite-rigid-body mass matrix, gravity from composite first moments,
and the velocity terms from Christoffel symbols and the kinematic Hessian (docs/method.md,
*Velocity terms*):

.. math::

    \\Gamma_i[j,k] = \\tfrac12(\\partial_k A_{ij} + \\partial_j A_{ik} - \\partial_i A_{jk}),\\quad
    b_i = \\dot q^T \\Gamma_i \\dot q,\\quad
    H_l[j,k] = \\partial_k J_{lj},\\quad (\\dot J \\dot q)_l = \\dot q^T H_l \\dot q.

``dA/dq`` comes in closed form from the composite inertias (each joint turns everything beyond
it, see :func:`_mass_matrix_derivatives`), which halves the graph against differentiating
``A``; ``H`` comes from CasADi's differentiation of ``J``. Flattened matrices are row-major: ``christoffel`` is ``(n, n*n)`` with entry ``(i, j*n + k)``,
``jacobian_hessian`` is ``(6, n*n)`` with entry ``(l, j*n + k)``. The design parameters ``p``
are laid out by :class:`~isodesign.dynamics.parameters.DesignParameters`; everything that is
not in ``p`` (geometry, centres of mass, inertias about them, tool, gravity, payload inertia)
is a constant of the graph and is named by :func:`structure_key`.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import casadi as ca

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.layout import (
    OPERATIONAL_DOF,
    payload_inertia,
    structure_key,
)
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.dynamics.spatial import (
    Frame,
    RigidInertia,
    axis_rotation,
    constant,
    joint_motion,
    motion_cross,
    motion_dot,
)
from isodesign.errors import ModelError


def _row_major(x: ca.SX) -> ca.SX:
    return ca.vec(x.T)


@dataclass(frozen=True, eq=False)
class _Graph:
    q: ca.SX
    p: ca.SX
    mass_matrix: ca.SX
    christoffel: ca.SX
    jacobian: ca.SX
    gravity: ca.SX
    tool_position: ca.SX


def _build_graph(robot: RobotDescription) -> _Graph:
    n = robot.dof
    layout = DesignParameters(n)
    q = ca.SX.sym("q", n)
    p = ca.SX.sym("p", layout.size)
    rotor, gear = p[layout.rotor_inertia], p[layout.gear_ratio]
    link_mass, carried = p[layout.link_mass], p[layout.carried_mass]
    payload_mass = p[layout.payload_mass]

    frame = Frame(ca.SX.eye(3), ca.SX.zeros(3))
    frames: list[Frame] = []
    for i, joint in enumerate(robot.joints):
        if joint.is_prismatic:
            frame = frame.child(joint.placement).slid(joint.axis, q[i])
        else:
            frame = frame.child(joint.placement, axis_rotation(joint.axis, q[i]))
        frames.append(frame)
    tool_local = robot.tool_in_joint_frame
    tool = frames[-1].point(tool_local)

    bodies: list[RigidInertia] = []
    for i, joint in enumerate(robot.joints):
        f = frames[i]
        body = RigidInertia.from_body(
            link_mass[i], f.point(joint.inertial.com), constant(joint.inertial.inertia), f.rotation
        )
        carried_at = robot.joints[i + 1].placement[:3, 3] if i + 1 < n else tool_local
        body = body + RigidInertia.from_body(
            carried[i], f.point(carried_at), ca.SX(3, 3), f.rotation
        )
        if i == n - 1:
            body = body + RigidInertia.from_body(
                payload_mass, tool, constant(payload_inertia(robot)), f.rotation
            )
        bodies.append(body)

    composites: list[RigidInertia] = [bodies[-1]]
    for body in reversed(bodies[:-1]):
        composites.insert(0, composites[0] + body)

    axes = [f.direction(j.axis) for f, j in zip(frames, robot.joints, strict=True)]
    motions = [
        joint_motion(z, f.origin, prismatic=j.is_prismatic)
        for z, f, j in zip(axes, frames, robot.joints, strict=True)
    ]
    a = ca.SX(n, n)
    for k in range(n):
        moment, force = composites[k].apply(*motions[k])
        for j in range(k + 1):
            value = ca.dot(motions[j][0], moment) + ca.dot(motions[j][1], force)
            if j == k:
                value = value + gear[k] ** 2 * rotor[k]
            a[j, k] = value
            a[k, j] = value

    g_vec = constant(robot.gravity)
    gravity = ca.SX(n, 1)
    for j in range(n):
        c = composites[j]
        gravity[j] = -(
            ca.dot(motions[j][0], ca.cross(c.first_moment, g_vec))
            + ca.dot(motions[j][1], c.mass * g_vec)
        )

    jac = ca.SX(OPERATIONAL_DOF, n)
    for j in range(n):
        if robot.joints[j].is_prismatic:
            jac[0:3, j] = axes[j]
        else:
            jac[0:3, j] = ca.cross(axes[j], tool - frames[j].origin)
            jac[3:6, j] = axes[j]
    gamma = _christoffel_from_derivatives(_mass_matrix_derivatives(motions, composites))
    return _Graph(q, p, a, gamma, jac, gravity, tool)


def _mass_matrix_derivatives(
    motions: list[tuple[ca.SX, ca.SX]], composites: list[RigidInertia]
) -> dict[tuple[int, int, int], ca.SX]:
    """``dA_jm/dq_k`` for ``j <= m`` of the composite-rigid-body ``A_jm = s_j . C_m s_m``.

    Joint k moves the axes and bodies beyond it along ``s_k`` (``ds/dq_k = s_k x s``, a turn
    or a slide alike), so

    * ``k < j``: 0 (the whole of both terms turns rigidly);
    * ``j <= k <= m``: ``(s_j x s_k) . (C_m s_m)``;
    * ``k > m``: ``-(s_k x s_j) . (C_k s_m) - s_j . C_k (s_k x s_m)`` (only subtree k turns).

    The reflected rotor inertia does not depend on q.
    """
    n = len(motions)
    momenta = [composites[m].apply(*motions[m]) for m in range(n)]
    derivatives: dict[tuple[int, int, int], ca.SX] = {}
    for j in range(n):
        for m in range(j, n):
            for k in range(n):
                if k < j:
                    value = ca.SX(0)
                elif k <= m:
                    value = motion_dot(motion_cross(motions[j], motions[k]), momenta[m])
                else:
                    turned = motion_cross(motions[k], motions[m])
                    value = -motion_dot(
                        motion_cross(motions[k], motions[j]), composites[k].apply(*motions[m])
                    ) - motion_dot(motions[j], composites[k].apply(*turned))
                derivatives[j, m, k] = value
                derivatives[m, j, k] = value
    return derivatives


def _christoffel_from_derivatives(d: dict[tuple[int, int, int], ca.SX]) -> ca.SX:
    n = max(key[0] for key in d) + 1
    gamma = ca.SX(n, n * n)
    for i in range(n):
        for j in range(n):
            for k in range(j, n):
                value = 0.5 * (d[i, j, k] + d[i, k, j] - d[j, k, i])
                gamma[i, j * n + k] = value
                gamma[i, k * n + j] = value
    return gamma


def _jacobian_hessian(jac: ca.SX, q: ca.SX) -> ca.SX:
    rows, n = jac.shape
    d = ca.jacobian(ca.vec(jac), q)  # row l + j rows holds dJ_lj/dq (l the Jacobian row)
    hessian = ca.SX(rows, n * n)
    for row in range(rows):
        for j in range(n):
            for k in range(n):
                hessian[row, j * n + k] = d[row + j * rows, k]
    return hessian


def _quadratic_forms(flat: ca.SX, x: ca.SX) -> ca.SX:
    n = x.shape[0]
    return ca.vertcat(*[ca.bilin(ca.reshape(flat[r, :], n, n), x, x) for r in range(flat.shape[0])])


@dataclass(frozen=True, eq=False)
class SymbolicModel:
    """CasADi functions of one robot (see the module docstring for the flattened layouts).

    Attributes:
        robot: The description it was built from.
        parameters: Layout of ``p``.
        nominal: The robot's own ``p`` (:func:`nominal_parameters`).
        structure: :func:`structure_key` of the robot.
        mass_matrix: ``(q, p) -> A`` (n x n, reflected rotor inertia included) [kg*m^2].
        jacobian: ``q -> J`` (6 x n, rows ``[v; w]`` of the tool point, base frame).
        gravity: ``(q, p) -> g`` (n) [N*m].
        velocity_torque: ``(q, qd, p) -> b`` (n), Coriolis and centrifugal torque [N*m].
        jdot_qdot: ``(q, qd) -> Jdot qd`` (6), classical tool acceleration at ``qdd = 0``.
        christoffel: ``(q, p) -> Gamma`` (n x n*n).
        jacobian_hessian: ``q -> H`` (6 x n*n).
        tool_position: ``q -> x`` (3) tool point in the base frame [m].
        joint_space: ``(q, p) -> flat`` with A, J, g, Gamma, H row-major stacked in one column
            (:func:`split_joint_space` undoes it).
    """

    robot: RobotDescription
    parameters: DesignParameters
    nominal: FloatArray
    structure: str
    mass_matrix: ca.Function
    jacobian: ca.Function
    gravity: ca.Function
    velocity_torque: ca.Function
    jdot_qdot: ca.Function
    christoffel: ca.Function
    jacobian_hessian: ca.Function
    tool_position: ca.Function
    joint_space: ca.Function

    @property
    def dof(self) -> int:
        return self.robot.dof


_FUNCTIONS: dict[str, dict[str, ca.Function]] = {}
_MODELS: dict[str, SymbolicModel] = {}
_BY_IDENTITY: weakref.WeakKeyDictionary[RobotDescription, SymbolicModel] = (
    weakref.WeakKeyDictionary()
)


def _functions(robot: RobotDescription, key: str) -> dict[str, ca.Function]:
    if key in _FUNCTIONS:
        return _FUNCTIONS[key]
    graph = _build_graph(robot)
    q, p = graph.q, graph.p
    qd = ca.SX.sym("qd", robot.dof)
    gamma = graph.christoffel
    hessian = _jacobian_hessian(graph.jacobian, q)
    flat = ca.vertcat(
        _row_major(graph.mass_matrix),
        _row_major(graph.jacobian),
        graph.gravity,
        _row_major(gamma),
        _row_major(hessian),
    )
    opts = {"cse": True}
    functions = {
        "mass_matrix": ca.Function(
            "mass_matrix", [q, p], [graph.mass_matrix], ["q", "p"], ["A"], opts
        ),
        "jacobian": ca.Function("jacobian", [q], [graph.jacobian], ["q"], ["J"], opts),
        "gravity": ca.Function("gravity", [q, p], [graph.gravity], ["q", "p"], ["g"], opts),
        "velocity_torque": ca.Function(
            "velocity_torque",
            [q, qd, p],
            [_quadratic_forms(gamma, qd)],
            ["q", "qd", "p"],
            ["b"],
            opts,
        ),
        "jdot_qdot": ca.Function(
            "jdot_qdot", [q, qd], [_quadratic_forms(hessian, qd)], ["q", "qd"], ["jdot_qdot"], opts
        ),
        "christoffel": ca.Function("christoffel", [q, p], [gamma], ["q", "p"], ["Gamma"], opts),
        "jacobian_hessian": ca.Function("jacobian_hessian", [q], [hessian], ["q"], ["H"], opts),
        "tool_position": ca.Function(
            "tool_position", [q], [graph.tool_position], ["q"], ["x"], opts
        ),
        "joint_space": ca.Function(
            "joint_space", [q, p], [ca.densify(flat)], ["q", "p"], ["flat"], opts
        ),
    }
    _FUNCTIONS[key] = functions
    return functions


def build_symbolic_model(robot: RobotDescription) -> SymbolicModel:
    """The CasADi model of ``robot`` (cached in-process by ``robot.fingerprint()``).

    Raises:
        ModelError: The arm has no joints.
    """
    if robot.dof == 0:
        raise ModelError(f"robot {robot.name!r} has no joints")
    if robot in _BY_IDENTITY:
        return _BY_IDENTITY[robot]
    fingerprint = robot.fingerprint()
    if fingerprint in _MODELS:
        _BY_IDENTITY[robot] = _MODELS[fingerprint]
        return _MODELS[fingerprint]
    key = structure_key(robot)
    model = SymbolicModel(
        robot=robot,
        parameters=DesignParameters(robot.dof),
        nominal=nominal_parameters(robot),
        structure=key,
        **_functions(robot, key),
    )
    _MODELS[fingerprint] = model
    _BY_IDENTITY[robot] = model
    return model
