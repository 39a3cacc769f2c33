"""Why a catalogue cannot meet the requirements: at the search's dead end, the eligible
allowed part closest to meeting every check, and the check it fails by most."""

from __future__ import annotations

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.dynamics.spectra import eigenvalue_range
from isodesign.sizing.catalogue.cycle_rows import CycleRows
from isodesign.sizing.catalogue.joint_requirements import JointRows
from isodesign.sizing.catalogue.parts import Part
from isodesign.sizing.catalogue.ratings import DATASHEET_RATINGS, RatingUse
from isodesign.sizing.catalogue.search import SearchOutcome
from isodesign.sizing.outcome.shortfall import RequirementTerms, face_terms

LOAD_CHECKS = (
    ("peak", "peak |tau|", "repeated peak"),
    ("rms", "RMS torque", "rated torque"),
    ("average", "cubic-mean torque", "average-torque limit"),
)
"""Per cycle: the load of :class:`~isodesign.sizing.catalogue.cycle_rows.CycleLoads`, its name
and the rating it is met with."""


def infeasible_message(
    outcome: SearchOutcome,
    rows: tuple[JointRows, ...],
    speeds: FloatArray,
    allowed: list[np.ndarray],
    parts: tuple[Part, ...],
    carries_masses: bool,
    config_ids: np.ndarray,
    ratings: RatingUse = DATASHEET_RATINGS,
    cycles: tuple[tuple[CycleRows, ...], ...] | None = None,
    fastest: np.ndarray | None = None,
) -> tuple[int, int | None, str]:
    """(0-based joint, configuration, message) of a proved-infeasible search: at the dead end,
    the eligible allowed part whose worst check fails by least, and that check (``fastest``:
    per joint, the configuration row where the operational speed asks the most joint speed)."""
    assert outcome.dead_end is not None
    joint, beyond = outcome.dead_end
    context = ""
    if beyond and carries_masses:
        context = f" with {', '.join(f'{m:g}' for m in beyond)} kg carried beyond it"
    message = (
        f"no combination of the allowed parts meets the requirements: joint {joint + 1}"
        f"{context} fails with every part; "
    )
    allowed_parts = [parts[i] for i in allowed[joint]]
    candidates = [p for p in allowed_parts if ratings.lacking(p) is None]
    if not candidates:
        lacking = ", ".join(f"{p.name} ({ratings.lacking(p)})" for p in allowed_parts)
        return joint, None, message + f"no allowed part has the ratings needed: {lacking}"
    row = rows[joint]
    carried = np.array(beyond, dtype=float) if row.carried else np.zeros(0)
    if carried.size != row.carried:
        carried = np.zeros(row.carried)
    along = () if cycles is None else cycles[joint]
    fast = None if fastest is None or fastest[joint] < 0 else int(fastest[joint])
    shortfalls = _shortfalls(row, along, candidates, carried, (speeds[joint], fast), ratings)
    best = int(np.argmin(np.max(np.stack([s[0] for s in shortfalls.values()]), axis=0)))
    check = max(shortfalls, key=lambda name: shortfalls[name][0][best])
    short, config, text = shortfalls[check]
    worst = float(short[best])
    config_id = None if config is None else int(config_ids[config[best]])
    where = "" if config_id is None else f" at configuration {config_id}"
    said = text[best].replace("{where}", where)
    message += f"the closest, {candidates[best].name}, {said}"
    if worst > 0:
        message += f" (short by {100 * worst:.1f} %)"
    return joint, config_id, message


def _shortfalls(
    row: JointRows, cycles: tuple[CycleRows, ...], candidates: list[Part], carried: FloatArray,
    asked: tuple[float, int | None], ratings: RatingUse,
) -> dict[str, tuple[FloatArray, np.ndarray | None, list[str]]]:  # fmt: skip
    """Per check: each candidate's ``need / rating - 1``, the configuration row that sets it
    (None for a cycle) and what the message says; ``asked``: the operational speed's joint
    speed and the row that asks it."""
    speed, fast = asked
    inertia = np.array([p.reflected_inertia for p in candidates])
    bounds = ratings.bounds(candidates)
    required = row.required(inertia, carried)  # (P, N)
    gravity = np.abs(row.static_terms(inertia[:1], carried)[1])  # (N,), the same for every part
    limit = np.array([p.speed_limit for p in candidates])
    need, worst = np.max(required, axis=1), np.argmax(required, axis=1)
    terms = [part_terms(row, inertia[k], carried, int(worst[k])).text() for k in range(need.size)]
    result = {
        "peak": (
            need / bounds.peak - 1.0,
            worst,
            [f"needs {a:.4g} N*m{{where}}, {t}, and its repeated peak gives {b:.4g} N*m"
             for a, t, b in zip(need, terms, bounds.peak, strict=True)],
        ),
        "speed": (
            speed / limit - 1.0,
            None if fast is None else np.full(len(candidates), fast),
            [f"reaches {b:.4g} rad/s but the operational speed needs {speed:.4g} rad/s"
             "{where}, driven by speed" for b in limit],
        ),
    }  # fmt: skip
    if ratings.holding:
        held = float(np.max(gravity))
        result["holding"] = (
            held / bounds.rated - 1.0,
            np.full(len(candidates), int(np.argmax(gravity))),
            [f"holds {held:.4g} N*m against gravity{{where}} and its rated torque gives {b:.4g} N*m"
             for b in bounds.rated],
        )  # fmt: skip
    for cycle in cycles:
        loads = cycle.loads(inertia, carried)
        for key, load, rating in LOAD_CHECKS:
            value, allowed = getattr(loads, key), getattr(bounds, key if key != "rms" else "rated")
            result[f"{cycle.cycle}:{key}"] = (
                value / allowed - 1.0,
                None,
                [f"has a {load} of {a:.4g} N*m over cycle {cycle.cycle!r} and its {rating} "
                 f"gives {b:.4g} N*m" for a, b in zip(value, allowed, strict=True)],
            )  # fmt: skip
    return result


def part_terms(
    row: JointRows, inertia: float, carried: FloatArray, config: int
) -> RequirementTerms:
    """The acceleration, speed and gravity torques of ``row``'s requirement at row ``config``
    with a drive of reflected ``inertia`` [kg*m^2] and the ``carried`` masses beyond it."""
    acceleration, gravity = row.static_terms(np.array([inertia]), carried)
    e2 = row.levels.e2
    lowest, highest = eigenvalue_range(row.forms(np.array([inertia]), carried, np.array([config])))
    return face_terms(
        float(acceleration[0, config]),
        e2 * max(float(highest[0]), 0.0),
        e2 * max(-float(lowest[0]), 0.0),
        float(gravity[config]),
    )
