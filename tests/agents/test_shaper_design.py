"""ShaperDesign-v0: its reward against the shaper library's independent residual vibration."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import crane_envs  # noqa: F401
from baselines import shapers
from crane_envs.envs.shaper_design import ShaperDesignEnv, residual_vibration

ID = "crane_envs/ShaperDesign-v0"


def _action_for(env: ShaperDesignEnv, shaper: shapers.Shaper) -> np.ndarray:
    """Invert the env's action mapping for a shaper with n_impulses impulses."""
    n = env.n_impulses
    amps = np.asarray(shaper.amplitudes, dtype=float)
    times = np.asarray(shaper.times, dtype=float)
    assert amps.size == n
    gap_max = env.max_duration / (n - 1)
    a_amp = 2.0 * amps / amps.max() - 1.0  # scale invariant: the env normalizes the sum
    a_gap = 2.0 * np.diff(times) / gap_max - 1.0
    return np.concatenate([a_amp, a_gap])


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.2])
@pytest.mark.parametrize("name", ["zv", "zvd", "zvdd", "ei"])
def test_residual_vibration_matches_the_shaper_library(name: str, zeta: float) -> None:
    s = shapers.get_shaper(name)(3.0, zeta)
    w = np.linspace(1.0, 6.0, 57)
    mine = residual_vibration(np.asarray(s.amplitudes), np.asarray(s.times), w, zeta)
    ref = shapers.residual_vibration(s, w, zeta)
    np.testing.assert_allclose(mine, ref, rtol=1e-10, atol=1e-13)


@pytest.mark.parametrize(("name", "n"), [("zv", 2), ("zvd", 3), ("zvdd", 4)])
def test_a_classic_shaper_scores_its_worst_band_vibration_and_duration(name: str, n: int) -> None:
    w0 = 3.1321
    env = gym.make(ID, n_impulses=n, band=0.2, duration_weight=0.05, n_band=401).unwrapped
    s = shapers.get_shaper(name)(w0)
    env.reset(seed=0, options={"frequency": w0})
    _, reward, terminated, truncated, info = env.step(_action_for(env, s))
    assert terminated and not truncated
    np.testing.assert_allclose(info["shaper"]["amplitudes"], s.amplitudes, rtol=1e-6)
    np.testing.assert_allclose(info["shaper"]["times"], s.times, rtol=1e-6, atol=1e-9)
    band = np.linspace(0.8 * w0, 1.2 * w0, 401)
    worst = float(np.max(shapers.residual_vibration(s, band)))
    assert info["worst_vibration"] == pytest.approx(worst, rel=1e-5)
    assert info["design_vibration"] < 1e-6
    periods = s.duration * w0 / (2 * math.pi)
    assert reward == pytest.approx(-worst - 0.05 * periods, rel=1e-5)
    # the classic values at +-20 %: ZV 0.309 (at -20 %, |cos(0.4 pi)| = 0.309)
    if name == "zv":
        assert worst == pytest.approx(math.cos(0.4 * math.pi), rel=1e-3)


def test_every_amplitude_zero_is_one_impulse_and_tiny_impulses_are_dropped() -> None:
    env = ShaperDesignEnv(n_impulses=3, min_amplitude=0.01)
    env.reset(seed=1, options={"frequency": 4.0})
    _, _reward, *_, info = env.step(-np.ones(5))
    assert info["shaper"] == {"amplitudes": [1.0], "times": [0.0]}
    assert info["worst_vibration"] == pytest.approx(1.0)
    amps, times = env.shaper_from_action(np.array([1.0, -0.995, 1.0, 0.0, 0.0]))
    assert amps.size == 2 and amps.sum() == pytest.approx(1.0)
    assert times[0] == 0.0 and times[1] == pytest.approx(0.5 * env.max_duration)


def test_draws_come_from_the_training_frequencies_and_seed() -> None:
    env = ShaperDesignEnv(frequencies=[2.0, 5.0])
    seen = {float(env.reset(seed=s)[0][0]) for s in range(20)}
    assert seen == {2.0, 5.0}
    a = ShaperDesignEnv().reset(seed=3)[0]
    b = ShaperDesignEnv().reset(seed=3)[0]
    assert np.array_equal(a, b)


@pytest.mark.parametrize(
    ("kwargs", "word"),
    [
        ({"n_impulses": 1}, "n_impulses"),
        ({"n_impulses": 2.5}, "n_impulses"),
        ({"frequency_range": (0.0, 1.0)}, "frequency_range"),
        ({"frequencies": [9.0]}, "frequencies"),
        ({"damping_range": (0.0, 1.0)}, "damping_range"),
        ({"band": 1.0}, "band"),
        ({"max_duration": float("nan")}, "max_duration"),
        ({"duration_weight": -1.0}, "duration_weight"),
        ({"n_band": 1}, "n_band"),
        ({"min_amplitude": 1.0}, "min_amplitude"),
        ({"render_mode": "human"}, "render_mode"),
    ],
)
def test_invalid_arguments_name_themselves(kwargs: dict, word: str) -> None:
    with pytest.raises(ValueError, match=word):
        ShaperDesignEnv(**kwargs)
    with pytest.raises(TypeError):
        gym.make(ID, bogus=1)


def test_bad_actions_and_options_raise_and_keep_the_episode() -> None:
    env = ShaperDesignEnv(n_impulses=3)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(5))
    with pytest.raises(ValueError, match="frequency"):
        env.reset(options={"frequency": -1.0})
    with pytest.raises(ValueError, match="frequency_range"):
        env.reset(options={"frequency": 100.0})
    with pytest.raises(ValueError, match="unknown reset options"):
        env.reset(options={"swing": 1.0})
    env.reset(seed=0, options={"frequency": 3.0})
    for bad in (np.full(5, np.nan), np.array([np.inf, 0, 0, 0, 0]), np.zeros(4)):
        with pytest.raises(ValueError, match="action"):
            env.step(bad)
    _, reward, terminated, _, info = env.step(np.full(5, 7.0))  # clipped to 1
    assert terminated and math.isfinite(reward)
    assert info["duration"] == pytest.approx(env.max_duration)


def test_passes_the_env_checkers() -> None:
    from gymnasium.utils.env_checker import check_env

    check_env(gym.make(ID).unwrapped, skip_render_check=True)
    sb3 = pytest.importorskip("stable_baselines3.common.env_checker")
    sb3.check_env(ShaperDesignEnv(), warn=True)


@given(
    action=st.lists(
        st.floats(allow_nan=False, allow_infinity=False, width=32), min_size=7, max_size=7
    ),
    frequency=st.floats(2.0, 8.0),
    zeta=st.floats(0.0, 0.3),
)
def test_any_finite_action_gives_a_finite_unity_gain_shaper(action, frequency, zeta):
    env = ShaperDesignEnv(n_impulses=4, damping_range=(0.0, 0.3))
    env.reset(seed=0, options={"frequency": frequency, "damping_ratio": zeta})
    _, reward, terminated, _, info = env.step(np.asarray(action, dtype=np.float32))
    assert terminated and math.isfinite(reward)
    amps, times = info["shaper"]["amplitudes"], info["shaper"]["times"]
    assert sum(amps) == pytest.approx(1.0) and min(amps) >= 0.0
    assert times[0] == 0.0 and bool(np.all(np.diff(times) >= 0.0))
    assert times[-1] <= env.max_duration + 1e-9
    assert 0.0 <= info["worst_vibration"] <= 1.0 + 1e-9
