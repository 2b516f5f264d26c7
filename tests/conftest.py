"""Test configuration: hypothesis profiles.

``ci`` (the default) is derandomized, so every run of the suite tries the same examples and a
failure is reproducible. ``explore`` draws fresh random examples and many more of them, for
hunting bugs by hand: ``HYPOTHESIS_PROFILE=explore python -m pytest``.
"""

import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=60,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "explore",
    derandomize=False,
    max_examples=2000,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


import pytest  # noqa: E402


@pytest.fixture(autouse=True, scope="session")
def _results_in_a_temporary_directory(tmp_path_factory):
    """Validation records (``deep.validate``) go to a session directory, not the repo's
    ``results/``: the quick experiments run once per session and are shared by the ledger's
    measured claims and the tests."""
    old = os.environ.get("SIMLEMMA_RESULTS")
    os.environ["SIMLEMMA_RESULTS"] = str(tmp_path_factory.mktemp("results"))
    yield
    if old is None:
        os.environ.pop("SIMLEMMA_RESULTS", None)
    else:
        os.environ["SIMLEMMA_RESULTS"] = old
