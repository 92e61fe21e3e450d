"""Statistics of an evaluation: paired bootstrap comparisons of two policies.

:func:`paired_comparison` compares two policies episode by episode on the
scenarios and seeds they share: the mean paired difference of a metric, the
ratio of its means, and percentile bootstrap confidence intervals of both,
drawn by a seeded numpy Generator (the same call gives the same interval).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from baselines.evaluation.table import EvaluationResult

__all__ = ["PAIR_KEY", "PairedComparison", "paired_comparison", "ratio"]

PAIR_KEY = ("env_id", "drive", "scenario_set", "scenario", "seed")
"""Columns that pair the rows of two policies (the identifiers but ``policy``)."""


@dataclass(frozen=True)
class PairedComparison:
    """Two policies on the same scenarios and seeds: mean difference, ratio and bootstrap CIs.

    Attributes
    ----------
    policy_a, policy_b : str
        The policies; differences are ``a - b``, ratios ``mean(a) / mean(b)``.
    metric : str
        The compared column (its units, e.g. rad).
    n_pairs : int
        Matched episodes.
    mean_a, mean_b : float
        Means of the metric.
    mean_difference : float
        Mean of the paired differences ``a - b``.
    ratio : float
        ``mean_a / mean_b`` (inf or NaN when ``mean_b`` is 0).
    ci_low, ci_high : float
        Percentile bootstrap interval of the mean difference.
    ratio_ci_low, ratio_ci_high : float
        Percentile bootstrap interval of the ratio of means (NaN if undefined).
    confidence : float
        Level of the intervals.
    n_boot : int
        Bootstrap resamples (of the pairs, with replacement).
    seed : int
        Seed of the numpy Generator drawing them.
    """

    policy_a: str
    policy_b: str
    metric: str
    n_pairs: int
    mean_a: float
    mean_b: float
    mean_difference: float
    ratio: float
    ci_low: float
    ci_high: float
    ratio_ci_low: float
    ratio_ci_high: float
    confidence: float
    n_boot: int
    seed: int


def ratio(a: float, b: float) -> float:
    """Return ``a / b``; for ``b == 0``, inf if ``a > 0`` else NaN (a ratio of means >= 0)."""
    if b == 0.0:
        return math.inf if a > 0.0 else math.nan
    return a / b


def paired_comparison(
    result: EvaluationResult,
    policy_a: str,
    policy_b: str,
    metric: str = "residual_swing",
    n_boot: int = 2000,
    seed: int = 0,
    *,
    confidence: float = 0.95,
) -> PairedComparison:
    """Compare two policies episode by episode on the scenarios and seeds they share.

    Rows are paired on ``env_id``, ``drive``, ``scenario_set``, ``scenario``
    and ``seed`` (:data:`PAIR_KEY`; :meth:`EvaluationResult.select` first to
    compare within a subset). The interval is the percentile bootstrap of the mean paired
    difference over ``n_boot`` resamples of the pairs drawn by
    ``numpy.random.default_rng(seed)``: the same call gives the same interval.

    Parameters
    ----------
    result : EvaluationResult
        The table.
    policy_a, policy_b : str
        Policy names.
    metric : str
        A numeric column (default the residual swing, rad).
    n_boot : int
        Bootstrap resamples, >= 1.
    seed : int
        Bootstrap seed.
    confidence : float
        Interval level, in (0, 1).

    Returns
    -------
    PairedComparison

    Raises
    ------
    ValueError
        If no episode is shared, a pairing key appears twice for a policy,
        or the metric is missing for a shared episode.
    """
    if metric not in result.columns:
        raise ValueError(f"unknown metric {metric!r}; columns: {list(result.columns)}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    if int(n_boot) < 1:
        raise ValueError(f"n_boot must be >= 1, got {n_boot!r}")

    def table(policy: str) -> dict[tuple[Any, ...], Any]:
        out: dict[tuple[Any, ...], Any] = {}
        for row in result.rows:
            if row["policy"] != policy:
                continue
            key = tuple(row[k] for k in PAIR_KEY)
            if key in out:
                raise ValueError(
                    f"policy {policy!r} has two rows for {dict(zip(PAIR_KEY, key, strict=True))}"
                    "; select a subset first"
                )
            out[key] = row[metric]
        return out

    ta, tb = table(policy_a), table(policy_b)
    keys = [k for k in ta if k in tb]
    if not keys:
        raise ValueError(
            f"policies {policy_a!r} and {policy_b!r} share no scenario and seed "
            f"(policies in the table: {result.unique('policy')})"
        )
    missing = [k for k in keys if ta[k] is None or tb[k] is None]
    if missing:
        raise ValueError(f"{metric!r} is missing for {len(missing)} shared episodes")
    a = np.array([float(ta[k]) for k in keys])
    b = np.array([float(tb[k]) for k in keys])
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, a.size, size=(int(n_boot), a.size))
    boot_a = a[idx].mean(axis=1)
    boot_b = b[idx].mean(axis=1)
    q = [0.5 * (1.0 - confidence), 0.5 * (1.0 + confidence)]
    lo, hi = np.quantile(boot_a - boot_b, q)
    with np.errstate(divide="ignore", invalid="ignore"):
        boot_ratio = np.where(boot_b > 0.0, boot_a / np.where(boot_b > 0.0, boot_b, 1.0), np.nan)
    if np.all(np.isnan(boot_ratio)):
        rlo = rhi = math.nan
    else:
        rlo, rhi = np.nanquantile(boot_ratio, q)
    mean_a, mean_b = float(a.mean()), float(b.mean())
    return PairedComparison(
        policy_a,
        policy_b,
        metric,
        int(a.size),
        mean_a,
        mean_b,
        float(np.mean(a - b)),
        ratio(mean_a, mean_b),
        float(lo),
        float(hi),
        float(rlo),
        float(rhi),
        float(confidence),
        int(n_boot),
        int(seed),
    )
