"""Checks of the tower-crane reference (spherical pendulum, suspension kinematics).

Every test can fail if the reference were wrong: the expected values come from
the planar reference (an independent derivation), closed forms (small-swing
and conical-pendulum frequencies, static tilt, rotating steady state),
conservation laws evaluated here with the test's own formulas, and finite
differences of the suspension position written out in the test.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline

from crane_envs.physics.reference import (
    SphericalPendulumSolution,
    large_swing_period,
    simulate_pendulum,
    simulate_spherical_pendulum,
    tower_suspension,
)

G = 9.81
SEED_LENGTH, SEED_RADIUS = 1.245, 0.8  # seed default configuration (m)

Profile = Callable[[float], tuple[float, float, float]]


# --------------------------------------------------------------------------- #
# Helpers (the test's own, independent of the module under test)
# --------------------------------------------------------------------------- #
def zero_crossings(t: np.ndarray, y: np.ndarray, y_dot: np.ndarray) -> np.ndarray:
    """Return the times where y crosses zero (cubic Hermite interpolant)."""
    roots = CubicHermiteSpline(t, y, y_dot).roots(extrapolate=False)
    return np.unique(roots[np.isfinite(roots)])


def maxima(t: np.ndarray, y: np.ndarray, y_dot: np.ndarray) -> np.ndarray:
    """Return the positive local maxima of y (Hermite interpolant)."""
    spline = CubicHermiteSpline(t, y, y_dot)
    ts = spline.derivative().roots(extrapolate=False)
    ts = np.unique(ts[np.isfinite(ts)])
    ts = ts[spline.derivative(2)(ts) < 0.0]
    values = spline(ts)
    return values[values > 0.0]


def relative_z_dot(sol: SphericalPendulumSolution, l_dot: np.ndarray | float = 0.0) -> np.ndarray:
    """Vertical relative velocity from d . d_dot = l l_dot (the test's own)."""
    z = -np.sqrt(sol.cable_length**2 - sol.x**2 - sol.y**2)
    return (sol.cable_length * l_dot - sol.x * sol.x_dot - sol.y * sol.y_dot) / z


def bang_bang(accel: float, t1: float, t2: float, t3: float) -> Profile:
    """Return s(t): +accel on [0, t1), coast on [t1, t2), -accel on [t2, t3), then rest."""
    v1 = accel * t1
    s1 = 0.5 * accel * t1**2
    s2 = s1 + v1 * (t2 - t1)

    def profile(t: float) -> tuple[float, float, float]:
        if t < t1:
            return 0.5 * accel * t**2, accel * t, accel
        if t < t2:
            return s1 + v1 * (t - t1), v1, 0.0
        if t < t3:
            tau = t - t2
            return s2 + v1 * tau - 0.5 * accel * tau**2, v1 - accel * tau, -accel
        tau = t3 - t2
        return s2 + v1 * tau - 0.5 * accel * tau**2, 0.0, 0.0

    return profile


def rotating_steady_state(
    radius: float, length: float, rate: float, zeta: float
) -> tuple[float, float, float]:
    """Return (d_r, d_t, h) of the payload at rest in a jib slewing at a constant rate.

    In the jib frame the payload is still; in the frame of S it turns at ``rate``,
    so d_dot = rate e_z x d, and the payload moves on a circle of radius
    |(r + d_r) e_r + d_t e_t| about the mast. Newton per unit mass, with
    T/m = g l / h from the vertical balance and k = g/h - rate^2:
        radial:     d_r k = rate^2 r + c rate d_t
        tangential: d_t k = -c rate d_r
    Solved by fixed-point iteration on h.
    """
    c = 2.0 * zeta * math.sqrt(G / length)
    h = length
    d_r = d_t = 0.0
    for _ in range(200):
        k = G / h - rate**2
        d_r = rate**2 * radius / (k + (c * rate) ** 2 / k)
        d_t = -c * rate * d_r / k
        h = math.sqrt(length**2 - d_r**2 - d_t**2)
    return d_r, d_t, h


def conical_slew_angle(radius: float, length: float, rate: float) -> float:
    """Solve tan(alpha) = (r + l sin(alpha)) rate^2 / g by fixed-point iteration."""
    alpha = 0.0
    for _ in range(200):
        alpha = math.atan((radius + length * math.sin(alpha)) * rate**2 / G)
    return alpha


# --------------------------------------------------------------------------- #
# Planar motion equals the planar reference
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("direction", [0.0, 0.7, math.pi / 2, -2.5])
def test_planar_motion_matches_planar_reference(direction: float) -> None:
    # Swing in the vertical plane at azimuth `direction`, driven along that plane by
    # a bang-bang base move, with a hoist and damping: both references must agree.
    zeta, theta0, theta_dot0 = 0.05, math.radians(25.0), -0.4
    move = bang_bang(0.8, 1.0, 2.5, 3.5)
    cx, cy = math.cos(direction), math.sin(direction)

    def base_x(t: float) -> tuple[float, float, float]:
        s, v, a = move(t)
        return 3.0 + cx * s, cx * v, cx * a

    def base_y(t: float) -> tuple[float, float, float]:
        s, v, a = move(t)
        return -1.0 + cy * s, cy * v, cy * a

    def cable(t: float) -> tuple[float, float, float]:
        w = 0.8
        return (
            1.0 + 0.2 * (1 - math.cos(w * t)),
            0.2 * w * math.sin(w * t),
            0.2 * w * w * math.cos(w * t),
        )

    t = np.linspace(0.0, 12.0, 601)
    breaks = [1.0, 2.5, 3.5]
    planar = simulate_pendulum(
        (0.0, 12.0),
        theta0,
        theta_dot0,
        cable_length=cable,
        suspension_acceleration=lambda tt: move(tt)[2],
        damping_ratio=zeta,
        breakpoints=breaks,
        t_eval=t,
    )
    ell0 = cable(0.0)[0]
    rho_dot0 = ell0 * math.cos(theta0) * theta_dot0  # l_dot(0) = 0
    state0 = (
        ell0 * math.sin(theta0) * cx,
        ell0 * math.sin(theta0) * cy,
        rho_dot0 * cx,
        rho_dot0 * cy,
    )
    sph = simulate_spherical_pendulum(
        (0.0, 12.0),
        state0,
        cable_length=cable,
        suspension=tower_suspension(base_x, base_y, 0.3, SEED_RADIUS),
        slew=direction,
        damping_ratio=zeta,
        breakpoints=breaks,
        t_eval=t,
    )
    np.testing.assert_array_equal(sph.t, t)
    np.testing.assert_allclose(sph.x, planar.x_rel * cx, rtol=0, atol=1e-7)
    np.testing.assert_allclose(sph.y, planar.x_rel * cy, rtol=0, atol=1e-7)
    np.testing.assert_allclose(sph.z, planar.y_rel, rtol=0, atol=1e-7)
    # The jib frame is aligned with the plane: radial = theta, tangential = 0.
    np.testing.assert_allclose(sph.radial_angle, planar.theta, rtol=0, atol=1e-7)
    np.testing.assert_allclose(sph.radial_angle_rate, planar.theta_dot, rtol=0, atol=1e-7)
    np.testing.assert_allclose(sph.tangential_angle, 0.0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(sph.tangential_angle_rate, 0.0, rtol=0, atol=1e-12)
    # Tension: the planar reference damps the full relative velocity, whose radial
    # part (c l_dot) the cable takes up; here only v_perp is damped.
    l_dot = np.array([cable(tt)[1] for tt in t])
    c = 2 * zeta * np.sqrt(G / planar.cable_length)
    np.testing.assert_allclose(
        sph.tension_per_mass, planar.cable_tension_per_mass + c * l_dot, rtol=0, atol=1e-7
    )
    np.testing.assert_allclose(sph.x**2 + sph.y**2 + sph.z**2, sph.cable_length**2, rtol=1e-13)


def test_hoisting_at_rest_tension() -> None:
    # Hanging still under a still suspension while hoisting: T/m = g - l_ddot.
    def cable(t: float) -> tuple[float, float, float]:
        return 2.0 - 0.5 * math.sin(t) ** 2, -0.5 * math.sin(2 * t), -math.cos(2 * t)

    t = np.linspace(0.0, 5.0, 51)
    sol = simulate_spherical_pendulum(
        (0.0, 5.0), (0.0, 0.0, 0.0, 0.0), cable_length=cable, damping_ratio=0.1, t_eval=t
    )
    np.testing.assert_allclose(sol.x, 0.0, atol=1e-15)
    np.testing.assert_allclose(sol.z, -sol.cable_length, rtol=1e-15)
    np.testing.assert_allclose(sol.z_dot, [-cable(tt)[1] for tt in t], rtol=0, atol=1e-14)
    np.testing.assert_allclose(
        sol.tension_per_mass, [G - cable(tt)[2] for tt in t], rtol=0, atol=1e-12
    )
    np.testing.assert_allclose(sol.swing_energy_per_mass, 0.0, atol=1e-15)


# --------------------------------------------------------------------------- #
# Closed forms: small swing, conical pendulum
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize("axis", [0, 1])
def test_small_swing_frequency_both_directions(axis: int) -> None:
    length, amplitude = SEED_LENGTH, math.radians(0.5)
    offset = [0.0, 0.0, 0.0, 0.0]
    offset[axis] = length * math.sin(amplitude)
    t = np.arange(0.0, 30.0, 0.01)
    sol = simulate_spherical_pendulum((0.0, t[-1]), offset, cable_length=length, t_eval=t)
    q, q_dot = (sol.x, sol.x_dot) if axis == 0 else (sol.y, sol.y_dot)
    other = sol.y if axis == 0 else sol.x
    np.testing.assert_allclose(other, 0.0, atol=1e-15)
    crossings = zero_crossings(sol.t, q, q_dot)
    assert crossings.size > 20
    measured = math.pi * (crossings.size - 1) / (crossings[-1] - crossings[0])
    assert measured == pytest.approx(math.sqrt(G / length), rel=1e-5)
    exact = 2 * math.pi / large_swing_period(length, amplitude)
    assert measured == pytest.approx(exact, rel=1e-9)


@pytest.mark.parametrize("alpha_deg", [10.0, 40.0, 70.0])
def test_conical_pendulum(alpha_deg: float) -> None:
    length, alpha = 1.0, math.radians(alpha_deg)
    rate = math.sqrt(G / (length * math.cos(alpha)))
    radius = length * math.sin(alpha)
    t = np.linspace(0.0, 15.0, 1501)
    sol = simulate_spherical_pendulum(
        (0.0, 15.0), (radius, 0.0, 0.0, radius * rate), cable_length=length, t_eval=t
    )
    np.testing.assert_allclose(np.hypot(sol.x, sol.y), radius, rtol=0, atol=1e-8)
    np.testing.assert_allclose(sol.z, -length * math.cos(alpha), rtol=0, atol=1e-8)
    phase = np.unwrap(np.arctan2(sol.y, sol.x))
    assert (phase[-1] - phase[0]) / (t[-1] - t[0]) == pytest.approx(rate, rel=1e-9)
    np.testing.assert_allclose(phase, rate * t, rtol=0, atol=1e-7)
    # Vertical balance: T cos(alpha) = m g.
    np.testing.assert_allclose(sol.tension_per_mass, G / math.cos(alpha), rtol=1e-8)


def test_energy_and_vertical_angular_momentum_conserved() -> None:
    length = 1.3
    state0 = (0.6, -0.2, 0.3, 1.1)
    t = np.linspace(0.0, 20.0, 2001)
    sol = simulate_spherical_pendulum((0.0, 20.0), state0, cable_length=length, t_eval=t)
    z_dot = relative_z_dot(sol)
    np.testing.assert_allclose(sol.z_dot, z_dot, rtol=0, atol=1e-12)
    energy = 0.5 * (sol.x_dot**2 + sol.y_dot**2 + z_dot**2) + G * (length + sol.z)
    np.testing.assert_allclose(sol.swing_energy_per_mass, energy, rtol=1e-12)
    assert np.max(np.abs(energy - energy[0])) / energy[0] < 1e-8
    momentum = sol.x * sol.y_dot - sol.y * sol.x_dot
    assert momentum[0] == pytest.approx(0.6 * 1.1 + 0.2 * 0.3, rel=1e-15)
    assert np.max(np.abs(momentum - momentum[0])) / abs(momentum[0]) < 1e-8
    # Tension from the test's own radial balance (still suspension, constant l):
    # T/m = (|v|^2 - g z) / l.
    speed2 = sol.x_dot**2 + sol.y_dot**2 + z_dot**2
    np.testing.assert_allclose(
        sol.tension_per_mass, (speed2 - G * sol.z) / length, rtol=0, atol=1e-9
    )


# --------------------------------------------------------------------------- #
# Driven suspension: static tilt, kinematics, slewing steady state
# --------------------------------------------------------------------------- #
def test_constant_suspension_acceleration_settles_at_tilt() -> None:
    accel, direction, length = 1.5, 2.0, 1.0
    ax, ay = accel * math.cos(direction), accel * math.sin(direction)
    suspension = tower_suspension(
        lambda t: (0.5 * ax * t * t, ax * t, ax),
        lambda t: (0.5 * ay * t * t, ay * t, ay),
        0.4,
        SEED_RADIUS,
    )
    sol = simulate_spherical_pendulum(
        (0.0, 40.0),
        (0.0, 0.0, 0.0, 0.0),
        cable_length=length,
        suspension=suspension,
        damping_ratio=0.3,
    )
    beta = math.atan(accel / G)
    # The payload trails the acceleration by atan(a/g).
    assert sol.x[-1] == pytest.approx(-length * math.sin(beta) * math.cos(direction), abs=1e-9)
    assert sol.y[-1] == pytest.approx(-length * math.sin(beta) * math.sin(direction), abs=1e-9)
    assert sol.z[-1] == pytest.approx(-length * math.cos(beta), abs=1e-9)
    assert abs(sol.x_dot[-1]) < 1e-9 and abs(sol.y_dot[-1]) < 1e-9
    assert sol.tension_per_mass[-1] == pytest.approx(math.hypot(G, accel), rel=1e-9)


def test_tower_suspension_matches_finite_differences() -> None:
    def base_x(t: float) -> tuple[float, float, float]:
        return 2.0 + 0.3 * t**2, 0.6 * t, 0.6

    def base_y(t: float) -> tuple[float, float, float]:
        return -1.0 + 0.5 * math.sin(1.3 * t), 0.65 * math.cos(1.3 * t), -0.845 * math.sin(1.3 * t)

    def slew(t: float) -> tuple[float, float, float]:
        return 0.4 * t + 0.2 * math.sin(2 * t), 0.4 + 0.4 * math.cos(2 * t), -0.8 * math.sin(2 * t)

    def radius(t: float) -> tuple[float, float, float]:
        return 1.5 + 0.4 * math.cos(0.7 * t), -0.28 * math.sin(0.7 * t), -0.196 * math.cos(0.7 * t)

    def position(t: float) -> np.ndarray:  # S = B + r (cos psi, sin psi), written here
        psi, r = slew(t)[0], radius(t)[0]
        return np.array([base_x(t)[0] + r * math.cos(psi), base_y(t)[0] + r * math.sin(psi)])

    suspension = tower_suspension(base_x, base_y, slew, radius)
    h = 1e-2
    for t in np.linspace(0.0, 6.0, 13):
        s, s_dot, s_ddot = suspension(float(t))
        f = [position(float(t) + k * h) for k in (-2, -1, 0, 1, 2)]
        fd1 = (f[0] - 8 * f[1] + 8 * f[3] - f[4]) / (12 * h)
        fd2 = (-f[0] + 16 * f[1] - 30 * f[2] + 16 * f[3] - f[4]) / (12 * h * h)
        np.testing.assert_allclose(s, f[2], rtol=0, atol=1e-14)
        np.testing.assert_allclose(s_dot, fd1, rtol=0, atol=1e-6)
        np.testing.assert_allclose(s_ddot, fd2, rtol=0, atol=1e-6)


def test_tower_suspension_pure_slew_is_centripetal() -> None:
    rate, r = 0.7, SEED_RADIUS
    suspension = tower_suspension(4.0, -2.0, lambda t: (0.3 + rate * t, rate, 0.0), r)
    for t in (0.0, 1.0, 2.5):
        s, s_dot, s_ddot = suspension(t)
        assert float(np.linalg.norm(s_ddot)) == pytest.approx(r * rate**2, rel=1e-14)
        assert float(np.linalg.norm(s_dot)) == pytest.approx(r * rate, rel=1e-14)
        # Directed from the trolley to the mast.
        inward = (np.array([4.0, -2.0]) - s) / r
        np.testing.assert_allclose(s_ddot, r * rate**2 * inward, rtol=0, atol=1e-14)


def test_pure_slew_steady_state_hangs_outward() -> None:
    # Pure slew at a constant rate, with damping: the payload settles at rest in the
    # jib frame. Seen from S (a non-rotating frame) it still turns with the jib, and
    # the damping acts on that relative velocity, so the exact equilibrium also trails
    # the jib slightly (d_t < 0); as zeta -> 0 it tends to the conical angle
    # tan(alpha) = (r + l sin alpha) w^2 / g (radial difference O(zeta^2)).
    rate, zeta, length, r = 0.5, 0.2, SEED_LENGTH, SEED_RADIUS

    def slew(t: float) -> tuple[float, float, float]:
        return rate * t, rate, 0.0

    sol = simulate_spherical_pendulum(
        (0.0, 45.0),
        (0.0, 0.0, 0.0, 0.0),
        cable_length=length,
        suspension=tower_suspension(0.0, 0.0, slew, r),
        slew=slew,
        damping_ratio=zeta,
        t_eval=np.linspace(40.0, 45.0, 11),
    )
    d_r, d_t, h = rotating_steady_state(r, length, rate, zeta)
    np.testing.assert_allclose(sol.radial_angle, math.atan2(d_r, h), rtol=0, atol=1e-9)
    np.testing.assert_allclose(sol.tangential_angle, math.atan2(d_t, h), rtol=0, atol=1e-9)
    np.testing.assert_allclose(sol.radial_angle_rate, 0.0, atol=1e-9)
    np.testing.assert_allclose(sol.tangential_angle_rate, 0.0, atol=1e-9)
    alpha = conical_slew_angle(r, length, rate)
    assert sol.radial_angle[-1] > 0.0  # outward
    assert sol.radial_angle[-1] == pytest.approx(alpha, rel=1e-2)
    assert sol.tangential_angle[-1] < 0.0  # trails the jib
    # The payload turns with the jib: rate x (payload distance from the mast) in the
    # frame of S means |d_dot| = rate * |d_horizontal|.
    assert math.hypot(sol.x_dot[-1], sol.y_dot[-1]) == pytest.approx(
        rate * math.hypot(sol.x[-1], sol.y[-1]), rel=1e-7
    )


@pytest.mark.parametrize("rate", [0.3, -0.8])
def test_pure_slew_undamped_conical_equilibrium(rate: float) -> None:
    # Started exactly at the conical angle, moving with the jib, it stays there.
    length, r = SEED_LENGTH, SEED_RADIUS
    alpha = conical_slew_angle(r, length, rate)
    psi0 = 0.9

    def slew(t: float) -> tuple[float, float, float]:
        return psi0 + rate * t, rate, 0.0

    rho = length * math.sin(alpha)
    er = np.array([math.cos(psi0), math.sin(psi0)])
    et = np.array([-math.sin(psi0), math.cos(psi0)])
    state0 = (*(rho * er), *(rate * rho * et))
    sol = simulate_spherical_pendulum(
        (0.0, 20.0),
        state0,
        cable_length=length,
        suspension=tower_suspension(0.0, 0.0, slew, r),
        slew=slew,
        t_eval=np.linspace(0.0, 20.0, 201),
    )
    np.testing.assert_allclose(sol.radial_angle, alpha, rtol=0, atol=1e-8)
    np.testing.assert_allclose(sol.tangential_angle, 0.0, rtol=0, atol=1e-8)
    np.testing.assert_allclose(sol.radial_angle_rate, 0.0, rtol=0, atol=1e-8)
    # Without the centripetal term in S_ddot the payload would swing: check it matters.
    still = simulate_spherical_pendulum(
        (0.0, 5.0), state0, cable_length=length, slew=slew, t_eval=np.linspace(0, 5, 51)
    )
    assert np.max(np.abs(still.radial_angle - alpha)) > 1e-3


def test_jib_frame_rates_are_exact_derivatives() -> None:
    # A 3-D swing seen from a jib slewing at a varying rate; rates from a 5-point stencil.
    def slew(t: float) -> tuple[float, float, float]:
        return 0.4 * t + 0.3 * math.sin(t), 0.4 + 0.3 * math.cos(t), -0.3 * math.sin(t)

    h = 1e-3
    t = np.arange(0.0, 4.0 + h / 2, h)
    sol = simulate_spherical_pendulum(
        (0.0, t[-1]),
        (0.3, 0.1, -0.2, 0.5),
        cable_length=1.0,
        suspension=tower_suspension(0.0, 0.0, slew, 1.2),
        slew=slew,
        damping_ratio=0.05,
        t_eval=t,
    )
    psi = np.array([slew(tt)[0] for tt in t])
    np.testing.assert_allclose(sol.slew, psi, rtol=0, atol=1e-15)
    # Angles from the definition, written here.
    u_r = sol.x * np.cos(psi) + sol.y * np.sin(psi)
    u_t = -sol.x * np.sin(psi) + sol.y * np.cos(psi)
    np.testing.assert_allclose(sol.radial_angle, np.arctan2(u_r, -sol.z), rtol=0, atol=1e-15)
    np.testing.assert_allclose(sol.tangential_angle, np.arctan2(u_t, -sol.z), rtol=0, atol=1e-15)
    for angle, rate in (
        (sol.radial_angle, sol.radial_angle_rate),
        (sol.tangential_angle, sol.tangential_angle_rate),
    ):
        fd = (angle[:-4] - 8 * angle[1:-3] + 8 * angle[3:-1] - angle[4:]) / (12 * h)
        np.testing.assert_allclose(rate[2:-2], fd, rtol=0, atol=1e-7)


# --------------------------------------------------------------------------- #
# Damping
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize(("zeta", "direction"), [(0.02, 0.0), (0.1, math.pi / 2), (0.3, 1.0)])
def test_damping_ratio_from_log_decrement(zeta: float, direction: float) -> None:
    length = SEED_LENGTH
    omega = math.sqrt(G / length)
    t_end = 8 * 2 * math.pi / omega
    t = np.linspace(0.0, t_end, 4001)
    rho = length * math.sin(math.radians(0.5))
    cx, cy = math.cos(direction), math.sin(direction)
    sol = simulate_spherical_pendulum(
        (0.0, t_end),
        (rho * cx, rho * cy, 0.0, 0.0),
        cable_length=length,
        damping_ratio=zeta,
        t_eval=t,
    )
    q = sol.x * cx + sol.y * cy
    q_dot = sol.x_dot * cx + sol.y_dot * cy
    peaks = maxima(sol.t, q, q_dot)
    assert peaks.size >= 5
    delta = math.log(peaks[0] / peaks[-1]) / (peaks.size - 1)
    measured = delta / math.sqrt(4 * math.pi**2 + delta**2)
    assert measured == pytest.approx(zeta, rel=1e-3)


# --------------------------------------------------------------------------- #
# Argument validation and result object
# --------------------------------------------------------------------------- #
def test_result_is_frozen_with_exact_output_times() -> None:
    t = np.array([0.0, 0.5, 1.0])
    sol = simulate_spherical_pendulum(
        (0.0, 1.0), (0.1, 0.0, 0.0, 0.1), cable_length=1.0, breakpoints=[0.5, 3.0], t_eval=t
    )
    assert isinstance(sol, SphericalPendulumSolution)
    np.testing.assert_array_equal(sol.t, t)
    np.testing.assert_array_equal(sol.slew, 0.0)
    with pytest.raises(ValueError):
        sol.x[0] = 1.0
    with pytest.raises(AttributeError):
        sol.x = np.zeros(3)  # type: ignore[misc]


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"cable_length": 0.0}, "cable_length"),
        ({"cable_length": -1.0}, "cable_length"),
        ({"cable_length": float("nan")}, "cable_length"),
        ({"cable_length": lambda t: (1.0 - t, -1.0, 0.0)}, "cable_length"),
        ({"damping_ratio": 1.0}, "damping_ratio"),
        ({"damping_ratio": -0.1}, "damping_ratio"),
        ({"damping_ratio": float("nan")}, "damping_ratio"),
        ({"state0": (float("nan"), 0.0, 0.0, 0.0)}, "state0"),
        ({"state0": (0.0, 0.0, float("inf"), 0.0)}, "state0"),
        ({"state0": (0.0, 0.0, 0.0)}, "state0"),
        ({"state0": (0.8, 0.6, 0.0, 0.0)}, "state0"),  # offset on the cable length
        ({"state0": (1.5, 0.0, 0.0, 0.0)}, "state0"),  # outside
        ({"g": 0.0}, "g"),
        ({"suspension": 3.0}, "suspension"),
        ({"suspension": lambda t: (np.zeros(2), np.zeros(2))}, "suspension"),
        (
            {"suspension": lambda t: (np.zeros(2), np.zeros(2), np.array([np.nan, 0.0]))},
            "suspension",
        ),
        ({"slew": "north"}, "slew"),
        ({"slew": lambda t: (0.0, float("inf"), 0.0)}, "slew"),
        ({"t_span": (1.0, 1.0)}, "t_span"),
        ({"t_eval": [0.5, 0.2]}, "t_eval"),
        ({"breakpoints": [float("nan")]}, "breakpoints"),
    ],
)
def test_invalid_arguments_raise_naming_them(kwargs: dict[str, object], name: str) -> None:
    args: dict[str, object] = {
        "t_span": (0.0, 2.0),
        "state0": (0.1, 0.0, 0.0, 0.0),
        "cable_length": 1.0,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        simulate_spherical_pendulum(**args)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"radius": 0.0}, "radius"),
        ({"radius": -0.5}, "radius"),
        ({"radius": float("inf")}, "radius"),
        ({"base_x": float("nan")}, "base_x"),
        ({"base_y": None}, "base_y"),
        ({"slew": True}, "slew"),
    ],
)
def test_tower_suspension_invalid_constants(kwargs: dict[str, object], name: str) -> None:
    args: dict[str, object] = {"base_x": 0.0, "base_y": 0.0, "slew": 0.0, "radius": 1.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        tower_suspension(**args)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"radius": lambda t: (1.0 - t, -1.0, 0.0)}, "radius"),
        ({"base_x": lambda t: (0.0, 0.0)}, "base_x"),
        ({"base_y": lambda t: (0.0, float("nan"), 0.0)}, "base_y"),
    ],
)
def test_tower_suspension_invalid_profiles(kwargs: dict[str, object], name: str) -> None:
    args: dict[str, object] = {"base_x": 0.0, "base_y": 0.0, "slew": 0.0, "radius": 1.0}
    args.update(kwargs)
    suspension = tower_suspension(**args)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=name):
        suspension(2.0)


def test_swing_to_horizontal_raises_runtime_error() -> None:
    # Launched hard from near the horizontal, the payload would rise above S.
    with pytest.raises(RuntimeError, match="suspension point"):
        simulate_spherical_pendulum((0.0, 2.0), (0.95, 0.0, -8.0, 0.0), cable_length=1.0)
