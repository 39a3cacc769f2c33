"""Joint torques along a trajectory: the compiled inverse dynamics of the analysis's model,
plus optional viscous and Coulomb friction.

The graph of :mod:`isodesign.duty.rnea_graph` is generated as C and compiled with the batch
driver ``csrc/inverse_dynamics_driver.c`` into a cached shared library (:mod:`isodesign.native`;
the key hashes the robot's structure, the graph's source, the C sources and the compiler), so
design variants that differ only in ``p`` share one binary. The driver loops over the samples
on POSIX threads. Without a compiler, the interpreted CasADi function is ``map``-ped instead.

Payload: sample k is evaluated with the design parameters ``p`` whose payload mass is the
trajectory's ``payload[k]`` [kg] (the payload's inertia about its centre stays the robot's, as
for :attr:`~isodesign.dynamics.parameters.DesignParameters.payload_mass`); a trajectory without
a payload column keeps ``p``'s. Every term is affine in that mass.
"""

from __future__ import annotations

import ctypes
import functools
import hashlib
import os
import tempfile
import weakref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.duty.trajectory import Trajectory
from isodesign.dynamics.layout import structure_key
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.errors import ConfigError, ModelError
from isodesign.native import (
    CFunction,
    build_key,
    c_function,
    cache_directory,
    compiler,
    default_threads,
    ensure_library,
)

DRIVER_SOURCE = "inverse_dynamics_driver.c"


@dataclass(frozen=True, eq=False)
class JointFriction:
    """Friction torque per joint, ``viscous * qd + coulomb * sign(qd)`` (zero at rest: the
    static friction of a joint at rest is not modelled).

    Args:
        viscous: (n,) viscous coefficients [N*m*s/rad] (N*s/m if prismatic), >= 0.
        coulomb: (n,) Coulomb friction torques [N*m] (N if prismatic), >= 0.
    """

    viscous: FloatArray
    coulomb: FloatArray

    def __post_init__(self) -> None:
        for name in ("viscous", "coulomb"):
            values = np.array(getattr(self, name), dtype=float).reshape(-1)
            if not np.all(np.isfinite(values) & (values >= 0)):
                raise ConfigError(
                    "friction coefficients must be finite and >= 0", key=f"friction.{name}"
                )
            values.setflags(write=False)
            object.__setattr__(self, name, values)
        if self.viscous.shape != self.coulomb.shape:
            raise ConfigError(
                "one viscous and one Coulomb value per joint are needed", key="friction"
            )

    def torque(self, qd: FloatArray) -> FloatArray:
        """(N, n) friction torque [N*m] at velocities ``qd`` (N, n)."""
        if qd.shape[1] != self.viscous.size:
            raise ConfigError(
                f"friction is given for {self.viscous.size} joints, the trajectory has {qd.shape[1]}",
                key="friction",
            )
        return self.viscous * qd + self.coulomb * np.sign(qd)


@dataclass(frozen=True, eq=False)
class CycleTorques:
    """The joint torques of one cycle.

    Attributes:
        trajectory: The cycle they were evaluated along.
        torque: (N, n) joint torque [N*m], friction included.
        friction: (N, n) its friction part [N*m] (zeros without friction).
    """

    trajectory: Trajectory
    torque: FloatArray
    friction: FloatArray


@functools.cache
def _graph_source_hash() -> str:
    source = Path(__file__).with_name("rnea_graph.py").read_bytes()
    return hashlib.sha256(source).hexdigest()[:16]


def _translation_unit(robot: RobotDescription) -> dict[str, str]:
    import casadi as ca

    from isodesign.duty.rnea_graph import inverse_dynamics_function

    with tempfile.TemporaryDirectory(prefix="isodesign-codegen-") as build:
        generator = ca.CodeGenerator("inverse_dynamics.c", {"with_header": False})
        generator.add(inverse_dynamics_function(robot))
        generator.generate(build + os.sep)
        generated = (Path(build) / "inverse_dynamics.c").read_text()
    text = f'{generated}\n#define ISO_N {robot.dof}\n#include "{DRIVER_SOURCE}"\n'
    return {"inverse_dynamics.c": text}


def _compiled_library(robot: RobotDescription) -> Path | None:
    path = compiler()
    if path is None:
        return None
    key = build_key(path, structure_key(robot), "inverse-dynamics", _graph_source_hash())
    target = cache_directory() / f"inverse_dynamics_{key}.so"
    try:
        return ensure_library(target, lambda: _translation_unit(robot), path)
    except (ModelError, OSError):
        return None


def _driver(library: Path) -> CFunction | None:
    pointer = ctypes.c_void_p
    return c_function(
        ctypes.CDLL(str(library)),
        "isodesign_inverse_dynamics",
        ctypes.c_long,
        [*[pointer] * 5, ctypes.c_long, pointer, ctypes.c_int],
    )


@dataclass(eq=False)
class InverseDynamics:
    """Batched inverse dynamics of one robot (compiled, or the interpreted fallback).

    Attributes:
        robot: The robot; its nominal design parameters are used when none are given.
        library: The compiled library, or None for the interpreted fallback.
    """

    robot: RobotDescription
    library: Path | None
    _driver: object | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if self.library is not None:
            self._driver = _driver(self.library)

    @property
    def compiled(self) -> bool:
        return self._driver is not None

    def evaluate(
        self,
        q: FloatArray,
        qd: FloatArray,
        qdd: FloatArray,
        payload: FloatArray | None = None,
        p: FloatArray | None = None,
    ) -> FloatArray:
        """(N, n) ``A(q) qdd + b(q, qd) + g(q)`` [N*m] at the rows of ``q``, ``qd``, ``qdd`` (N, n).

        Args:
            payload: (N,) payload mass per sample [kg], replacing ``p``'s; None keeps ``p``'s.
            p: Design parameters; the robot's nominal ones if None.
        """
        n = self.robot.dof
        layout = DesignParameters(n)
        parameters = nominal_parameters(self.robot) if p is None else layout.check(p)
        arrays = [
            _samples(values, n, name) for values, name in ((q, "q"), (qd, "qd"), (qdd, "qdd"))
        ]
        count = arrays[0].shape[0]
        if any(array.shape[0] != count for array in arrays):
            raise ConfigError("q, qd and qdd need the same number of samples", key="trajectory")
        masses = None
        if payload is not None:
            masses = np.ascontiguousarray(payload, dtype=float).reshape(-1)
            if masses.shape != (count,) or not np.all(np.isfinite(masses)):
                raise ConfigError(
                    f"one finite payload mass per sample ({count}) is needed", key="payload"
                )
        tau = np.empty((count, n))
        if self._driver is not None:
            addresses = [a.ctypes.data for a in arrays]
            failures = self._driver(  # type: ignore[operator]
                *addresses,
                None if masses is None else masses.ctypes.data,
                parameters.ctypes.data,
                count,
                tau.ctypes.data,
                default_threads(),
            )
            if failures:
                raise ModelError(f"the compiled inverse dynamics of {self.robot.name!r} failed")
            return tau
        return self._interpreted(arrays, masses, parameters, layout)

    def _interpreted(
        self,
        arrays: list[FloatArray],
        masses: FloatArray | None,
        parameters: FloatArray,
        layout: DesignParameters,
    ) -> FloatArray:
        from isodesign.duty.rnea_graph import inverse_dynamics_function

        count = arrays[0].shape[0]
        p = np.tile(parameters, (count, 1))
        if masses is not None:
            p[:, layout.payload_mass] = masses[:, None]
        mapped = inverse_dynamics_function(self.robot).map(count, "thread", default_threads())
        return np.array(mapped(*(a.T for a in arrays), p.T)).T


def _samples(values: FloatArray, dof: int, name: str) -> FloatArray:
    array = np.ascontiguousarray(values, dtype=float)
    if array.ndim != 2 or array.shape[1] != dof:
        raise ConfigError(f"{name} has shape {array.shape}, (N, {dof}) is needed", key=name)
    if not np.all(np.isfinite(array)):
        raise ConfigError(f"{name} contains NaN or infinite values", key=name)
    return array


_BY_IDENTITY: weakref.WeakKeyDictionary[RobotDescription, InverseDynamics] = (
    weakref.WeakKeyDictionary()
)
_BY_FINGERPRINT: dict[str, InverseDynamics] = {}


def inverse_dynamics(robot: RobotDescription) -> InverseDynamics:
    """The process-wide :class:`InverseDynamics` of ``robot`` (compiled or loaded once)."""
    model = _BY_IDENTITY.get(robot)
    if model is None:
        key = robot.fingerprint()
        if key not in _BY_FINGERPRINT:
            _BY_FINGERPRINT[key] = InverseDynamics(robot, _compiled_library(robot))
        model = _BY_IDENTITY[robot] = _BY_FINGERPRINT[key]
    return model


def holding_torques(
    robot: RobotDescription, q: FloatArray, payload: float | None = None
) -> FloatArray:
    """(N, n) |joint torque| [N*m] holding ``robot`` still at ``q`` (N, n) with its payload, or
    a ``payload`` mass [kg] in its place: the inverse dynamics at zero velocity and
    acceleration, each joint's own gravity torque for any arm, redundant included."""
    rest = np.zeros_like(q)
    masses = None if payload is None else np.full(q.shape[0], payload)
    return np.abs(inverse_dynamics(robot).evaluate(q, rest, rest, masses, None))


def robot_friction(robot: RobotDescription) -> JointFriction | None:
    """The friction the robot file states for its joints, None where every coefficient is 0."""
    viscous = np.array([j.actuator.viscous_friction for j in robot.joints])
    coulomb = np.array([j.actuator.coulomb_friction for j in robot.joints])
    if not (np.any(viscous) or np.any(coulomb)):
        return None
    return JointFriction(viscous, coulomb)


def cycle_torques(
    robot: RobotDescription,
    trajectory: Trajectory,
    *,
    parameters: FloatArray | None = None,
    friction: JointFriction | None = None,
) -> CycleTorques:
    """The joint torques of ``robot`` along ``trajectory`` (see the module docstring).

    Args:
        robot: The arm (tool, gravity, payload inertia, drives as the analysis sets them up).
        trajectory: The cycle; its joint count must be the robot's.
        parameters: Design parameters ``p`` (rotor inertias, gear ratios, link and carried
            masses); the robot's nominal ones if None.
        friction: Per-joint viscous and Coulomb friction; None takes the robot file's
            (:func:`robot_friction`: each actuator's ``viscous_friction`` and
            ``coulomb_friction``, none where all are 0).

    Raises:
        ConfigError: The trajectory, parameters or friction do not fit the robot.
    """
    if trajectory.dof != robot.dof:
        raise ConfigError(
            f"cycle {trajectory.name!r} has {trajectory.dof} joints, robot {robot.name!r} has {robot.dof}",
            key="trajectory",
        )
    rigid = inverse_dynamics(robot).evaluate(
        trajectory.q, trajectory.qd, trajectory.qdd, trajectory.payload, parameters
    )
    friction = robot_friction(robot) if friction is None else friction
    if friction is None:
        return CycleTorques(trajectory, rigid, np.zeros_like(rigid))
    losses = friction.torque(trajectory.qd)
    return CycleTorques(trajectory, rigid + losses, losses)
