"""The speed benchmark's pure-Python loop is the paper's method, step for step."""

import numpy as np
import pytest

import pfnav
from pfnav.bench.baseline import descend_python


@pytest.mark.parametrize("name", ["paper-1", "paper-2", "paper-3"])
def test_the_benchmarks_pure_python_loop_is_the_same_method(name):
    path, outcome, length, clearance = descend_python(pfnav.load_scenario(name))
    r = pfnav.plan(name, engine="reference")
    assert outcome == r.outcome.value and len(path) == len(r.path)
    np.testing.assert_allclose(np.array(path), r.path, rtol=0, atol=1e-9)
    assert length == pytest.approx(r.length, abs=1e-9)
    assert clearance == pytest.approx(r.min_clearance, abs=1e-9)
