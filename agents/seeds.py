r"""Many seeds, honest statistics: interquartile means with stratified bootstrap intervals.

Run ``python -m agents.seeds --out DIR [--runs RUNS]`` (the ``train``
extra; ``--help`` for the options). For every variant (:data:`VARIANTS`: an algorithm, a crane
env and the config overrides that make the variant) it trains ``--seeds``
agents with :func:`agents.train.train` (seeds ``0..K-1``, into ``RUNS``,
default ``runs/seeds``; a run folder that already holds a ``model.zip`` is
kept, so an interrupted study resumes),
evaluates each on held-out moves (the move seeds :data:`EVAL_SEEDS`, which
no training env draws) of the nominal plant and natural-frequency errors of
-20, -10, +10, +20 % (cable length) on the drive it trained on, and reports
in ``DIR``:

* ``iqm.md`` and ``iqm.csv``: per variant, the interquartile mean (IQM: the
  mean of the middle 50 %, :func:`iqm`) of the residual swing (deg) and of
  the move time (s) over all seeds x plants, each with a 95 % stratified
  bootstrap interval (:func:`stratified_bootstrap_ci`: seeds resampled
  within each plant, as rliable does, through :func:`scipy.stats.bootstrap`),
  the best, median and worst seed (each seed's mean over the plants), and,
  on the same episodes, the analytical baseline (ZVD, MI-ZVD) and the
  shipped agent of the same kind where there is one;
* ``scores.csv``: every (variant, seed, plant) score;
* ``learning_curves.png``: the IQM over seeds of the training-time
  evaluation (each run's residual swing and move time on 4 episodes of its
  training band, the same episodes at each of its evaluations), with a
  bootstrap band;
* ``profiles.png``: performance profiles, the fraction of (seed, plant)
  runs whose residual swing is at most :math:`\tau`, with bootstrap bands.

A score is the mean over a plant's held-out moves; the bootstrap treats each
plant as a task with its own seeds (Agarwal et al., *Deep reinforcement
learning at the edge of the statistical precipice*, NeurIPS 2021).
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import json
import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from crane_envs.bench.machine import machine_caption
from crane_envs.extras import entry_point

__all__ = [
    "ERRORS",
    "EVAL_SEEDS",
    "VARIANTS",
    "Variant",
    "iqm",
    "main",
    "performance_profile",
    "stratified_bootstrap_ci",
]

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"

ERRORS = (-0.2, -0.1, 0.0, 0.1, 0.2)
"""Natural-frequency errors of the evaluation plants (fraction; cable length)."""
EVAL_SEEDS = (9001, 9002, 9003, 9004)
"""Move seeds of the evaluation episodes (per plant)."""


@dataclass(frozen=True)
class Variant:
    """One (algorithm, env, variant) of the seed study.

    Parameters
    ----------
    algo : str
        ``"ppo"``, ``"sac"`` or ``"td3"``.
    env_id : str
        The crane env.
    hyperparams : mapping
        Overrides of the algorithm's config for this env (``agents/hyperparams``).
    baseline : str
        The analytical policy reported beside it.
    description : str
        One line for the table.
    shipped : str or None
        The shipped agent of the same kind (a folder of ``agents/models``),
        evaluated on the same episodes, or None.
    """

    algo: str
    env_id: str
    hyperparams: Mapping[str, Any] = field(default_factory=dict)
    baseline: str = "zvd"
    description: str = ""
    shipped: str | None = None


_PLANAR_RESIDUAL = {"base": "zvd", "scale": 0.3, "deadband": 0.01, "window": 0.4}
VARIANTS: dict[str, Variant] = {
    "planar-ppo-residual": Variant(
        "ppo",
        PLANAR,
        {},
        "zvd",
        "PPO correcting ZVD after its command (0.4 s window)",
        "planar-ppo-residual",
    ),
    "tower-ppo-residual": Variant(
        "ppo",
        TOWER,
        {},
        "mi_zvd",
        "PPO correcting robust_slew after its command (1.5 s)",
        "tower-ppo-residual",
    ),
    "planar-sac-residual": Variant(
        "sac",
        PLANAR,
        {
            "residual": _PLANAR_RESIDUAL,
            "n_envs": 32,
            "n_timesteps": 150_000,
            "normalize": True,
            "train_freq": 1,
            "gradient_steps": 4,
            "learning_starts": 4096,
        },
        "zvd",
        "SAC correcting ZVD after its command (0.4 s window)",
    ),
    "planar-ppo-pure": Variant(
        "ppo",
        PLANAR,
        {
            "residual": None,
            "n_envs": 32,
            "n_steps": 256,
            "batch_size": 2048,
            "n_timesteps": 1_000_000,
            "gamma": 0.99,
        },
        "zvd",
        "PPO commanding the trolley from the observation (no analytical base)",
    ),
}
"""The variants :func:`main` knows (``--variants`` picks among them)."""


# --------------------------------------------------------------- statistics
def iqm(scores: ArrayLike, axis: int | None = None) -> Any:
    """Interquartile mean: the mean of the middle 50 % (25 % trimmed from each end).

    :func:`scipy.stats.trim_mean` with ``proportiontocut=0.25``, over all
    entries (``axis=None``) or along ``axis``.
    """
    from scipy.stats import trim_mean

    x = np.asarray(scores, dtype=float)
    if axis is None:
        return float(trim_mean(x.ravel(), 0.25))
    return trim_mean(x, 0.25, axis=axis)


def stratified_bootstrap_ci(
    scores: ArrayLike,
    statistic: Callable[[NDArray[np.float64]], float] = iqm,
    confidence: float = 0.95,
    n_resamples: int = 2000,
    seed: int = 0,
) -> tuple[float, float, float]:
    """Point value and percentile bootstrap interval of ``statistic`` over ``scores``.

    ``scores`` has shape ``(n_seeds, n_tasks)``; each resample draws the seeds
    of every task (column) independently with replacement (the stratified
    bootstrap of rliable), through :func:`scipy.stats.bootstrap` with one
    sample per task, ``paired=False``, ``method="percentile"``, a seeded
    generator (the same call gives the same interval).

    Returns
    -------
    value, low, high : float
        ``statistic`` of all scores and the interval's ends.
    """
    from scipy.stats import bootstrap

    x = np.asarray(scores, dtype=float)
    if x.ndim != 2 or x.shape[0] < 2 or x.shape[1] < 1:
        raise ValueError(f"scores must have shape (n_seeds >= 2, n_tasks >= 1), got {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError("scores must be finite")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    value = float(statistic(x))
    if np.all(x == x.flat[0]):  # no spread: the interval is the value
        return value, value, value

    def stat(*columns: NDArray[np.float64], axis: int = -1) -> Any:
        stacked = np.stack(columns, axis=-1)  # (..., n_seeds, n_tasks)
        flat = stacked.reshape(*stacked.shape[:-2], -1)
        return (
            iqm(flat, axis=-1)
            if statistic is iqm
            else np.apply_along_axis(lambda r: statistic(r.reshape(x.shape)), -1, flat)
        )

    res = bootstrap(
        tuple(x[:, j] for j in range(x.shape[1])),
        stat,
        n_resamples=n_resamples,
        confidence_level=confidence,
        method="percentile",
        paired=False,
        vectorized=True,
        rng=np.random.default_rng(seed),
    )
    return value, float(res.confidence_interval.low), float(res.confidence_interval.high)


def performance_profile(
    scores: ArrayLike, taus: ArrayLike, n_resamples: int = 500, seed: int = 0
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Fraction of runs with a score at most each ``tau`` and its stratified bootstrap band.

    ``scores`` ``(n_seeds, n_tasks)`` (lower is better: residual swing);
    returns the fractions and the 2.5 / 97.5 percentiles over resamples of
    the seeds within each task.
    """
    x = np.asarray(scores, dtype=float)
    t = np.asarray(taus, dtype=float)
    frac = np.mean(x.ravel()[:, None] <= t[None, :], axis=0)
    rng = np.random.default_rng(seed)
    n_seeds, n_tasks = x.shape
    boot = np.empty((n_resamples, t.size))
    for b in range(n_resamples):
        idx = rng.integers(0, n_seeds, size=(n_seeds, n_tasks))
        sample = np.take_along_axis(x, idx, axis=0)
        boot[b] = np.mean(sample.ravel()[:, None] <= t[None, :], axis=0)
    return frac, np.percentile(boot, 2.5, axis=0), np.percentile(boot, 97.5, axis=0)


# ---------------------------------------------------------------- the study
def _evaluate(runs: Sequence[Path], env_id: str, baseline: str) -> Any:
    """Evaluate ``runs`` (a shipped agent among them) and ``baseline`` on the plants."""
    from agents.compare import policy_specs
    from baselines.evaluation import DRIVES, evaluate, frequency_scenarios, nominal_scenarios
    from baselines.evaluation import policy_specs as baseline_specs

    specs = policy_specs(agent_dirs=runs)
    (drive,) = {d for s in specs for d in s.drives}
    kwargs = DRIVES[drive]
    errors = tuple(e for e in ERRORS if e != 0.0)
    scenarios = nominal_scenarios(env_id, EVAL_SEEDS, env_kwargs=kwargs) + frequency_scenarios(
        env_id, EVAL_SEEDS, errors=errors, env_kwargs=kwargs
    )
    return evaluate([baseline_specs(env_id)[baseline], *specs], scenarios, progress=False)


def _scores(result: Any, name: str, metric: str) -> NDArray[np.float64]:
    """Per-plant means of ``metric`` of policy ``name`` (deg for the swing), one per error."""
    rows = result.select(policy=name)
    out = []
    for e in ERRORS:
        v = rows.select(frequency_error=e).values(metric)
        out.append(math.degrees(float(v.mean())) if metric == "residual_swing" else float(v.mean()))
    return np.array(out)


def _train_variant(
    name: str, variant: Variant, seeds: Sequence[int], out: Path, eval_freq: int
) -> list[Path]:
    """Train (or find, if ``out/<name>-s<seed>/model.zip`` exists) every seed's run."""
    from agents.train import train

    runs = []
    for seed in seeds:
        run = out / f"{name}-s{seed}"
        if not (run / "model.zip").is_file():
            t0 = time.perf_counter()
            train(
                variant.algo,
                variant.env_id,
                seed,
                hyperparams=dict(variant.hyperparams),
                out=run,
                eval_freq=eval_freq,
                eval_episodes=4,
                checkpoint_freq=10**12,
                progress=False,
                command=f"python -m agents.seeds --variants {name} (seed {seed})",
            )
            print(f"{name} seed {seed}: {time.perf_counter() - t0:.0f} s", flush=True)
        runs.append(run)
    return runs


def _curve(
    runs: Sequence[Path],
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Training-time evaluations of every run on their common steps.

    Returns the steps and, each of shape ``(seeds, steps)``, the residual
    swing (deg) and the move time (s).
    """
    histories = [json.loads((r / "eval.json").read_text()).get("history", []) for r in runs]
    n = min(len(h) for h in histories)
    steps = np.array([h["timesteps"] for h in histories[0][:n]], dtype=float)
    swing = np.array([[h["residual_swing_deg"] for h in hist[:n]] for hist in histories])
    move = np.array([[h["move_time"] for h in hist[:n]] for hist in histories])
    return steps, swing, move


def _plots(out: Path, curves: dict[str, Any], profiles: dict[str, NDArray[np.float64]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(
        2, len(curves), figsize=(4.2 * len(curves), 6.2), squeeze=False, sharex="col"
    )
    n_seeds = 0
    for col, (name, (steps, swing, move)) in enumerate(curves.items()):
        n_seeds = swing.shape[0]
        for row, (values, label) in enumerate(
            ((swing, "residual swing (deg)"), (move, "move time (s)"))
        ):
            ax = axes[row][col]
            if values.shape[1] == 0:
                continue
            mid = iqm(values, axis=0)
            band = [stratified_bootstrap_ci(values[:, [k]], seed=k)[1:] for k in range(len(steps))]
            lo, hi = np.array(band).T
            ax.plot(steps, mid, color=f"C{row}", label="IQM over seeds")
            ax.fill_between(steps, lo, hi, color=f"C{row}", alpha=0.25, label="95 % bootstrap CI")
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        axes[0][col].set_title(name, fontsize=9)
        axes[1][col].set_xlabel("env steps")
    axes[0][0].legend(fontsize=8, loc="upper right")
    fig.suptitle(f"Training-time evaluation, {n_seeds} seeds each", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "learning_curves.png", dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6.0, 3.6))
    top = max(float(np.max(s)) for s in profiles.values())
    taus = np.linspace(0.0, top * 1.05, 200)
    for k, (name, s) in enumerate(profiles.items()):
        frac, lo, hi = performance_profile(s, taus, seed=k)
        ax.plot(taus, frac, color=f"C{k}", label=name)
        ax.fill_between(taus, lo, hi, color=f"C{k}", alpha=0.2)
    ax.set_xlabel(r"residual swing $\tau$ (deg)")
    ax.set_ylabel(r"fraction of runs with swing $\leq \tau$")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.02, 0.5))
    fig.tight_layout()
    fig.savefig(out / "profiles.png", dpi=110)
    plt.close(fig)


@entry_point("python -m agents.seeds")
def main(argv: Sequence[str] | None = None) -> int:
    """``python -m agents.seeds``: train K seeds per variant; write the IQM table and plots."""
    parser = argparse.ArgumentParser(
        prog="python -m agents.seeds",
        description="Train K seeds of each variant, evaluate them on held-out moves over "
        "the -20..+20 %% frequency band, and write IQM tables with stratified bootstrap "
        "intervals, learning curves and performance profiles.",
    )
    parser.add_argument("--out", type=Path, required=True, help="output folder")
    parser.add_argument(
        "--runs",
        type=Path,
        default=Path("runs") / "seeds",
        help="folder of the run folders (default runs/seeds)",
    )
    parser.add_argument("--variants", nargs="+", choices=sorted(VARIANTS), default=sorted(VARIANTS))
    parser.add_argument("--seeds", type=int, default=10, help="seeds per variant (default 10)")
    parser.add_argument(
        "--eval-freq", type=int, default=50_000, help="env steps between evaluations"
    )
    parser.add_argument(
        "--timesteps", type=int, default=None, help="env steps per run (default: the variant's)"
    )
    args = parser.parse_args(argv)
    if args.seeds < 2:
        parser.error("--seeds must be >= 2 (an interval needs two)")
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    seeds = list(range(args.seeds))
    rows: list[dict[str, Any]] = []
    curves: dict[str, Any] = {}
    profiles: dict[str, NDArray[np.float64]] = {}
    with open(out / "scores.csv", "w", newline="") as f:
        scores_csv = csv.writer(f)
        scores_csv.writerow(["variant", "seed", "frequency_error", "residual_swing_deg",
                             "move_time_s"])  # fmt: skip
        for name in args.variants:
            variant = VARIANTS[name]
            if args.timesteps is not None:
                variant = dataclasses.replace(
                    variant, hyperparams={**variant.hyperparams, "n_timesteps": args.timesteps}
                )
            runs = _train_variant(name, variant, seeds, args.runs, args.eval_freq)
            from agents.compare import MODELS

            shipped = [MODELS / variant.shipped] if variant.shipped else []
            result = _evaluate([*runs, *shipped], variant.env_id, variant.baseline)
            swing = np.array([_scores(result, r.name, "residual_swing") for r in runs])
            move = np.array([_scores(result, r.name, "move_time") for r in runs])
            for seed, s_row, m_row in zip(seeds, swing, move, strict=True):
                for e, s, m in zip(ERRORS, s_row, m_row, strict=True):
                    scores_csv.writerow([name, seed, e, f"{s:.6g}", f"{m:.6g}"])
            base_s = _scores(result, variant.baseline, "residual_swing")
            base_m = _scores(result, variant.baseline, "move_time")
            per_seed = swing.mean(axis=1)
            ship = [
                (float(_scores(result, p.name, "residual_swing").mean()),
                 float(_scores(result, p.name, "move_time").mean()))
                for p in shipped
            ]  # fmt: skip
            rows.append({
                "variant": name,
                "description": variant.description,
                "seeds": len(runs),
                "swing": stratified_bootstrap_ci(swing),
                "move": stratified_bootstrap_ci(move),
                "best_seed": float(np.min(per_seed)),
                "median_seed": float(np.median(per_seed)),
                "worst_seed": float(np.max(per_seed)),
                "baseline": variant.baseline,
                "baseline_swing": float(base_s.mean()),
                "baseline_move": float(base_m.mean()),
                "shipped": ship[0] if ship else None,
            })  # fmt: skip
            curves[name] = _curve(runs)
            profiles[name] = swing
    with open(out / "iqm.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["variant", "seeds", "iqm_swing_deg", "ci_low", "ci_high", "iqm_move_s",
                    "move_ci_low", "move_ci_high", "best_seed_deg", "median_seed_deg",
                    "worst_seed_deg", "baseline", "baseline_swing_deg", "baseline_move_s",
                    "shipped_swing_deg", "shipped_move_s"])  # fmt: skip
        for r in rows:
            sh = r["shipped"]
            w.writerow([r["variant"], r["seeds"], *(f"{v:.4g}" for v in r["swing"]),
                        *(f"{v:.4g}" for v in r["move"]), f"{r['best_seed']:.4g}",
                        f"{r['median_seed']:.4g}", f"{r['worst_seed']:.4g}", r["baseline"],
                        f"{r['baseline_swing']:.4g}", f"{r['baseline_move']:.4g}",
                        *((f"{sh[0]:.4g}", f"{sh[1]:.4g}") if sh else ("", ""))])  # fmt: skip
    lines = [
        "# Learned agents over many seeds",
        "",
        f"Seeds 0..{args.seeds - 1} per variant; scores: mean residual swing (deg) and move time "
        f"(s) over the held-out moves (seeds {EVAL_SEEDS[0]}..{EVAL_SEEDS[-1]}) of each plant "
        "(nominal, ±10 %, ±20 % natural frequency), realistic drive; IQM over seeds x plants "
        "with 95 % stratified bootstrap intervals. "
        f"Produced by `python -m agents.seeds --out {out}`. {machine_caption()}",
        "",
        "| variant | what | seeds | IQM residual (deg) [95 % CI] | IQM move time (s) [95 % CI] "
        "| seeds' mean residual (deg): best / median / worst "
        "| baseline: mean residual (deg) / move time (s) "
        "| shipped agent: mean residual (deg) / move time (s) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        s, m, sh = r["swing"], r["move"], r["shipped"]
        shipped_cell = f"{sh[0]:.3f} / {sh[1]:.2f}" if sh else "none"
        lines.append(
            f"| `{r['variant']}` | {r['description']} | {r['seeds']} | {s[0]:.3f} "
            f"[{s[1]:.3f}, {s[2]:.3f}] | {m[0]:.2f} [{m[1]:.2f}, {m[2]:.2f}] | "
            f"{r['best_seed']:.3f} / {r['median_seed']:.3f} / {r['worst_seed']:.3f} | "
            f"`{r['baseline']}` {r['baseline_swing']:.3f} / {r['baseline_move']:.2f} | "
            f"{shipped_cell} |"
        )
    figures = [
        "",
        "Every (variant, seed, plant) score is in [scores.csv](scores.csv), the table in "
        "[iqm.csv](iqm.csv).",
        "",
        "## Learning curves",
        "",
        "The training-time evaluations (`agents.train`'s callback: every run's residual swing "
        "and move time "
        "on 4 episodes of its training band, the same episodes at each evaluation of that run, "
        "other episodes for each seed): the IQM over seeds and its 95 % bootstrap band.",
        "",
        "![Learning curves: IQM over seeds with bootstrap bands](learning_curves.png)",
        "",
        "## Performance profiles",
        "",
        "The fraction of (seed, plant) runs whose residual swing is at most a threshold, "
        "with 95 % bootstrap bands.",
        "",
        "![Performance profiles of the residual swing](profiles.png)",
    ]
    (out / "iqm.md").write_text("\n".join(lines + figures) + "\n")
    _plots(out, curves, profiles)
    print("\n".join(lines))
    print(f"\nWritten to {out}: iqm.md, iqm.csv, scores.csv, learning_curves.png, profiles.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
