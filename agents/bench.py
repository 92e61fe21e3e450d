"""PPO training throughput: the native vector env (SB3 adapter) against ``DummyVecEnv``.

Run ``python -m agents.bench`` (the ``train`` extra; ``--help`` for the
options). For each env and each N it trains stable-baselines3's PPO as
``agents.train`` would, with the env's own block of
``agents/hyperparams/ppo.yml`` over its ``default`` block (``env_kwargs``,
``n_steps``, ``batch_size``, ``n_epochs``, ``gamma``, learning rate, network,
``VecNormalize`` when ``normalize`` is set; ``n_envs`` is the N measured;
one torch thread), for the same number of env steps twice: once on
``DummyVecEnv`` of N single envs (each with ``Monitor``, as ``agents.train``
builds them) and once on the native vector env of N cranes through
:mod:`agents.vec_env` (with ``VecMonitor``), alternating over the rounds in
one process (each native vector env runs once, untimed, before: the first
run of a process loads the compiled physics kernels). Both sides get the
same hyperparameters. Both sides train the registered env as it is,
without the config's ``randomize`` and ``residual`` blocks (the overrides
``randomize={} residual=null``): this measures the stepping of one plant;
the residual agents' training time, on the native path with their
randomized plants, is ``python -m agents.train_time``'s.
``--hyperparams k=v`` overrides more keys for both.
Each env and N is timed with two settings of ``batch_size``: the config's
own (256: at N = 64 a rollout is then 128 or 256 minibatches, where the
config's 4 envs make 8 or 16), and the config's number of minibatches per
rollout (:func:`config_minibatches`, so ``batch_size`` grows with N, as
PPO is run on many envs); ``--minibatches K`` times one setting instead, a
K-th of each rollout per minibatch (CleanRL's vectorized PPO uses 4
minibatches and 4 epochs: ``--minibatches 4 --hyperparams n_epochs=4``).
It prints a markdown table of env steps per second of ``model.learn``
(collection and updates together), the median ratio over the rounds, the
gradient updates' time per env step (PPO's ``train``, the mean of both
sides) and the bound those updates put on the ratio: ``DummyVecEnv``'s time
per env step over the updates' alone, the ratio a native env whose
collection cost nothing would reach.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Mapping, Sequence
from typing import Any

from crane_envs.bench.machine import machine_caption
from crane_envs.extras import entry_point

__all__ = ["BENCH_OVERRIDES", "bench_config", "config_minibatches", "main", "ppo_timing"]

BENCH_OVERRIDES: dict[str, Any] = {"randomize": {}, "residual": None}
"""Overrides of every benchmark config: one plant, full episodes (see the module notes)."""


def bench_config(
    env_id: str,
    n_envs: int,
    overrides: Mapping[str, Any] | None = None,
    minibatches: int | None = None,
) -> dict[str, Any]:
    """PPO config of ``env_id`` as ``agents.train`` resolves it, for ``n_envs`` envs.

    The env's block of ``agents/hyperparams/ppo.yml`` over ``default``, then
    :data:`BENCH_OVERRIDES`, then ``overrides``. ``minibatches`` (an int
    >= 1, or None for the config's ``batch_size``) splits each rollout of
    ``n_envs * n_steps`` env steps into that many minibatches.
    """
    from agents.train import load_config

    config = load_config(
        "ppo", env_id, {**BENCH_OVERRIDES, **(overrides or {}), "n_envs": int(n_envs)}
    )
    if minibatches is not None:
        if isinstance(minibatches, bool) or not isinstance(minibatches, int) or minibatches < 1:
            raise ValueError(f"minibatches must be an integer >= 1, got {minibatches!r}")
        config["batch_size"] = max(1, int(n_envs) * int(config["n_steps"]) // minibatches)
    return config


def config_minibatches(env_id: str, overrides: Mapping[str, Any] | None = None) -> int:
    """Minibatches per rollout of ``env_id``'s PPO config at its own ``n_envs``.

    ``n_envs * n_steps // batch_size`` of the config (``ppo.yml``'s env block
    over ``default``, then ``overrides``): 8 for the planar crane (4 envs x 512
    steps in minibatches of 256), 16 for the tower (4 x 1024 / 256).
    """
    from agents.train import load_config

    own = load_config("ppo", env_id, {**BENCH_OVERRIDES, **(overrides or {})})
    return max(1, int(own["n_envs"]) * int(own["n_steps"]) // int(own["batch_size"]))


def ppo_timing(
    env_id: str,
    n_envs: int,
    kind: str,
    rollouts: int,
    seed: int = 0,
    overrides: Mapping[str, Any] | None = None,
    minibatches: int | None = None,
) -> tuple[float, float]:
    """Return PPO's env steps per second and its gradient updates' time per env step (s).

    Over ``rollouts`` rollouts of ``n_envs`` envs in one ``learn``; ``kind``
    is ``"dummy"`` or ``"native"``; the config is :func:`bench_config`'s.
    The updates are PPO's ``train`` (every epoch's minibatches), timed
    inside the same ``learn``; the rest is collection (env steps, policy
    forward passes, the rollout buffer).
    """
    if kind not in ("dummy", "native"):
        raise ValueError(f"kind must be 'dummy' or 'native', got {kind!r}")
    from stable_baselines3 import PPO
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.monitor import Monitor
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    from agents.train import algo_arguments, env_kwargs_from_config, make_env, require_train_extra
    from agents.vec_env import make_native_vec_env

    _, torch = require_train_extra()
    torch.set_num_threads(1)
    config = bench_config(env_id, n_envs, overrides, minibatches)
    env_kwargs = dict(config.get("env_kwargs") or {})
    vec: Any
    if kind == "native":
        vec = VecMonitor(
            make_native_vec_env(env_id, n_envs, seed, **env_kwargs_from_config(env_kwargs))
        )
    else:
        vec = make_vec_env(
            lambda: make_env(env_id, env_kwargs, {}),
            n_envs=n_envs,
            seed=seed,
            wrapper_class=Monitor,
        )
    if config.get("normalize", False):
        vec = VecNormalize(vec, gamma=float(config.get("gamma", 0.99)))
    policy, algo_kwargs = algo_arguments(config)
    model = PPO(policy, vec, seed=seed, verbose=0, device="cpu", **algo_kwargs)
    steps = rollouts * n_envs * int(config["n_steps"])
    updates = [0.0]
    train = model.train

    def timed_train() -> None:
        started = time.perf_counter()
        train()
        updates[0] += time.perf_counter() - started

    model.train = timed_train  # type: ignore[method-assign]
    t0 = time.perf_counter()
    model.learn(total_timesteps=steps)
    elapsed = time.perf_counter() - t0
    vec.close()
    return steps / elapsed, updates[0] / steps


@entry_point("python -m agents.bench")
def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; prints the markdown table."""
    from agents.train import add_pairs_option, parse_pairs

    parser = argparse.ArgumentParser(
        prog="python -m agents.bench", description=__doc__.splitlines()[0]
    )
    parser.add_argument(
        "--envs",
        nargs="*",
        default=["crane_envs/PlanarCrane-v0", "crane_envs/TowerCrane-v0"],
        metavar="ID",
    )
    parser.add_argument("--sizes", nargs="*", type=int, default=[64], help="numbers of envs N")
    parser.add_argument("--rollouts", type=int, default=1, help="PPO rollouts per timing")
    parser.add_argument("--rounds", type=int, default=2, help="alternating timing rounds")
    parser.add_argument("--seed", type=int, default=0)
    add_pairs_option(parser, "--hyperparams", "config overrides for both sides (YAML values)")
    parser.add_argument(
        "--minibatches",
        type=int,
        default=None,
        help="split each rollout into this many minibatches (default: two settings, the "
        "config's batch_size and the config's minibatches per rollout)",
    )
    args = parser.parse_args(argv)
    overrides = parse_pairs(args.hyperparams, "--hyperparams")
    started = time.perf_counter()
    lines = [
        "| env | N | n_steps | batch_size | minibatches | n_epochs | DummyVecEnv (steps/s) "
        "| native + adapter (steps/s) | ratio | updates (µs per env step) | bound |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    from crane_envs.bench.envs import has_vector_env, vector_steps_per_second

    for env_id in args.envs:  # untimed: the first run loads (or compiles) the physics kernels
        if has_vector_env(env_id):
            vector_steps_per_second(env_id, 2, 0, args.seed)
    for env_id, n in ((e, n) for e in args.envs for n in args.sizes):
        # by default the config's batch_size, and its minibatches per rollout
        settings = (
            [None, config_minibatches(env_id, overrides)]
            if args.minibatches is None
            else [args.minibatches]
        )
        for minibatches in settings:
            cfg = bench_config(env_id, n, overrides, minibatches)
            dummy, native, ratios, updates, bounds = [], [], [], [], []
            for r in range(args.rounds):
                seed = args.seed + r
                (d, d_up), (v, v_up) = (
                    ppo_timing(env_id, n, kind, args.rollouts, seed, overrides, minibatches)
                    for kind in ("dummy", "native")
                )
                dummy.append(d)
                native.append(v)
                ratios.append(v / d)
                update = 0.5 * (d_up + v_up)  # the same updates on both sides
                updates.append(update)
                bounds.append(1.0 / d / update)  # the ratio if collection cost nothing
            rollout = n * int(cfg["n_steps"])
            lines.append(
                f"| {env_id.split('/')[-1]} | {n} | {cfg['n_steps']} | {cfg['batch_size']} "
                f"| {rollout / int(cfg['batch_size']):g} "
                f"| {cfg['n_epochs']} | {statistics.median(dummy):,.0f} "
                f"| {statistics.median(native):,.0f} | {statistics.median(ratios):.2f}x "
                f"| {statistics.median(updates) * 1e6:.0f} | {statistics.median(bounds):.2f}x |"
            )
    lines += ["", f"Run time {time.perf_counter() - started:.0f} s.", "", machine_caption()]
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
