"""Feedback baselines against independent references.

An ODE of the linear modes, a value-iterated Riccati equation, the batch least-squares LQ
solution, and the acceptance figure of the LQR on the calm nominal planar crane.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import crane_envs  # noqa: F401  (registers the envs)
from baselines import feedback as fb
from baselines.evaluation import PLANAR_ID, TOWER_ID, planar_policy_specs, rollout
from crane_envs.sensors import SensorNoise


def _step_reference(omega, zeta, gains, x0, u, dt, ideal=False):
    """One control step of the drives and modes by an ODE.

    Constant acceleration over the step, or for an ideal drive a velocity jump at its
    start: the modal rates jump by the gain times the velocity change.
    """
    k = len(u)
    p0, v0 = x0[0 : 2 * k : 2], x0[1 : 2 * k : 2]
    acc = (np.asarray(u) - v0) / dt
    q0 = np.array(x0[2 * k :], dtype=float)
    if ideal:
        for i in range(len(omega)):
            q0[2 * i + 1] += float(np.dot(gains[i], np.asarray(u) - v0))
        sol = solve_ivp(
            lambda _t, y: np.concatenate(
                [[y[2 * i + 1], -w * w * y[2 * i] - 2.0 * z * w * y[2 * i + 1]]
                 for i, (w, z) in enumerate(zip(omega, zeta, strict=True))]
            ),
            (0.0, dt), q0, rtol=1e-12, atol=1e-14, method="DOP853",
        )  # fmt: skip
        drives = [x for j in range(k) for x in (p0[j] + u[j] * dt, u[j])]
        return np.concatenate([drives, sol.y[:, -1]])

    def rhs(_t, y):
        out = np.empty_like(y)
        for i, (w, z) in enumerate(zip(omega, zeta, strict=True)):
            q, qd = y[2 * i], y[2 * i + 1]
            out[2 * i] = qd
            out[2 * i + 1] = -w * w * q - 2.0 * z * w * qd + float(np.dot(gains[i], acc))
        return out

    sol = solve_ivp(rhs, (0.0, dt), q0, rtol=1e-12, atol=1e-14, method="DOP853")
    drives = []
    for j in range(k):
        drives += [p0[j] + v0[j] * dt + 0.5 * acc[j] * dt * dt, v0[j] + acc[j] * dt]
    return np.concatenate([drives, sol.y[:, -1]])


@pytest.mark.parametrize(
    ("damping", "ideal"), [(0.0, False), (0.04, False), (0.0, True), (0.04, True)]
)
def test_the_discrete_model_is_one_control_step_of_the_linear_modes(damping, ideal):
    env = gym.make(PLANAR_ID, damping_ratio=damping, ideal_drive=ideal)
    u = env.unwrapped
    modal = u.modal_model()
    m = fb.crane_model(modal, tuple(u.actuated), u.control_dt, {"trolley": ideal})
    rng = np.random.default_rng(3)
    cols = [modal.input_index(a) for a in u.actuated]
    gains = np.asarray(modal.input_gains)[list(m.modes)][:, cols]
    for _ in range(5):
        x0 = rng.normal(size=len(m.states)) * 0.1
        cmd = rng.normal(size=m.B.shape[1]) * 0.3
        ref = _step_reference(
            modal.frequencies[list(m.modes)],
            modal.damping_ratios[list(m.modes)],
            gains,
            x0,
            cmd,
            u.control_dt,
            ideal,
        )
        np.testing.assert_allclose(m.A @ x0 + m.B @ cmd, ref, rtol=1e-9, atol=1e-12)


def test_the_tower_model_slews_the_tangential_mode_and_knows_the_base_excites_it():
    env = gym.make(TOWER_ID)
    u = env.unwrapped
    modal = u.modal_model()
    m = fb.crane_model(modal, ("slew",), u.control_dt)
    assert [modal.mode_names[i] for i in m.modes] == ["tangential"]
    assert m.others == ("base_y",)  # the only other input with a gain on the tangential mode
    # the other input's velocity change enters like the slew's, scaled by its gain
    g = np.asarray(modal.input_gains)[m.modes[0]]
    ratio = g[modal.input_index("base_y")] / g[modal.input_index("slew")]
    np.testing.assert_allclose(m.E[2:, 0], ratio * m.B[2:, 0], rtol=1e-12)
    ref = _step_reference(
        modal.frequencies[list(m.modes)],
        modal.damping_ratios[list(m.modes)],
        g[[modal.input_index("slew")]][None, :],
        np.array([0.1, 0.02, 0.01, -0.03]),
        np.array([0.05]),
        u.control_dt,
    )
    np.testing.assert_allclose(
        m.A @ np.array([0.1, 0.02, 0.01, -0.03]) + m.B @ np.array([0.05]), ref, rtol=1e-9
    )


def _system():
    env = gym.make(PLANAR_ID)
    u = env.unwrapped
    m = fb.crane_model(u.modal_model(), tuple(u.actuated), u.control_dt)
    n, k = m.B.shape
    q = np.diag([4.0, 1.0, 30.0, 2.0])
    r = np.array([[0.5]])
    s = np.array([[0.0], [-0.2], [0.0], [0.0]])[:n, :k]
    return m, q, r, s


def test_the_lqr_gain_is_the_fixed_point_of_the_riccati_recursion():
    m, q, r, s = _system()
    a, b = m.A, m.B
    p = q.copy()
    for _ in range(200_000):  # value iteration, written out here
        k = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a + s.T)
        p_next = q + a.T @ p @ a - (a.T @ p @ b + s) @ k
        if np.max(np.abs(p_next - p)) < 1e-13 * np.max(np.abs(p)):
            p = p_next
            break
        p = p_next
    else:
        pytest.fail("value iteration did not converge")
    k_ref = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a + s.T)
    gain = fb.lqr_gain(a, b, q, r, s)
    np.testing.assert_allclose(gain, k_ref, rtol=1e-6)
    assert np.max(np.abs(np.linalg.eigvals(a - b @ gain))) < 1.0


def test_the_lqr_gain_is_python_controls_dlqr():
    control = pytest.importorskip("control")
    m, q, r, s = _system()
    k_ref, _, _ = control.dlqr(m.A, m.B, q, r, s)
    np.testing.assert_allclose(fb.lqr_gain(m.A, m.B, q, r, s), k_ref, rtol=1e-8)


def test_the_finite_horizon_plan_is_the_least_squares_optimum():
    m, q, r, s = _system()
    a, b = m.A, m.B
    n, k = b.shape
    steps = 12
    rng = np.random.default_rng(0)
    w = rng.normal(size=(steps, n)) * 0.01
    q_final = np.diag([1e3, 10.0, 1e3, 10.0])
    x0 = np.array([-0.5, 0.0, 0.01, 0.0])
    gains, offsets = fb.finite_horizon_gains(a, b, q, r, s, q_final, w)
    # batch form: x = F x0 + G u + H w, minimise the stacked quadratic cost in u directly
    f = np.zeros(((steps + 1) * n, n))
    g = np.zeros(((steps + 1) * n, steps * k))
    h = np.zeros((steps + 1) * n)
    f[:n] = np.eye(n)
    for t in range(steps):
        rows, prev = slice((t + 1) * n, (t + 2) * n), slice(t * n, (t + 1) * n)
        f[rows] = a @ f[prev]
        g[rows] = a @ g[prev]
        g[rows, t * k : (t + 1) * k] = b
        h[rows] = a @ h[prev] + w[t]
    big_q = np.zeros(((steps + 1) * n, (steps + 1) * n))
    big_s = np.zeros(((steps + 1) * n, steps * k))
    for t in range(steps):
        big_q[t * n : (t + 1) * n, t * n : (t + 1) * n] = q
        big_s[t * n : (t + 1) * n, t * k : (t + 1) * k] = s
    big_q[steps * n :, steps * n :] = q_final
    big_r = np.kron(np.eye(steps), r)
    c = f @ x0 + h  # the states with no control
    hess = g.T @ big_q @ g + big_r + g.T @ big_s + big_s.T @ g
    grad = g.T @ big_q @ c + big_s.T @ c
    u_opt = np.linalg.solve(hess, -grad).reshape(steps, k)
    x = x0.copy()
    for t in range(steps):
        u = -gains[t] @ x - offsets[t]
        np.testing.assert_allclose(u, u_opt[t], rtol=1e-7, atol=1e-10)
        x = a @ x + b @ u + w[t]


def test_pd_adds_about_its_damping_ratio_to_the_swing():
    env = gym.make(PLANAR_ID)
    u = env.unwrapped
    m = fb.crane_model(u.modal_model(), tuple(u.actuated), u.control_dt)
    closed = m.A - m.B @ fb._pd_gain(env)
    s = np.log(np.linalg.eigvals(closed).astype(complex)) / u.control_dt
    swing = s[np.argmin(np.abs(np.abs(s) - u.modal_model().frequencies[0]))]
    zeta = -swing.real / abs(swing)
    assert 0.8 * fb.PD_DAMPING < zeta < 1.3 * fb.PD_DAMPING


def _figures(env_id, spec_or_policy, seeds, **env_kwargs):
    out = []
    for seed in seeds:
        env = gym.make(env_id, **env_kwargs)
        policy = spec_or_policy(env)
        out.append(rollout(env, policy, seed=seed).metrics)
        env.close()
    return out


@pytest.mark.parametrize("drive", [{}, {"ideal_drive": True}])
def test_lqr_on_the_calm_nominal_planar_crane_leaves_under_a_tenth_of_a_degree(drive):
    seeds = (0, 1, 2, 7)
    zvd = planar_policy_specs()["zvd"].build
    lqr = _figures(PLANAR_ID, fb.lqr_policy, seeds, **drive)
    ref = _figures(PLANAR_ID, zvd, seeds, **drive)
    for a, b in zip(lqr, ref, strict=True):
        print(
            f"LQR {math.degrees(a['residual_swing']):.4f} deg in {a['move_time']:.2f} s,"
            f" ZVD {math.degrees(b['residual_swing']):.4f} deg in {b['move_time']:.2f} s"
        )
        assert a["move_completed"]
        assert math.degrees(a["residual_swing"]) <= 0.1
        assert a["move_time"] <= 1.5 * b["move_time"]


@pytest.mark.parametrize("build", [fb.pd_policy, fb.shaped_lqr_policy, fb.lqr_policy])
def test_feedback_moves_and_stops_the_crane_and_respects_the_drive(build):
    env = gym.make(PLANAR_ID)
    policy = build(env)
    obs, _ = env.reset(seed=5)
    names = list(env.unwrapped.observation_names)
    vel = names.index("trolley.velocity")
    dv = env.unwrapped.drive_specs["trolley"].max_acceleration * env.unwrapped.control_dt
    top = env.unwrapped.max_speeds["trolley"]
    for _ in range(2000):
        action, _ = policy.predict(obs)
        assert np.all(np.abs(action) <= 1.0)
        assert abs(float(action[0]) * top - obs[vel]) <= dv * (1 + 1e-5) + 1e-6
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    assert abs(obs[names.index("trolley.error")]) < 0.01
    assert obs[vel] == 0.0  # stopped


def test_feedback_reads_the_noisy_sensor_and_stays_finite():
    env = SensorNoise(gym.make(PLANAR_ID), angle_noise=math.radians(0.2), dropout=0.2)
    out = rollout(env, fb.lqr_policy(gym.make(PLANAR_ID)), seed=1)
    assert all(np.isfinite(v) for v in out.metrics.values() if isinstance(v, float))
    assert out.metrics["move_completed"]


def test_bad_arguments_name_themselves():
    env = gym.make(PLANAR_ID)
    with pytest.raises(ValueError, match="kind"):
        fb.FeedbackPolicy(env, "x", kind="pid")
    with pytest.raises(ValueError, match="1-D"):
        fb.lqr_policy(env).predict(np.zeros((2, 9)))
    with pytest.raises(ValueError, match="double pendulum"):
        fb.lqr_policy(gym.make(PLANAR_ID, double_pendulum=True))
