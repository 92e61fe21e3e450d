"""The Pareto view of a comparison: residual swing against move time.

A policy trades its move time for its residual swing: a shaper that is
longer cancels the swing over a wider band. The view compares, per env,
scenario set and drive, every policy's **mean move time** (s) with its
**mean residual swing** (over the same episodes) and marks the policies
on the front.

Domination
    Policy ``a`` dominates policy ``b`` when ``a``'s mean move time is at
    most ``b``'s, its mean residual swing at most ``b``'s, and at least one
    of the two strictly less. A policy is on the front when no other policy
    of the same env, scenario set and drive dominates it. Ties: two
    policies with equal move time and equal residual swing do not dominate
    each other (both are on the front, or both dominated by a third); a
    policy with a NaN figure is never on the front and dominates nothing.

Means are over the episodes each policy ran in the set (the same moves and
plants for every policy, :mod:`baselines.evaluation.runner`). A move that
did not end within the episode counts with the episode's end as its move
time (:mod:`crane_envs.metrics`), a lower bound of its true move time; the
table reports the share of moves completed beside it.

:func:`pareto_front` is the test on bare numbers, :func:`pareto_points`
applies it to an :class:`~baselines.evaluation.table.EvaluationResult`,
:func:`pareto_markdown` and :func:`write_pareto_csv` report the points
(degrees).
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from baselines.evaluation.scenarios import SCENARIO_SETS, env_name
from baselines.evaluation.table import EvaluationResult

__all__ = [
    "PARETO_CSV_COLUMNS",
    "ParetoPoint",
    "dominates",
    "pareto_front",
    "pareto_markdown",
    "pareto_points",
    "write_pareto_csv",
]


def dominates(a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Whether the point ``a = (move time, residual)`` dominates ``b``.

    True when ``a`` is at most ``b`` in both figures and strictly less in at
    least one; False if either holds a NaN.
    """
    (ta, ra), (tb, rb) = a, b
    if any(math.isnan(v) for v in (ta, ra, tb, rb)):
        return False
    return ta <= tb and ra <= rb and (ta < tb or ra < rb)


def pareto_front(
    move_times: ArrayLike, residuals: ArrayLike
) -> tuple[NDArray[np.bool_], list[int | None]]:
    """Return which points are on the front of (move time, residual), both to be low.

    Parameters
    ----------
    move_times : array_like, shape (n,)
        Mean move time of each policy (s).
    residuals : array_like, shape (n,)
        Mean residual swing of each policy (any unit, the same for all).

    Returns
    -------
    on_front : ndarray of bool, shape (n,)
        True where no other point dominates (:func:`dominates`).
    dominated_by : list of int or None
        For a dominated point, the index of a point that dominates it (the one
        with the lowest residual, then the lowest move time, then the lowest
        index); None on the front.

    Raises
    ------
    ValueError
        If the two arrays are not one-dimensional of the same length.
    """
    t = np.asarray(move_times, dtype=float)
    r = np.asarray(residuals, dtype=float)
    if t.ndim != 1 or t.shape != r.shape:
        raise ValueError(
            f"move_times and residuals must be 1-d of the same length, got {t.shape} and {r.shape}"
        )
    n = t.size
    on_front = np.ones(n, dtype=bool)
    by: list[int | None] = [None] * n
    for j in range(n):
        if math.isnan(t[j]) or math.isnan(r[j]):
            on_front[j] = False
        rivals = [i for i in range(n) if i != j and dominates((t[i], r[i]), (t[j], r[j]))]
        if rivals:
            on_front[j] = False
            by[j] = min(rivals, key=lambda i: (r[i], t[i], i))
    return on_front, by


@dataclass(frozen=True)
class ParetoPoint:
    """One policy's point in the Pareto view of an env, scenario set and drive.

    Attributes
    ----------
    env_id, scenario_set, drive, policy : str
        Where the point belongs and whose it is.
    episodes : int
        Episodes the means are over.
    move_time : float
        Mean move time (s).
    residual : float
        Mean residual swing (rad).
    worst_residual : float
        Largest residual swing of those episodes (rad).
    completed : float
        Share of the moves that ended within the episode (0 to 1; NaN if the
        table has no ``move_completed`` column).
    on_front : bool
        No other policy of the same env, set and drive dominates it.
    dominated_by : str or None
        A policy that dominates it (:func:`pareto_front`), None on the front.
    """

    env_id: str
    scenario_set: str
    drive: str
    policy: str
    episodes: int
    move_time: float
    residual: float
    worst_residual: float
    completed: float
    on_front: bool
    dominated_by: str | None


def _completed_share(rows: EvaluationResult) -> float:
    if "move_completed" not in rows.columns:
        return math.nan
    done = [bool(v) for v in rows.column("move_completed") if v is not None]
    return sum(done) / len(done) if done else math.nan


def pareto_points(result: EvaluationResult) -> list[ParetoPoint]:
    """Return the Pareto points of every env, scenario set and drive of a table.

    Sorted per env, set and drive (in the table's order of first
    appearance) by mean move time, then mean residual swing, then name.

    Parameters
    ----------
    result : EvaluationResult
        The comparison's table (columns ``move_time``, ``residual_swing``).
    """
    points: list[ParetoPoint] = []
    for env_id in result.unique("env_id"):
        env_rows = result.select(env_id=env_id)
        for sset in env_rows.unique("scenario_set"):
            set_rows = env_rows.select(scenario_set=sset)
            for drive in set_rows.unique("drive"):
                sub = set_rows.select(drive=drive)
                names = sub.unique("policy")
                groups = [sub.select(policy=p) for p in names]
                times = np.array([float(np.mean(g.values("move_time"))) for g in groups])
                means = np.array([float(np.mean(g.values("residual_swing"))) for g in groups])
                front, by = pareto_front(times, means)
                dominators = [None if b is None else names[b] for b in by]
                here = [
                    ParetoPoint(
                        env_id,
                        sset,
                        drive,
                        p,
                        len(g),
                        float(times[k]),
                        float(means[k]),
                        float(np.max(g.values("residual_swing"))),
                        _completed_share(g),
                        bool(front[k]),
                        dominators[k],
                    )
                    for k, (p, g) in enumerate(zip(names, groups, strict=True))
                ]
                here.sort(key=lambda q: (q.move_time, q.residual, q.policy))
                points += here
    return points


def _g(x: float, digits: int = 3) -> str:
    if math.isnan(x):
        return "n/a"
    return "0" if x == 0.0 else f"{x:.{digits}g}"


def _set_title(sset: str) -> str:
    return SCENARIO_SETS[sset].title if sset in SCENARIO_SETS else sset


DEFINITION = (
    "A policy is on the front when no other policy of the same crane, scenario set and "
    "drive is both at least as fast (mean move time) and at least as low (mean residual "
    "swing), and strictly better in one; equal points do not dominate each other. An "
    "unfinished move counts with the episode's end as its move time."
)
"""The definition of the front, as the reports state it."""


def pareto_markdown(points: Sequence[ParetoPoint]) -> list[str]:
    """Markdown section of the Pareto view: per env and scenario set, one table (degrees).

    Rows per drive, sorted by move time; columns: policy, drive, mean move
    time (s), mean and worst residual swing (deg), moves completed, on the
    front (yes/no, else the policy that dominates it).
    """
    lines = [
        "## Pareto front: residual swing against move time",
        "",
        DEFINITION + " The front is drawn in `pareto_<crane>.png`; `pareto.csv` holds "
        "these tables.",
        "",
    ]
    header = [
        "policy",
        "drive",
        "mean move time (s)",
        "mean residual swing (deg)",
        "worst residual swing (deg)",
        "moves completed",
        "on front",
    ]
    keys = list(dict.fromkeys((p.env_id, p.scenario_set) for p in points))
    for env_id, sset in keys:
        here = [p for p in points if (p.env_id, p.scenario_set) == (env_id, sset)]
        body = [
            [
                f"`{p.policy}`",
                p.drive,
                f"{p.move_time:.2f}",
                _g(math.degrees(p.residual)),
                _g(math.degrees(p.worst_residual)),
                "n/a" if math.isnan(p.completed) else f"{100 * p.completed:.0f} %",
                "yes" if p.on_front else f"no (`{p.dominated_by}`)" if p.dominated_by else "no",
            ]
            for p in here
        ]
        lines += [f"### {env_name(env_id)}: {_set_title(sset)}", ""]
        lines += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        lines += ["| " + " | ".join(r) + " |" for r in body]
        lines.append("")
    return lines


PARETO_CSV_COLUMNS = (
    "env_id",
    "scenario_set",
    "drive",
    "policy",
    "episodes",
    "mean_move_time_s",
    "mean_residual_swing_deg",
    "worst_residual_swing_deg",
    "moves_completed",
    "on_front",
    "dominated_by",
)
"""Columns of ``pareto.csv`` (:func:`write_pareto_csv`); units in the names."""


def write_pareto_csv(points: Sequence[ParetoPoint], path: str | Path) -> Path:
    """Write the Pareto points as CSV (:data:`PARETO_CSV_COLUMNS`; degrees, seconds).

    ``moves_completed`` is a fraction (0 to 1), ``on_front`` ``yes`` or
    ``no``, ``dominated_by`` empty on the front; floats at full precision.
    """
    out = Path(path)
    with out.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(PARETO_CSV_COLUMNS)
        for p in points:
            writer.writerow(
                [
                    p.env_id,
                    p.scenario_set,
                    p.drive,
                    p.policy,
                    p.episodes,
                    repr(p.move_time),
                    repr(math.degrees(p.residual)),
                    repr(math.degrees(p.worst_residual)),
                    "" if math.isnan(p.completed) else repr(p.completed),
                    "yes" if p.on_front else "no",
                    p.dominated_by or "",
                ]
            )
    return out
