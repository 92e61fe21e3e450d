"""Residual episodes on the native vector envs against the single-env wrapper they batch.

The reference is :class:`agents.residual.ResidualShaping` over one
:class:`~crane_envs.wrappers.DomainRandomization` env per crane, each reset
with that crane's seed and the move of crane 0 (``move_options``): for the
same actions every crane's rewards, episode ends and outcome (swing left,
position error) must be those of its single wrapper, bit for bit, over
several episodes. The batched physics and the plant draws are checked
against the single envs elsewhere (``tests/crane_envs/envs``); what this
checks is the residual layer: the window, the base command, the absorbing
ends and the reward.
"""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

import crane_envs  # noqa: F401
from agents.residual import ResidualShaping, build_base_policy, correction_settings
from agents.vec_env import make_native_residual_vec_env
from crane_envs.wrappers import DomainRandomization

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"
CASES = [
    (
        PLANAR,
        {},
        {"frequency_error": (-0.3, 0.3), "payload_mass": (0.5, 2.0)},
        {"base": "zvd", "scale": 0.3, "deadband": 0.01, "window": 0.4},
    ),
    (
        PLANAR,
        {"wind_speed": 2.0, "turbulence": "kaimal", "turbulence_intensity": 0.3},
        {"frequency_error": (-0.2, 0.2), "wind_direction": (-3.0, 3.0)},
        {
            "base": "zv",
            "scale": 0.5,
            "deadband": 0.0,
            "window": 0.6,
            "reward": {"effort": 0.1, "incomplete": 3.0},
        },
    ),
    (
        PLANAR,
        {},
        {"frequency_error": (-0.3, 0.3), "wind_speed": (0.0, 2.0)},
        {
            "base": "zvd",
            "scale": 0.5,
            "window": 2.0,
            "start": "reference_end",
            "reward": {"incomplete": 2.0},
        },
    ),
    (
        TOWER,
        {"actuated": ("slew",)},
        {"frequency_error": (-0.2, 0.2), "damping_ratio": (0.0, 0.05)},
        {"base": "robust_slew", "scale": 0.2, "deadband": 0.01, "window": 0.5},
    ),
]


def references(env_id, env_kwargs, ranges, residual, n):
    nominal = gym.make(env_id, **env_kwargs)
    out = []
    for _ in range(n):
        base = build_base_policy(env_id, residual["base"], nominal)
        env = DomainRandomization(env_id, ranges, **env_kwargs)
        out.append(
            ResidualShaping(
                env, base, **correction_settings(residual), reward=residual.get("reward")
            )
        )
    return out


@pytest.mark.parametrize("env_id, env_kwargs, ranges, residual", CASES)
def test_native_residual_episodes_match_the_single_wrapper_exactly(
    env_id, env_kwargs, ranges, residual
):
    n, seed = 3, 4
    vec = make_native_residual_vec_env(env_id, n, seed, residual, ranges, **env_kwargs)
    refs = references(env_id, env_kwargs, ranges, residual, n)

    def reset_refs(first):
        obs = [refs[0].reset(seed=seed if first else None)[0]]
        move = dict(refs[0].env.unwrapped.env.move_options)
        for i in range(1, n):
            obs.append(refs[i].reset(seed=seed + i if first else None, options=move)[0])
        return np.array(obs)

    assert vec.observation_space == refs[0].observation_space
    obs = vec.reset()
    obs_r = reset_refs(True)
    assert obs.tobytes() == obs_r.tobytes()
    rng = np.random.default_rng(0)
    episodes, steps = 0, 0
    live = np.ones(n, dtype=bool)
    while episodes < 3:
        actions = rng.uniform(-1, 1, (n, *vec.action_space.shape)).astype(np.float32)
        vec.step_async(actions)
        obs, rewards, dones, infos = vec.step_wait()
        steps += 1
        for i in range(n):
            if not live[i]:  # its episode ended: the absorbing state pays nothing
                assert rewards[i] == 0.0
                continue
            o, r, terminated, truncated, info = refs[i].step(actions[i])
            assert rewards[i] == np.float32(r), (steps, i)
            if terminated or truncated:
                live[i] = False
                last = (o, info)
                if dones[i]:
                    assert infos[i]["terminal_observation"].tobytes() == last[0].tobytes()
                    assert infos[i]["residual_swing"] == info["residual_swing"]
                    assert infos[i]["final_position_error"] == info["final_position_error"]
            else:
                assert obs[i].tobytes() == o.tobytes(), (steps, i)
        if dones.any():
            assert dones.all()  # every crane's episode ends on the same step
            assert not live.any()
            episodes += 1
            live[:] = True
            assert obs.tobytes() == reset_refs(False).tobytes()
    assert steps > 3 * round(residual["window"] / 0.02) - 3
    vec.close()


def test_every_crane_gets_crane_zeros_move_and_its_own_plant():
    residual = {"base": "zvd", "scale": 0.3, "window": 0.4}
    vec = make_native_residual_vec_env(PLANAR, 4, 1, residual, {"frequency_error": (-0.3, 0.3)})
    vec.reset()
    inner = vec.venv
    moves = [inner._crane(i).move_options for i in range(4)]
    lengths = [inner._crane(i).config.cable_length for i in range(4)]
    assert all(m == moves[0] for m in moves)
    assert len(set(lengths)) == 4
    vec.close()


def test_bad_residual_settings_raise_naming_them():
    with pytest.raises(ValueError, match="window"):
        make_native_residual_vec_env(PLANAR, 2, 0, {"base": "zvd", "window": 0.0})
    with pytest.raises(ValueError, match="reward has unknown weight"):
        make_native_residual_vec_env(PLANAR, 2, 0, {"base": "zvd", "reward": {"speed": 1.0}})
    with pytest.raises(ValueError, match="unknown base policy"):
        make_native_residual_vec_env(PLANAR, 2, 0, {"base": "nope"})
    vec = make_native_residual_vec_env(PLANAR, 2, 0, {"base": "zvd"})
    vec.reset()
    vec.step_async(np.full((2, 1), np.nan, np.float32))
    with pytest.raises(ValueError, match="actions must be finite"):
        vec.step_wait()


def test_train_takes_the_native_path_by_default_with_randomize_and_residual(tmp_path):
    import yaml

    from agents.train import load_agent, train

    hyper = {"n_envs": 4, "n_steps": 20, "batch_size": 40, "n_epochs": 1}
    result = train(
        "ppo", PLANAR, 0, timesteps=160, hyperparams=hyper, out=tmp_path, eval_freq=10**9,
        eval_episodes=1, checkpoint_freq=10**9, progress=False,
    )  # fmt: skip
    assert result.timesteps >= 160
    config = yaml.safe_load((tmp_path / "config.yml").read_text())
    assert config["vec_env"] == "native"
    assert config["randomize"] and config["residual"]  # the yml's planar block
    # the run loads safely and drives a full episode of the nominal env
    env = gym.make(PLANAR)
    agent = load_agent(tmp_path, env)
    obs, _ = env.reset(seed=3)
    agent.reset()
    for _ in range(5000):
        action, _ = agent.predict(obs)
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            break
    assert "episode_metrics" in info
    # the same run on DummyVecEnv where asked; an env without a native vector env refuses native
    dummy = train(
        "ppo", PLANAR, 0, timesteps=80, hyperparams={**hyper, "vec_env": "dummy"},
        out=tmp_path / "dummy", eval_freq=10**9, eval_episodes=1, checkpoint_freq=10**9,
        progress=False,
    )  # fmt: skip
    assert dummy.config["vec_env"] == "dummy"
    with pytest.raises(ValueError, match="no native vector env"):
        train(
            "ppo", "crane_envs/ShaperDesign-v0", 0, timesteps=64,
            hyperparams={"vec_env": "native"}, out=tmp_path / "sd", progress=False,
        )  # fmt: skip


@pytest.mark.parametrize(
    "env_id, kwargs",
    [(PLANAR, {}), (PLANAR, {"hoist": True}), (TOWER, {"actuated": ("slew", "trolley")})],
)
def test_move_options_give_another_env_the_same_move(env_id, kwargs):
    a, b = gym.make(env_id, **kwargs), gym.make(env_id, **kwargs)
    obs_a, info_a = a.reset(seed=1)
    other, _ = b.reset(seed=2)
    names = list(a.unwrapped.observation_names)
    errors = [i for i, m in enumerate(names) if m.endswith(".error")]
    assert not np.array_equal(obs_a[errors], other[errors])  # seeds 1 and 2 draw other moves
    obs_b, info_b = b.reset(seed=2, options=a.unwrapped.move_options)
    assert obs_b[errors].tolist() == obs_a[errors].tolist()
    assert info_b["reference_duration"] == info_a["reference_duration"]
