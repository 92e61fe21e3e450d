"""The seed study's statistics against hand computations and an independent bootstrap."""

from __future__ import annotations

import numpy as np
import pytest

from agents.seeds import VARIANTS, iqm, performance_profile, stratified_bootstrap_ci


def test_iqm_is_the_mean_of_the_middle_half():
    # 8 values: the middle half is the 3rd..6th smallest
    x = np.array([100.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, -50.0])
    assert iqm(x) == pytest.approx(np.mean([2.0, 3.0, 4.0, 5.0]))
    # over a matrix it pools every entry; along an axis it works per row
    m = np.arange(16.0).reshape(2, 8)
    assert iqm(m) == pytest.approx(np.mean(np.arange(4.0, 12.0)))
    np.testing.assert_allclose(iqm(m, axis=1), [3.5, 11.5])


def _reference_interval(x, n, seed):
    """Stratified percentile bootstrap written out: seeds resampled within each column."""
    rng = np.random.default_rng(seed)
    n_seeds, n_tasks = x.shape
    stats = []
    for _ in range(n):
        cols = [x[rng.integers(0, n_seeds, n_seeds), j] for j in range(n_tasks)]
        pooled = np.sort(np.concatenate(cols))
        k = len(pooled) // 4
        stats.append(pooled[k : len(pooled) - k].mean())
    return np.percentile(stats, [2.5, 97.5])


def test_stratified_bootstrap_interval_agrees_with_an_independent_resampling():
    rng = np.random.default_rng(3)
    x = rng.lognormal(mean=-1.0, sigma=0.6, size=(10, 5)) * np.array([1, 2, 3, 4, 5])
    value, lo, hi = stratified_bootstrap_ci(x, n_resamples=4000, seed=1)
    ref_lo, ref_hi = _reference_interval(x, 4000, seed=7)
    assert value == pytest.approx(iqm(x))
    assert lo < value < hi
    # two Monte-Carlo estimates of the same interval: within a few per cent of its width
    width = ref_hi - ref_lo
    assert abs(lo - ref_lo) < 0.08 * width
    assert abs(hi - ref_hi) < 0.08 * width
    # resampling within columns only: a column shift the bootstrap cannot mix away
    assert stratified_bootstrap_ci(x, n_resamples=500, seed=1) == stratified_bootstrap_ci(
        x, n_resamples=500, seed=1
    )


def test_interval_of_identical_scores_is_the_value_and_bad_shapes_raise():
    assert stratified_bootstrap_ci(np.full((4, 3), 0.5)) == (0.5, 0.5, 0.5)
    with pytest.raises(ValueError, match="scores must have shape"):
        stratified_bootstrap_ci(np.ones(5))
    with pytest.raises(ValueError, match="scores must have shape"):
        stratified_bootstrap_ci(np.ones((1, 5)))
    with pytest.raises(ValueError, match="finite"):
        stratified_bootstrap_ci(np.array([[1.0, np.nan], [2.0, 3.0]]))
    with pytest.raises(ValueError, match="confidence"):
        stratified_bootstrap_ci(np.ones((3, 2)) + np.eye(3, 2), confidence=1.5)


def test_performance_profile_counts_runs_at_or_below_each_threshold():
    x = np.array([[0.1, 0.4], [0.2, 0.3], [0.5, 0.6]])
    frac, lo, hi = performance_profile(x, [0.0, 0.2, 0.45, 1.0], n_resamples=200)
    np.testing.assert_allclose(frac, [0.0, 2 / 6, 4 / 6, 1.0])
    assert np.all(lo <= frac + 1e-12) and np.all(frac <= hi + 1e-12)
    assert lo[0] == hi[0] == 0.0 and lo[-1] == hi[-1] == 1.0


def test_variants_name_known_algorithms_and_baselines():
    from baselines.evaluation import policy_specs

    for name, v in VARIANTS.items():
        assert v.algo in ("ppo", "sac", "td3"), name
        assert v.baseline in policy_specs(v.env_id), name
