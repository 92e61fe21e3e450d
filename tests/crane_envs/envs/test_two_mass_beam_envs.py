"""The seed's two-mass and beam models: TwoMassSpringDamper-v0 and BeamSpringMass-v0.

Physics against analytic linear models written here, independently of the
pymunk code (scipy ``solve_ivp`` of the equations of motion); modal models
against simulation; their endings. API conformance, determinism and bad
input are checked with the cranes' (tests/crane_envs/envs/test_envs.py).
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import crane_envs  # noqa: F401
from crane_envs.envs.two_mass import BangCoastBangReference, TwoMassSpringDamperEnv
from crane_envs.physics.beam import BeamSpringMassConfig, BeamSpringMassModel
from crane_envs.physics.drives import DriveSpec
from crane_envs.physics.two_mass import TwoMassConfig, TwoMassModel

TWO = "crane_envs/TwoMassSpringDamper-v0"
BEAM = "crane_envs/BeamSpringMass-v0"


# ----------------------------------------------------------------------------- endings


def test_spring_limit_and_track_end_terminate_with_a_reason():
    env = gym.make(TWO, actuated=("u1", "u2"), u2_on="M2").unwrapped
    env.reset(seed=0, options={"distance": 1.0})
    for k in range(1000):  # opposite forces, reversed every half period: resonance
        sign = 1.0 if (k // 50) % 2 == 0 else -1.0
        *_, terminated, _, info = env.step(np.array([-sign, sign], np.float32))
        if terminated:
            break
    assert info["termination_reason"] == "spring_limit"
    env = gym.make(
        TWO, actuated=("u1", "u2"), track_limits=(-2.5, 2.5), move_distance=(0.1, 0.2)
    ).unwrapped
    env.reset(seed=0, options={"distance": 0.2})
    for _ in range(1000):
        *_, terminated, _, info = env.step(np.array([1.0, 1.0], np.float32))
        if terminated:
            break
    assert info["termination_reason"] == "track_end"
    assert "episode_metrics" in info


def test_the_spring_envs_render_rgb_array_only():
    with pytest.raises(ValueError, match="render_mode"):
        TwoMassSpringDamperEnv(render_mode="human")  # rgb_array only (no window)


# ----------------------------------------------------------------------------- reference


@pytest.mark.parametrize(
    "distance, max_speed, shape",
    [(0.75, 0.5, "coast"), (-1.3, 0.5, "coast"), (0.1, 0.5, "triangle"), (0.0, 0.5, "none")],
)
def test_bang_coast_bang_moves_a_rigid_mass_from_rest_to_rest(distance, max_speed, shape):
    dt, mass, fmax = 0.01, 2.0, 2.0
    r = BangCoastBangReference(distance, mass, fmax, max_speed, dt)
    steps = round(r.duration / dt) + 10
    f = np.array([r.mean_velocity(k * dt, (k + 1) * dt) for k in range(steps)])
    v = np.cumsum(f) * dt / mass  # the rigid mass's velocity at each step's end
    x = np.sum(v - 0.5 * f * dt / mass) * dt  # exact for forces held over each step
    assert abs(f).max() <= fmax * (1 + 1e-12)
    assert v[-1] == pytest.approx(0.0, abs=1e-12)
    assert x == pytest.approx(distance, abs=1e-12)
    for edge in (r.bang_time, r.bang_time + r.coast_time, r.duration):
        assert edge / dt == pytest.approx(round(edge / dt), abs=1e-9)  # on the grid
    if shape == "coast":
        assert r.bang_time == pytest.approx(mass * max_speed / fmax) and r.coast_time > 0
    elif shape == "triangle":
        assert r.coast_time == 0.0 and r.bang_time < mass * max_speed / fmax
    else:
        assert r.duration == 0.0 and not f.any()


# ----------------------------------------------------------------------------- two masses


def two_mass_linear(m1, m2, k, c, u2_on, forces, t_end, delay=0.0):
    """x1, x2 (relative to their start) of the linear equations, forces(t) -> (u1, u2)."""

    def rhs(t, y):
        x1, x2, v1, v2 = y
        u1, u2 = forces(t - delay)
        spring = k * (x2 - x1) + c * (v2 - v1)
        f1 = spring + u1 + (u2 if u2_on == "M1" else 0.0)
        f2 = -spring + (u2 if u2_on == "M2" else 0.0)
        return [v1, v2, f1 / m1, f2 / m2]

    t_eval = np.arange(round(t_end / 0.01) + 1) * 0.01
    sol = solve_ivp(rhs, (0.0, t_end), [0.0] * 4, t_eval=t_eval, rtol=1e-11, atol=1e-13,
                    max_step=0.002)  # fmt: skip
    return sol.y[0], sol.y[1]


@pytest.mark.parametrize(
    "cfg",
    [
        {"mass1": 1.0, "mass2": 1.0, "damping": 0.0, "u2_on": "M1"},
        {"mass1": 0.7, "mass2": 1.8, "damping": 0.4, "u2_on": "M2"},
    ],
)
def test_two_mass_pymunk_model_matches_the_linear_equations(cfg):
    """Forces held per 10 ms step: a bang-coast-bang on u1 and a pulse on u2, 8 s."""
    config = TwoMassConfig(stiffness=25.0, **cfg)
    ref = BangCoastBangReference(0.6, config.total_mass, 2.0, 0.4, 0.01)

    def forces(t):
        k = math.floor(t / 0.01 + 1e-9)
        u1 = ref.mean_velocity(k * 0.01, (k + 1) * 0.01) if t >= 0 else 0.0
        u2 = 0.8 if 0.3 <= t < 0.9 else 0.0
        return u1, u2

    model = TwoMassModel(config)
    x10, x20 = model.positions
    xs = [(0.0, 0.0)]
    for k in range(800):
        model.set_commands(forces(k * 0.01))
        model.step(10)
        x1, x2 = model.positions
        xs.append((x1 - x10, x2 - x20))
    sim = np.array(xs)
    q_sim = sim[:, 1] - sim[:, 0]
    # the forces act half a substep late; with that delay, what is left is the
    # damper's first-order error (about zeta w dt / 2 of the damped period)
    delayed_bound = 1e-4 if config.damping == 0 else 2e-3
    for delay, bound in ((0.0, 5e-3), (0.5 * config.physics_dt, delayed_bound)):
        x1, x2 = two_mass_linear(
            config.mass1, config.mass2, config.stiffness, config.damping, cfg["u2_on"],
            forces, 8.0, delay,
        )  # fmt: skip
        q = x2 - x1
        err = max(np.abs(q_sim - q).max(), np.abs(sim[:, 1] - x2).max()) / np.abs(q).max()
        print(f"{cfg}, delay {delay:g} s: largest error {100 * err:.4f} % of the peak deflection")
        assert err < bound
    # velocities at the sample instants (mean of the half-step velocities)
    v1, v2 = model.velocities
    assert abs(v2 - v1 - model.deflection[1]) < 1e-15


def _free_period(model, n_steps: int) -> float:
    """Mean period (s) of the model's free spring oscillation over ``n_steps`` substeps.

    From the upward zero crossings of the deflection, interpolated linearly.
    """
    dt = model.config.physics_dt
    q = [model.deflection[0]]
    for _ in range(n_steps):
        model.step(1)
        q.append(model.deflection[0])
    q = np.array(q)
    t = np.arange(q.size) * dt
    up = np.flatnonzero((q[:-1] < 0) & (q[1:] >= 0))
    crossings = t[up] - q[up] * dt / (q[up + 1] - q[up])
    return float(np.diff(crossings).mean())


@pytest.mark.parametrize("damping", [0.0, 0.3, 1.5])
def test_two_mass_frequency_and_damping_are_the_closed_forms(damping):
    config = TwoMassConfig(mass1=0.8, mass2=1.5, stiffness=30.0, damping=damping)
    model = TwoMassModel(config, deflection=(0.05, 0.0))
    period = _free_period(model, 6000)
    mu = 0.8 * 1.5 / 2.3
    w = math.sqrt(30.0 / mu)
    zeta = damping / (2 * mu * w)
    wd = w * math.sqrt(1 - zeta**2)
    # undamped: leapfrog, (w dt)^2 / 24; the damper adds about zeta w dt / 2 (first order)
    assert period == pytest.approx(2 * math.pi / wd, rel=2e-4 + zeta * w * config.physics_dt)
    mm = config.modal_model()
    assert mm.frequencies[0] == pytest.approx(w, rel=1e-12)
    assert mm.damping_ratios[0] == pytest.approx(zeta, rel=1e-12)
    if damping:
        # logarithmic decrement over whole periods of the envelope
        model = TwoMassModel(config, deflection=(0.05, 0.0))
        amp = [model.deflection_amplitude()]
        n_period = round(2 * math.pi / wd / config.physics_dt)
        for _ in range(3):
            model.step(n_period)
            amp.append(model.deflection_amplitude())
        decay = math.log(amp[0] / amp[-1]) / (3 * n_period * config.physics_dt)
        assert decay == pytest.approx(zeta * w, rel=0.02)


@pytest.mark.parametrize("u2_on", ["M1", "M2"])
@pytest.mark.parametrize("name", ["u1", "u2"])
def test_two_mass_modal_gains_predict_the_response_to_a_force_pulse(name, u2_on):
    """A pulse F for tau excites q with amplitude 2 |b F| / w^2 |sin(w tau / 2)|, sign of b."""
    env = gym.make(TWO, actuated=("u1", "u2"), u2_on=u2_on, mass2=1.6).unwrapped
    env.reset(seed=0, options={"distance": 0.0})
    mm = env.modal_model()
    b = mm.input_gains[0, mm.input_index(name)]
    w = mm.frequencies[0]
    action = np.zeros(2, np.float32)
    action[env.input_names.index(name)] = 0.5  # 1 N
    first = None
    for k in range(30):  # 0.3 s
        *_, info = env.step(action)
        if k == 0:
            first = info["deflection"]
    for _ in range(200):
        *_, info = env.step(np.zeros(2, np.float32))
    expected = 2 * abs(b) * 1.0 / w**2 * abs(math.sin(w * 0.3 / 2))
    assert env.model.deflection_amplitude() == pytest.approx(expected, rel=2e-3)
    assert np.sign(first) == np.sign(b)
    assert info["swing_amplitude"] == pytest.approx(
        env.config.mass1 / env.config.total_mass * expected, rel=2e-3
    )


def test_unshaped_move_metrics_match_linear_theory():
    """Residual of x2 about the rigid body: M1/M * 4 F/(M1 w^2) |sin(w tau/2) sin(w (tau+tc)/2)|."""
    env = gym.make(TWO, actuated=("u1",)).unwrapped
    env.reset(seed=0, options={"distance": 0.9})
    ref = env._references[0]
    while True:
        *_, terminated, truncated, info = env.step(env.raw_reference_action())
        if terminated or truncated:
            break
    m = info["episode_metrics"]
    cfg = env.config
    w = cfg.natural_frequency
    tau, tc = ref.bang_time, ref.coast_time
    q_amp = 4 * ref.force / (cfg.mass1 * w**2) * abs(math.sin(w * tau / 2))
    q_amp *= abs(math.sin(w * (tau + tc) / 2))
    assert m["residual_swing"] == pytest.approx(cfg.mass1 / cfg.total_mass * q_amp, rel=2e-3)
    assert m["move_completed"] and m["move_time"] == pytest.approx(ref.duration, abs=1e-9)
    assert m["final_position_error"] < 1e-9
    assert m["effort"] == pytest.approx(4 * ref.force, rel=1e-6)


# ----------------------------------------------------------------------------- beam


def beam_linear(k_over_m, c_over_m, length, x1, theta, t_end, exact_sin=False):
    """x3 - x3(0) of eq. 3 (plus a damper), with x1(t), theta(t) given."""

    def end(t):
        th = theta(t)
        return x1(t) - length * (math.sin(th) if exact_sin else th)

    h = 1e-6

    def rhs(t, y):
        e_dot = (end(t + h) - end(t - h)) / (2 * h)
        return [y[1], k_over_m * (end(t) - y[0]) + c_over_m * (e_dot - y[1])]

    t_eval = np.arange(round(t_end / 0.01) + 1) * 0.01
    sol = solve_ivp(rhs, (0.0, t_end), [end(0.0), 0.0], t_eval=t_eval, rtol=1e-11,
                    atol=1e-13, max_step=0.002)  # fmt: skip
    return sol.y[0] - end(0.0)


def ramp(v, t0, t1):
    return lambda t: v * (min(max(t, t0), t1) - t0)


@pytest.mark.parametrize(
    "theta_speed, damping, exact_sin, bound",
    [
        (0.02, 0.0, False, 2e-4),
        (0.02, 0.6, False, 3e-3),
        (0.4, 0.0, True, 1e-4),
        (0.4, 0.6, True, 1e-3),
    ],
)
def test_beam_pymunk_model_matches_eqs_2_3(theta_speed, damping, exact_sin, bound):
    """Ideal drives; x1 pulse 0.4 m/s for 0.8 s, theta ramp over 0.5-1.5 s; 6 s.

    Small theta against the seed's linear eq. 3; a larger one against the same
    equations with sin(theta) (the model's beam end).
    """
    spec = DriveSpec(1.0, 1.0, 0.0, True)
    config = BeamSpringMassConfig(beam_length=1.5, stiffness=30.0, damping=damping, x1=spec,
                                  theta=spec)  # fmt: skip
    x1 = ramp(0.4, 0.0, 0.8)
    theta = ramp(theta_speed, 0.5, 1.5)
    model = BeamSpringMassModel(config)
    x30 = model.mass_position
    sim = [0.0]
    for k in range(600):
        t = k * 0.01
        model.set_commands([0.4 if t < 0.8 - 1e-9 else 0.0, theta_speed if 0.5 <= t < 1.5 else 0.0])
        model.step(10)
        sim.append(model.mass_position - x30)
    ref = beam_linear(30.0, damping, 1.5, x1, theta, 6.0, exact_sin)
    q = ref - np.array([x1(t) for t in np.arange(601) * 0.01])
    err = np.abs(np.array(sim) - ref).max() / np.abs(q).max()
    print(f"theta rate {theta_speed}, c = {damping}: error {100 * err:.4f} % of peak deflection")
    assert err < bound


@pytest.mark.parametrize("damping", [0.0, 0.8])
def test_beam_frequency_and_damping_are_the_closed_forms(damping):
    config = BeamSpringMassConfig(mass=0.6, stiffness=20.0, damping=damping)
    model = BeamSpringMassModel(config, deflection=(0.05, 0.0))
    period = _free_period(model, 5000)
    w = math.sqrt(20.0 / 0.6)
    zeta = damping / (2 * 0.6 * w)
    assert period == pytest.approx(
        2 * math.pi / (w * math.sqrt(1 - zeta**2)), rel=2e-4 + zeta * w * config.physics_dt
    )
    assert config.modal_model().damping_ratios[0] == pytest.approx(zeta, rel=1e-12)
    if damping:
        a0 = model.vibration_amplitude()
        model.step(2000)
        assert model.vibration_amplitude() / a0 == pytest.approx(
            math.exp(-zeta * w * 2.0), rel=0.02
        )


@pytest.mark.parametrize("name", ["x1", "theta"])
def test_beam_modal_gains_predict_the_response_to_a_velocity_step(name):
    """A velocity step dv of input k leaves the deflection swinging at |b_k| dv / w."""
    env = gym.make(BEAM, ideal_drive=True, actuated=("x1", "theta")).unwrapped
    env.reset(seed=0, options={"distance": 0.0})
    mm = env.modal_model()
    b = mm.input_gains[0, mm.input_index(name)]
    assert mm.input_gains[0, 0] / mm.input_gains[0, 1] == pytest.approx(-1 / 2.0)  # eq. 10
    action = np.zeros(2, np.float32)
    action[env.input_names.index(name)] = 0.1  # 0.05 m/s or 0.05 rad/s
    obs, *_ = env.step(action)
    first = obs[env.observation_names.index("deflection")]
    for _ in range(9):
        env.step(action)
    expected = abs(b) * 0.05 / mm.frequencies[0]
    amp = env.model.vibration_amplitude()
    assert amp == pytest.approx(expected, rel=2e-3)  # theta moved 0.005 rad: cos ~ 1
    assert np.sign(first) == np.sign(b)  # q'' = b a: the deflection starts along b


def test_beam_theta_stops_at_its_end_stops_and_x1_at_the_rail_end_terminates():
    env = gym.make(BEAM, actuated=("x1", "theta"), theta_limits=(-0.2, 0.2)).unwrapped
    env.reset(seed=0, options={"distance": 0.2})
    for _ in range(200):
        *_, terminated, _, info = env.step(np.array([0.0, 1.0], np.float32))
        assert not terminated
    assert env.model.drives["theta"].position == pytest.approx(0.2)
    env = gym.make(BEAM, actuated=("x1",), rail_limits=(-1.0, 1.0), move_distance=(0.2, 0.5))
    env.reset(seed=0)
    for _ in range(1000):
        *_, terminated, _, info = env.step(np.array([1.0], np.float32))
        if terminated:
            break
    assert info["termination_reason"] == "rail_end"


@pytest.mark.parametrize("u2_on", ["M1", "M2"])
def test_mi_zv_scaling_follows_the_mass_u2_pushes(u2_on):
    """With u2 on M2 its gain has the other sign (and 1/M2): the scaled MI-ZV still cancels."""
    from baselines import policies as P

    env = gym.make(TWO, u2_on=u2_on, mass1=1.0, mass2=1.5)
    policy = P.mi_zv_policy(env, "u1", "u2")
    seq = policy.shapers["u1"]["u2"]
    b1, b2 = env.unwrapped.modal_model().input_gains[0]
    assert seq.amplitudes[0] == pytest.approx(-0.5 * b1 / b2)  # eq. 10: -0.5 B(1) / B(2)
    residuals = []
    for pol in (P.unshaped_policy(env), policy):
        obs, _ = env.reset(seed=0, options={"distance": 0.75})
        pol.reset()
        while True:
            obs, _, terminated, truncated, info = env.step(pol.predict(obs)[0])
            if terminated or truncated:
                break
        residuals.append(info["episode_metrics"]["residual_swing"])
        assert info["episode_metrics"]["final_position_error"] < 1e-6
    assert residuals[1] / residuals[0] < 1e-3


def test_bench_accuracy_figures_are_small_against_the_closed_forms():
    from crane_envs.bench.envs import accuracy

    for env_id in ("crane_envs/PlanarCrane-v0", "crane_envs/TowerCrane-v0"):
        freq, drift = accuracy(env_id, duration=10.0)
        # the frequency right to well under 0.1 %; the energy of a 10 deg swing
        # drifts by a fraction of a percent over 10 s
        assert abs(freq) < 1e-3 and abs(drift) < 5e-3, env_id
    freq, drift = accuracy("crane_envs/TwoMassSpringDamper-v0", duration=10.0)
    assert abs(freq) < 1e-3 and abs(drift) < 5e-3


def test_bench_prints_a_markdown_table(capsys):
    from crane_envs.bench.envs import main

    main(["--steps", "200", "--rounds", "1", "--envs", "crane_envs/PlanarCrane-v0"])
    out = capsys.readouterr().out
    assert "| PlanarCrane-v0 | " in out and "x) |" in out
    assert "frequency error" in out and "peak Python memory" in out
