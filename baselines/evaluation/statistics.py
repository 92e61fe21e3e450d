"""Statistics of an evaluation: paired bootstrap comparisons and signed-rank tests.

:func:`paired_comparison` compares two policies episode by episode on the
scenarios and seeds they share: the mean paired difference of a metric, the
ratio of its means, and percentile bootstrap confidence intervals of both,
drawn by a seeded numpy Generator (the same call gives the same interval).
:func:`signed_rank_tests` tests several policies against one by Wilcoxon's
signed-rank test on the same pairs (:func:`scipy.stats.wilcoxon`), with
Holm's correction over the policies (:func:`holm`). Reports print an
interval only over at least :data:`MIN_PAIRS` pairs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from baselines.evaluation.table import EvaluationResult

__all__ = [
    "MIN_PAIRS",
    "PAIR_KEY",
    "PairedComparison",
    "SignedRankTest",
    "holm",
    "paired_comparison",
    "paired_values",
    "ratio",
    "signed_rank_tests",
]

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


MIN_PAIRS = 20
"""Fewer paired episodes than this and a report prints "too few draws" instead of an interval."""


@dataclass(frozen=True)
class SignedRankTest:
    """A Wilcoxon signed-rank test of two policies' paired episodes, with Holm's correction.

    Attributes
    ----------
    policy_a, policy_b : str
        The policies; the test is of the paired differences ``a - b``.
    n_pairs : int
        Matched episodes.
    statistic : float
        :func:`scipy.stats.wilcoxon`'s statistic (NaN if every difference is zero).
    p_value : float
        Two-sided p-value (1 if every difference is zero).
    p_holm : float
        The p-value after Holm's step-down correction over the family it was tested in.
    median_difference : float
        Median of the paired differences (the metric's unit).
    rank_balance : float
        Sum of the signed ranks of the non-zero differences, ``W+ - W-``:
        its sign is the direction the test detects (negative: a lower).
    """

    policy_a: str
    policy_b: str
    n_pairs: int
    statistic: float
    p_value: float
    p_holm: float
    median_difference: float
    rank_balance: float = 0.0

    def verdict(self, alpha: float = 0.05) -> str:
        """Return ``"lower"``/``"higher"`` (a's metric than b's) at ``alpha`` after Holm, or not.

        ``"no difference"`` when the Holm-corrected p-value is ``alpha`` or more.
        """
        if self.p_holm >= alpha:
            return "no difference"
        return "lower" if self.rank_balance < 0.0 else "higher"


def paired_values(
    result: EvaluationResult, policy_a: str, policy_b: str, metric: str = "residual_swing"
) -> tuple[np.ndarray, np.ndarray]:
    """Return the metric of two policies on the episodes they share (:data:`PAIR_KEY`)."""

    def table(policy: str) -> dict[tuple[Any, ...], float]:
        return {
            tuple(r[k] for k in PAIR_KEY): float(r[metric])
            for r in result.rows
            if r["policy"] == policy and r[metric] is not None
        }

    ta, tb = table(policy_a), table(policy_b)
    keys = [k for k in ta if k in tb]
    return np.array([ta[k] for k in keys]), np.array([tb[k] for k in keys])


def holm(p_values: list[float]) -> list[float]:
    """Return Holm's step-down adjusted p-values (family-wise error), in the input's order.

    A NaN p-value (a test that could not be made) counts as 1.
    """
    p_values = [1.0 if math.isnan(p) else float(p) for p in p_values]
    m = len(p_values)
    order = sorted(range(m), key=lambda i: p_values[i])
    adjusted = [0.0] * m
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p_values[i]))
        adjusted[i] = running
    return adjusted


def signed_rank_tests(
    result: EvaluationResult,
    policies: list[str],
    against: str,
    metric: str = "residual_swing",
) -> list[SignedRankTest]:
    """Wilcoxon signed-rank tests of each of ``policies`` against ``against``, Holm-corrected.

    The family is the tests of this call: ``scipy.stats.wilcoxon`` on each
    policy's paired differences with ``against`` (two-sided; zero
    differences dropped, ``zero_method="wilcox"``), then Holm's correction
    over the policies. Policies sharing no episode with ``against`` are left out.
    """
    from scipy.stats import rankdata, wilcoxon

    raw: list[tuple[str, int, float, float, float, float]] = []
    for p in policies:
        if p == against:
            continue
        a, b = paired_values(result, p, against, metric)
        if a.size == 0:
            continue
        d = a - b
        if np.all(d == 0.0):
            raw.append((p, int(a.size), math.nan, 1.0, 0.0, 0.0))
            continue
        test = wilcoxon(a, b, zero_method="wilcox", alternative="two-sided")
        nonzero = d[d != 0.0]
        balance = float(np.sum(np.sign(nonzero) * rankdata(np.abs(nonzero))))
        raw.append(
            (
                p,
                int(a.size),
                float(test.statistic),
                float(test.pvalue),
                float(np.median(d)),
                balance,
            )
        )
    adjusted = holm([r[3] for r in raw])
    return [
        SignedRankTest(p, against, n, stat, pv, ph, med, bal)
        for (p, n, stat, pv, med, bal), ph in zip(raw, adjusted, strict=True)
    ]
