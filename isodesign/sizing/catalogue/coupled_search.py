"""Exact selection when faces couple joints: depth-first branch and bound over boxes of drives.

For a redundant arm or a reduced task no row belongs to one joint, so the tip-to-base search of
:mod:`isodesign.sizing.catalogue.search` does not apply. This search chooses joint 1's part,
then joint 2's, ..., and every partial selection stands for the *box* of its completions: each
joint not yet chosen may get any of its candidates, so its reflected inertia and mass lie
between its candidates' least and largest, and its torque is at most its strongest candidate's.
It discards only what provably holds no better feasible selection:

* **dominated parts** — of two parts of a joint with the same reflected inertia and mass, the
  one with no more torque, no more speed and no less objective (feasibility only grows with
  torque and speed when inertias and masses are fixed);
* **bounds** — a partial selection whose objective plus each remaining joint's least objective
  is no better than the best selection found;
* **refuted boxes** — a box in which no design can meet the requirements
  (:meth:`~isodesign.sizing.catalogue.coupled_rows.CoupledCheck.possible`, a proof valid for
  every drive vector in the box). Before the search the same test removes every part that
  fails with all the other joints free, repeated until nothing changes.

Every complete selection the search reaches is checked exactly, every face at every
configuration (:meth:`~isodesign.sizing.catalogue.coupled_rows.CoupledCheck.exact`). Parts
are tried in order of objective, so the first feasible completion of a node is its best, and
the incumbent prunes the rest. The search ends with a proof (optimal, or infeasible), or at
its node limit without one (``search_limit``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.sizing.catalogue.coupled_rows import CoupledCheck
from isodesign.sizing.catalogue.search import TIE, SearchOutcome

FILTER_ROUNDS = 6
"""Most rounds of the part filter before the search (each shrinks the boxes of the next)."""


@dataclass(frozen=True)
class CoupledCandidates:
    """The parts one joint may use, sorted by objective (then catalogue order).

    Attributes:
        parts: Catalogue indices.
        objective, mass, inertia, torque, speed: (P,) objective value, mass [kg], reflected
            inertia [kg*m^2], torque bound [N*m] and speed limit [rad/s] of each.
    """

    parts: np.ndarray
    objective: FloatArray
    mass: FloatArray
    inertia: FloatArray
    torque: FloatArray
    speed: FloatArray

    def subset(self, keep: np.ndarray) -> CoupledCandidates:
        return CoupledCandidates(
            **{name: getattr(self, name)[keep] for name in self.__dataclass_fields__}
        )

    def undominated(self) -> CoupledCandidates:
        """Without the parts another part of the same inertia and mass dominates."""
        keep = np.ones(self.parts.size, bool)
        for i in range(self.parts.size):
            same = (self.inertia == self.inertia[i]) & (self.mass == self.mass[i])
            better = (
                same
                & (self.torque >= self.torque[i])
                & (self.speed >= self.speed[i])
                & (self.objective <= self.objective[i])
            )
            better[i] = False
            # of two equal parts, the first (in objective order) stays
            equal = (self.torque == self.torque[i]) & (self.speed == self.speed[i])
            equal &= self.objective == self.objective[i]
            better &= ~equal | (np.arange(self.parts.size) < i)
            keep[i] = not np.any(better & keep)
        return self.subset(keep)


def coupled_candidates(
    allowed: np.ndarray, objective: FloatArray, parts_table: dict[str, FloatArray]
) -> CoupledCandidates:
    """The candidates of one joint from catalogue indices ``allowed`` (sorted by objective)."""
    order = allowed[np.lexsort((allowed, objective[allowed]))]
    return CoupledCandidates(
        parts=order,
        objective=objective[order],
        **{name: values[order] for name, values in parts_table.items()},
    ).undominated()


@dataclass
class _Boxes:
    """Boxes of ``pi = [d, c]`` and strongest torques for partial selections."""

    joints: tuple[CoupledCandidates, ...]
    carries_masses: bool

    def ranges(self, chosen: dict[int, int]) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(P,) low, high and (n,) strongest torque with ``chosen`` (joint -> candidate row)."""
        lo_d, hi_d, lo_m, hi_m, top = [], [], [], [], []
        for j, c in enumerate(self.joints):
            pick = [chosen[j]] if j in chosen else slice(None)
            lo_d.append(np.min(c.inertia[pick]))
            hi_d.append(np.max(c.inertia[pick]))
            lo_m.append(np.min(c.mass[pick]))
            hi_m.append(np.max(c.mass[pick]))
            top.append(np.max(c.torque[pick]))
        carried = 1.0 if self.carries_masses else 0.0
        low = np.concatenate([lo_d, carried * np.array(lo_m[1:])])
        high = np.concatenate([hi_d, carried * np.array(hi_m[1:])])
        return low, high, np.array(top)

    def batch(self, choices: list[dict[int, int]]) -> tuple[FloatArray, FloatArray, FloatArray]:
        low, high, top = zip(*(self.ranges(c) for c in choices), strict=True)
        return np.array(low), np.array(high), np.array(top)


def filter_parts(
    joints: tuple[CoupledCandidates, ...], check: CoupledCheck, carries_masses: bool
) -> tuple[CoupledCandidates, ...]:
    """Remove every part refuted with the other joints free, until nothing changes."""
    for _ in range(FILTER_ROUNDS):
        boxes = _Boxes(joints, carries_masses)
        if any(c.parts.size == 0 for c in joints):
            return joints
        choices = [{j: row} for j, c in enumerate(joints) for row in range(c.parts.size)]
        possible = check.possible(*boxes.batch(choices))
        split = np.cumsum([c.parts.size for c in joints])[:-1]
        kept = np.split(possible, split)
        if all(k.all() for k in kept):
            return joints
        joints = tuple(c.subset(k) for c, k in zip(joints, kept, strict=True))
    return joints


class _Limit(Exception):
    pass


def select_coupled(
    joints: tuple[CoupledCandidates, ...],
    check: CoupledCheck,
    *,
    carries_masses: bool,
    max_nodes: int,
) -> tuple[SearchOutcome, tuple[CoupledCandidates, ...]]:
    """The selection of least total objective meeting every face at every configuration, and
    the candidates left by the part filter (see the module docstring)."""
    joints = filter_parts(joints, check, carries_masses)
    n = len(joints)
    boxes = _Boxes(joints, carries_masses)
    least = [float(c.objective[0]) if c.parts.size else math.inf for c in joints]
    rest = np.concatenate([np.cumsum(least[::-1])[::-1], [0.0]])  # rest[j]: joints j..n-1
    best: dict[str, object] = {"objective": math.inf, "rows": None}
    stats = {"nodes": 0, "checks": 0}

    def threshold() -> float:
        incumbent = float(best["objective"])  # type: ignore[arg-type]
        return incumbent - TIE * max(1.0, abs(incumbent)) if math.isfinite(incumbent) else math.inf

    def leaves(chosen: dict[int, int], rows: np.ndarray, spent: float) -> None:
        pis, torque, speed = [], [], []
        for row in rows:
            full = {**chosen, n - 1: int(row)}
            low, _, _ = boxes.ranges(full)
            pis.append(low)
            torque.append([joints[j].torque[full[j]] for j in range(n)])
            speed.append([joints[j].speed[full[j]] for j in range(n)])
        stats["checks"] += rows.size
        feasible, _ = check.exact(np.array(pis), np.array(torque), np.array(speed))
        if feasible.any():
            row = int(rows[np.argmax(feasible)])
            best["objective"] = spent + float(joints[n - 1].objective[row])
            best["rows"] = {**chosen, n - 1: row}

    def expand(j: int, chosen: dict[int, int], spent: float) -> None:
        stats["nodes"] += 1
        if stats["nodes"] > max_nodes:
            raise _Limit
        joint = joints[j]
        within = np.flatnonzero(spent + joint.objective + rest[j + 1] < threshold())
        if within.size == 0:
            return
        if j == n - 1:
            leaves(chosen, within, spent)
            return
        children = [{**chosen, j: int(row)} for row in within]
        stats["checks"] += within.size
        alive = within[check.possible(*boxes.batch(children))]
        for row in alive:
            value = spent + float(joint.objective[row])
            if value + rest[j + 1] >= threshold():
                break
            expand(j + 1, {**chosen, j: int(row)}, value)

    status = "optimal"
    if any(c.parts.size == 0 for c in joints):
        status = "infeasible"
    else:
        try:
            expand(0, {}, 0.0)
        except _Limit:
            status = "search_limit"
    rows = best["rows"]
    if status == "optimal" and rows is None:
        status = "infeasible"
    choice = None
    if status == "optimal":
        assert isinstance(rows, dict)
        choice = tuple(int(joints[j].parts[rows[j]]) for j in range(n))
    outcome = SearchOutcome(
        status=status,
        choice=choice,
        objective=float(best["objective"]) if status == "optimal" else math.nan,  # type: ignore[arg-type]
        nodes=stats["nodes"],
        part_checks=stats["checks"],
        dead_end=None,
    )
    return outcome, joints
