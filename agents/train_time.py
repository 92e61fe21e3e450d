"""Training time of the residual agents, with their sweep results beside the shipped ones'.

Run ``python -m agents.train_time`` (the ``train`` extra; ``--help`` for the
options). It trains the planar residual agent and the tower residual agent
exactly as ``python -m agents.train --algo ppo --env ENV --seed S`` would
(the env's block of ``agents/hyperparams/ppo.yml``: the native vector env
with per-crane domain randomization and residual episodes, one torch
thread; the periodic evaluations off), one after the other in this
process, and prints

* the wall time of each ``agents.train.train`` call (building the envs,
  learning, saving and its final evaluation) against its target: 60 s for
  the planar agent, 90 s for the tower agent, on the machine the caption
  names;
* for each, :func:`agents.compare.sweep_table` of the retrained agent beside
  the shipped one (``agents/models/planar-ppo-residual``,
  ``agents/models/tower-ppo-residual``) and the analytical baseline (ZVD;
  MI-ZVD), on the same scenarios: the nominal plant and natural-frequency
  errors of -20..+20 % (cable length), the moves of seeds ``0..seeds-1``.

The training seeds are not the evaluation seeds (``agents.train`` seeds the
envs from the training seed; the sweep draws its moves from its own).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from crane_envs.bench.machine import machine_caption
from crane_envs.extras import entry_point

__all__ = ["TARGETS", "main"]

TARGETS: dict[str, tuple[str, float, str]] = {
    "planar": ("crane_envs/PlanarCrane-v0", 60.0, "planar-ppo-residual"),
    "tower": ("crane_envs/TowerCrane-v0", 90.0, "tower-ppo-residual"),
}
"""Agent: env id, wall-time target (s) and the shipped agent it is compared with."""


@entry_point("python -m agents.train_time")
def main(argv: Sequence[str] | None = None) -> int:
    """``python -m agents.train_time``: train both residual agents; print times and sweeps."""
    parser = argparse.ArgumentParser(
        prog="python -m agents.train_time",
        description="Train the planar and tower residual agents as agents.train does and print "
        "each wall time against its target (60 s, 90 s) and the sweep of the retrained agent "
        "beside the shipped one.",
    )
    parser.add_argument("--seed", type=int, default=0, help="training seed (default 0)")
    parser.add_argument(
        "--agents",
        nargs="+",
        choices=sorted(TARGETS),
        default=sorted(TARGETS),
        help="which agents (default both)",
    )
    parser.add_argument(
        "--out", type=Path, default=None, help="folder for the runs (default a temporary one)"
    )
    parser.add_argument("--seeds", type=int, default=3, help="sweep seeds per scenario (default 3)")
    parser.add_argument(
        "--timesteps",
        type=int,
        default=None,
        help="env steps per agent (default: the config's, as agents.train)",
    )
    args = parser.parse_args(argv)
    from agents.compare import MODELS, sweep_table
    from agents.train import train

    out = args.out or Path(tempfile.mkdtemp(prefix="crane-train-time-"))
    rows: list[tuple[str, float, float, int]] = []
    runs: dict[str, Path] = {}
    for name in args.agents:
        env_id, target, _ = TARGETS[name]
        run = out / f"{name}-s{args.seed}"
        t0 = time.perf_counter()
        result = train(
            "ppo",
            env_id,
            args.seed,
            out=run,
            timesteps=args.timesteps,
            eval_freq=10**12,
            eval_episodes=3,
            checkpoint_freq=10**12,
            progress=False,
            command=f"python -m agents.train_time --seed {args.seed}",
        )
        wall = time.perf_counter() - t0
        rows.append((name, wall, target, result.timesteps))
        runs[name] = run
        print(f"{name}: trained in {wall:.1f} s wall (target {target:.0f} s)", flush=True)
    print()
    print(f"Training wall time ({machine_caption()}):")
    print()
    print("| agent | env steps | wall time (s) | target (s) | met |")
    print("|---|---|---|---|---|")
    for name, wall, target, steps in rows:
        met = "yes" if wall <= target else "no"
        print(f"| {name} | {steps:,} | {wall:.1f} | {target:.0f} | {met} |")
    for name in args.agents:
        env_id, _, shipped = TARGETS[name]
        baselines = ("zvd",) if name == "planar" else ("mi_zvd",)
        print()
        print(
            f"Sweep, {name}: the retrained agent ({runs[name].name}) beside the shipped one "
            f"({shipped}):"
        )
        print()
        print(sweep_table([runs[name], MODELS / shipped], baselines, args.seeds), end="")
    print(f"\nRuns kept in {out}")
    return 0 if all(wall <= target for _, wall, target, _ in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
