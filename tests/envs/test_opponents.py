"""The environments' ``teammates=`` and ``opponents=``: a bad strategy spec is a
PfnavError when the environment is made, whatever is wrong with it."""

import pytest

gymnasium = pytest.importorskip("gymnasium")

import pfnav.envs  # noqa: E402,F401 - registers the environments
from pfnav.errors import PfnavError  # noqa: E402


@pytest.mark.parametrize("spec", [".x:Y", ":X", "::", "a:", "logging:basicConfig",
                                  "no_such_module_x:Team", "chasr"])
def test_a_bad_opponents_spec_is_a_pfnav_error(spec):
    with pytest.raises(PfnavError, match="opponents"):
        gymnasium.make("pfnav/Match-v0", opponents=spec)


def test_a_bad_teammates_spec_is_a_pfnav_error():
    with pytest.raises(PfnavError, match="teammates"):
        gymnasium.make("pfnav/Match-v0", teammates=".x:Y")


def test_registered_opponents_with_settings_are_taken():
    env = gymnasium.make("pfnav/Match-v0", opponents="pfnav[far=0.5]")
    obs, _ = env.reset(seed=1)
    assert obs.shape == (40,)
    env.close()
