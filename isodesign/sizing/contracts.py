"""The contracts of what :mod:`isodesign.sizing.objectives` registers: a method's entry and,
per method, the form an objective takes in it.

A method named in ``Method.entry`` is a :class:`SizingMethod`; an objective's form for method
``convex`` is a :class:`ConvexObjective`, for ``nlp`` an :class:`NlpObjective`, for
``catalogue`` a :class:`CatalogueObjective`. The registry names them as ``module:function`` so
that validating a study imports no solver; these protocols say what the named functions are.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Protocol

if TYPE_CHECKING:
    from isodesign.arrays import FloatArray
    from isodesign.sizing.catalogue.parts import Part
    from isodesign.sizing.convex.linear_sizing import LinearSizing
    from isodesign.sizing.nlp.program import NlpSizing
    from isodesign.sizing.outcome.result import SizingResult
    from isodesign.sizing.outcome.solution import SizingSolution
    from isodesign.sizing.problem import SizingProblem


class SizingMethod(Protocol):
    """A sizing method: solves a problem, re-verifies the design, never raises for an
    infeasible one (the result's status says so)."""

    def __call__(self, problem: SizingProblem) -> SizingResult: ...


class ConvexObjective(Protocol):
    """An objective of the convex method: one solve of the problem's LPs."""

    def __call__(self, sizing: LinearSizing, problem: SizingProblem) -> SizingSolution: ...


class NlpObjective(Protocol):
    """An objective of the nonlinear method: a CasADi expression of the motor torques and the
    joint-side bounds [N*m], about 1 at the robot's own motors."""

    def __call__(self, nlp: NlpSizing, motor: Any, tau: Any) -> Any: ...


class CatalogueObjective(Protocol):
    """An objective of the catalogue method: the objective of each part (lower is better)."""

    def __call__(self, parts: tuple[Part, ...]) -> FloatArray: ...
