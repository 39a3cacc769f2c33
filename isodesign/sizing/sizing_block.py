"""The study's ``sizing:`` block, validated (pydantic, unknown keys forbidden).

Example::

    sizing:
      method: convex              # convex | nlp (isodesign.sizing.objectives.METHODS)
      objective: min_cost         # min_cost | max_scale | min_mass (nlp only): OBJECTIVES
      requirements: {a_iso: 5.0, b_iso: 20.0, e_max: 0.5}   # met together, everywhere
      cost: [1, 1, 1, 1, 1, 1]    # per joint, on the joint-side torque bound [1/(N*m)]
      caps: [200, 300, 150, null, null, null]               # joint side [N*m]
      shared_motors: [[4, 5, 6]]  # one motor type: equal motor-side bounds
      budget: {kind: torque, match_scale: [1, 1.15, 1.15, 1, 1, 1]}   # max_scale only
      exclude: {kappa_J_above: 1000}   # leave out near-singular configurations
      variants: [tool, held]      # one design meeting every named variant's tool and payload

Joint lists have one entry per joint (checked against the robot in
:func:`isodesign.sizing.run.size_design`); joints in ``shared_motors`` are numbered from 1.
``variants`` names study variants that differ from the study's robot by tool and payload only
(no torque ``scale``, the same task): every one's requirement rows, each computed with that
variant's robot, are met by one design (convex method). Without it the study's own tool and
payload are sized, and the outputs say so.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, field_validator, model_validator

from isodesign.sizing.catalogue.catalogue_keys import (
    CatalogueFiles,
    ServiceFactors,
    check_catalogue_keys,
)
from isodesign.sizing.nlp.motors import MotorFamily
from isodesign.sizing.objectives import check_combination, check_method, check_objective


class _Strict(BaseModel):
    # NaN and infinity (YAML .nan, .inf) are rejected: a missing cap is written null
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class RequirementSpec(_Strict):
    """Isotropic requirements met together at every configuration (omit or 0: not required).

    Attributes:
        a_iso: Linear acceleration [m/s^2].
        b_iso: Angular acceleration [rad/s^2].
        e_max: Weighted operational speed [-] at which a and b must still hold.
        f_iso: Force [N] the operational point applies in any direction at the same time.
        m_iso: Moment [N*m] it applies in any direction at the same time.
        holding: Method catalogue: every drive holds the arm and its payload against gravity
            at every configuration within its rated (continuous) torque.
        duty_cycles: Names of the study's duty cycles every drive must carry within each
            rating (method catalogue selects by them; every method reports the rated torque
            they need); the study checks that each names one of its ``duty_cycles``.
    """

    a_iso: float = Field(default=0.0, ge=0.0)
    b_iso: float = Field(default=0.0, ge=0.0)
    e_max: float = Field(default=0.0, ge=0.0)
    f_iso: float = Field(default=0.0, ge=0.0)
    m_iso: float = Field(default=0.0, ge=0.0)
    holding: bool = False
    duty_cycles: Annotated[list[str], Field(min_length=1)] | None = None

    @model_validator(mode="after")
    def _something_required(self) -> RequirementSpec:
        levels = ("a_iso", "b_iso", "e_max", "f_iso", "m_iso")
        if not any(getattr(self, name) for name in levels) and not (
            self.holding or self.duty_cycles
        ):
            raise ValueError(
                "give at least one positive requirement of a_iso, b_iso, e_max, f_iso, m_iso "
                "(or holding, duty_cycles)"
            )
        if self.duty_cycles and len(set(self.duty_cycles)) != len(self.duty_cycles):
            raise ValueError("a duty cycle is named twice")
        return self


class BudgetSpec(_Strict):
    """The budget of the ``max_scale`` objective, spent on top of the robot's own bounds.

    Attributes:
        kind: ``torque`` (sum of added joint-side torque [N*m]) or ``cost`` (sum of cost times
            added torque).
        amount: The budget, >= 0.
        match_scale: Instead of ``amount``: spend what these per-joint scale factors of the
            robot's bounds would add (the paper's ``[1, 1.15, 1.15, 1, 1, 1]``).
    """

    kind: Literal["torque", "cost"] = "torque"
    amount: float | None = Field(default=None, ge=0.0)
    match_scale: list[PositiveFloat] | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> BudgetSpec:
        if (self.amount is None) == (self.match_scale is None):
            raise ValueError("give exactly one of amount or match_scale")
        if self.match_scale is not None and any(s < 1 for s in self.match_scale):
            raise ValueError("match_scale factors must be >= 1 (the budget adds torque)")
        return self


class ParetoSpec(_Strict):
    """A requirement-versus-cost sweep: ``min_cost`` re-solved at each scale ``s`` of the
    requirements, ``(s a, s b, sqrt(s) e)`` (the budget-form family).

    Attributes:
        scales: The requirement scales, > 0.
    """

    scales: list[PositiveFloat] = Field(min_length=1)


class ExcludeSpec(_Strict):
    """Configurations left out of the sizing (recorded in run.json).

    Attributes:
        kappa_J_above: Leave out configurations whose ``kappa(J) = sigma_max / sigma_min`` of
            the Jacobian is above this (near-singular ones, where isotropy asks for torque
            growing like ``kappa(J)``).
    """

    kappa_J_above: float = Field(gt=1.0)


class NlpSpec(_Strict):
    """Options of the nonlinear (CasADi + IPOPT) sizing.

    Attributes:
        gear_ratio_range: ``[lo, hi]`` factors on the robot's ``|G|``; ``[1, 1]`` fixes them.
        motor_torque_range: ``[lo, hi]`` factors on the robot's motor-side bounds.
        motor_speed_max: Motor speed limit [rad/s], one number or one per joint; default the
            robot's ``motor_speed_max`` (no limit where unknown).
        motors: The motor family (rotor inertia and mass against rated torque).
        max_iterations: IPOPT iteration limit per solve.
        tolerance: IPOPT ``tol``.
        max_rounds: Outer rounds (eigenvector cuts and violated configurations added).
    """

    gear_ratio_range: tuple[PositiveFloat, PositiveFloat] = (0.5, 2.0)
    motor_torque_range: tuple[PositiveFloat, PositiveFloat] = (1e-3, 1e3)
    motor_speed_max: float | list[float | None] | None = None
    motors: MotorFamily = MotorFamily()
    max_iterations: int = Field(default=500, ge=1)
    tolerance: float = Field(default=1e-10, gt=0.0)
    max_rounds: int = Field(default=12, ge=1)

    @model_validator(mode="after")
    def _ordered(self) -> NlpSpec:
        for name in ("gear_ratio_range", "motor_torque_range"):
            lo, hi = getattr(self, name)
            if lo > hi:
                raise ValueError(f"{name} lower factor {lo} is above the upper {hi}")
        return self


class SizingSpec(_Strict):
    """The ``sizing:`` block of a study (see the module docstring)."""

    method: str = "convex"
    objective: str = "min_cost"
    requirements: RequirementSpec
    velocity_weights: list[PositiveFloat] | None = Field(default=None, min_length=6, max_length=6)
    cost: list[PositiveFloat] | None = None
    caps: list[PositiveFloat | None] | None = None
    lower_bounds: list[PositiveFloat | None] | None = None
    shared_motors: list[list[int]] = Field(default_factory=list)
    budget: BudgetSpec | None = None
    pareto: ParetoSpec | None = None
    compare_with_scale: list[PositiveFloat] | None = None
    binding_tolerance: float = Field(default=1e-6, gt=0.0, lt=1.0)
    exclude: ExcludeSpec | None = None
    nlp: NlpSpec = NlpSpec()
    catalogue: str | CatalogueFiles | None = None
    allowed: dict[int, list[str]] | None = None
    service_factors: ServiceFactors | None = None
    motors_in_links: bool = False
    max_nodes: int = Field(default=10_000_000, ge=1)
    variants: list[str] | None = Field(default=None, min_length=1)

    @field_validator("method")
    @classmethod
    def _known_method(cls, value: str) -> str:
        return check_method(value)

    @field_validator("objective")
    @classmethod
    def _known_objective(cls, value: str) -> str:
        return check_objective(value)

    @model_validator(mode="after")
    def _consistent(self) -> SizingSpec:
        check_combination(self.method, self.objective, self.budget is not None)
        check_catalogue_keys(self)
        if self.method == "nlp" and self.objective == "min_mass" and not self.nlp.motors.scaling:
            raise ValueError("objective min_mass needs motor scaling (nlp.motors.scaling: true)")
        seen: set[int] = set()
        for group in self.shared_motors:
            if len(group) < 2:
                raise ValueError(f"shared_motors group {group} needs at least two joints")
            if any(j < 1 for j in group):
                raise ValueError(f"shared_motors joints are numbered from 1, got {group}")
            if seen & set(group):
                raise ValueError(
                    f"joint(s) {sorted(seen & set(group))} in two shared_motors groups"
                )
            seen |= set(group)
        return self

    def check_dof(self, dof: int) -> None:
        """Raise :class:`ConfigError` when a per-joint list does not fit a ``dof``-joint robot."""
        from isodesign.errors import ConfigError

        for key in ("cost", "caps", "lower_bounds", "compare_with_scale"):
            values = getattr(self, key)
            if values is not None and len(values) != dof:
                raise ConfigError(
                    f"has {len(values)} entries but the robot has {dof} joints", key=f"sizing.{key}"
                )
        budget_scale = None if self.budget is None else self.budget.match_scale
        if budget_scale is not None and len(budget_scale) != dof:
            raise ConfigError(
                f"has {len(budget_scale)} entries but the robot has {dof} joints",
                key="sizing.budget.match_scale",
            )
        for index, group in enumerate(self.shared_motors):
            if max(group) > dof:
                raise ConfigError(
                    f"joint {max(group)} does not exist (the robot has {dof} joints)",
                    key=f"sizing.shared_motors.{index + 1}",
                )
        speed = self.nlp.motor_speed_max
        if isinstance(speed, list) and len(speed) != dof:
            raise ConfigError(
                f"has {len(speed)} entries but the robot has {dof} joints",
                key="sizing.nlp.motor_speed_max",
            )
        if self.caps is not None and self.lower_bounds is not None:
            for joint, (cap, low) in enumerate(zip(self.caps, self.lower_bounds, strict=True), 1):
                if cap is not None and low is not None and low > cap:
                    raise ConfigError(
                        f"lower bound {low} N*m of joint {joint} is above its cap {cap} N*m",
                        key="sizing.lower_bounds",
                    )
