"""Wind drag on the payload: the reference models against closed forms, then the envs.

The first part checks the drag added to :mod:`crane_envs.physics.reference`
with expectations computed here: static deflections (``tan theta = F / (m g)``),
the damped oscillator a step of wind drives in the linearized swing (the drag's
derivative adds the damping ``2 kappa |w|``), energy balances (the swing energy
changes by the work of the drag, integrated here from the test's own formula
for the force), Galilean invariance (wind ``w`` on a still crane is a still
air on a crane moving at ``-w``), the planar reference against the 3-D one in
a vertical plane, and rotations of the wind direction.

The second part is the acceptance test of the envs' wind: the payload swing of
``PlanarCrane-v0`` and ``TowerCrane-v0`` in turbulent wind within 1 % of the
peak swing of the reference fed the env's own wind samples and drive motion,
over 20 s. Run with ``-s`` to see the figures.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from scipy.integrate import cumulative_simpson

from crane_envs.physics import reference as ref

G = 9.81
LAB_DRAG = 0.5 * 1.225 * 1.05 * 0.01
"""k_d of a 0.1 m cube (kg/m): 1/2 rho C_d A at sea level."""

Profile = Callable[[float], tuple[float, float, float]]


# --------------------------------------------------------------------------- #
# Helpers (the test's own, independent of the module under test)
# --------------------------------------------------------------------------- #
def gusty_series(mean: float, n: int, seed: int) -> np.ndarray:
    """Return ``n`` samples of a gusty wind (m/s): a mean plus random sinusoids (0.05-2 Hz)."""
    rng = np.random.default_rng(seed)
    t = 0.02 * np.arange(n)
    f = np.geomspace(0.05, 2.0, 40)
    amp = 0.2 * mean * np.sqrt(2.0 / f.size) * (f / 0.05) ** (-5.0 / 6.0)
    phase = rng.uniform(0.0, 2.0 * math.pi, f.size)
    return mean + np.sum(amp[:, None] * np.cos(2 * math.pi * f[:, None] * t + phase[:, None]), 0)


def trapezoid(speed: float, accel: float, start: float, end: float) -> tuple[Profile, list[float]]:
    """Return the motion of a rate-limited drive following a velocity pulse from rest at 0.

    ``t -> (q, q_dot, q_ddot)`` (m, m/s, m/s^2) and the times where the acceleration jumps.
    """
    ramp = abs(speed) / accel
    a = math.copysign(accel, speed)

    def q(t: float) -> tuple[float, float, float]:
        if t < start:
            return 0.0, 0.0, 0.0
        if t < start + ramp:
            s = t - start
            return 0.5 * a * s * s, a * s, a
        q1 = 0.5 * a * ramp * ramp
        if t < end:
            return q1 + speed * (t - start - ramp), speed, 0.0
        q2 = q1 + speed * (end - start - ramp)
        s = min(t - end, ramp)
        return q2 + speed * s - 0.5 * a * s * s, speed - a * s, -a if t < end + ramp else 0.0

    return q, [start, start + ramp, end, end + ramp]


def step_response(t: np.ndarray, static: float, omega: float, damping: float) -> np.ndarray:
    """Response from rest of x'' + damping x' + omega^2 x = omega^2 static to a step at t = 0."""
    zeta = damping / (2.0 * omega)
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    decay = np.exp(-zeta * omega * t)
    return static * (1.0 - decay * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t)))


def running_integral(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Return the running integral of y over t from 0 (Simpson's rule).

    The tests sample at 1 ms, 20 samples per wind step, so that no Simpson
    pair straddles a corner of the interpolated wind.
    """
    return cumulative_simpson(y, x=t, initial=0.0)


def drag(kappa: float, u: np.ndarray) -> np.ndarray:
    """Drag per unit mass kappa |u| u for air-relative velocities u of shape (3, N)."""
    return kappa * np.sqrt(np.sum(u * u, axis=0)) * u


# --------------------------------------------------------------------------- #
# The sampled wind
# --------------------------------------------------------------------------- #
def test_sampled_wind_interpolates_linearly_and_holds_beyond_its_ends():
    wind = ref.SampledWind([1.0, 3.0, 2.0], dt=0.5, t0=1.0)
    assert [float(wind(t)) for t in (0.0, 1.0, 1.25, 1.5, 1.75, 2.0, 7.0)] == [
        1.0,
        1.0,
        2.0,
        3.0,
        2.5,
        2.0,
        2.0,
    ]
    pair = ref.SampledWind([[1.0, -1.0], [3.0, 1.0]], dt=0.5)
    np.testing.assert_array_equal(pair(0.25), [2.0, 0.0])
    np.testing.assert_array_equal(pair.times, [0.0, 0.5])


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"samples": [[1.0, 2.0, 3.0]], "dt": 0.1}, "samples"),
        ({"samples": [1.0, math.nan], "dt": 0.1}, "samples"),
        ({"samples": [], "dt": 0.1}, "samples"),
        ({"samples": [1.0], "dt": 0.0}, "dt"),
    ],
)
def test_bad_sampled_wind_names_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=name):
        ref.SampledWind(**kwargs)


def test_bad_wind_arguments_name_the_argument():
    with pytest.raises(ValueError, match="drag_per_mass"):
        ref.simulate_pendulum((0.0, 1.0), 0.0, 0.0, cable_length=1.0, drag_per_mass=-1.0)
    with pytest.raises(ValueError, match="wind"):
        ref.simulate_pendulum(
            (0.0, 1.0), 0.0, 0.0, cable_length=1.0, wind=(1.0, 2.0), drag_per_mass=0.1
        )
    with pytest.raises(ValueError, match="wind"):
        ref.simulate_spherical_pendulum(
            (0.0, 1.0), (0.0, 0.0, 0.0, 0.0), cable_length=1.0, wind=3.0, drag_per_mass=0.1
        )
    with pytest.raises(ValueError, match="wind"):
        ref.simulate_spherical_pendulum(
            (0.0, 1.0),
            (0.0, 0.0, 0.0, 0.0),
            cable_length=1.0,
            wind=ref.SampledWind([1.0, 2.0], 0.5),
            drag_per_mass=0.1,
        )


def test_without_drag_the_wind_changes_nothing():
    acc, breaks = trapezoid(0.5, 1.0, 0.0, 2.0)
    calm = ref.simulate_pendulum(
        (0.0, 10.0),
        0.1,
        0.0,
        cable_length=1.0,
        suspension_acceleration=lambda t: acc(t)[2],
        breakpoints=breaks,
    )
    windless = ref.simulate_pendulum(
        (0.0, 10.0),
        0.1,
        0.0,
        cable_length=1.0,
        suspension_acceleration=lambda t: acc(t)[2],
        breakpoints=breaks,
        wind=ref.SampledWind(gusty_series(5.0, 600, 0), 0.02),
        suspension_velocity0=3.0,
    )
    assert calm.theta.tobytes() == windless.theta.tobytes()
    assert calm.t.tobytes() == windless.t.tobytes()


# --------------------------------------------------------------------------- #
# Planar single pendulum
# --------------------------------------------------------------------------- #
@pytest.mark.parametrize(("kappa", "w"), [(0.05, 5.0), (0.05, -5.0), (LAB_DRAG, 10.0)])
def test_constant_wind_settles_to_the_static_deflection(kappa, w):
    # at rest the payload sees the air at w: F/m = kappa w |w| along x, gravity g down
    t = np.linspace(40.0, 60.0, 1001)
    sol = ref.simulate_pendulum(
        (0.0, 60.0),
        0.0,
        0.0,
        cable_length=1.3,
        damping_ratio=0.3,
        wind=w,
        drag_per_mass=kappa,
        t_eval=t,
    )
    force = kappa * w * abs(w)
    expected = math.atan(force / G)
    mean = float(np.mean(sol.theta))
    print(
        f"kappa {kappa:.4g} 1/m, w {w:+g} m/s: mean angle {math.degrees(mean):.6f} deg, "
        f"atan(F/mg) {math.degrees(expected):.6f} deg"
    )
    assert mean == pytest.approx(expected, rel=1e-9, abs=1e-12)
    assert np.ptp(sol.theta) < 1e-9 * abs(expected)
    # the cable holds the resultant of gravity and drag
    np.testing.assert_allclose(sol.cable_tension_per_mass, math.hypot(G, force), rtol=1e-9)


@pytest.mark.parametrize(
    ("kappa", "w", "zeta"), [(LAB_DRAG, 5.0, 0.0), (LAB_DRAG, -5.0, 0.0), (0.02, 4.0, 0.02)]
)
def test_a_step_of_wind_drives_the_linearized_damped_oscillator(kappa, w, zeta):
    """Check theta'' + (2 zeta omega + 2 kappa |w|) theta' + omega^2 theta = kappa w |w| / l.

    Linearized for l theta' << |w|: F_x/m = kappa (w - l theta')|w - l theta'|
    ~ kappa w |w| - 2 kappa |w| l theta'. The largest term left out is the
    stiffening about the deflected rest (omega^2 / cos theta_s), a phase drift
    of at most omega t theta_s^2 / 4 (0.4 % of theta_s over 20 s in the first case).
    """
    length = 1.0
    omega = math.sqrt(G / length)
    t = np.linspace(0.0, 20.0, 2001)
    sol = ref.simulate_pendulum(
        (0.0, 20.0), 0.0, 0.0, cable_length=length, damping_ratio=zeta, wind=w,
        drag_per_mass=kappa, t_eval=t,
    )  # fmt: skip
    static = kappa * w * abs(w) / G
    viscous = 2.0 * zeta * omega
    linear = step_response(t, static, omega, viscous + 2.0 * kappa * abs(w))
    err = np.max(np.abs(sol.theta - linear)) / abs(static)
    half = np.max(np.abs(sol.theta - step_response(t, static, omega, viscous + kappa * abs(w))))
    none = np.max(np.abs(sol.theta - step_response(t, static, omega, viscous)))
    print(
        f"step of wind {w:+g} m/s, kappa {kappa:.4g} 1/m, zeta {zeta}: {100 * err:.3f} % of the "
        f"static deflection off the linear oscillator; with half the drag's damping "
        f"{100 * half / abs(static):.1f} %, without it {100 * none / abs(static):.1f} %"
    )
    assert err < 5e-3
    assert half > 20 * err * abs(static) and none > 50 * err * abs(static)


def test_wind_on_a_still_crane_is_still_air_on_a_crane_moving_against_it():
    """Galilean invariance: only the air velocity relative to the payload matters."""
    kappa, w = 0.05, 3.0
    t = np.linspace(0.0, 15.0, 751)
    windy = ref.simulate_pendulum(
        (0.0, 15.0), 0.2, 0.0, cable_length=1.0, wind=w, drag_per_mass=kappa, t_eval=t
    )
    moving = ref.simulate_pendulum(
        (0.0, 15.0), 0.2, 0.0, cable_length=1.0, suspension_velocity0=-w, drag_per_mass=kappa,
        t_eval=t,
    )  # fmt: skip
    np.testing.assert_allclose(moving.theta, windy.theta, rtol=0, atol=1e-9)
    # the trolley's velocity is integrated from its acceleration: ramp up to -w, then cruise
    ramp = lambda t: -1.0 if t < w else 0.0  # noqa: E731
    t2 = np.linspace(40.0, 60.0, 101)
    ramped = ref.simulate_pendulum(
        (0.0, 60.0), 0.0, 0.0, cable_length=1.0, suspension_acceleration=ramp, breakpoints=[w],
        damping_ratio=0.3, drag_per_mass=kappa, t_eval=t2,
    )  # fmt: skip
    # trailing behind a trolley moving toward -x means a deflection toward +x
    np.testing.assert_allclose(ramped.theta, math.atan(kappa * w * w / G), rtol=1e-8)


def test_drag_work_balances_the_swing_energy_of_the_free_pendulum():
    """With the trolley still and l constant, dE/dt is the drag's power F . v_p."""
    kappa, length = 0.05, 1.2
    wind = ref.SampledWind(gusty_series(4.0, 1001, 1), 0.02)
    t = np.linspace(0.0, 20.0, 20001)
    sol = ref.simulate_pendulum(
        (0.0, 20.0), 0.3, 0.0, cable_length=length, wind=wind, drag_per_mass=kappa, t_eval=t
    )
    th, w = sol.theta, sol.theta_dot
    v = np.vstack([length * w * np.cos(th), length * w * np.sin(th), 0 * th])
    air = np.vstack([[float(wind(tt)) for tt in t], 0 * t, 0 * t])
    power = np.sum(drag(kappa, air - v) * v, axis=0)
    energy = ref.pendulum_energy(th, w, length, 1.0)
    work = running_integral(power, t)
    scale = float(np.max(energy))
    err = np.max(np.abs(energy - energy[0] - work)) / scale
    print(
        f"single pendulum: energy balance off by {err:.2e} of the largest swing energy; "
        f"work of the drag {work[-1]:+.4f} J/kg"
    )
    assert err < 1e-8
    assert np.max(np.abs(work)) > 0.1 * scale


# --------------------------------------------------------------------------- #
# Planar double pendulum (drag on the payload only)
# --------------------------------------------------------------------------- #
DOUBLE = {"cable_length": 1.0, "rigging_length": 0.4, "hook_mass": 0.5, "payload_mass": 2.0}


def test_double_pendulum_static_deflection():
    kappa, w = 0.1, 4.0
    t = np.linspace(50.0, 80.0, 301)
    sol = ref.simulate_double_pendulum(
        (0.0, 80.0), (0.0, 0.0, 0.0, 0.0), **DOUBLE, damping_ratio=0.2, wind=w,
        drag_per_mass=kappa, t_eval=t,
    )  # fmt: skip
    force = DOUBLE["payload_mass"] * kappa * w * w  # N, on the payload
    total = DOUBLE["hook_mass"] + DOUBLE["payload_mass"]
    # the cable carries hook and payload, the rigging the payload only
    np.testing.assert_allclose(sol.theta1, math.atan(force / (total * G)), rtol=1e-8)
    np.testing.assert_allclose(
        sol.theta2, math.atan(force / (DOUBLE["payload_mass"] * G)), rtol=1e-8
    )


def test_double_pendulum_drag_work_balances_the_swing_energy():
    kappa = 0.08
    wind = ref.SampledWind(gusty_series(4.0, 1001, 2), 0.02)
    t = np.linspace(0.0, 20.0, 20001)
    sol = ref.simulate_double_pendulum(
        (0.0, 20.0), (0.2, -0.1, 0.0, 0.5), **DOUBLE, wind=wind, drag_per_mass=kappa, t_eval=t
    )
    l1, l2 = DOUBLE["cable_length"], DOUBLE["rigging_length"]
    v = np.vstack([
        l1 * sol.theta1_dot * np.cos(sol.theta1) + l2 * sol.theta2_dot * np.cos(sol.theta2),
        l1 * sol.theta1_dot * np.sin(sol.theta1) + l2 * sol.theta2_dot * np.sin(sol.theta2),
        0 * t,
    ])  # fmt: skip
    air = np.vstack([[float(wind(tt)) for tt in t], 0 * t, 0 * t])
    power = DOUBLE["payload_mass"] * np.sum(drag(kappa, air - v) * v, axis=0)
    energy = ref.double_pendulum_energy(
        sol.theta1, sol.theta2, sol.theta1_dot, sol.theta2_dot, **DOUBLE
    )
    work = running_integral(power, t)
    scale = float(np.max(energy))
    err = np.max(np.abs(energy - energy[0] - work)) / scale
    print(f"double pendulum: energy balance off by {err:.2e} of the largest swing energy")
    assert err < 1e-8
    assert np.max(np.abs(work)) > 0.1 * scale


# --------------------------------------------------------------------------- #
# Tower crane (spherical pendulum)
# --------------------------------------------------------------------------- #
def test_wind_along_y_deflects_the_payload_toward_y():
    kappa, w, length = 0.05, 5.0, 1.245
    t = np.linspace(40.0, 60.0, 201)
    sol = ref.simulate_spherical_pendulum(
        (0.0, 60.0), (0.0, 0.0, 0.0, 0.0), cable_length=length, damping_ratio=0.1,
        wind=(0.0, w), drag_per_mass=kappa, t_eval=t,
    )  # fmt: skip
    alpha = math.atan(kappa * w * w / G)
    assert np.max(np.abs(sol.x)) < 1e-12
    np.testing.assert_allclose(sol.y, length * math.sin(alpha), rtol=1e-9)
    np.testing.assert_allclose(sol.tangential_angle, alpha, rtol=1e-9)  # slew 0: e_t = +y
    np.testing.assert_allclose(sol.tension_per_mass, math.hypot(G, kappa * w * w), rtol=1e-9)


def test_the_3d_reference_in_a_vertical_plane_is_the_planar_one():
    """Gusts, a base move and a hoist all along x: the independent planar reference.

    The hoist makes the payload's vertical velocity enter the drag (through
    z_dot in the 3-D model, through -l_dot cos(theta) + l theta_dot sin(theta)
    in the planar one).
    """
    kappa = 0.05
    wind = gusty_series(5.0, 1001, 3)
    base, b1 = trapezoid(0.5, 1.0, 0.0, 3.0)
    hoist, b2 = trapezoid(-0.2, 0.5, 4.0, 6.0)
    cable = lambda t: (1.245 + hoist(t)[0], hoist(t)[1], hoist(t)[2])  # noqa: E731
    t = np.round(0.02 * np.arange(1001), 9)
    planar = ref.simulate_pendulum(
        (0.0, 20.0), 0.0, 0.0, cable_length=cable, suspension_acceleration=lambda t: base(t)[2],
        wind=ref.SampledWind(wind, 0.02), drag_per_mass=kappa, breakpoints=b1 + b2, t_eval=t,
    )  # fmt: skip
    spherical = ref.simulate_spherical_pendulum(
        (0.0, 20.0), (0.0, 0.0, 0.0, 0.0), cable_length=cable,
        suspension=ref.tower_suspension(base, 0.0, 0.0, 0.8),
        wind=ref.SampledWind(np.column_stack([wind, 0 * wind]), 0.02), drag_per_mass=kappa,
        breakpoints=b1 + b2, t_eval=t,
    )  # fmt: skip
    calm = ref.simulate_pendulum(
        (0.0, 20.0), 0.0, 0.0, cable_length=cable, suspension_acceleration=lambda t: base(t)[2],
        breakpoints=b1 + b2, t_eval=t,
    )  # fmt: skip
    peak = np.max(np.abs(planar.theta))
    err = np.max(np.abs(spherical.radial_angle - planar.theta)) / peak
    print(
        f"3-D vs planar reference under gusts, base move and hoist: {err:.1e} of the peak "
        f"{math.degrees(peak):.2f} deg; the wind changes the swing by "
        f"{100 * np.max(np.abs(planar.theta - calm.theta)) / peak:.0f} % of it"
    )
    assert err < 1e-8
    assert np.max(np.abs(spherical.y)) < 1e-12
    assert np.max(np.abs(planar.theta - calm.theta)) > 0.2 * peak


def test_rotating_the_wind_and_the_move_rotates_the_response():
    kappa, phi = 0.05, 0.7
    c, s = math.cos(phi), math.sin(phi)
    wind = np.column_stack([gusty_series(5.0, 751, 4), gusty_series(1.0, 751, 5)])
    base, breaks = trapezoid(0.5, 1.0, 1.0, 3.0)
    t = np.linspace(0.0, 15.0, 751)
    swing = np.array([0.1, -0.05, 0.0, 0.2])

    def run(rot: np.ndarray) -> ref.SphericalPendulumSolution:
        bx = lambda t: tuple(rot[0, 0] * q for q in base(t))  # noqa: E731
        by = lambda t: tuple(rot[1, 0] * q for q in base(t))  # noqa: E731
        return ref.simulate_spherical_pendulum(
            (0.0, 15.0), (*(rot @ swing[:2]), *(rot @ swing[2:])), cable_length=1.245,
            suspension=ref.tower_suspension(bx, by, 0.0, 0.8),
            wind=ref.SampledWind(wind @ rot.T, 0.02), drag_per_mass=kappa, breakpoints=breaks,
            t_eval=t,
        )  # fmt: skip

    a = run(np.eye(2))
    b = run(np.array([[c, -s], [s, c]]))
    np.testing.assert_allclose(b.x, c * a.x - s * a.y, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.y, s * a.x + c * a.y, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.z, a.z, rtol=0, atol=1e-9)
    assert np.max(np.abs(a.y)) > 0.05  # the swing is 3-D


def test_wind_on_a_still_tower_is_still_air_on_a_suspension_moving_against_it():
    kappa, w = 0.05, np.array([3.0, -2.0])
    t = np.linspace(0.0, 15.0, 751)
    windy = ref.simulate_spherical_pendulum(
        (0.0, 15.0), (0.1, 0.0, 0.0, 0.3), cable_length=1.245, wind=tuple(w),
        drag_per_mass=kappa, t_eval=t,
    )  # fmt: skip
    moving = ref.simulate_spherical_pendulum(
        (0.0, 15.0), (0.1, 0.0, 0.0, 0.3), cable_length=1.245,
        suspension=lambda t: (-w * t, -w, np.zeros(2)), drag_per_mass=kappa, t_eval=t,
    )  # fmt: skip
    np.testing.assert_allclose(moving.x, windy.x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(moving.y, windy.y, rtol=0, atol=1e-9)


def test_spherical_drag_work_balances_the_swing_energy():
    """Still suspension, constant l, zeta 0: d(E/m)/dt = f . d_dot with the 3-D velocity."""
    kappa = 0.05
    wind = ref.SampledWind(
        np.column_stack([gusty_series(4.0, 1001, 6), gusty_series(-2.0, 1001, 7)]), 0.02
    )
    t = np.linspace(0.0, 20.0, 20001)
    sol = ref.simulate_spherical_pendulum(
        (0.0, 20.0), (0.3, 0.1, 0.2, -0.5), cable_length=1.245, wind=wind, drag_per_mass=kappa,
        t_eval=t,
    )  # fmt: skip
    z = -np.sqrt(1.245**2 - sol.x**2 - sol.y**2)
    v = np.vstack([sol.x_dot, sol.y_dot, -(sol.x * sol.x_dot + sol.y * sol.y_dot) / z])
    air = np.vstack([np.array([wind(tt) for tt in t]).T, 0 * t])
    power = np.sum(drag(kappa, air - v) * v, axis=0)
    work = running_integral(power, t)
    energy = sol.swing_energy_per_mass
    scale = float(np.max(energy))
    err = np.max(np.abs(energy - energy[0] - work)) / scale
    # the same balance without the vertical velocity in the drag fails by far
    v2 = v.copy()
    v2[2] = 0.0
    wrong = running_integral(np.sum(drag(kappa, air - v2) * v, axis=0), t)
    off = np.max(np.abs(energy - energy[0] - wrong)) / scale
    print(
        f"spherical pendulum: energy balance off by {err:.2e} of the largest swing energy "
        f"({off:.2e} if the drag ignored the vertical velocity)"
    )
    assert err < 1e-8
    assert off > 1e3 * err


# --------------------------------------------------------------------------- #
# The envs against the extended reference (acceptance: 1 % of the peak swing)
# --------------------------------------------------------------------------- #
DURATION = 20.0
TOLERANCE = 0.01
"""Largest allowed swing error over ``DURATION``, as a fraction of the reference's peak."""
WIND_MATTERS = 0.2
"""The wind must change the reference's swing by more than this fraction of its peak."""
AIR = {"payload_area": 0.01, "drag_coefficient": 1.05, "air_density": 1.225}
"""The payload's drag, passed to the envs explicitly: k_d = 1/2 rho C_d A (kg/m)."""
K_D = 0.5 * AIR["air_density"] * AIR["drag_coefficient"] * AIR["payload_area"]


def pulses(moves: list[tuple[float, float, float]], dt: float, n: int) -> np.ndarray:
    """Return per-control-step commands: ``value`` on each ``[start, end)`` of ``moves``, else 0."""
    t = dt * np.arange(n)
    cmd = np.zeros(n)
    for start, end, value in moves:
        cmd[(t >= start - 1e-9) & (t < end - 1e-9)] = value
    return cmd


def drive_motion(
    commands: np.ndarray, accel: float, dt: float, q0: float
) -> tuple[Profile, list[float]]:
    """Return the motion of a rate-limited drive from rest at ``q0`` and its acceleration jumps.

    ``commands`` are velocity commands (m/s or rad/s) held over control steps
    of ``dt`` s; the velocity moves toward each at ``accel`` (the test picks
    commands whose ramps end on physics substeps, before the next change).
    Returns ``t -> (q, q_dot, q_ddot)``.
    """
    ramps: list[tuple[float, float, float]] = []  # (start, end, acceleration)
    v = 0.0
    changes = [0, *np.flatnonzero(np.diff(commands)) + 1]
    for i, k in enumerate(changes):
        target = float(commands[k])
        if target != v:
            start = k * dt
            end = start + abs(target - v) / accel
            if i + 1 < len(changes):
                assert end <= changes[i + 1] * dt + 1e-12, "a ramp must end before the next command"
            ramps.append((start, end, math.copysign(accel, target - v)))
            v = target

    def q(t: float) -> tuple[float, float, float]:
        x, vel, now, acc = q0, 0.0, 0.0, 0.0
        for start, end, a in ramps:
            if t <= start:
                break
            x += vel * (start - now)
            s = min(t, end) - start
            x += vel * s + 0.5 * a * s * s
            vel += a * s
            now = start + s
            if t < end:
                acc = a
                break
        return x + vel * (t - now), vel, acc

    return q, [b for start, end, _ in ramps for b in (start, end)]


def report_swing(name: str, sim: np.ndarray, exact: np.ndarray, calm: np.ndarray) -> float:
    """Print and return the largest error relative to the peak; check the wind mattered."""
    peak = float(np.max(np.abs(exact)))
    err = float(np.max(np.abs(sim - exact)))
    effect = float(np.max(np.abs(exact - calm)))
    print(
        f"{name}: largest error {math.degrees(err):.4f} deg, peak swing "
        f"{math.degrees(peak):.3f} deg, ratio {100 * err / peak:.3f} % (bound "
        f"{100 * TOLERANCE:g} %); the wind changes the swing by {100 * effect / peak:.0f} % "
        "of the peak"
    )
    assert effect > WIND_MATTERS * peak
    return err / peak


PLANAR_MOVE = [(0.0, 2.0, 1.0), (6.0, 9.0, -0.6)]
"""Trolley commands (start s, end s, fraction of 0.5 m/s): out, stop, back at 0.3 m/s."""


def planar_response(
    *, physics_dt: float = 0.002, double_pendulum: bool = False, **wind: float | str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Run ``PlanarCrane-v0`` through :data:`PLANAR_MOVE` and the reference on the same wind.

    Returns the link angles (rad) of the env, of the windy reference and of
    the calm reference (shape (links, N)) and the times (s).
    """
    gym = pytest.importorskip("gymnasium")
    import crane_envs  # noqa: F401  (registers the ids)

    hook, payload, cable, rigging = 0.2, 0.5, 1.0, 0.3
    env = gym.make(
        "crane_envs/PlanarCrane-v0", cable_length=cable, payload_mass=payload, hook_mass=hook,
        rigging_length=rigging, double_pendulum=double_pendulum, physics_dt=physics_dt,
        episode_duration=DURATION, **AIR, **wind,
    )  # fmt: skip
    env.reset(seed=3, options={"distance": 2.0})
    crane = env.unwrapped
    dt = crane.control_dt
    n = round(DURATION / dt)
    samples = crane.wind_series
    assert samples.shape[0] >= n + 1
    cmd = pulses(PLANAR_MOVE, dt, n)
    angles = [crane.model.link_state()[0]]
    for k in range(n):
        *_, terminated, _, info = env.step(np.array([cmd[k]], dtype=np.float32))
        assert not terminated
        assert info["wind_velocity"] == samples[k + 1]  # the wind now, at the step's end
        angles.append(crane.model.link_state()[0])
    t = np.round(dt * np.arange(n + 1), 9)
    motion, breaks = drive_motion(0.5 * cmd, 1.0, dt, -1.0)
    common = {"suspension_acceleration": lambda t: motion(t)[2], "breakpoints": breaks, "t_eval": t}
    windy = {"wind": ref.SampledWind(samples, dt), "drag_per_mass": K_D / payload}
    if double_pendulum:
        links = {"cable_length": cable, "rigging_length": rigging, "hook_mass": hook}
        runs = [
            ref.simulate_double_pendulum(
                (0.0, DURATION), (0, 0, 0, 0), **links, payload_mass=payload, **common, **w
            )
            for w in (windy, {})
        ]
        exact, calm = (np.vstack([s.theta1, s.theta2]) for s in runs)
    else:
        runs = [
            ref.simulate_pendulum((0.0, DURATION), 0.0, 0.0, cable_length=cable, **common, **w)
            for w in (windy, {})
        ]
        exact, calm = (s.theta[None] for s in runs)
    return np.array(angles).T, exact, calm, t


@pytest.mark.parametrize(
    ("wind", "double"),
    [
        ({"wind_speed": 6.0}, False),
        ({"wind_speed": 8.0, "wind_direction": 2.5}, False),  # a headwind, cos(2.5) of it
        ({"wind_speed": 6.0}, True),
    ],
    ids=["tailwind", "headwind", "double-pendulum"],
)
def test_planar_env_swing_in_turbulent_wind_matches_the_reference(wind, double):
    sim, exact, calm, _ = planar_response(
        double_pendulum=double, turbulence="kaimal", turbulence_intensity=0.2, **wind
    )
    for link, name in enumerate(("cable", "rigging")[: sim.shape[0]]):
        label = f"PlanarCrane-v0 {'double pendulum ' if double else ''}{wind}, {name} angle"
        assert report_swing(label, sim[link], exact[link], calm[link]) <= TOLERANCE


INPUTS = ("base_x", "base_y", "slew", "trolley", "hoist")
TOWER_DRIVES = {  # top speed (m/s, rad/s), acceleration limit: the env's defaults
    "base_x": (0.2, 0.5),
    "base_y": (0.2, 0.5),
    "slew": (0.5, 1.0),
    "trolley": (0.3, 0.6),
    "hoist": (0.2, 0.5),
}
TOWER_MOVE = {  # (start s, end s, fraction of the top speed); every ramp ends on a substep
    "base_y": [(0.0, 3.0, 1.0)],
    "slew": [(4.0, 6.0, 0.6)],
    "trolley": [(6.0, 8.0, 0.4)],
    "hoist": [(8.0, 10.0, -0.5)],
    "base_x": [(11.0, 13.0, -1.0), (14.0, 15.0, 0.5)],
}
"""Base travel across the jib, a slew, trolley out, hoist up, base along x twice."""


def tower_response(
    *, physics_dt: float, **wind: float | str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Run ``TowerCrane-v0`` through :data:`TOWER_MOVE` and the 3-D reference on the same wind.

    Returns the jib-frame (radial, tangential) swing (rad) of the env, of the
    windy reference and of the calm reference (shape (2, N)) and the times (s).
    """
    gym = pytest.importorskip("gymnasium")
    import crane_envs  # noqa: F401  (registers the ids)

    payload, cable, radius = 0.8, 1.245, 0.8
    env = gym.make(
        "crane_envs/TowerCrane-v0", cable_length=cable, payload_mass=payload,
        trolley_radius=radius, slew_angle=0.0, actuated=INPUTS, physics_dt=physics_dt,
        episode_duration=DURATION, **AIR, **wind,
    )  # fmt: skip
    env.reset(seed=5, options={"base_distance": 0.0})
    crane = env.unwrapped
    dt = crane.control_dt
    n = round(DURATION / dt)
    samples = crane.wind_series
    assert samples.shape[0] >= n + 1 and samples.shape[1] == 2
    cmd = {name: pulses(TOWER_MOVE.get(name, []), dt, n) for name in INPUTS}
    swing = [crane.model.jib_frame_swing()[:2]]
    for k in range(n):
        action = np.array([cmd[name][k] for name in INPUTS], dtype=np.float32)
        *_, terminated, _, info = env.step(action)
        assert not terminated
        np.testing.assert_array_equal(info["wind_velocity"], samples[k + 1])
        swing.append(crane.model.jib_frame_swing()[:2])
    t = np.round(dt * np.arange(n + 1), 9)
    starts = {"base_x": 0.0, "base_y": 0.0, "slew": 0.0, "trolley": radius, "hoist": cable}
    motion, breaks = {}, []
    for name in INPUTS:
        speed, accel = TOWER_DRIVES[name]
        motion[name], b = drive_motion(speed * cmd[name], accel, dt, starts[name])
        breaks += b
    common = {
        "cable_length": motion["hoist"],
        "suspension": ref.tower_suspension(
            motion["base_x"], motion["base_y"], motion["slew"], motion["trolley"]
        ),
        "slew": motion["slew"],
        "breakpoints": sorted(breaks),
        "t_eval": t,
    }
    windy = {"wind": ref.SampledWind(samples, dt), "drag_per_mass": K_D / payload}
    exact, calm = (
        np.vstack([s.radial_angle, s.tangential_angle])
        for s in (
            ref.simulate_spherical_pendulum((0.0, DURATION), (0, 0, 0, 0), **common, **w)
            for w in (windy, {})
        )
    )
    return np.array(swing).T, exact, calm, t


@pytest.mark.parametrize(
    "wind",
    [
        {"wind_speed": 8.0, "wind_direction": 2.0},
        {"wind_speed": 6.0, "wind_direction": -1.0, "turbulence_length_scale": 30.0},
    ],
    ids=["north-west", "south-east"],
)
def test_tower_env_swing_in_turbulent_wind_matches_the_reference(wind):
    # the env's default substep (20 ms); its card promises 1.5 % in calm air up to 30 deg
    sim, exact, calm, _ = tower_response(
        physics_dt=0.02, turbulence="kaimal", turbulence_intensity=0.2, **wind
    )
    peak = np.max(np.abs(exact))  # one scale for both directions, as the validation module
    errors = np.max(np.abs(sim - exact), axis=1)
    print(
        f"TowerCrane-v0 {wind}: largest error radial {math.degrees(errors[0]):.4f} deg, "
        f"tangential {math.degrees(errors[1]):.4f} deg, peak swing {math.degrees(peak):.3f} deg, "
        f"ratio {100 * np.max(errors) / peak:.3f} % (bound {100 * TOLERANCE:g} %); the wind "
        f"changes the swing by {100 * np.max(np.abs(exact - calm)) / peak:.0f} % of the peak"
    )
    assert np.max(np.abs(exact - calm)) > WIND_MATTERS * peak
    assert np.max(errors) <= TOLERANCE * peak


def test_the_envs_wind_error_shrinks_with_the_physics_step_at_the_schemes_order():
    """A modelling error would stay as dt shrinks; a discretization error goes.

    The planar model is first order in ``physics_dt``, the tower's second
    order (their module notes); with the drag they must stay so.
    """
    wind = {"wind_speed": 8.0, "turbulence": "kaimal", "turbulence_intensity": 0.2}
    planar = []
    for dt in (0.002, 0.001):
        sim, exact, _, _ = planar_response(physics_dt=dt, **wind)
        planar.append(np.max(np.abs(sim - exact)) / np.max(np.abs(exact)))
    tower = []
    for dt in (0.02, 0.01):
        sim, exact, _, _ = tower_response(physics_dt=dt, wind_direction=2.0, **wind)
        tower.append(np.max(np.abs(sim - exact)) / np.max(np.abs(exact)))
    print(
        f"planar error at 2 and 1 ms: {100 * planar[0]:.3f} %, {100 * planar[1]:.3f} %; "
        f"tower at 20 and 10 ms: {100 * tower[0]:.3f} %, {100 * tower[1]:.3f} %"
    )
    assert 0.4 < planar[1] / planar[0] < 0.6
    assert 0.15 < tower[1] / tower[0] < 0.35
