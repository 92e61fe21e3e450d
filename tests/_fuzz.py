"""Helpers shared by the fuzz, soak and persistence tests (not a test module)."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

ENV_IDS = (
    "crane_envs/PlanarCrane-v0",
    "crane_envs/TowerCrane-v0",
    "crane_envs/TwoMassSpringDamper-v0",
    "crane_envs/BeamSpringMass-v0",
)


def fuzz_settings(fraction: float = 1.0) -> settings:
    """Return settings running ``fraction`` of the active profile's example count (>= 1)."""
    return settings(max_examples=max(1, round(fraction * settings.default.max_examples)))


def fuzz_each_env(fraction: float = 1.0) -> Callable[[Callable[..., None]], Any]:
    """Decorate a test ``(env_id, data)``: every env of :data:`ENV_IDS`, hypothesis' ``data``.

    Each env runs ``fraction`` of the active profile's example count (:func:`fuzz_settings`).
    """

    def decorate(test: Callable[..., None]) -> Any:
        fuzzed = fuzz_settings(fraction)(given(data=st.data())(test))
        return pytest.mark.parametrize("env_id", ENV_IDS)(fuzzed)

    return decorate


def non_finite(value: Any) -> list[str]:
    """Return the paths of every non-finite number inside ``value`` (dicts, sequences, arrays)."""
    out: list[str] = []

    def walk(v: Any, path: str) -> None:
        if isinstance(v, Mapping):
            for k, x in v.items():
                walk(x, f"{path}[{k!r}]")
        elif isinstance(v, np.ndarray):
            if v.dtype.kind in "fc" and not np.all(np.isfinite(v)):
                out.append(path)
        elif isinstance(v, (list, tuple)):
            for i, x in enumerate(v):
                walk(x, f"{path}[{i}]")
        elif isinstance(v, (float, np.floating)) and not math.isfinite(float(v)):
            out.append(path)

    walk(value, "")
    return out
