"""The comparison of ``crane-shaping compare``: run the suite, write the tables and plots.

:mod:`baselines.cli` parses the command's options and hands off here:
:func:`comparison_notes` writes the notes of the summary, :func:`run_comparison`
evaluates the policy specs on the scenarios (locally or on Ray) and writes
into the output folder:

``results.csv``, ``results.json``
    The tidy table (one row per policy, scenario and seed; SI units, rad).
``summary.md``
    The markdown summary (degrees): every table, the best policy of each set
    and the Pareto view.
``pareto.csv``
    The Pareto view of residual swing against move time per env, scenario
    set and drive (:mod:`baselines.evaluation.pareto`; degrees, seconds).
``traces_<env>.png``, ``robustness_<env>.png``, ``sensitivity_<env>.png``, ``pareto_<env>.png``
    The plots of :func:`baselines.plots.write_comparison_plots` (the ``plot``
    extra; skipped with a message without it).

On stdout it prints the headline only (:func:`baselines.evaluation.headline_lines`:
per env, scenario set and drive, the best policy and its figures, one line each);
the full tables stay in the files.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from baselines import plots as plotting
from baselines.evaluation import (
    ENVS,
    EvaluationResult,
    PolicySpec,
    Scenario,
    evaluate,
    headline_lines,
    pareto_points,
    summary_markdown,
    write_csv,
    write_json,
    write_pareto_csv,
)

__all__ = ["ComparisonRun", "comparison_notes", "run_comparison"]

_DRIVE_NOTES = {
    "ideal": "ideal (velocity follows the command at once)",
    "realistic": "realistic (the env's default acceleration-limited drive)",
}


@dataclass(frozen=True)
class ComparisonRun:
    """What :func:`run_comparison` computed and wrote.

    Attributes
    ----------
    result : EvaluationResult
        The table.
    summary : str
        The markdown summary (``summary.md``).
    files : list of Path
        Files written, in order.
    headline : list of str
        The short summary printed (:func:`baselines.evaluation.headline_lines`).
    """

    result: EvaluationResult
    summary: str
    files: list[Path]
    headline: list[str]


def comparison_notes(
    envs: Sequence[str], drives: Sequence[str], ei_vtol: float, seeds: int
) -> list[str]:
    """Return the bullet points of the comparison's summary.

    Parameters
    ----------
    envs : sequence of str
        Env ids of the comparison (their notes come from
        :data:`baselines.evaluation.ENVS`).
    drives : sequence of str
        ``"ideal"`` and/or ``"realistic"``.
    ei_vtol : float
        EI tolerance (fraction).
    seeds : int
        Seeds per scenario (0..seeds-1).
    """
    notes = [
        "Every policy is designed on the nominal model and run unchanged on each plant; "
        f"each seed (0..{seeds - 1}) draws one move, the same for every policy.",
        "Angles in degrees here; results.csv and results.json hold SI units (rad).",
    ]
    notes += [info.note for env_id, info in ENVS.items() if env_id in envs and info.note]
    notes.append(
        f"EI shapers designed with vtol = {ei_vtol:g} ({100 * ei_vtol:g} %): EI leaves "
        "vtol of the vibration at its design frequency (option --ei-vtol)."
    )
    notes.append("Drives: " + "; ".join(_DRIVE_NOTES[d] for d in drives) + ".")
    notes.append(
        "The shapers shape the motion each source drive makes from its raw reference "
        "(for an ideal drive, the reference itself), so a rate-limited drive can follow "
        "the shaped command (baselines.policies, shape='motion')."
    )
    return notes


def run_comparison(
    specs: Sequence[PolicySpec],
    scenarios: Sequence[Scenario],
    out: Path,
    *,
    notes: Sequence[str],
    drives: Sequence[str],
    ei_vtol: float,
    plots: bool = True,
    progress: bool = True,
    backend: str = "local",
    address: str | None = None,
) -> ComparisonRun:
    """Evaluate the specs on the scenarios, write the tables, the summary and the plots.

    Prints the headline on stdout once the files are written (one line per
    env, scenario set and drive: the best policy, its mean residual swing and
    move time; a message on stderr if the plots are skipped for want of
    matplotlib).

    Parameters
    ----------
    specs : sequence of PolicySpec
        The policies (baselines and plugins).
    scenarios : sequence of Scenario
        The episodes.
    out : Path
        Output folder (created if needed).
    notes : sequence of str
        Bullet points of the summary (:func:`comparison_notes`).
    drives : sequence of str
        Drives of the scenarios, for the plots.
    ei_vtol : float
        EI tolerance (fraction), for the sensitivity curves.
    plots : bool
        Write the PNG plots (needs matplotlib).
    progress : bool
        Progress bar on stderr.
    backend : {"local", "ray"}
        Where the episodes run (:func:`baselines.evaluation.evaluate`).
    address : str, optional
        With ``"ray"``: address of an existing Ray cluster (default: a local Ray).

    Returns
    -------
    ComparisonRun

    Raises
    ------
    ImportError
        With ``backend="ray"`` and no Ray (``MissingExtraError`` naming the extra).
    """
    if backend == "ray":
        from baselines.evaluation.ray_backend import ray_session, require_ray

        require_ray("--backend ray")
        with ray_session(address):
            result = evaluate(specs, scenarios, progress=progress, backend="ray")
    else:
        result = evaluate(specs, scenarios, progress=progress)
    out.mkdir(parents=True, exist_ok=True)
    files = [write_csv(result, out / "results.csv"), write_json(result, out / "results.json")]
    summary = summary_markdown(result, notes=notes)
    (out / "summary.md").write_text(summary, encoding="utf-8")
    files.append(out / "summary.md")
    files.append(write_pareto_csv(pareto_points(result), out / "pareto.csv"))
    if plots:
        if plotting.has_matplotlib():
            files += plotting.write_comparison_plots(
                result, specs, out, drives=drives, ei_vtol=ei_vtol
            )
        else:
            print(
                'matplotlib is not installed (pip install "crane-shaping[plot]"); '
                "skipping the plots",
                file=sys.stderr,
            )
    headline = headline_lines(result)
    print("Best policy per crane, scenario set and drive (lowest mean residual swing):")
    for line in headline:
        print(f"- {line}")
    return ComparisonRun(result, summary, files, headline)
