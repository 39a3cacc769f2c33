"""Catalogue selection on a redundant arm (the 7-joint Panda): the coupled exact search against
exhaustive enumeration, and the selected design re-verified.

The enumeration shares nothing with the search's joint-space basis or box bounds: every
combination of parts is evaluated afresh from its design parameters and its sized robot
re-verified face by face (:func:`~isodesign.sizing.outcome.verify.verify_design`), and the
joint speeds that ``e`` needs come from pinocchio's mass matrix and Jacobian through the
dynamically consistent inverse ``A^-1 J^T (J A^-1 J^T)^-1``.
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np
import pinocchio as pin
import pytest
from catalogue_support import options_of, write_catalogue

from isodesign.analysis.faces import task_faces
from isodesign.description import load_robot
from isodesign.description.task import Task
from isodesign.dynamics.compiled import compiled_model
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.sizing.coefficients import requirement_coefficients
from isodesign.sizing.design import sized_robot
from isodesign.sizing.outcome.verify import verify_design
from isodesign.sizing.problem import requirement_levels
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

REQUIREMENTS = {"a_iso": 1.0, "b_iso": 4.0, "e_max": 0.2}
READY = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8])
"""A regular Panda pose [rad] the seeded configurations scatter around."""

pytestmark = pytest.mark.filterwarnings("ignore:.*rpm at the motor")


@pytest.fixture(scope="module")
def panda():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_robot("panda")


def spec_of(
    path, allowed, objective="min_mass", motors_in_links=False, requirements=REQUIREMENTS
) -> SizingSpec:
    return SizingSpec.model_validate(
        {
            "method": "catalogue",
            "catalogue": str(path),
            "objective": objective,
            "requirements": requirements,
            "allowed": allowed,
            "motors_in_links": motors_in_links,
        }
    )


def configurations(robot, count: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = READY + rng.uniform(-0.4, 0.4, size=(count, robot.dof))
    return np.clip(q, robot.joint_limits[:, 0] + 0.05, robot.joint_limits[:, 1] - 0.05)


def pinocchio_speeds(robot, q: np.ndarray, e: float) -> np.ndarray:
    """(n,) ``e max_k |row i of A^-1 J^T (J A^-1 J^T)^-1|`` from pinocchio (``J``: the rows
    of the robot's task)."""
    reference = build_pinocchio_model(robot)
    worst = np.zeros(robot.dof)
    for config in q:
        mass = np.array(pin.crba(reference.model, reference.data, config))
        mass = np.triu(mass) + np.triu(mass, 1).T
        jacobian = reference.tool_jacobian(config)[list(robot.task.rows)]
        mobility = np.linalg.solve(mass, jacobian.T)
        inverse = mobility @ np.linalg.inv(jacobian @ mobility)
        worst = np.maximum(worst, np.linalg.norm(inverse, axis=1))
    return e * worst


def seeded(tmp_path, robot, q, levels, seed: int, per_joint: int):
    """``per_joint`` parts for each joint around the arm's own requirement, some too weak or
    too slow, with their ``allowed`` map."""
    rng = np.random.default_rng(seed)
    need = np.max(verify_design(robot, q, levels).required, axis=0)
    speed = pinocchio_speeds(robot, q, levels.e)
    rows, allowed = [], {}
    for j in range(robot.dof):
        allowed[j + 1] = []
        for k in range(per_joint):
            ratio = float(rng.choice([50, 80, 100]))
            reflected = rng.uniform(0.02, 0.3) * (1.0 if j < 4 else 0.2)
            peak = need[j] * rng.uniform(1.0, 2.5)
            rows.append([
                f"J{j + 1}-{k}", "test", peak, 0.45 * peak,
                speed[j] * rng.choice([0.7, 2.0, 4.0]) + 1e-3, ratio, reflected / ratio**2,
                round(rng.uniform(0.3, 2.0), 3), round(rng.uniform(100, 900), 1), "seeded",
            ])  # fmt: skip
            allowed[j + 1].append(f"J{j + 1}-{k}")
    return write_catalogue(tmp_path / f"seeded_{seed}.csv", rows), allowed


def enumerate_all(robot, q, levels, options, *, carries: bool, objective: str):
    """(best objective, its part names, feasible combinations) over every combination.

    Each combination's dynamics are evaluated afresh from its design parameters (gear ratios,
    rotor inertias, carried masses), its faces and coefficients recomputed and the sized robot
    re-verified on them; its joint speeds come from pinocchio on the sized robot."""
    layout, model = DesignParameters(robot.dof), compiled_model(robot)
    signs = np.sign(robot.gear_ratios)
    best, choice, feasible = np.inf, None, 0
    for combination in itertools.product(*options):
        carried = np.array([p.mass for p in combination[1:]] + [0.0]) * carries
        design = sized_robot(
            robot,
            torque_bound=np.array([p.torque_bound for p in combination]),
            gear_ratio=np.array([p.gear_ratio for p in combination]),
            rotor_inertia=np.array([p.rotor_inertia for p in combination]),
            carried_mass=carried,
        )
        parameters = nominal_parameters(robot)
        parameters[layout.gear_ratio] = signs * np.array([p.gear_ratio for p in combination])
        parameters[layout.rotor_inertia] = [p.rotor_inertia for p in combination]
        parameters[layout.carried_mass] = carried
        faces = task_faces(model.evaluate(q, parameters), robot.task)
        known = (faces, requirement_coefficients(faces))
        if not verify_design(design, q, levels, known=known).met:
            continue
        if np.any(pinocchio_speeds(design, q, levels.e) > [p.speed_limit for p in combination]):
            continue
        feasible += 1
        value = sum(p.mass if objective == "min_mass" else p.cost for p in combination)
        if value < best:
            best, choice = value, tuple(p.name for p in combination)
    return best, choice, feasible


@pytest.mark.parametrize(
    ("seed", "per_joint", "objective", "motors_in_links"),
    [(1, 2, "min_mass", False), (2, 2, "min_cost", False), (3, 2, "min_mass", True),
     pytest.param(4, 3, "min_mass", False, marks=pytest.mark.slow)],
)  # fmt: skip
def test_panda_selection_equals_exhaustive_enumeration(
    panda, tmp_path, seed, per_joint, objective, motors_in_links
):
    q = configurations(panda, 4, seed)
    levels = requirement_levels(spec_of("unused.csv", None))
    path, allowed = seeded(tmp_path, panda, q, levels, seed, per_joint)
    result = size_design(spec_of(path, allowed, objective, motors_in_links), panda, q)
    best, choice, feasible = enumerate_all(
        panda, q, levels, options_of(path, allowed, panda.dof),
        carries=not motors_in_links, objective=objective,
    )  # fmt: skip
    if choice is None:
        assert result.status == "infeasible" and feasible == 0, result.message
        return
    assert result.status == "optimal", result.message
    assert tuple(result.tables["bom"]["part"]) == choice
    assert result.objective == pytest.approx(best, rel=1e-12)
    assert 0 < feasible < per_joint**panda.dof, "the seeded catalogue should discriminate"
    # the selected design, re-analysed, meets every requirement at every configuration
    assert result.verification is not None and result.verification.met
    assert result.robot is not None
    speeds = pinocchio_speeds(result.robot, q, levels.e)
    bom = result.tables["bom"]
    np.testing.assert_allclose(bom["speed_required [rad/s]"], speeds, rtol=1e-6)
    assert np.all(bom["peak_margin [-]"] >= -1e-9)


@pytest.mark.parametrize("seed", [5, 6, 7])
def test_reduced_task_selection_equals_exhaustive_enumeration(panda, tmp_path, seed):
    """Position only (the redundancy left free): every face couples joints as well."""
    robot = panda.with_task(Task(("vx", "vy", "vz")))
    q = configurations(robot, 4, seed)
    position = {"a_iso": 1.0, "b_iso": 0.0, "e_max": 0.2}  # no angular rows: no b
    levels = requirement_levels(spec_of("unused.csv", None, requirements=position))
    path, allowed = seeded(tmp_path, robot, q, levels, seed, 2)
    result = size_design(spec_of(path, allowed, requirements=position), robot, q)
    best, choice, feasible = enumerate_all(
        robot, q, levels, options_of(path, allowed, robot.dof), carries=True, objective="min_mass"
    )
    if choice is None:  # proven infeasible by both
        assert result.status == "infeasible" and feasible == 0, result.message
        return
    assert 0 < feasible < 2**robot.dof, feasible
    assert result.status == "optimal", result.message
    assert tuple(result.tables["bom"]["part"]) == choice
    assert result.objective == pytest.approx(best, rel=1e-12)
    assert result.verification is not None and result.verification.met
