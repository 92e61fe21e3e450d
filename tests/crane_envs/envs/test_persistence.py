"""Pickling and ``copy.deepcopy`` of every env mid-episode continue identically.

A clone taken after some steps must produce exactly the same observations,
rewards, flags and infos (episode metrics included) as the original for the
rest of the episode and into the next one (the clone carries the RNG).
"""

from __future__ import annotations

import copy
import pickle

import gymnasium as gym
import numpy as np
import pytest

from crane_envs.wrappers import DomainRandomization
from tests._fuzz import ENV_IDS

ENVS = {
    **{env_id: (lambda env_id=env_id: gym.make(env_id)) for env_id in ENV_IDS},
    "planar-hoist-two-drives": lambda: gym.make(
        "crane_envs/PlanarCrane-v0",
        hoist=True,
        two_drives=True,
        actuated=("bridge", "trolley", "hoist"),
        damping_ratio=0.05,
    ),
    "tower-all-inputs": lambda: gym.make(
        "crane_envs/TowerCrane-v0",
        actuated=("base_x", "base_y", "slew", "trolley", "hoist"),
        base_direction="random",
        slew_distance=(0.2, 1.0),
        drive_time_constant=0.1,
    ),
    "planar-gusts": lambda: gym.make(
        "crane_envs/PlanarCrane-v0", wind_speed=3.0, turbulence="kaimal", turbulence_intensity=0.2
    ),
    "tower-gusts": lambda: gym.make(
        "crane_envs/TowerCrane-v0",
        wind_speed=3.0,
        wind_direction=1.0,
        turbulence="dryden",
        turbulence_intensity=0.3,
    ),
    "domain-randomization": lambda: DomainRandomization(
        "crane_envs/PlanarCrane-v0", {"frequency_error": (-0.2, 0.2), "payload_mass": (0.5, 2.0)}
    ),
}
CLONES = {"pickle": lambda env: pickle.loads(pickle.dumps(env)), "deepcopy": copy.deepcopy}


def comparable(info):
    """Return the info with its arrays (the tower's wind velocity) as bytes, for ``==``."""
    return {k: v.tobytes() if isinstance(v, np.ndarray) else v for k, v in info.items()}


def run(env, actions, reset_after=True):
    """Step through ``actions``; reset once when an episode ends; return every output."""
    out = []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs.tobytes(), reward, terminated, truncated, comparable(info)))
        if terminated or truncated:
            if not reset_after:
                break
            obs, info = env.reset()
            out.append((obs.tobytes(), info))
            reset_after = False
    return out


@pytest.mark.parametrize("how", sorted(CLONES))
@pytest.mark.parametrize("name", [*sorted(ENVS), "planar-double-pendulum"])
def test_a_clone_taken_mid_episode_continues_identically(name, how):
    if name == "planar-double-pendulum":
        env = gym.make("crane_envs/PlanarCrane-v0", double_pendulum=True)
    else:
        env = ENVS[name]()
    env.reset(seed=11)
    env.action_space.seed(11)
    for _ in range(137):
        env.step(env.action_space.sample())
    clone = CLONES[how](env)
    rng = np.random.default_rng(3)
    n = env.action_space.shape[0]
    # to the end of this episode, then 50 steps into the next
    actions = [rng.uniform(-1.5, 1.5, n).astype(np.float32) for _ in range(1300)]
    a, b = run(env, actions), run(clone, actions)
    assert len(a) == len(b) and len(a) > 1000
    ended = [x for x in a if len(x) == 5 and (x[2] or x[3])]
    assert ended and "episode_metrics" in ended[0][4]
    assert a == b
