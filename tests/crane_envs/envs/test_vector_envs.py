"""Native vector envs: the vector API contract and exact agreement with N single envs.

The reference is gymnasium's own ``SyncVectorEnv`` over the single envs (the
same ids through ``gymnasium.make``), which runs the single envs' code and
gymnasium's autoreset and info layout: for the same seeds every observation,
reward, flag and info must be identical, bit for bit, across autoresets. The
physics is one compiled kernel per model for both (a single env steps a batch
of one), so what this checks is the vector env's own layer: its batching of
observations, rewards, autoresets, seeds and infos.
"""

from __future__ import annotations

import copy
import math
import pickle
import re

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.vector import AutoresetMode

import crane_envs  # noqa: F401
from crane_envs.envs.planar import PlanarCraneVectorEnv
from crane_envs.envs.tower import TowerCraneVectorEnv
from crane_envs.physics.jit import jit

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"
# short episodes so that every case goes through autoresets; the default drive
# is acceleration-limited (the realistic one), the lagged one has a time constant
CASES = [
    (PLANAR, {"episode_duration": 0.6}),
    (PLANAR, {"damping_ratio": 0.05, "hoist": True, "episode_duration": 0.7}),
    (
        PLANAR,
        {
            "double_pendulum": True,
            "hoist": True,
            "actuated": ("trolley", "hoist"),
            "damping_ratio": 0.03,
            "episode_duration": 0.5,
        },
    ),
    (PLANAR, {"two_drives": True, "ideal_drive": True, "episode_duration": 0.4}),
    (PLANAR, {"drive_time_constant": 0.1, "damping_ratio": 0.02, "episode_duration": 0.4}),
    (TOWER, {"episode_duration": 0.6}),
    (
        TOWER,
        {
            "actuated": ("base_x", "base_y", "slew", "trolley", "hoist"),
            "base_direction": "random",
            "slew_distance": (0.2, 1.0),
            "trolley_distance": (0.1, 0.4),
            "hoist_distance": (0.1, 0.4),
            "ideal_drive": True,
            "damping_ratio": 0.05,
            "episode_duration": 0.5,
        },
    ),
    (
        # the acceleration-limited drives, all five driven
        TOWER,
        {
            "actuated": ("base_x", "base_y", "slew", "trolley", "hoist"),
            "base_direction": "random",
            "episode_duration": 0.8,
        },
    ),
    (
        TOWER,
        {
            "physics_dt": 0.005,
            "drive_time_constant": 0.1,
            "damping_ratio": 0.02,
            "episode_duration": 0.5,
        },
    ),
]
N = 3


def native(env_id, n=N, **kwargs):
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kwargs)


def sync(env_id, n=N, **kwargs):
    return gym.make_vec(env_id, num_envs=n, vectorization_mode="sync", **kwargs)


def assert_infos_equal(a, b, where=""):
    assert sorted(a) == sorted(b), (where, sorted(a), sorted(b))
    for key in a:
        x, y = a[key], b[key]
        if isinstance(x, dict):
            assert_infos_equal(x, y, f"{where}.{key}")
        else:
            x, y = np.asarray(x), np.asarray(y)
            assert x.dtype == y.dtype, (where, key, x.dtype, y.dtype)
            assert x.tolist() == y.tolist(), (where, key, x, y)


def run_both(env_id, kwargs, seed, steps, low=-1.5, high=1.5, options=None):
    vec, ref = native(env_id, **kwargs), sync(env_id, **kwargs)
    assert vec.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    obs, info = vec.reset(seed=seed, options=options)
    obs_r, info_r = ref.reset(seed=seed, options=options)
    assert obs.tobytes() == obs_r.tobytes()
    assert_infos_equal(info, info_r, "reset")
    rng = np.random.default_rng(seed)
    ends, reasons = 0, set()
    for t in range(steps):
        actions = rng.uniform(low, high, vec.action_space.shape).astype(np.float32)
        out, out_r = vec.step(actions), ref.step(actions)
        assert out[0].tobytes() == out_r[0].tobytes(), t
        for k in (1, 2, 3):
            assert out[k].dtype == out_r[k].dtype
            assert out[k].tolist() == out_r[k].tolist(), (t, k)
        assert_infos_equal(out[4], out_r[4], f"step {t}")
        assert np.isfinite(out[0]).all() and np.isfinite(out[1]).all()
        ends += int(np.sum(out[2] | out[3]))
        if "termination_reason" in out[4]:
            reasons |= set(out[4]["termination_reason"][out[4]["_termination_reason"]])
    vec.close()
    ref.close()
    return ends, reasons


@pytest.mark.parametrize("seed", [0, 11])
@pytest.mark.parametrize("env_id, kwargs", [c for c in CASES if c[0] == PLANAR])
def test_native_vector_env_matches_single_envs_exactly_across_autoresets(env_id, kwargs, seed):
    ends, _ = run_both(env_id, kwargs, seed, 45)
    assert ends >= N  # every env went through at least one autoreset


@pytest.mark.parametrize("seed", [0, 11])
@pytest.mark.parametrize("kwargs", [c[1] for c in CASES if c[0] == TOWER])
def test_tower_vector_env_matches_single_envs_exactly(kwargs, seed):
    ends, _ = run_both(TOWER, kwargs, seed, 45)
    assert ends >= N


def test_planar_rail_end_terminations_match_the_single_envs():
    kwargs = {"move_distance": (2.0, 2.0), "rail_limits": (-1.1, 1.1), "episode_duration": 3.0}
    _, reasons = run_both(PLANAR, kwargs, 5, 120, low=0.9, high=1.0)
    assert "rail_end" in reasons


def test_tower_swing_limit_terminations_match_the_single_envs():
    # a payload started near the cable's reach, whipped by fast slewing
    kwargs = {"episode_duration": 2.0, "slew_max_speed": 2.0, "slew_max_acceleration": 20.0}
    options = {"swing": (0.0, 1.1, 0.0, 3.0)}
    _, reasons = run_both(TOWER, kwargs, 2, 60, low=-1.0, high=1.0, options=options)
    assert "swing_limit" in reasons


def test_seed_lists_and_unseeded_resets_follow_the_single_envs():
    vec, ref = native(PLANAR), sync(PLANAR)
    seeds = [5, 17, 2]
    assert vec.reset(seed=seeds)[0].tobytes() == ref.reset(seed=seeds)[0].tobytes()
    # a reset without a seed continues each env's generator, as gymnasium's envs do
    assert vec.reset()[0].tobytes() == ref.reset()[0].tobytes()
    single = gym.make(PLANAR)
    first = single.reset(seed=17)[0]
    assert native(PLANAR).reset(seed=[5, 17, 2])[0][1].tobytes() == first.tobytes()
    with pytest.raises(ValueError, match="seed"):
        vec.reset(seed=[1, 2])


@pytest.mark.parametrize("env_id", [PLANAR, TOWER])
def test_vector_api_contract_spaces_shapes_and_dtypes(env_id):
    vec = native(env_id, 4)
    single = gym.make(env_id)
    assert vec.num_envs == 4
    assert vec.single_observation_space == single.observation_space
    assert vec.single_action_space == single.action_space
    assert vec.observation_space.shape == (4, *single.observation_space.shape)
    assert vec.action_space.shape == (4, *single.action_space.shape)
    obs, info = vec.reset(seed=0)
    assert obs.dtype == np.float32 and obs in vec.observation_space
    assert info["swing_amplitude"].shape == (4,) and info["_swing_amplitude"].all()
    vec.action_space.seed(0)
    obs, reward, terminated, truncated, info = vec.step(vec.action_space.sample())
    assert obs.shape == (4, *single.observation_space.shape) and obs.dtype == np.float32
    assert obs in vec.observation_space
    assert reward.shape == (4,) and reward.dtype == np.float64
    assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
    assert set(info["reward_terms"]) >= {"swing", "position", "effort"}
    # the same seed gives the same data; returned arrays are the caller's
    again = native(env_id, 4)
    assert data_equivalence(again.reset(seed=0), vec.reset(seed=0), exact=True)
    obs, _ = vec.reset(seed=0)
    obs[:] = np.nan
    assert np.isfinite(vec.step(np.zeros(vec.action_space.shape, np.float32))[0]).all()
    vec.close()
    assert vec.closed
    fresh = native(env_id)
    with pytest.raises(RuntimeError, match="reset"):
        fresh.step(np.zeros(fresh.action_space.shape, np.float32))


@pytest.mark.parametrize("env_id", [PLANAR, TOWER])
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_actions_raise_naming_actions_and_leave_every_env_unchanged(env_id, bad):
    vec, twin = native(env_id), native(env_id)
    for v in (vec, twin):
        v.reset(seed=1)
        v.step(np.full(v.action_space.shape, 0.7, np.float32))
    actions = np.full(vec.action_space.shape, -0.3, np.float32)
    poisoned = actions.copy()
    poisoned[1, 0] = bad
    with pytest.raises(ValueError, match=r"actions must be finite; envs \[1\]"):
        vec.step(poisoned)
    a, b = vec.step(actions), twin.step(actions)
    assert a[0].tobytes() == b[0].tobytes() and a[1].tolist() == b[1].tolist()


@pytest.mark.parametrize(
    "actions",
    [
        np.zeros((N + 1, 1)),
        np.zeros(N),
        [["a"]] * N,
        np.zeros((N, 1), dtype=complex),
        None,
        [[True]] * N,
        np.array([[True]] * N, dtype=object),
    ],
)
def test_malformed_actions_raise_naming_actions(actions):
    vec = native(PLANAR)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match="actions must be an array of real numbers"):
        vec.step(actions)


def test_actions_of_any_real_numbers_are_taken_as_the_single_envs_take_them():
    # Python ints and floats, mixed, in lists or object arrays: as a float array
    vec, ref = native(PLANAR), sync(PLANAR)
    vec.reset(seed=4)
    ref.reset(seed=4)
    for actions in ([[1], [0.25], [-1]], np.array([[1], [0.5], [-0.25]], dtype=object)):
        a, b = vec.step(actions), ref.step(np.asarray(actions, dtype=np.float64))
        assert a[0].tobytes() == b[0].tobytes() and a[1].tolist() == b[1].tolist()
    # the single env: the same as its float32 array fast path
    single, twin = gym.make(PLANAR), gym.make(PLANAR)
    single.reset(seed=0)
    twin.reset(seed=0)
    for action in ([1], np.array([0.5], dtype=object), (0,)):
        a, b = single.step(action), twin.step(np.asarray(action, dtype=np.float32))
        assert a[0].tobytes() == b[0].tobytes() and a[1] == b[1]


@pytest.mark.parametrize("num_envs", [0, -2, 1.5, True, "4"])
def test_bad_num_envs_raise_naming_num_envs(num_envs):
    with pytest.raises(ValueError, match="num_envs"):
        PlanarCraneVectorEnv(num_envs=num_envs)


def test_bad_env_arguments_raise_as_for_the_single_env():
    with pytest.raises(ValueError, match="cable_length"):
        native(PLANAR, cable_length=-1.0)
    with pytest.raises(TypeError):
        native(TOWER, no_such_argument=1)


def test_clipped_actions_are_counted_per_env():
    vec = native(PLANAR, 2, episode_duration=0.2)
    vec.reset(seed=0)
    actions = np.array([[5.0], [0.5]], np.float32)
    for _ in range(10):
        *_, info = vec.step(actions)
    metrics = info["episode_metrics"]
    assert metrics["_clipped_steps"].all()
    assert metrics["clipped_steps"].tolist() == [10, 0]


@pytest.mark.parametrize("env_id", [PLANAR, TOWER])
@pytest.mark.parametrize("clone", [pickle.loads, copy.deepcopy])
def test_vector_env_pickles_and_deep_copies_mid_episode_and_continues_identically(env_id, clone):
    vec = native(env_id, episode_duration=0.4, damping_ratio=0.02)
    vec.reset(seed=3)
    rng = np.random.default_rng(1)
    for _ in range(7):
        vec.step(rng.uniform(-1, 1, vec.action_space.shape).astype(np.float32))
    twin = clone(pickle.dumps(vec)) if clone is pickle.loads else clone(vec)
    for t in range(25):  # past an autoreset
        actions = rng.uniform(-1, 1, vec.action_space.shape).astype(np.float32)
        a, b = vec.step(actions), twin.step(actions)
        assert a[0].tobytes() == b[0].tobytes(), t
        assert a[1].tolist() == b[1].tolist(), t


def test_reset_mask_resets_only_those_envs():
    vec, ref = native(PLANAR), sync(PLANAR)
    vec.reset(seed=4)
    ref.reset(seed=4)
    actions = np.full(vec.action_space.shape, 0.4, np.float32)
    vec.step(actions)
    ref.step(actions)
    mask = np.array([False, True, False])
    a, info = vec.reset(options={"reset_mask": mask})
    b, _ = ref.reset(options={"reset_mask": mask.copy()})
    assert a.tobytes() == b.tobytes()
    assert info["_swing_amplitude"].tolist() == [False, True, False]
    assert vec.step(actions)[0].tobytes() == ref.step(actions)[0].tobytes()
    with pytest.raises(ValueError, match="reset_mask"):
        vec.reset(options={"reset_mask": [True, False, True]})


def _maths_loop(x, y, out):
    for i in range(x.shape[0]):
        out[0, i], out[1, i] = math.cos(x[i]), math.sin(x[i])
        out[2, i], out[3, i] = math.atan2(y[i], x[i]), math.acos(math.sin(y[i]))
        out[4, i] = math.sqrt(abs(x[i]))
        out[5, i], out[6, i] = math.exp(-abs(y[i])), math.log(abs(y[i]))


def test_the_kernels_maths_functions_are_pythons_bit_for_bit():
    # the kernels call the C library's functions, as Python's math does: a model
    # compiled by numba gives what the same model interpreted by Python gives
    # (math.hypot is CPython's own algorithm, not the C library's: the kernels avoid it)
    rng = np.random.default_rng(6)
    y = rng.standard_normal(20_000) * 10.0 ** rng.uniform(-4, 2, 20_000)
    x = rng.standard_normal(20_000) * 10.0 ** rng.uniform(-4, 2, 20_000)
    got = np.empty((7, x.size))
    jit(_maths_loop)(x, y, got)
    want = np.empty_like(got)
    _maths_loop(x, y, want)  # (interpreted: Python's math)
    assert got.tobytes() == want.tobytes()


@pytest.mark.parametrize("cls", [PlanarCraneVectorEnv, TowerCraneVectorEnv])
def test_vector_envs_are_registered_as_vector_entry_points(cls):
    env_id = PLANAR if cls is PlanarCraneVectorEnv else TOWER
    assert isinstance(native(env_id, 2), cls)


def test_bench_prints_the_vector_columns(capsys):
    from crane_envs.bench.envs import main

    main(["--steps", "200", "--rounds", "1", "--sizes", "8", "--envs", PLANAR, "--no-accuracy"])
    out = capsys.readouterr().out
    assert "| PlanarCrane-v0 |" in out and "N=8" in out
    row = next(line for line in out.splitlines() if line.startswith("| PlanarCrane-v0"))
    assert row.count("x)") == 2  # single and N=8, each with its ratio
    assert re.search(r"Untimed warm-up before the rounds .*: PlanarCrane-v0 \d+\.\d s\.", out)


# ------------------------------------------------------------------ SB3 adapter
def test_sb3_adapter_converts_next_step_autoreset_to_same_step():
    pytest.importorskip("stable_baselines3")
    from agents.vec_env import NativeVecEnv

    kwargs = {"episode_duration": 0.3}
    adapter = NativeVecEnv(native(PLANAR, **kwargs))
    twin = native(PLANAR, **kwargs)  # stepped by hand with gymnasium's semantics
    adapter.seed(8)
    obs = adapter.reset()
    assert obs.tobytes() == twin.reset(seed=8)[0].tobytes()
    rng = np.random.default_rng(3)
    ends = 0
    for _ in range(40):
        actions = rng.uniform(-1, 1, (N, 1)).astype(np.float32)
        adapter.step_async(actions)
        obs, rewards, dones, infos = adapter.step_wait()
        final, r, term, trunc, _ = twin.step(actions)
        assert rewards.tolist() == r.astype(np.float32).tolist()
        assert dones.tolist() == (term | trunc).tolist()
        if dones.any():
            ends += int(dones.sum())
            # gymnasium resets those envs on its next step (their actions ignored)
            reset_obs, *_ = twin.step(actions)
        for i in range(N):
            if dones[i]:
                assert infos[i]["terminal_observation"].tobytes() == final[i].tobytes()
                assert infos[i]["TimeLimit.truncated"] == bool(trunc[i] and not term[i])
                assert infos[i]["episode"]["l"] == 15
                assert "residual_swing" in infos[i]["episode_metrics"]
                assert obs[i].tobytes() == reset_obs[i].tobytes()
            else:
                assert obs[i].tobytes() == final[i].tobytes()
                assert "terminal_observation" not in infos[i]
        if dones.any():
            break
    assert ends > 0
    adapter.close()


def test_train_uses_the_native_vector_env_when_asked(tmp_path):
    pytest.importorskip("stable_baselines3")
    from agents.train import train

    hyper = {"vec_env": "native", "randomize": {}, "residual": None, "n_envs": 2,
             "n_steps": 32, "batch_size": 32, "n_epochs": 1, "normalize": False}  # fmt: skip
    result = train(
        "ppo", PLANAR, 0, timesteps=64, hyperparams=hyper, out=tmp_path, eval_freq=10**9,
        eval_episodes=1, checkpoint_freq=10**9, progress=False,
    )  # fmt: skip
    assert result.timesteps >= 64
    with pytest.raises(ValueError, match="vec_env"):
        train("ppo", PLANAR, 0, timesteps=64, hyperparams={**hyper, "vec_env": "async"},
              out=tmp_path, progress=False)  # fmt: skip


def test_many_planar_cranes_follow_the_single_envs_exactly():
    many_cranes_follow_the_single_envs(PLANAR)


def test_many_tower_cranes_follow_the_single_envs_exactly():
    many_cranes_follow_the_single_envs(TOWER)


def many_cranes_follow_the_single_envs(env_id):
    # at N = 64 the batched fast paths (every drive ramping, some cruising or
    # reaching their command, the smooth tower substep) meet mixed cases
    vec, ref = native(env_id, n=64), sync(env_id, n=64)
    obs, _ = vec.reset(seed=3)
    assert obs.tobytes() == ref.reset(seed=3)[0].tobytes()
    rng = np.random.default_rng(3)
    for t in range(25):
        actions = rng.choice([-1.0, -0.3, 0.0, 0.02, 1.0], vec.action_space.shape)
        actions = (actions * rng.uniform(0.9, 1.0, actions.shape)).astype(np.float32)
        out, out_r = vec.step(actions), ref.step(actions)
        assert out[0].tobytes() == out_r[0].tobytes(), t
        assert out[1].tolist() == out_r[1].tolist(), t
        assert_infos_equal(out[4], out_r[4], f"step {t}")


def test_ppo_bench_trains_with_the_envs_own_config_on_both_sides():
    pytest.importorskip("stable_baselines3")
    from agents.bench import bench_config, config_minibatches, ppo_timing
    from agents.train import load_config

    cfg = bench_config(TOWER, 64)
    own = load_config("ppo", TOWER)
    # the env's block (not only `default`), for the N measured, without the two
    # blocks the native vector env cannot take
    assert cfg["env_kwargs"] == own["env_kwargs"] == {"actuated": ["slew"]}
    assert (cfg["n_steps"], cfg["gamma"], cfg["learning_rate"]) == (1024, 0.99, 0.0001)
    assert cfg["n_envs"] == 64 and cfg["randomize"] == {} and cfg["residual"] is None
    assert bench_config(TOWER, 8, {"n_steps": 16})["n_steps"] == 16
    with pytest.raises(ValueError, match="kind"):
        ppo_timing(TOWER, 2, "async", 1)
    # a K-th of each rollout per minibatch, checked
    assert bench_config(TOWER, 64, minibatches=4)["batch_size"] == 64 * 1024 // 4
    with pytest.raises(ValueError, match="minibatches"):
        bench_config(TOWER, 64, minibatches=0)
    # the config's own minibatches per rollout: its 32 envs x n_steps over batch_size
    assert (own["n_envs"], own["n_steps"], own["batch_size"]) == (32, 1024, 256)
    assert config_minibatches(TOWER) == 128 and config_minibatches(PLANAR) == 8
    assert config_minibatches(TOWER, {"n_steps": 512}) == 64
    kept = bench_config(TOWER, 64, minibatches=config_minibatches(TOWER))
    assert kept["batch_size"] == 64 * 1024 // 128


def test_ppo_timing_splits_the_updates_from_the_whole_learn():
    pytest.importorskip("stable_baselines3")
    from agents.bench import ppo_timing

    small = {"n_steps": 32, "batch_size": 16, "n_epochs": 2, "policy_kwargs": {"net_arch": [8]}}
    rate, update = ppo_timing(TOWER, 2, "native", 2, overrides=small)
    # the updates are part of each env step's time, not all of it (collection is the rest)
    assert 0.0 < update < 1.0 / rate


@pytest.mark.parametrize(
    "env_id, kwargs",
    [
        (PLANAR, {"move_distance": (0.0, 0.0)}),
        (TOWER, {"ideal_drive": True, "base_distance": (0.0, 0.0)}),
        (TOWER, {"base_distance": (0.0, 0.0), "slew_angle": -0.0}),
    ],
)
def test_negative_zero_actions_on_still_cranes_match_the_single_envs(env_id, kwargs):
    # a still crane commanded -0.0 (beside a moving one): the planar model profiles
    # its drive (the velocity takes the command's sign), the tower model skips it
    vec, ref = native(env_id, n=2, **kwargs), sync(env_id, n=2, **kwargs)
    vec.reset(seed=0)
    ref.reset(seed=0)
    for actions in ([[-0.0], [-0.0]], [[-0.0], [0.5]], [[0.0], [-0.0]]):
        a = np.array(actions, np.float32)
        for _ in range(2):
            assert vec.step(a)[0].tobytes() == ref.step(a)[0].tobytes()
