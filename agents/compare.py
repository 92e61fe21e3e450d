"""Learned agents in the comparison: policy specs for ``crane-shaping compare``.

The comparison command (:mod:`baselines.cli`) finds this module through the
entry point group ``crane_shaping.policies`` (``baselines`` never imports
``agents``) and calls :func:`policy_specs`: the shipped agents in
``agents/models/`` by default, or the run folders given with ``--agents``.

- A crane agent (trained on ``PlanarCrane-v0`` or ``TowerCrane-v0``) is a
  **closed-loop** (feedback) policy, evaluated on the drive it was trained
  for (``ideal_drive`` in its env arguments, else the realistic drive) and
  with the inputs it drives (``actuated``); other training-only arguments
  (``episode_duration``) do not apply to the evaluation episodes.
- A ShaperDesign agent gives an **open-loop** learned shaper: designed once
  for the nominal model's lowest mode (a frequency it was not trained at) and
  used like the ZVD policy (the trolley; the tower's base).

Agents load without unpickling (:func:`agents.train.load_agent`,
:mod:`agents.archive`); a folder of an earlier version whose statistics are a
pickle needs ``trusted=True`` or :func:`agents.archive.convert_run`.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from baselines.evaluation import PLANAR_ID, TOWER_ID
from crane_envs.extras import MissingExtraError, entry_point

__all__ = ["MODELS", "main", "policy_specs", "shipped_agents", "sweep_table"]

MODELS = Path(__file__).parent / "models"
"""Folder of the shipped agents (one run folder each)."""

SHAPER_DESIGN_ID = "crane_envs/ShaperDesign-v0"


def shipped_agents() -> list[Path]:
    """Return the shipped agents' folders (those with a ``config.yml``), sorted."""
    if not MODELS.is_dir():
        return []
    return sorted(p for p in MODELS.iterdir() if (p / "config.yml").is_file())


def _read_config(run: Path) -> dict[str, Any]:
    import yaml

    file = run / "config.yml"
    if not file.is_file():
        raise ValueError(f"{run} is not an agent run folder (no config.yml)")
    config = yaml.safe_load(file.read_text())
    if not isinstance(config, dict) or "env_id" not in config or "algo" not in config:
        raise ValueError(f"{file} has no env_id/algo: not written by agents.train")
    return config


def _load_crane_agent(run: Path, env: Any) -> Any:
    from agents.train import load_agent

    return load_agent(run, env)


def _learned_shaper_policy(run: Path, inputs: Sequence[str], env: Any) -> Any:
    """Design the shaper for ``env``'s lowest mode with the agent; shape ``inputs``' motion."""
    import numpy as np

    from agents.shaper_design import design_shaper
    from agents.train import load_agent
    from baselines.policies import ShapedCommandPolicy

    model = env.unwrapped.modal_model()
    lowest = int(np.argmin(model.frequencies))
    agent = load_agent(run)
    shaper = design_shaper(
        agent, float(model.frequencies[lowest]), float(model.damping_ratios[lowest])
    )
    routes = {name: {name: shaper} for name in inputs}
    return ShapedCommandPolicy(env, routes, run.name, shapers=shaper)


def policy_specs(agent_dirs: Sequence[str | Path] | None = None) -> list[Any]:
    """Policy specs of learned agents for :func:`baselines.evaluation.evaluate`.

    Parameters
    ----------
    agent_dirs : sequence of path, optional
        Run folders of :func:`agents.train.train` (default: :func:`shipped_agents`).

    Returns
    -------
    list of baselines.evaluation.PolicySpec
        Named after the folders; a ShaperDesign agent gives one spec per crane.

    Raises
    ------
    ValueError
        For a folder that is not a run folder or an agent of another env.
    """
    from agents.train import require_train_extra
    from baselines.evaluation import PolicySpec

    require_train_extra()  # an ImportError naming the train extra, before any spec
    runs = shipped_agents() if agent_dirs is None else [Path(d) for d in agent_dirs]
    specs: list[PolicySpec] = []
    for run in runs:
        config = _read_config(run)
        env_id = config["env_id"]
        kwargs = config.get("env_kwargs") or {}
        algo = str(config["algo"]).upper()
        if env_id == SHAPER_DESIGN_ID:
            for crane, inputs, where in (
                (PLANAR_ID, ("trolley",), "the trolley's"),
                (TOWER_ID, ("base_x", "base_y"), "the base's"),
            ):
                specs.append(
                    PolicySpec(
                        run.name,
                        functools.partial(_learned_shaper_policy, run, inputs),
                        {"actuated": inputs} if crane == TOWER_ID else {},
                        crane,
                        f"[open loop, learned] {algo} ShaperDesign agent's shaper for the "
                        f"nominal mode, shaping {where} motion",
                    )
                )
            continue
        if env_id not in (PLANAR_ID, TOWER_ID):
            raise ValueError(f"{run}: agents of {env_id} are not in the comparison")
        drive = "ideal" if kwargs.get("ideal_drive") else "realistic"
        actuated = kwargs.get("actuated")
        spec_kwargs = {"actuated": tuple(actuated)} if actuated else {}
        residual = config.get("residual")
        how = (
            f"feedback correction of the {residual['base']} command"
            if residual
            else "velocity commands from the observation"
        )
        drives = ", ".join(spec_kwargs.get("actuated", ("trolley",)))
        specs.append(
            PolicySpec(
                run.name,
                functools.partial(_load_crane_agent, run),
                spec_kwargs,
                env_id,
                f"[closed loop, learned] {algo} agent driving {drives}: {how}",
                (drive,),
            )
        )
    return specs


def sweep_table(
    runs: Sequence[str | Path],
    baselines: Sequence[str] | None = None,
    seeds: int = 3,
    errors: Sequence[float] = (-0.2, -0.1, 0.1, 0.2),
) -> str:
    """Markdown table of agents and baselines over the nominal plant and the frequency errors.

    Every run must be an agent of the same crane env; each runs on the drive
    it was trained for, with the same scenarios (seeds 0..``seeds``-1) as
    the baselines (default: ``zvd`` on the planar crane, ``mi_zv``,
    ``mi_zvd`` and ``robust_slew`` on the tower crane). Columns: mean
    residual swing over every scenario (deg), its value at each frequency
    error, and the mean move time (s).
    """
    from baselines.evaluation import DRIVES, evaluate, frequency_scenarios, nominal_scenarios
    from baselines.evaluation import policy_specs as baseline_specs

    specs = policy_specs(agent_dirs=runs)
    env_ids = {s.env_id for s in specs}
    if len(env_ids) != 1 or None in env_ids:
        raise ValueError(
            f"the runs must be agents of one crane env, got {sorted(map(str, env_ids))}"
        )
    (env_id,) = env_ids
    drives = {d for s in specs for d in s.drives}
    if len(drives) != 1:
        raise ValueError(f"the runs must share one training drive, got {sorted(drives)}")
    (drive,) = drives
    table = baseline_specs(env_id)
    names = baselines if baselines is not None else (
        ("zvd",) if env_id == PLANAR_ID else ("mi_zv", "mi_zvd", "robust_slew")
    )  # fmt: skip
    kwargs = DRIVES[drive]
    scenarios = nominal_scenarios(env_id, seeds, env_kwargs=kwargs) + frequency_scenarios(
        env_id, seeds, errors=errors, env_kwargs=kwargs
    )
    result = evaluate([table[n] for n in names] + specs, scenarios, progress=False)
    cols = [0.0, *errors]
    order = sorted(cols)
    header = (
        "| policy | mean residual swing (deg) | "
        + " | ".join(f"{100 * e:+.0f} %" for e in order)
        + " | mean move time (s) |"
    )
    lines = [header, "|" + "---|" * (len(order) + 3)]
    for name in result.unique("policy"):
        rows = result.select(policy=name)
        per = [
            math.degrees(rows.select(frequency_error=e).values("residual_swing").mean())
            for e in order
        ]
        lines.append(
            f"| `{name}` | {math.degrees(rows.values('residual_swing').mean()):.3f} | "
            + " | ".join(f"{v:.3f}" for v in per)
            + f" | {rows.values('move_time').mean():.2f} |"
        )
    note = (
        f"{env_id.split('/')[-1]}, {drive} drive; nominal plant and natural-frequency errors "
        f"(cable length), seeds 0..{seeds - 1} each; residual swing in degrees."
    )
    return note + "\n\n" + "\n".join(lines) + "\n"


@entry_point("python -m agents.compare")
def main(argv: Sequence[str] | None = None) -> int:
    """``python -m agents.compare RUN [RUN ...]``: the sweep table of agents beside baselines."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(
        prog="python -m agents.compare",
        description="Residual swing of learned agents (run folders of one crane env) beside "
        "the baselines, over the nominal plant and natural-frequency errors of -20..+20 %.",
    )
    parser.add_argument("runs", nargs="+", type=Path, help="agent run folders")
    parser.add_argument("--baselines", nargs="*", default=None, help="baseline policy names")
    parser.add_argument("--seeds", type=int, default=3, help="seeds per scenario (default 3)")
    args = parser.parse_args(argv)
    try:
        print(sweep_table(args.runs, args.baselines, args.seeds), end="")
    except (MissingExtraError, ModuleNotFoundError):
        raise  # entry_point prints a missing extra
    except (ValueError, ImportError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
