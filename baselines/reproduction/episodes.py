"""The reproduction's envs and moves, and recorded episodes of them.

Every time response of the reproduction is an episode of a registered env
(:func:`baselines.evaluation.make_env`) run by :func:`run_episode`, which
samples the states after the reset and after every control step and records
the commands held over each step (an :class:`EpisodeTrace`). The moves of
the paper's experiments are the constants below.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "BEAM_DISTANCE",
    "BEAM_ID",
    "FREQUENCY_ERROR",
    "PAPER_TOWER_HZ",
    "TOWER_DISTANCE",
    "TWO_MASS_DISTANCE",
    "TWO_MASS_ID",
    "EpisodeTrace",
    "Recorder",
    "Runs",
    "damped_period",
    "run_episode",
]

TWO_MASS_ID = "crane_envs/TwoMassSpringDamper-v0"
"""The two-mass-spring-damper of the paper's Fig. 6."""

BEAM_ID = "crane_envs/BeamSpringMass-v0"
"""The beam-spring-mass model of the paper's Fig. 8."""

TWO_MASS_DISTANCE = 0.75
"""Move of the two-mass model (m): +2 N for 0.5 s, a 1 s coast, -2 N for 0.5 s.

Each bang lasts half the 1 s period and the bangs start 1.5 periods apart,
so the unshaped command excites the mode as much as a bang-coast-bang of
that force can."""

BEAM_DISTANCE = 0.25
"""Move of the beam's base (m): a 0.5 s velocity pulse at 0.5 m/s, half a period."""

TOWER_DISTANCE = 1.0
"""Base travel of the tower crane (m), along +y with the jib along +x."""

FREQUENCY_ERROR = -0.2
"""Frequency error of Fig. 15: the plant's stiffness is (1 - 0.2)^2 of the nominal."""

PAPER_TOWER_HZ = 0.22
"""The paper's "approximately 0.22 Hz" for l = 1.245 m, r = 0.8 m (Sec. IV-C)."""

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class EpisodeTrace:
    """One episode of an env: sampled states, held commands and the metrics.

    Attributes
    ----------
    time : ndarray, shape (n + 1,)
        Sample times (s): the reset, then the end of each control step.
    signals : dict of str to ndarray, shape (n + 1,)
        States sampled at ``time`` (SI units: m, rad).
    commands : dict of str to ndarray, shape (n,)
        Commands applied over ``[time[k], time[k + 1])`` (N, m/s, rad/s).
    references : ndarray, shape (n, k)
        The env's raw reference of every input over each step.
    metrics : dict
        The env's ``info["episode_metrics"]`` (m or rad, s).
    dt : float
        Control step (s).
    """

    time: FloatArray
    signals: dict[str, FloatArray]
    commands: dict[str, FloatArray]
    references: FloatArray
    metrics: dict[str, Any]
    dt: float

    @property
    def step_times(self) -> FloatArray:
        """Start time of each control step (s), for the held commands."""
        return self.time[:-1]


def run_episode(
    env: Any,
    policy: Any,
    *,
    options: Mapping[str, Any],
    sample: Callable[[Any], Mapping[str, float]],
    command: Callable[[Any], Mapping[str, float]],
    seed: int = 0,
) -> EpisodeTrace:
    """Run one episode of ``policy`` (SB3 ``predict`` API) and record it.

    Parameters
    ----------
    env : gymnasium.Env
        The env; ``sample`` and ``command`` read its unwrapped env.
    policy : object with ``predict``
        Called once per step, in order; its ``reset()`` is called first.
    options : mapping
        Reset options (the move).
    sample : callable
        ``sample(unwrapped_env) -> {name: value}``, read after the reset and
        after every step.
    command : callable
        ``command(unwrapped_env) -> {name: value}``, read after every step:
        the commands applied over that step.
    seed : int
        Reset seed.

    Returns
    -------
    EpisodeTrace
    """
    u = env.unwrapped
    policy.reset()
    obs, _ = env.reset(seed=seed, options=dict(options))
    times = [0.0]
    states = [dict(sample(u))]
    held: list[dict[str, float]] = []
    refs: list[FloatArray] = []
    start = np.ones(1, dtype=bool)
    while True:
        refs.append(np.asarray(u.raw_reference(), dtype=float))
        action, _ = policy.predict(obs, None, start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, _, terminated, truncated, info = env.step(action)
        times.append(float(u.time))
        states.append(dict(sample(u)))
        held.append(dict(command(u)))
        if terminated or truncated:
            break
    if info.get("termination_reason") is not None:
        raise RuntimeError(
            f"episode ended early ({info['termination_reason']}) at {u.time:.2f} s; "
            "the reproduction's moves must stay within the model's limits"
        )
    return EpisodeTrace(
        np.asarray(times),
        {k: np.array([s[k] for s in states]) for k in states[0]},
        {k: np.array([c[k] for c in held]) for k in held[0]},
        np.asarray(refs),
        dict(info["episode_metrics"]),
        float(u.control_dt),
    )


@dataclass(frozen=True)
class Recorder:
    """How a model's episodes are recorded: the move, and what is read of the env.

    Calling it runs and records one episode (:func:`run_episode`).

    Attributes
    ----------
    options : mapping
        Reset options (the move).
    sample : callable
        ``sample(unwrapped_env) -> {name: value}``, the states (m, rad).
    command : callable
        ``command(unwrapped_env) -> {name: value}``, the commands held over
        each step (N, m/s, rad/s).
    """

    options: Mapping[str, Any]
    sample: Callable[[Any], Mapping[str, float]]
    command: Callable[[Any], Mapping[str, float]]

    def __call__(self, env: Any, policy: Any, seed: int = 0) -> EpisodeTrace:
        """Run one episode of ``policy`` on ``env`` and record it."""
        return run_episode(
            env, policy, options=self.options, sample=self.sample, command=self.command, seed=seed
        )


@dataclass(frozen=True)
class Runs:
    """The recorded episodes of one part of the reproduction, by key.

    Attributes
    ----------
    traces : dict of str to EpisodeTrace
        The episodes (keys ``"<figure or drive>.<policy>"``).
    """

    traces: dict[str, EpisodeTrace]

    def residual(self, key: str) -> float:
        """Residual vibration of the episode ``key`` (m or rad, its env's ``residual_swing``)."""
        return float(self.traces[key].metrics["residual_swing"])


def damped_period(model: Any) -> float:
    """Damped period (s) of a modal model's first mode."""
    return 2.0 * math.pi / float(model.damped_frequencies[0])
