"""Reports of an evaluation: the tidy table as CSV and JSON, and the markdown summary.

:func:`write_csv` and :func:`write_json` write the table in SI units (rad)
at full precision, :func:`read_json` reads it back; :func:`summary_markdown`
reports it per env and scenario set in degrees, with the robustness curve
(residual swing against the frequency error) and the paired comparisons of
each policy against the unshaped command
(:func:`baselines.evaluation.statistics.paired_comparison`), the best policy of
each set and the Pareto view (:mod:`baselines.evaluation.pareto`);
:func:`headline_lines` is the short summary ``crane-shaping compare`` prints.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from baselines.evaluation.pareto import pareto_markdown, pareto_points
from baselines.evaluation.scenarios import SCENARIO_SETS, env_name
from baselines.evaluation.statistics import (
    MIN_PAIRS,
    paired_comparison,
    paired_values,
    ratio,
    signed_rank_tests,
)
from baselines.evaluation.table import UNITS, EvaluationResult, mode_columns

__all__ = [
    "REFERENCE_POLICIES",
    "best_policy_table",
    "headline_lines",
    "read_json",
    "summary_markdown",
    "write_csv",
    "write_json",
]

REFERENCE_POLICIES: Mapping[str, str] = {"PlanarCrane-v0": "zvd", "TowerCrane-v0": "mi_zvd"}
"""Per env, the classic shaper a summary compares every policy with, besides the baseline."""


def _csv_value(v: Any) -> Any:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return v


def write_csv(result: EvaluationResult, path: str | Path) -> Path:
    """Write the tidy table as CSV (floats at full precision, missing values empty)."""
    out = Path(path)
    with out.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(result.columns)
        for row in result.rows:
            writer.writerow([_csv_value(row[c]) for c in result.columns])
    return out


def _json_value(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, np.generic):
        return _json_value(v.item())
    return v


def write_json(result: EvaluationResult, path: str | Path) -> Path:
    """Write the tidy table as JSON: ``{"columns", "units", "policies", "rows"}``.

    ``rows`` is a list of records; non-finite floats become null.
    """
    out = Path(path)
    doc = {
        "columns": list(result.columns),
        "units": {c: UNITS.get(c, "rad" if "swing" in c else "") for c in result.columns},
        "policies": result.descriptions,
        "rows": [{c: _json_value(r[c]) for c in result.columns} for r in result.rows],
    }
    out.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    return out


def read_json(path: str | Path) -> EvaluationResult:
    """Read a table written by :func:`write_json`."""
    doc = json.loads(Path(path).read_text(encoding="utf-8"))
    return EvaluationResult(doc["rows"], doc["columns"], doc.get("policies"))


def _deg(x: float) -> float:
    return math.degrees(x)


def _fmt(x: float | None, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    if math.isinf(x):
        return "inf"
    if x == 0.0:
        return "0"
    return f"{x:.{digits}g}"


def _mean(result: EvaluationResult, column: str) -> float:
    v = result.values(column)
    return float(np.mean(v)) if v.size else math.nan


def _completed(result: EvaluationResult) -> str:
    """Share of the episodes whose move ended within the episode (``move_completed``), in %."""
    if "move_completed" not in result.columns:
        return "n/a"
    done = [bool(v) for v in result.column("move_completed") if v is not None]
    return f"{100.0 * sum(done) / len(done):.0f} %" if done else "n/a"


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


def summary_markdown(
    result: EvaluationResult,
    *,
    baseline: str = "unshaped",
    references: Mapping[str, str] | None = None,
    n_boot: int = 2000,
    seed: int = 0,
    notes: Sequence[str] = (),
    title: str = "Input-shaping comparison",
) -> str:
    """Markdown report of a table: per env and scenario set, in degrees.

    For each env: the policies, then per scenario set a table of the mean
    residual swing (deg) per policy and drive, its ratio to ``baseline``'s on
    the same episodes, the per-mode residuals where the env has several modes
    (the tower's radial and tangential), the peak swing (deg) and the move
    time (s); the residual swing against the frequency error (the robustness
    curve, with the nominal plant at 0 %); and the paired comparisons of
    each policy against ``baseline`` (mean difference with its bootstrap
    95 % interval, ratio of means). It ends with the best policy of each set
    (:func:`best_policy_table`) and the Pareto view of residual swing against
    move time (:func:`baselines.evaluation.pareto.pareto_markdown`).

    Parameters
    ----------
    result : EvaluationResult
        The table.
    baseline : str
        Policy the others are compared with (skipped where absent).
    references : mapping of str to str, optional
        Per env name, a second policy to compare every other one with, the
        classic shaper (default :data:`REFERENCE_POLICIES`: ZVD on the
        planar crane, MI-ZVD on the tower); skipped where absent.
    n_boot, seed : int
        Bootstrap resamples and seed of :func:`paired_comparison`.
    notes : sequence of str
        Bullet points under the title.
    title : str
        Top heading.
    """
    lines = [f"# {title}", ""]
    if notes:
        lines += [f"- {n}" for n in notes] + [""]
    for env_id in result.unique("env_id"):
        env_rows = result.select(env_id=env_id)
        lines += [f"## {env_name(env_id)}", ""]
        desc = result.descriptions.get(env_id, {})
        for p in env_rows.unique("policy"):
            lines.append(f"- `{p}`: {desc.get(p, '')}".rstrip(": "))
        lines.append("")
        modes = mode_columns(env_rows)
        drives = env_rows.unique("drive")
        policies = env_rows.unique("policy")
        for sset in env_rows.unique("scenario_set"):
            set_rows = env_rows.select(scenario_set=sset)
            scenarios = set_rows.unique("scenario")
            n_seeds = len(set_rows.unique("seed"))
            n_pairs = len({(r["scenario"], r["seed"]) for r in set_rows.rows})
            if len(scenarios) > 8:
                what = f"{len(scenarios)} scenarios ({scenarios[0]} to {scenarios[-1]})"
            else:
                what = f"Scenarios: {', '.join(scenarios)}"
            if n_pairs == len(scenarios):
                what += ", one episode each"
            else:
                what += f"; {n_seeds} seed(s) each"
            lines += [
                f"### {SCENARIO_SETS[sset].title if sset in SCENARIO_SETS else sset}",
                "",
                f"{what}. Means over them.",
                "",
            ]
            header = ["policy", "drive", "residual swing (deg)", f"ratio to {baseline}"]
            header += [c.replace("residual_swing_", "") + " residual (deg)" for c in modes]
            header += ["peak swing (deg)", "move time (s)", "moves completed"]
            body = []
            for d in drives:
                base = set_rows.select(drive=d, policy=baseline)
                base_mean = _mean(base, "residual_swing") if len(base) else math.nan
                for p in policies:
                    sub = set_rows.select(drive=d, policy=p)
                    if not len(sub):
                        continue
                    res = _mean(sub, "residual_swing")
                    row = [
                        f"`{p}`",
                        d,
                        _fmt(_deg(res)),
                        _fmt(ratio(res, base_mean)) if len(base) else "n/a",
                    ]
                    row += [_fmt(_deg(_mean(sub, c))) for c in modes]
                    row += [_fmt(_deg(_mean(sub, "peak_swing"))), f"{_mean(sub, 'move_time'):.2f}"]
                    row.append(_completed(sub))
                    body.append(row)
            lines += [*_table(header, body), ""]
            if sset in PER_SCENARIO_SETS:
                title = SCENARIO_SETS[sset].title if sset in SCENARIO_SETS else sset
                lines += _per_scenario_table(set_rows, title, drives, policies)
        if "frequency" in env_rows.unique("scenario_set"):
            lines += _robustness_table(env_rows, drives, policies)
        if baseline in policies:
            lines += _comparison_table(env_rows, drives, policies, baseline, n_boot, seed)
        reference = (REFERENCE_POLICIES if references is None else references).get(env_name(env_id))
        if reference is not None and reference != baseline and reference in policies:
            lines += _comparison_table(env_rows, drives, policies, reference, n_boot, seed)
    lines += best_policy_table(result, n_boot, seed)
    lines += pareto_markdown(pareto_points(result))
    return "\n".join(lines).rstrip() + "\n"


def headline_lines(result: EvaluationResult, baseline: str = "unshaped") -> list[str]:
    """Return the short summary of a table: one line per env, scenario set and drive.

    Each line names the best policy (lowest mean residual swing over the
    set's episodes), its mean residual swing (deg) and mean move time (s),
    ``baseline``'s mean residual swing on the same episodes (where it ran)
    and how many policies are on the Pareto front of residual swing against
    move time (:mod:`baselines.evaluation.pareto`).

    Parameters
    ----------
    result : EvaluationResult
        The table.
    baseline : str
        Policy quoted beside the best one (skipped where absent).
    """
    points = pareto_points(result)
    lines = []
    keys = list(dict.fromkeys((p.env_id, p.scenario_set, p.drive) for p in points))
    for env_id, sset, drive in keys:
        here = [p for p in points if (p.env_id, p.scenario_set, p.drive) == (env_id, sset, drive)]
        finite = [p for p in here if not math.isnan(p.residual)]
        if not finite:
            continue
        best = min(finite, key=lambda p: (p.residual, p.move_time, p.policy))
        base = next((p for p in here if p.policy == baseline), None)
        versus = f" ({baseline} {_fmt(_deg(base.residual))}°)" if base is not None else ""
        on_front = sum(p.on_front for p in here)
        lines.append(
            f"{env_name(env_id)}, {sset}, {drive} drive: best `{best.policy}`, "
            f"{_fmt(_deg(best.residual))}° mean residual swing{versus}, "
            f"{best.move_time:.2f} s mean move time; Pareto front {on_front} of {len(here)}"
        )
    return lines


def _robustness_table(
    env_rows: EvaluationResult, drives: Sequence[str], policies: Sequence[str]
) -> list[str]:
    freq = env_rows.select(scenario_set=("frequency", "nominal"))
    errors = sorted({float(e) for e in freq.column("frequency_error")})
    header = ["policy", "drive", *[f"{100 * e:+g} %" for e in errors]]
    body = []
    for d in drives:
        for p in policies:
            sub = freq.select(drive=d, policy=p)
            if not len(sub):
                continue
            cells = []
            for e in errors:
                at = sub.select(frequency_error=e)
                cells.append(_fmt(_deg(_mean(at, "residual_swing"))) if len(at) else "n/a")
            body.append([f"`{p}`", d, *cells])
    return [
        "### residual swing (deg) against natural-frequency error",
        "",
        "Plant frequency = (1 + error) x the nominal model's, by the cable length;"
        " 0 % is the nominal set.",
        "",
        *_table(header, body),
        "",
    ]


PER_SCENARIO_SETS = ("wind", "wide", "sensor")
"""Scenario sets whose summary shows each scenario in a column (:func:`_per_scenario_table`)."""


def _per_scenario_table(
    set_rows: EvaluationResult, title: str, drives: Sequence[str], policies: Sequence[str]
) -> list[str]:
    """Residual swing (deg), move time (s) and moves completed per policy and scenario."""
    scenarios = set_rows.unique("scenario")
    header = ["policy", "drive", *scenarios]
    body = []
    for d in drives:
        for p in policies:
            sub = set_rows.select(drive=d, policy=p)
            if not len(sub):
                continue
            cells = []
            for name in scenarios:
                at = sub.select(scenario=name)
                if not len(at):
                    cells.append("n/a")
                    continue
                res, time = _fmt(_deg(_mean(at, "residual_swing"))), _mean(at, "move_time")
                cells.append(f"{res} / {time:.1f} s / {_completed(at)}")
            body.append([f"`{p}`", d, *cells])
    return [
        f"### per scenario: {title}",
        "",
        "Mean residual swing (deg) / mean move time (s) / moves completed, over the seeds.",
        "",
        *_table(header, body),
        "",
    ]


def _comparison_table(
    env_rows: EvaluationResult,
    drives: Sequence[str],
    policies: Sequence[str],
    baseline: str,
    n_boot: int,
    seed: int,
) -> list[str]:
    header = [
        "policy",
        "drive",
        "scenario set",
        "pairs",
        "mean difference (deg)",
        "95 % CI (deg)",
        "ratio of means",
        "Wilcoxon p (Holm)",
        "verdict",
        "move time difference (s)",
    ]
    body = []
    for d in drives:
        for sset in env_rows.unique("scenario_set"):
            sub = env_rows.select(drive=d, scenario_set=sset)
            present = [p for p in policies if len(sub.select(policy=p))]
            tests = {t.policy_a: t for t in signed_rank_tests(sub, present, baseline)}
            for p in present:
                if p == baseline:
                    continue
                try:
                    c = paired_comparison(sub, p, baseline, n_boot=n_boot, seed=seed)
                except ValueError:
                    continue
                t = tests.get(p)
                time_diff = math.nan
                if "move_time" in sub.columns:
                    a_time, b_time = paired_values(sub, p, baseline, "move_time")
                    time_diff = float(np.mean(a_time - b_time)) if a_time.size else math.nan
                body.append(
                    [
                        f"`{p}`",
                        d,
                        sset,
                        str(c.n_pairs),
                        _fmt(_deg(c.mean_difference)),
                        _interval(c.n_pairs, c.ci_low, c.ci_high),
                        _fmt(c.ratio),
                        "n/a" if t is None else _fmt(t.p_holm, 2),
                        "n/a" if t is None else _verdict(t.verdict(), c.n_pairs),
                        f"{time_diff:+.2f}",
                    ]
                )
    return [
        f"### paired comparison against `{baseline}` (residual swing)",
        "",
        f"Same scenarios and seeds; difference = policy - {baseline}; percentile bootstrap"
        f" over the pairs ({n_boot} resamples, seed {seed}), an interval only over at least"
        f" {MIN_PAIRS} pairs; Wilcoxon signed-rank test of the pairs, Holm-corrected over the"
        " policies of each drive and set; verdict at 5 %; the move time difference is the"
        " mean over the same pairs.",
        "",
        *_table(header, body),
        "",
    ]


def _interval(n_pairs: int, low: float, high: float) -> str:
    """Return the bootstrap interval in degrees ("too few draws" under :data:`MIN_PAIRS`)."""
    if n_pairs < MIN_PAIRS:
        return "too few draws"
    return f"[{_fmt(_deg(low))}, {_fmt(_deg(high))}]"


def _verdict(verdict: str, n_pairs: int) -> str:
    """Return a signed-rank verdict in words (lower residual swing: better)."""
    if n_pairs < MIN_PAIRS and verdict == "no difference":
        return "too few draws"
    return {"lower": "better", "higher": "worse"}.get(verdict, verdict)


def best_policy_table(result: EvaluationResult, n_boot: int = 2000, seed: int = 0) -> list[str]:
    """Per env, drive and scenario set: the best policy and its margin over the runner-up.

    Best: the lowest mean residual swing over the set's episodes; the margin
    is the paired difference to the runner-up with its bootstrap interval
    (over at least :data:`MIN_PAIRS` pairs), and the Wilcoxon test of the best
    against every other policy of the set (Holm-corrected): how many it
    beats at 5 %.
    """
    header = [
        "env",
        "drive",
        "scenario set",
        "best",
        "residual (deg)",
        "runner-up",
        "residual (deg)",
        "difference (deg), 95 % CI",
        "beats (Wilcoxon, Holm, 5 %)",
    ]
    body = []
    for env_id in result.unique("env_id"):
        env_rows = result.select(env_id=env_id)
        for d in env_rows.unique("drive"):
            for sset in env_rows.unique("scenario_set"):
                sub = env_rows.select(drive=d, scenario_set=sset)
                means = {
                    p: _mean(sub.select(policy=p), "residual_swing") for p in sub.unique("policy")
                }
                ranked = sorted(means, key=lambda p: means[p])
                if len(ranked) < 2:
                    continue
                best, second = ranked[0], ranked[1]
                c = paired_comparison(sub, best, second, n_boot=n_boot, seed=seed)
                tests = signed_rank_tests(sub, ranked, best)
                beaten = sum(t.verdict() == "higher" for t in tests)
                diff = (
                    f"{_fmt(_deg(c.mean_difference))} {_interval(c.n_pairs, c.ci_low, c.ci_high)}"
                )
                body.append(
                    [
                        env_name(env_id),
                        d,
                        sset,
                        f"`{best}`",
                        _fmt(_deg(means[best])),
                        f"`{second}`",
                        _fmt(_deg(means[second])),
                        diff,
                        f"{beaten} of {len(tests)}",
                    ]
                )
    return [
        "## best policy per scenario set",
        "",
        "Lowest mean residual swing; the difference is best - runner-up on the same episodes"
        " (percentile bootstrap); the Wilcoxon column counts the policies whose residual swing"
        " the best one's is significantly below.",
        "",
        *_table(header, body),
        "",
    ]
