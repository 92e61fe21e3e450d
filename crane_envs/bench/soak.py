"""Soak test: many steps of every env with random and extreme actions.

``python -m crane_envs.bench.soak --steps 1000000`` steps each registered env (and
the domain-randomization wrapper) through ``gymnasium.make``, and the planar
and tower cranes' native vector envs (``gymnasium.make_vec``, N = 8), with a mix of
actions: uniform in the box, bang-bang, far outside the box (up to 1e300),
and, about one step in a hundred, a non-finite action that must be refused
with ``ValueError``. It checks every observation, reward and info value for
non-finite numbers and measures the memory growth after a warm-up, at
episode boundaries: the process's resident set size (RSS) and, with
``--tracemalloc``, the Python heap. It prints a markdown table and exits with
status 1 if a value is non-finite, a bad action is accepted or the growth
exceeds ``--limit-mib`` (10 MiB by default).
"""

from __future__ import annotations

import argparse
import gc
import math
import os
import time
import tracemalloc
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

import crane_envs  # noqa: F401  (registers the ids)
from crane_envs.bench.machine import machine_caption
from crane_envs.wrappers import DomainRandomization

__all__ = ["ENVS", "SoakResult", "main", "rss_bytes", "soak"]

VECTOR_N = 8
"""Cranes of each soaked native vector env."""


def _native(env_id: str) -> gym.vector.VectorEnv:
    return gym.make_vec(env_id, num_envs=VECTOR_N, vectorization_mode="vector_entry_point")


ENVS: Mapping[str, Callable[[], gym.Env | gym.vector.VectorEnv]] = {
    "PlanarCrane-v0": lambda: gym.make("crane_envs/PlanarCrane-v0"),
    "TowerCrane-v0": lambda: gym.make("crane_envs/TowerCrane-v0"),
    "TwoMassSpringDamper-v0": lambda: gym.make("crane_envs/TwoMassSpringDamper-v0"),
    "BeamSpringMass-v0": lambda: gym.make("crane_envs/BeamSpringMass-v0"),
    "DomainRandomization(PlanarCrane-v0)": lambda: DomainRandomization(
        "crane_envs/PlanarCrane-v0", {"frequency_error": (-0.2, 0.2), "payload_mass": (0.5, 2.0)}
    ),
    f"PlanarCrane-v0 (vector, N={VECTOR_N})": lambda: _native("crane_envs/PlanarCrane-v0"),
    f"TowerCrane-v0 (vector, N={VECTOR_N})": lambda: _native("crane_envs/TowerCrane-v0"),
}
"""The soaked envs by the name the table shows, each built as users build it."""

_EXTREME = np.array([-1e300, -3.0e38, -1e9, -7.5, 7.5, 1e9, 3.0e38, 1e300])
_NON_FINITE = np.array([np.nan, np.inf, -np.inf])
_CHUNK = 4096


@dataclass(frozen=True)
class SoakResult:
    """What one env's soak measured.

    Attributes
    ----------
    env : str
        Name of the env (a key of :data:`ENVS`).
    steps : int
        Steps taken (accepted actions), warm-up included.
    seconds : float
        Wall time of the steps (s).
    episodes : int
        Episodes completed.
    rss_growth : int
        Growth of the resident set size between the end of the warm-up and
        the end (bytes; may be negative).
    traced_growth : int or None
        Growth of the Python heap over the same span (bytes), with tracing on.
    non_finite : int
        Steps whose observation, reward or info held a NaN or an infinity.
    rejected : int
        Non-finite actions refused with ``ValueError``.
    accepted_bad : int
        Non-finite actions that were *not* refused (must be 0).
    """

    env: str
    steps: int
    seconds: float
    episodes: int
    rss_growth: int
    traced_growth: int | None
    non_finite: int
    rejected: int
    accepted_bad: int

    @property
    def steps_per_second(self) -> float:
        """Steps per second of wall time."""
        return self.steps / self.seconds if self.seconds > 0 else math.inf

    def passed(self, limit_bytes: int) -> bool:
        """Whether no value was non-finite, every bad action was refused and growth <= limit."""
        growth = max(self.rss_growth, self.traced_growth or 0)
        return self.non_finite == 0 and self.accepted_bad == 0 and growth <= limit_bytes


def rss_bytes() -> int:
    """Return the resident set size of this process (bytes; Linux ``/proc``, else peak RSS)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError):  # pragma: no cover - not Linux
        import resource

        return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss) * 1024


def _finite(value: Any) -> bool:
    """Whether every number in an info value (nested dicts, sequences, arrays) is finite."""
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, Mapping):
        return all(_finite(v) for v in value.values())
    if isinstance(value, np.ndarray):
        return value.dtype.kind not in "fc" or bool(np.all(np.isfinite(value)))
    if isinstance(value, (list, tuple)):
        return all(_finite(v) for v in value)
    if isinstance(value, np.floating):
        return math.isfinite(float(value))
    return True


class _Memory:
    """The soak's memory baseline (after the warm-up, at an episode boundary) and growth."""

    def __init__(self, trace: bool) -> None:
        self.trace = trace
        self.taken = False
        self._rss0 = self._traced0 = 0

    def at_boundary(self, done: int, warmup: int, steps: int) -> bool:
        """At an episode boundary: take the baseline once past ``warmup``; whether to stop."""
        if self.taken:
            return done >= steps
        if done >= warmup:
            gc.collect()
            if self.trace:
                tracemalloc.start()
                self._traced0 = tracemalloc.get_traced_memory()[0]
            self._rss0 = rss_bytes()
            self.taken = True
        return False

    def growth(self) -> tuple[int, int | None]:
        """Return the growth of the RSS and (traced) of the Python heap since the baseline."""
        gc.collect()
        traced: int | None = None
        if self.trace:
            traced = tracemalloc.get_traced_memory()[0] - self._traced0
            tracemalloc.stop()
        return rss_bytes() - self._rss0, traced


def _actions(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Draw a chunk of actions (rows) and a mask of the rows made non-finite."""
    kind = rng.random(_CHUNK)
    a = rng.uniform(-1.0, 1.0, (_CHUNK, n))
    bang = (kind >= 0.4) & (kind < 0.6)
    a[bang] = rng.choice([-1.0, 1.0], (int(bang.sum()), n))
    extreme = (kind >= 0.6) & (kind < 0.85)
    a[extreme] = rng.choice(_EXTREME, (int(extreme.sum()), n))
    outside = (kind >= 0.85) & (kind < 0.99)
    a[outside] *= rng.uniform(1.0, 50.0, (int(outside.sum()), 1))
    bad = kind >= 0.99
    cols = rng.integers(0, n, int(bad.sum()))
    a[np.nonzero(bad)[0], cols] = rng.choice(_NON_FINITE, int(bad.sum()))
    return a, bad


def soak(
    name: str,
    steps: int,
    *,
    seed: int = 0,
    warmup: int | None = None,
    trace: bool = False,
    make: Callable[[], gym.Env | gym.vector.VectorEnv] | None = None,
) -> SoakResult:
    """Step one env ``steps`` times with random and extreme actions and measure it.

    A native vector env (the ``(vector, N=...)`` entries) takes its N
    actions per call from the same mix, its steps counted per stepped env;
    a non-finite action of an env being stepped must make the call raise
    ``ValueError`` and change nothing (one refused action per such call; an
    env being reset ignores its action, as the vector API has it).

    Parameters
    ----------
    name : str
        A key of :data:`ENVS` (the table's name), or any label with ``make``.
    steps : int
        Number of accepted steps, >= 1; the last episode is run to its end so
        that memory is measured at an episode boundary.
    seed : int, optional
        Seed of the env and of the actions.
    warmup : int, optional
        Steps before the memory baseline (default: a tenth, at most 20 000).
    trace : bool, optional
        Also measure the Python heap with :mod:`tracemalloc` (several times
        slower).
    make : callable, optional
        Builds the env (default ``ENVS[name]``).

    Returns
    -------
    SoakResult
    """
    if isinstance(steps, bool) or not isinstance(steps, int) or steps < 1:
        raise ValueError(f"steps must be an integer >= 1, got {steps!r}")
    build = ENVS[name] if make is None else make
    n_warm = min(steps // 10, 20_000) if warmup is None else int(warmup)
    env: Any = build()  # a gymnasium Env, or a VectorEnv
    rng = np.random.default_rng(seed)
    vector = isinstance(env, gym.vector.VectorEnv)
    n = env.num_envs if vector else 1  # actions per call
    shape = (env.single_action_space if vector else env.action_space).shape
    assert shape is not None, "the crane envs have Box action spaces"
    n_act = math.prod(shape)
    env.reset(seed=seed)
    done_steps = episodes = non_finite = rejected = accepted_bad = 0
    memory = _Memory(trace)
    resetting = np.zeros(n, dtype=bool)  # a vector env's envs that ignore their action
    chunk, bad = _actions(rng, n_act)
    row = 0
    t0 = time.perf_counter()
    while True:
        if row + n > _CHUNK:
            chunk, bad = _actions(rng, n_act)
            row = 0
        if vector:
            action = chunk[row : row + n].reshape((n, *shape))  # float64: 1e300 stays finite
            is_bad = bool((bad[row : row + n] & ~resetting).any())
        else:
            action = chunk[row]
            is_bad = bool(bad[row])
        row += n
        if is_bad:
            try:
                env.step(action)
            except ValueError:
                rejected += 1
            else:
                accepted_bad += 1
            continue
        obs, reward, terminated, truncated, info = env.step(action)
        if vector:
            done_steps += n - int(np.count_nonzero(resetting))
            finite = bool(np.all(np.isfinite(reward)))
            resetting = terminated | truncated  # (reset by the env's next step)
            ended = int(np.count_nonzero(resetting))
        else:
            done_steps += 1
            finite = math.isfinite(reward)
            ended = int(terminated or truncated)
            if ended:
                env.reset()
        if not (finite and np.all(np.isfinite(obs)) and _finite(info)):
            non_finite += 1
        if ended:
            episodes += ended
            if memory.at_boundary(done_steps, n_warm, steps):
                break
    seconds = time.perf_counter() - t0
    growth, traced = memory.growth()
    env.close()
    return SoakResult(
        name, done_steps, seconds, episodes, growth, traced, non_finite, rejected, accepted_bad
    )


def format_table(results: Sequence[SoakResult]) -> str:
    """Return the results as a markdown table (memory in MiB)."""
    mib = 1024.0 * 1024.0
    traced = any(r.traced_growth is not None for r in results)
    head = "| env | steps | steps/s | RSS growth (MiB) |"
    head += " heap growth (MiB) |" if traced else ""
    head += " non-finite values | bad actions refused | bad actions accepted | episodes |"
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in results:
        cells = [r.env, f"{r.steps:,}", f"{r.steps_per_second:,.0f}", f"{r.rss_growth / mib:.2f}"]
        if traced:
            cells.append("-" if r.traced_growth is None else f"{r.traced_growth / mib:.3f}")
        cells += [str(r.non_finite), f"{r.rejected:,}", str(r.accepted_bad), f"{r.episodes:,}"]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the soak from the command line; return the exit status (0: every env passed)."""
    parser = argparse.ArgumentParser(prog="python -m crane_envs.bench.soak", description=__doc__)
    parser.add_argument("--steps", type=int, default=1_000_000, help="steps per env")
    parser.add_argument("--env", action="append", choices=sorted(ENVS), help="env (repeatable)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--tracemalloc", action="store_true", help="also trace the Python heap")
    parser.add_argument("--limit-mib", type=float, default=10.0, help="allowed memory growth")
    args = parser.parse_args(argv)
    limit = int(args.limit_mib * 1024 * 1024)
    results = []
    t0 = time.perf_counter()
    for name in args.env or list(ENVS):
        results.append(soak(name, args.steps, seed=args.seed, trace=args.tracemalloc))
        print(f"{name}: done", flush=True)
    print()
    print(format_table(results))
    failed = [r.env for r in results if not r.passed(limit)]
    elapsed = time.perf_counter() - t0
    print(f"\n{len(results)} envs, {elapsed:.0f} s; growth limit {args.limit_mib} MiB")
    print(machine_caption())
    if failed:
        print(f"FAILED: {', '.join(failed)}")
        return 1
    print("all passed")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
