"""A PlanResult and a Descent built the quick way (``result.frozen``) are the ones their
dataclasses' own ``__init__`` builds."""

import dataclasses

import numpy as np
import pytest

import pfnav
from pfnav.planners.result import Descent, Outcome, PlanResult, frozen, make_descent


def test_a_quick_descent_is_the_dataclasss_own():
    path = np.zeros((2, 3))
    args = (path, Outcome.LOCAL_MINIMUM, (0.1, 0.2), 3, 0.5, 0.01)
    quick, own = make_descent(*args), Descent(*args)
    assert type(quick) is Descent
    assert list(vars(quick)) == [f.name for f in dataclasses.fields(Descent)]
    assert vars(quick) == vars(own)
    with pytest.raises(dataclasses.FrozenInstanceError):
        quick.hit = 4  # type: ignore[misc]


def test_a_plans_result_holds_every_field_in_order():
    result = pfnav.plan("paper-3")
    assert type(result) is PlanResult
    names = [f.name for f in dataclasses.fields(PlanResult)]
    assert list(vars(result)) == names
    again = PlanResult(**{name: getattr(result, name) for name in names})
    assert vars(again) == vars(result)
    assert result.summary() == again.summary()


def test_frozen_builds_what_the_init_builds_with_defaults_spelled_out():
    path = np.zeros((1, 3))
    values = {"outcome": Outcome.REACHED, "path": path, "length": 0.0, "min_clearance": None,
              "scenario": "s", "method": "paper", "minimum": None, "hit": None,
              "diagnostics": {}}
    assert vars(frozen(PlanResult, values)) == vars(PlanResult(Outcome.REACHED, path, 0.0, None,
                                                               "s"))
