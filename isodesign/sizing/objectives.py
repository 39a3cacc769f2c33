"""The sizing methods and objectives: one table each, read by validation and by dispatch.

A **method** is a way of solving (``convex``: an LP in the torque bounds; ``nlp``: motors and
gears under IPOPT); an **objective** is what it optimises. Each objective lists, per method that
supports it, the function implementing its form in that method, as ``module:function`` so
validating a study imports no solver. To add an objective, register one :class:`Objective`
here (or from the module of a new method) and write its forms; the validation messages of
``sizing.method`` / ``sizing.objective`` and :func:`isodesign.sizing.run.size_design` follow.

What an entry and each method's forms must be is stated in :mod:`isodesign.sizing.contracts`
(:class:`~isodesign.sizing.contracts.SizingMethod`, and per method
:class:`~isodesign.sizing.contracts.ConvexObjective`,
:class:`~isodesign.sizing.contracts.NlpObjective`,
:class:`~isodesign.sizing.contracts.CatalogueObjective`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from importlib import import_module
from typing import TYPE_CHECKING, Any

from isodesign.errors import ConfigError

if TYPE_CHECKING:
    from isodesign.description.robot import RobotDescription


@dataclass(frozen=True)
class Method:
    """A sizing method.

    Attributes:
        name: The ``sizing.method`` value.
        entry: ``module:function`` solving a problem: ``(SizingProblem) -> SizingResult``.
        description: One line for messages and docs.
        serves: The arms it sizes: ``"any"`` (any joint count and task), or
            ``"non-redundant"`` (a 6-joint arm with the full six-component task: one face per
            actuator, affine in the drive parameters); :func:`check_arm` says so.
        covers_variants: One design can be sized for several variants' robots at once
            (``sizing.variants``); :func:`check_variants_method` says so.
    """

    name: str
    entry: str
    description: str
    serves: str = "any"
    covers_variants: bool = False


@dataclass(frozen=True)
class Objective:
    """A sizing objective.

    Attributes:
        name: The ``sizing.objective`` value.
        forms: Method name -> ``module:function`` implementing the objective in that method.
        takes_budget: Needs ``sizing.budget`` (and no other objective accepts one).
        description: One line for messages and docs.
    """

    name: str
    forms: dict[str, str] = field(default_factory=dict)
    takes_budget: bool = False
    description: str = ""

    @property
    def methods(self) -> tuple[str, ...]:
        return tuple(self.forms)


METHODS: dict[str, Method] = {}
"""Every sizing method by name."""
OBJECTIVES: dict[str, Objective] = {}
"""Every sizing objective by name."""


def register_method(method: Method) -> Method:
    """Add (or replace) a method."""
    METHODS[method.name] = method
    return method


def register_objective(objective: Objective) -> Objective:
    """Add an objective, or add the forms of an existing one (another method supporting it)."""
    known = OBJECTIVES.get(objective.name)
    if known is not None:
        objective = Objective(
            objective.name,
            {**known.forms, **objective.forms},
            known.takes_budget or objective.takes_budget,
            known.description or objective.description,
        )
    OBJECTIVES[objective.name] = objective
    return objective


def resolve(target: str) -> Callable[..., Any]:
    """The function named by ``module:function``."""
    module, _, name = target.partition(":")
    return getattr(import_module(module), name)


def _names(names: list[str]) -> str:
    return ", ".join(names[:-1]) + f" and {names[-1]}" if len(names) > 1 else names[0]


def check_method(name: str) -> str:
    """``name`` if it is a registered method; else ValueError listing the known ones."""
    if name not in METHODS:
        known = " or ".join(repr(m) for m in METHODS)
        raise ValueError(f"unknown method {name!r}: use {known}")
    return name


def check_objective(name: str) -> str:
    """``name`` if it is a registered objective; else ValueError listing the known ones."""
    if name not in OBJECTIVES:
        known = " or ".join(repr(o) for o in OBJECTIVES)
        raise ValueError(f"unknown objective {name!r}: use {known}")
    return name


def check_combination(method: str, objective: str, has_budget: bool) -> None:
    """Raise ValueError (a validation message) when ``objective`` does not fit ``method``."""
    entry = OBJECTIVES[objective]
    if method not in entry.forms:
        supported = [o.name for o in OBJECTIVES.values() if method in o.forms]
        raise ValueError(
            f"objective {objective} needs method {' or '.join(entry.methods)}; "
            f"method {method} supports objectives {_names(supported)}"
        )
    if entry.takes_budget and not has_budget:
        raise ValueError(f"objective {objective} needs a budget")
    if has_budget and not entry.takes_budget:
        budgeted = [o.name for o in OBJECTIVES.values() if o.takes_budget]
        raise ValueError(f"budget is only used by objective {_names(budgeted)}, not {objective}")


def check_arm(method: str, robot: RobotDescription) -> None:
    """Raise ConfigError (key ``sizing.method``) when ``method`` does not serve ``robot``'s
    joints and task."""
    from isodesign.analysis.faces import non_redundant

    if METHODS[method].serves == "non-redundant" and not non_redundant(robot):
        raise ConfigError(
            f"method {method} needs a non-redundant 6-joint arm with the full six-component task; "
            f"{robot.name!r} has {robot.dof} joints and task {robot.task} (use method: convex)",
            key="sizing.method",
        )


def check_variants_method(method: str, variants: list[str] | None) -> None:
    """Raise ConfigError (key ``sizing.variants``) when variants are named for a method that
    sizes the study's own robot only."""
    if variants is not None and not METHODS[method].covers_variants:
        covering = " or ".join(m.name for m in METHODS.values() if m.covers_variants)
        raise ConfigError(
            f"method {method} sizes the study's own robot only; one design for several "
            f"variants needs method {covering}",
            key="sizing.variants",
        )


def objective_form(method: str, objective: str) -> Callable[..., Any]:
    """The function implementing ``objective`` in ``method``."""
    return resolve(OBJECTIVES[objective].forms[method])


register_method(
    Method(
        "convex",
        "isodesign.sizing.convex.method:size_convex",
        "an LP in the torque bounds",
        covers_variants=True,
    )
)
register_method(
    Method(
        "nlp",
        "isodesign.sizing.nlp.method:size_nlp",
        "motors and gear ratios under IPOPT",
    )
)
register_method(
    Method(
        "catalogue",
        "isodesign.sizing.catalogue.selection:size_catalogue",
        "one catalogue drive per joint, selected exactly (branch and bound)",
    )
)
register_objective(
    Objective(
        "min_cost",
        {
            "convex": "isodesign.sizing.convex.method:min_cost",
            "nlp": "isodesign.sizing.nlp.program:cost_objective",
            "catalogue": "isodesign.sizing.catalogue.selection:part_cost",
        },
        description="the cheapest bounds (cost per N*m of joint-side bound) meeting the requirements",
    )
)
register_objective(
    Objective(
        "max_scale",
        {"convex": "isodesign.sizing.convex.method:max_scale"},
        takes_budget=True,
        description="the largest uniform scale of (a, b, e^2) for a budget of added torque or cost",
    )
)
register_objective(
    Objective(
        "min_mass",
        {
            "nlp": "isodesign.sizing.nlp.program:mass_objective",
            "catalogue": "isodesign.sizing.catalogue.selection:part_mass",
        },
        description="the lightest motors meeting the requirements",
    )
)
