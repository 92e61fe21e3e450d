"""Residual learned shapers: the wrapper's arithmetic against the baseline policy it corrects."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401
from agents.residual import ResidualCommand, ResidualShaping, build_base_policy
from baselines.evaluation import policy_specs, rollout

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"
CASES = [(PLANAR, "zvd", {}), (TOWER, "mi_zv", {"actuated": ("slew",)})]


def _wrapped(env_id: str, base: str, plant: dict | None = None, **kw):
    env_kwargs = kw.pop("env_kwargs", {})
    nominal = gym.make(env_id, **env_kwargs)
    policy = build_base_policy(env_id, base, nominal)
    env = gym.make(env_id, **{**env_kwargs, **(plant or {})})
    return ResidualShaping(env, policy, **kw), nominal


class _Constant:
    """A stand-in model whose action is fixed (SB3's predict signature)."""

    def __init__(self, value: float, n: int) -> None:
        self.action = np.full(n, value, dtype=np.float32)

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return self.action, None


def _agent(env_id: str, base: str, env_kwargs: dict, value: float, **kw):
    from agents.train import Agent

    nominal = gym.make(env_id, **env_kwargs)
    command = ResidualCommand.for_env(
        build_base_policy(env_id, base, nominal), nominal, kw.get("scale", 0.3),
        kw.get("deadband", 0.01), kw.get("window", 0.4),
    )  # fmt: skip
    return Agent(_Constant(value, len(nominal.unwrapped.actuated)), {}, None, command)


@pytest.mark.parametrize(("env_id", "base", "env_kwargs"), CASES)
def test_a_zero_correction_is_the_baseline_policy_exactly(env_id, base, env_kwargs):
    plant = {**env_kwargs, "cable_length": 0.8}
    nominal = gym.make(env_id, **env_kwargs)
    ref = rollout(gym.make(env_id, **plant), policy_specs(env_id)[base].build(nominal), seed=4)
    # a loaded agent acting on every step of a full episode
    agent = _agent(env_id, base, env_kwargs, 0.0)
    mine = rollout(gym.make(env_id, **plant), agent, seed=4)
    assert mine.metrics == ref.metrics
    # the training wrapper: one window, ending with the residual swing at rest
    wrapped, _ = _wrapped(env_id, base, {"cable_length": 0.8}, env_kwargs=env_kwargs, window=0.4)
    obs, _ = wrapped.reset(seed=4)
    assert obs.shape == wrapped.observation_space.shape
    assert obs[-2] == 1.0 and obs[-1] == 0.0  # after the base command, at its end
    steps = 0
    while True:
        obs, reward, terminated, truncated, info = wrapped.step(np.zeros_like(agent.model.action))
        steps += 1
        if terminated or truncated:
            break
    assert steps == 20  # 0.4 s of 20 ms steps
    # at rest vs the largest amplitude after it: the same up to the integration error
    assert info["residual_swing"] == pytest.approx(ref.metrics["residual_swing"], rel=5e-3)
    err = info["final_position_error"]
    assert err == pytest.approx(ref.metrics["final_position_error"], abs=1e-9)
    assert reward == pytest.approx(-math.degrees(info["residual_swing"]) - 10.0 * err)


def test_corrections_are_scaled_deadbanded_and_windowed():
    wrapped, _ = _wrapped(PLANAR, "zvd", scale=0.2, deadband=0.05, window=0.5)
    cmd = wrapped.command
    wrapped.reset(seed=0)
    assert cmd.after and cmd.in_window
    np.testing.assert_allclose(cmd.combine(np.zeros(1), [1.0]), [0.2])
    np.testing.assert_allclose(cmd.combine(np.zeros(1), [-0.2]), [0.0])  # |0.04| < 0.05
    np.testing.assert_allclose(cmd.combine(np.zeros(1), [9.0]), [0.2])  # clipped action
    np.testing.assert_allclose(cmd.combine(np.full(1, 0.9), [1.0]), [1.0])  # clipped command
    previous = list(wrapped.unwrapped.observation_names).index("trolley.previous_action")
    obs, *_ = wrapped.step([1.0])
    assert obs[previous] == pytest.approx(0.2, abs=1e-6)  # the correction was applied
    # outside the window the action is ignored
    cmd2 = ResidualCommand.for_env(cmd.base, wrapped.env, 0.2, 0.05, 0.5)
    cmd2.reset()
    np.testing.assert_array_equal(cmd2.combine(np.full(1, 0.3), [1.0]), [np.float32(0.3)])


def test_a_full_correction_lasts_the_window_and_the_crane_stops():
    base = _agent(PLANAR, "zvd", {}, 0.0, scale=0.2, window=0.5)
    agent = _agent(PLANAR, "zvd", {}, 1.0, scale=0.2, window=0.5)
    ref = rollout(gym.make(PLANAR), base, seed=2, record_trace=True)
    out = rollout(gym.make(PLANAR), agent, seed=2, record_trace=True)
    assert ref.metrics["move_completed"]
    # it moves on at 0.1 m/s for 0.5 s after the base command, then stops (1 m/s^2):
    # 5 cm past the target, outside the 1 cm of a completed move
    assert out.metrics["final_position_error"] == pytest.approx(0.05, abs=2e-3)
    assert not out.metrics["move_completed"]
    assert out.metrics["move_time"] == pytest.approx(out.time[-1])
    different = np.flatnonzero(np.any(out.actions != ref.actions, axis=1))
    assert different.size == 25  # 0.5 s of 20 ms steps
    np.testing.assert_allclose(out.actions[different], 0.2, atol=1e-6)
    np.testing.assert_array_equal(out.actions[-1], 0.0)  # the command stops


def test_effort_and_weights_enter_the_reward():
    wrapped, _ = _wrapped(
        PLANAR, "zvd", {"cable_length": 0.7}, reward={"swing": 2.0, "position": 0.0, "effort": 1.0}
    )
    wrapped.reset(seed=1)
    _, r_first, *_, info = wrapped.step([1.0])
    assert r_first == pytest.approx(info["reward_terms"]["effort"])
    assert r_first < 0.0  # the action changed from 0 to the correction
    while True:
        _, reward, terminated, truncated, info = wrapped.step([1.0])
        if terminated or truncated:
            break
    amp = math.degrees(info["residual_swing"])
    assert reward == pytest.approx(-2.0 * amp, rel=1e-9)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"scale": 0.0}, "scale"),
        ({"scale": 0.1, "deadband": 0.2}, "deadband"),
        ({"window": 0.0}, "window"),
        ({"reward": {"speed": 1.0}}, "unknown weight"),
        ({"reward": {"swing": -1.0}}, "swing"),
    ],
)
def test_bad_residual_arguments_name_themselves(kwargs, match):
    with pytest.raises(ValueError, match=match):
        _wrapped(PLANAR, "zvd", **kwargs)


def test_bad_actions_raise_and_unknown_bases_are_named():
    wrapped, nominal = _wrapped(PLANAR, "zvd")
    wrapped.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        wrapped.step([math.nan])
    with pytest.raises(ValueError, match="unknown base policy"):
        build_base_policy(PLANAR, "mi_zv", nominal)
    with pytest.raises(ValueError, match="window"):
        ResidualCommand.for_env(wrapped.command.base, nominal, 0.1, 0.0, -1.0)


def test_outcome_reward_charges_swing_in_degrees_error_and_an_unfinished_move():
    from agents.residual import DEFAULT_REWARD, outcome_reward

    w = {**DEFAULT_REWARD, "swing": 2.0, "position": 10.0, "incomplete": 5.0}
    # 0.01 rad = 0.573 deg; 5 mm is a finished move, 2 cm is not
    assert outcome_reward(w, 0.01, 0.005) == pytest.approx(-(2.0 * 0.5729578 + 0.05), rel=1e-6)
    assert outcome_reward(w, 0.01, 0.02) == pytest.approx(-(2.0 * 0.5729578 + 0.2 + 5.0), rel=1e-6)
    batch = outcome_reward(w, np.array([0.0, 0.0]), np.array([0.0099, 0.0101]))
    np.testing.assert_allclose(batch, [-0.099, -0.101 - 5.0])
    assert isinstance(outcome_reward(DEFAULT_REWARD, 0.0, 0.0), float)


def test_a_reference_end_window_opens_when_the_raw_reference_ends_during_the_shaped_tail():
    env, nominal = gym.make(PLANAR), gym.make(PLANAR)
    base = build_base_policy(PLANAR, "zvd", nominal)
    window = 1.0
    cmd = ResidualCommand.for_env(base, env, 0.3, 0.0, window, start="reference_end")
    names = list(env.unwrapped.observation_names)
    left, now = names.index("reference_time_left"), names.index("time")
    obs, _ = env.reset(seed=0)
    cmd.reset()
    first_zero = corrected = base_end = None
    steps_corrected, start = 0, True
    for _ in range(2000):
        b = cmd.base_action(obs, start)
        start = False
        if first_zero is None and obs[left] == 0.0:
            first_zero = float(obs[now])
        if cmd.after and base_end is None:
            base_end = float(obs[now])
        action = cmd.combine(b, np.ones(1))
        if not np.array_equal(action, np.clip(b, -1, 1).astype(np.float32)):
            steps_corrected += 1
            corrected = float(obs[now]) if corrected is None else corrected
            assert cmd.opened and cmd.observation(obs, b)[-2] == 1.0
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    # it opens on the first step without reference, while ZVD's tail (one period) still runs
    assert corrected == first_zero
    assert base_end > first_zero + 0.9 * window
    assert steps_corrected == round(window / env.unwrapped.control_dt)
    with pytest.raises(ValueError, match="start must be one of"):
        ResidualCommand.for_env(base, env, 0.3, 0.0, window, start="midway")
