"""The Ray backend of the evaluation (the ``ray`` extra), and Ray sessions.

Ray is optional: it is imported only inside these functions, and without it
they raise an ``ImportError`` naming the extra (``pip install
"crane-shaping[ray]"``). :func:`ray_session` connects to an existing cluster
(``address``) or starts a local Ray whose workers import the same
``crane_envs``, ``baselines`` and ``agents`` as the driver (their folder is
put on the workers' ``PYTHONPATH``), and shuts down what it started.
:func:`ray_rows` runs the episodes of an evaluation grid as Ray tasks, in
chunks of consecutive (policy, scenario) jobs, each chunk by
:func:`baselines.evaluation.rollout.run_jobs` as the local backend does, and
returns the rows in the order of the jobs, so that the table equals the
local backend's. :func:`baselines.evaluation.runner.evaluate` (``backend="ray"``)
is the way in; :func:`ray_session` and :func:`require_ray` also serve the
Ray Tune sweeps of ``agents.sweep``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from baselines.evaluation.registry import PolicySpec
from baselines.evaluation.rollout import run_jobs
from baselines.evaluation.scenarios import Scenario

__all__ = ["package_root", "ray_rows", "ray_session", "require_ray"]


def require_ray(what: str = "the ray backend") -> Any:
    """Import and return the ``ray`` module, or raise ``MissingExtraError`` naming the extra.

    Parameters
    ----------
    what : str
        What needs Ray, for the message.
    """
    from crane_envs.extras import require

    require("ray", what)
    import ray

    return ray


def package_root() -> Path:
    """Return the folder ``baselines`` is imported from (the repository, if editable)."""
    return Path(__file__).resolve().parents[2]


def _local_runtime_env() -> dict[str, Any]:
    paths = [str(package_root())]
    if os.environ.get("PYTHONPATH"):
        paths.append(os.environ["PYTHONPATH"])
    return {"env_vars": {"PYTHONPATH": os.pathsep.join(paths)}}


@contextmanager
def ray_session(address: str | None = None, num_cpus: int | None = None) -> Iterator[Any]:
    """Use the running Ray session, or connect/start one for the block and shut it down after.

    Parameters
    ----------
    address : str, optional
        Address of an existing cluster (``"auto"``, ``"ray://host:10001"``,
        ``"host:6379"``); its nodes must have the packages installed
        (``pip install "crane-shaping[ray,train]"``). Default: a new local Ray,
        even if a cluster started by ``ray start`` runs on this machine.
    num_cpus : int, optional
        CPUs of the local Ray (default: all of the machine's); ignored with
        ``address``.

    Yields
    ------
    module
        The ``ray`` module, initialized.
    """
    ray = require_ray()
    if ray.is_initialized():
        yield ray
        return
    if address is not None:
        ray.init(address=address)
    else:
        # "local": a new Ray for this process, even where ``ray start`` runs one already
        ray.init(
            address="local",
            num_cpus=num_cpus,
            include_dashboard=False,
            runtime_env=_local_runtime_env(),
        )
    try:
        yield ray
    finally:
        ray.shutdown()


def _run_chunk(jobs: Sequence[tuple[PolicySpec, Scenario]]) -> list[dict[str, Any]]:
    """Ray task body: the rows of consecutive jobs, as the local backend computes them."""
    return run_jobs(jobs)


def _chunks(n_jobs: int, n_cpus: float, chunk_size: int | None) -> list[tuple[int, int]]:
    if chunk_size is None:
        # about four tasks per CPU: even load, few rebuilds of the policies
        chunk_size = max(1, math.ceil(n_jobs / max(4.0 * n_cpus, 1.0)))
    if chunk_size < 1:
        raise ValueError(f"chunk_size must be >= 1, got {chunk_size!r}")
    return [(i, min(i + chunk_size, n_jobs)) for i in range(0, n_jobs, chunk_size)]


def ray_rows(
    jobs: Sequence[tuple[PolicySpec, Scenario]],
    *,
    chunk_size: int | None = None,
    on_done: Callable[[int], None] | None = None,
) -> list[dict[str, Any]]:
    """Run the evaluation jobs as Ray tasks (one CPU each); return the rows in job order.

    Each task builds the policies of its chunk on their nominal envs and runs
    its episodes exactly as the local backend does; policies and envs are
    deterministic and each episode depends on its seed alone, so the rows
    equal the local backend's whatever the chunking. Uses the running Ray
    session, or starts a local one for the call (:func:`ray_session`).

    Parameters
    ----------
    jobs : sequence of (PolicySpec, Scenario)
        The episodes, in the order of the table. The specs' ``build`` callables
        are pickled to the workers (module-level functions and
        ``functools.partial`` of them pickle everywhere).
    chunk_size : int, optional
        Jobs per task (default: about four tasks per CPU of the cluster).
    on_done : callable, optional
        Called with the number of jobs of each finished task (progress).

    Returns
    -------
    list of dict
        One row per job.
    """
    if not jobs:
        return []
    with ray_session() as ray:
        n_cpus = float(ray.cluster_resources().get("CPU", 1.0))
        remote = ray.remote(num_cpus=1)(_run_chunk)
        bounds = _chunks(len(jobs), n_cpus, chunk_size)
        refs = [remote.remote(list(jobs[a:b])) for a, b in bounds]
        index = {ref: k for k, ref in enumerate(refs)}
        out: list[list[dict[str, Any]] | None] = [None] * len(refs)
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                k = index[ref]
                out[k] = ray.get(ref)
                if on_done is not None:
                    on_done(bounds[k][1] - bounds[k][0])
    return [row for chunk in out if chunk is not None for row in chunk]
