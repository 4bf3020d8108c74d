import math

import pytest

from pfnav.bench.metrics import wilson
from pfnav.viz.motion import plot_motion


def _summary(outcomes):
    navs = []
    for name, (k, m, collided) in outcomes.items():
        low, high = wilson(k, m)
        navs.append({"name": name, "runs": m, "reached": k,
                     "success_rate": k / m if m else math.nan, "wilson_low": low,
                     "wilson_high": high, "collision_scenes": collided})
    return {"n": 5, "seed": 0, "navigators": navs}


def _rows(name, k, m, error):
    return [{"navigator": name, "reached": i < k, "heading_error_deg": error}
            for i in range(m)]


@pytest.mark.parametrize("outcomes,error", [
    ({"paper": (5, 5, 0), "univector": (5, 5, 0)}, 3.0),      # all reach
    ({"paper": (0, 5, 5), "univector": (0, 5, 5)}, None),     # none reach
    ({"paper": (1, 1, 0)}, None),                             # one run, no approach
    ({"paper": (0, 0, 0)}, None),                             # no run at all
])
def test_the_motion_plot_at_the_extremes(tmp_path, outcomes, error):
    rows = [r for name, (k, m, _) in outcomes.items() for r in _rows(name, k, m, error)]
    out = tmp_path / "m.png"
    plot_motion(_summary(outcomes), rows, out)
    assert out.read_bytes()[:4] == b"\x89PNG"
