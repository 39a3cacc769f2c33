"""Wrench capability and requirement rows against independent computations.

References share nothing with :mod:`isodesign.analysis` beyond the robot description:
pinocchio's A, J and g, pycapacity's force polytope (its vertex enumeration, then qhull's
facets), one cvxpy SOCP per row (the row's largest torque over the balls) and one LP per demand
(cvxpy + Clarabel: a torque within the bounds that produces it), and the zonotope of
``loads_support`` (SVD null vectors).
"""

from __future__ import annotations

import warnings

import cvxpy as cp
import numpy as np
import pytest
from loads_support import Reference, reference

from isodesign.analysis.loads.requirement_rows import (
    CapabilityRows,
    Requirement,
    evaluate_capability_rows,
)
from isodesign.analysis.loads.wrench import evaluate_wrench_map, wrench_capability
from isodesign.description.robot import RobotDescription
from isodesign.description.task import parse_task
from isodesign.errors import ConfigError

SEED = 20261220
AGREEMENT = 1e-9
"""Relative agreement of f_iso and m_iso with the closed form on pinocchio's J and g [-]."""
POLYTOPE_AGREEMENT = 1e-9
"""Relative agreement with the largest ball in pycapacity's force polytope [-]; measured at 40
configurations of each arm, the largest gap is 3e-13 with the scaling of
:data:`POLYTOPE_SCALE` and qhull unjoggled. What limits pycapacity as it is called by default:
its vertex enumeration rounds the vertices' torques to 1e-7 N*m (``np.around(.., 7)``), which
left the ball up to 5e-9 off (relative), and its ``find_halfplanes`` runs qhull with joggled
input (``QJ``), which moves the facets by up to 1.4e-9 (relative) more."""
POLYTOPE_SCALE = 2.0**14
"""pycapacity's polytope is computed with the torque bounds and gravity times this [-]: the
force polytope ``{f : tau_min <= J^T f + g <= tau_max}`` is homogeneous in (tau_min, tau_max,
g), a power of two scales exactly in floating point, and at torques of about 3e6 N*m the
rounding to 1e-7 N*m is 3e-14 relative while round-off stays well inside pycapacity's own
1e-7 feasibility tolerances (at 2^20 they reject every vertex)."""
SOLVER_AGREEMENT = 1e-7
"""Relative agreement of a row with its SOCP optimum (Clarabel's accuracy) [-]."""
POSITION = parse_task("vx,vy,vz")


@pytest.fixture(scope="module")
def panda() -> RobotDescription:
    from isodesign.description import load_robot

    return load_robot("panda")


@pytest.fixture(scope="module")
def puma_loaded() -> RobotDescription:
    from isodesign.description import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_robot("puma560")


def configurations(robot: RobotDescription, count: int, seed: int = SEED) -> np.ndarray:
    low, high = robot.joint_limits.T
    return np.random.default_rng(seed).uniform(low, high, size=(count, robot.dof))


def closed_form(robot: RobotDescription, ref: Reference) -> tuple[float, float]:
    """``f_iso``, ``m_iso`` from pinocchio's J and g: slack over column norm, per joint."""
    half = 0.5 * (robot.torque_upper - robot.torque_lower)
    centre = 0.5 * (robot.torque_upper + robot.torque_lower)
    slack = 1.0 - np.abs((ref.gravity - centre) / half)
    jv, jw = ref.wrench_jacobian()
    values = []
    for rows in (jv, jw):
        norms = np.linalg.norm(rows, axis=0) / half
        values.append(
            float(np.min(np.where(norms > 0, slack / np.where(norms > 0, norms, 1), np.inf)))
        )
    return values[0], values[1]


def polytope_ball(robot: RobotDescription, jacobian: np.ndarray, gravity: np.ndarray) -> float:
    """The largest ball about 0 in pycapacity's force polytope ``{f : J^T f = tau - g}``: its
    vertices (``force_polytope``, bounds and gravity scaled by :data:`POLYTOPE_SCALE`), their
    facets by qhull without joggle, the smallest offset over the normal's length, unscaled."""
    from pycapacity.robot import force_polytope
    from scipy.spatial import ConvexHull

    scale = POLYTOPE_SCALE
    polytope = force_polytope(
        jacobian, scale * robot.torque_upper, scale * robot.torque_lower, t_bias=scale * gravity
    )
    equations = ConvexHull(np.asarray(polytope.vertices).T).equations
    normals, offsets = equations[:, :-1], -equations[:, -1]
    return float(np.min(offsets / np.linalg.norm(normals, axis=1))) / scale


@pytest.mark.parametrize("robot_name", ["puma_loaded", "panda"])
def test_f_iso_and_m_iso_are_the_closed_form_and_the_force_polytope_ball(
    robot_name: str, request: pytest.FixtureRequest
) -> None:
    robot = request.getfixturevalue(robot_name)
    q = configurations(robot, 16)
    capability = wrench_capability(
        evaluate_wrench_map(robot, q), robot.torque_lower, robot.torque_upper
    )
    rows = evaluate_capability_rows(robot, q)
    checked = 0
    for k, config in enumerate(q):
        ref = reference(robot, config)
        force, moment = closed_form(robot, ref)
        assert capability.f_iso[k] == pytest.approx(force, rel=AGREEMENT)
        assert capability.m_iso[k] == pytest.approx(moment, rel=AGREEMENT)
        if capability.status[k] != "ok":
            continue
        checked += 1
        jv, jw = ref.wrench_jacobian()
        assert capability.f_iso[k] == pytest.approx(
            polytope_ball(robot, jv, ref.gravity), rel=POLYTOPE_AGREEMENT
        )
        assert capability.m_iso[k] == pytest.approx(
            polytope_ball(robot, jw, ref.gravity), rel=POLYTOPE_AGREEMENT
        )
        # the rows alone along F (or M) limit at the same value, for a redundant arm too
        if not rows.singular[k]:
            assert rows.isotropic("f_iso")[0][k] == pytest.approx(force, rel=AGREEMENT)
            assert rows.isotropic("m_iso")[0][k] == pytest.approx(moment, rel=AGREEMENT)
    assert checked >= 12


def test_the_limiting_joint_is_the_one_a_slightly_larger_force_overloads(
    puma_loaded: RobotDescription,
) -> None:
    q = configurations(puma_loaded, 6, SEED + 1)
    capability = wrench_capability(
        evaluate_wrench_map(puma_loaded, q), puma_loaded.torque_lower, puma_loaded.torque_upper
    )
    for k, config in enumerate(q):
        ref = reference(puma_loaded, config)
        joint = int(capability.f_limit_joint[k]) - 1
        jv, _ = ref.wrench_jacobian()
        column = jv[:, joint] / np.linalg.norm(jv[:, joint])
        for scale, inside in ((1.0 - 1e-6, True), (1.0 + 1e-6, False)):
            best = None
            for sign in (1.0, -1.0):
                tau = ref.gravity + jv.T @ (sign * scale * capability.f_iso[k] * column)
                ok = np.all(tau <= puma_loaded.torque_upper) and np.all(
                    tau >= puma_loaded.torque_lower
                )
                best = ok if best is None else best and ok
            assert best == inside


def row_functionals(robot: RobotDescription, ref: Reference, rows: CapabilityRows, k: int):
    """Per row, the linear map (vdot, wdot, f, m) -> normalised torque against the row, from
    pinocchio: row i of ``N (A J^-1 [vdot; wdot] + J^T w)`` for a non-redundant arm, the facets
    of ``loads_support`` otherwise (their order need not be isodesign's)."""
    from loads_support import facets

    half = 0.5 * (robot.torque_upper - robot.torque_lower)
    jt = ref.task_jacobian
    linear, angular = list(ref.task.linear_rows), list(ref.task.angular_rows)
    maps = []
    if ref.task.dimension == robot.dof:
        reflected = ref.mass @ np.linalg.inv(jt)
        for i in range(robot.dof):
            maps.append((reflected[i] / half[i], jt[:, i] / half[i]))
    else:
        mobility = ref.mobility
        for h in facets(ref):
            coupling = mobility.T @ h
            support = np.abs(coupling) @ half
            maps.append((h / support, jt @ coupling / support))
        for i in range(robot.dof):
            maps.append((np.zeros(ref.task.dimension), jt[:, i] / half[i]))
    return [(acc[linear], acc[angular], wr[linear], wr[angular]) for acc, wr in maps]


def socp_row(parts, levels) -> float:
    """The largest value of the row's torque with every part inside its ball (SOCP)."""
    total, constraints = 0, []
    for coefficient, level in zip(parts, levels, strict=True):
        if coefficient.size == 0 or level == 0.0:
            continue
        x = cp.Variable(coefficient.size)
        total = total + coefficient @ x
        constraints.append(cp.norm(x) <= level)
    if not constraints:
        return 0.0
    problem = cp.Problem(cp.Maximize(total), constraints)
    problem.solve(solver=cp.CLARABEL, tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12)
    assert problem.status == cp.OPTIMAL
    return float(problem.value)


@pytest.mark.parametrize(
    ("robot_name", "task"), [("puma_loaded", None), ("panda", None), ("panda", POSITION)]
)
def test_each_row_is_the_largest_torque_over_the_balls(
    robot_name: str, task, request: pytest.FixtureRequest
) -> None:
    robot = request.getfixturevalue(robot_name)
    if task is not None:
        robot = robot.with_task(task)
    q = configurations(robot, 3, SEED + 2)
    rows = evaluate_capability_rows(robot, q)
    rng = np.random.default_rng(SEED)
    for k, config in enumerate(q):
        ref = reference(robot, config)
        levels = rng.uniform(0.2, 2.0, size=4) * np.array([1.0, 1.0, 20.0, 2.0])
        if not robot.task.angular_rows:
            levels[[1, 3]] = 0.0
        requirement = Requirement(*levels)
        upper, lower = rows.left_sides(requirement)
        assert np.array_equal(upper, lower)  # no speed: both sides alike
        expected = sorted(socp_row(parts, levels) for parts in row_functionals(robot, ref, rows, k))
        assert len(expected) == upper.shape[1]
        assert np.sort(upper[k]) == pytest.approx(expected, rel=SOLVER_AGREEMENT)


def feasible(ref: Reference, robot: RobotDescription, acceleration, wrench) -> bool:
    """Whether some torque within the bounds gives the task ``acceleration`` with ``wrench``:
    ``B (tau - g - J_t^T w) = acceleration`` (LP)."""
    tau = cp.Variable(robot.dof)
    b = ref.mobility
    residual = b @ (tau - ref.gravity - ref.task_jacobian.T @ wrench) - acceleration
    problem = cp.Problem(
        cp.Minimize(cp.norm(residual, "inf")),
        [tau >= robot.torque_lower, tau <= robot.torque_upper],
    )
    problem.solve(solver=cp.CLARABEL, tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12)
    scale = np.linalg.norm(b, 2) * np.max(np.abs(robot.torque_upper))
    return problem.value <= 1e-10 * scale


@pytest.mark.parametrize("task", [None, POSITION])
def test_the_redundant_rows_are_exactly_what_the_torques_can_do(
    panda: RobotDescription, task
) -> None:
    """At the scale t* where some row becomes tight, sampled demands at t* (1 - 1e-6) have a
    torque and the tight face's worst demand at t* (1 + 1e-6) has none (LP on pinocchio)."""
    robot = panda if task is None else panda.with_task(task)
    q = configurations(robot, 3, SEED + 3)
    rows = evaluate_capability_rows(robot, q)
    rng = np.random.default_rng(SEED + 3)
    linear, angular = list(robot.task.linear_rows), list(robot.task.angular_rows)
    dimension = robot.task.dimension
    for k, config in enumerate(q):
        ref = reference(robot, config)
        direction = rng.uniform(0.5, 1.5, size=4) * np.array([5.0, 20.0, 5.0, 1.0])
        if not angular:
            direction[[1, 3]] = 0.0
        unit = rows.take(k)
        demand = unit.left_sides(Requirement(*direction))[0][0]
        slack = np.minimum(unit.slack_upper[0], unit.slack_lower[0])
        scale_limit = np.min(slack / demand)
        tight = int(np.argmin(slack / demand))
        assert not unit.holding[tight]  # motion and wrench together: a face limits
        for _ in range(4):
            acceleration = np.zeros(dimension)
            wrench = np.zeros(dimension)
            for rows_of, level, target in (
                (linear, direction[0], acceleration),
                (angular, direction[1], acceleration),
                (linear, direction[2], wrench),
                (angular, direction[3], wrench),
            ):
                if rows_of:
                    vector = rng.normal(size=len(rows_of))
                    target[rows_of] = vector / np.linalg.norm(vector) * level * rng.uniform()
            inside = scale_limit * (1.0 - 1e-6)
            assert feasible(ref, robot, inside * acceleration, inside * wrench)
        # the worst demand of the tight face: each part along its coefficient
        from loads_support import facets

        mobility = ref.mobility
        normals = facets(ref)
        half = 0.5 * (robot.torque_upper - robot.torque_lower)
        ratios = []
        for h in normals:
            coupling = mobility.T @ h
            support = np.abs(coupling) @ half
            coefficient = (
                np.array(
                    [
                        np.linalg.norm(h[linear]),
                        np.linalg.norm(h[angular]),
                        np.linalg.norm((ref.task_jacobian @ coupling)[linear]),
                        np.linalg.norm((ref.task_jacobian @ coupling)[angular]),
                    ]
                )
                / support
            )
            centre = 0.5 * (robot.torque_upper + robot.torque_lower)
            load = h @ mobility @ (centre - ref.gravity) / support
            ratios.append(((1.0 - abs(load)) / (coefficient @ direction), h, load, coupling))
        limit, h, load, coupling = min(ratios, key=lambda item: item[0])
        assert limit == pytest.approx(scale_limit, rel=1e-9)
        side = -1.0 if load > 0 else 1.0  # the facet with the smaller offset
        outside = scale_limit * (1.0 + 1e-6)
        acceleration, wrench = np.zeros(dimension), np.zeros(dimension)
        pushed = ref.task_jacobian @ coupling
        for rows_of, level, target, vector in (
            (linear, direction[0], acceleration, h),
            (angular, direction[1], acceleration, h),
            (linear, direction[2], wrench, pushed),
            (angular, direction[3], wrench, pushed),
        ):
            if rows_of and np.linalg.norm(vector[rows_of]) > 0:
                target[rows_of] += side * level * vector[rows_of] / np.linalg.norm(vector[rows_of])
        assert not feasible(ref, robot, outside * acceleration, outside * wrench)


def test_a_requirement_on_a_part_the_task_lacks_names_its_key(panda: RobotDescription) -> None:
    robot = panda.with_task(POSITION)
    rows = evaluate_capability_rows(robot, configurations(robot, 2))
    with pytest.raises(ConfigError, match="no angular components") as error:
        rows.left_sides(Requirement(m_iso=1.0))
    assert error.value.key == "m_iso"
    assert np.all(
        np.isnan(
            wrench_capability(
                evaluate_wrench_map(robot, rows.q), robot.torque_lower, robot.torque_upper
            ).m_iso
        )
    )
    with pytest.raises(ConfigError) as error:
        Requirement(f_iso=-1.0)
    assert error.value.key == "f_iso"
    with pytest.raises(ConfigError) as error:
        Requirement(a_iso=float("nan"))
    assert error.value.key == "a_iso"


def test_gravity_overload_gives_zero_at_the_most_overloaded_joint(
    puma_loaded: RobotDescription,
) -> None:
    q = configurations(puma_loaded, 5, SEED + 4)
    weak = puma_loaded.with_torque_scale(np.full(6, 0.05))
    wrench = evaluate_wrench_map(weak, q)
    capability = wrench_capability(wrench, weak.torque_lower, weak.torque_upper)
    half = 0.5 * (weak.torque_upper - weak.torque_lower)
    slack = 1.0 - np.abs(wrench.gravity / half)
    overloaded = slack.min(axis=1) < 0.0
    assert overloaded.any()
    assert np.all(capability.status[overloaded] == "gravity_overload")
    assert np.all(capability.f_iso[overloaded] == 0.0) and np.all(
        capability.m_iso[overloaded] == 0.0
    )
    worst = np.argmin(slack, axis=1) + 1
    assert np.array_equal(capability.f_limit_joint[overloaded], worst[overloaded])
    rows = evaluate_capability_rows(weak, q)
    value, _ = rows.isotropic("f_iso")
    assert np.all(value[overloaded & ~rows.singular] == 0.0)
    columns = capability.to_columns()
    assert list(columns) == ["f_iso [N]", "f_limit_joint", "m_iso [N*m]", "m_limit_joint"]
