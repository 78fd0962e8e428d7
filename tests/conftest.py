"""Shared pytest set-up: hypothesis profiles and random-number fixtures.

Hypothesis strategies and assertion helpers live in ``rotation_helpers.py``
(a plain module, because importing names from a ``conftest`` breaks as soon
as another directory has its own ``conftest.py``).

Profiles
--------
``dev`` (default) and ``ci`` (loaded when the ``CI`` environment variable is
set) both have no deadline; ``ci`` runs fewer examples, derandomized, so CI
stays fast and reproducible; ``thorough`` runs 2000 examples per property,
for a deliberate search. Choose one explicitly with
``HYPOTHESIS_PROFILE=<name>``.
"""

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "dev",
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "ci",
    max_examples=30,
    deadline=None,
    derandomize=True,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("thorough", max_examples=2000, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))


@pytest.fixture
def rng():
    """A seeded generator, so every random case is reproducible."""
    return np.random.default_rng(20240613)
