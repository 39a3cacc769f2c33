"""Exact selection: depth-first branch and bound from the tip to the base.

Joint i's requirement depends on its own part and on the *masses* of the parts beyond it,
never on the parts before it. The search therefore chooses joint n first, then n-1, ..., and
decides each joint's feasibility exactly as soon as its part is chosen. It is exact because it
only discards what provably cannot lead to a better feasible selection:

* **infeasible parts** — a part that fails a requirement at some configuration, with the
  masses beyond it fixed (:meth:`JointCheck.feasible`, exact), or with any masses in their box
  (:meth:`JointCheck.possible`, a necessary condition, applied before the search);
* **bounds** — a partial selection whose objective plus, for every joint not yet chosen, the
  least objective of its candidate parts is no better than the best selection found;
* **equal masses** — the joints before i see a part at joint i only through its mass, so of
  the feasible parts of one mass only the one of least objective needs exploring;
* **repeated states** — two partial selections with the same masses beyond joint i pose the
  same remaining problem; the second is explored only if its objective so far is lower.

The search ends with a proof: optimal, or infeasible with the deepest joint at which every
part failed (the dead end). A node limit stops it without proof (status ``search_limit``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.sizing.catalogue.feasibility import JointCheck

TIE = 1e-12
"""Relative tolerance under which an objective counts as no better than the incumbent."""


@dataclass(frozen=True)
class JointCandidates:
    """The parts one joint may use, sorted by objective.

    Attributes:
        parts: Catalogue indices of the candidates.
        objective: (P,) their objective values (mass [kg] or cost), ascending.
        mass: (P,) their masses [kg].
        check: Their feasibility test.
    """

    parts: np.ndarray
    objective: FloatArray
    mass: FloatArray
    check: JointCheck


@dataclass(frozen=True)
class SearchOutcome:
    """What the search proved.

    Attributes:
        status: ``optimal``, ``infeasible`` or ``search_limit``.
        choice: Catalogue index of the part of each joint (None without a selection).
        objective: The optimal objective (NaN without a selection).
        nodes: Partial selections expanded.
        part_checks: Candidate parts checked for feasibility.
        dead_end: ``(joint, carried)`` — the 0-based joint nearest the base at which every
            candidate failed, and the masses beyond it then [kg] (None unless infeasible).
    """

    status: str
    choice: tuple[int, ...] | None
    objective: float
    nodes: int
    part_checks: int
    dead_end: tuple[int, tuple[float, ...]] | None


class _Limit(Exception):
    pass


def select(
    candidates: tuple[JointCandidates, ...], *, carries_masses: bool, max_nodes: int
) -> SearchOutcome:
    """The selection of least total objective meeting every joint's requirement.

    Args:
        candidates: Per joint (base to tip), its candidate parts.
        carries_masses: The drives' masses load the links (else the rows ignore them).
        max_nodes: Expansions after which the search stops without proof.
    """
    n = len(candidates)
    least = [float(c.objective[0]) if c.parts.size else math.inf for c in candidates]
    # rest[j]: the least objective joints 0..j-1 can add
    rest = np.concatenate([[0.0], np.cumsum(least)])
    best: dict[str, Any] = {"objective": math.inf, "choice": None}
    seen: dict[tuple[int, tuple[float, ...]], float] = {}
    stats = {"nodes": 0, "checks": 0}
    dead: list[tuple[int, tuple[float, ...]]] = []
    chosen = [0] * n

    def expand(j: int, beyond: tuple[float, ...], spent: float) -> None:
        if j < 0:
            if spent < best["objective"]:
                best["objective"], best["choice"] = spent, tuple(chosen)
            return
        key = (j, beyond if carries_masses else ())
        if seen.get(key, math.inf) <= spent:
            return
        seen[key] = spent
        stats["nodes"] += 1
        if stats["nodes"] > max_nodes:
            raise _Limit
        joint = candidates[j]
        incumbent = float(best["objective"])
        threshold = incumbent - TIE * max(1.0, abs(incumbent))
        within = int(np.searchsorted(spent + joint.objective + rest[j], threshold, side="left"))
        if within == 0:
            return
        order = np.arange(within)
        carried = np.array(beyond if carries_masses else [0.0] * (n - 1 - j), dtype=float)
        stats["checks"] += within
        feasible = order[joint.check.feasible(order, carried)]
        if feasible.size == 0:
            if within == joint.parts.size and (not dead or j < dead[0][0]):
                dead[:] = [(j, beyond)]
            return
        tried: set[float] = set()
        for index in feasible:
            mass = float(joint.mass[index])
            if mass in tried:
                continue
            tried.add(mass)
            value = spent + float(joint.objective[index])
            if value + rest[j] >= best["objective"] - TIE * max(1.0, abs(best["objective"])):
                break
            chosen[j] = int(joint.parts[index])
            expand(j - 1, (mass, *beyond), value)

    status = "optimal"
    if any(c.parts.size == 0 for c in candidates):
        empty = max(j for j, c in enumerate(candidates) if c.parts.size == 0)
        lightest = tuple(float(np.min(c.mass)) if c.parts.size else 0.0 for c in candidates)
        dead.append((empty, lightest[empty + 1 :]))
    else:
        try:
            expand(n - 1, (), 0.0)
        except _Limit:
            status = "search_limit"
    if status == "optimal" and best["choice"] is None:
        status = "infeasible"
    return SearchOutcome(
        status=status,
        choice=best["choice"] if status == "optimal" else None,  # type: ignore[arg-type]
        objective=float(best["objective"]) if status == "optimal" else math.nan,
        nodes=stats["nodes"],
        part_checks=stats["checks"],
        dead_end=dead[0] if status == "infeasible" and dead else None,
    )
