"""The duty cycle's inverse dynamics against pinocchio's rnea and the analysis's own terms."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from duty_support import puma, random_motion, with_lumped_masses
from robot_support import SEED, random_arm, random_inertia

from isodesign.description.robot import Payload, RobotDescription
from isodesign.duty.torques import InverseDynamics, JointFriction, cycle_torques, inverse_dynamics
from isodesign.duty.trajectory import Trajectory
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.dynamics.symbolic import build_symbolic_model
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_model import build_pinocchio_model

TOLERANCE = 1e-9
PAYLOAD_INERTIA = random_inertia(np.random.default_rng(SEED + 3), 0.01)


def close(actual: np.ndarray, expected: np.ndarray) -> None:
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=TOLERANCE, atol=TOLERANCE * scale)


def rnea_loop(
    robot: RobotDescription, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray
) -> np.ndarray:
    reference = build_pinocchio_model(robot)
    model, data = reference.model, reference.data
    return np.array([pin.rnea(model, data, *row) for row in zip(q, qd, qdd, strict=True)])


ROBOTS = {
    "puma560": puma,
    "random": lambda: random_arm(SEED + 11),
    "prismatic": lambda: random_arm(SEED + 12, prismatic=(1, 4)),
}


@pytest.fixture(scope="module", params=sorted(ROBOTS))
def robot(request: pytest.FixtureRequest) -> RobotDescription:
    return ROBOTS[request.param]().with_payload(Payload(1.0, PAYLOAD_INERTIA))


def segment_payloads(count: int) -> np.ndarray:
    """A pick-and-place pattern: nothing, 2.5 kg, nothing, 0.7 kg."""
    payload = np.zeros(count)
    payload[count // 4 : count // 2] = 2.5
    payload[3 * count // 4 :] = 0.7
    return payload


def test_equals_rnea_with_armature_payload_per_segment_and_carried_masses(
    robot: RobotDescription,
) -> None:
    q, qd, qdd = random_motion(robot.dof, 40, SEED)
    payload = segment_payloads(q.shape[0])
    carried = np.linspace(0.4, 1.9, robot.dof)
    p = nominal_parameters(robot)
    p[DesignParameters(robot.dof).carried_mass] = carried
    actual = inverse_dynamics(robot).evaluate(q, qd, qdd, payload, p)
    lumped = with_lumped_masses(robot, carried)
    for mass in np.unique(payload):
        rows = payload == mass
        reference = lumped.with_payload(Payload(float(mass), PAYLOAD_INERTIA))
        close(actual[rows], rnea_loop(reference, q[rows], qd[rows], qdd[rows]))


def test_equals_the_analysis_terms(robot: RobotDescription) -> None:
    """``A qdd + b + g`` of the symbolic model the analysis evaluates, at other parameters."""
    model = build_symbolic_model(robot)
    q, qd, qdd = random_motion(robot.dof, 10, SEED + 1)
    p = model.nominal.copy()
    layout = model.parameters
    p[layout.rotor_inertia] *= 3.0
    p[layout.gear_ratio] *= 0.5
    p[layout.link_mass] *= 1.2
    p[layout.payload_mass] = 4.0
    actual = inverse_dynamics(robot).evaluate(q, qd, qdd, None, p)
    for k in range(q.shape[0]):
        expected = (
            np.array(model.mass_matrix(q[k], p)) @ qdd[k]
            + np.array(model.velocity_torque(q[k], qd[k], p)).ravel()
            + np.array(model.gravity(q[k], p)).ravel()
        )
        close(actual[k], expected)


def test_interpreted_fallback_gives_the_same_torques(robot: RobotDescription) -> None:
    q, qd, qdd = random_motion(robot.dof, 30, SEED + 2)
    payload = segment_payloads(30)
    compiled = inverse_dynamics(robot)
    assert compiled.compiled
    fallback = InverseDynamics(robot, None)
    assert not fallback.compiled
    close(fallback.evaluate(q, qd, qdd, payload), compiled.evaluate(q, qd, qdd, payload))


def test_torque_is_affine_in_the_payload_mass() -> None:
    """What lets a cycle change its payload per sample: tau(m) = tau(0) + m (tau(1) - tau(0))."""
    robot = puma().with_payload(Payload(0.5, PAYLOAD_INERTIA))
    q, qd, qdd = random_motion(6, 20, SEED + 4)
    model = inverse_dynamics(robot)
    empty, unit = (model.evaluate(q, qd, qdd, np.full(20, m)) for m in (0.0, 1.0))
    masses = np.linspace(0.0, 7.0, 20)
    close(model.evaluate(q, qd, qdd, masses), empty + masses[:, None] * (unit - empty))
    assert np.abs(unit - empty).max() > 1.0


def test_friction_is_added_to_the_rigid_body_torque() -> None:
    robot = puma()
    q, qd, qdd = random_motion(6, 25, SEED + 5)
    qd[3] = 0.0
    trajectory = Trajectory("random", np.arange(25.0), q, qd, qdd, None)
    friction = JointFriction(np.linspace(0.1, 0.6, 6), np.linspace(1.0, 3.0, 6))
    torques = cycle_torques(robot, trajectory, friction=friction)
    rigid = rnea_loop(robot, q, qd, qdd)
    close(torques.torque, rigid + friction.viscous * qd + friction.coulomb * np.sign(qd))
    close(torques.friction[3], np.zeros(6))  # at rest: no Coulomb torque


def test_a_cycle_of_the_wrong_joint_count_is_refused() -> None:
    q, qd, qdd = random_motion(5, 4, SEED)
    trajectory = Trajectory("short", np.arange(4.0), q, qd, qdd, None)
    with pytest.raises(ConfigError, match=r"5 joints.*has 6"):
        cycle_torques(puma(), trajectory)


def test_bad_friction_and_payload_are_refused() -> None:
    with pytest.raises(ConfigError, match="friction"):
        JointFriction([0.1, -0.2], [0.0, 0.0])
    q, qd, qdd = random_motion(6, 4, SEED)
    with pytest.raises(ConfigError, match="payload"):
        inverse_dynamics(puma()).evaluate(q, qd, qdd, np.array([0.0, np.nan, 0.0, 0.0]))


def test_friction_stated_in_the_robot_file_enters_every_cycle(tmp_path) -> None:
    """``viscous_friction`` and ``coulomb_friction`` of a robot file's joints are the cycle's
    friction when none is passed, round-trip through the plain data the workers get, and change
    no fingerprint (no model term)."""
    import yaml

    from isodesign.description import load_robot
    from isodesign.shipped import shipped_folder

    shipped = shipped_folder("robots") / "planar3.yaml"
    data, plain = yaml.safe_load(shipped.read_text()), load_robot(shipped)
    coefficients = [(0.4, 1.5), (0.0, 0.8), (0.2, 0.0)]
    for joint, (viscous, coulomb) in zip(data["joints"], coefficients, strict=True):
        joint.update(viscous_friction=viscous, coulomb_friction=coulomb)
    path = tmp_path / "planar3_friction.yaml"
    path.write_text(yaml.safe_dump(data))
    robot = load_robot(path)
    q, qd, qdd = random_motion(3, 30, SEED + 6)
    qd[7] = 0.0
    trajectory = Trajectory("random", np.arange(30.0), q, qd, qdd, None)
    expected = rnea_loop(robot, q, qd, qdd)
    expected += np.array([0.4, 0.0, 0.2]) * qd + np.array([1.5, 0.8, 0.0]) * np.sign(qd)
    close(cycle_torques(robot, trajectory).torque, expected)
    close(cycle_torques(RobotDescription.from_dict(robot.to_dict()), trajectory).torque, expected)
    close(cycle_torques(plain, trajectory).torque, rnea_loop(plain, q, qd, qdd))
    assert robot.fingerprint() == plain.fingerprint()
