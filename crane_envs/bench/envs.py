r"""Benchmark of every env: throughput against ``CartPole-v1``, physics accuracy, memory.

Run ``python -m crane_envs.bench`` (``--help`` for the options); it prints a
markdown table. In each of several rounds, in one process, it times
gymnasium's ``CartPole-v1`` (single env), then every crane env as a single env
(``gymnasium.make``) and, where it has one, as a native vector env
(``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``) of
N = 8, 64 and 256 cranes, all with random actions drawn from their action
spaces before the timed loop (the sampler's cost is not counted). A vector
env's rate counts env steps (N per call), over at least one whole episode
and its autoreset. Each ratio is the median over the
rounds of the rate divided by that round's ``CartPole-v1`` rate, so the
figures survive a machine whose load changes. Every env runs once,
untimed, before the rounds (the first run of a process loads the compiled
physics kernels, or compiles them where numba's cache has none:
:mod:`crane_envs.physics.jit`), and the table is followed by that run's
time.

The accuracy figures come from a free swing of each model at its default
physics step, measured against closed forms that do not use the simulation:

* frequency error: the period from the zero crossings of a small free swing
  (1 deg; for the benchmark models a 1 mm deflection) against the exact
  period, :math:`4\sqrt{l/g}\,K(\sin(\theta_0/2))` with :math:`K` the complete
  elliptic integral (:math:`\approx 2\pi\sqrt{l/g}`) for the pendulums, and
  :math:`2\pi/\omega` with :math:`\omega = \sqrt{k/\mu}` for the spring models;
* energy drift: the relative change of the swing energy over 20 s of a free
  swing from 10 deg (spring models: from 1 cm), the energy evaluated with the
  exact closed form of each model (:math:`m g l (1 - \cos\theta) + \tfrac12 m
  l^2 \dot\theta^2`; :math:`\tfrac12 k q^2 + \tfrac12 \mu \dot q^2`) from
  the simulated state, against its initial value :math:`m g l (1 - \cos\theta_0)`
  (:math:`\tfrac12 k q_0^2`).

Peak memory is ``tracemalloc``'s peak of Python allocations while building
and stepping each env's largest vector env (or its single env) for 100
steps, and the process's peak resident size at the end.
"""

from __future__ import annotations

import argparse
import math
import resource
import statistics
import sys
import time
import tracemalloc
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from crane_envs.bench.machine import machine_caption

__all__ = ["accuracy", "main", "steps_per_second", "vector_steps_per_second"]

ENVS = {
    "crane_envs/PlanarCrane-v0": "10 substeps of 2 ms per 20 ms step",
    "crane_envs/TowerCrane-v0": "1 substep of 20 ms per 20 ms step",
    "crane_envs/TwoMassSpringDamper-v0": "10 substeps of 1 ms per 10 ms step",
    "crane_envs/BeamSpringMass-v0": "10 substeps of 1 ms per 10 ms step",
}
SIZES = (8, 64, 256)
GUSTS: dict[str, Any] = {
    "wind_speed": 2.8,
    "turbulence": "kaimal",
    "turbulence_intensity": 0.2,
    "turbulence_length_scale": 6.8,
}
"""The wind of the benchmark's gusty rows: the ``wind`` scenario set's strongest."""
WINDY = ("crane_envs/PlanarCrane-v0", "crane_envs/TowerCrane-v0")
"""The envs with wind, timed calm and gusty."""


def steps_per_second(env_id: str, n_steps: int, seed: int = 0, **kwargs: Any) -> float:
    """Env steps per second of ``env_id`` (single env) over ``n_steps`` random-action steps."""
    env = gym.make(env_id, **kwargs)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(n_steps)]
    step = env.step
    reset = env.reset
    t0 = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = step(a)
        if terminated or truncated:
            reset()
    elapsed = time.perf_counter() - t0
    env.close()
    return n_steps / elapsed


def has_vector_env(env_id: str) -> bool:
    """Whether ``env_id`` registers a native vector env (``vector_entry_point``)."""
    return gym.spec(env_id).vector_entry_point is not None


def vector_steps_per_second(
    env_id: str, num_envs: int, n_steps: int, seed: int = 0, **kwargs: Any
) -> float:
    """Env steps per second (``num_envs`` per call) of the native vector env of ``env_id``.

    Over ``n_steps`` env steps, and at least one whole episode and the
    autoreset after it (as the single-env timing, whose ``n_steps`` span
    several episodes and their resets).
    """
    env = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point", **kwargs)
    env.reset(seed=seed)
    env.action_space.seed(seed)
    unwrapped: Any = env.unwrapped
    episode = math.ceil(unwrapped.episode_duration / unwrapped.control_dt - 1e-9)
    calls = max(episode + 1, n_steps // num_envs)
    actions = [env.action_space.sample() for _ in range(calls)]
    step = env.step
    t0 = time.perf_counter()
    for a in actions:
        step(a)  # autoreset: ended episodes restart on the next call
    elapsed = time.perf_counter() - t0
    env.close()
    return calls * num_envs / elapsed


# ----------------------------------------------------------------- accuracy
def _period(t: np.ndarray, x: np.ndarray) -> float:
    """Mean period from upward zero crossings, linearly interpolated (s)."""
    i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tc = t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])
    return float(np.mean(np.diff(tc)))


def _pendulum_period(length: float, amplitude: float, g: float) -> float:
    """Exact period of a pendulum swinging ``amplitude`` rad: 4 sqrt(l/g) K(sin(A/2))."""
    from scipy.special import ellipk

    return float(4.0 * math.sqrt(length / g) * ellipk(math.sin(0.5 * amplitude) ** 2))


def _planar_swing(theta0: float, duration: float) -> tuple[float, float]:
    """Frequency error and energy drift of the planar crane's default model."""
    from crane_envs.physics.planar import PlanarCraneConfig, PlanarCraneModel

    cfg = PlanarCraneConfig()
    m = PlanarCraneModel(cfg, swing=(theta0, 0.0))
    n = round(duration / cfg.physics_dt)
    theta = np.empty(n + 1)
    rate = 0.0
    theta[0] = theta0
    for i in range(n):
        m.step(1)
        (theta[i + 1],), (rate,) = m.link_state()
    t = np.arange(n + 1) * cfg.physics_dt
    length, g, mass = cfg.cable_length, cfg.gravity, cfg.payload_mass
    period = _period(t, theta)
    err = period / _pendulum_period(length, theta0, g) - 1.0
    e0 = mass * g * length * (1.0 - math.cos(theta0))
    e1 = mass * (g * length * (1.0 - math.cos(theta[-1])) + 0.5 * (length * rate) ** 2)
    return err, e1 / e0 - 1.0


def _tower_swing(theta0: float, duration: float) -> tuple[float, float]:
    """Frequency error and energy drift of the tower crane's default model (tangential swing)."""
    from crane_envs.physics.tower import TowerCraneConfig, TowerCraneModel

    cfg = TowerCraneConfig()
    length, g, mass = cfg.cable_length, cfg.gravity, cfg.payload_mass
    m = TowerCraneModel(cfg, swing=(0.0, length * math.sin(theta0), 0.0, 0.0))
    n = round(duration / cfg.physics_dt)
    x = np.empty(n + 1)
    x[0] = length * math.sin(theta0)
    for i in range(n):
        m.step(1)
        x[i + 1] = m.relative_state()[1]
    t = np.arange(n + 1) * cfg.physics_dt
    err = _period(t, x) / _pendulum_period(length, theta0, g) - 1.0
    _dx, _dy, dz, vx, vy, vz = m.relative_state()
    e0 = mass * g * length * (1.0 - math.cos(theta0))
    e1 = mass * (g * (length + dz) + 0.5 * (vx * vx + vy * vy + vz * vz))
    return err, e1 / e0 - 1.0


def _free_deflection(
    model: Any, physics_dt: float, q0: float, duration: float
) -> tuple[np.ndarray, np.ndarray]:
    """Sample a spring model's deflection (m) at every physics step of a free vibration."""
    n = round(duration / physics_dt)
    q = np.empty(n + 1)
    q[0] = q0
    for i in range(n):
        model.step(1)
        q[i + 1] = model.deflection[0]
    return np.arange(n + 1) * physics_dt, q


def _two_mass_swing(q0: float, duration: float) -> tuple[float, float]:
    """Frequency error and energy drift of the two-mass-spring model (no damping)."""
    from crane_envs.physics.two_mass import TwoMassConfig, TwoMassModel

    cfg = TwoMassConfig()
    m = TwoMassModel(cfg, 0.0, (q0, 0.0))
    t, q = _free_deflection(m, cfg.physics_dt, q0, duration)
    mu = cfg.mass1 * cfg.mass2 / (cfg.mass1 + cfg.mass2)
    omega = math.sqrt(cfg.stiffness / mu)
    err = _period(t, q) * omega / (2.0 * math.pi) - 1.0
    qe, qd = m.deflection
    e1 = 0.5 * cfg.stiffness * qe * qe + 0.5 * mu * qd * qd
    return err, e1 / (0.5 * cfg.stiffness * q0 * q0) - 1.0


def _beam_swing(q0: float, duration: float) -> tuple[float, float]:
    """Frequency error and energy drift of the beam-spring-mass model (beam still)."""
    from crane_envs.physics.beam import BeamSpringMassConfig, BeamSpringMassModel

    cfg = BeamSpringMassConfig()
    m = BeamSpringMassModel(cfg, 0.0, (q0, 0.0))
    t, q = _free_deflection(m, cfg.physics_dt, q0, duration)
    omega = math.sqrt(cfg.stiffness / cfg.mass)
    err = _period(t, q) * omega / (2.0 * math.pi) - 1.0
    qe, qd = m.deflection
    e1 = 0.5 * cfg.stiffness * qe * qe + 0.5 * cfg.mass * qd * qd
    return err, e1 / (0.5 * cfg.stiffness * q0 * q0) - 1.0


_ACCURACY: dict[str, tuple[Callable[[float, float], tuple[float, float]], float, float]] = {
    "crane_envs/PlanarCrane-v0": (_planar_swing, math.radians(1.0), math.radians(10.0)),
    "crane_envs/TowerCrane-v0": (_tower_swing, math.radians(1.0), math.radians(10.0)),
    "crane_envs/TwoMassSpringDamper-v0": (_two_mass_swing, 1e-3, 1e-2),
    "crane_envs/BeamSpringMass-v0": (_beam_swing, 1e-3, 1e-2),
}


def accuracy(env_id: str, duration: float = 20.0) -> tuple[float, float]:
    """Return ``(frequency error, energy drift)`` of ``env_id``'s model at its default dt.

    Both are relative (fractions): the small free swing's period against the
    exact period, and the change of the swing energy over ``duration``
    seconds of a free swing (see the module notes).
    """
    run, small, large = _ACCURACY[env_id]
    freq_err, _ = run(small, duration)
    _, drift = run(large, duration)
    # a longer period is a lower frequency
    return -freq_err / (1.0 + freq_err), drift


def peak_memory(env_id: str, num_envs: int | None) -> float:
    """Peak Python allocation (MiB, ``tracemalloc``) building and stepping an env 100 steps."""
    tracemalloc.start()
    try:
        if num_envs is None:
            env: Any = gym.make(env_id)
        else:
            env = gym.make_vec(env_id, num_envs=num_envs, vectorization_mode="vector_entry_point")
        env.reset(seed=0)
        env.action_space.seed(0)
        for _ in range(100):
            out = env.step(env.action_space.sample())
            if num_envs is None and (out[2] or out[3]):
                env.reset()
        env.close()
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return peak / 2**20


def _fmt(x: float) -> str:
    return f"{x:,.0f}".replace(",", " ")


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; prints the markdown table."""
    import crane_envs  # noqa: F401  (registers the ids)

    parser = argparse.ArgumentParser(
        prog="python -m crane_envs.bench", description=__doc__.splitlines()[0]
    )
    parser.add_argument("--steps", type=int, default=20000, help="env steps per timing")
    parser.add_argument("--rounds", type=int, default=5, help="alternating timing rounds")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--envs", nargs="*", default=list(ENVS), metavar="ID", help="env ids (default: all)"
    )
    parser.add_argument(
        "--sizes", nargs="*", type=int, default=list(SIZES), help="vector env sizes"
    )
    parser.add_argument("--no-accuracy", action="store_true", help="skip the accuracy figures")
    parser.add_argument(
        "--no-wind", action="store_true", help="skip the cranes' gusty rows (wind's cost)"
    )
    args = parser.parse_args(argv)
    return _run(args)


def _run(args: argparse.Namespace) -> int:
    """Run the benchmark of the parsed command line; print the tables."""
    started = time.perf_counter()
    envs = list(args.envs)
    # the vector columns only where an env registers a native vector env
    sizes = list(args.sizes) if any(has_vector_env(e) for e in envs) else []
    columns = ["single", *(f"N={n}" for n in sizes)]
    # (row label, env id, kwargs): every env calm, the cranes in gusts too
    cases: list[tuple[str, str, dict[str, Any]]] = []
    for env_id in envs:
        cases.append((env_id.split("/")[-1], env_id, {}))
        if env_id in WINDY and not args.no_wind:
            cases.append((f"{env_id.split('/')[-1]} (gusts)", env_id, GUSTS))
    rates: dict[tuple[str, str], list[float]] = {}
    ratios: dict[tuple[str, str], list[float]] = {}
    cart: list[float] = []
    warmups: list[str] = []
    for env_id in envs:  # untimed: the first run loads (or compiles) the physics kernels
        t0 = time.perf_counter()
        steps_per_second(env_id, 100, args.seed)
        if has_vector_env(env_id) and sizes:
            vector_steps_per_second(env_id, 2, 0, args.seed)
        warmups.append(f"{env_id.split('/')[-1]} {time.perf_counter() - t0:.1f} s")
    for r in range(args.rounds):
        seed = args.seed + r
        p = steps_per_second("CartPole-v1", args.steps, seed)
        cart.append(p)
        for label, env_id, kwargs in cases:
            runs: list[tuple[str, float]] = [
                ("single", steps_per_second(env_id, args.steps, seed, **kwargs))
            ]
            if has_vector_env(env_id):
                for n in sizes:
                    rate = vector_steps_per_second(env_id, n, args.steps, seed, **kwargs)
                    runs.append((f"N={n}", rate))
            for col, rate in runs:
                rates.setdefault((label, col), []).append(rate)
                ratios.setdefault((label, col), []).append(rate / p)
    cart_rate = statistics.median(cart)
    lines = [
        f"CartPole-v1 (single env): {_fmt(cart_rate)} steps/s (median of {args.rounds} rounds)",
        "",
        "Env steps per second, and in brackets the ratio to CartPole-v1 in the same round "
        "(median over the rounds)" + ("; N: native vector env of N cranes." if sizes else "."),
        "",
        "| env | " + " | ".join(columns) + " | peak Python memory (MiB) |",
        "|---|" + "---|" * (len(columns) + 1),
    ]
    costs: list[str] = []
    for label, env_id, kwargs in cases:
        cells = []
        for col in columns:
            if (label, col) in rates:
                rate = statistics.median(rates[(label, col)])
                ratio = statistics.median(ratios[(label, col)])
                cells.append(f"{_fmt(rate)} ({ratio:.2f}x)")
            else:
                cells.append("-")
        vec = has_vector_env(env_id)
        if kwargs:
            mem_cell = "-"
            calm = env_id.split("/")[-1]
            # the wind's cost: the gusty rate against the calm one, round by round
            for col in columns:
                if (label, col) in rates:
                    pairs = zip(rates[(label, col)], rates[(calm, col)], strict=True)
                    cost = statistics.median(1.0 - g / c for g, c in pairs)
                    costs.append(f"{calm} {col} {100 * cost:+.0f} %")
        else:
            mem = peak_memory(env_id, max(sizes) if vec and sizes else None)
            mem_cell = f"{mem:.2f} ({f'{max(sizes)} cranes' if vec and sizes else 'single'})"
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {mem_cell} |")
    if costs:
        lines += [
            "",
            "Gusts: a Kaimal wind of 2.8 m/s mean, intensity 0.2, length scale 6.8 m "
            "(drawn at every reset). The wind's cost in steps/s against calm air (median over "
            "the rounds of 1 - gusty/calm): " + ", ".join(costs) + ".",
        ]
    if warmups:
        lines += [
            "",
            "Untimed warm-up before the rounds (100 steps of each env and an episode of its "
            "vector env, N = 2: the first run of a process loads the compiled physics "
            "kernels, or compiles them where numba's cache has none): " + ", ".join(warmups) + ".",
        ]
    if not args.no_accuracy:
        lines += [
            "",
            "Physics accuracy at the default physics step (free swing; closed-form references):",
            "",
            "| env | physics step | frequency error | energy drift over 20 s |",
            "|---|---|---|---|",
        ]
        for env_id in envs:
            if env_id not in _ACCURACY:
                continue
            err, drift = accuracy(env_id)
            lines.append(
                f"| {env_id.split('/')[-1]} | {ENVS.get(env_id, '')} | {100 * err:+.4f} % "
                f"| {100 * drift:+.4f} % |"
            )
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    lines += [
        "",
        f"Process peak resident memory {rss:.0f} MiB; run time "
        f"{time.perf_counter() - started:.0f} s.",
        "",
        machine_caption(),
    ]
    print("\n".join(lines))
    sys.stdout.flush()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
