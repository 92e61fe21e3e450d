"""Rollouts: policies run on scenarios, one episode at a time.

:func:`rollout` runs one episode of a ``predict`` policy to its end and
returns its metrics (and, if asked, its trace); :func:`run_jobs` turns a
list of (policy, scenario) jobs into the rows of the tidy table, building
each policy once on its nominal env (a shaper is always designed from the
nominal model) and running it unchanged on each plant; :func:`record_traces`
records one traced episode per policy (for the plots).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from baselines.evaluation.registry import PolicySpec
from baselines.evaluation.scenarios import Scenario, freeze, make_env

__all__ = ["PredictPolicy", "Rollout", "jobs", "record_traces", "rollout", "run_jobs"]


class PredictPolicy(Protocol):
    """Anything with stable-baselines3's ``predict`` (shaped-command policies, SB3 models)."""

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[Any, Any]:
        """Return ``(action, state)`` for an observation."""
        ...


@dataclass(frozen=True)
class Rollout:
    """One episode: its metrics and, if recorded, its trace.

    Attributes
    ----------
    metrics : dict
        The env's ``info["episode_metrics"]`` (rad, s, m; see
        :mod:`crane_envs.metrics`).
    steps : int
        Control steps taken.
    episode_return : float
        Sum of the rewards (depends on the env's reward weights; not a metric).
    initial_swing_amplitude : float
        Swing amplitude at reset (rad).
    time : ndarray, shape (n,) or None
        Time after each control step (s).
    swing_amplitude : ndarray, shape (n,) or None
        ``info["swing_amplitude"]`` after each step (rad).
    mode_swings : dict of str to ndarray
        Per-mode amplitudes ``info["swing_<mode>"]`` for the env's
        ``mode_names`` where the info has them (the tower's ``radial`` and
        ``tangential``), rad.
    actions : ndarray, shape (n, n_act) or None
        The actions taken.
    """

    metrics: dict[str, Any]
    steps: int
    episode_return: float
    initial_swing_amplitude: float
    time: NDArray[np.float64] | None = None
    swing_amplitude: NDArray[np.float64] | None = None
    mode_swings: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    actions: NDArray[np.float64] | None = None


def rollout(
    env: Any,
    policy: PredictPolicy,
    seed: int,
    options: Mapping[str, Any] | None = None,
    record_trace: bool = False,
) -> Rollout:
    """Run one episode of ``policy`` in ``env`` to its end.

    Parameters
    ----------
    env : gymnasium.Env
        A crane env (its last step's info must hold ``episode_metrics``).
    policy : PredictPolicy
        Called as ``policy.predict(obs, None, episode_start, deterministic=True)``;
        its ``reset()``, if it has one, is called first.
    seed : int
        Reset seed.
    options : mapping, optional
        Reset options.
    record_trace : bool
        Keep the time, swing amplitudes and actions of every step.

    Returns
    -------
    Rollout
    """
    reset = getattr(policy, "reset", None)
    if callable(reset):
        reset()
    obs, info = env.reset(seed=int(seed), options=None if options is None else dict(options))
    initial = float(info.get("swing_amplitude", math.nan))
    modes = tuple(getattr(env.unwrapped, "mode_names", ()))
    times: list[float] = []
    amps: list[float] = []
    per_mode: dict[str, list[float]] = {m: [] for m in modes}
    actions: list[Any] = []
    control_dt = float(getattr(env.unwrapped, "control_dt", 1.0))
    start = np.ones(1, dtype=bool)
    total = 0.0
    steps = 0
    while True:
        action, _ = policy.predict(obs, None, start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, reward, terminated, truncated, info = env.step(action)
        steps += 1
        total += float(reward)
        if record_trace:
            times.append(steps * control_dt)
            amps.append(float(info["swing_amplitude"]))
            for m in modes:
                key = f"swing_{m}"
                if key in info:
                    per_mode[m].append(float(info[key]))
            actions.append(np.asarray(action, dtype=float).ravel())
        if terminated or truncated:
            break
    if "episode_metrics" not in info:
        raise RuntimeError("the episode ended without info['episode_metrics']")
    metrics = dict(info["episode_metrics"])
    if not record_trace:
        return Rollout(metrics, steps, total, initial)
    return Rollout(
        metrics,
        steps,
        total,
        initial,
        np.asarray(times),
        np.asarray(amps),
        {m: np.asarray(v) for m, v in per_mode.items() if len(v) == steps},
        np.asarray(actions),
    )


def plant_env(scenario: Scenario, plant_kwargs: dict[str, Any]) -> Any:
    """Return the scenario's plant env: ``plant_kwargs``, seen through its sensors (if any)."""
    env = make_env(scenario.env_id, **plant_kwargs)
    sensor = scenario.sensor_kwargs()
    if sensor:
        from crane_envs.sensors import SensorNoise

        env = SensorNoise(env, **sensor)
    return env


def _lowest_frequency(env: Any) -> float:
    model = env.unwrapped.modal_model()
    return float(np.min(model.frequencies))


def jobs(
    policies: Sequence[PolicySpec], scenarios: Sequence[Scenario]
) -> Iterator[tuple[PolicySpec, Scenario]]:
    """Yield the (policy, scenario) pairs an evaluation runs, in table order.

    Policies x scenarios, keeping the scenarios each policy applies to
    (:meth:`PolicySpec.applies_to`: its env and its drives).
    """
    for spec in policies:
        for sc in scenarios:
            if spec.applies_to(sc.env_id, sc.drive):
                yield spec, sc


def run_jobs(
    jobs: Sequence[tuple[PolicySpec, Scenario]],
    on_done: Callable[[int], None] | None = None,
) -> list[dict[str, Any]]:
    """Run the jobs one after the other; return one row per job, in order.

    Each policy is built once per (env id, nominal configuration) on the
    nominal env and run unchanged on each scenario's plant env; plant envs
    are reused between episodes of the same configuration. This is the
    local backend of :func:`baselines.evaluation.runner.evaluate`, and the
    body of each task of the Ray backend.

    Parameters
    ----------
    jobs : sequence of (PolicySpec, Scenario)
        The episodes (:func:`jobs`).
    on_done : callable, optional
        Called with 1 after each episode (progress).

    Returns
    -------
    list of dict
        The identifiers, the plant parameters and the episode's metrics
        (columns of :class:`baselines.evaluation.table.EvaluationResult`).
    """
    built: dict[tuple[Any, ...], tuple[Any, float]] = {}
    envs: dict[tuple[Any, ...], Any] = {}
    rows: list[dict[str, Any]] = []
    try:
        for spec, sc in jobs:
            spec_kwargs = dict(spec.env_kwargs)
            nominal_kwargs = {**sc.nominal_env_kwargs(), **spec_kwargs}
            key = (id(spec), sc.env_id, freeze(nominal_kwargs))
            if key not in built:
                nominal_env = make_env(sc.env_id, **nominal_kwargs)
                try:
                    built[key] = (spec.build(nominal_env), _lowest_frequency(nominal_env))
                finally:
                    nominal_env.close()
            policy, model_frequency = built[key]
            plant_kwargs = {**nominal_kwargs, **dict(sc.plant)}
            env_key = (sc.env_id, freeze(plant_kwargs), sc.sensor)
            if env_key not in envs:
                envs[env_key] = plant_env(sc, plant_kwargs)
            env = envs[env_key]
            result = rollout(env, policy, sc.seed, sc.reset_options())
            u = env.unwrapped
            config = getattr(u, "config", None)
            row: dict[str, Any] = {
                "env_id": sc.env_id,
                "policy": spec.name,
                "drive": sc.drive,
                "scenario_set": sc.scenario_set,
                "scenario": sc.name,
                "seed": sc.seed,
                "actuated": " ".join(getattr(u, "actuated", ())),
                "frequency_error": sc.frequency_error,
                "cable_length": getattr(config, "cable_length", None),
                "payload_mass": getattr(config, "payload_mass", None),
                "damping_ratio": getattr(config, "damping_ratio", None),
                "initial_swing": sc.initial_swing,
                "wind_speed": getattr(getattr(u, "wind", None), "mean_speed", 0.0),
                "angle_noise": float(sc.sensor_kwargs().get("angle_noise", 0.0)),
                "model_frequency": model_frequency,
                "plant_frequency": _lowest_frequency(env),
                "reference_duration": float(getattr(u, "reference_duration", math.nan)),
                "steps": result.steps,
            }
            row.update(result.metrics)
            rows.append(row)
            if on_done is not None:
                on_done(1)
    finally:
        for env in envs.values():
            env.close()
    return rows


def record_traces(policies: Sequence[PolicySpec], scenario: Scenario) -> dict[str, Rollout]:
    """Run every policy that applies to ``scenario``'s env once, recording its trace.

    Each policy is built on the scenario's nominal env and run on its plant.
    """
    out: dict[str, Rollout] = {}
    for spec in policies:
        if not spec.applies_to(scenario.env_id, scenario.drive):
            continue
        nominal_kwargs = {**scenario.nominal_env_kwargs(), **dict(spec.env_kwargs)}
        nominal_env = make_env(scenario.env_id, **nominal_kwargs)
        try:
            policy = spec.build(nominal_env)
        finally:
            nominal_env.close()
        env = plant_env(scenario, {**nominal_kwargs, **dict(scenario.plant)})
        try:
            out[spec.name] = rollout(
                env, policy, scenario.seed, scenario.reset_options(), record_trace=True
            )
        finally:
            env.close()
    return out
