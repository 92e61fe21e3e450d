"""Signed-rank tests, Holm's correction and the reports' use of them, against independent facts.

The references are written here: Holm's step-down procedure worked by hand and run as a
rejection rule, the exact null distribution of Wilcoxon's W+ by enumerating every sign
assignment of the ranks, and synthetic tables whose best policy and shifts are known.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from baselines.evaluation.reports import best_policy_table, summary_markdown
from baselines.evaluation.statistics import (
    MIN_PAIRS,
    PAIR_KEY,
    holm,
    paired_comparison,
    paired_values,
    signed_rank_tests,
)
from baselines.evaluation.table import EvaluationResult

ENV = "test/Synthetic-v0"
SET = "synthetic"


def _row(policy, seed, value, *, scenario="x", scenario_set=SET, drive="ideal", env_id=ENV):
    return {
        "env_id": env_id,
        "policy": policy,
        "drive": drive,
        "scenario_set": scenario_set,
        "scenario": scenario,
        "seed": seed,
        "residual_swing": value,
        "peak_swing": 2.0 * value if value is not None else None,
        "move_time": 3.0,
    }


def _result(values):
    """One row per policy and seed: ``values[policy][seed]`` is the residual swing (rad)."""
    rows = [_row(p, s, float(v)) for p, vs in values.items() for s, v in enumerate(vs)]
    return EvaluationResult(rows)


# ----------------------------------------------------------------- references
def _holm_reference(p):
    """Return min(1, max over p_j <= p_i of (m - position_j) * p_j) for each i, by brute force."""
    m = len(p)
    position = {j: k for k, j in enumerate(sorted(range(m), key=lambda j: p[j]))}
    return [
        min(1.0, max((m - position[j]) * p[j] for j in range(m) if p[j] <= p[i])) for i in range(m)
    ]


def _holm_rejects(p, alpha):
    """Holm's step-down rule: walk up the sorted p-values while p_(k) <= alpha / (m - k)."""
    m = len(p)
    rejected = set()
    for k, j in enumerate(sorted(range(m), key=lambda j: p[j])):
        if p[j] > alpha / (m - k):
            break
        rejected.add(j)
    return rejected


def _ranks_without_ties(x):
    x = np.asarray(x, dtype=float)
    assert len(set(x.tolist())) == x.size, "the reference needs distinct magnitudes"
    ranks = np.empty(x.size)
    ranks[np.argsort(x)] = np.arange(1, x.size + 1)
    return ranks


def _exact_wilcoxon(d):
    """Two-sided exact p, W+ and W- of the non-zero differences, by enumerating 2^n signs."""
    d = np.asarray(d, dtype=float)
    d = d[d != 0.0]
    n = d.size
    ranks = _ranks_without_ties(np.abs(d)).astype(int)
    w_plus = int(ranks[d > 0].sum())
    w_minus = n * (n + 1) // 2 - w_plus
    # W+ of every assignment of signs to the ranks 1..n; compare 4 W+ with n(n+1) in integers
    signs = np.array(list(itertools.product((0, 1), repeat=n)), dtype=np.int64)
    all_w = signs @ np.arange(1, n + 1, dtype=np.int64)
    centre4 = n * (n + 1)
    extreme = np.abs(4 * all_w - centre4) >= abs(4 * w_plus - centre4)
    return int(extreme.sum()) / 2**n, w_plus, w_minus


def _shifted_pair(rng, n, signs=None, scale=0.01):
    """Return a policy's swings and the reference's, differing by distinct magnitudes."""
    base = rng.uniform(0.05, 0.1, n)
    magnitudes = scale * (1.0 + rng.permutation(n) + rng.uniform(0.1, 0.4, n))
    if signs is None:
        signs = rng.choice([-1.0, 1.0], n)
    return base + np.asarray(signs) * magnitudes, base


# ----------------------------------------------------------------------- holm
@pytest.mark.parametrize(
    ("p", "expected"),
    [
        # sorted: 0.005 * 4 = 0.02, 0.01 * 3 = 0.03, 0.03 * 2 = 0.06, 0.04 * 1 = 0.04 -> 0.06
        ([0.01, 0.04, 0.03, 0.005], [0.03, 0.06, 0.06, 0.02]),
        # 0.3 * 3 = 0.9, 0.5 * 2 = 1.0, 0.9 * 1 -> 1.0 (kept monotone)
        ([0.5, 0.3, 0.9], [1.0, 0.9, 1.0]),
        # ties share the larger multiplier
        ([0.02, 0.02], [0.04, 0.04]),
        ([0.4, 0.6], [0.8, 0.8]),
        # clipped at 1
        ([0.6, 0.7], [1.0, 1.0]),
        ([0.001, 0.7, 0.2, 0.45], [0.004, 0.9, 0.6, 0.9]),
        ([0.03], [0.03]),
        ([], []),
    ],
)
def test_holm_hand_worked_examples(p, expected):
    adjusted = holm(p)
    assert len(adjusted) == len(expected)
    assert adjusted == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_holm_properties_on_random_families():
    rng = np.random.default_rng(20240611)
    for _ in range(300):
        m = int(rng.integers(1, 9))
        # p-values spread over decades, some large enough for the clip at 1 to bite
        p = (10.0 ** rng.uniform(-4.0, 0.0, m)).tolist()
        adjusted = holm(p)
        assert adjusted == pytest.approx(_holm_reference(p), rel=1e-12)
        assert all(p_i <= a <= 1.0 for p_i, a in zip(p, adjusted, strict=True))
        order = np.argsort(p, kind="stable")
        assert np.all(np.diff(np.asarray(adjusted)[order]) >= 0.0)
        # the input order is kept: adjusting a permutation permutes the adjusted values
        perm = rng.permutation(m)
        assert holm([p[i] for i in perm]) == pytest.approx([adjusted[i] for i in perm])
        # an adjusted p-value is the smallest level at which Holm's rule rejects its hypothesis
        for alpha in rng.uniform(0.0, 1.0, 5):
            assert {i for i in range(m) if adjusted[i] <= alpha} == _holm_rejects(p, alpha)


def test_holm_matches_statsmodels():
    multitest = pytest.importorskip("statsmodels.stats.multitest")
    rng = np.random.default_rng(7)
    for m in (1, 2, 5, 12):
        p = (10.0 ** rng.uniform(-4.0, 0.0, m)).tolist()
        expected = multitest.multipletests(p, method="holm")[1]
        assert holm(p) == pytest.approx(list(expected), rel=1e-12)


# ------------------------------------------------------------ signed-rank tests
@pytest.mark.parametrize("n", [8, 9, 10])
@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_signed_rank_p_value_matches_the_exact_null_distribution(n, seed):
    rng = np.random.default_rng(1000 * n + seed)
    a, b = _shifted_pair(rng, n)
    (t,) = signed_rank_tests(_result({"ref": b, "pol": a}), ["pol"], "ref")
    d = a - b
    p_exact, w_plus, w_minus = _exact_wilcoxon(d)
    assert (t.policy_a, t.policy_b, t.n_pairs) == ("pol", "ref", n)
    assert t.p_value == pytest.approx(p_exact, abs=1e-12)
    assert t.p_holm == pytest.approx(p_exact, abs=1e-12)  # a family of one
    assert t.statistic == min(w_plus, w_minus)
    ranks = _ranks_without_ties(np.abs(d))
    assert t.rank_balance == pytest.approx(float(np.sum(np.sign(d) * ranks)), abs=1e-12)
    assert t.rank_balance == pytest.approx(w_plus - w_minus, abs=1e-12)
    assert t.median_difference == pytest.approx(float(np.median(d)), rel=1e-12)


def test_rank_balance_by_hand_with_ties_and_zeros():
    # a - b = [0, 1, -1, 2, 3, 0, -4]: zeros dropped, |1| tied -> ranks 1.5, 1.5, 3, 4, 5
    d = [0.0, 1.0, -1.0, 2.0, 3.0, 0.0, -4.0]
    b = [10.0] * len(d)
    a = [10.0 + x for x in d]
    (t,) = signed_rank_tests(_result({"ref": b, "pol": a}), ["ref", "pol"], "ref")
    assert t.n_pairs == 7
    assert t.rank_balance == pytest.approx(1.5 - 1.5 + 3.0 + 4.0 - 5.0)
    assert t.median_difference == 0.0


@pytest.mark.parametrize(("sign", "verdict"), [(1.0, "higher"), (-1.0, "lower")])
def test_verdict_follows_the_direction_of_a_clear_shift(sign, verdict):
    n = 10
    rng = np.random.default_rng(5)
    a, b = _shifted_pair(rng, n, signs=[sign] * n)
    (t,) = signed_rank_tests(_result({"ref": b, "pol": a}), ["pol"], "ref")
    # every pair on one side: only the two all-same-sign assignments are as extreme
    assert t.p_value == pytest.approx(2.0 / 2**n, abs=1e-12)
    assert t.rank_balance == sign * n * (n + 1) / 2
    assert np.sign(t.median_difference) == sign
    assert t.verdict() == verdict
    assert t.verdict(alpha=1e-4) == "no difference"  # 2 / 1024 is not below 1e-4


def test_a_policy_identical_to_the_reference_gives_p_one_and_no_difference():
    rng = np.random.default_rng(11)
    b = rng.uniform(0.05, 0.1, 12)
    (t,) = signed_rank_tests(_result({"ref": b, "same": b.copy()}), ["same"], "ref")
    assert t.n_pairs == 12
    assert t.p_value == 1.0 and t.p_holm == 1.0
    assert math.isnan(t.statistic)
    assert (t.median_difference, t.rank_balance) == (0.0, 0.0)
    assert t.verdict() == "no difference"
    assert t.verdict(alpha=1.0) == "no difference"


def test_holm_is_applied_across_the_policies_of_one_call():
    n = 10
    rng = np.random.default_rng(42)
    ref = rng.uniform(0.05, 0.1, n)
    sign_patterns = {
        "worse": [1.0] * n,
        "mostly_worse": [1.0] * 8 + [-1.0] * 2,
        "mixed": [1.0, -1.0] * 5,
        "better": [-1.0] * n,
    }
    values = {"ref": ref}
    for name, signs in sign_patterns.items():
        magnitudes = 0.01 * (1.0 + rng.permutation(n) + rng.uniform(0.1, 0.4, n))
        values[name] = ref + np.asarray(signs) * magnitudes
    values["same"] = ref.copy()
    rows = [_row(p, s, float(v)) for p, vs in values.items() for s, v in enumerate(vs)]
    # a policy on other episodes only: left out of the family
    rows += [_row("elsewhere", s, 0.01, scenario="y") for s in range(n)]
    result = EvaluationResult(rows)
    policies = ["worse", "ref", "mostly_worse", "mixed", "elsewhere", "better", "same"]
    tests = signed_rank_tests(result, policies, "ref")
    assert [t.policy_a for t in tests] == ["worse", "mostly_worse", "mixed", "better", "same"]
    raw = []
    for t in tests:
        expected = 1.0 if t.policy_a == "same" else _exact_wilcoxon(values[t.policy_a] - ref)[0]
        assert t.p_value == pytest.approx(expected, abs=1e-12), t.policy_a
        raw.append(expected)
    assert [t.p_holm for t in tests] == pytest.approx(_holm_reference(raw), rel=1e-12)
    assert any(t.p_holm > t.p_value for t in tests)  # the correction did bite
    # the verdicts are at 5 % on the corrected p-values, in the direction of the shift
    by_name = {t.policy_a: t for t in tests}
    assert by_name["worse"].verdict() == "higher"
    assert by_name["better"].verdict() == "lower"
    for t in tests:
        assert (t.verdict() == "no difference") == (t.p_holm >= 0.05)


# -------------------------------------------------------------------- pairing
def _overlapping_rows():
    """Policy a on seeds 0..14, b on 5..24, and near-misses differing in one key column."""
    rows = [_row("a", s, 1.0 + s / 100.0) for s in range(15)]
    rows += [_row("b", s, 2.0 + s / 100.0 + (s % 3) / 1000.0) for s in range(5, 25)]
    shared = set(range(5, 15))
    for i, column in enumerate(PAIR_KEY):
        near = _row("a", 1000 + i, 5.0)
        miss = dict(near, policy="b", residual_swing=6.0)
        miss[column] = 2000 + i if column == "seed" else f"other-{column}"
        rows += [near, miss]
    return rows, shared


def test_only_the_episode_keys_both_policies_share_are_paired():
    rows, shared = _overlapping_rows()
    result = EvaluationResult(rows)
    a, b = paired_values(result, "a", "b")
    expected = {(1.0 + s / 100.0, 2.0 + s / 100.0 + (s % 3) / 1000.0) for s in shared}
    assert len(a) == len(b) == len(shared)
    assert set(zip(a.tolist(), b.tolist(), strict=True)) == expected
    (t,) = signed_rank_tests(result, ["a"], "b")
    assert t.n_pairs == len(shared)
    assert paired_comparison(result, "a", "b", n_boot=50).n_pairs == len(shared)
    # a - b = -1 - (s % 3) / 1000 on the shared seeds only
    d = [-1.0 - (s % 3) / 1000.0 for s in sorted(shared)]
    assert t.median_difference == pytest.approx(float(np.median(d)), rel=1e-12)


def _pairs(result, a, b):
    x, y = paired_values(result, a, b)
    return set(zip(x.tolist(), y.tolist(), strict=True))


def test_row_order_does_not_change_the_signed_rank_tests():
    rng = np.random.default_rng(3)
    rows, _ = _overlapping_rows()
    # a third policy on seeds 0..19 with distinct shifts of both signs
    c_values = 2.0 + rng.permutation(20) / 50.0 + rng.uniform(-0.5, 0.5, 20)
    rows += [_row("c", s, float(v)) for s, v in enumerate(c_values)]
    result = EvaluationResult(rows)
    fields = ("policy_a", "n_pairs", "statistic", "p_value", "p_holm", "median_difference")
    first = signed_rank_tests(result, ["a", "c"], "b")
    pairs = {p: _pairs(result, p, "b") for p in "ac"}
    for _ in range(5):
        shuffled = EvaluationResult([rows[i] for i in rng.permutation(len(rows))])
        again = signed_rank_tests(shuffled, ["a", "c"], "b")
        for t, u in zip(first, again, strict=True):
            assert [getattr(u, f) for f in fields] == pytest.approx([getattr(t, f) for f in fields])
            assert u.rank_balance == t.rank_balance
        for p in "ac":
            assert _pairs(shuffled, p, "b") == pairs[p]


# -------------------------------------------------------------------- reports
def _section_rows(markdown, heading):
    """Return the body rows of the markdown table under ``heading``, split into cells."""
    lines = markdown.splitlines()
    start = lines.index(heading)
    rows = []
    for line in lines[start + 1 :]:
        if line.startswith("#"):
            break
        if line.startswith("| ") and not line.startswith("|---"):
            rows.append([cell.strip() for cell in line.strip("|").split("|")])
    return rows[1:]  # drop the header


COMPARISON = "### paired comparison against `unshaped` (residual swing)"
BEST = "## best policy per scenario set"


@pytest.mark.parametrize("n", [5, 6, MIN_PAIRS - 1, MIN_PAIRS, 25])
def test_summary_prints_an_interval_only_over_enough_pairs(n):
    rng = np.random.default_rng(n)
    unshaped = rng.uniform(0.05, 0.1, n)
    # zv lower than unshaped by 0.01 rad in every pair, give or take distinct nanoradians
    # (no tied differences, so the exact signed-rank distribution applies)
    delta = -0.01
    zv = unshaped + delta + 1e-9 * rng.permutation(n)
    text = summary_markdown(_result({"unshaped": unshaped, "zv": zv}), n_boot=200, seed=1)
    (row,) = _section_rows(text, COMPARISON)
    policy, drive, sset, pairs, diff, ci, ratio_cell, p_cell, verdict, time_diff = row
    assert (policy, drive, sset, pairs) == ("`zv`", "ideal", SET, str(n))
    assert time_diff == "+0.00"  # every row's move takes 3 s
    deg = f"{math.degrees(delta):.3g}"
    assert diff == deg
    assert float(ratio_cell) == pytest.approx(zv.mean() / unshaped.mean(), rel=2e-3)
    # every pair lower: exact two-sided p = 2 / 2^n, a family of one
    assert float(p_cell) == pytest.approx(2.0 / 2**n, rel=0.05)
    if n < MIN_PAIRS:
        assert ci == "too few draws"
    else:
        # a near-constant shift: every resample's mean difference rounds to the shift
        assert ci == f"[{deg}, {deg}]"
    # 2 / 32 is not significant at 5 %: with so few pairs the verdict is "too few draws"
    assert verdict == ("too few draws" if n == 5 else "better")


def test_best_policy_table_names_the_lowest_mean_and_counts_whom_it_beats():
    n = 25
    rng = np.random.default_rng(9)
    best = rng.uniform(0.01, 0.02, n)
    values = {
        "unshaped": best + rng.uniform(0.05, 0.08, n),
        "zv": best + rng.uniform(0.001, 0.004, n),
        "zvd": best,  # lower than both in all 25 pairs; not first in the table
    }
    result = _result(values)
    (row,) = _section_rows("\n".join(best_policy_table(result, n_boot=200, seed=0)), BEST)
    env, drive, sset, first, first_res, second, second_res, diff, beats = row
    assert (env, drive, sset) == ("Synthetic-v0", "ideal", SET)
    assert (first, second) == ("`zvd`", "`zv`")
    assert first_res == f"{math.degrees(best.mean()):.3g}"
    assert second_res == f"{math.degrees(values['zv'].mean()):.3g}"
    assert diff.startswith(f"{math.degrees((best - values['zv']).mean()):.3g} [")
    assert beats == "2 of 2"
    # the same table closes the summary
    assert row in _section_rows(summary_markdown(result, n_boot=200), BEST)


@pytest.mark.parametrize("n", [15, 25])
def test_best_policy_is_not_said_to_beat_a_policy_lower_in_most_pairs(n):
    # "near" is higher on average (one large excess) but lower in n - 1 of the n pairs:
    # the signed-rank test puts it below the best, so the best beats only "far"
    rng = np.random.default_rng(n)
    best = rng.uniform(0.5, 0.6, n)
    small = 0.001 * (1.0 + rng.permutation(n - 1) + rng.uniform(0.1, 0.4, n - 1))
    near = best + np.r_[-small, 1.0]
    far = best + rng.uniform(0.5, 0.8, n)
    assert near.mean() > best.mean()
    result = _result({"far": far, "near": near, "best": best})
    verdicts = {t.policy_a: t.verdict() for t in signed_rank_tests(result, ["far", "near"], "best")}
    assert verdicts == {"far": "higher", "near": "lower"}
    (row,) = _section_rows("\n".join(best_policy_table(result, n_boot=200)), BEST)
    assert (row[3], row[5]) == ("`best`", "`near`")
    assert row[8] == "1 of 2"
    assert row[7].endswith("too few draws") == (n < MIN_PAIRS)


def test_holm_counts_a_nan_p_value_as_one_in_any_order():
    assert holm([math.nan, 0.01]) == [1.0, 0.02]
    assert holm([0.01, math.nan]) == [0.02, 1.0]


def test_sets_of_few_scenarios_get_a_column_per_scenario_with_completions():
    rows = []
    for seed in range(4):
        for scenario, value in (("calm", 0.001), ("strong 2.76 m/s", 0.02)):
            for policy, scale in (("unshaped", 10.0), ("lqr", 1.0)):
                row = _row(policy, seed, scale * value, scenario=scenario, scenario_set="wind")
                row["move_completed"] = not (policy == "lqr" and scenario != "calm" and seed < 3)
                row["move_time"] = 20.0 if not row["move_completed"] else 4.0
                rows.append(row)
    text = summary_markdown(EvaluationResult(rows), n_boot=100)
    lines = text.splitlines()
    start = lines.index("### per scenario: wind (Kaimal turbulence)")
    header = next(line for line in lines[start:] if line.startswith("| policy"))
    assert header == "| policy | drive | calm | strong 2.76 m/s |"
    lqr = next(line for line in lines[start:] if line.startswith("| `lqr`"))
    calm = f"{math.degrees(0.001):.3g} / 4.0 s / 100 %"
    strong = f"{math.degrees(0.02):.3g} / {(3 * 20.0 + 4.0) / 4:.1f} s / 25 %"
    assert lqr == f"| `lqr` | ideal | {calm} | {strong} |"
