import numpy as np
import pytest

from pfnav.errors import OutputError
from pfnav.soccer.record import Recording
from pfnav.viz.match import animate_match


def _recording(n):
    poses = np.tile(np.array([[0.3 + 0.15 * k, 0.65, 0.0] for k in range(6)]), (n, 1, 1))
    return Recording({"blue": "a", "yellow": "b"}, np.arange(1, n + 1) / 60.0, poses,
                     np.full((n, 2), 0.75), np.zeros((n, 6, 2)), np.zeros((n, 2)), {})


@pytest.mark.slow
def test_a_match_gif_of_one_tick_and_of_many(tmp_path):
    for n in (1, 90):
        out = animate_match(_recording(n), tmp_path / f"m{n}.gif")
        assert out.read_bytes()[:6] == b"GIF89a"


def test_an_empty_match_or_a_wrong_file_type_is_an_output_error(tmp_path):
    with pytest.raises(OutputError, match="no ticks"):
        animate_match(_recording(0), tmp_path / "m.gif")
    with pytest.raises(OutputError, match="allowed: .gif"):
        animate_match(_recording(5), tmp_path / "m.png")
    assert not list(tmp_path.iterdir())
