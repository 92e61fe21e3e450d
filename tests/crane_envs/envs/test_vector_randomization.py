"""Native vector envs with domain randomization: each crane its own plant, drawn per episode.

The reference is gymnasium's ``SyncVectorEnv`` over
:class:`~crane_envs.wrappers.DomainRandomization` envs, each of which
rebuilds a fresh single env with the drawn parameters at every reset (so
the reference's plant is built by the single env's own constructor, not
loaded into a shared batch). For the same seeds every observation, reward,
flag and info (the drawn ``plant`` included) must be identical, bit for bit,
across autoresets: the batched physics then holds every crane's own cable
length, payload mass, damping ratio and wind.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode, SyncVectorEnv

import crane_envs  # noqa: F401
from crane_envs.wrappers import DomainRandomization
from tests.crane_envs.envs.test_vector_envs import assert_infos_equal

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"
N = 4

WIDE = {"frequency_error": (-0.4, 0.4), "payload_mass": (0.3, 4.0), "damping_ratio": (0.0, 0.08)}
WINDY = {**WIDE, "wind_speed": (0.0, 4.0), "wind_direction": (-math.pi, math.pi)}
CASES = [
    (PLANAR, WIDE, {"episode_duration": 0.6}),
    (PLANAR, WINDY, {"turbulence": "kaimal", "turbulence_intensity": 0.2, "episode_duration": 0.5}),
    (
        PLANAR,
        {"cable_length": (0.6, 2.0), "payload_mass": (0.5, 3.0), "damping_ratio": (0.0, 0.05)},
        {"double_pendulum": True, "hoist": True, "actuated": ("trolley", "hoist")},
    ),
    (PLANAR, WIDE, {"two_drives": True, "ideal_drive": True, "episode_duration": 0.4}),
    (
        TOWER,
        {**WINDY, "frequency_error": (-0.2, 0.4)},
        {"turbulence": "dryden", "turbulence_intensity": 0.3, "episode_duration": 0.6},
    ),
    (
        TOWER,
        {"cable_length": (0.5, 2.0), "payload_mass": (0.5, 3.0)},
        {"actuated": ("base_x", "base_y", "slew", "trolley", "hoist"), "episode_duration": 0.5},
    ),
]


def native(env_id, ranges, n=N, **kwargs):
    return gym.make_vec(
        env_id, num_envs=n, vectorization_mode="vector_entry_point", randomize=ranges, **kwargs
    )


def reference(env_id, ranges, n=N, **kwargs):
    return SyncVectorEnv(
        [lambda: DomainRandomization(env_id, ranges, **kwargs) for _ in range(n)],
        autoreset_mode=AutoresetMode.NEXT_STEP,
    )


@pytest.mark.parametrize("seed", [0, 5])
@pytest.mark.parametrize("env_id, ranges, kwargs", CASES)
def test_randomized_vector_env_matches_domain_randomization_envs_exactly(
    env_id, ranges, kwargs, seed
):
    kwargs = {"episode_duration": 0.5, **kwargs}
    vec, ref = native(env_id, ranges, **kwargs), reference(env_id, ranges, **kwargs)
    obs, info = vec.reset(seed=seed)
    obs_r, info_r = ref.reset(seed=seed)
    assert obs.tobytes() == obs_r.tobytes()
    assert_infos_equal(info, info_r, "reset")
    rng = np.random.default_rng(seed)
    ends = 0
    names = list(info["plant"])
    plants = [dict(zip(names, v, strict=True)) for v in zip(*info["plant"].values(), strict=True)]
    for t in range(70):
        actions = rng.uniform(-1.2, 1.2, vec.action_space.shape).astype(np.float32)
        out, out_r = vec.step(actions), ref.step(actions)
        assert out[0].tobytes() == out_r[0].tobytes(), t
        for k in (1, 2, 3):
            assert out[k].tolist() == out_r[k].tolist(), (t, k)
        assert_infos_equal(out[4], out_r[4], f"step {t}")
        assert np.isfinite(out[0]).all()
        ends += int(np.sum(out[2] | out[3]))
    assert ends >= N  # every crane went through an autoreset (a new plant)
    # the cranes really are different plants: the drawn values differ crane to crane
    for name in ranges:
        values = {p[name] for p in plants}
        assert len(values) == N, name
    vec.close()
    ref.close()


def test_each_crane_swings_at_its_own_drawn_frequency():
    # free swing after a short push: the period each crane's angle shows is
    # 2 pi sqrt(l / g) of its own drawn cable length (small-angle pendulum)
    ranges = {"frequency_error": (-0.4, 0.4)}
    vec = native(PLANAR, ranges, episode_duration=20.0, ideal_drive=True, n=3)
    _, info = vec.reset(seed=2)
    names = list(vec.unwrapped.observation_names)
    angle = names.index("cable.angle")
    lengths = info["plant"]["cable_length"]
    push = np.zeros(vec.action_space.shape, np.float32)
    push[:, 0] = 0.05
    vec.step(push)
    still = np.zeros(vec.action_space.shape, np.float32)
    t, theta = [], []
    for k in range(1, 400):
        o, *_ = vec.step(still)
        t.append(k * vec.unwrapped.control_dt)
        theta.append(o[:, angle].astype(float))
    theta = np.array(theta)
    t = np.array(t)
    for i, length in enumerate(lengths):
        s = np.sign(theta[:, i])
        # upward zero crossings, linearly interpolated
        up = np.flatnonzero((s[:-1] < 0) & (s[1:] >= 0))
        tz = t[up] - theta[up, i] * (t[up + 1] - t[up]) / (theta[up + 1, i] - theta[up, i])
        period = float(np.mean(np.diff(tz)))
        assert period == pytest.approx(2 * math.pi * math.sqrt(length / 9.81), rel=2e-3), i
    vec.close()


def test_bad_ranges_raise_naming_ranges_and_nothing_is_built():
    with pytest.raises(ValueError, match="ranges has unknown parameters"):
        native(PLANAR, {"gravity": (9.0, 10.0)})
    with pytest.raises(ValueError, match=r"ranges\['frequency_error'\]"):
        native(PLANAR, {"frequency_error": (-1.5, 0.2)})
    with pytest.raises(ValueError, match=r"ranges\['payload_mass'\]"):
        native(TOWER, {"payload_mass": (-1.0, 2.0)})
    with pytest.raises(ValueError, match="wind_speed"):
        native(PLANAR, {"wind_speed": (0.0, 100.0)})
