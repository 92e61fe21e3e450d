"""crane_envs/TowerCrane-v0: the seed's configuration, shaping from the modal model, metrics."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401

TOWER_ID = "crane_envs/TowerCrane-v0"


def test_default_configuration_is_the_seeds():
    env = gym.make(TOWER_ID).unwrapped
    env.reset(seed=0)
    mm = env.modal_model()
    assert env.config.cable_length == 1.245 and env.config.trolley_radius == 0.8
    np.testing.assert_allclose(mm.frequencies_hz, math.sqrt(9.81 / 1.245) / (2 * math.pi))
    assert round(mm.frequencies_hz[0], 3) == 0.447
    assert env.actuated == ("slew",)
    assert mm.mode_names == ("radial", "tangential")


def run(env, commands):
    """Step with a function of time returning the velocity command of every input."""
    names = env.input_names
    while True:
        cmd = commands(env.time)
        action = np.array(
            [cmd[names.index(a)] / env._max_speed[names.index(a)] for a in env.actuated],
            np.float32,
        )
        *_, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return info


def shaped_pulse(speed, duration, amplitudes, times, dt):
    """Mean over each control step of a velocity pulse convolved with an impulse sequence."""

    def mean_pulse(t0, t1, start, end):
        return speed * max(0.0, min(t1, end) - max(t0, start)) / (t1 - t0)

    def command(t):
        return sum(
            a * mean_pulse(t, t + dt, ti, ti + duration)
            for a, ti in zip(amplitudes, times, strict=True)
        )

    return command


def test_zv_shaped_base_move_designed_from_the_modal_model_cancels_the_swing():
    kwargs = {"ideal_drive": True, "actuated": ("base_x", "base_y"), "base_direction": 0.5}
    results = {}
    for label in ("unshaped", "zv"):
        env = gym.make(TOWER_ID, **kwargs).unwrapped
        env.reset(seed=0, options={"base_distance": 1.2})
        w = env.modal_model().frequencies[0]
        amps, times = ([1.0], [0.0]) if label == "unshaped" else ([0.5, 0.5], [0.0, math.pi / w])
        ux, uy = math.cos(0.5), math.sin(0.5)
        speed = env.max_speeds["base_x"]
        pulse = shaped_pulse(speed, 1.2 / speed, amps, times, env.control_dt)

        def commands(t, pulse=pulse, ux=ux, uy=uy):
            v = pulse(t)
            return [v * ux, v * uy, 0.0, 0.0, 0.0]

        info = run(env, commands)
        results[label] = info["episode_metrics"]
    ratio = results["zv"]["residual_swing"] / results["unshaped"]["residual_swing"]
    print(f"ZV-shaped base move leaves {100 * ratio:.3f} % of the unshaped residual swing")
    assert results["unshaped"]["residual_swing"] > math.radians(2)
    assert ratio < 0.02
    assert results["zv"]["final_position_error"] < 1e-6  # float32 actions


def test_base_travel_perpendicular_to_the_jib_is_reported_as_tangential_swing():
    env = gym.make(TOWER_ID).unwrapped
    env.reset(seed=1, options={"base_distance": 1.0})
    radial, tangential = [], []
    for _ in range(300):
        *_, info = env.step(np.zeros(1, np.float32))  # jib held still
        radial.append(info["swing_radial"])
        tangential.append(info["swing_tangential"])
    assert max(tangential) > math.radians(3)
    assert max(radial) < 0.01 * max(tangential)
    assert info["swing_amplitude"] == max(info["swing_radial"], info["swing_tangential"])


def test_position_term_is_the_suspension_points_distance_from_the_targets_geometry():
    # the target suspension point from the drives' targets (base + r (cos psi, sin psi)),
    # the current one from the drives' positions, and the hoist's error in quadrature
    env = gym.make(
        TOWER_ID, actuated=("slew", "hoist"), trolley_distance=(0.2, 0.4), hoist_distance=(0.3, 0.5)
    ).unwrapped
    env.reset(seed=3)
    tg = env._targets
    rng = np.random.default_rng(0)
    for _ in range(150):
        *_, info = env.step(rng.uniform(-1.0, 1.0, 2).astype(np.float32))
        d = env.model._drive_list
        psi, r, ln = d[2].position, d[3].position, d[4].position
        ex = d[0].position + r * math.cos(psi) - (tg[0] + tg[3] * math.cos(tg[2]))
        ey = d[1].position + r * math.sin(psi) - (tg[1] + tg[3] * math.sin(tg[2]))
        error = math.hypot(ex, ey, ln - tg[4])
        expected = -env._weights[1] * error * env.control_dt
        assert info["reward_terms"]["position"] == pytest.approx(expected, rel=1e-12, abs=1e-15)
    assert error > 0.1  # (a move still under way: the term is not trivially zero)


def test_workspace_end_terminates_with_a_reason():
    env = gym.make(TOWER_ID, actuated=("base_x",)).unwrapped
    env.reset(seed=0)
    for _ in range(2000):
        *_, terminated, truncated, info = env.step(np.ones(1, np.float32))
        if terminated or truncated:
            break
    assert terminated and info["termination_reason"] == "workspace_end"


def test_swing_limit_terminates_with_a_reason_and_finite_observation():
    env = gym.make(TOWER_ID).unwrapped
    env.reset(seed=0, options={"swing": (1.2, 0.0, 4.0, 0.0)})
    for _ in range(200):
        obs, _, terminated, _, info = env.step(np.zeros(1, np.float32))
        assert np.all(np.isfinite(obs))
        if terminated:
            break
    assert terminated and info["termination_reason"] == "swing_limit"


@pytest.mark.parametrize(
    "options, name",
    [
        ({"trolley_distance": 5.0}, "trolley_distance"),
        ({"hoist_distance": -5.0}, "hoist_distance"),
        ({"base_distance": 9.0}, "base_distance"),
        ({"base_direction": float("nan")}, "base_direction"),
        ({"swing": (2.0, 0.0, 0.0, 0.0)}, "swing"),
    ],
)
def test_bad_reset_options_are_clear_errors(options, name):
    env = gym.make(TOWER_ID).unwrapped
    with pytest.raises(ValueError, match=name):
        env.reset(seed=0, options=options)
