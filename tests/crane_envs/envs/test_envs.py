"""Every env: API conformance, determinism, bad input, metrics, rendering.

The cranes and the seed's two benchmark models alike. Planar-specific
checks (linear theory of an unshaped move) are at the end; the tower's are
in test_tower_env.py, the benchmark models' physics in
test_two_mass_beam_envs.py.
"""

from __future__ import annotations

import math
import pickle
import sys
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import crane_envs  # noqa: F401
from crane_envs.envs.beam import BeamSpringMassEnv
from crane_envs.envs.planar import PlanarCraneEnv
from crane_envs.envs.tower import TowerCraneEnv
from crane_envs.envs.two_mass import TwoMassSpringDamperEnv

ENV_ID = "crane_envs/PlanarCrane-v0"
TOWER_ID = "crane_envs/TowerCrane-v0"
TWO = "crane_envs/TwoMassSpringDamper-v0"
BEAM = "crane_envs/BeamSpringMass-v0"
PLANAR_OPTIONS = [
    {},
    {"hoist": True, "actuated": ("trolley", "hoist")},
    {"double_pendulum": True},
    {"two_drives": True},
    {"two_drives": True, "actuated": ("bridge", "trolley")},
    {"damping_ratio": 0.05},
    {"drive_time_constant": 0.1},
    {"ideal_drive": True},
]
TOWER_OPTIONS = [
    {},
    {"actuated": ("base_x", "base_y")},
    {
        "actuated": ("base_x", "base_y", "slew", "trolley", "hoist"),
        "base_direction": "random",
        "slew_distance": (0.2, 1.0),
        "trolley_distance": (0.1, 0.4),
        "hoist_distance": (0.1, 0.4),
    },
    {"actuated": ("trolley",), "damping_ratio": 0.05},
    {"ideal_drive": True, "actuated": ("slew", "trolley")},
    {"drive_time_constant": 0.1},
    {"actuated": ("hoist",), "hoist_distance": (0.1, 0.5)},
]
SPRING_CASES = [
    (TWO, {}),
    (TWO, {"actuated": ("u1", "u2")}),
    (TWO, {"u2_on": "M2", "damping": 0.5, "mass2": 2.0}),
    (BEAM, {}),
    (BEAM, {"ideal_drive": True, "actuated": ("x1", "theta")}),
    (BEAM, {"drive_time_constant": 0.05, "damping": 0.3, "actuated": ("x1",)}),
]
CASES = [(ENV_ID, o) for o in PLANAR_OPTIONS] + [(TOWER_ID, o) for o in TOWER_OPTIONS]
CASES += SPRING_CASES
BOTH = [ENV_ID, TOWER_ID]
ALL = [ENV_ID, TOWER_ID, TWO, BEAM]
CLASSES = [PlanarCraneEnv, TowerCraneEnv, TwoMassSpringDamperEnv, BeamSpringMassEnv]
# Warnings the checkers may raise that are expected for these envs, and why.
ALLOWED_WARNINGS = (
    # The observation box is unbounded: swing rates have no physical bound
    # short of the swing limit, and a false finite bound would be worse than
    # none. Units and scales are documented on the env card.
    "observation space minimum value is -infinity",
    "observation space maximum value is infinity",
)


def _allowed(w: warnings.WarningMessage) -> bool:
    return any(s in str(w.message) for s in ALLOWED_WARNINGS)


@pytest.mark.parametrize("env_id, kwargs", CASES)
def test_gymnasium_env_checker_passes(env_id, kwargs):
    env = gym.make(env_id, **kwargs).unwrapped
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=True)
    bad = [str(w.message) for w in caught if not _allowed(w)]
    assert not bad, bad


@pytest.mark.parametrize("env_id, kwargs", CASES)
def test_sb3_env_checker_passes(env_id, kwargs):
    sb3_env_checker = pytest.importorskip("stable_baselines3.common.env_checker")
    env = gym.make(env_id, **kwargs).unwrapped
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sb3_env_checker.check_env(env, warn=True)
    bad = [str(w.message) for w in caught if not _allowed(w)]
    assert not bad, bad


def rollout(env, seed: int, n: int = 400):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [obs]
    for _ in range(n):
        obs, _reward, terminated, truncated, _ = env.step(env.action_space.sample())
        out.append(obs)
        if terminated or truncated:
            out.append(env.reset()[0])
    return np.array(out)


@pytest.mark.parametrize(
    "env_id, kwargs",
    [
        (ENV_ID, {}),
        (ENV_ID, {"double_pendulum": True, "hoist": True}),
        (TOWER_ID, {}),
        (TOWER_ID, TOWER_OPTIONS[2]),
        *SPRING_CASES,
    ],
)
def test_same_seed_same_trajectory_bit_identical(env_id, kwargs):
    a = rollout(gym.make(env_id, **kwargs), seed=3)
    b = rollout(gym.make(env_id, **kwargs), seed=3)
    c = rollout(gym.make(env_id, **kwargs), seed=4)
    assert a.tobytes() == b.tobytes()
    assert a.shape != c.shape or a.tobytes() != c.tobytes()


@pytest.mark.parametrize("env_id", ALL)
def test_reset_rebuilds_the_world_so_an_episode_replays_exactly(env_id):
    env = gym.make(env_id)
    first = rollout(env, seed=7, n=150)
    second = rollout(env, seed=7, n=150)
    assert first.tobytes() == second.tobytes()


@pytest.mark.parametrize("env_id", ALL)
def test_env_pickles_mid_episode_and_runs_async(env_id):
    env = gym.make(env_id).unwrapped
    env.reset(seed=0)
    for _ in range(37):
        env.step(env.action_space.sample())
    clone = pickle.loads(pickle.dumps(env))
    for _ in range(20):
        action = env.action_space.sample()
        a, b = clone.step(action), env.step(action)
        assert a[0].tobytes() == b[0].tobytes()
        assert a[1] == b[1]
    vec = gym.make_vec(env_id, num_envs=2, vectorization_mode="async")
    try:
        obs, _ = vec.reset(seed=0)
        for _ in range(20):
            obs, _reward, _terminated, _truncated, _info = vec.step(vec.action_space.sample())
        assert obs.shape == (2, *env.observation_space.shape)
        assert np.all(np.isfinite(obs))
    finally:
        vec.close()


@pytest.mark.parametrize("env_id", ALL)
@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_action_raises_and_leaves_the_state_unchanged(env_id, bad):
    env, twin = gym.make(env_id).unwrapped, gym.make(env_id).unwrapped
    for e in (env, twin):
        e.reset(seed=1)
        e.step(np.array([0.7], np.float32))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([bad], np.float32))
    a = env.step(np.array([-0.3], np.float32))
    b = twin.step(np.array([-0.3], np.float32))
    assert a[0].tobytes() == b[0].tobytes()
    assert a[1] == b[1]
    assert env.time == twin.time


@pytest.mark.parametrize("env_id", BOTH)
def test_out_of_range_actions_are_clipped_and_counted(env_id):
    env, twin = gym.make(env_id).unwrapped, gym.make(env_id).unwrapped
    env.reset(seed=2)
    twin.reset(seed=2)
    for _ in range(10):
        a = env.step(np.array([7.5], np.float32))
        b = twin.step(np.array([1.0], np.float32))
        assert a[0].tobytes() == b[0].tobytes()
    while True:
        *_, terminated, truncated, info = env.step(np.array([-3.0], np.float32))
        if terminated or truncated:
            break
    assert info["episode_metrics"]["clipped_steps"] > 10


@pytest.mark.parametrize("env_id, kwargs", CASES)
def test_the_observation_holds_the_action_just_applied(env_id, kwargs):
    # the next step's effort term compares its action with this one: Markov
    env = gym.make(env_id, **kwargs).unwrapped
    env.reset(seed=0)
    names = list(env.observation_names)
    idx = [names.index(f"{a}.previous_action") for a in env.actuated]
    rng = np.random.default_rng(0)
    for _ in range(3):
        action = rng.uniform(-1.5, 1.5, size=len(env.actuated)).astype(np.float32)
        obs, *_ = env.step(action)
        np.testing.assert_array_equal(obs[idx], np.clip(action, -1, 1))
    # a repeated action costs no effort
    _, _, *_, info = env.step(obs[idx])
    assert info["reward_terms"]["effort"] == 0.0


@pytest.mark.parametrize("env_id", BOTH)
def test_wrong_action_shape_is_a_clear_error(env_id):
    env = gym.make(env_id).unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(2, np.float32))


INVALID_ARGUMENTS = {
    ENV_ID: {
        "cable_length": (0.0, -1.0),
        "payload_mass": (0.0,),
        "physics_dt": (0.0, -0.002),
        "control_dt": (0.0, 0.005),
        "damping_ratio": (1.0, -0.1),
        "max_speed": (0.0,),
        "actuated": (("slew",),),
        "reward_weights": ({"swnig": 1.0},),
        "move_distance": ((1.0, 9.0),),
    },
    TOWER_ID: {
        "cable_length": (0.0, 5.0),
        "payload_mass": (-1.0,),
        "physics_dt": (0.0,),
        "damping_ratio": (1.5,),
        "trolley_radius": (3.0,),
        "slew_angle": (float("nan"),),
        "base_direction": ("sideways",),
        "base_distance": ((1.0, 8.0),),
        "slew_max_speed": (0.0,),
        "actuated": (("jib",),),
        "radius_limits": ((1.0, 0.5),),
    },
    TWO: {
        "mass1": (0.0,),
        "mass2": (-1.0,),
        "stiffness": (float("nan"),),
        "damping": (-0.1, 100.0),  # 100 N s/m: above critical
        "rest_length": (0.0,),
        "u2_on": ("M3",),
        "max_force": (0.0,),
        "max_speed": (0.0,),
        "physics_dt": (0.0,),
        "control_dt": (0.0015,),
        "actuated": (("u3",),),
        "move_distance": ((1.0, 20.0),),
        "track_limits": ((1.0, -1.0),),
        "reward_weights": ({"swnig": 1.0},),
    },
    BEAM: {
        "beam_length": (0.0,),
        "mass": (-1.0,),
        "stiffness": (0.0,),
        "damping": (float("inf"),),
        "rest_length": (-1.0,),
        "max_speed": (0.0,),
        "theta_max_acceleration": (0.0,),
        "theta_limits": ((0.1, 0.5),),
        "actuated": (("slew",),),
        "move_distance": ((0.5, 0.2),),
        "rail_limits": ((1.0, 1.0),),
        "episode_duration": (0.0,),
    },
}
"""Invalid values of each env's arguments: the error names the argument."""


@pytest.mark.parametrize(
    "env_id, kwargs, name",
    [
        (env_id, {name: value}, name)
        for env_id, arguments in INVALID_ARGUMENTS.items()
        for name, values in arguments.items()
        for value in values
    ]
    + [(ENV_ID, {"hook_mass": 0.0, "double_pendulum": True}, "hook_mass")],
)
def test_invalid_arguments_name_the_argument(env_id, kwargs, name):
    with pytest.raises(ValueError, match=name):
        gym.make(env_id, **kwargs)


@pytest.mark.parametrize(
    "env_id, typo",
    [(ENV_ID, "cable_lenght"), (TOWER_ID, "cable_lenght"), (TWO, "stifness"), (BEAM, "stifness")],
)
def test_unknown_keyword_is_a_type_error(env_id, typo):
    with pytest.raises(TypeError, match=typo):
        gym.make(env_id, **{typo: 1.0})


@pytest.mark.parametrize("env_id", ALL)
def test_unknown_reset_option_is_rejected(env_id):
    env = gym.make(env_id).unwrapped
    with pytest.raises(ValueError, match="distnace"):
        env.reset(seed=0, options={"distnace": 1.0})


@pytest.mark.parametrize("env_id", [ENV_ID, TWO, BEAM])
def test_a_non_finite_distance_option_is_rejected(env_id):
    env = gym.make(env_id).unwrapped
    with pytest.raises(ValueError, match="distance"):
        env.reset(seed=0, options={"distance": float("nan")})


@pytest.mark.parametrize(
    "env_id, kwargs, steps",
    [
        (ENV_ID, {}, 75_000),
        (
            ENV_ID,
            {"double_pendulum": True, "hoist": True, "actuated": ("trolley", "hoist")},
            25_000,
        ),
        (TOWER_ID, {"actuated": ("base_x", "base_y", "slew", "trolley", "hoist")}, 50_000),
        (TOWER_ID, {}, 50_000),
        (TWO, {"actuated": ("u1", "u2")}, 6000),
        (BEAM, {"actuated": ("x1", "theta")}, 6000),
    ],
)
def test_extreme_random_actions_never_give_a_non_finite_observation(env_id, kwargs, steps):
    """Up to 10^5 steps per env with actions far outside the box."""
    env = gym.make(env_id, **kwargs).unwrapped
    rng = np.random.default_rng(0)
    env.reset(seed=0)
    n_act = env.action_space.shape[0]
    reasons = set()
    for _ in range(steps):
        action = rng.choice([-1e9, -1.0, 0.0, 1.0, 1e9], size=n_act).astype(np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        assert math.isfinite(reward) and np.all(np.isfinite(obs))
        if terminated or truncated:
            reasons.add(info.get("termination_reason"))
            env.reset()
    assert reasons  # episodes did end, by a limit or the time limit


def test_swing_past_90_degrees_terminates_with_a_reason():
    env = gym.make(ENV_ID).unwrapped
    env.reset(seed=0, options={"distance": 1.0, "swing": (math.radians(80), 4.0)})
    for _ in range(100):
        obs, _reward, terminated, _truncated, info = env.step(np.zeros(1, np.float32))
        if terminated:
            break
    assert terminated
    assert info["termination_reason"] == "swing_limit"
    assert "episode_metrics" in info
    assert np.all(np.isfinite(obs))


def test_rail_end_terminates_with_a_reason():
    env = gym.make(ENV_ID).unwrapped
    env.reset(seed=0, options={"distance": 1.0})
    for _ in range(2000):
        *_, terminated, truncated, info = env.step(np.ones(1, np.float32))
        if terminated or truncated:
            break
    assert terminated and info["termination_reason"] == "rail_end"


def test_episode_metrics_of_an_unshaped_ideal_move_match_linear_theory():
    """Ideal drive, velocity pulse v for T s: residual = 2 (v / (l w)) |sin(w T / 2)|."""
    length, v, distance = 1.0, 0.05, 0.137
    env = gym.make(ENV_ID, ideal_drive=True, max_speed=v, cable_length=length).unwrapped
    env.reset(seed=0, options={"distance": distance})
    pulse = env.reference_duration
    while True:
        *_, terminated, truncated, info = env.step(env.raw_reference_action())
        if terminated or truncated:
            break
    m = info["episode_metrics"]
    w = math.sqrt(9.81 / length)
    speed = distance / pulse
    expected = 2 * speed / (length * w) * abs(math.sin(w * pulse / 2))
    assert m["residual_swing"] == pytest.approx(expected, rel=2e-3)
    assert m["move_completed"] and m["move_time"] == pytest.approx(pulse, abs=1e-9)
    assert m["final_position_error"] < 1e-9
    assert m["effort"] == pytest.approx(2 * speed, rel=1e-9)
    assert m["peak_swing"] >= m["residual_swing"]
    assert not m["settled"] and m["settling_time"] == pytest.approx(env.episode_duration)
    assert set(m) >= {
        "residual_swing",
        "peak_swing",
        "move_time",
        "settling_time",
        "final_position_error",
        "effort",
    }


def test_info_holds_swing_amplitude_and_named_reward_terms():
    env = gym.make(ENV_ID, reward_weights={"effort": 0.0}).unwrapped
    env.reset(seed=0)
    _, reward, _, _, info = env.step(np.array([0.5], np.float32))
    assert set(info["reward_terms"]) == {"swing", "position", "effort"}
    assert reward == pytest.approx(sum(info["reward_terms"].values()))
    assert info["reward_terms"]["effort"] == 0.0
    assert info["swing_amplitude"] >= 0.0


@pytest.mark.parametrize("env_class", [PlanarCraneEnv, TowerCraneEnv])
def test_reward_terms_follow_the_env_cards_formula(env_class):
    # -w_s A_deg^2 dt, -w_p e dt, -w_e |a_t - a_{t-1}|^2 from the info and the actions
    weights = {"swing": 0.7, "position": 2.5, "effort": 0.3}
    env = env_class(reward_weights=weights)
    env.reset(seed=1)
    rng = np.random.default_rng(2)
    previous = np.zeros(env.action_space.shape)
    for _ in range(60):
        action = rng.uniform(-1.0, 1.0, env.action_space.shape).astype(np.float32)
        _, reward, _, _, info = env.step(action)
        terms = info["reward_terms"]
        swing_deg = math.degrees(info["swing_amplitude"])
        assert terms["swing"] == pytest.approx(-0.7 * swing_deg**2 * env.control_dt, rel=1e-12)
        error = env.position_error()
        assert terms["position"] == pytest.approx(-2.5 * error * env.control_dt, rel=1e-12)
        change = action.astype(np.float64) - previous
        assert terms["effort"] == pytest.approx(-0.3 * float(change @ change), rel=1e-12)
        assert reward == pytest.approx(sum(terms.values()), rel=1e-12)
        previous = action.astype(np.float64)
    assert terms["swing"] < 0.0 and terms["position"] < 0.0


@pytest.mark.parametrize("env_class", CLASSES)
def test_env_card_has_the_fixed_sections(env_class):
    doc = env_class.__doc__
    for heading in (
        "Description",
        "Action Space",
        "Observation Space",
        "Rewards",
        "Starting State",
        "Episode End",
        "Arguments",
        "Version History",
    ):
        assert f"## {heading}" in doc, heading


@pytest.mark.parametrize(
    "env_id, shape",
    [
        (ENV_ID, (400, 600, 3)),
        (TOWER_ID, (400, 600, 3)),
        (TWO, (200, 600, 3)),
        (BEAM, (200, 600, 3)),
    ],
)
def test_rgb_array_rendering_returns_an_image_and_does_not_change_physics(env_id, shape):
    if env_id in BOTH:
        pytest.importorskip("pygame")  # the spring envs draw with numpy alone
    env = gym.make(env_id, render_mode="rgb_array").unwrapped
    plain = gym.make(env_id).unwrapped
    env.reset(seed=0)
    plain.reset(seed=0)
    for _ in range(30):
        a = env.step(np.array([0.8], np.float32))[0]
        img = env.render()
        b = plain.step(np.array([0.8], np.float32))[0]
        assert a.tobytes() == b.tobytes()
    assert img.shape == shape and img.dtype == np.uint8
    assert img.std() > 0  # something was drawn
    env.close()


@pytest.mark.parametrize("env_id", BOTH)
def test_rendering_without_pygame_names_the_render_extra(env_id, monkeypatch):
    monkeypatch.setitem(sys.modules, "pygame", None)
    env = gym.make(env_id, render_mode="rgb_array").unwrapped
    env.reset(seed=0)
    with pytest.raises(gym.error.DependencyNotInstalled, match=r"crane-shaping\[render\]"):
        env.render()


@pytest.mark.parametrize("env_id, kwargs", CASES)
def test_observation_names_label_every_entry(env_id, kwargs):
    env = gym.make(env_id, **kwargs).unwrapped
    obs, _ = env.reset(seed=0)
    names = env.observation_names
    assert len(names) == obs.shape[0] == len(set(names))
    for _ in range(60):
        obs, *_ = env.step(env.raw_reference_action())
    assert obs[names.index("time")] == pytest.approx(env.time)
    ref = env.raw_reference()
    for i, n in enumerate(env.input_names):
        assert obs[names.index(f"{n}.reference")] == pytest.approx(ref[i], abs=1e-6)
