"""The layout of the flat ``joint_space`` output and the key of the graph that computes it.

Kept apart from :mod:`isodesign.dynamics.symbolic` so that a robot whose compiled library is
already in the cache is evaluated without importing CasADi (its import is a tenth of what a
short study costs).
"""

from __future__ import annotations

import functools
import hashlib
import json
from pathlib import Path

import numpy as np

from isodesign.arrays import FloatArray, row_norms
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.terms import JointSpaceTerms
from isodesign.versions import installed_version

MODEL_FORMAT = "isodesign-dynamics-2"
"""Names the graph layout (part of the compiled-code cache key, with the builders' source)."""


BUILDERS = ("symbolic.py", "spatial.py", "parameters.py", "layout.py")
"""The modules whose source decides the graph."""


@functools.cache
def _builder_source_hash() -> str:
    """Hash of the modules that build the graph, so editing them invalidates compiled code."""
    digest = hashlib.sha256()
    for path in sorted(Path(__file__).parent.glob("*.py")):
        if path.name in BUILDERS:
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


OPERATIONAL_DOF = 6


def payload_inertia(robot: RobotDescription) -> FloatArray:
    """Payload inertia about its COM in the last joint frame [kg*m^2] (zero without payload)."""
    if robot.payload is None:
        return np.zeros((3, 3))
    rotation = robot.joints[-1].link_frame[:3, :3]
    return rotation @ robot.payload.inertia @ rotation.T


def structure_key(robot: RobotDescription) -> str:
    """A hash of everything the symbolic graph holds as constants (not ``p``, not the bounds)."""
    data = {
        "format": MODEL_FORMAT,
        "builders": _builder_source_hash(),
        "casadi": installed_version("casadi"),
        "gravity": robot.gravity.tolist(),
        "tool": robot.tool_in_joint_frame.tolist(),
        "payload_inertia": payload_inertia(robot).tolist(),
        "joints": [
            {
                "kind": j.kind,
                "placement": j.placement.tolist(),
                "axis": j.axis.tolist(),
                "com": j.inertial.com.tolist(),
                "inertia": j.inertial.inertia.tolist(),
            }
            for j in robot.joints
        ],
    }
    text = json.dumps(data, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def joint_space_sizes(n: int) -> tuple[int, int, int, int, int]:
    """Lengths of the A, J, g, Gamma, H blocks of the flat ``joint_space`` output."""
    return n * n, OPERATIONAL_DOF * n, n, n**3, OPERATIONAL_DOF * n * n


def split_joint_space(q: FloatArray, flat: FloatArray) -> JointSpaceTerms:
    """Unpack an (N, K) array of flat ``joint_space`` outputs into :class:`JointSpaceTerms`."""
    count, n = q.shape
    sizes = joint_space_sizes(n)
    edges = np.cumsum((0, *sizes))
    blocks = [flat[:, edges[b] : edges[b + 1]] for b in range(len(sizes))]
    return JointSpaceTerms(
        q=q,
        mass_matrix=blocks[0].reshape(count, n, n),
        jacobian=blocks[1].reshape(count, OPERATIONAL_DOF, n),
        gravity=blocks[2].reshape(count, n),
        christoffel=blocks[3].reshape(count, n, n, n),
        jacobian_hessian=blocks[4].reshape(count, OPERATIONAL_DOF, n, n),
    )


def joint_statics(js: JointSpaceTerms) -> FloatArray:
    """(N, n, 3) per joint i: ``g_i`` [N*m] and the norms of the linear and angular parts of
    the Jacobian's column i (the compiled driver's statics, the same numbers bit for bit)."""
    columns = np.swapaxes(js.jacobian, 1, 2)
    return np.stack(
        [js.gravity, row_norms(columns[:, :, :3]), row_norms(columns[:, :, 3:])], axis=-1
    )
