"""The study-file schema: pydantic models that forbid unknown keys.

A study file says which robot to analyse (with optional overrides), which torque-bound
variants to compare, which configurations to sweep, what to compute, what to require and
where to write. :func:`parse_study_data` turns the YAML mapping into a frozen
:class:`StudyFile` or raises :class:`~isodesign.errors.ConfigError` whose message reads
``FILE: key.path: what is wrong``.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Tag,
    ValidationError,
    field_validator,
    model_validator,
)

from isodesign.description.robot_file_schema import (
    INERTIA_EIGENVALUE_TOLERANCE,
    INERTIA_SYMMETRY_TOLERANCE,
)
from isodesign.errors import ConfigError
from isodesign.schema_errors import MAPPING_ERROR_TYPES, expected_mapping, is_model_name
from isodesign.sizing.sizing_block import SizingSpec
from isodesign.workspace.spec import WorkspaceConfigurations

METRICS = ("a_iso", "b_iso", "e_max", "kappa_Ev", "kappa_Ew", "f_iso", "m_iso", "max_payload")
"""Per-configuration quantities a requirement can bound."""

MAGNITUDES = ("f_iso", "m_iso", "max_payload")
"""Metrics that are magnitudes (a force, a moment, a mass): their bounds must be >= 0."""

ANALYSES = ("isotropy", "ab_curve", "wrench_curve", "max_payload")
"""Tables a study can ask for; ``isotropy`` is always computed (requirements use it), with
the wrench capability; ``wrench_curve`` writes wrench_curve.csv, ``max_payload`` adds the
largest payload to isotropy.csv."""

CONFIGURATION_KINDS = ("list", "grid", "random", "workspace")
"""The ``kind`` of a ``configurations`` block."""

DEFAULT_SAMPLE_PERIOD = 0.001
"""Sample period [s] of a generated duty cycle unless ``sample_period`` says otherwise."""

DEFAULT_MAX_POINTS = 100_000_000
"""Sweeps larger than this need ``allow_large: true`` (a confirmation, not a limit)."""

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]*$")
_FLOAT_FORMAT = re.compile(r"^%[-+ #0]*\d*(\.\d+)?[eEfFgG]$")
"""One printf float conversion and nothing else (``%d`` would silently truncate the values)."""

BOOLEAN_KEYS = frozenset(
    {"allow_large", "plots", "scaling", "motors_in_links", "holding", "closed"}
)
"""The only keys whose value may be true/false; anywhere else a boolean is an error (YAML
reads yes/no/on/off as booleans, and pydantic would take them as 1 and 0)."""


class _Strict(BaseModel):
    # NaN and infinity (YAML .nan, .inf) are never meaningful in a study: reject them here
    model_config = ConfigDict(extra="forbid", frozen=True, strict=False, allow_inf_nan=False)


class GridAxis(_Strict):
    """One swept joint of a grid: ``num`` evenly spaced values from ``start`` to ``stop``.

    Args:
        start: First value [deg or rad, the study's ``units``].
        stop: Last value (included) [deg or rad].
        num: Number of values, >= 1 (1 gives ``start`` only).
    """

    start: float
    stop: float
    num: Annotated[int, Field(ge=1)]


GridJoint = Annotated[
    Annotated[GridAxis, Tag("axis")] | Annotated[float, Tag("value")],
    Discriminator(lambda v: "axis" if isinstance(v, dict | GridAxis) else "value"),
]
"""A grid joint: a fixed value or a :class:`GridAxis`."""


class ListConfigurations(_Strict):
    """Explicit configurations, one list of n joint values each."""

    kind: Literal["list"]
    units: Literal["deg", "rad"] = "rad"
    values: Annotated[list[list[float]], Field(min_length=1)]


class GridConfigurations(_Strict):
    """The Cartesian product of per-joint values, ``q1`` varying slowest.

    Every joint ``q1`` ... ``qn`` is given either as a fixed value or as a :class:`GridAxis`.
    """

    kind: Literal["grid"]
    units: Literal["deg", "rad"] = "rad"
    joints: dict[str, GridJoint]
    allow_large: bool = False


class RandomConfigurations(_Strict):
    """``count`` configurations drawn uniformly within the joint limits, seeded."""

    kind: Literal["random"]
    count: Annotated[int, Field(ge=1)]
    seed: Annotated[int, Field(ge=0)]
    allow_large: bool = False


Configurations = Annotated[
    ListConfigurations | GridConfigurations | RandomConfigurations | WorkspaceConfigurations,
    Field(discriminator="kind"),
]


class PayloadSpec(_Strict):
    """A payload at the tool point: ``mass`` [kg] and optional ``inertia`` [kg*m^2].

    ``inertia`` is about the payload's centre of mass in the last link frame, as a 3x3 list
    or the diagonal ``[Ixx, Iyy, Izz]``; zero (a point mass) when absent.
    """

    mass: Annotated[float, Field(ge=0)]
    inertia: list[list[float]] | list[float] | None = None

    @field_validator("inertia")
    @classmethod
    def _shape(cls, value: Any) -> Any:
        if value is None:
            return value
        if all(isinstance(v, list) for v in value):
            if len(value) != 3 or any(len(row) != 3 for row in value):
                raise ValueError("must be a 3x3 list or the diagonal [Ixx, Iyy, Izz]")
        elif len(value) != 3:
            raise ValueError("must be a 3x3 list or the diagonal [Ixx, Iyy, Izz]")
        matrix = np.array(value, dtype=float)
        matrix = np.diag(matrix) if matrix.ndim == 1 else matrix
        scale = max(float(np.abs(matrix).max()), np.finfo(float).tiny)
        if np.abs(matrix - matrix.T).max() > INERTIA_SYMMETRY_TOLERANCE * scale:
            raise ValueError(f"inertia matrix is not symmetric: {matrix.tolist()}")
        if np.linalg.eigvalsh(matrix).min() < -INERTIA_EIGENVALUE_TOLERANCE * scale:
            raise ValueError("inertia matrix must be positive semi-definite")
        return value


class VariantSpec(_Strict):
    """A named design case: torque-bound scale factors and, optionally, its own operational
    point and payload (so one study can compare the wrist point with a tool point, or payloads).

    Args:
        scale: Torque-bound scale factors per joint (default all 1).
        tool: Operational point [m] in the last link frame (default the study's).
        payload: Payload at the tool point (default the study's).
        task: Twist components analysed, e.g. ``[vx, vy, vz]`` (default the study's).
    """

    scale: list[float] | None = None
    tool: Annotated[list[float], Field(min_length=3, max_length=3)] | None = None
    payload: PayloadSpec | None = None
    task: Any = None  # checked by parse_task, which names the components


VariantEntry = Annotated[
    Annotated[list[float], Tag("scale_factors")] | Annotated[VariantSpec, Tag("design_case")],
    Discriminator(
        lambda v: "design_case" if isinstance(v, dict | VariantSpec) else "scale_factors"
    ),
]
"""A variant: a list of scale factors, or a :class:`VariantSpec` mapping."""


class WaypointSpec(_Strict):
    """A rest configuration of a generated duty cycle.

    Args:
        q: Joint values [deg or rad, the cycle's ``units``; m if prismatic].
        dwell: Time at rest there before the next move [s].
        payload: Payload mass held from here on [kg]; default the previous waypoint's (0 first).
    """

    q: Annotated[list[float], Field(min_length=1)]
    dwell: Annotated[float, Field(ge=0)] = 0.0
    payload: Annotated[float, Field(ge=0)] | None = None


class MotionLimitsSpec(_Strict):
    """Per-joint limits of a generated cycle's moves, in the cycle's ``units`` per second,
    per second squared and per second cubed (m/s ... if prismatic)."""

    velocity: list[Annotated[float, Field(gt=0)]]
    acceleration: list[Annotated[float, Field(gt=0)]]
    jerk: list[Annotated[float, Field(gt=0)]]


class GeneratedCycleSpec(_Strict):
    """A duty cycle of rest-to-rest, time-optimal, jerk-limited moves through waypoints.

    Args:
        units: ``deg`` or ``rad`` for the joint values and limits of revolute joints.
        waypoints: At least two rest configurations, visited in order.
        limits: Per-joint velocity, acceleration and jerk limits.
        sample_period: Time between samples [s].
        closed: Move back to the first waypoint at the end (the cycle repeats).
    """

    units: Literal["deg", "rad"] = "rad"
    waypoints: Annotated[list[WaypointSpec], Field(min_length=2)]
    limits: MotionLimitsSpec
    sample_period: Annotated[float, Field(gt=0)] = DEFAULT_SAMPLE_PERIOD
    closed: bool = True


class LoggedCycleSpec(_Strict):
    """A duty cycle logged to CSV: ``t [s]``, ``q1 [rad]`` .. (optional ``qd``, ``qdd`` and
    ``payload [kg]`` columns); ``file`` is relative to the study file."""

    file: str


DutyCycleSpec = Annotated[
    Annotated[LoggedCycleSpec, Tag("logged")] | Annotated[GeneratedCycleSpec, Tag("generated")],
    Discriminator(
        lambda v: (
            "logged"
            if isinstance(v, LoggedCycleSpec) or (isinstance(v, dict) and "file" in v)
            else "generated"
        )
    ),
]
"""A duty cycle: logged (a ``file`` key) or generated (waypoints and limits)."""


class Bound(_Strict):
    """A requirement on one quantity: ``min`` and/or ``max`` at every configuration."""

    min: float | None = None
    max: float | None = None

    @model_validator(mode="after")
    def _one_given(self) -> Bound:
        if self.min is None and self.max is None:
            raise ValueError("give min, max or both")
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"min ({self.min}) is above max ({self.max})")
        return self


class Levels(_Strict):
    """Levels demanded at the same time, each 0 (not asked) by default: the names of the
    sizing block's requirements, with the force and moment the operational point applies.

    Args:
        a_iso: Every linear acceleration up to this [m/s^2].
        b_iso: Every angular acceleration up to this [rad/s^2].
        f_iso: Every force the operational point applies up to this [N].
        m_iso: Every moment it applies up to this [N*m].
        e_max: Every weighted operational speed up to this [-].
    """

    a_iso: Annotated[float, Field(ge=0)] = 0.0
    b_iso: Annotated[float, Field(ge=0)] = 0.0
    f_iso: Annotated[float, Field(ge=0)] = 0.0
    m_iso: Annotated[float, Field(ge=0)] = 0.0
    e_max: Annotated[float, Field(ge=0)] = 0.0

    def stated(self) -> dict[str, float]:
        """The levels asked (> 0), by name."""
        return {name: value for name, value in self.model_dump().items() if value > 0.0}


class Requirements(_Strict):
    """The CI gate: bounds checked at every configuration of the chosen variants.

    Args:
        a_iso: Bound on the isotropic linear acceleration [m/s^2].
        b_iso: Bound on the isotropic angular acceleration [rad/s^2].
        e_max: Bound on the largest sustainable velocity norm [-].
        kappa_Ev: Bound on the condition number of E_v [-].
        kappa_Ew: Bound on the condition number of E_w [-].
        f_iso: Bound on the isotropic force held at rest [N].
        m_iso: Bound on the isotropic moment held at rest [N*m].
        max_payload: Bound on the largest payload [kg] (needs ``max_payload`` in analyses).
        together: Levels that must hold at the same time at every configuration (a push of
            ``f_iso`` N while accelerating at ``a_iso`` m/s^2 in every direction).
        variants: The variants checked (default: all, including ``sized``).
        singular: ``fail`` counts a singular configuration as a violation of every bound
            (the default: nothing is guaranteed there); ``ignore`` skips it.
        duty_cycles: Duty cycles every checked variant's drives must carry within each stated
            rating (their joints need a ``rated_torque``).
        holding: The gravity torque (payload included) within the rated torque at every
            configuration of the study.
    """

    a_iso: Bound | None = None
    b_iso: Bound | None = None
    e_max: Bound | None = None
    kappa_Ev: Bound | None = None
    kappa_Ew: Bound | None = None
    f_iso: Bound | None = None
    m_iso: Bound | None = None
    max_payload: Bound | None = None
    together: Levels | None = None
    variants: list[str] | None = None
    singular: Literal["fail", "ignore"] = "fail"
    duty_cycles: Annotated[list[str], Field(min_length=1)] | None = None
    holding: bool = False

    @field_validator(*MAGNITUDES)
    @classmethod
    def _magnitude(cls, bound: Bound | None) -> Bound | None:
        for side in ("min", "max"):
            value = None if bound is None else getattr(bound, side)
            if value is not None and value < 0:
                raise ValueError(f"{side} must be >= 0 (a magnitude), got {value:g}")
        return bound

    @model_validator(mode="after")
    def _something(self) -> Requirements:
        if all(getattr(self, m) is None for m in METRICS) and not (
            (self.together and self.together.stated()) or self.duty_cycles or self.holding
        ):
            raise ValueError(
                f"state at least one of {', '.join(METRICS)}, together, duty_cycles, holding"
            )
        return self

    def bounds(self) -> dict[str, Bound]:
        """The stated bounds by metric name, in the order of :data:`METRICS`."""
        return {m: getattr(self, m) for m in METRICS if getattr(self, m) is not None}


class OutputOptions(_Strict):
    """Where and how results are written.

    Args:
        dir: Output directory, relative to the current directory (``--out`` wins);
            default ``results/<name>``.
        chunk_size: Configurations per chunk (the unit of parallel work and of resume).
        float_format: printf format of every float in the tables.
        plots: Write PNG plots (maps for grids, curves for short lists).
        ab_curve_limit: Write the a-b curve of only the first this many configurations.
        map_axes: The two swept joints of the grid maps (default: the first two swept).
        curve_plots_limit: Curve plots for at most this many configurations (default: 6 for
            a list study, none for a random one, whose distributions are plotted instead).
    """

    dir: str | None = None
    chunk_size: Annotated[int, Field(ge=1, le=1_000_000)] = 10_000
    float_format: str = "%.10g"
    plots: bool = True
    ab_curve_limit: Annotated[int, Field(ge=0)] | None = None
    map_axes: list[str] | None = None
    curve_plots_limit: Annotated[int, Field(ge=0)] | None = None

    @field_validator("float_format")
    @classmethod
    def _format(cls, value: str) -> str:
        try:
            text = value % 1.5
        except (TypeError, ValueError) as error:
            raise ValueError(f"{value!r} is not a printf float format like '%.10g'") from error
        if "," in text or "\n" in text:
            raise ValueError(f"{value!r} must not produce commas or newlines")
        if not _FLOAT_FORMAT.match(value):
            raise ValueError(
                f"{value!r} is not a printf float format like '%.10g' (one %e, %f or %g)"
            )
        return value


class StudyFile(_Strict):
    """The whole study file (see the module docstring and the README for an example).

    Args:
        name: Study name (letters, digits, ``_.-``); names the default output directory.
        description: Free text shown in the report.
        robot: A robot file path relative to the study file, or a built-in name.
        tool: Operational point override [m] in the last link frame.
        gravity: Gravity override [m/s^2] in the base frame.
        payload: Payload override at the tool point.
        task: Task override: the twist components analysed (default the robot file's).
        velocity_weights: Diagonal of W for ``[v; w]`` (6 positive values).
        variants: Named design cases: torque-bound scale factors per joint, or a
            :class:`VariantSpec` with its own tool and payload; ``{base: ones}`` when absent.
        configurations: The configurations to analyse.
        analyses: Tables to write: ``isotropy`` (always computed), ``ab_curve``,
            ``wrench_curve`` and ``max_payload`` (a column of isotropy.csv).
        max_payload: The levels the largest payload must still allow (default all 0: the
            heaviest payload held at rest); only with ``max_payload`` in analyses.
        duty_cycles: Named duty cycles, logged or generated (:data:`DutyCycleSpec`).
        requirements: Optional CI gate.
        sizing: Optional actuator sizing (the sizing layer's schema).
        output: Output options.
    """

    name: str
    description: str | None = None
    robot: str
    tool: Annotated[list[float], Field(min_length=3, max_length=3)] | None = None
    gravity: Annotated[list[float], Field(min_length=3, max_length=3)] | None = None
    payload: PayloadSpec | None = None
    task: Any = None  # checked by parse_task, which names the components
    velocity_weights: Annotated[list[float], Field(min_length=6, max_length=6)] | None = None
    variants: dict[str, VariantEntry] | None = None
    configurations: Configurations
    duty_cycles: dict[str, DutyCycleSpec] | None = None
    analyses: Annotated[
        list[Literal["isotropy", "ab_curve", "wrench_curve", "max_payload"]], Field(min_length=1)
    ] = ["isotropy"]
    max_payload: Levels | None = None
    requirements: Requirements | None = None
    sizing: SizingSpec | None = None
    output: OutputOptions = OutputOptions()

    @field_validator("name")
    @classmethod
    def _name(cls, value: str) -> str:
        if not _NAME.match(value):
            raise ValueError(f"{value!r} must be letters, digits and _.- (it names a directory)")
        return value

    @field_validator("duty_cycles")
    @classmethod
    def _cycle_names(cls, value: dict[str, Any] | None) -> dict[str, Any] | None:
        if value is not None and not value:
            raise ValueError("give at least one duty cycle or leave the key out")
        for name in value or ():
            if not _NAME.match(name):
                raise ValueError(
                    f"cycle name {name!r} must be letters, digits and _.- (it names a file)"
                )
        return value

    @field_validator("velocity_weights")
    @classmethod
    def _weights(cls, value: list[float] | None) -> list[float] | None:
        if value is not None and any(not w > 0 for w in value):
            raise ValueError("every weight must be > 0")
        return value

    @field_validator("variants")
    @classmethod
    def _variants(
        cls, value: dict[str, list[float] | VariantSpec] | None
    ) -> dict[str, list[float] | VariantSpec] | None:
        if value is None:
            return value
        if not value:
            raise ValueError("give at least one variant or leave the key out")
        for name, variant in value.items():
            if not _NAME.match(name):
                raise ValueError(f"variant name {name!r} must be letters, digits and _.-")
            scale = variant.scale if isinstance(variant, VariantSpec) else variant
            if any(not s > 0 for s in scale or ()):
                raise ValueError(f"{name}: every scale factor must be > 0")
        return value


def _location(loc: tuple[int | str, ...]) -> str:
    # a bad mapping key is reported as (..., key, "[key]"): the key itself, not a list index
    parts = [
        str(p + 1) if isinstance(p, int) and loc[i + 1 : i + 2] != ("[key]",) else str(p)
        for i, p in enumerate(loc)
        if p != "[key]"
    ]
    # a discriminated union puts the tag into the path: configurations.grid.joints -> configurations.joints
    if len(parts) >= 2 and parts[0] == "configurations" and parts[1] in CONFIGURATION_KINDS:
        del parts[1]
    # a union of alternatives adds their type names; keep the user's keys only
    parts = [p for p in parts if not _is_type_tag(p)]
    return ".".join(parts)


def _is_type_tag(part: str) -> bool:
    if is_model_name(part, StudyFile):
        return True
    return part in (
        "axis",
        "value",
        "list[float]",
        "list[list[float]]",
        "scale_factors",
        "design_case",
        "logged",
        "generated",
    ) or part.startswith(("function-", "constrained-"))


def _leaves(
    data: object, key: tuple[int | str, ...]
) -> Iterator[tuple[tuple[int | str, ...], object]]:
    """Every scalar of a parsed YAML document with its key path (list entries from 0)."""
    if isinstance(data, dict):
        for name, value in data.items():
            yield from _leaves(value, (*key, str(name)))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield from _leaves(value, (*key, index))
    elif key:
        yield key, data


def parse_study_data(data: object, *, file: str | Path) -> StudyFile:
    """Validate a study file's YAML mapping against :class:`StudyFile`.

    Args:
        data: The parsed YAML document.
        file: The file it came from, for the error message.

    Raises:
        ConfigError: ``FILE: key.path: what is wrong`` for the first problem found.
    """
    if not isinstance(data, dict):
        raise ConfigError("a study file must be a YAML mapping of keys", file=file)
    for path, value in _leaves(data, ()):
        if isinstance(value, bool) and path[-1] not in BOOLEAN_KEYS:
            raise ConfigError(
                f"expected a number or text, got the boolean {str(value).lower()} "
                "(YAML reads true/false, yes/no, on/off as booleans)",
                file=file,
                key=".".join(str(p + 1) if isinstance(p, int) else str(p) for p in path),
            )
    try:
        return StudyFile.model_validate(data)
    except ValidationError as error:
        errors = error.errors()
        # a misspelt key is also a missing one: name the misspelling, and what was meant
        unknown = [e for e in errors if e["type"] == "extra_forbidden"]
        first = unknown[0] if unknown else errors[0]
        key = _location(first["loc"]) or None
        message = first["msg"].removeprefix("Value error, ")
        if first["type"] == "extra_forbidden":
            message = "unknown key (check the spelling)"
            missing = [
                str(e["loc"][-1])
                for e in errors
                if e["type"] == "missing" and e["loc"][:-1] == first["loc"][:-1]
            ]
            meant = difflib.get_close_matches(str(first["loc"][-1]), missing, n=1)
            if meant:
                message = f"unknown key (did you mean {meant[0]!r}?)"
        elif first["type"] == "missing":
            message = "required key is missing"
        elif first["type"] in MAPPING_ERROR_TYPES:
            message = expected_mapping(first, StudyFile) or message
        elif first["type"] == "union_tag_invalid":
            kinds = ", ".join(CONFIGURATION_KINDS)
            message = f"kind must be one of {kinds} (got {first['input'].get('kind')!r})"
        elif first["type"] == "union_tag_not_found":
            key = "configurations.kind"
            message = f"required key is missing ({', '.join(CONFIGURATION_KINDS)})"
        raise ConfigError(message, file=file, key=key) from None
