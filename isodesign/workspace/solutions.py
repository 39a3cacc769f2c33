"""Distinct IK solutions of each target, and the choice of one where one is asked for."""

from __future__ import annotations

import numpy as np

from isodesign.arrays import BoolArray, FloatArray, IntArray

DUPLICATE_TOLERANCE = 1e-5
"""Joint distance [rad, m] below which two solutions of one target are the same posture."""


def joint_distance(a: FloatArray, b: FloatArray, revolute: BoolArray) -> FloatArray:
    """Per-joint distances of postures ``a`` and ``b`` (broadcast), revolute ones mod 2 pi."""
    difference = np.asarray(a) - np.asarray(b)
    wrapped = np.abs((difference + np.pi) % (2 * np.pi) - np.pi)
    return np.where(revolute, wrapped, np.abs(difference))


def distinct(q: FloatArray, revolute: BoolArray) -> IntArray:
    """Rows of ``q`` (one target's solutions, in seed order) that repeat no earlier row."""
    kept: list[int] = []
    for row in range(q.shape[0]):
        if not kept or np.all(
            joint_distance(q[kept], q[row], revolute).max(axis=1) > DUPLICATE_TOLERANCE
        ):
            kept.append(row)
    return np.array(kept, dtype=np.int64)


def nearest(q: FloatArray, preferred: FloatArray, revolute: BoolArray) -> int:
    """The row of ``q`` nearest ``preferred`` (Euclidean over the wrapped joint distances)."""
    distances = np.linalg.norm(joint_distance(q, preferred, revolute), axis=1)
    return int(np.argmin(distances))
