"""The pymunk planar crane against independent references.

References: closed forms (sqrt(g/l), the complete-elliptic-integral period,
the double pendulum's linear eigenfrequencies, the logarithmic decrement) and
the separately written scipy models of :mod:`crane_envs.physics.reference`.
Physics dt is the default 2 ms with 10 substeps per 20 ms control step.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk
import pytest

from crane_envs.physics import reference as ref
from crane_envs.physics.drives import Drive, DriveSpec
from crane_envs.physics.planar import PlanarCraneConfig, PlanarCraneModel

G = 9.81
CONTROL_DT = 0.02
SUBSTEPS = 10


def run(model: PlanarCraneModel, commands, duration: float, link: int = 0):
    """Step the model at the control rate; return times and the link angle after each step."""
    n = round(duration / CONTROL_DT)
    t, theta = [0.0], [model.link_state()[0][link]]
    for k in range(n):
        model.set_commands(commands(k * CONTROL_DT))
        model.step(SUBSTEPS)
        t.append(round((k + 1) * CONTROL_DT, 9))
        theta.append(model.link_state()[0][link])
    return np.array(t), np.array(theta)


def free_swing(model: PlanarCraneModel, duration: float, link: int = 0):
    """Record the angle of one link every substep with the trolley held still."""
    n = round(duration / model.dt)
    theta = np.empty(n + 1)
    theta[0] = model.link_state()[0][link]
    for i in range(n):
        model.step(1)
        theta[i + 1] = model.link_state()[0][link]
    return np.arange(n + 1) * model.dt, theta


def mean_period(t: np.ndarray, x: np.ndarray) -> float:
    """Mean period from upward zero crossings, linearly interpolated."""
    i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    return float(np.mean(np.diff(tc)))


def trapezoid_acceleration(speed: float, accel: float, t_end: float, start: float = 0.0):
    """Suspension acceleration of a symmetric rate-limited drive following a pulse."""
    ramp = speed / accel

    def a(t: float) -> float:
        if start <= t < start + ramp:
            return accel
        if t_end <= t < t_end + ramp:
            return -accel
        return 0.0

    return a, [start, start + ramp, t_end, t_end + ramp]


def report(name: str, sim: np.ndarray, exact: np.ndarray, tolerance: float = 0.01) -> None:
    """Print the largest error relative to the peak swing and check it."""
    peak = np.max(np.abs(exact))
    err = np.max(np.abs(sim - exact)) / peak
    print(f"{name}: largest error {100 * err:.3f} % of the peak swing ({np.degrees(peak):.2f} deg)")
    assert err < tolerance


@pytest.mark.parametrize("length", [0.5, 1.0, 1.245, 3.0])
def test_small_swing_frequency_matches_sqrt_g_over_l(length):
    cfg = PlanarCraneConfig(cable_length=length, trolley=DriveSpec(0.5, 1.0, ideal=True))
    model = PlanarCraneModel(cfg, swing=(math.radians(0.5), 0.0))
    t, theta = free_swing(model, 30.0)
    omega = 2 * math.pi / mean_period(t, theta)
    err = omega / ref.small_swing_frequency(length) - 1
    print(f"small-swing frequency, l = {length} m: {100 * err:+.5f} % off sqrt(g/l)")
    assert abs(err) < 5e-4


def test_period_at_30_degrees_matches_elliptic_integral():
    model = PlanarCraneModel(PlanarCraneConfig(), swing=(math.radians(30.0), 0.0))
    t, theta = free_swing(model, 30.0)
    expected = ref.large_swing_period(1.0, math.radians(30.0))
    err = mean_period(t, theta) / expected - 1
    print(f"period at 30 deg: {100 * err:+.5f} % off the elliptic-integral period")
    assert abs(err) < 1e-3
    # and it really is longer than the small-swing period (by 1.7 %)
    assert expected > 1.015 * 2 * math.pi / math.sqrt(G)


def energy_drift(amplitude_deg: float, duration: float = 60.0) -> float:
    model = PlanarCraneModel(PlanarCraneConfig(), swing=(math.radians(amplitude_deg), 0.0))
    e0 = ref.pendulum_energy(math.radians(amplitude_deg), 0.0, 1.0, 1.0, G)
    worst = 0.0
    for _ in range(round(duration / CONTROL_DT)):
        model.step(SUBSTEPS)
        worst = max(worst, abs(model.swing_energy() - e0) / e0)
    return worst


def test_energy_drift_over_60_s_at_10_degrees(record_property):
    drift = energy_drift(10.0)
    record_property("energy_drift_10deg", drift)
    print(f"largest energy error over 60 s at 10 deg (dt = 2 ms): {100 * drift:.3f} %")
    assert drift < 5e-3


def test_energy_drift_over_60_s_at_30_degrees_is_reported(record_property):
    drift = energy_drift(30.0)
    record_property("energy_drift_30deg", drift)
    print(f"largest energy error over 60 s at 30 deg (dt = 2 ms): {100 * drift:.3f} %")
    assert drift < 5e-3


def test_accel_limited_trolley_move_matches_reference():
    model = PlanarCraneModel(PlanarCraneConfig())  # 0.5 m/s, 1 m/s^2
    t, theta = run(model, lambda t: [0.5 if t < 2.0 - 1e-9 else 0.0], 20.0)
    acc, breaks = trapezoid_acceleration(0.5, 1.0, 2.0)
    sol = ref.simulate_pendulum(
        (0.0, 20.0),
        0.0,
        0.0,
        cable_length=1.0,
        suspension_acceleration=acc,
        breakpoints=breaks,
        t_eval=t,
    )
    assert np.max(np.abs(sol.theta)) > math.radians(5)
    report("accel-limited trolley move", theta, sol.theta)
    assert model.suspension_x == pytest.approx(1.0, abs=1e-12)


def test_ideal_drive_move_matches_reference():
    cfg = PlanarCraneConfig(trolley=DriveSpec(0.5, 1.0, ideal=True))
    model = PlanarCraneModel(cfg)
    t, theta = run(model, lambda t: [0.5 if t < 3.0 - 1e-9 else 0.0], 20.0)
    # velocity steps: each kicks theta_dot by -dv cos(theta) / l
    first = t <= 3.0 + 1e-9
    s1 = ref.simulate_pendulum((0.0, 3.0), 0.0, -0.5, cable_length=1.0, t_eval=t[first])
    th, w = s1.theta[-1], s1.theta_dot[-1] + 0.5 * math.cos(s1.theta[-1])
    s2 = ref.simulate_pendulum((3.0, 20.0), th, w, cable_length=1.0, t_eval=t[t >= 3.0 - 1e-9])
    expected = np.concatenate([s1.theta, s2.theta[1:]])
    report("ideal-drive trolley move", theta, expected)


def hoist_profile(l0: float, speed: float, accel: float, t_end: float):
    """Cable length of a rate-limited hoist following a pulse from rest."""
    ramp = speed / accel

    def length(t: float) -> tuple[float, float, float]:
        if t < ramp:
            return l0 + 0.5 * accel * t * t, accel * t, accel
        l_ramp = l0 + 0.5 * accel * ramp * ramp
        if t < t_end:
            return l_ramp + speed * (t - ramp), speed, 0.0
        l_end = l_ramp + speed * (t_end - ramp)
        tt = min(t - t_end, ramp)
        rate = speed - accel * tt
        return l_end + speed * tt - 0.5 * accel * tt * tt, rate, -accel if t < t_end + ramp else 0.0

    return length, [ramp, t_end, t_end + ramp]


def hoisting_move_reference(t, hoist_end: float, damping: float = 0.0):
    """Return the reference swing at times ``t`` (s) and the cable-length profile.

    A 1 m cable; the trolley moves at 0.5 m/s for 2 s, the hoist at 0.2 m/s
    until ``hoist_end`` (s).
    """
    acc, b1 = trapezoid_acceleration(0.5, 1.0, 2.0)
    length, b2 = hoist_profile(1.0, 0.2, 0.5, hoist_end)
    sol = ref.simulate_pendulum(
        (0.0, 20.0),
        0.0,
        0.0,
        cable_length=length,
        suspension_acceleration=acc,
        damping_ratio=damping,
        breakpoints=sorted(b1 + b2),
        t_eval=t,
    )
    return sol, length


@pytest.mark.parametrize("damping", [0.0, 0.05])
def test_hoisting_move_matches_reference(damping):
    cfg = PlanarCraneConfig(hoist=True, damping_ratio=damping)  # hoist 0.2 m/s, 0.5 m/s^2
    model = PlanarCraneModel(cfg)
    t, theta = run(
        model, lambda t: [0.5 if t < 2.0 - 1e-9 else 0.0, 0.2 if t < 3.0 - 1e-9 else 0.0], 20.0
    )
    sol, length = hoisting_move_reference(t, 3.0, damping)
    report(f"trolley move while hoisting 0.2 m/s, zeta = {damping}", theta, sol.theta)
    assert model.cable_length == pytest.approx(length(20.0)[0], abs=1e-9)


def test_hoisting_from_a_swing_matches_reference():
    """Reeling in a swinging payload pumps its amplitude (Coriolis term)."""
    cfg = PlanarCraneConfig(hoist=True, cable_length=2.0)
    model = PlanarCraneModel(cfg, swing=(math.radians(5.0), 0.0))
    t, theta = run(model, lambda t: [0.0, -0.2 if t < 6.0 - 1e-9 else 0.0], 20.0)
    length, breaks = hoist_profile(2.0, -0.2, -0.5, 6.0)
    sol = ref.simulate_pendulum(
        (0.0, 20.0), math.radians(5.0), 0.0, cable_length=length, breakpoints=breaks, t_eval=t
    )
    report("reeling in a 5 deg swing at 0.2 m/s", theta, sol.theta)


def test_double_pendulum_frequencies_match_linearization():
    cfg = PlanarCraneConfig(double_pendulum=True, hook_mass=0.5, rigging_length=0.4)
    expected = ref.double_pendulum_frequencies(1.0, 0.4, 0.5, 1.0)
    shapes = PlanarCraneModel(cfg).mode_shapes()
    for mode in range(2):
        q = shapes[:, mode] * math.radians(0.5)
        model = PlanarCraneModel(cfg, swing=(q[0], q[1], 0.0, 0.0))
        t, theta = free_swing(model, 20.0)
        err = 2 * math.pi / mean_period(t, theta) / expected[mode] - 1
        print(f"double pendulum mode {mode}: {100 * err:+.5f} % off the linear eigenfrequency")
        assert abs(err) < 1e-3


def test_double_pendulum_move_matches_reference():
    cfg = PlanarCraneConfig(double_pendulum=True, damping_ratio=0.02)
    model = PlanarCraneModel(cfg)
    n = round(15.0 / CONTROL_DT)
    t, th1, th2 = [0.0], [0.0], [0.0]
    for k in range(n):
        model.set_commands([0.5 if k * CONTROL_DT < 2.0 - 1e-9 else 0.0])
        model.step(SUBSTEPS)
        angles = model.link_state()[0]
        t.append(round((k + 1) * CONTROL_DT, 9))
        th1.append(angles[0])
        th2.append(angles[1])
    acc, breaks = trapezoid_acceleration(0.5, 1.0, 2.0)
    sol = ref.simulate_double_pendulum(
        (0.0, 15.0),
        (0.0, 0.0, 0.0, 0.0),
        cable_length=1.0,
        rigging_length=0.3,
        hook_mass=0.2,
        payload_mass=1.0,
        suspension_acceleration=acc,
        damping_ratio=0.02,
        breakpoints=breaks,
        t_eval=np.array(t),
    )
    report("double pendulum move, cable angle", np.array(th1), sol.theta1)
    report("double pendulum move, rigging angle", np.array(th2), sol.theta2)


def log_decrement_damping(theta: np.ndarray) -> float:
    i = np.flatnonzero((theta[1:-1] > theta[:-2]) & (theta[1:-1] >= theta[2:])) + 1
    peaks = theta[i]
    delta = math.log(peaks[0] / peaks[-1]) / (len(peaks) - 1)
    return delta / math.sqrt(4 * math.pi**2 + delta**2)


@pytest.mark.parametrize("zeta", [0.01, 0.05, 0.2])
def test_damping_ratio_from_log_decrement(zeta):
    model = PlanarCraneModel(PlanarCraneConfig(damping_ratio=zeta), swing=(math.radians(2), 0.0))
    _, theta = free_swing(model, 12.0)
    measured = log_decrement_damping(theta)
    print(f"damping ratio {zeta}: {measured:.5f} from the logarithmic decrement")
    assert measured == pytest.approx(zeta, rel=0.02)


@pytest.mark.parametrize("mode", [0, 1])
def test_double_pendulum_damping_ratio_per_mode(mode):
    cfg = PlanarCraneConfig(double_pendulum=True, damping_ratio=0.05)
    q = PlanarCraneModel(cfg).mode_shapes()[:, mode] * math.radians(1.0)
    model = PlanarCraneModel(cfg, swing=(q[0], q[1], 0.0, 0.0))
    _, theta = free_swing(model, 6.0 if mode else 12.0)
    assert log_decrement_damping(theta) == pytest.approx(0.05, rel=0.02)


def public_api_swing(cfg: PlanarCraneConfig, accels: list[float], swing: tuple[float, ...]):
    """Simulate the same crane through pymunk's public API (Space, Body, PinJoint).

    The trolley's acceleration of each substep ``accels`` is given (m/s^2);
    the inertial force and the single pendulum's damping are written here
    again from the model's equations. Returns the cable angle after each
    substep (rad).
    """
    space = pymunk.Space()
    space.gravity = (0.0, -cfg.gravity)
    n_links = 2 if cfg.double_pendulum else 1
    space.iterations = 1 if n_links == 1 else 10
    lengths = [cfg.cable_length, cfg.rigging_length][:n_links]
    masses = [cfg.hook_mass, cfg.payload_mass] if n_links == 2 else [cfg.payload_mass]
    angles, rates = swing[:n_links], swing[n_links:]
    bodies, parent = [], space.static_body
    px = py = vx = vy = 0.0
    for th, om, ln, m in zip(angles, rates, lengths, masses, strict=True):
        px, py = px + ln * math.sin(th), py - ln * math.cos(th)
        vx, vy = vx + ln * om * math.cos(th), vy + ln * om * math.sin(th)
        body = pymunk.Body(m, pymunk.moment_for_circle(m, 0.0, 0.05))
        body.position, body.velocity = (px, py), (vx, vy)
        joint = pymunk.PinJoint(parent, body, (0.0, 0.0), (0.0, 0.0))
        joint.error_bias = 0.0
        joint.distance = ln
        space.add(body, joint)
        bodies.append(body)
        parent = body
    out = []
    for a in accels:
        for body, m in zip(bodies, masses, strict=True):
            fx, fy = -m * a, 0.0
            if cfg.damping_ratio > 0.0 and n_links == 1:
                (x, y), (u, w) = body.position, body.velocity
                r2 = x * x + y * y
                c = 2.0 * cfg.damping_ratio * math.sqrt(cfg.gravity / math.sqrt(r2))
                f = -c * m * (x * w - y * u) / r2
                fx, fy = fx - y * f, x * f
            body.force = (fx, fy)
        space.step(cfg.physics_dt)
        x, y = bodies[0].position
        out.append(math.atan2(x, -y))
    return out


@pytest.mark.parametrize(
    "options",
    [{}, {"damping_ratio": 0.05}, {"double_pendulum": True}, {"cable_length": 2.5}],
)
def test_the_compiled_step_is_bit_identical_to_pymunks_public_api(options):
    # the kernel writes the bodies in Chipmunk's memory and calls cpSpaceStep itself;
    # pymunk's own objects stepped through its public API must give the same bits
    cfg = PlanarCraneConfig(**options)
    swing = (0.2, -0.1, 0.0, 0.3) if cfg.double_pendulum else (0.2, 0.1)
    model = PlanarCraneModel(cfg, 0.0, swing)
    angles, accels = [], []
    for k in range(150):
        model.set_commands([0.5 if k < 60 else -0.2])
        for _ in range(10):
            model.step(1)
            accels.append(model.suspension_acceleration)
            angles.append(model.link_state()[0][0])
    reference = public_api_swing(cfg, accels, swing)
    assert max(abs(a) for a in accels) == pytest.approx(1.0)  # the drive ramped (1 m/s^2)
    assert [float.hex(a) for a in angles] == [float.hex(b) for b in reference]


def test_bridge_and_trolley_excite_the_swing_identically():
    cfg = PlanarCraneConfig(two_drives=True)
    by_bridge = PlanarCraneModel(cfg)
    by_trolley = PlanarCraneModel(cfg)
    _, a = run(by_bridge, lambda t: [0.5 if t < 1.0 - 1e-9 else 0.0, 0.0], 8.0)
    _, b = run(by_trolley, lambda t: [0.0, 0.5 if t < 1.0 - 1e-9 else 0.0], 8.0)
    assert np.max(np.abs(a)) > math.radians(3)
    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
    assert by_bridge.suspension_x == pytest.approx(by_trolley.suspension_x, abs=1e-12)


@pytest.mark.parametrize(
    "spec",
    [
        DriveSpec(0.5, 1.0),
        DriveSpec(0.5, 1.0, ideal=True),
        DriveSpec(0.5, 2.0, time_constant=0.1),
        DriveSpec(0.3, 0.05),
    ],
)
@pytest.mark.parametrize("n", [1, 10])
def test_drive_profile_equals_repeated_advance(spec, n):
    a, b = Drive(spec, 0.0, -0.4, 0.4), Drive(spec, 0.0, -0.4, 0.4)
    rng = np.random.default_rng(1)
    for _ in range(300):
        cmd = float(rng.uniform(-1, 1))
        a.set_command(cmd)
        b.set_command(cmd)
        jumps, accels = a.profile(n, 0.002)
        out = [b.advance(0.002) for _ in range(n)]
        np.testing.assert_allclose(jumps, [j for j, _ in out], atol=1e-12)
        np.testing.assert_allclose(accels, [x for _, x in out], atol=1e-9)
        assert a.position == pytest.approx(b.position, abs=1e-12)
        assert a.velocity == pytest.approx(b.velocity, abs=1e-12)
        assert -0.4 <= a.position <= 0.4


def test_accel_limited_drive_follows_a_trapezoid():
    """Position of a rate-limited drive after a pulse: the closed-form trapezoid."""
    d = Drive(DriveSpec(0.5, 1.0))
    d.set_command(0.5)
    d.profile(100, 0.002)  # 0.2 s of ramp
    assert d.velocity == pytest.approx(0.2, abs=1e-12)
    assert d.position == pytest.approx(0.5 * 1.0 * 0.2**2, abs=1e-12)
    d.profile(400, 0.002)  # reaches 0.5 m/s at 0.5 s, then cruises
    assert d.position == pytest.approx(0.125 + 0.5 * 0.5, abs=1e-12)
    assert d.velocity_variation == pytest.approx(0.5, abs=1e-12)


def test_a_pickled_model_continues_exactly():
    import pickle

    model = PlanarCraneModel(PlanarCraneConfig(damping_ratio=0.02), swing=(0.2, 0.0))
    model.set_commands([0.3])
    model.step(25)
    clone = pickle.loads(pickle.dumps(model))
    for m in (model, clone):
        m.set_commands([-0.4])
        m.step(50)
    assert clone.link_state() == model.link_state()
    assert clone.suspension_x == model.suspension_x


def test_hoisting_error_shrinks_with_the_physics_step():
    """The hoist error is first order in physics_dt (it does not stall at a floor)."""
    errors = []
    for dt in (0.004, 0.002, 0.001):
        cfg = PlanarCraneConfig(hoist=True, physics_dt=dt)
        model = PlanarCraneModel(cfg)
        substeps = round(CONTROL_DT / dt)
        t, theta = [0.0], [0.0]
        for k in range(round(20.0 / CONTROL_DT)):
            t_k = k * CONTROL_DT
            model.set_commands([0.5 if t_k < 2.0 - 1e-9 else 0.0, 0.2 if t_k < 8.0 - 1e-9 else 0.0])
            model.step(substeps)
            t.append(round((k + 1) * CONTROL_DT, 9))
            theta.append(model.link_state()[0][0])
        sol, _ = hoisting_move_reference(np.array(t), 8.0)
        errors.append(np.max(np.abs(np.array(theta) - sol.theta)) / np.max(np.abs(sol.theta)))
    print("hoisting error at dt = 4, 2, 1 ms: " + ", ".join(f"{100 * e:.3f} %" for e in errors))
    assert 0.4 < errors[1] / errors[0] < 0.6
    assert 0.4 < errors[2] / errors[1] < 0.6


def test_closed_form_damping_matrix_equals_the_modal_construction():
    from crane_envs.physics.planar import double_pendulum_damping, modal_damping_matrix

    cfg = PlanarCraneConfig(double_pendulum=True, damping_ratio=0.07, hook_mass=0.4)
    for length in (0.5, 1.0, 2.2):
        closed = double_pendulum_damping(
            length, cfg.rigging_length, cfg.hook_mass, cfg.payload_mass, cfg.gravity, 0.07
        )
        np.testing.assert_allclose(
            np.array(closed).reshape(2, 2), modal_damping_matrix(cfg, length), rtol=1e-10
        )
