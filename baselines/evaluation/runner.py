"""The runner: :func:`evaluate` runs policies on scenarios, here or on Ray, into a table.

Each policy is built once per (env id, nominal configuration) on the
nominal env (a shaper is always designed from the nominal model) and run
unchanged on each scenario's plant:

.. code-block:: text

    nominal env = make(env_id, **scenario.env_kwargs, **spec.env_kwargs)
    plant env   = make(env_id, **scenario.env_kwargs, **spec.env_kwargs, **scenario.plant)

The ``local`` backend runs the episodes one after the other in this process
(:func:`baselines.evaluation.rollout.run_jobs`); the ``ray`` backend runs
chunks of them as Ray tasks (:mod:`baselines.evaluation.ray_backend`). Both
give the same table, row for row.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from typing import Any

from baselines.evaluation.registry import PolicySpec
from baselines.evaluation.rollout import jobs, run_jobs
from baselines.evaluation.scenarios import Scenario
from baselines.evaluation.table import EvaluationResult

__all__ = ["BACKENDS", "evaluate"]

BACKENDS = ("local", "ray")
"""Backends of :func:`evaluate`: this process, or Ray tasks (the ``ray`` extra)."""


class _Progress:
    """A tqdm bar on stderr if tqdm is importable, else a plain counter; or nothing."""

    def __init__(self, total: int, enabled: bool, desc: str = "evaluating") -> None:
        self.total, self.count, self.enabled = total, 0, enabled
        self._bar: Any = None
        self._last = -1
        if enabled:
            try:
                from tqdm import tqdm
            except ImportError:
                self._bar = None
            else:
                self._bar = tqdm(total=total, desc=desc, unit="episode", file=sys.stderr)

    def update(self, n: int = 1) -> None:
        self.count += n
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.update(n)
            return
        percent = 100 * self.count // max(self.total, 1)
        if percent != self._last:
            self._last = percent
            print(f"\r{self.count}/{self.total} episodes", end="", file=sys.stderr, flush=True)

    def close(self) -> None:
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.close()
        else:
            print(file=sys.stderr)


def evaluate(
    policies: Sequence[PolicySpec],
    scenarios: Sequence[Scenario],
    *,
    progress: bool = True,
    backend: str = "local",
    chunk_size: int | None = None,
) -> EvaluationResult:
    """Run every policy on every scenario of its env; return the tidy table.

    Each policy is built once per (env id, nominal configuration) on the
    nominal env and evaluated unchanged on each scenario's plant env. The
    same call gives identical rows (the envs and the policies are
    deterministic, and each episode's move depends on its seed alone).

    Parameters
    ----------
    policies : sequence of PolicySpec
        Names must be unique per env.
    scenarios : sequence of Scenario
        Episodes to run.
    progress : bool
        Show a progress bar on stderr (tqdm if importable, else a counter).
    backend : {"local", "ray"}
        ``"local"`` runs the episodes one after the other in this process;
        ``"ray"`` runs them as Ray tasks
        (:func:`baselines.evaluation.ray_backend.ray_rows`: the running Ray
        session, else a local Ray started for the call; the ``ray`` extra),
        with the same table, rows in the same order. The specs' ``build``
        callables must pickle for ``"ray"``.
    chunk_size : int, optional
        With ``"ray"``: consecutive episodes per Ray task (default: about
        four tasks per CPU of the cluster); the table does not depend on it.

    Returns
    -------
    EvaluationResult
        Rows in the order policies x scenarios (scenarios of other envs skipped).
    """
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; allowed: {list(BACKENDS)}")
    envs_ids = list(dict.fromkeys(sc.env_id for sc in scenarios))
    descriptions: dict[str, dict[str, str]] = {}
    for env_id in envs_ids:
        names = [p.name for p in policies if p.applies_to(env_id)]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"policy names must be unique per env; {env_id} has {dup} twice")
        descriptions[env_id] = {p.name: p.description for p in policies if p.applies_to(env_id)}
    grid = list(jobs(policies, scenarios))
    bar = _Progress(len(grid), progress)
    try:
        if backend == "ray":
            from baselines.evaluation.ray_backend import ray_rows

            rows = ray_rows(grid, chunk_size=chunk_size, on_done=bar.update)
        else:
            rows = run_jobs(grid, bar.update)
    finally:
        bar.close()
    return EvaluationResult(rows, descriptions=descriptions)
