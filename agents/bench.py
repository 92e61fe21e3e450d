"""PPO training throughput: the native vector env (SB3 adapter) against ``DummyVecEnv``.

Run ``python -m agents.bench`` (the ``train`` extra; ``--help`` for the
options). For each env and each N it trains stable-baselines3's PPO with the
``default`` hyperparameters of ``agents/hyperparams/ppo.yml`` (``n_steps``,
``batch_size``, ``n_epochs``, network; one torch thread) for the same number
of env steps twice, once on ``DummyVecEnv`` of N single envs (each with
``Monitor``, as ``agents.train`` builds them) and once on the native vector
env of N cranes through :mod:`agents.vec_env` (with ``VecMonitor``),
alternating over the rounds in one process, and prints a markdown table of
env steps per second of ``model.learn`` (collection and updates together)
and the median ratio.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Sequence
from typing import Any

__all__ = ["main", "ppo_steps_per_second"]


def ppo_steps_per_second(
    env_id: str, n_envs: int, kind: str, rollouts: int, seed: int = 0
) -> float:
    """Env steps per second of PPO's ``learn`` over ``rollouts`` rollouts of ``n_envs`` envs.

    ``kind`` is ``"dummy"`` or ``"native"``.
    """
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import VecMonitor

    from agents.train import _require_train_extra, load_config, make_env
    from agents.vec_env import make_native_vec_env

    _, torch = _require_train_extra()
    torch.set_num_threads(1)
    config = load_config("ppo", "bench", {})
    algo_kwargs = {
        k: config[k]
        for k in ("n_steps", "batch_size", "n_epochs", "gamma", "gae_lambda", "learning_rate")
    }
    algo_kwargs["policy_kwargs"] = dict(config["policy_kwargs"])
    vec: Any
    if kind == "native":
        vec = VecMonitor(make_native_vec_env(env_id, n_envs, seed))
    else:
        vec = make_vec_env(
            lambda: make_env(env_id, {}, {}), n_envs=n_envs, seed=seed, wrapper_class=Monitor
        )
    model = PPO("MlpPolicy", vec, seed=seed, verbose=0, device="cpu", **algo_kwargs)
    steps = rollouts * n_envs * algo_kwargs["n_steps"]
    t0 = time.perf_counter()
    model.learn(total_timesteps=steps)
    elapsed = time.perf_counter() - t0
    vec.close()
    return steps / elapsed


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; prints the markdown table."""
    parser = argparse.ArgumentParser(
        prog="python -m agents.bench", description=__doc__.splitlines()[0]
    )
    parser.add_argument(
        "--envs",
        nargs="*",
        default=["crane_envs/PlanarCrane-v0", "crane_envs/TowerCrane-v0"],
        metavar="ID",
    )
    parser.add_argument("--sizes", nargs="*", type=int, default=[16], help="numbers of envs N")
    parser.add_argument("--rollouts", type=int, default=2, help="PPO rollouts per timing")
    parser.add_argument("--rounds", type=int, default=2, help="alternating timing rounds")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    started = time.perf_counter()
    lines = [
        "| env | N | DummyVecEnv (steps/s) | native + adapter (steps/s) | ratio |",
        "|---|---|---|---|---|",
    ]
    for env_id in args.envs:
        for n in args.sizes:
            dummy, native, ratios = [], [], []
            for r in range(args.rounds):
                d = ppo_steps_per_second(env_id, n, "dummy", args.rollouts, args.seed + r)
                v = ppo_steps_per_second(env_id, n, "native", args.rollouts, args.seed + r)
                dummy.append(d)
                native.append(v)
                ratios.append(v / d)
            lines.append(
                f"| {env_id.split('/')[-1]} | {n} | {statistics.median(dummy):,.0f} | "
                f"{statistics.median(native):,.0f} | {statistics.median(ratios):.2f}x |"
            )
    lines += ["", f"Run time {time.perf_counter() - started:.0f} s."]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
