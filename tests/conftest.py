"""Shared test configuration: the hypothesis profiles.

``ci`` (the default) runs few examples, derandomized and without the example
database, so every CI run tries exactly the same inputs; ``thorough`` runs
many more, randomized, for hunting bugs locally. Choose with the environment
variable ``HYPOTHESIS_PROFILE`` (``HYPOTHESIS_PROFILE=thorough pytest
tests/test_fuzz_envs.py``). Tests scale their example counts from the active
profile through ``tests/_fuzz.py``.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

CI_EXAMPLES = 20
"""``max_examples`` of the ``ci`` profile; tests ask for multiples of it."""

settings.register_profile(
    "ci",
    max_examples=CI_EXAMPLES,
    derandomize=True,
    database=None,
    deadline=5000,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "thorough",
    max_examples=25 * CI_EXAMPLES,
    derandomize=False,
    deadline=20000,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
