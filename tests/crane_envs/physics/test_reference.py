"""Checks of the independent reference ODE models against closed forms.

Every test here can fail if the reference equations were wrong: frequencies,
periods, conserved quantities, damping ratios, equilibria and adiabatic
invariants are computed independently (in closed form or with numpy) and
compared with what the integrated equations produce.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline

from crane_envs.physics.reference import (
    DoublePendulumSolution,
    PendulumSolution,
    double_pendulum_energy,
    double_pendulum_frequencies,
    double_pendulum_linear_matrices,
    large_swing_period,
    pendulum_energy,
    simulate_double_pendulum,
    simulate_pendulum,
    small_swing_frequency,
)

G = 9.81

# Hook/payload configuration used by the double-pendulum tests (m, m, kg, kg).
L1, L2, M1, M2 = 1.0, 0.6, 3.0, 7.0
DOUBLE = {"cable_length": L1, "rigging_length": L2, "hook_mass": M1, "payload_mass": M2}


# --------------------------------------------------------------------------- #
# Helpers (the test's own, independent of the module under test)
# --------------------------------------------------------------------------- #
def zero_crossings(t: np.ndarray, y: np.ndarray, y_dot: np.ndarray) -> np.ndarray:
    """Return the times where y crosses zero (cubic Hermite interpolant, O(h^4))."""
    roots = CubicHermiteSpline(t, y, y_dot).roots(extrapolate=False)
    return np.unique(roots[np.isfinite(roots)])


def maxima(t: np.ndarray, y: np.ndarray, y_dot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return times and values of the positive local maxima of y (Hermite interpolant)."""
    spline = CubicHermiteSpline(t, y, y_dot)
    ts = spline.derivative().roots(extrapolate=False)
    ts = np.unique(ts[np.isfinite(ts)])
    ts = ts[spline.derivative(2)(ts) < 0.0]
    values = spline(ts)
    keep = values > 0.0
    return ts[keep], values[keep]


def angular_frequency_from_crossings(crossings: np.ndarray) -> float:
    """Return the mean angular frequency from successive zero crossings (half periods)."""
    n_half = crossings.size - 1
    return math.pi * n_half / (crossings[-1] - crossings[0])


def damping_ratio_from_peaks(peaks: np.ndarray) -> float:
    """Return the damping ratio from the logarithmic decrement of successive peaks."""
    n = peaks.size - 1
    delta = math.log(peaks[0] / peaks[-1]) / n
    return delta / math.sqrt(4.0 * math.pi**2 + delta**2)


def linear_matrices() -> tuple[np.ndarray, np.ndarray]:
    """Return M0 and K0 of the hook/payload pendulum, written out here for the tests."""
    m0 = np.array([[(M1 + M2) * L1**2, M2 * L1 * L2], [M2 * L1 * L2, M2 * L2**2]])
    k0 = np.diag([(M1 + M2) * G * L1, M2 * G * L2])
    return m0, k0


def numpy_modes() -> tuple[np.ndarray, np.ndarray]:
    """Return eigenfrequencies (ascending, rad/s) and eigenvectors of M0^-1 K0 (numpy)."""
    m0, k0 = linear_matrices()
    lam, phi = np.linalg.eig(np.linalg.solve(m0, k0))
    order = np.argsort(lam.real)
    return np.sqrt(lam.real[order]), phi.real[:, order]


# --------------------------------------------------------------------------- #
# Single pendulum: closed forms
# --------------------------------------------------------------------------- #
def test_small_swing_frequency_from_zero_crossings() -> None:
    length = 2.0
    omega0 = small_swing_frequency(length)
    assert omega0 == pytest.approx(math.sqrt(G / length), rel=1e-15)
    t = np.arange(0.0, 40.0, 0.01)
    sol = simulate_pendulum((0.0, t[-1]), math.radians(0.5), 0.0, cable_length=length, t_eval=t)
    crossings = zero_crossings(sol.t, sol.theta, sol.theta_dot)
    assert crossings.size > 20
    measured = angular_frequency_from_crossings(crossings)
    assert measured == pytest.approx(omega0, rel=1e-5)
    # The remaining deviation is the amplitude effect (about theta0^2 / 16).
    exact = 2 * math.pi / large_swing_period(length, math.radians(0.5))
    assert measured == pytest.approx(exact, rel=1e-9)


@pytest.mark.parametrize("amplitude_deg", [30.0, 60.0])
def test_large_swing_period_matches_elliptic_integral(amplitude_deg: float) -> None:
    length = 1.245
    amplitude = math.radians(amplitude_deg)
    period = large_swing_period(length, amplitude)
    # Series check of the closed form itself: T/T0 = 1 + k^2/4 + 9k^4/64 + ...
    k2 = math.sin(amplitude / 2) ** 2
    series = 1 + k2 / 4 + 9 * k2**2 / 64 + 25 * k2**3 / 256 + 1225 * k2**4 / 16384
    t0 = 2 * math.pi * math.sqrt(length / G)
    assert period / t0 == pytest.approx(series, rel=2e-3)
    assert period > t0

    t = np.arange(0.0, 12.0 * period, period / 400)
    sol = simulate_pendulum((0.0, t[-1]), amplitude, 0.0, cable_length=length, t_eval=t)
    crossings = zero_crossings(sol.t, sol.theta, sol.theta_dot)
    measured = 2 * (crossings[-1] - crossings[0]) / (crossings.size - 1)
    assert measured == pytest.approx(period, rel=1e-6)


def test_large_swing_period_small_amplitude_limit() -> None:
    assert large_swing_period(1.0, 0.0) == pytest.approx(2 * math.pi / math.sqrt(G), rel=1e-15)
    assert large_swing_period(1.0, 1e-4) == pytest.approx(
        2 * math.pi / math.sqrt(G) * (1 + 1e-8 / 16), rel=1e-12
    )


def test_energy_conserved_without_damping() -> None:
    length, mass = 1.5, 2.0
    sol = simulate_pendulum(
        (0.0, 30.0), math.radians(60.0), 0.5, cable_length=length, t_eval=np.linspace(0, 30, 3001)
    )
    energy = pendulum_energy(sol.theta, sol.theta_dot, length, mass, G)
    e0 = pendulum_energy(math.radians(60.0), 0.5, length, mass, G)
    assert e0 == pytest.approx(
        0.5 * mass * length**2 * 0.25 + mass * G * length * (1 - math.cos(math.radians(60))),
        rel=1e-14,
    )
    assert np.max(np.abs(energy - e0)) / e0 < 1e-8


def test_pendulum_energy_zero_at_rest_and_scalar() -> None:
    assert pendulum_energy(0.0, 0.0, 1.0, 1.0, G) == 0.0
    assert isinstance(pendulum_energy(0.1, 0.0, 1.0, 1.0), float)


def test_free_swing_tension_closed_form() -> None:
    # Released at rest from theta0: T/m = g (3 cos(theta) - 2 cos(theta0)).
    length, theta0 = 0.8, math.radians(60.0)
    sol = simulate_pendulum(
        (0.0, 5.0), theta0, 0.0, cable_length=length, t_eval=np.linspace(0, 5, 501)
    )
    expected = G * (3 * np.cos(sol.theta) - 2 * math.cos(theta0))
    np.testing.assert_allclose(sol.cable_tension_per_mass, expected, rtol=0, atol=1e-8)
    np.testing.assert_allclose(sol.x_rel**2 + sol.y_rel**2, length**2, rtol=1e-14)
    np.testing.assert_allclose(sol.x_rel, length * np.sin(sol.theta), rtol=1e-14)
    assert np.all(sol.y_rel < 0)  # payload below the suspension point


@pytest.mark.parametrize("zeta", [0.02, 0.1, 0.3])
def test_damped_free_swing_logarithmic_decrement(zeta: float) -> None:
    length = 1.5
    omega = small_swing_frequency(length)
    t_end = 8 * 2 * math.pi / omega
    t = np.linspace(0.0, t_end, 4001)
    sol = simulate_pendulum(
        (0.0, t_end),
        math.radians(0.5),
        0.0,
        cable_length=length,
        damping_ratio=zeta,
        t_eval=t,
    )
    times, peaks = maxima(sol.t, sol.theta, sol.theta_dot)
    assert peaks.size >= 5
    assert damping_ratio_from_peaks(peaks) == pytest.approx(zeta, rel=1e-3)
    # Peaks are one damped period apart.
    damped_period = 2 * math.pi / (omega * math.sqrt(1 - zeta**2))
    assert np.mean(np.diff(times)) == pytest.approx(damped_period, rel=1e-4)


def test_constant_trolley_acceleration_settles_at_tilt() -> None:
    accel, length = 1.5, 1.0
    sol = simulate_pendulum(
        (0.0, 40.0),
        0.0,
        0.0,
        cable_length=length,
        suspension_acceleration=lambda t: accel,
        damping_ratio=0.3,
    )
    assert sol.theta[-1] == pytest.approx(-math.atan(accel / G), abs=1e-9)
    assert abs(sol.theta_dot[-1]) < 1e-9
    # Cable carries gravity plus the inertial force: T/m = sqrt(g^2 + a^2).
    assert sol.cable_tension_per_mass[-1] == pytest.approx(math.hypot(G, accel), rel=1e-9)
    # The payload lags behind an accelerating trolley.
    assert np.min(sol.theta) < -math.atan(accel / G)


def pulse_response(
    theta0: float, length: float, accel: Callable[[float], float], t_pulse: float, t: np.ndarray
) -> PendulumSolution:
    """Return the swing from rest at ``theta0`` (rad) under a trolley pulse ending at ``t_pulse``.

    Output at the times ``t`` (s, from 0); the pulse's end is a breakpoint.
    """
    return simulate_pendulum(
        (0.0, float(t[-1])),
        theta0,
        0.0,
        cable_length=length,
        suspension_acceleration=accel,
        breakpoints=[t_pulse],
        t_eval=t,
    )


@pytest.mark.parametrize("closed_right", [False, True])
def test_acceleration_pulse_matches_linear_closed_form(closed_right: bool) -> None:
    # theta'' + w^2 theta = -a_s / l; a pulse of tiny amplitude keeps it linear.
    # Both ways of writing the step (t < t1 or t <= t1) must give the same answer.
    accel, length, t_pulse = 1e-3, 1.2, 1.3

    def pulse(t: float) -> float:
        on = t <= t_pulse if closed_right else t < t_pulse
        return accel if on else 0.0

    omega = math.sqrt(G / length)
    t = np.linspace(0.0, 10.0, 1001)
    sol = pulse_response(0.0, length, pulse, t_pulse, t)
    static = accel / G
    th_p = -static * (1 - math.cos(omega * t_pulse))
    thd_p = -static * omega * math.sin(omega * t_pulse)
    tau = t - t_pulse
    expected = np.where(
        t < t_pulse,
        -static * (1 - np.cos(omega * t)),
        th_p * np.cos(omega * tau) + thd_p / omega * np.sin(omega * tau),
    )
    np.testing.assert_allclose(sol.theta, expected, rtol=0, atol=1e-6 * static)


def test_outputs_exactly_at_t_eval_across_breakpoints() -> None:
    t = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    sol = simulate_pendulum(
        (0.0, 1.0), 0.1, 0.0, cable_length=1.0, breakpoints=[0.5, 0.3, 0.5, 7.0], t_eval=t
    )
    np.testing.assert_array_equal(sol.t, t)
    plain = simulate_pendulum((0.0, 1.0), 0.1, 0.0, cable_length=1.0, t_eval=t)
    np.testing.assert_allclose(sol.theta, plain.theta, atol=1e-9)
    assert isinstance(sol, PendulumSolution)
    with pytest.raises(ValueError):
        sol.theta[0] = 1.0  # read-only arrays


# --------------------------------------------------------------------------- #
# Single pendulum: hoisting
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize(("l_start", "l_end"), [(4.0, 1.0), (1.0, 4.0)])
def test_hoisting_adiabatic_invariant(l_start: float, l_end: float) -> None:
    # Slow hoisting keeps E/omega constant: amplitude ~ l^(-3/4).
    rate = 0.05  # m/s
    t_hoist = abs(l_end - l_start) / rate
    sign = math.copysign(1.0, l_end - l_start)

    def cable(t: float) -> tuple[float, float, float]:
        if t < t_hoist:
            return l_start + sign * rate * t, sign * rate, 0.0
        return l_end, 0.0, 0.0

    theta0 = math.radians(2.0)
    sol = simulate_pendulum(
        (0.0, t_hoist + 5.0), theta0, 0.0, cable_length=cable, breakpoints=[t_hoist]
    )
    assert sol.cable_length[-1] == l_end
    energy = pendulum_energy(sol.theta[-1], sol.theta_dot[-1], l_end, 1.0, G)
    amplitude = math.acos(1 - energy / (G * l_end))
    expected = theta0 * (l_start / l_end) ** 0.75
    assert amplitude == pytest.approx(expected, rel=0.03)


def test_hoisting_tension_without_swing() -> None:
    # At theta = 0 the payload only moves vertically: T/m = g - l''.
    l_ddot = -0.3

    def cable(t: float) -> tuple[float, float, float]:
        return 2.0 + 0.5 * l_ddot * t * t, l_ddot * t, l_ddot

    sol = simulate_pendulum((0.0, 2.0), 0.0, 0.0, cable_length=cable)
    np.testing.assert_array_equal(sol.theta, 0.0)
    np.testing.assert_allclose(sol.cable_tension_per_mass, G - l_ddot, rtol=1e-14)
    np.testing.assert_allclose(sol.cable_length, 2.0 + 0.5 * l_ddot * sol.t**2, rtol=1e-14)


def test_reeling_in_pumps_swing_coriolis_sign() -> None:
    # Pure Coriolis term: reeling in (l_dot < 0) raises the swing rate.
    def cable(t: float) -> tuple[float, float, float]:
        return 2.0 - 0.2 * t, -0.2, 0.0

    fixed = simulate_pendulum((0.0, 0.2), 0.0, 0.1, cable_length=2.0)
    reeled = simulate_pendulum((0.0, 0.2), 0.0, 0.1, cable_length=cable)
    assert reeled.theta_dot[-1] > fixed.theta_dot[-1]
    # Angular momentum about the suspension point, l^2 theta_dot, is conserved
    # by the Coriolis term alone (gravity torque removed at small angle / short time).
    no_gravity = simulate_pendulum((0.0, 0.2), 0.0, 0.1, cable_length=cable, g=1e-12)
    l_end = 2.0 - 0.2 * no_gravity.t[-1]
    assert l_end**2 * no_gravity.theta_dot[-1] == pytest.approx(2.0**2 * 0.1, rel=1e-9)


# --------------------------------------------------------------------------- #
# Double pendulum
# --------------------------------------------------------------------------- #
def test_double_pendulum_frequencies_match_numpy_eigenvalues() -> None:
    omegas = np.array(double_pendulum_frequencies(L1, L2, M1, M2, G))
    reference, _ = numpy_modes()
    np.testing.assert_allclose(omegas, reference, rtol=1e-12)
    assert omegas[0] < omegas[1]
    lin = double_pendulum_linear_matrices(L1, L2, M1, M2, 0.1, G)
    m0, k0 = linear_matrices()
    np.testing.assert_allclose(lin.mass, m0, rtol=1e-15)
    np.testing.assert_allclose(lin.stiffness, k0, rtol=1e-15)
    np.testing.assert_allclose(lin.frequencies, omegas, rtol=1e-15)
    np.testing.assert_allclose(lin.input_vector, [(M1 + M2) * L1, M2 * L2], rtol=1e-15)


def test_double_pendulum_frequencies_limits() -> None:
    # Negligible payload: the hook swings on l1, the payload on l2 from the hook.
    w1, w2 = double_pendulum_frequencies(1.0, 0.25, 1.0, 1e-12)
    assert w1 == pytest.approx(math.sqrt(G / 1.0), rel=1e-9)
    assert w2 == pytest.approx(math.sqrt(G / 0.25), rel=1e-9)
    # Negligible hook: a single pendulum of length l1 + l2 (and a fast mode).
    w1, w2 = double_pendulum_frequencies(1.0, 0.5, 1e-9, 1.0)
    assert w1 == pytest.approx(math.sqrt(G / 1.5), rel=1e-6)
    assert w2 > 1e3


def test_modal_damping_matrix_matches_definition() -> None:
    zeta = 0.07
    omegas, phi = numpy_modes()
    m0, _ = linear_matrices()
    expected = m0 @ phi @ np.diag(2 * zeta * omegas) @ np.linalg.inv(phi)
    lin = double_pendulum_linear_matrices(L1, L2, M1, M2, zeta, G)
    np.testing.assert_allclose(lin.damping, expected, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("mode", [0, 1])
def test_double_pendulum_modal_frequencies_from_zero_crossings(mode: int) -> None:
    omegas = double_pendulum_frequencies(L1, L2, M1, M2, G)
    _, phi = numpy_modes()
    shape = phi[:, mode] / np.max(np.abs(phi[:, mode]))
    q0 = 1e-3 * shape
    period = 2 * math.pi / omegas[mode]
    t = np.arange(0.0, 30 * period, period / 200)
    sol = simulate_double_pendulum((0.0, t[-1]), (q0[0], q0[1], 0.0, 0.0), **DOUBLE, t_eval=t)
    for theta, rate in ((sol.theta1, sol.theta1_dot), (sol.theta2, sol.theta2_dot)):
        crossings = zero_crossings(sol.t, theta, rate)
        assert angular_frequency_from_crossings(crossings) == pytest.approx(omegas[mode], rel=1e-4)
    # The mode stays pure: the shape is kept at every sample.
    np.testing.assert_allclose(sol.theta2 * shape[0], sol.theta1 * shape[1], atol=1e-8)


@pytest.mark.parametrize("mode", [0, 1])
def test_double_pendulum_modal_damping_ratio(mode: int) -> None:
    zeta = 0.05
    omegas = double_pendulum_frequencies(L1, L2, M1, M2, G)
    _, phi = numpy_modes()
    q0 = 1e-3 * phi[:, mode] / np.max(np.abs(phi[:, mode]))
    period = 2 * math.pi / omegas[mode]
    t = np.arange(0.0, 8 * period, period / 400)
    sol = simulate_double_pendulum(
        (0.0, t[-1]), (q0[0], q0[1], 0.0, 0.0), **DOUBLE, damping_ratio=zeta, t_eval=t
    )
    _, peaks = maxima(sol.t, sol.theta1 * np.sign(q0[0]), sol.theta1_dot * np.sign(q0[0]))
    assert damping_ratio_from_peaks(peaks) == pytest.approx(zeta, rel=1e-3)


def test_double_pendulum_energy_conserved() -> None:
    t = np.linspace(0.0, 20.0, 2001)
    sol = simulate_double_pendulum((0.0, 20.0), (0.6, -0.9, 0.0, 1.0), **DOUBLE, t_eval=t)
    energy = double_pendulum_energy(
        sol.theta1, sol.theta2, sol.theta1_dot, sol.theta2_dot, **DOUBLE, g=G
    )
    e0 = energy[0]
    assert e0 > 0
    assert np.max(np.abs(energy - e0)) / e0 < 1e-8
    assert isinstance(sol, DoublePendulumSolution)
    # Positions: the rigging keeps its length.
    dx = sol.payload_x_rel - sol.hook_x_rel
    dy = sol.payload_y_rel - sol.hook_y_rel
    np.testing.assert_allclose(np.hypot(dx, dy), L2, rtol=1e-13)
    np.testing.assert_allclose(np.hypot(sol.hook_x_rel, sol.hook_y_rel), L1, rtol=1e-13)


def test_double_pendulum_energy_matches_cartesian_kinetic_energy() -> None:
    th1, th2, w1, w2 = 0.3, -0.5, 0.7, -1.1
    v1 = np.array([L1 * math.cos(th1) * w1, L1 * math.sin(th1) * w1])
    v2 = v1 + np.array([L2 * math.cos(th2) * w2, L2 * math.sin(th2) * w2])
    y1 = -L1 * math.cos(th1)
    y2 = y1 - L2 * math.cos(th2)
    expected = (
        0.5 * M1 * v1 @ v1 + 0.5 * M2 * v2 @ v2 + M1 * G * (y1 + L1) + M2 * G * (y2 + L1 + L2)
    )
    assert double_pendulum_energy(th1, th2, w1, w2, **DOUBLE, g=G) == pytest.approx(
        expected, rel=1e-14
    )


def test_double_pendulum_constant_acceleration_settles_at_tilt() -> None:
    accel = 2.0
    sol = simulate_double_pendulum(
        (0.0, 40.0),
        (0.0, 0.0, 0.0, 0.0),
        **DOUBLE,
        suspension_acceleration=lambda t: accel,
        damping_ratio=0.3,
    )
    tilt = -math.atan(accel / G)
    assert sol.theta1[-1] == pytest.approx(tilt, abs=1e-9)
    assert sol.theta2[-1] == pytest.approx(tilt, abs=1e-9)


def test_double_pendulum_light_payload_reduces_to_single_pendulum() -> None:
    # With m2 -> 0 the hook obeys the single-pendulum equation (input term included).
    t_pulse = 0.8

    def accel(t: float) -> float:
        return 3.0 if t < t_pulse else 0.0

    t = np.linspace(0.0, 6.0, 601)
    double = simulate_double_pendulum(
        (0.0, 6.0),
        (0.2, -0.1, 0.0, 0.0),
        cable_length=L1,
        rigging_length=L2,
        hook_mass=1.0,
        payload_mass=1e-9,
        suspension_acceleration=accel,
        breakpoints=[t_pulse],
        t_eval=t,
    )
    single = pulse_response(0.2, L1, accel, t_pulse, t)
    np.testing.assert_allclose(double.theta1, single.theta, atol=1e-7)


# --------------------------------------------------------------------------- #
# Argument validation
# --------------------------------------------------------------------------- #
def _single(**overrides: object) -> None:
    kwargs: dict[str, object] = {"cable_length": 1.0}
    args: dict[str, object] = {"t_span": (0.0, 1.0), "theta0": 0.1, "theta_dot0": 0.0}
    for key in list(overrides):
        if key in args:
            args[key] = overrides.pop(key)
    kwargs.update(overrides)
    simulate_pendulum(args["t_span"], args["theta0"], args["theta_dot0"], **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("overrides", "name"),
    [
        ({"cable_length": 0.0}, "cable_length"),
        ({"cable_length": -1.0}, "cable_length"),
        ({"cable_length": math.nan}, "cable_length"),
        ({"cable_length": lambda t: (0.5 - t, -1.0, 0.0)}, "cable_length"),
        ({"cable_length": lambda t: (-1.0, 0.0, 0.0)}, "cable_length"),
        ({"damping_ratio": 1.0}, "damping_ratio"),
        ({"damping_ratio": -0.01}, "damping_ratio"),
        ({"damping_ratio": math.nan}, "damping_ratio"),
        ({"theta0": math.nan}, "theta0"),
        ({"theta_dot0": math.inf}, "theta_dot0"),
        ({"g": 0.0}, "g must"),
        ({"t_span": (1.0, 0.0)}, "t_span"),
        ({"t_eval": [0.0, 2.0]}, "t_eval"),
        ({"t_eval": [0.5, 0.2]}, "t_eval"),
        ({"breakpoints": [math.nan]}, "breakpoints"),
    ],
)
def test_simulate_pendulum_rejects_bad_arguments(overrides: dict[str, object], name: str) -> None:
    with pytest.raises(ValueError, match=name):
        _single(**overrides)


@pytest.mark.parametrize(
    ("overrides", "name"),
    [
        ({"cable_length": 0.0}, "cable_length"),
        ({"rigging_length": -0.5}, "rigging_length"),
        ({"hook_mass": 0.0}, "hook_mass"),
        ({"payload_mass": -2.0}, "payload_mass"),
        ({"damping_ratio": 1.5}, "damping_ratio"),
        ({"state0": (0.0, math.nan, 0.0, 0.0)}, "state0"),
        ({"state0": (0.0, 0.0, 0.0)}, "state0"),
    ],
)
def test_simulate_double_pendulum_rejects_bad_arguments(
    overrides: dict[str, object], name: str
) -> None:
    kwargs: dict[str, object] = {"state0": (0.1, 0.0, 0.0, 0.0), **DOUBLE}
    kwargs.update(overrides)
    state0 = kwargs.pop("state0")
    with pytest.raises(ValueError, match=name):
        simulate_double_pendulum((0.0, 1.0), state0, **kwargs)  # type: ignore[arg-type]


def test_closed_forms_reject_bad_arguments() -> None:
    with pytest.raises(ValueError, match="length"):
        small_swing_frequency(0.0)
    with pytest.raises(ValueError, match="amplitude"):
        large_swing_period(1.0, math.pi)
    with pytest.raises(ValueError, match="hook_mass"):
        double_pendulum_frequencies(1.0, 1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="mass"):
        pendulum_energy(0.1, 0.0, 1.0, -1.0)


def test_unknown_keyword_is_a_type_error() -> None:
    with pytest.raises(TypeError):
        simulate_pendulum((0.0, 1.0), 0.1, 0.0, cable_length=1.0, zeta=0.1)  # type: ignore[call-arg]
