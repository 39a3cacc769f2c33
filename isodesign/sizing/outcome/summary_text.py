"""What a designer reads of a sizing: the sized table, or every reason there is none.

Used by the terminal summary of ``isodesign run`` and by report.md, from the result's table
(``sizing.csv``) and manifest (run.json's ``sizing``), so both say the same thing.
"""

from __future__ import annotations

from typing import Any

import numpy as np

SIZED_HEADER = (
    "joint",
    "bound [N*m]",
    "change",
    "driving config",
    "kappa(J) there",
    "x median",
    "at cap",
    "link mass [kg]",
    "carried [kg]",
)
CHANGE_RESOLUTION = 1e-3
"""Changes below this [%] print as 0 (solver round-off on a bound that did not move)."""


def _number(value: float) -> str:
    return "n/a" if not np.isfinite(value) else f"{value:.4g}"


def _change(before: float, after: float) -> str:
    if before <= 0 or not np.isfinite(after):
        return "n/a"
    change = 100.0 * (after / before - 1.0)
    return "0 %" if abs(change) < CHANGE_RESOLUTION else f"{change:+.3g} %"


def sized_rows(result: Any) -> list[tuple[str, ...]]:
    """One row of :data:`SIZED_HEADER` per joint of a found design (empty without one, and for a
    catalogue selection, whose bill of materials says the same per part)."""
    table = getattr(result, "table", None)
    if "bom" in getattr(result, "tables", {}):
        return []
    needed = {"torque_bound [N*m]", "nominal_torque_bound [N*m]", "at_cap", "driving_config"}
    if getattr(result, "robot", None) is None or table is None or not needed <= set(table):
        return []
    rows: list[tuple[str, ...]] = []
    for _, row in table.iterrows():
        before, after = float(row["nominal_torque_bound [N*m]"]), float(row["torque_bound [N*m]"])
        cap = row.get("cap [N*m]", np.nan)
        at_cap = f"yes ({_number(float(cap))})" if bool(row["at_cap"]) else "no"
        if not bool(row["at_cap"]) and bool(row.get("at_lower_bound", False)):
            at_cap = "no (at its floor)"
        rows.append(
            (
                str(int(row["joint"])),
                f"{_number(before)} -> {_number(after)}",
                _change(before, after),
                str(int(row["driving_config"])),
                _number(float(row.get("kappa_J_at_driving [-]", np.nan))),
                _number(float(row.get("driving_over_median [-]", np.nan))),
                at_cap,
                _number(float(row.get("link_mass [kg]", np.nan))),
                _number(float(row.get("carried_mass [kg]", np.nan))),
            )
        )
    return rows


def link_mass_note(result: Any) -> str:
    """``link masses: <the assumption>`` of a found design (empty when the method does not
    say)."""
    assumption = (getattr(result, "manifest", {}) or {}).get("link_masses")
    if getattr(result, "robot", None) is None or not assumption:
        return ""
    return f"link masses: {assumption}"


def headline(result: Any) -> str:
    """``sizing (convex, min_cost): optimal, re-verified at N configurations``."""
    manifest = getattr(result, "manifest", {}) or {}
    method = manifest.get("method", "?")
    objective = manifest.get("objective", "?")
    status = getattr(result, "status", manifest.get("status", "?"))
    text = f"sizing ({method}, {objective}): {status}"
    if manifest.get("verified"):
        text += f", re-verified at {manifest.get('configurations')} configurations"
    excluded = manifest.get("excluded")
    if isinstance(excluded, dict):
        text += (
            f"; {excluded['count']} configuration(s) with kappa(J) > "
            f"{excluded['kappa_J_above']:g} left out"
        )
    if manifest.get("scale") is not None:
        text += f"; requirement scale t = {float(manifest['scale']):.6g}"
    return text


def _robot_text(robot: dict[str, Any]) -> tuple[str, str]:
    tool = ", ".join(f"{float(x):g}" for x in robot.get("tool", []))
    return f"[{tool}] m", f"{float(robot.get('payload_kg', 0.0)):g} kg"


def sized_for(result: Any) -> str:
    """Which tool and payload the design serves: ``sized for the study's tool [..] m and payload
    [..] kg``, or ``sized for variants `a` (tool [..] m, payload [..] kg), ...``; empty when the
    manifest does not say."""
    covered = (getattr(result, "manifest", {}) or {}).get("sized_for")
    if not isinstance(covered, dict) or not covered.get("robots"):
        return ""
    if covered.get("variants") is None:
        tool, payload = _robot_text(covered["robots"][0])
        return f"sized for the study's tool {tool} and payload {payload}"
    parts = []
    for robot in covered["robots"]:
        tool, payload = _robot_text(robot)
        parts.append(f"`{robot['variant']}` (tool {tool}, payload {payload})")
    return "sized for variants " + ", ".join(parts)


def reasons(result: Any) -> list[str]:
    """Every reason a sizing found no design (empty when it found one)."""
    if getattr(result, "robot", None) is not None:
        return []
    manifest = getattr(result, "manifest", {}) or {}
    lines = [f"sizing found no design: status {getattr(result, 'status', '?')}"]
    message = manifest.get("message") or getattr(result, "message", "")
    if message:
        lines.append(f"  {message}")
    if manifest.get("proof"):
        lines.append(f"  proof: {manifest['proof']}")
    least, caps = manifest.get("least_bounds"), manifest.get("caps")
    if isinstance(least, list) and isinstance(caps, list):
        for joint, (need, cap) in enumerate(zip(least, caps, strict=True), 1):
            if cap is not None and need > cap and f"joint {joint} needs" not in message:
                lines.append(
                    f"  joint {joint} needs {need:.6g} N*m, above its cap of {cap:.6g} N*m"
                )
    for attempt in manifest.get("lp_attempts", []) or []:
        lines.append(
            f"  tried: LP on {attempt['rows']} rows -> Clarabel {attempt['clarabel_status']}"
        )
    warm = manifest.get("warm_start")
    if isinstance(warm, dict):
        lines.append(f"  convex warm start (robot's own motors and gears): {warm.get('status')}")
    if manifest.get("ipopt_status"):
        lines.append(
            f"  IPOPT: {manifest['ipopt_status']} after {manifest.get('rounds', '?')} round(s)"
        )
    if sized_for(result):
        lines.append(f"  {sized_for(result)}")
    return lines


def text_table(header: tuple[str, ...], rows: list[tuple[str, ...]]) -> list[str]:
    """Aligned plain-text lines."""
    widths = [max(len(r[i]) for r in (header, *rows)) for i in range(len(header))]
    return ["  ".join(cell.ljust(w) for cell, w in zip(r, widths, strict=True)).rstrip()
            for r in (header, *rows)]  # fmt: skip


def terminal_lines(result: Any) -> list[str]:
    """The terminal summary of a found design: headline, sized table, warnings."""
    if getattr(result, "robot", None) is None:
        return []
    rows = sized_rows(result)
    lines = [headline(result), *([f"  {sized_for(result)}"] if sized_for(result) else [])]
    if rows:
        lines += ["  " + line for line in text_table(SIZED_HEADER, rows)]
    if link_mass_note(result):
        lines.append(f"  {link_mass_note(result)}")
    lines += [f"warning: {w}" for w in getattr(result, "warnings", ())]
    return lines


def markdown_lines(result: Any) -> list[str]:
    """The report's sizing section body (status, sized table or reasons, warnings)."""
    lines = [headline(result) + ".", ""]
    if getattr(result, "robot", None) is not None and sized_for(result):
        lines += [f"The design is {sized_for(result)}.", ""]
    rows = sized_rows(result)
    if rows:
        lines += [
            "| " + " | ".join(SIZED_HEADER) + " |",
            "|" + "---|" * len(SIZED_HEADER),
            *("| " + " | ".join(row) + " |" for row in rows),
        ]
        if link_mass_note(result):
            lines += ["", link_mass_note(result)[0].upper() + link_mass_note(result)[1:] + "."]
    elif getattr(result, "robot", None) is None:
        lines += ["```", *reasons(result), "```"]
    for warning in getattr(result, "warnings", ()):
        lines += ["", f"**Warning:** {warning}"]
    return lines
