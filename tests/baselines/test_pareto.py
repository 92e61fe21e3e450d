"""The Pareto view of the comparison, checked against hand-worked cases and a brute force."""

from __future__ import annotations

import csv
import math

import numpy as np
import pytest

from baselines.evaluation import (
    EvaluationResult,
    dominates,
    headline_lines,
    pareto_front,
    pareto_markdown,
    pareto_points,
    summary_markdown,
    write_pareto_csv,
)
from baselines.evaluation.pareto import PARETO_CSV_COLUMNS


def test_hand_worked_front_with_ties():
    # (move time s, residual): b and c are equal (neither dominates the other); f has a's
    # time and a larger residual; g has e's residual and a longer time; d is beaten by b, c
    points = {
        "a": (2.0, 5.0),
        "b": (3.0, 3.0),
        "c": (3.0, 3.0),
        "d": (4.0, 4.0),
        "e": (5.0, 1.0),
        "f": (2.0, 7.0),
        "g": (6.0, 1.0),
    }
    names = list(points)
    t, r = zip(*points.values(), strict=True)
    front, by = pareto_front(t, r)
    assert [n for n, on in zip(names, front, strict=True) if on] == ["a", "b", "c", "e"]
    dominated = {n: names[i] for n, i in zip(names, by, strict=True) if i is not None}
    # d: b and c both dominate it, the lower index is named; f: only a; g: only e
    assert dominated == {"d": "b", "f": "a", "g": "e"}
    assert not dominates(points["b"], points["c"]) and not dominates(points["c"], points["b"])
    assert dominates(points["a"], points["f"]) and not dominates(points["f"], points["a"])


def test_nan_is_never_on_the_front_and_dominates_nothing():
    front, by = pareto_front([1.0, math.nan, 2.0], [1.0, 0.0, 0.5])
    assert front.tolist() == [True, False, True]
    assert by == [None, None, None]
    with pytest.raises(ValueError, match="same length"):
        pareto_front([1.0, 2.0], [1.0])


def _sweep_front(t, r):
    """On the front iff below every residual of a strictly faster point and the lowest at its time.

    An independent formulation: a sweep over the distinct move times.
    """
    on = np.zeros(len(t), dtype=bool)
    best_before = math.inf
    for time in sorted(set(t)):
        group = [i for i in range(len(t)) if t[i] == time]
        lowest = min(r[i] for i in group)
        for i in group:
            on[i] = r[i] < best_before and r[i] == lowest
        best_before = min(best_before, lowest)
    return on


def test_front_matches_an_independent_sweep_on_random_points_with_ties():
    rng = np.random.default_rng(7)
    for _ in range(300):
        n = int(rng.integers(1, 12))
        # small integer grids force equal times, equal residuals and equal points
        t = rng.integers(0, 5, n).astype(float)
        r = rng.integers(0, 5, n).astype(float)
        front, by = pareto_front(t, r)
        np.testing.assert_array_equal(front, _sweep_front(t.tolist(), r.tolist()))
        for j, i in enumerate(by):
            if i is not None:  # the named dominator does dominate
                assert t[i] <= t[j] and r[i] <= r[j] and (t[i], r[i]) != (t[j], r[j])


def _rows():
    """Three policies on two episodes: times and residuals chosen for a known front."""
    rows = []
    table = {  # policy: [(move time s, residual rad, completed)] per seed
        "unshaped": [(2.0, 0.2, True), (3.0, 0.4, True)],  # mean 2.5 s, 0.3 rad
        "zv": [(3.0, 0.01, True), (4.0, 0.03, True)],  # 3.5 s, 0.02 rad
        "slow": [(5.0, 0.05, True), (20.0, 0.01, False)],  # 12.5 s, 0.03 rad: dominated by zv
    }
    for policy, episodes in table.items():
        for seed, (move, res, done) in enumerate(episodes):
            rows.append(
                {
                    "env_id": "crane_envs/PlanarCrane-v0",
                    "policy": policy,
                    "drive": "ideal",
                    "scenario_set": "nominal",
                    "scenario": "nominal",
                    "seed": seed,
                    "frequency_error": 0.0,
                    "residual_swing": res,
                    "peak_swing": 2 * res,
                    "move_time": move,
                    "move_completed": done,
                }
            )
    return EvaluationResult(rows)


def test_pareto_points_of_a_table_and_their_csv(tmp_path):
    points = pareto_points(_rows())
    by_name = {p.policy: p for p in points}
    assert [p.policy for p in points] == ["unshaped", "zv", "slow"]  # by move time
    assert by_name["zv"].move_time == pytest.approx(3.5)
    assert by_name["zv"].residual == pytest.approx(0.02)
    assert by_name["zv"].worst_residual == pytest.approx(0.03)
    assert by_name["slow"].completed == pytest.approx(0.5)
    assert [p.on_front for p in points] == [True, True, False]
    assert by_name["slow"].dominated_by == "zv"
    path = write_pareto_csv(points, tmp_path / "pareto.csv")
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == PARETO_CSV_COLUMNS
    slow = rows[2]
    assert slow["on_front"] == "no" and slow["dominated_by"] == "zv"
    assert float(slow["mean_residual_swing_deg"]) == pytest.approx(math.degrees(0.03))
    assert float(slow["worst_residual_swing_deg"]) == pytest.approx(math.degrees(0.05))
    assert float(slow["mean_move_time_s"]) == pytest.approx(12.5)
    assert rows[0]["on_front"] == "yes" and rows[0]["dominated_by"] == ""


def test_markdown_and_headline():
    result = _rows()
    text = "\n".join(pareto_markdown(pareto_points(result)))
    assert "no other policy" in text and "equal points do not dominate" in text
    assert "| `slow` | ideal | 12.50 | 1.72 | 2.86 | 50 % | no (`zv`) |" in text
    assert "| `zv` | ideal | 3.50 | 1.15 | 1.72 | 100 % | yes |" in text
    assert "## Pareto front" in summary_markdown(result, n_boot=10)
    (line,) = headline_lines(result)
    assert line == (
        "PlanarCrane-v0, nominal, ideal drive: best `zv`, 1.15° mean residual swing "
        "(unshaped 17.2°), 3.50 s mean move time; Pareto front 2 of 3"
    )
