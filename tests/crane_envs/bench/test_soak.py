"""Soak: many steps of every env with random and extreme actions (``crane_envs.bench.soak``).

The default run soaks each env for a few episodes with the Python heap
traced; ``pytest -m slow`` runs the full 10^6 steps per env of
``python -m crane_envs.bench.soak --steps 1000000``.
"""

from __future__ import annotations

import pytest

from crane_envs.bench import soak

MIB = 1024 * 1024


@pytest.mark.parametrize("name", sorted(soak.ENVS))
def test_a_short_soak_keeps_values_finite_refuses_bad_actions_and_does_not_grow(name):
    result = soak.soak(name, 4000, warmup=1000, trace=True)
    assert result.steps >= 4000 and result.episodes >= 4
    assert result.non_finite == 0
    assert result.rejected > 0 and result.accepted_bad == 0
    assert result.traced_growth is not None and result.traced_growth < MIB // 4, result


def test_the_soak_notices_a_leak():
    import gymnasium as gym

    kept = []

    class Leaky(gym.Wrapper):
        def step(self, action):
            kept.append(bytearray(1024))  # 1 KiB per step
            return super().step(action)

    result = soak.soak(
        "leaky",
        4000,
        warmup=1000,
        trace=True,
        make=lambda: Leaky(gym.make("crane_envs/PlanarCrane-v0")),
    )
    assert result.traced_growth is not None and result.traced_growth > 2 * MIB
    assert not result.passed(2 * MIB)


def test_the_command_prints_the_table_and_fails_on_growth(capsys):
    assert soak.main(["--steps", "2000", "--env", "PlanarCrane-v0"]) == 0
    out = capsys.readouterr().out
    assert "| PlanarCrane-v0 | 2,000 |" in out and "all passed" in out
    assert soak.main(["--steps", "2000", "--env", "PlanarCrane-v0", "--limit-mib", "-1"]) == 1


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(soak.ENVS))
def test_a_full_soak_of_a_million_steps(name):
    result = soak.soak(name, 1_000_000)
    assert result.non_finite == 0 and result.accepted_bad == 0
    assert result.rss_growth < 10 * MIB, result
