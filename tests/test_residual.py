"""Residual learned shapers: the wrapper's arithmetic against the baseline policy it corrects."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401
from agents.residual import ResidualCommand, ResidualShaping, build_base_policy
from baselines.evaluate import policy_specs, rollout

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"


def _wrapped(env_id: str, base: str, plant: dict | None = None, **kw):
    nominal = gym.make(env_id, **kw.pop("env_kwargs", {}))
    policy = build_base_policy(env_id, base, nominal)
    env = gym.make(env_id, **{**dict(nominal.unwrapped.spec.kwargs), **(plant or {})})
    return ResidualShaping(env, policy, **kw), nominal


@pytest.mark.parametrize(
    ("env_id", "base", "env_kwargs"),
    [(PLANAR, "zvd", {}), (TOWER, "mi_zv", {"actuated": ("slew",)})],
)
def test_a_zero_correction_is_the_baseline_policy_exactly(env_id, base, env_kwargs):
    plant = {"cable_length": 0.8}
    wrapped, nominal = _wrapped(env_id, base, plant, env_kwargs=env_kwargs, scale=0.3)
    # the baseline alone, through the evaluation harness's rollout
    spec = policy_specs(env_id)[base]
    ref_env = gym.make(env_id, **{**env_kwargs, **plant})
    ref = rollout(ref_env, spec.build(nominal), seed=4)
    n_act = len(env_kwargs.get("actuated", ("trolley",)))
    obs, _ = wrapped.reset(seed=4)
    assert obs.shape == wrapped.observation_space.shape
    while True:
        obs, reward, terminated, truncated, info = wrapped.step(np.zeros(n_act))
        assert math.isfinite(reward)
        if terminated or truncated:
            break
    assert info["episode_metrics"] == ref.metrics


def test_corrections_are_scaled_deadbanded_windowed_and_stop_exactly():
    wrapped, _ = _wrapped(PLANAR, "zvd", scale=0.2, deadband=0.05, window=0.5)
    cmd = wrapped.command
    obs, _ = wrapped.reset(seed=0)
    base = wrapped._base
    # during the base command the correction is off by default
    np.testing.assert_array_equal(cmd.combine(base, [1.0]), base.astype(np.float32))
    while not cmd.after:
        obs, *_ = wrapped.step([0.0])
    assert obs[-2] == 1.0 and obs[-1] == 0.0  # after flag, time since the end
    np.testing.assert_allclose(cmd.combine(np.zeros(1), [1.0]), [0.2])
    np.testing.assert_allclose(cmd.combine(np.zeros(1), [-0.2]), [0.0])  # |0.04| < 0.05
    np.testing.assert_allclose(cmd.combine(np.zeros(1), [9.0]), [0.2])  # clipped action
    # full corrections for the window, then nothing: the crane comes to rest
    previous = list(wrapped.unwrapped.observation_names).index("trolley.previous_action")
    actions = []
    for _ in range(60):
        obs, _, terminated, truncated, info = wrapped.step([1.0])
        actions.append(obs[previous])
    end = wrapped.command._end
    assert wrapped.command._now - end >= 0.5
    assert actions[0] == pytest.approx(0.2, abs=1e-6)
    assert actions[-1] == 0.0
    while not (terminated or truncated):
        obs, _, terminated, truncated, info = wrapped.step([1.0])
    m = info["episode_metrics"]
    assert m["move_completed"]
    assert m["move_time"] <= end + 0.5 + 0.25  # the window plus the drive's stop (0.1 m/s)


def test_reward_weights_the_swing_after_the_base_command():
    wrapped, _ = _wrapped(
        PLANAR, "zvd", {"cable_length": 0.7},
        reward={"swing_during": 0.0, "swing_after": 3.0, "position": 0.0, "effort": 0.0},
    )  # fmt: skip
    wrapped.reset(seed=1)
    during = after = 0.0
    while True:
        was_after = wrapped.command.after
        _, reward, terminated, truncated, info = wrapped.step([0.0])
        dt = wrapped.unwrapped.control_dt
        amp = math.degrees(info["swing_amplitude"])
        expected = -3.0 * amp * amp * dt if was_after else 0.0
        assert reward == pytest.approx(expected, rel=1e-9, abs=1e-15)
        if was_after:
            after += reward
        else:
            during += reward
        if terminated or truncated:
            break
    assert during == 0.0 and after < 0.0


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"scale": 0.0}, "scale"),
        ({"scale": 0.1, "deadband": 0.2}, "deadband"),
        ({"window": -1.0}, "window"),
        ({"reward": {"speed": 1.0}}, "unknown factor"),
        ({"reward": {"motion": -1.0}}, "motion"),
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


def test_residual_command_checks_its_layout():
    env = gym.make(PLANAR)
    base = build_base_policy(PLANAR, "zv", env)
    cmd = ResidualCommand.for_env(base, env, 0.1, 0.0, 0.0)
    assert cmd.n_actions == 1 and cmd.window == 0.0
