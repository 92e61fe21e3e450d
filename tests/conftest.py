"""Shared test configuration: the hypothesis profiles, the modules they draw from, fixtures.

``ci`` (the default) runs few examples, derandomized and without the example
database, so every CI run tries exactly the same inputs; ``thorough`` runs
many more, randomized, for hunting bugs locally. Choose with the environment
variable ``HYPOTHESIS_PROFILE`` (``HYPOTHESIS_PROFILE=thorough pytest
tests/crane_envs/envs/test_fuzz_envs.py``). Tests scale their example counts from the active
profile through ``tests/_fuzz.py``.

No profile has a deadline: speed is measured by the benchmark commands, never
asserted by a test; a hang is caught by pytest-timeout (``timeout`` in
``pyproject.toml``), which fails the run with every thread's stack.

Hypothesis also draws literal constants from the project's modules that are
imported when an example is generated, so a derandomized test would see other
examples when run alone than in the whole suite (where other tests have
imported more modules). Every module of the project is therefore imported
here, before any test runs: the pool of constants, and with it every example
of the ``ci`` profile, is the same whichever tests are collected.
"""

from __future__ import annotations

import importlib
import os
import pkgutil
from collections.abc import Iterator
from typing import Any

import pytest
from hypothesis import HealthCheck, settings

PACKAGES = ("crane_envs", "baselines", "agents")
"""The project's packages; every module in them is imported before the tests."""

# Modules whose import needs an optional extra that a development install may
# lack; they are skipped (and the constants pool is then the same for every
# run on that install).
_OPTIONAL = ("ray", "torch", "stable_baselines3", "yaml", "pygame", "matplotlib", "numba")


def _import_every_project_module() -> None:
    for package in PACKAGES:
        root = importlib.import_module(package)
        for info in pkgutil.walk_packages(root.__path__, prefix=f"{package}."):
            if info.name.endswith("__main__"):
                continue
            try:
                importlib.import_module(info.name)
            except ImportError as exc:  # an extra this install does not have
                if exc.name is None or exc.name.split(".")[0] not in _OPTIONAL:
                    raise


_import_every_project_module()

CI_EXAMPLES = 20
"""``max_examples`` of the ``ci`` profile; tests ask for multiples of it."""

settings.register_profile(
    "ci",
    max_examples=CI_EXAMPLES,
    derandomize=True,
    database=None,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "thorough",
    max_examples=25 * CI_EXAMPLES,
    derandomize=False,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture(scope="module")
def ray_cluster() -> Iterator[Any]:
    """Yield a local Ray of 2 CPUs for one test module, shut down after it (the ray extra)."""
    ray = pytest.importorskip("ray")
    from baselines.evaluation.ray_backend import ray_session

    with ray_session(num_cpus=2):
        yield ray
    assert not ray.is_initialized()
