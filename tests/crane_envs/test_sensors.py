"""Sensor realism wrappers: the corrupted entries, their statistics, order, seeding and vectors.

The references are independent of the wrapper's code: the requested standard
deviations and dropout probability (measured over many samples of a crane at
rest, whose true swing is exactly zero), the resolution of the quantizer
(exact multiples, error at most half a step), the uncorrupted observation
``info["sensor_true_observation"]`` and the plain env's own observations (for
latency and the entries that must pass through), the models' own swing
figures (for the observation's units) and the single wrapper (for the vector
wrapper, bit for bit across autoresets).
"""

from __future__ import annotations

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import crane_envs  # noqa: F401
from crane_envs.sensors import (
    TRUE_OBSERVATION_KEY,
    SensorNoise,
    SensorNoiseVector,
    swing_sensor_entries,
)
from tests._fuzz import fuzz_settings

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"
TWO_MASS = "crane_envs/TwoMassSpringDamper-v0"
BEAM = "crane_envs/BeamSpringMass-v0"
REST = {
    PLANAR: {"distance": 0.0},
    TOWER: {
        "base_distance": 0.0,
        "slew_distance": 0.0,
        "trolley_distance": 0.0,
        "hoist_distance": 0.0,
    },
    TWO_MASS: {"distance": 0.0},
    BEAM: {"distance": 0.0},
}
"""Reset options of a move of length zero: the crane stays at rest with zero swing."""


def names_of(env):
    return env.unwrapped.observation_names


def columns(env):
    angles, rates = swing_sensor_entries(names_of(env))
    return angles, rates


def swing_columns(env):
    angles, rates = columns(env)
    return angles + rates


def run(env, steps, action=None, seed=0, options=None):
    """Observations and true observations of a seeded episode (reset included)."""
    obs, info = env.reset(seed=seed, options=options)
    seen, true = [obs], [info[TRUE_OBSERVATION_KEY]]
    a = np.zeros(env.action_space.shape, np.float32) if action is None else action
    for _ in range(steps):
        obs, _, terminated, truncated, info = env.step(a)
        assert not (terminated or truncated)
        seen.append(obs)
        true.append(info[TRUE_OBSERVATION_KEY])
    return np.array(seen), np.array(true)


# ------------------------------------------------------------------ entries and units
@pytest.mark.parametrize(
    "env_id, kwargs, angles, rates",
    [
        (PLANAR, {}, ["cable.angle"], ["cable.rate"]),
        (
            PLANAR,
            {"double_pendulum": True, "hoist": True},
            ["cable.angle", "rigging.angle"],
            ["cable.rate", "rigging.rate"],
        ),
        (
            TOWER,
            {},
            ["swing.radial", "swing.tangential"],
            ["swing.radial_rate", "swing.tangential_rate"],
        ),
        (TWO_MASS, {}, ["deflection"], ["deflection_rate"]),
        (BEAM, {}, ["deflection"], ["deflection_rate"]),
    ],
)
def test_the_swing_sensor_entries_of_every_env(env_id, kwargs, angles, rates):
    env = SensorNoise(gym.make(env_id, **kwargs), angle_noise=0.01)
    assert env.swing_angle_names == tuple(angles)
    assert env.swing_rate_names == tuple(rates)


def _physical_swing(env_id, model):
    if env_id == PLANAR:
        a, r = model.link_state()
        return [*a, *r]
    if env_id == TOWER:
        return list(model.jib_frame_swing())
    return list(model.deflection)


@pytest.mark.parametrize(
    "env_id, kwargs",
    [(PLANAR, {"double_pendulum": True}), (TOWER, {}), (TWO_MASS, {}), (BEAM, {})],
)
def test_the_observation_carries_the_swing_in_physical_units(env_id, kwargs):
    """Observation unit = physical unit (rad, rad/s; m, m/s): the noise std needs no scale."""
    env = gym.make(env_id, **kwargs)
    env.reset(seed=3)
    base = env.unwrapped
    for _ in range(40):
        obs, *_ = env.step(base.raw_reference_action())
    angles, rates = columns(env)
    physical = np.array(_physical_swing(env_id, base.model), dtype=np.float32)
    assert np.abs(physical).max() > 1e-4  # swinging
    np.testing.assert_array_equal(obs[angles + rates], physical)


# ------------------------------------------------------------------ noise statistics
def _noise_samples_vector(num_envs, steps, angle_noise, rate_noise):
    venv = SensorNoiseVector(
        gym.make_vec(PLANAR, num_envs=num_envs, vectorization_mode="vector_entry_point"),
        angle_noise=angle_noise,
        rate_noise=rate_noise,
    )
    obs, info = venv.reset(seed=11, options=REST[PLANAR])
    actions = np.zeros((num_envs, 1))
    seen, true = [obs], [info[TRUE_OBSERVATION_KEY]]
    for _ in range(steps):
        obs, *_, info = venv.step(actions)
        seen.append(obs)
        true.append(info[TRUE_OBSERVATION_KEY])
    (a,), (r,) = columns(venv)
    seen, true = np.array(seen), np.array(true)
    assert not np.any(true[..., [a, r]])  # the true swing is exactly zero throughout
    return seen[..., a].astype(float), seen[..., r].astype(float)


def _check_white_noise(x, std, rel_tol):
    """Sample std within rel_tol of ``std``, mean ~ 0, no lag-1 correlation (x: (steps, ...))."""
    n = x.size
    measured = float(np.std(x))
    assert measured == pytest.approx(std, rel=rel_tol)
    assert abs(float(np.mean(x))) < 5.0 * std / np.sqrt(n)
    lag = float(np.mean(x[1:] * x[:-1])) / measured**2
    assert abs(lag) < 5.0 / np.sqrt(n)
    return measured


def test_noise_std_on_a_crane_at_rest_is_the_requested_one_vector():
    # 128 cranes x 201 samples = 25728 samples per entry: the sample std's relative
    # standard error is 1 / sqrt(2 n) = 0.44 %; 2.5 % is more than 5 of them
    angle, rate = _noise_samples_vector(128, 200, angle_noise=0.004, rate_noise=0.03)
    _check_white_noise(angle, 0.004, 0.025)
    _check_white_noise(rate, 0.03, 0.025)
    assert abs(float(np.corrcoef(angle.ravel(), rate.ravel())[0, 1])) < 0.03


@pytest.mark.parametrize(
    "env_id, angle_noise, rate_noise",
    [(TOWER, 0.01, 0.2), (TWO_MASS, 0.002, 0.05), (PLANAR, 0.5, 5.0)],
)
def test_noise_std_on_a_crane_at_rest_is_the_requested_one_single(env_id, angle_noise, rate_noise):
    # 2500 samples per entry (5000 over the tower's two): relative standard error <= 1.4 %
    env = SensorNoise(
        gym.make(env_id, episode_duration=100.0), angle_noise=angle_noise, rate_noise=rate_noise
    )
    seen, true = run(env, 2499, seed=5, options=REST[env_id])
    angles, rates = columns(env)
    assert not np.any(true[:, angles + rates])
    _check_white_noise(seen[:, angles].astype(float), angle_noise, 0.06)
    _check_white_noise(seen[:, rates].astype(float), rate_noise, 0.06)


# ------------------------------------------------------------------ quantization
@pytest.mark.parametrize("angle_noise", [0.0, 0.003])
@pytest.mark.parametrize("env_id", [PLANAR, TOWER])
def test_quantization_gives_exact_multiples_of_the_resolution(env_id, angle_noise):
    q = 0.002  # rad; the rates' resolution is q / control_dt
    env = SensorNoise(gym.make(env_id), quantization=q, angle_noise=angle_noise)
    env.reset(seed=2)
    action = env.unwrapped.raw_reference_action()
    seen, true = run(env, 150, action=action, seed=2)
    dt = env.unwrapped.control_dt
    angles, rates = columns(env)
    for cols, step in ((angles, q), (rates, q / dt)):
        values = seen[:, cols].astype(float)
        k = np.round(values / step)
        np.testing.assert_array_equal(seen[:, cols], (k * step).astype(np.float32))
        assert len(np.unique(k)) >= 5  # a moving crane crosses several levels
        if angle_noise == 0.0:  # nearest multiple: at most half a step (and float32) off
            err = np.abs(values - true[:, cols].astype(float))
            assert err.max() <= 0.5 * step * (1 + 1e-6) + 1e-7


# ------------------------------------------------------------------ latency
@pytest.mark.parametrize("k", [0, 1, 4])
def test_latency_delays_the_swing_entries_by_k_steps(k):
    env = SensorNoise(gym.make(PLANAR, double_pendulum=True), latency=k)
    env.reset(seed=4)
    action = env.unwrapped.raw_reference_action()
    angles, rates = columns(env)
    swing = angles + rates
    other = [i for i in range(len(names_of(env))) if i not in swing]
    for episode in range(2):  # the buffer restarts with each episode
        seen, true = run(env, 40, action=action, seed=4 + episode)
        assert np.abs(true[:, swing]).max() > 1e-3
        for t in range(len(seen)):
            np.testing.assert_array_equal(seen[t, swing], true[max(t - k, 0), swing])
            np.testing.assert_array_equal(seen[t, other], true[t, other])


def test_latency_is_applied_last_to_the_same_draws():
    """Noise, quantization and dropout then latency: the k-step output is the 0-step one, late."""
    kwargs = {"angle_noise": 0.01, "rate_noise": 0.1, "quantization": 0.001, "dropout": 0.3}
    k = 3
    action = np.array([0.6], np.float32)
    late, _ = run(SensorNoise(gym.make(PLANAR), latency=k, **kwargs), 60, action, seed=9)
    now, _ = run(SensorNoise(gym.make(PLANAR), latency=0, **kwargs), 60, action, seed=9)
    swing = swing_columns(SensorNoise(gym.make(PLANAR), **kwargs))
    delayed = np.concatenate([np.repeat(now[:1], k, axis=0), now[:-k]])
    np.testing.assert_array_equal(late[:, swing], delayed[:, swing])


# ------------------------------------------------------------------ dropout
@pytest.mark.parametrize("p", [0.1, 0.3])
def test_dropout_holds_the_last_sample_at_the_requested_rate(p):
    env = SensorNoise(
        gym.make(PLANAR, episode_duration=100.0), angle_noise=0.01, rate_noise=0.1, dropout=p
    )
    steps = 3000
    seen, _ = run(env, steps, seed=6, options=REST[PLANAR])
    swing = swing_columns(env)
    held = np.all(seen[1:, swing] == seen[:-1, swing], axis=1)
    # a held sample repeats every swing entry at once (one packet); fresh noise never repeats
    assert np.array_equal(held, np.any(seen[1:, swing] == seen[:-1, swing], axis=1))
    measured = float(np.mean(held))
    # binomial standard error sqrt(p (1 - p) / n) <= 0.0084
    assert measured == pytest.approx(p, abs=0.03)
    # drops are independent: a drop follows a drop with probability p too
    again = float(np.mean(held[1:][held[:-1]]))
    assert again == pytest.approx(p, abs=0.08)


def test_dropout_never_drops_the_first_sample_of_an_episode():
    env = SensorNoise(gym.make(PLANAR), angle_noise=0.01, dropout=0.9)
    swing = swing_columns(env)
    first = [env.reset(seed=s, options=REST[PLANAR])[0][swing] for s in range(30)]
    again = [env.reset(options=REST[PLANAR])[0][swing] for _ in range(30)]
    assert len({tuple(x) for x in first + again}) == 60  # each a fresh noisy sample


# ------------------------------------------------------------------ seeding
def test_a_seed_reproduces_the_sensor_and_other_seeds_differ():
    kwargs = {"angle_noise": 0.01, "rate_noise": 0.1, "quantization": 0.0005, "dropout": 0.2}
    action = np.array([0.5], np.float32)
    a, true_a = run(SensorNoise(gym.make(PLANAR), latency=2, **kwargs), 50, action, seed=1)
    b, _ = run(SensorNoise(gym.make(PLANAR), latency=2, **kwargs), 50, action, seed=1)
    c, _ = run(SensorNoise(gym.make(PLANAR), latency=2, **kwargs), 50, action, seed=2)
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    # the env's own stream is untouched: the true observations are the plain env's
    plain = gym.make(PLANAR)
    expected = [plain.reset(seed=1)[0]] + [plain.step(action)[0] for _ in range(50)]
    np.testing.assert_array_equal(true_a, np.array(expected))


def test_the_sensor_stream_is_not_the_envs_stream():
    """The wrapper's generator is not gymnasium's ``SeedSequence(seed)`` one (the env's)."""
    std = 0.01
    env = SensorNoise(gym.make(PLANAR), angle_noise=std, rate_noise=std)
    obs, info = env.reset(seed=8, options=REST[PLANAR])
    swing = swing_columns(env)
    z = (obs[swing].astype(float) - info[TRUE_OBSERVATION_KEY][swing]) / std
    same_seed_as_env = np.random.default_rng(8).standard_normal(len(swing))
    assert not np.allclose(z, same_seed_as_env, atol=1e-4)


def test_without_a_seed_the_sensor_draws_fresh_entropy_then_continues():
    def first_obs():
        env = SensorNoise(gym.make(PLANAR), angle_noise=0.01)
        return env, env.reset(options=REST[PLANAR])[0]

    env, o1 = first_obs()
    _, o2 = first_obs()
    assert not np.array_equal(o1, o2)
    o3 = env.reset(options=REST[PLANAR])[0]  # the next episode continues the stream
    assert not np.array_equal(o1, o3)


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"angle_noise": -0.001}, r"angle_noise must be a real number in \[0, 0.5\] rad"),
        ({"angle_noise": 0.51}, r"angle_noise .*\[0, 0.5\]"),
        ({"angle_noise": float("nan")}, "angle_noise"),
        ({"angle_noise": "0.1"}, "angle_noise"),
        ({"angle_noise": True}, "angle_noise"),
        ({"rate_noise": -1.0}, r"rate_noise must be a real number in \[0, 5\] rad/s"),
        ({"rate_noise": 5.5}, "rate_noise"),
        ({"quantization": 0.2}, r"quantization must be a real number in \[0, 0.1\] rad"),
        ({"quantization": -1e-9}, "quantization"),
        ({"latency": -1}, r"latency must be an integer in \[0, 50\] control steps"),
        ({"latency": 51}, r"latency .*\[0, 50\]"),
        ({"latency": 1.0}, "latency"),
        ({"latency": True}, "latency"),
        ({"dropout": 1.0}, r"dropout must be a real number in \[0, 1\)"),
        ({"dropout": -0.1}, "dropout"),
        ({"dropout": float("inf")}, "dropout"),
    ],
)
@pytest.mark.parametrize("wrapper", ["single", "vector"])
def test_bad_arguments_raise_value_error_naming_them(kwargs, message, wrapper):
    if wrapper == "single":
        env = gym.make(PLANAR)
        with pytest.raises(ValueError, match=message):
            SensorNoise(env, **kwargs)
    else:
        venv = gym.make_vec(PLANAR, num_envs=2, vectorization_mode="vector_entry_point")
        with pytest.raises(ValueError, match=message):
            SensorNoiseVector(venv, **kwargs)


def test_envs_without_swing_sensors_are_refused():
    with pytest.raises(ValueError, match="env has no swing sensor entry"):
        SensorNoise(gym.make("crane_envs/ShaperDesign-v0"))
    with pytest.raises(ValueError, match="env must be a crane env"):
        SensorNoise(gym.make("CartPole-v1"))
    with pytest.raises(ValueError, match=r"env must be a gymnasium\.vector\.VectorEnv"):
        SensorNoiseVector(gym.make(PLANAR))


def test_a_refused_wrapper_or_action_leaves_everything_as_it_was():
    env = gym.make(PLANAR)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="latency"):
        SensorNoise(env, latency=99)
    plain = gym.make(PLANAR)
    plain.reset(seed=0)
    a = np.array([0.4], np.float32)
    np.testing.assert_array_equal(env.step(a)[0], plain.step(a)[0])

    kwargs = {"angle_noise": 0.01, "dropout": 0.2, "latency": 2}
    wrapped = SensorNoise(gym.make(PLANAR), **kwargs)
    with pytest.raises(RuntimeError, match="reset"):
        wrapped.step(a)
    reference = SensorNoise(gym.make(PLANAR), **kwargs)
    wrapped.reset(seed=3)
    reference.reset(seed=3)
    for t in range(10):
        if t == 4:
            with pytest.raises(ValueError, match="action must be finite"):
                wrapped.step(np.array([np.nan], np.float32))
        np.testing.assert_array_equal(wrapped.step(a)[0], reference.step(a)[0])


# ------------------------------------------------------------------ pass-through, spec
def test_the_other_entries_pass_through_untouched():
    kwargs = {"angle_noise": 0.05, "rate_noise": 0.5, "quantization": 0.001, "latency": 3}
    env = SensorNoise(
        gym.make(PLANAR, double_pendulum=True, hoist=True, actuated=("trolley", "hoist")),
        dropout=0.2,
        **kwargs,
    )
    action = np.array([0.5, -0.3], np.float32)
    seen, true = run(env, 60, action, seed=12)
    swing = swing_columns(env)
    other = [i for i in range(seen.shape[1]) if i not in swing]
    assert len(other) == seen.shape[1] - 4
    np.testing.assert_array_equal(seen[:, other], true[:, other])
    assert np.mean(seen[:, swing] != true[:, swing]) > 0.95  # and the swing ones corrupted
    assert seen.dtype == np.float32 and env.observation_space.contains(seen[-1])


def test_the_wrapper_spec_and_pickle_rebuild_the_same_sensor():
    kwargs = {"angle_noise": 0.01, "rate_noise": 0.1, "quantization": 0.001, "latency": 2}
    env = SensorNoise(gym.make(PLANAR, cable_length=1.3), dropout=0.1, **kwargs)
    spec = pickle.loads(pickle.dumps(env.spec))
    wrapper = spec.additional_wrappers[-1]
    assert wrapper.entry_point == "crane_envs.sensors:SensorNoise"
    assert wrapper.kwargs == {**kwargs, "dropout": 0.1}
    rebuilt = gym.make(spec)
    action = np.array([0.5], np.float32)
    np.testing.assert_array_equal(run(env, 20, action)[0], run(rebuilt, 20, action)[0])
    copy = pickle.loads(pickle.dumps(env))
    np.testing.assert_array_equal(run(env, 20, action)[0], run(copy, 20, action)[0])


# ------------------------------------------------------------------ vector wrapper
SENSOR = {"angle_noise": 0.01, "rate_noise": 0.1, "quantization": 0.001, "latency": 3}


@pytest.mark.parametrize("mode", ["vector_entry_point", "sync"])
def test_vector_sub_env_i_is_the_single_wrapper_of_seed_s_plus_i(mode):
    """Bit for bit, across two autoresets (NEXT_STEP), with every corruption on."""
    n, seed, steps = 3, 7, 50
    kwargs = {"episode_duration": 0.4}  # 20 steps an episode
    venv = SensorNoiseVector(
        gym.make_vec(PLANAR, num_envs=n, vectorization_mode=mode, **kwargs),
        dropout=0.2,
        **SENSOR,
    )
    actions = np.array([[0.5], [-0.3], [0.8]], np.float32)
    obs, info = venv.reset(seed=seed)
    v_seen, v_true, v_ended = [obs], [info[TRUE_OBSERVATION_KEY]], []
    for _ in range(steps):
        obs, _, terminated, truncated, info = venv.step(actions)
        v_seen.append(obs)
        v_true.append(info[TRUE_OBSERVATION_KEY])
        v_ended.append(terminated | truncated)
    assert np.array(v_ended).sum() >= 2 * n  # two autoresets each
    for i in range(n):
        env = SensorNoise(gym.make(PLANAR, **kwargs), dropout=0.2, **SENSOR)
        obs, info = env.reset(seed=seed + i)
        seen, true, ended = [obs], [info[TRUE_OBSERVATION_KEY]], False
        for _ in range(steps):
            if ended:
                obs, info = env.reset()
                ended = False
            else:
                obs, _, terminated, truncated, info = env.step(actions[i])
                ended = terminated or truncated
            seen.append(obs)
            true.append(info[TRUE_OBSERVATION_KEY])
        np.testing.assert_array_equal(np.array(v_seen)[:, i], np.array(seen))
        np.testing.assert_array_equal(np.array(v_true)[:, i], np.array(true))


def test_vector_masked_reset_restarts_only_the_selected_sensors():
    n, seed = 3, 21
    venv = SensorNoiseVector(
        gym.make_vec(PLANAR, num_envs=n, vectorization_mode="vector_entry_point"),
        dropout=0.2,
        **SENSOR,
    )
    singles = [SensorNoise(gym.make(PLANAR), dropout=0.2, **SENSOR) for _ in range(n)]
    obs, _ = venv.reset(seed=seed)
    for i, env in enumerate(singles):
        np.testing.assert_array_equal(obs[i], env.reset(seed=seed + i)[0])
    actions = np.full((n, 1), 0.4, np.float32)
    last = []
    for t in range(12):
        if t == 6:
            mask = np.array([False, True, False])
            obs, info = venv.reset(options={"reset_mask": mask})
            np.testing.assert_array_equal(info[f"_{TRUE_OBSERVATION_KEY}"], mask)
            expected = [
                singles[1].reset()[0] if m else obs_i for m, obs_i in zip(mask, last, strict=True)
            ]
            np.testing.assert_array_equal(obs, np.array(expected))
        obs, *_ = venv.step(actions)
        last = [env.step(np.array([0.4], np.float32))[0] for env in singles]
        np.testing.assert_array_equal(obs, np.array(last))


def test_vector_other_entries_pass_through_and_true_observation_is_the_envs():
    n = 4
    make = {"num_envs": n, "vectorization_mode": "vector_entry_point", "hoist": True}
    venv = SensorNoiseVector(gym.make_vec(PLANAR, **make), dropout=0.3, **SENSOR)
    plain = gym.make_vec(PLANAR, **make)
    obs, info = venv.reset(seed=0)
    expected, _ = plain.reset(seed=0)
    swing = swing_columns(venv)
    other = [i for i in range(obs.shape[1]) if i not in swing]
    actions = np.full((n, 1), 0.7)
    for _ in range(30):
        np.testing.assert_array_equal(info[TRUE_OBSERVATION_KEY], expected)
        np.testing.assert_array_equal(obs[:, other], expected[:, other])
        obs, *_, info = venv.step(actions)
        expected, *_ = plain.step(actions)


SENSOR_RANGES = {
    "angle_noise": (0.0, 0.5, False),
    "rate_noise": (0.0, 5.0, False),
    "quantization": (0.0, 0.1, False),
    "dropout": (0.0, 1.0, True),
}
"""The documented ranges (low, high, high end open) of the float arguments."""


@fuzz_settings()
@given(data=st.data())
def test_fuzzed_sensor_arguments_are_refused_by_name_or_give_finite_observations(data):
    kwargs = {}
    for name in data.draw(st.sets(st.sampled_from([*SENSOR_RANGES, "latency"]), min_size=1)):
        if name == "latency":
            kwargs[name] = data.draw(st.one_of(st.integers(-5, 60), st.floats(allow_nan=True)))
        else:
            kwargs[name] = data.draw(
                st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.floats(-0.1, 6.0))
            )

    def valid(name, value):
        if name == "latency":
            return isinstance(value, int) and 0 <= value <= 50
        lo, hi, open_high = SENSOR_RANGES[name]
        return math.isfinite(value) and lo <= value and (value < hi if open_high else value <= hi)

    bad = [n for n, v in kwargs.items() if not valid(n, v)]
    env_id = data.draw(st.sampled_from([PLANAR, TOWER]))
    if bad:
        with pytest.raises(ValueError) as err:
            SensorNoise(gym.make(env_id), **kwargs)
        assert any(n in str(err.value) for n in bad)
        return
    env = SensorNoise(gym.make(env_id), **kwargs)
    obs, _ = env.reset(seed=data.draw(st.integers(0, 2**31 - 1)))
    for _ in range(30):
        obs, *_ = env.step(env.action_space.sample())
        assert np.all(np.isfinite(obs))
