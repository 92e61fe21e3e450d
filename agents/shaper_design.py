"""Learned open-loop shapers: a ShaperDesign-v0 agent as a shaper generator, and its analysis.

A policy trained on ``crane_envs/ShaperDesign-v0`` maps a mode (natural
frequency, damping ratio) to an impulse sequence. :func:`design_shaper` turns
its output into a :class:`baselines.shapers.Shaper`, which the shaper library
analyses like any other; :func:`analysis_rows` puts it beside ZVD, EI and the
specified-insensitivity shaper designed for the same band.

Command line::

    python -m agents.shaper_design [--model DIR] [--frequency W] [--zeta Z]

prints the analysis table (default: the shipped agent at the planar crane's
frequency, 3.1321 rad/s, which is not among its training frequencies).
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from crane_envs.extras import entry_point

__all__ = ["SHAPER_DESIGN_ID", "analysis_markdown", "analysis_rows", "design_shaper", "main"]

SHAPER_DESIGN_ID = "crane_envs/ShaperDesign-v0"
DEFAULT_MODEL = Path(__file__).parent / "models" / "shaper-design-ppo"
"""The shipped ShaperDesign agent."""


def _design_env(config: dict[str, Any]) -> Any:
    import gymnasium as gym

    import crane_envs  # noqa: F401  (registers the ids)
    from agents.train import env_kwargs_from_config

    return gym.make(
        SHAPER_DESIGN_ID, **env_kwargs_from_config(config.get("env_kwargs") or {})
    ).unwrapped


def design_shaper(agent: Any, omega: float, zeta: float = 0.0) -> Any:
    """Return the shaper a ShaperDesign agent designs for a mode.

    Parameters
    ----------
    agent : policy
        A loaded agent (:func:`agents.train.load_agent`) trained on
        ``crane_envs/ShaperDesign-v0``; its ``config`` gives the env's
        arguments (number of impulses, duration bound, band).
    omega : float
        Natural frequency of the mode (rad/s), within the env's
        ``frequency_range``.
    zeta : float
        Damping ratio.

    Returns
    -------
    baselines.shapers.Shaper
    """
    from baselines.shapers import Shaper

    config = getattr(agent, "config", {}) or {}
    env = _design_env(config)
    obs, _ = env.reset(seed=0, options={"frequency": float(omega), "damping_ratio": float(zeta)})
    action, _ = agent.predict(obs, deterministic=True)
    amps, times = env.shaper_from_action(action)
    return Shaper(amps.tolist(), times.tolist())


def analysis_rows(
    shaper: Any, omega: float, zeta: float = 0.0, band: float = 0.2, vtol: float = 0.05
) -> list[dict[str, Any]]:
    """Analyse a learned shaper beside ZVD, EI and the SI shaper of the same band.

    Parameters
    ----------
    shaper : Shaper
        The learned shaper.
    omega : float
        Design frequency (rad/s).
    zeta : float
        Damping ratio.
    band : float
        Half-width of the robustness band (fraction): the worst residual
        vibration over ``[(1 - band) omega, (1 + band) omega]`` is reported,
        and the SI shaper is designed with insensitivity ``2 band``.
    vtol : float
        Tolerance of the insensitivity and of the EI and SI designs (fraction).

    Returns
    -------
    list of dict
        One row per shaper: ``shaper``, ``impulses``, ``duration`` (s),
        ``duration_periods``, ``insensitivity`` (at ``vtol``, fraction of
        omega), ``worst_vibration`` (over the band), ``design_vibration``.
    """
    from baselines import shapers as sh

    candidates = [
        ("learned (ShaperDesign agent)", shaper),
        ("zvd", sh.zvd(omega, zeta)),
        (f"ei (vtol {vtol:g})", sh.ei(omega, zeta, vtol)),
        (f"si (vtol {vtol:g}, I {2 * band:g})", sh.si(omega, zeta, vtol, 2 * band)),
    ]
    w = np.linspace((1.0 - band) * omega, (1.0 + band) * omega, 401)
    rows = []
    for name, s in candidates:
        rows.append(
            {
                "shaper": name,
                "impulses": len(s.amplitudes),
                "duration": float(s.duration),
                "duration_periods": float(s.duration) * omega / (2.0 * math.pi),
                "insensitivity": float(sh.insensitivity(s, omega, zeta, vtol)),
                "worst_vibration": float(np.max(sh.residual_vibration(s, w, zeta))),
                "design_vibration": float(sh.residual_vibration(s, omega, zeta)),
            }
        )
    return rows


def analysis_markdown(
    rows: Sequence[dict[str, Any]], omega: float, band: float = 0.2, vtol: float = 0.05
) -> str:
    """Format :func:`analysis_rows` as a markdown table."""
    lines = [
        f"Shapers for omega = {omega:.4g} rad/s ({omega / (2 * math.pi):.4g} Hz); "
        f"worst residual vibration over +-{100 * band:g} %, insensitivity at "
        f"{100 * vtol:g} %.",
        "",
        "| shaper | impulses | duration (s) | duration (periods) | insensitivity "
        f"I({100 * vtol:g} %) | worst V over +-{100 * band:g} % | V at design |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['shaper']} | {r['impulses']} | {r['duration']:.3f} | "
            f"{r['duration_periods']:.3f} | {r['insensitivity']:.3f} | "
            f"{r['worst_vibration']:.4f} | {r['design_vibration']:.2e} |"
        )
    return "\n".join(lines) + "\n"


@entry_point("python -m agents.shaper_design")
def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point: print the analysis table of a ShaperDesign agent."""
    parser = argparse.ArgumentParser(
        prog="python -m agents.shaper_design",
        description="Analyse the shapers a ShaperDesign-v0 agent designs, beside ZVD, EI, SI.",
    )
    parser.add_argument("--model", type=Path, default=DEFAULT_MODEL, help="agent run folder")
    parser.add_argument(
        "--frequency", type=float, default=3.1321, help="design frequency, rad/s (default 3.1321)"
    )
    parser.add_argument("--zeta", type=float, default=0.0, help="damping ratio (default 0)")
    args = parser.parse_args(argv)
    from agents.train import load_agent

    if not (args.model / "config.yml").is_file():
        print(f"error: no agent (config.yml) in {args.model}", file=sys.stderr)
        return 2
    agent = load_agent(args.model)
    band = float((agent.config.get("env_kwargs") or {}).get("band", 0.2))
    try:
        shaper = design_shaper(agent, args.frequency, args.zeta)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    rows = analysis_rows(shaper, args.frequency, args.zeta, band)
    print(analysis_markdown(rows, args.frequency, band), end="")
    amps = ", ".join(f"{a:.4f}" for a in shaper.amplitudes)
    times = ", ".join(f"{t:.4f}" for t in shaper.times)
    print(f"\nlearned shaper: amplitudes [{amps}], times [{times}] s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
