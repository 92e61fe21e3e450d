"""Helper shared by the policy tests (not a test module)."""

from __future__ import annotations

from typing import Any


def run(env: Any, policy: Any, seed: int = 0, options: dict | None = None) -> dict:
    """Run one episode of ``policy`` (``reset``, ``predict``) on ``env``: its episode metrics."""
    obs, _ = env.reset(seed=seed, options=options)
    policy.reset()
    while True:
        action, _ = policy.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return info["episode_metrics"]
