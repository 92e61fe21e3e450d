"""Shaping of sampled commands and reference commands, checked with scipy.signal.lsim."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from baselines.multi_input import mi_zv
from baselines.reference_commands import (
    SampledCommand,
    bang_coast_bang_command,
    pulse_command,
    shape_command,
    shape_multi_input,
    shape_samples,
    step_command,
    trapezoidal_move,
)
from baselines.shapers import Shaper, zv, zvd
from crane_envs.modal import ModalModel

DT = 0.01


def residual_after(u, omega, zeta, dt=DT, settle=3.0):
    """Residual amplitude of q'' + 2 zeta w q' + w^2 q = w^2 u after u has settled (lsim, ZOH)."""
    u = np.concatenate((u, np.full(int(settle / dt), u[-1])))
    sys_ = signal.lti(
        [[0, 1], [-(omega**2), -2 * zeta * omega]], [[0], [omega**2]], [[1, 0]], [[0]]
    )
    _, _, x = signal.lsim(sys_, u, np.arange(u.size) * dt, interp=False)
    e, de = x[-1, 0] - u[-1], x[-1, 1]
    wd = omega * math.sqrt(1 - zeta**2)
    return math.hypot(e, (de + zeta * omega * e) / wd)


def round_to_grid(shaper, dt):
    """Naive alternative: each impulse moved to the nearest sample."""
    times = np.round(shaper.times / dt) * dt
    return Shaper(shaper.amplitudes, times)


@pytest.mark.parametrize(("make", "zeta"), [(zv, 0.0), (zv, 0.05), (zvd, 0.0), (zvd, 0.05)])
def test_shaped_step_off_grid_leaves_little_vibration(make, zeta):
    # T/2 = 1.2345 s is not a multiple of dt = 0.01 s.
    wd = math.pi / 1.2345
    omega = wd / math.sqrt(1 - zeta**2)
    shaper = make(omega, zeta)
    assert abs(shaper.times[1] / DT - round(shaper.times[1] / DT)) > 0.3
    step = np.ones(100)
    shaped = shape_samples(step, DT, shaper)
    unshaped = residual_after(step, omega, zeta)
    assert residual_after(shaped, omega, zeta) < 1e-3 * unshaped
    # Rounding the impulse to the nearest sample is far worse: the split matters.
    rounded = shape_samples(step, DT, round_to_grid(shaper, DT))
    assert residual_after(rounded, omega, zeta) > 10 * residual_after(shaped, omega, zeta)
    # DC gain exactly one.
    assert shaped[-1] == pytest.approx(1.0, abs=1e-15)


def test_split_puts_the_fractions_on_the_two_neighbouring_samples():
    impulse = np.zeros(1)
    impulse[0] = 1.0
    out = shape_samples(impulse, 0.1, Shaper([0.5, 0.5], [0.0, 0.23]), extend="zero")
    expected = np.zeros(out.size)
    expected[0] = 0.5
    expected[2] = 0.5 * 0.7
    expected[3] = 0.5 * 0.3
    np.testing.assert_allclose(out, expected, atol=1e-15)
    assert out.size == 1 + math.ceil(0.23 / 0.1) + 1


def test_on_grid_impulses_are_not_split():
    out = shape_samples([1.0], 0.5, Shaper([0.25, 0.75], [0.0, 1.5]), extend="zero")
    np.testing.assert_allclose(out, [0.25, 0.0, 0.0, 0.75, 0.0], atol=1e-15)


def test_hold_and_zero_extensions():
    s = zv(3.0)
    held = shape_samples([1.0, 1.0], DT, s, extend="hold")
    zeroed = shape_samples([1.0, 1.0], DT, s, extend="zero")
    assert held[-1] == pytest.approx(1.0)
    assert zeroed[-1] == 0.0
    assert np.sum(zeroed) == pytest.approx(2.0)  # the integral is kept: DC gain one
    with pytest.raises(ValueError, match="extend"):
        shape_samples([1.0], DT, s, extend="wrap")  # type: ignore[arg-type]


def test_shape_command_and_pulse_integral():
    cmd = pulse_command(4.0, DT, width=1.5, amplitude=0.8)
    shaped = shape_command(cmd, zvd(2.2, 0.1), extend="zero")
    assert shaped.dt == DT
    assert shaped.integral() == pytest.approx(cmd.integral(), abs=1e-12)
    assert cmd.integral() == pytest.approx(1.2, abs=1e-12)


def test_step_and_pulse_off_grid_cell_averages():
    step = step_command(0.05, DT, amplitude=2.0, t_step=0.025)
    np.testing.assert_allclose(step.values, [0.0, 0.0, 1.0, 2.0, 2.0], atol=1e-12)
    pulse = pulse_command(0.05, DT, width=0.02, t_start=0.005)
    np.testing.assert_allclose(pulse.values, [0.5, 1.0, 0.5, 0.0, 0.0], atol=1e-12)
    assert step.n_samples == 5 and step.duration == pytest.approx(0.05)
    np.testing.assert_allclose(step.times, np.arange(5) * DT)


def test_bang_coast_bang():
    cmd = bang_coast_bang_command(3.0, DT, t_bang=0.5, t_coast=1.0, amplitude=2.0)
    assert cmd.integral() == pytest.approx(0.0, abs=1e-12)  # ends at rest
    v = np.cumsum(cmd.values) * DT
    assert np.sum(v) * DT == pytest.approx(2.0 * 0.5 * (0.5 + 1.0), abs=1e-3)
    assert cmd.values.max() == pytest.approx(2.0) and cmd.values.min() == pytest.approx(-2.0)


def test_trapezoidal_move_trapezoid_and_triangle():
    mv = trapezoidal_move(2.0, 1.0, 0.5)
    assert mv.t_accel == pytest.approx(2.0) and mv.t_coast == pytest.approx(0.0)
    long = trapezoidal_move(5.0, 1.0, 2.0)
    assert long.t_accel == pytest.approx(0.5)
    assert long.t_coast == pytest.approx(4.5)
    assert long.duration == pytest.approx(5.5)
    short = trapezoidal_move(0.1, 1.0, 2.0)
    assert short.t_coast == 0.0
    assert short.v_peak == pytest.approx(math.sqrt(0.1 * 2.0))
    back = trapezoidal_move(-3.0, 0.7, 1.1)
    assert back.v_peak == pytest.approx(-0.7)
    for m in (long, short, back):
        t = np.linspace(0.0, m.duration + 1.0, 20001)
        assert m.position(m.duration) == pytest.approx(m.distance, abs=1e-12)
        assert np.max(np.abs(m.velocity(t))) <= 1.0 + 1e-12
        # Velocity is the derivative of position, acceleration that of velocity.
        np.testing.assert_allclose(np.gradient(m.position(t), t), m.velocity(t), atol=2e-3)
        dv = np.gradient(m.velocity(t), t)
        inside = np.abs(dv - m.acceleration(t)) > 1e-6
        assert np.mean(inside) < 0.002  # differs only at the corners


def test_trapezoidal_velocity_command_travels_exactly_the_distance():
    mv = trapezoidal_move(1.234, 0.4, 0.9)
    cmd = mv.velocity_command(DT)
    assert cmd.integral() == pytest.approx(1.234, abs=1e-12)
    acc = mv.acceleration_command(DT, t_final=mv.duration + 1.0)
    assert acc.integral() == pytest.approx(0.0, abs=1e-12)
    # Shaped with an off-grid ZV, the move still covers the distance.
    shaped = shape_command(cmd, zv(2.9, 0.02), extend="zero")
    assert shaped.integral() == pytest.approx(1.234, abs=1e-12)


def test_shaped_trapezoidal_move_cancels_swing():
    omega = 2.9
    mv = trapezoidal_move(1.0, 0.5, 1.0)
    vel = mv.velocity_command(DT)
    shaped = shape_command(vel, zv(omega), extend="zero")
    # Position command from the ZOH velocity, then the pendulum-like oscillator.
    pos_raw = np.cumsum(vel.values) * DT
    pos = np.cumsum(shaped.values) * DT
    assert residual_after(pos, omega, 0.0) < 1e-3 * residual_after(pos_raw, omega, 0.0)


def test_shape_multi_input_commands_cancel_the_mode():
    omega = 2.9  # T/2 = 1.0833 s, off the 0.01 s grid
    model = ModalModel([omega], [0.0], [[1.0, -0.5]], ["base", "slew"])
    mi = mi_zv(model, "base", "slew")
    ref = step_command(1.0, DT)
    cmds = shape_multi_input(ref, mi)
    assert set(cmds) == {"base", "slew"}
    assert cmds["base"].n_samples == cmds["slew"].n_samples
    np.testing.assert_allclose(cmds["base"].values[: ref.n_samples], ref.values)
    modal_input = 1.0 * cmds["base"].values - 0.5 * cmds["slew"].values
    unshaped = residual_after(ref.values, omega, 0.0)
    assert residual_after(modal_input, omega, 0.0) < 1e-3 * unshaped


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: SampledCommand([1.0, np.nan], DT), "finite"),
        (lambda: SampledCommand([[1.0]], DT), "1-D"),
        (lambda: SampledCommand([], DT), "1-D"),
        (lambda: SampledCommand([1.0], 0.0), "dt"),
        (lambda: shape_samples([1.0], -DT, zv(1.0)), "dt"),
        (lambda: step_command(0.0, DT), "t_final"),
        (lambda: step_command(1.0, DT, t_step=-1.0), "t_step"),
        (lambda: pulse_command(1.0, DT, width=0.0), "width"),
        (lambda: bang_coast_bang_command(1.0, DT, 0.1, -1.0), "t_coast"),
        (lambda: trapezoidal_move(1.0, 0.0, 1.0), "v_max"),
        (lambda: trapezoidal_move(1.0, 1.0, -1.0), "a_max"),
        (lambda: trapezoidal_move(np.inf, 1.0, 1.0), "distance"),
    ],
)
def test_bad_input_names_the_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()
