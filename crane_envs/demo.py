"""A short demo: one unshaped move of the planar crane and its residual swing.

Run ``python -m crane_envs.demo`` (or ``crane-shaping-demo``). The policy
follows the operator's raw reference (a rectangular velocity pulse), so the
payload is left swinging; the printed metrics come from ``info["episode_metrics"]``.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Sequence
from typing import Any

import gymnasium as gym

from crane_envs.extras import entry_point

__all__ = ["main", "run_unshaped_move"]


def run_unshaped_move(seed: int = 0, distance: float = 1.5, **env_kwargs: Any) -> dict:
    """Run one move following the raw reference; return its ``episode_metrics``.

    Parameters
    ----------
    seed : int
        Reset seed.
    distance : float
        Signed travel distance (m).
    **env_kwargs
        Passed to ``gymnasium.make("crane_envs/PlanarCrane-v0", ...)``.
    """
    import crane_envs  # noqa: F401  (registers the ids)

    env = gym.make("crane_envs/PlanarCrane-v0", **env_kwargs)
    try:
        env.reset(seed=seed, options={"distance": distance})
        while True:
            action = env.unwrapped.raw_reference_action()  # type: ignore[attr-defined]
            _, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                return dict(info["episode_metrics"])
    finally:
        env.close()


@entry_point("crane-shaping-demo")
def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(
        prog="python -m crane_envs.demo",
        description="One unshaped planar-crane move; prints its residual swing.",
    )
    parser.add_argument("--distance", type=float, default=1.5, help="travel distance, m")
    parser.add_argument("--cable-length", type=float, default=1.0, help="cable length, m")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    m = run_unshaped_move(args.seed, args.distance, cable_length=args.cable_length)
    f_hz = math.sqrt(9.81 / args.cable_length) / (2 * math.pi)
    print(
        f"PlanarCrane-v0, unshaped {args.distance:g} m move, cable {args.cable_length:g} m "
        f"(swing frequency {f_hz:.3f} Hz)"
    )
    print(f"  residual swing   {math.degrees(m['residual_swing']):8.3f} deg")
    print(f"  peak swing       {math.degrees(m['peak_swing']):8.3f} deg")
    print(f"  move time        {m['move_time']:8.3f} s")
    print(f"  position error   {1000 * m['final_position_error']:8.3f} mm")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
