"""ModalModel: validation, and the planar crane's modal model against theory and simulation."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401
from crane_envs import ModalModel
from crane_envs.physics import reference as ref

G = 9.81


@pytest.mark.parametrize("length", [0.4, 1.0, 1.245, 2.5])
def test_single_pendulum_modal_model_is_analytic(length):
    env = gym.make("crane_envs/PlanarCrane-v0", cable_length=length, damping_ratio=0.03)
    env.reset(seed=0)
    mm = env.unwrapped.modal_model()
    assert mm.frequencies[0] == pytest.approx(math.sqrt(G / length), rel=1e-9)
    assert mm.damping_ratios[0] == 0.03
    # theta'' + w^2 theta = -a / l: rad per (m/s^2)
    assert mm.input_gains[0, 0] == pytest.approx(-1.0 / length, rel=1e-12)
    assert mm.input_names == ("trolley",)


def test_double_pendulum_frequencies_are_the_closed_form():
    env = gym.make(
        "crane_envs/PlanarCrane-v0", double_pendulum=True, hook_mass=0.3, rigging_length=0.5
    )
    env.reset(seed=0)
    mm = env.unwrapped.modal_model()
    np.testing.assert_allclose(
        mm.frequencies, ref.double_pendulum_frequencies(1.0, 0.5, 0.3, 1.0), rtol=1e-9
    )
    assert mm.mode_names == ("low", "high")


def velocity_step_response(env_kwargs, input_name, dv=0.05, duration=12.0):
    """Link-1 angle after a velocity step dv (an acceleration impulse of area dv)."""
    probe = gym.make("crane_envs/PlanarCrane-v0", **env_kwargs).unwrapped
    names = probe.input_names
    env = gym.make(
        "crane_envs/PlanarCrane-v0", ideal_drive=True, actuated=names, **env_kwargs
    ).unwrapped
    env.reset(seed=0, options={"distance": 0.0})
    action = np.zeros(len(names), np.float32)
    action[names.index(input_name)] = dv / 0.5 if input_name != "hoist" else dv / 0.2
    t, theta = [], []
    link = 3 * len(names)
    for _ in range(round(duration / env.control_dt)):
        obs, *_ = env.step(action)
        t.append(env.time)
        theta.append(float(obs[link]))
    return env, np.array(t), np.array(theta)


@pytest.mark.parametrize(
    "kwargs, inputs",
    [
        ({}, ["trolley"]),
        ({"two_drives": True}, ["bridge", "trolley"]),
        ({"double_pendulum": True, "hook_mass": 0.5}, ["trolley"]),
        ({"double_pendulum": True, "two_drives": True}, ["bridge", "trolley"]),
    ],
)
def test_input_gains_predict_the_simulated_impulse_response(kwargs, inputs):
    """A velocity step dv gives theta_1(t) = sum_l phi_1l b_l dv sin(w_l t) / w_l."""
    for name in inputs:
        dv = 0.05
        env, t, theta = velocity_step_response(kwargs, name, dv)
        mm = env.modal_model()
        shapes = env.model.mode_shapes()
        j = mm.input_index(name)
        basis = np.column_stack([np.sin(w * t) for w in mm.frequencies])
        fitted, *_ = np.linalg.lstsq(basis, theta, rcond=None)
        predicted = shapes[0, :] * mm.input_gains[:, j] * dv / mm.frequencies
        np.testing.assert_allclose(fitted, predicted, rtol=0.01)
        assert np.max(np.abs(theta - basis @ predicted)) < 0.01 * np.max(np.abs(theta))


def test_hoist_gain_is_zero_and_hoisting_excites_no_swing():
    env, _, theta = velocity_step_response({"hoist": True}, "hoist", dv=0.1, duration=4.0)
    mm = env.modal_model()
    assert mm.input_gains[0, mm.input_index("hoist")] == 0.0
    assert np.max(np.abs(theta)) < 1e-9


def test_modal_state_space_is_block_diagonal_eq_12():
    mm = ModalModel([2.0, 5.0], [0.1, 0.0], [[1.0, -2.0], [0.5, 3.0]], ["a", "b"])
    a, b = mm.state_space()
    np.testing.assert_allclose(a[:2, :2], [[0, 1], [-4.0, -0.4]])
    np.testing.assert_allclose(a[2:, 2:], [[0, 1], [-25.0, 0.0]])
    assert np.all(a[:2, 2:] == 0) and np.all(a[2:, :2] == 0)
    np.testing.assert_allclose(b, [[0, 0], [1.0, -2.0], [0, 0], [0.5, 3.0]])
    assert mm.select_inputs(["b"]).input_gains.tolist() == [[-2.0], [3.0]]


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"frequencies": [0.0]}, "frequencies"),
        ({"frequencies": [float("nan")]}, "frequencies"),
        ({"damping_ratios": [1.0]}, "damping_ratios"),
        ({"damping_ratios": [-0.1]}, "damping_ratios"),
        ({"input_gains": [[1.0, 2.0]]}, "input_names"),
        ({"input_gains": [[float("inf")]]}, "input_gains"),
        ({"input_names": ["a", "a"], "input_gains": [[1.0, 1.0]]}, "input_names"),
    ],
)
def test_modal_model_rejects_bad_input(kwargs, name):
    args = {
        "frequencies": [1.0],
        "damping_ratios": [0.0],
        "input_gains": [[1.0]],
        "input_names": ["a"],
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        ModalModel(**args)


def test_unknown_input_name_is_a_clear_error():
    mm = ModalModel([1.0], [0.0], [[1.0]], ["trolley"])
    with pytest.raises(KeyError, match="slew"):
        mm.input_index("slew")
