"""The ``crane-shaping`` command; ``crane-shaping compare`` runs the comparison.

``crane-shaping compare`` (also ``python -m baselines.evaluate``) runs the
default suite of :func:`baselines.evaluate.default_suite` on the planar and
tower cranes, shows a progress bar on stderr, prints the markdown summary and
writes into the output folder:

``results.csv``, ``results.json``
    The tidy table (one row per policy, scenario and seed; SI units, rad).
``summary.md``
    The printed summary (degrees).
``traces_<env>.png``, ``robustness_<env>.png``, ``sensitivity_<env>.png``
    Payload swing of each policy on one move (nominal plant, seed 0); the
    residual swing against the natural-frequency error (robustness curve);
    the single-input shapers' sensitivity curves with the measured ratios to
    the unshaped residual (ideal drive) on top. Needs matplotlib (the
    ``plot`` extra); without it the plots are skipped with a message.

``--backend ray`` runs the episodes as Ray tasks (a local Ray, or the
cluster of ``--address``; the ``ray`` extra) and writes the same tables.

Unknown envs, policies or scenario sets end the command with a message
naming the allowed values and exit status 2.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from baselines import evaluate as ev

__all__ = ["ENV_ALIASES", "compare_main", "main", "write_plots"]

ENV_ALIASES: dict[str, str] = {
    "planar": ev.PLANAR_ID,
    "tower": ev.TOWER_ID,
    "PlanarCrane-v0": ev.PLANAR_ID,
    "TowerCrane-v0": ev.TOWER_ID,
    ev.PLANAR_ID: ev.PLANAR_ID,
    ev.TOWER_ID: ev.TOWER_ID,
}
"""Names ``--env`` accepts, and the env id each stands for."""

_SHORT = {ev.PLANAR_ID: "planar", ev.TOWER_ID: "tower"}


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


def _add_compare_arguments(parser: argparse.ArgumentParser) -> None:
    all_policies = sorted({n for f in (ev.planar_policy_specs, ev.tower_policy_specs) for n in f()})
    parser.add_argument(
        "--env",
        action="append",
        metavar="ENV",
        help="crane to evaluate: planar, tower, or an env id (crane_envs/PlanarCrane-v0, "
        "crane_envs/TowerCrane-v0); repeatable or comma-separated (default: both)",
    )
    parser.add_argument(
        "--policies",
        action="append",
        metavar="NAME",
        help="analytical policies to compare, comma-separated or repeated (learned agents: "
        "--agents, --no-agents); each is run on the envs "
        f"that offer it. Allowed: {', '.join(all_policies)}. Default: planar "
        f"{','.join(ev.DEFAULT_POLICIES[ev.PLANAR_ID])}; tower "
        f"{','.join(ev.DEFAULT_POLICIES[ev.TOWER_ID])} (on the tower, unshaped is the "
        "base alone, zv/zvd/... shape the base, mi_zv/solver/robust_slew slew the jib to "
        "compensate)",
    )
    parser.add_argument(
        "--scenarios",
        action="append",
        metavar="SET",
        help=f"scenario sets, comma-separated or repeated, from {', '.join(ev.SCENARIO_SETS)}: "
        "the nominal plant; natural-frequency errors -20, -10, +10, +20 %% (by cable "
        "length); payload mass x0.5, x2; damping 0, 0.02, 0.05; an initial swing of 2 "
        "and 5 deg (default: nominal,frequency)",
    )
    parser.add_argument(
        "--seeds",
        type=_positive_int,
        default=3,
        metavar="N",
        help="seeds 0..N-1 per scenario; each seed draws one move (default 3)",
    )
    parser.add_argument(
        "--drive",
        choices=("ideal", "realistic", "both"),
        default="both",
        help="ideal: velocity follows the command at once; realistic: the env's default "
        "acceleration-limited drive; both (default)",
    )
    parser.add_argument(
        "--ei-vtol",
        type=_vtol,
        default=ev.DEFAULT_EI_VTOL,
        metavar="VTOL",
        help="vibration tolerance of the EI shapers, a fraction (default "
        f"{ev.DEFAULT_EI_VTOL:g}: EI leaves vtol at its design frequency, so under 1 %%)",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("results"),
        metavar="DIR",
        help="output folder for results.csv, results.json, summary.md and the plots "
        "(default: results)",
    )
    parser.add_argument(
        "--agents",
        action="append",
        metavar="DIR",
        type=Path,
        help="learned agents' run folders (agents.train) to compare, repeatable "
        "(default: the shipped agents in agents/models, if the train extra is installed); "
        "SB3 archives may carry pickled objects: trusted folders only",
    )
    parser.add_argument(
        "--no-agents", action="store_true", help="compare the analytical policies only"
    )
    parser.add_argument("--no-plots", action="store_true", help="do not write the PNG plots")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    parser.add_argument(
        "--backend",
        choices=ev.BACKENDS,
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


def _compare_parser(prog: str) -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=prog,
        description="Compare shaped-command policies on the planar and tower cranes: "
        "residual payload swing on the nominal plant and under plant errors, with paired "
        "bootstrap comparisons against the unshaped command.",
    )
    _add_compare_arguments(parser)
    return parser


def _resolve(
    args: argparse.Namespace, parser: argparse.ArgumentParser
) -> tuple[list[str], list[str] | None, list[str], list[str]]:
    env_names = _split(args.env) or ["planar", "tower"]
    unknown = [e for e in env_names if e not in ENV_ALIASES]
    if unknown:
        parser.error(
            f"unknown env {', '.join(map(repr, unknown))}; allowed: {', '.join(ENV_ALIASES)}"
        )
    envs = list(dict.fromkeys(ENV_ALIASES[e] for e in env_names))
    policies = _split(args.policies)
    if policies is not None:
        tables = {ev.PLANAR_ID: ev.planar_policy_specs, ev.TOWER_ID: ev.tower_policy_specs}
        offered = sorted({n for e in envs for n in tables[e]()})
        bad = [p for p in policies if p not in offered]
        if bad or not policies:
            parser.error(
                f"unknown policy {', '.join(map(repr, bad))} for "
                f"{', '.join(_SHORT[e] for e in envs)}; allowed: {', '.join(offered)}"
            )
    sets = _split(args.scenarios) or ["nominal", "frequency"]
    bad_sets = [s for s in sets if s not in ev.SCENARIO_SETS]
    if bad_sets:
        parser.error(
            f"unknown scenario set {', '.join(map(repr, bad_sets))}; allowed: "
            f"{', '.join(ev.SCENARIO_SETS)}"
        )
    drives = ["ideal", "realistic"] if args.drive == "both" else [args.drive]
    return envs, policies, sets, drives


def _notes(envs: Sequence[str], drives: Sequence[str], ei_vtol: float, seeds: int) -> list[str]:
    notes = [
        "Every policy is designed on the nominal model and run unchanged on each plant; "
        f"each seed (0..{seeds - 1}) draws one move, the same for every policy.",
        "Angles in degrees here; results.csv and results.json hold SI units (rad).",
    ]
    if ev.PLANAR_ID in envs:
        notes.append(
            "PlanarCrane-v0: cable 1 m, payload 1 kg, no damping; the policy drives the trolley."
        )
    if ev.TOWER_ID in envs:
        notes.append(
            "TowerCrane-v0: cable 1.245 m, trolley radius 0.8 m, jib along +x, the base "
            "travels perpendicular to it (along y) at up to 0.2 m/s."
        )
    notes.append(
        f"EI shapers designed with vtol = {ei_vtol:g} ({100 * ei_vtol:g} %): EI leaves "
        "vtol of the vibration at its design frequency (option --ei-vtol)."
    )
    labels = {
        "ideal": "ideal (velocity follows the command at once)",
        "realistic": "realistic (the env's default acceleration-limited drive)",
    }
    notes.append("Drives: " + "; ".join(labels[d] for d in drives) + ".")
    notes.append(
        "The shapers shape the motion each source drive makes from its raw reference "
        "(for an ideal drive, the reference itself), so a rate-limited drive can follow "
        "the shaped command (baselines.policies, shape='motion')."
    )
    return notes


# ------------------------------------------------------------------ plots
def _matplotlib() -> Any:
    try:
        import matplotlib
    except ImportError:
        return None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _nominal_scenario(env_id: str, drive: str) -> ev.Scenario:
    return ev.nominal_scenarios(env_id, (0,), env_kwargs=ev.DRIVES[drive])[0]


def _curve(result: ev.EvaluationResult, column: str = "residual_swing") -> tuple[Any, Any]:
    freq = result.select(scenario_set=("frequency", "nominal"))
    errors = sorted({float(e) for e in freq.column("frequency_error")})
    means = [float(np.mean(freq.select(frequency_error=e).values(column))) for e in errors]
    return np.array(errors), np.array(means)


def write_plots(
    result: ev.EvaluationResult,
    specs: Sequence[ev.PolicySpec],
    out: Path,
    *,
    drives: Sequence[str],
    ei_vtol: float,
) -> list[Path]:
    """Write the PNG plots of a comparison into ``out``; return their paths.

    Parameters
    ----------
    result : EvaluationResult
        The comparison's table.
    specs : sequence of PolicySpec
        Its policies (rebuilt for the traces).
    out : Path
        Output folder.
    drives : sequence of str
        Drives of the comparison (``"ideal"``, ``"realistic"``).
    ei_vtol : float
        EI tolerance (fraction), for the sensitivity curves.

    Raises
    ------
    ImportError
        Without matplotlib.
    """
    plt = _matplotlib()
    if plt is None:
        raise ImportError('plotting needs matplotlib: pip install "crane-shaping[plot]"')
    from baselines import plots
    from baselines.shapers import SHAPERS

    written: list[Path] = []
    for env_id in result.unique("env_id"):
        short = _SHORT.get(env_id, ev._env_name(env_id))
        env_rows = result.select(env_id=env_id)
        env_specs = [s for s in specs if s.applies_to(env_id)]
        names = env_rows.unique("policy")
        env_specs = [s for s in env_specs if s.name in names]

        # swing traces of each policy on one move
        modes = [c.removeprefix("residual_swing_") for c in ev._mode_columns(env_rows)]
        n_rows = max(1, len(modes))
        fig, axes = plt.subplots(
            n_rows, len(drives), figsize=(6 * len(drives), 3.6 * n_rows), squeeze=False
        )
        for j, d in enumerate(drives):
            traces = ev.record_traces(env_specs, _nominal_scenario(env_id, d))
            for i in range(n_rows):
                ax = axes[i][j]
                data: dict[str, tuple[Any, Any]] = {}
                for n, r in traces.items():
                    amp = r.mode_swings[modes[i]] if modes else r.swing_amplitude
                    data[n] = (r.time, amp)
                label = f"{modes[i]} swing" if modes else "swing"
                plots.plot_swing_traces(data, log=True, ax=ax)
                ax.set_title(f"{ev._env_name(env_id)}, {d} drive: {label} (nominal, seed 0)")
        fig.tight_layout()
        path = out / f"traces_{short}.png"
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)

        # robustness curves
        if "frequency" in env_rows.unique("scenario_set"):
            fig, axes = plt.subplots(1, len(drives), figsize=(6 * len(drives), 4), squeeze=False)
            for j, d in enumerate(drives):
                ax = axes[0][j]
                curves = {p: _curve(env_rows.select(drive=d, policy=p)) for p in names}
                plots.plot_robustness_curves(curves, ax=ax)
                ax.set_title(f"{ev._env_name(env_id)}, {d} drive: residual swing")
            fig.tight_layout()
            path = out / f"robustness_{short}.png"
            fig.savefig(path, dpi=100)
            plt.close(fig)
            written.append(path)

        # sensitivity curves of the single-input shapers, with measured ratios
        shaper_names = [n for n in names if n in SHAPERS]
        if shaper_names:
            env = ev.make_env(env_id, **dict(env_specs[0].env_kwargs))
            try:
                model = env.unwrapped.modal_model()
            finally:
                env.close()
            k = int(np.argmin(model.frequencies))
            omega, zeta = float(model.frequencies[k]), float(model.damping_ratios[k])
            shapers = {
                n: SHAPERS[n](omega, zeta, **ev._shaper_kwargs(n, ei_vtol)) for n in shaper_names
            }
            fig, ax = plt.subplots(figsize=(7, 4.5))
            has_ei = any(ev._shaper_kwargs(n, ei_vtol) for n in shaper_names)
            plots.plot_sensitivity_curves(
                shapers,
                omega,
                zeta,
                ratio_range=(0.5, 1.5),
                vtol=ei_vtol if has_ei else None,
                ax=ax,
            )
            colors = {ln.get_label(): ln.get_color() for ln in ax.get_lines()}
            ideal = env_rows.select(drive="ideal")
            if "unshaped" in names and "frequency" in ideal.unique("scenario_set"):
                _, base = _curve(ideal.select(policy="unshaped"))
                for n in shaper_names:
                    e_n, res = _curve(ideal.select(policy=n))
                    with np.errstate(divide="ignore", invalid="ignore"):
                        ratio = np.where(base > 0.0, res / base, np.nan)
                    ax.plot(1.0 + e_n, 100.0 * ratio, "o", color=colors.get(n), markersize=5)
                ax.plot([], [], "o", color="0.3", label="simulated, ideal drive")
                ax.legend()
            ax.axvspan(0.8, 1.2, color="0.9", zorder=0)
            ax.set_title(
                f"{ev._env_name(env_id)}: sensitivity curves at "
                f"{omega / (2 * math.pi):.3f} Hz (shaded: the ±20 % tested)"
            )
            fig.tight_layout()
            path = out / f"sensitivity_{short}.png"
            fig.savefig(path, dpi=100)
            plt.close(fig)
            written.append(path)
    return written


# ------------------------------------------------------------------ commands
def _run_compare(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    t0 = time.perf_counter()
    if args.address is not None and args.backend != "ray":
        parser.error("--address needs --backend ray")
    envs, policies, sets, drives = _resolve(args, parser)
    specs, scenarios = ev.default_suite(
        envs,
        policies=policies,
        scenario_sets=sets,
        seeds=args.seeds,
        drives=drives,
        ei_vtol=args.ei_vtol,
    )
    plugin_notes: list[str] = []
    if not args.no_agents:
        try:
            learned, plugin_notes = ev.plugin_policy_specs(args.agents)
        except (ImportError, ValueError) as exc:
            parser.error(f"--agents: {exc}")
        specs += [s for s in learned if any(s.applies_to(e) for e in envs)]
    for note in plugin_notes:
        print(note, file=sys.stderr)
    if args.backend == "ray":
        from baselines.distributed import ray_session, require_ray

        require_ray("--backend ray")  # a MissingExtraError, printed by entry_point
        with ray_session(args.address):
            result = ev.evaluate(specs, scenarios, progress=not args.no_progress, backend="ray")
    else:
        result = ev.evaluate(specs, scenarios, progress=not args.no_progress)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    written = [
        ev.write_csv(result, out / "results.csv"),
        ev.write_json(result, out / "results.json"),
    ]
    notes = _notes(envs, drives, args.ei_vtol, args.seeds)
    summary = ev.summary_markdown(result, notes=notes)
    (out / "summary.md").write_text(summary, encoding="utf-8")
    written.append(out / "summary.md")
    print(summary)
    if not args.no_plots:
        if _matplotlib() is None:
            print(
                'matplotlib is not installed (pip install "crane-shaping[plot]"); '
                "skipping the plots",
                file=sys.stderr,
            )
        else:
            written += write_plots(result, specs, out, drives=drives, ei_vtol=args.ei_vtol)
    print(f"wrote {len(written)} files into {out}/: {', '.join(p.name for p in written)}")
    elapsed = time.perf_counter() - t0
    print(f"total run time: {elapsed:.1f} s ({len(result)} episodes)")
    from crane_envs.machine import machine_caption

    print(machine_caption())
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
    from crane_envs.extras import entry_point  # here: importing cli loads no crane_envs

    return int(entry_point("crane-shaping")(_main)(argv))


def _main(argv: Sequence[str] | None) -> int:
    parser = argparse.ArgumentParser(
        prog="crane-shaping",
        description="Input shaping for cranes: the comparison of the baseline policies.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    compare = sub.add_parser(
        "compare",
        help="run the comparison of the shaped-command policies (residual swing)",
        description=_compare_parser("crane-shaping compare").description,
    )
    _add_compare_arguments(compare)
    args = parser.parse_args(argv)
    return _run_compare(args, compare)


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
