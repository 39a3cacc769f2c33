"""``isodesign analyse ROBOT --q ...``: the isotropic characteristics of one configuration.

Prints a readable summary, or with ``--json`` one JSON object (SI units, joints from 1, null
for values that do not exist, e.g. at a singular configuration).
"""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Sequence
from typing import Annotated

import numpy as np
import typer

from isodesign.analysis.configuration import ConfigurationAnalysis, analyse_configuration
from isodesign.analysis.status import Status
from isodesign.cli.notices import warning_line
from isodesign.description.robot import RobotDescription
from isodesign.description.task import parse_task
from isodesign.description.units import check_lengths, degrees_hint
from isodesign.errors import ConfigError
from isodesign.study.blocks import LIMIT_TOLERANCE

OPTION_KEYS = ("weights", "scale", "payload")
"""Keys of analysis errors that come from an option of the same name."""


def parse_values(text: str, option: str, count: int | None = None) -> np.ndarray:
    """Comma- (or space-) separated numbers of a command-line option.

    Raises:
        ConfigError: An entry is not a finite number, or their count is not ``count``.
    """
    parts = [part for part in text.replace(",", " ").split() if part]
    try:
        values = np.array([float(part) for part in parts])
    except ValueError:
        raise ConfigError(f"{option} must be comma-separated numbers, got {text!r}") from None
    if not np.all(np.isfinite(values)):
        raise ConfigError(f"{option} values must be finite, got {text!r}")
    if count is not None and values.size != count:
        raise ConfigError(f"{option} needs {count} values, got {values.size} ({text!r})")
    return values


def _load(robot: str, tool: str | None, task: str | None) -> tuple[RobotDescription, list[str]]:
    """The robot and its loader warnings (shown only after a successful analysis, so that bad
    input stays a one-line error)."""
    from isodesign.description import load_robot

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        tool_point = None if tool is None else parse_values(tool, "--tool", 3)
        if tool_point is not None:
            check_lengths(None, "--tool", tool_point.tolist())
        try:
            description = load_robot(
                robot,
                tool=tool_point,
                task=None if task is None else parse_task(task, key="--task"),
            )
        except ConfigError as error:
            if error.file is None and error.key == "task":
                raise ConfigError(error.detail, key="--task") from None
            raise
    return description, [warning_line(warning) for warning in caught]


def _number(value: float, unit: str = "") -> str:
    if math.isnan(value):
        return "-"
    return f"{value:.4g}{' ' + unit if unit else ''}"


def joints_outside_limits(robot: RobotDescription, q: np.ndarray) -> list[int]:
    """Joints (from 1) whose value [rad] lies outside the limits stated in the robot file."""
    return [
        i
        for i, (joint, value) in enumerate(zip(robot.joints, q, strict=True), start=1)
        if joint.limits is not None
        and not joint.limits[0] - LIMIT_TOLERANCE <= value <= joint.limits[1] + LIMIT_TOLERANCE
    ]


def _wrench_lines(analysis: ConfigurationAnalysis) -> list[str]:
    """The force and moment held at rest with their limiting actuators (statics: shown at a
    singular configuration too; a part the task lacks is left out)."""
    rows = (
        ("f (isotropic force held)", analysis.f_iso, "N", analysis.f_limit_joint),
        ("m (isotropic moment held)", analysis.m_iso, "N*m", analysis.m_limit_joint),
    )
    return [
        f"  {name:<28}{_number(value, unit):<18}" + (f"limited by joint {joint}" if joint else "")
        for name, value, unit, joint in rows
        if not math.isnan(value)
    ]


def status_text(analysis: ConfigurationAnalysis, outside: Sequence[int]) -> str:
    """The status ``isodesign run`` gives the configuration: ``out_of_limits`` before any other
    (the analysis here still computes the values)."""
    if not outside:
        return str(analysis.status)
    joints = ", ".join(str(j) for j in outside)
    plural = "s" if len(outside) > 1 else ""
    return f"{Status.OUT_OF_LIMITS} (joint{plural} {joints} outside the limits; values computed)"


def summary(analysis: ConfigurationAnalysis, outside: Sequence[int] = ()) -> str:
    """The readable report of one analysis (``outside``: joints beyond their limits)."""
    q = ", ".join(f"{v:.4g}" for v in analysis.q)
    sliding = [str(i) for i, p in enumerate(analysis.robot.prismatic, start=1) if p]
    unit = f"rad (joint {', '.join(sliding)} in m)" if sliding else "rad"
    status = status_text(analysis, outside)
    lines = [f"{analysis.robot.name} at q = [{q}] {unit}: status {status}"]
    if analysis.status == "singular":
        lines.append(
            f"  kinematically singular (sigma_min/sigma_max of J = {analysis.jacobian_conditioning:.3g})"
        )
        return "\n".join(lines + _wrench_lines(analysis))
    face = analysis.surface.e_limit_face
    rows = [
        ("a (isotropic linear acc.)", _number(analysis.a_iso, "m/s^2"), analysis.a_limit_joint, ""),
        (
            "b (isotropic angular acc.)",
            _number(analysis.b_iso, "rad/s^2"),
            analysis.b_limit_joint,
            "",
        ),
        ("e_max (sustainable speed)", _number(analysis.e_max), analysis.e_limit_joint, face),
    ]
    for name, value, joint, side in rows:
        # a redundant arm's face saturates several actuators, on no one side of them
        which, side = (
            (f"joints {joint}", "") if isinstance(joint, str) else (f"joint {joint}", side)
        )
        limit = f"limited by {which}" + (f" ({side} bound)" if side else "") if joint else ""
        lines.append(f"  {name:<28}{value:<18}{limit}")
    lines += _wrench_lines(analysis)
    lines.append(
        f"  kappa(E_v) = {_number(analysis.kappa_Ev)}   kappa(E_w) = {_number(analysis.kappa_Ew)}"
    )
    if analysis.ab_curve.vertices:
        lines.append("  a-b curve (b [rad/s^2], a [m/s^2], limiting joint of the next piece):")
        lines += [
            f"    {v.b:10.4g} {v.a:10.4g}   {v.limit_joint}" for v in analysis.ab_curve.vertices
        ]
    if analysis.polytope is not None and analysis.yoshikawa is not None:
        lines.append(
            f"  checks: a by Clarabel = {analysis.polytope.a_iso:.6g} m/s^2; Yoshikawa smallest "
            f"semi-axis (linear, with gravity) = {analysis.yoshikawa.linear_gravity:.4g} m/s^2"
        )
    return "\n".join(lines)


def analyse(
    robot: Annotated[str, typer.Argument(help="Robot file (YAML) or built-in name, e.g. puma560.")],
    q: Annotated[
        str, typer.Option("--q", help="Joint values 'q1,...,qn' [rad], e.g. --q=-0.5,1.2,...")
    ],
    deg: Annotated[
        bool, typer.Option("--deg", help="Read --q in degrees (prismatic joints stay in metres).")
    ] = False,
    tool: Annotated[
        str | None,
        typer.Option("--tool", help="Operational point 'x,y,z' [m] in the last link frame."),
    ] = None,
    scale: Annotated[
        str | None,
        typer.Option("--scale", help="Torque-bound factors 's1,...,sn', joint by joint."),
    ] = None,
    weights: Annotated[
        str | None, typer.Option("--weights", help="Velocity weights 'w1,...,w6' over [v; w].")
    ] = None,
    payload: Annotated[
        float | None, typer.Option("--payload", help="Point-mass payload at the tool [kg].")
    ] = None,
    task: Annotated[
        str | None,
        typer.Option(
            "--task",
            help="Twist components analysed, e.g. 'vx,vy,vz' (default: the robot file's task).",
        ),
    ] = None,
    json_: Annotated[bool, typer.Option("--json", help="Print one JSON object.")] = False,
) -> None:
    """Isotropic accelerations, sustainable speed and a-b curve at one configuration."""
    description, loader_warnings = _load(robot, tool, task)
    n = description.dof
    config = parse_values(q, "--q", n)
    if deg:
        config = description.from_degrees(config)
    try:
        analysis = analyse_configuration(
            description,
            config,
            weights=None if weights is None else parse_values(weights, "--weights", 6),
            scale=None if scale is None else parse_values(scale, "--scale", n),
            payload=payload,
        )
    except ConfigError as error:
        if error.file is None and error.key in OPTION_KEYS:  # name the option the user typed
            raise ConfigError(error.detail, key=f"--{error.key}") from None
        raise
    outside = joints_outside_limits(description, config)
    hint = None if deg else degrees_hint(description, config, "pass --deg")
    if hint is not None:  # first, so it is read before the numbers
        typer.echo(f"warning: --q: {hint}", err=True)
    if json_:
        status = Status.OUT_OF_LIMITS.value if outside else analysis.status
        typer.echo(
            json.dumps({**analysis.to_dict(), "status": status, "joints_outside_limits": outside})
        )
    else:
        typer.echo(summary(analysis, outside))
    if outside:
        joints = ", ".join(str(j) for j in outside)
        typer.echo(f"warning: joint(s) {joints} outside the robot file's limits", err=True)
    for line in loader_warnings:
        typer.echo(line, err=True)
    for message in analysis.check_warnings:
        typer.echo(f"warning: {message}", err=True)
