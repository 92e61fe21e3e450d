"""ModalModel: validation, and the planar crane's modal model against theory and simulation."""

from __future__ import annotations

import dataclasses
import math
import sys

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401
from crane_envs import ModalModel
from crane_envs.modal import StateSpaceArrays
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


# ------------------------------------------------------------------ state-space export
def hand_poles(w, z):
    """-zeta w ± i w sqrt(1 - zeta^2) for each mode, written out."""
    out = []
    for wl, zl in zip(w, z, strict=True):
        wd = wl * math.sqrt(1.0 - zl * zl)
        out += [complex(-zl * wl, wd), complex(-zl * wl, -wd)]
    return np.array(sorted(out, key=lambda c: (c.real, c.imag)))


def by_value(poles):
    return np.array(sorted(np.asarray(poles, dtype=complex), key=lambda c: (c.real, c.imag)))


def damped_step(w, z, t):
    """Unit-gain step response of q'' + 2 z w q' + w^2 q = w^2 (closed form) and its rate."""
    wd = w * math.sqrt(1.0 - z * z)
    decay = np.exp(-z * w * t)
    q = 1.0 - decay * (np.cos(wd * t) + z / math.sqrt(1.0 - z * z) * np.sin(wd * t))
    q_rate = w * w / wd * decay * np.sin(wd * t)
    return q, q_rate


TWO_MODES = ModalModel(
    [2.0, 5.0], [0.1, 0.3], [[1.0, -2.0], [0.5, 3.0]], ["trolley", "bridge"], ["low", "high"]
)


def test_statespace_poles_are_the_damped_mode_pairs():
    for w, z in (([2.0, 5.0], [0.1, 0.3]), ([3.1321], [0.0]), ([0.7, 1.4, 9.0], [0.0, 0.5, 0.9])):
        mm = ModalModel(w, z, np.ones((len(w), 1)), ["trolley"])
        ss = mm.to_statespace()
        expected = hand_poles(w, z)
        np.testing.assert_allclose(by_value(np.linalg.eigvals(ss.A)), expected, atol=1e-12)
        np.testing.assert_allclose(by_value(ss.poles()), expected, atol=1e-12)


@pytest.mark.parametrize(
    "output, rows, names",
    [
        ("position", [0, 2], ("q_low", "q_high")),
        ("rate", [1, 3], ("qdot_low", "qdot_high")),
        ("state", [0, 1, 2, 3], ("q_low", "qdot_low", "q_high", "qdot_high")),
    ],
)
def test_statespace_arrays_and_names(output, rows, names):
    ss = TWO_MODES.to_statespace(output)
    a, b = TWO_MODES.state_space()
    np.testing.assert_array_equal(ss.A, a)
    np.testing.assert_array_equal(ss.B, b)
    np.testing.assert_array_equal(ss.C, np.eye(4)[rows])
    np.testing.assert_array_equal(ss.D, np.zeros((len(rows), 2)))
    assert ss.state_names == ("q_low", "qdot_low", "q_high", "qdot_high")
    assert ss.input_names == ("a_trolley", "a_bridge")
    assert ss.output_names == names
    assert (ss.n_states, ss.n_inputs, ss.n_outputs) == (4, 2, len(rows))


def test_statespace_step_response_is_the_damped_oscillators():
    """scipy.signal.lsim of constant accelerations against the closed form, mode by mode."""
    signal = pytest.importorskip("scipy.signal")
    ss = TWO_MODES.to_statespace("state")
    u0 = np.array([0.3, -0.2])  # m/s^2 on each actuator
    t = np.linspace(0.0, 12.0, 2401)
    _, y, _ = signal.lsim(signal.StateSpace(ss.A, ss.B, ss.C, ss.D), np.tile(u0, (t.size, 1)), t)
    for l_, (w, z) in enumerate(zip([2.0, 5.0], [0.1, 0.3], strict=True)):
        force = float(TWO_MODES.input_gains[l_] @ u0)  # sum_k b^l_k a_k
        q, q_rate = damped_step(w, z, t)
        np.testing.assert_allclose(y[:, 2 * l_], force / w**2 * q, atol=1e-6 * abs(force))
        np.testing.assert_allclose(y[:, 2 * l_ + 1], force / w**2 * q_rate, atol=1e-6)
    # DC gain -C A^-1 B: b^l_k / w_l^2 on the positions
    dc = -ss.C @ np.linalg.solve(ss.A, ss.B)
    np.testing.assert_allclose(dc[[0, 2]], TWO_MODES.input_gains / np.array([[4.0], [25.0]]))


def test_statespace_impulse_response_matches_the_simulated_crane():
    """A velocity step dv of the trolley is an acceleration impulse of area dv."""
    signal = pytest.importorskip("scipy.signal")
    kwargs = {"damping_ratio": 0.05, "cable_length": 1.245}
    env, t, theta = velocity_step_response(kwargs, "trolley", dv=0.05, duration=6.0)
    ss = env.modal_model().to_statespace()
    _, y = signal.impulse(signal.StateSpace(ss.A, ss.B, ss.C, ss.D), T=np.concatenate([[0], t]))
    predicted = 0.05 * y[1:]
    assert np.max(np.abs(theta - predicted)) < 0.01 * np.max(np.abs(theta))


def test_statespace_as_python_control_system():
    control = pytest.importorskip("control")
    sys_ = TWO_MODES.to_statespace(as_control=True)
    assert isinstance(sys_, control.StateSpace)
    assert sys_.isctime()
    np.testing.assert_allclose(by_value(sys_.poles()), hand_poles([2.0, 5.0], [0.1, 0.3]))
    assert sys_.state_labels == ["q_low", "qdot_low", "q_high", "qdot_high"]
    assert sys_.input_labels == ["a_trolley", "a_bridge"]
    assert sys_.output_labels == ["q_low", "q_high"]
    np.testing.assert_allclose(
        control.dcgain(sys_), TWO_MODES.input_gains / np.array([[4.0], [25.0]]), rtol=1e-12
    )
    # the step response of one input through python-control: the closed form
    t = np.linspace(0.0, 10.0, 1001)
    response = control.step_response(sys_, t, input=1)
    outputs = np.asarray(response.outputs).reshape(2, t.size)  # (outputs, times)
    for l_, (w, z) in enumerate(zip([2.0, 5.0], [0.1, 0.3], strict=True)):
        q, _ = damped_step(w, z, t)
        gain = TWO_MODES.input_gains[l_, 1] / w**2
        np.testing.assert_allclose(outputs[l_], gain * q, atol=1e-6)
    named = TWO_MODES.to_statespace("rate").to_control(name="crane")
    assert named.name == "crane" and named.output_labels == ["qdot_low", "qdot_high"]


def test_statespace_without_python_control_says_how_to_install_it(monkeypatch):
    monkeypatch.setitem(sys.modules, "control", None)  # import control raises
    with pytest.raises(ImportError, match="pip install control"):
        TWO_MODES.to_statespace(as_control=True)
    assert isinstance(TWO_MODES.to_statespace(), StateSpaceArrays)  # the arrays need nothing


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"output": "velocity"}, "output"),
        ({"output": 0}, "output"),
        ({"as_control": "yes"}, "as_control"),
        ({"as_control": 1}, "as_control"),
    ],
)
def test_statespace_bad_arguments_raise_value_error(kwargs, name):
    with pytest.raises(ValueError, match=name):
        TWO_MODES.to_statespace(**kwargs)


def test_statespace_arrays_are_frozen_and_checked():
    ss = TWO_MODES.to_statespace()
    with pytest.raises(dataclasses.FrozenInstanceError):
        ss.A = np.eye(4)  # type: ignore[misc]
    with pytest.raises(ValueError, match="read-only"):
        ss.B[1, 0] = 7.0
    with pytest.raises(ValueError, match="C must have shape"):
        StateSpaceArrays(ss.A, ss.B, np.eye(3), ss.D, ss.state_names, ss.input_names, ("y",))
    with pytest.raises(ValueError, match="input_names must be 2 unique names"):
        StateSpaceArrays(ss.A, ss.B, ss.C, ss.D, ss.state_names, ("u", "u"), ss.output_names)
    twins = ModalModel([1.0, 2.0], [0.0, 0.0], [[1.0], [1.0]], ["x"], ["m", "m"])
    assert twins.to_statespace().output_names == ("q_mode0", "q_mode1")
