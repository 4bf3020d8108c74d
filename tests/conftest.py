import os

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


def _check_consistent(scenario, result):
    """A PlanResult's outcome agrees with its path: what each outcome promises holds."""
    from pfnav import Outcome

    path = result.path
    assert path.ndim == 2 and path.shape[1] == 3 and np.all(np.isfinite(path))
    np.testing.assert_allclose(path[0, :2], scenario.start[:2], rtol=0, atol=1e-12)
    gap = float(np.hypot(path[-1, 0] - scenario.goal[0], path[-1, 1] - scenario.goal[1]))
    if result.outcome is Outcome.REACHED:
        assert gap <= scenario.tolerance * (1 + 1e-12)
        assert result.minimum is None and result.hit is None
    else:
        assert gap > scenario.tolerance * (1 - 1e-12)
    if result.outcome is Outcome.LOCAL_MINIMUM:
        assert result.minimum is not None and result.hit is None
    if result.outcome is Outcome.COLLISION:
        assert result.hit is not None and result.minimum is None
    if result.outcome is Outcome.STEP_LIMIT:
        assert result.minimum is None and result.hit is None


@pytest.fixture(scope="session")
def consistent():
    """``consistent(scenario, result)`` asserts the outcome agrees with the path."""
    return _check_consistent
