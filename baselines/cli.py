"""The ``crane-shaping`` command: argument parsing, and the hand-off to :mod:`baselines.comparison`.

``crane-shaping compare`` (also ``python -m baselines.cli compare``) runs
the default suite of :func:`baselines.evaluation.default_suite` on the
cranes of :data:`baselines.evaluation.ENVS` and the learned agents of the
``crane_shaping.policies`` plugins, shows a progress bar on stderr, writes
into the output folder ``results.csv``, ``results.json``, ``summary.md``,
``pareto.csv`` and the plots (:func:`baselines.comparison.run_comparison`) and
prints a headline: the best policy of each crane, scenario set and drive, one
line each, then the run time and, last, where the full tables are. The choices of ``--env``,
``--policies`` and ``--scenarios`` and their help come from the tables
(:data:`baselines.evaluation.ENVS`, :data:`baselines.shapers.SHAPER_TABLE`,
:data:`baselines.evaluation.SCENARIO_SETS`).

``--backend ray`` runs the episodes as Ray tasks (a local Ray, or the
cluster of ``--address``; the ``ray`` extra) and writes the same tables.

Unknown envs, policies or scenario sets end the command with a message
naming the allowed values and exit status 2.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from baselines.comparison import comparison_notes, run_comparison
from baselines.evaluation import (
    BACKENDS,
    DEFAULT_SCENARIO_SETS,
    DRIVES,
    ENV_ALIASES,
    ENVS,
    SCENARIO_SETS,
    default_policies,
    default_suite,
    plugin_policy_specs,
    policy_specs,
)
from baselines.shapers import DEFAULT_EI_VTOL, shaper_infos

__all__ = ["compare_main", "main"]


def _split(values: Sequence[str] | None) -> list[str] | None:
    """Flatten repeated and comma-separated option values, keeping their order."""
    if values is None:
        return None
    out: list[str] = []
    for v in values:
        out += [p.strip() for p in v.split(",") if p.strip()]
    return list(dict.fromkeys(out))


def _positive_int(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 1, got {text!r}")
    return n


def _vtol(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1), got {text!r}") from None
    if not 0.0 < v < 1.0:
        raise argparse.ArgumentTypeError(f"expected a number in (0, 1), got {text!r}")
    return v


def _help(text: str) -> str:
    return text.replace("%", "%%")


def _policies_help() -> str:
    offered = sorted({n for e in ENVS for n in policy_specs(e)})
    single = ", ".join(i.name for i in shaper_infos(inputs="single", compared=True))
    multi = ", ".join(i.name for i in shaper_infos(inputs="multi", compared=True))
    defaults = "; ".join(f"{i.short_name} {','.join(default_policies(e))}" for e, i in ENVS.items())
    drives = "; ".join(
        f"on {i.short_name}, {i.policy_note}" for i in ENVS.values() if i.policy_note
    )
    return _help(
        "analytical policies to compare, comma-separated or repeated (learned agents: "
        "--agents, --no-agents); each is run on the envs that offer it. Allowed: "
        f"{', '.join(offered)}. Single-input shapers: {single}; multi-input designs: {multi} "
        f"(baselines.shapers.SHAPER_TABLE). Default: {defaults} ({drives})"
    )


def _add_compare_arguments(parser: argparse.ArgumentParser) -> None:
    shorts = ", ".join(i.short_name for i in ENVS.values())
    parser.add_argument(
        "--env",
        action="append",
        metavar="ENV",
        help=f"crane to evaluate: {shorts}, or an env id ({', '.join(ENVS)}); repeatable or "
        f"comma-separated (default: {','.join(i.short_name for i in ENVS.values())})",
    )
    parser.add_argument("--policies", action="append", metavar="NAME", help=_policies_help())
    sets = "; ".join(f"{s.name}: {s.description}" for s in SCENARIO_SETS.values())
    parser.add_argument(
        "--scenarios",
        action="append",
        metavar="SET",
        help=_help(
            f"scenario sets, comma-separated or repeated, from {', '.join(SCENARIO_SETS)} "
            f"({sets}; default: {','.join(DEFAULT_SCENARIO_SETS)})"
        ),
    )
    parser.add_argument(
        "--seeds",
        type=_positive_int,
        default=5,
        metavar="N",
        help=(
            "seeds 0..N-1 per scenario; each seed draws one move (default 5: 20 pairs per "
            "frequency set, enough for an interval)"
        ),
    )
    parser.add_argument(
        "--drive",
        choices=(*DRIVES, "both"),
        default="both",
        help="ideal: velocity follows the command at once; realistic: the env's default "
        "acceleration-limited drive; both (default)",
    )
    parser.add_argument(
        "--ei-vtol",
        type=_vtol,
        default=DEFAULT_EI_VTOL,
        metavar="VTOL",
        help="vibration tolerance of the EI shapers (those with a vtol parameter), a fraction "
        f"(default {DEFAULT_EI_VTOL:g}: EI leaves vtol at its design frequency, so under 1 %%)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("results"),
        metavar="DIR",
        help="output folder for results.csv, results.json, summary.md, pareto.csv and the "
        "plots (default: results)",
    )
    parser.add_argument(
        "--agents",
        action="append",
        metavar="DIR",
        type=Path,
        help="learned agents' run folders (agents.train) to compare, repeatable "
        "(default: the shipped agents in agents/models, if the train extra is installed); "
        "loaded without unpickling (a folder whose statistics are a pickle is refused)",
    )
    parser.add_argument(
        "--no-agents", action="store_true", help="compare the analytical policies only"
    )
    parser.add_argument("--no-plots", action="store_true", help="do not write the PNG plots")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    parser.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help="where the episodes run: local (this process, default) or ray (Ray tasks on a "
        'local Ray, or on the cluster of --address; needs pip install "crane-shaping[ray]"); '
        "both give the same tables",
    )
    parser.add_argument(
        "--address",
        default=None,
        metavar="ADDR",
        help="with --backend ray: address of an existing Ray cluster (e.g. auto, "
        "ray://HOST:10001); default: start a local Ray",
    )


_DESCRIPTION = (
    "Compare shaped-command policies on the planar and tower cranes: residual payload swing "
    "on the nominal plant and under plant errors, with paired bootstrap comparisons against "
    "the unshaped command."
)


def _compare_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog=prog, description=_DESCRIPTION)
    _add_compare_arguments(parser)
    return parser


def _resolve(
    args: argparse.Namespace, parser: argparse.ArgumentParser
) -> tuple[list[str], list[str] | None, list[str], list[str]]:
    env_names = _split(args.env) or [i.short_name for i in ENVS.values()]
    unknown = [e for e in env_names if e not in ENV_ALIASES]
    if unknown:
        parser.error(
            f"unknown env {', '.join(map(repr, unknown))}; allowed: {', '.join(ENV_ALIASES)}"
        )
    envs = list(dict.fromkeys(ENV_ALIASES[e] for e in env_names))
    policies = _split(args.policies)
    if policies is not None:
        offered = sorted({n for e in envs for n in policy_specs(e)})
        bad = [p for p in policies if p not in offered]
        if bad or not policies:
            parser.error(
                f"unknown policy {', '.join(map(repr, bad))} for "
                f"{', '.join(ENVS[e].short_name for e in envs)}; allowed: {', '.join(offered)}"
            )
    sets = _split(args.scenarios) or list(DEFAULT_SCENARIO_SETS)
    bad_sets = [s for s in sets if s not in SCENARIO_SETS]
    if bad_sets:
        parser.error(
            f"unknown scenario set {', '.join(map(repr, bad_sets))}; allowed: "
            f"{', '.join(SCENARIO_SETS)}"
        )
    drives = list(DRIVES) if args.drive == "both" else [args.drive]
    return envs, policies, sets, drives


def _run_compare(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    t0 = time.perf_counter()
    if args.address is not None and args.backend != "ray":
        parser.error("--address needs --backend ray")
    envs, policies, sets, drives = _resolve(args, parser)
    specs, scenarios = default_suite(
        envs,
        policies=policies,
        scenario_sets=sets,
        seeds=args.seeds,
        drives=drives,
        ei_vtol=args.ei_vtol,
    )
    if not args.no_agents:
        try:
            learned, plugin_notes = plugin_policy_specs(args.agents)
        except (ImportError, ValueError) as exc:
            parser.error(f"--agents: {exc}")
        specs += [s for s in learned if any(s.applies_to(e) for e in envs)]
        for note in plugin_notes:
            print(note, file=sys.stderr)
    run = run_comparison(
        specs,
        scenarios,
        args.out,
        notes=comparison_notes(envs, drives, args.ei_vtol, args.seeds),
        drives=drives,
        ei_vtol=args.ei_vtol,
        plots=not args.no_plots,
        progress=not args.no_progress,
        backend=args.backend,
        address=args.address,
    )
    elapsed = time.perf_counter() - t0
    print(f"total run time: {elapsed:.1f} s ({len(run.result)} episodes)")
    from crane_envs.bench.machine import machine_caption

    print(machine_caption())
    tables = [p.name for p in run.files if p.suffix != ".png"]
    pngs = [p.name for p in run.files if p.suffix == ".png"]
    print(
        f"Full tables in {args.out}/: {', '.join(tables)} (every table: summary.md)"
        + (f"; plots: {', '.join(pngs)}" if pngs else "")
    )
    return 0


def compare_main(argv: Sequence[str] | None = None, prog: str = "crane-shaping compare") -> int:
    """Run the comparison command with the arguments ``argv`` (default ``sys.argv[1:]``).

    Returns
    -------
    int
        Exit status 0, or 2 for a missing extra; bad options raise
        ``SystemExit(2)`` after a message on stderr.
    """
    from crane_envs.extras import entry_point

    def run(argv: Sequence[str] | None) -> int:
        parser = _compare_parser(prog)
        return _run_compare(parser.parse_args(argv), parser)

    return int(entry_point(prog)(run)(argv))


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``crane-shaping``: ``crane-shaping compare [options]``.

    Returns
    -------
    int
        Exit status 0, or 2 for a missing extra (one line on stderr, see
        :func:`crane_envs.extras.entry_point`); bad options raise
        ``SystemExit(2)`` after a message on stderr.
    """
    from crane_envs.extras import entry_point

    return int(entry_point("crane-shaping")(_main)(argv))


def _main(argv: Sequence[str] | None) -> int:
    parser = argparse.ArgumentParser(
        prog="crane-shaping",
        description="Input shaping for cranes: the comparison of the baseline policies.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    compare = sub.add_parser(
        "compare",
        help="run the comparison of the shaped-command policies (residual swing)",
        description=_DESCRIPTION,
    )
    _add_compare_arguments(compare)
    args = parser.parse_args(argv)
    if args.command is None:  # no command: say what there is
        parser.print_help()
        return 0
    return _run_compare(args, compare)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
