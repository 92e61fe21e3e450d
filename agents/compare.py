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

Loading an agent unpickles parts of an SB3 archive: use trusted folders only.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = ["MODELS", "policy_specs", "shipped_agents"]

MODELS = Path(__file__).parent / "models"
"""Folder of the shipped agents (one run folder each)."""

PLANAR_ID = "crane_envs/PlanarCrane-v0"
TOWER_ID = "crane_envs/TowerCrane-v0"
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
    """Policy specs of learned agents for :func:`baselines.evaluate.evaluate`.

    Parameters
    ----------
    agent_dirs : sequence of path, optional
        Run folders of :func:`agents.train.train` (default: :func:`shipped_agents`).

    Returns
    -------
    list of baselines.evaluate.PolicySpec
        Named after the folders; a ShaperDesign agent gives one spec per crane.

    Raises
    ------
    ValueError
        For a folder that is not a run folder or an agent of another env.
    """
    from agents.train import _require_train_extra
    from baselines.evaluate import PolicySpec

    _require_train_extra()  # an ImportError naming the train extra, before any spec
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
