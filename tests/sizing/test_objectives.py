"""The registry of sizing methods and objectives drives validation and dispatch."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

from isodesign.sizing import objectives
from isodesign.sizing.objectives import Method, Objective, register_method, register_objective
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec


@pytest.fixture
def registry():
    """The registry, restored after the test."""
    saved = dict(objectives.METHODS), dict(objectives.OBJECTIVES)
    yield
    for table, entries in zip((objectives.METHODS, objectives.OBJECTIVES), saved, strict=True):
        table.clear()
        table.update(entries)


CALLS: list[object] = []


def toy_method(problem):
    CALLS.append(problem)
    return "sized by the toy method"


def test_a_registered_method_and_objective_are_validated_and_dispatched(registry, puma, puma_q):
    register_method(Method("toy", f"{__name__}:toy_method", "a test method"))
    register_objective(Objective("min_cost", {"toy": f"{__name__}:toy_method"}))
    register_objective(Objective("min_noise", {"toy": f"{__name__}:toy_method"}))
    spec = SizingSpec.model_validate(
        {"method": "toy", "objective": "min_noise", "requirements": {"a_iso": 1.0}}
    )
    CALLS.clear()
    assert size_design(spec, puma, puma_q[:2]) == "sized by the toy method"
    (problem,) = CALLS
    assert problem.q.shape == (2, 6) and problem.levels.a == 1.0
    np.testing.assert_array_equal(problem.caps, np.full(6, np.inf))
    # the forms of an existing objective are merged, not replaced
    assert objectives.OBJECTIVES["min_cost"].methods == ("convex", "nlp", "catalogue", "toy")
    with pytest.raises(ValidationError, match="objective min_noise needs method toy; method "
                       "convex supports objectives min_cost and max_scale"):  # fmt: skip
        SizingSpec.model_validate({"objective": "min_noise", "requirements": {"a_iso": 1.0}})
    with pytest.raises(ValidationError, match="use 'convex' or 'nlp' or 'catalogue' or 'toy'"):
        SizingSpec.model_validate({"method": "lp", "requirements": {"a_iso": 1.0}})


def test_every_registered_form_resolves():
    for method in objectives.METHODS.values():
        assert callable(objectives.resolve(method.entry)), method.name
    for objective in objectives.OBJECTIVES.values():
        for method in objective.methods:
            assert method in objectives.METHODS, (objective.name, method)
            assert callable(objectives.objective_form(method, objective.name))
