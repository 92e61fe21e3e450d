"""The reproduction command: run every section, check the claims, write ``claims.md`` and figures.

:func:`reproduce` runs the sections in the order of the paper
(:mod:`~baselines.reproduction.two_mass`'s episodes serve Secs. I-III, IV-A
and V; then the beam, Sec. IV-B, and the tower crane, Sec. IV-C), writes
``claims.md`` and, with matplotlib, the figures; :func:`main` is
``crane-shaping-reproduce``.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

from baselines import plots as plotting
from baselines.reproduction import beam, mi_zvd, tower, two_mass, vector_diagrams
from baselines.reproduction.claims import Claim, claims_markdown, claims_table
from baselines.reproduction.episodes import EpisodeTrace
from crane_envs.extras import entry_point

__all__ = ["Reproduction", "main", "reproduce"]

_T = TypeVar("_T")


@dataclass
@dataclass
class Reproduction:
    """What :func:`reproduce` measured and wrote.

    Attributes
    ----------
    claims : list of Claim
        In the order of the paper.
    traces : dict of str to EpisodeTrace
        Every episode run, keyed ``"<section>.<run>"`` (``"fig7.mi_zv"``,
        ``"tower.ideal.unshaped"``, ...).
    files : list of Path
        Files written (``claims.md`` and the figures).
    timings : dict of str to float
        Wall-clock time of each part (s) and ``"total"``.
    """

    claims: list[Claim]
    traces: dict[str, EpisodeTrace]
    files: list[Path]
    timings: dict[str, float]

    def claim(self, key: str) -> Claim:
        """Return the claim with ``key`` (``KeyError`` naming the known keys if absent)."""
        for c in self.claims:
            if c.key == key:
                return c
        raise KeyError(f"unknown claim {key!r}; known: {[c.key for c in self.claims]}")

    @property
    def required_hold(self) -> bool:
        """Whether every required claim holds (the tested ones are reported, not required)."""
        return all(c.holds for c in self.claims if c.required)


def reproduce(
    out: str | Path = "reproduction",
    *,
    plots: bool = True,
    realistic: bool = True,
    verbose: bool = False,
) -> Reproduction:
    """Run every experiment, check the claims and write ``claims.md`` and the figures.

    Parameters
    ----------
    out : str or Path
        Output folder (created if needed).
    plots : bool
        Write the PNG figures (needs matplotlib; skipped with a message
        without it).
    realistic : bool
        Also run the tower crane with its realistic (acceleration-limited)
        drives and report those claims.
    verbose : bool
        Print each part's run time as it ends.

    Returns
    -------
    Reproduction
    """
    t_start = time.perf_counter()
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    timings: dict[str, float] = {}

    def timed(name: str, fn: Callable[[], _T]) -> _T:
        t0 = time.perf_counter()
        value = fn()
        timings[name] = time.perf_counter() - t0
        if verbose:
            print(f"{name}: {timings[name]:.1f} s", file=sys.stderr)
        return value

    def two_mass_part() -> tuple[two_mass.TwoMassRuns, list[Claim], list[Claim], list[Claim]]:
        runs = two_mass.run_two_mass()
        return runs, vector_diagrams.claims(runs), two_mass.claims(runs), mi_zvd.claims(runs)

    def beam_part() -> tuple[beam.BeamRuns, list[Claim]]:
        runs = beam.run_beam()
        return runs, beam.claims(runs)

    drives = ("ideal", "realistic") if realistic else ("ideal",)

    def tower_part() -> tuple[tower.TowerRuns, list[Claim]]:
        runs = tower.run_tower(drives)
        return runs, tower.claims(runs)

    two, vector_claims, fig7_claims, mi_zvd_claims = timed(
        "two-mass (Figs. 1-7, 13-15)", two_mass_part
    )
    beam_runs, beam_claims = timed("beam (Fig. 9)", beam_part)
    tower_runs, tower_claims = timed("tower (Figs. 11-12)", tower_part)

    # in the order of the paper: Secs. I-III, IV-A, IV-B, IV-C, V
    claims = [*vector_claims, *fig7_claims, *beam_claims, *tower_claims, *mi_zvd_claims]
    traces = {f"two_mass.{k}": v for k, v in two.traces.items()}
    traces.update({f"beam.{k}": v for k, v in beam_runs.traces.items()})
    traces.update({f"tower.{k}": v for k, v in tower_runs.traces.items()})

    files = [folder / "claims.md"]
    files[0].write_text(claims_markdown(claims), encoding="utf-8")
    if plots:
        if not plotting.has_matplotlib():
            print(
                'matplotlib is not installed (pip install "crane-shaping[plot]"); '
                "skipping the figures",
                file=sys.stderr,
            )
        else:
            t0 = time.perf_counter()
            files += vector_diagrams.figures(two, folder)
            files += two_mass.figures(two, folder)
            files += beam.figures(beam_runs, folder)
            files += tower.figures(tower_runs, folder)
            files += mi_zvd.figures(two, folder)
            timings["figures"] = time.perf_counter() - t0
    timings["total"] = time.perf_counter() - t_start
    return Reproduction(claims, traces, files, timings)


@entry_point("crane-shaping-reproduce")
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``crane-shaping-reproduce``.

    Returns
    -------
    int
        0 if every required claim holds, else 1 (tested claims do not count); bad options
        raise ``SystemExit(2)`` after a message on stderr.
    """
    parser = argparse.ArgumentParser(
        prog="crane-shaping-reproduce",
        description="Reproduce the figures of the multi-input shaping paper on the envs and "
        "check its claims (writes claims.md and PNG figures).",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("reproduction"),
        metavar="DIR",
        help="output folder (default: reproduction)",
    )
    parser.add_argument("--no-plots", action="store_true", help="do not write the figures")
    parser.add_argument(
        "--ideal-only",
        action="store_true",
        help="run the tower crane with the ideal drive only (skip the realistic drive)",
    )
    args = parser.parse_args(argv)
    result = reproduce(args.out, plots=not args.no_plots, realistic=not args.ideal_only)
    print(claims_table(result.claims))
    print()
    print(
        f"wrote {len(result.files)} files into {args.out}/: "
        + ", ".join(p.name for p in result.files)
    )
    parts = ", ".join(f"{k} {v:.1f} s" for k, v in result.timings.items() if k != "total")
    print(f"total run time: {result.timings['total']:.1f} s ({parts})")
    rows = {c.key: i for i, c in enumerate(result.claims, 1)}
    failed = [c.key for c in result.claims if c.required and not c.holds]
    tested = [c.key for c in result.claims if not c.required and not c.holds]
    n_req = sum(c.required for c in result.claims)
    print(
        f"required claims: {n_req - len(failed)} of {n_req} hold"
        + (f"; tested statements of the paper that do not hold on the envs (reported, not "
           f"required): {', '.join(f'row {rows[k]} ({k})' for k in tested)}" if tested else "")
    )  # fmt: skip
    if failed:
        print(
            "required claims that do not hold: "
            + ", ".join(f"row {rows[k]} ({k})" for k in failed)
            + " (exit status 1)",
            file=sys.stderr,
        )
        return 1
    return 0
