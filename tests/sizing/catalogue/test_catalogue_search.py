"""The branch and bound alone against brute force, with feasibility oracles that depend on the
carried masses in arbitrary (non-monotone) ways: the search's bounds, equal-mass dominance and
repeated-state pruning must never lose the optimum, and infeasibility is only claimed when no
combination is feasible."""

from __future__ import annotations

import hashlib
import itertools

import numpy as np
import pytest

from isodesign.sizing.catalogue.search import JointCandidates, select


class Oracle:
    """Feasibility of (joint, candidate position) given the masses beyond it: a seeded verdict
    with probability ``share``, a pure function of its arguments."""

    def __init__(self, joint: int, seed: int, share: float):
        self.joint, self.seed, self.share = joint, seed, share
        self.exact_eigenvalues = 0

    def verdict(self, part: int, carried: tuple[float, ...]) -> bool:
        text = f"{self.seed}:{self.joint}:{part}:{carried}".encode()
        value = int.from_bytes(hashlib.sha256(text).digest()[:8], "big") / 2**64
        return value < self.share

    def feasible(self, parts: np.ndarray, carried: np.ndarray) -> np.ndarray:
        beyond = tuple(float(c) for c in carried)
        return np.array([self.verdict(int(p), beyond) for p in parts], dtype=bool)


def problem(seed: int, joints: int, parts: int, share: float, mass_levels: int):
    rng = np.random.default_rng(seed)
    candidates = []
    for j in range(joints):
        mass = rng.integers(1, mass_levels + 1, size=parts).astype(float)  # repeated masses
        objective = mass + rng.choice([0.0, 0.5], size=parts)  # ties and near-ties
        order = np.lexsort((np.arange(parts), objective))
        candidates.append(
            JointCandidates(
                parts=np.arange(parts)[order],
                objective=objective[order],
                mass=mass[order],
                check=Oracle(j, seed, share),
            )
        )
    return tuple(candidates)


def brute_force(candidates, carries: bool) -> float:
    n = len(candidates)
    best = np.inf
    for picks in itertools.product(*(range(c.parts.size) for c in candidates)):
        masses = [float(c.mass[k]) for c, k in zip(candidates, picks, strict=True)]
        ok = True
        for j, (c, k) in enumerate(zip(candidates, picks, strict=True)):
            beyond = tuple(masses[j + 1 :]) if carries else (0.0,) * (n - 1 - j)
            if not c.check.verdict(k, beyond):
                ok = False
                break
        if ok:
            best = min(
                best, sum(float(c.objective[k]) for c, k in zip(candidates, picks, strict=True))
            )
    return best


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("carries", [True, False])
def test_search_equals_brute_force(seed, carries):
    candidates = problem(seed, joints=5, parts=5, share=0.55, mass_levels=3)
    outcome = select(candidates, carries_masses=carries, max_nodes=10**7)
    best = brute_force(candidates, carries)
    if np.isinf(best):
        assert outcome.status == "infeasible" and outcome.dead_end is not None
        return
    assert outcome.status == "optimal"
    assert outcome.objective == pytest.approx(best, abs=1e-12)
    # the returned choice is itself feasible with its own masses
    index = [list(c.parts).index(p) for c, p in zip(candidates, outcome.choice, strict=True)]
    masses = [float(c.mass[k]) for c, k in zip(candidates, index, strict=True)]
    for j, (c, k) in enumerate(zip(candidates, index, strict=True)):
        beyond = tuple(masses[j + 1 :]) if carries else (0.0,) * (len(candidates) - 1 - j)
        assert c.check.verdict(k, beyond)


def test_search_backtracks_on_hard_instances():
    expanded = [
        select(problem(seed, 5, 5, 0.35, 4), carries_masses=True, max_nodes=10**7).nodes
        for seed in range(20)
    ]
    assert max(expanded) > 3 * 5  # beyond a straight dive of 5 joints: real backtracking


def test_node_limit_stops_without_an_infeasible_claim():
    outcome = select(problem(3, 5, 5, 0.35, 4), carries_masses=True, max_nodes=3)
    assert outcome.status == "search_limit" and outcome.choice is None
    assert outcome.dead_end is None
