r"""Train a learned shaper with stable-baselines3 (the ``train`` extra).

Command line::

    python -m agents.train --algo ppo --env crane_envs/PlanarCrane-v0 --seed 0 \
        [--env-kwargs ideal_drive=true ...] [--timesteps N] [--out DIR] [--resume CKPT]

Hyperparameters come from ``agents/hyperparams/<algo>.yml`` (``yaml.safe_load``),
the env's block over the ``default`` block, then ``--hyperparams k=v``
overrides. ``randomize`` in the config trains on a band of plants
(:class:`crane_envs.wrappers.DomainRandomization`); ``normalize`` wraps the
training envs in SB3's ``VecNormalize`` and saves its statistics as
``vecnormalize.pkl`` (:func:`load_agent` applies them). Each run writes into its
folder: ``model.zip``, the resolved ``config.yml``, the exact ``command.txt``,
``eval.json`` (residual swing of the final evaluation), ``checkpoints/`` and
TensorBoard logs in ``tb/``. An evaluation callback reports the mean residual
swing (``crane_envs.metrics``) as well as the reward.

Model files are SB3 zip archives, which may carry pickled Python objects:
load only files you trust.
"""

from __future__ import annotations

import argparse
import json
import math
import shlex
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

HYPERPARAMS = Path(__file__).parent / "hyperparams"
RUN_KEYS = ("n_timesteps", "n_envs", "env_kwargs", "randomize", "normalize")
"""Config keys that belong to the run, not to the SB3 algorithm."""


def _require_train_extra() -> tuple[Any, Any]:
    try:
        import stable_baselines3 as sb3
        import torch
    except ImportError as exc:  # pragma: no cover - exercised without the extra only
        raise ImportError(
            'training needs the train extra: pip install "crane-shaping[train]"'
        ) from exc
    return sb3, torch


def _algorithms() -> dict[str, Any]:
    sb3, _ = _require_train_extra()
    return {"ppo": sb3.PPO, "sac": sb3.SAC, "td3": sb3.TD3}


def parse_value(text: str) -> Any:
    """Parse a ``k=v`` value as YAML (numbers, booleans, lists), else keep the string."""
    import yaml

    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def parse_pairs(pairs: Sequence[str], option: str) -> dict[str, Any]:
    """Parse ``["k=v", ...]`` into a dict; a malformed item raises ValueError naming ``option``."""
    out: dict[str, Any] = {}
    for item in pairs:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ValueError(f"{option} takes key=value items, got {item!r}")
        out[key] = parse_value(value)
    return out


def load_config(
    algo: str,
    env_id: str,
    overrides: Mapping[str, Any] | None = None,
    path: str | Path | None = None,
) -> dict[str, Any]:
    """Resolve the hyperparameters of ``algo`` for ``env_id``: default, env block, overrides."""
    import yaml

    file = Path(path) if path is not None else HYPERPARAMS / f"{algo}.yml"
    if not file.is_file():
        raise ValueError(f"no hyperparameter file for algo {algo!r} at {file}")
    table = yaml.safe_load(file.read_text()) or {}
    if "default" not in table:
        raise ValueError(f"{file} has no 'default' block")
    config = dict(table["default"])
    for key, value in (table.get(env_id) or {}).items():
        config[key] = value
    for key, value in (overrides or {}).items():
        config[key] = value
    return config


def make_env(env_id: str, env_kwargs: Mapping[str, Any], randomize: Mapping[str, Any]) -> Any:
    """One training env: the registered env, or its domain-randomized version."""
    import gymnasium as gym

    import crane_envs  # noqa: F401  (registers the ids)
    from crane_envs.wrappers import DomainRandomization

    kwargs = {k: tuple(v) if isinstance(v, list) else v for k, v in env_kwargs.items()}
    if randomize:
        ranges = {k: tuple(v) for k, v in randomize.items()}
        return DomainRandomization(env_id, ranges, **kwargs)
    return gym.make(env_id, **kwargs)


def residual_swing_callback(
    eval_env: Any, eval_freq: int, n_episodes: int, seed: int, normalize: Any = None
) -> Any:
    """Return an SB3 callback logging the mean residual swing (deg) and reward on ``eval_env``."""
    _require_train_extra()
    from stable_baselines3.common.callbacks import BaseCallback

    class ResidualSwingEval(BaseCallback):
        """Evaluate every ``eval_freq`` calls; log ``eval/residual_swing_deg``."""

        def __init__(self) -> None:
            super().__init__()
            self.history: list[dict[str, float]] = []

        def _on_step(self) -> bool:
            if self.n_calls % eval_freq == 0:
                result = evaluate_model(self.model, eval_env, n_episodes, seed, normalize)
                self.logger.record("eval/residual_swing_deg", result["residual_swing_deg"])
                self.logger.record("eval/mean_reward", result["mean_reward"])
                self.history.append({"timesteps": float(self.num_timesteps), **result})
            return True

    return ResidualSwingEval()


def evaluate_model(
    model: Any, env: Any, n_episodes: int, seed: int, normalize: Any = None
) -> dict[str, float]:
    """Run ``n_episodes`` deterministic episodes; mean residual swing (deg), reward, move time.

    ``normalize`` maps a raw observation to the model's input (a
    ``VecNormalize.normalize_obs``), if the model was trained on normalized
    observations.
    """
    swings, rewards, moves = [], [], []
    for episode in range(n_episodes):
        obs, _ = env.reset(seed=seed + episode)
        total = 0.0
        while True:
            action, _ = model.predict(
                obs if normalize is None else normalize(obs), deterministic=True
            )
            obs, reward, terminated, truncated, info = env.step(action)
            total += float(reward)
            if terminated or truncated:
                break
        metrics = info["episode_metrics"]
        swings.append(math.degrees(metrics["residual_swing"]))
        moves.append(metrics["move_time"])
        rewards.append(total)
    n = float(len(swings))
    return {
        "residual_swing_deg": sum(swings) / n,
        "mean_reward": sum(rewards) / n,
        "move_time": sum(moves) / n,
    }


VECNORMALIZE = "vecnormalize.pkl"
"""Observation-normalization statistics saved beside a model trained with ``normalize``."""


def _vecnormalize_beside(checkpoint: Path) -> Path | None:
    """Return the statistics saved with a checkpoint (``model_N_steps.zip``), if any."""
    stem = checkpoint.stem  # model_1024_steps
    prefix, _, rest = stem.partition("_")
    candidate = checkpoint.with_name(f"{prefix}_vecnormalize_{rest}.pkl")
    if candidate.is_file():
        return candidate
    beside = checkpoint.with_name(VECNORMALIZE)
    return beside if beside.is_file() else None


def _frozen_normalizer(vec_env: Any) -> Any:
    """Normalize single observations with the env's current statistics (no update)."""

    def normalize(obs: Any) -> Any:
        return vec_env.normalize_obs(obs)

    return normalize


def load_agent(run_dir: str | Path) -> Any:
    """Load a trained agent as a policy with SB3's ``predict`` on raw observations.

    Reads ``model.zip`` and, if present, ``vecnormalize.pkl`` (observations
    are then normalized with the saved statistics). SB3 archives can carry
    pickled objects: load only runs you trust.
    """
    import pickle

    import yaml

    run = Path(run_dir)
    config = yaml.safe_load((run / "config.yml").read_text())
    cls = _algorithms()[config["algo"]]
    model = cls.load(str(run / "model.zip"), device="cpu")
    stats_path = run / VECNORMALIZE
    if not stats_path.is_file():
        return model
    with stats_path.open("rb") as f:
        stats = pickle.load(f)  # trusted file, written by train()

    class NormalizedAgent:
        """The model behind the observation normalization it was trained with."""

        def __init__(self) -> None:
            self.model = model
            self.config = config

        def predict(
            self, observation: Any, state: Any = None, episode_start: Any = None,
            deterministic: bool = True,
        ) -> Any:  # fmt: skip
            obs = stats.normalize_obs(observation)
            return model.predict(obs, state, episode_start, deterministic)

        def reset(self) -> None:
            """No state between episodes."""

    return NormalizedAgent()


@dataclass(frozen=True)
class TrainResult:
    """What a training run produced."""

    run_dir: Path
    model_path: Path
    config: dict[str, Any]
    timesteps: int
    evaluation: dict[str, float]
    seconds: float


def train(
    algo: str,
    env_id: str,
    seed: int = 0,
    *,
    env_kwargs: Mapping[str, Any] | None = None,
    timesteps: int | None = None,
    hyperparams: Mapping[str, Any] | None = None,
    out: str | Path | None = None,
    resume: str | Path | None = None,
    threads: int = 1,
    eval_freq: int = 10_000,
    eval_episodes: int = 3,
    checkpoint_freq: int = 10_000,
    progress: bool = True,
    command: str | None = None,
    callbacks: Sequence[Any] = (),
) -> TrainResult:
    """Train ``algo`` on ``env_id``; save the model, config, command and evaluation.

    Parameters
    ----------
    algo : {"ppo", "sac", "td3"}
        The SB3 algorithm.
    env_id : str
        A registered crane env id.
    seed : int
        Seed of the algorithm and the envs.
    env_kwargs : mapping, optional
        Env arguments on top of the config's ``env_kwargs``.
    timesteps : int, optional
        Total env steps (default: the config's ``n_timesteps``). With
        ``resume``, the total including the checkpoint's steps.
    hyperparams : mapping, optional
        Overrides of the config (any key, including ``randomize``).
    out : path, optional
        Run folder (default ``runs/<algo>-<env>-s<seed>``).
    resume : path, optional
        A checkpoint (``.zip``) to continue from; the step count continues.
    threads : int
        ``torch.set_num_threads`` (1 is fastest for these small networks).
    eval_freq, eval_episodes, checkpoint_freq : int
        Evaluation and checkpoint periods in calls of the callbacks (steps of
        the vectorized env).
    progress : bool
        Show SB3's progress bar.
    command : str, optional
        The command line recorded in ``command.txt``.
    callbacks : sequence of SB3 callbacks, optional
        Extra callbacks run after the checkpoint and evaluation callbacks
        (e.g. the Ray Tune reporter of :mod:`agents.sweep`).
    """
    algorithms = _algorithms()
    if algo not in algorithms:
        raise ValueError(f"unknown algo {algo!r}; known: {sorted(algorithms)}")
    _, torch = _require_train_extra()
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.monitor import Monitor

    config = load_config(algo, env_id, hyperparams)
    merged_env_kwargs = {**(config.get("env_kwargs") or {}), **(env_kwargs or {})}
    config["env_kwargs"] = merged_env_kwargs
    if timesteps is not None:
        config["n_timesteps"] = int(timesteps)
    total = int(config["n_timesteps"])
    if total <= 0:
        raise ValueError(f"timesteps must be > 0, got {total}")
    n_envs = int(config.get("n_envs", 1))
    randomize = config.get("randomize") or {}
    run_dir = (
        Path(out) if out is not None else Path("runs") / (f"{algo}-{env_id.split('/')[-1]}-s{seed}")
    )
    run_dir.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(int(threads))

    vec_env = make_vec_env(
        lambda: make_env(env_id, merged_env_kwargs, randomize),
        n_envs=n_envs,
        seed=seed,
        wrapper_class=Monitor,
    )
    eval_env = make_env(env_id, merged_env_kwargs, {})
    normalize = bool(config.get("normalize", False))
    if normalize:
        from stable_baselines3.common.vec_env import VecNormalize

        stats = None if resume is None else _vecnormalize_beside(Path(resume))
        if stats is not None:
            vec_env = VecNormalize.load(str(stats), vec_env)
        else:
            vec_env = VecNormalize(vec_env, gamma=float(config.get("gamma", 0.99)))
    algo_kwargs = {k: v for k, v in config.items() if k not in RUN_KEYS}
    policy = algo_kwargs.pop("policy", "MlpPolicy")
    cls = algorithms[algo]
    if resume is not None:
        model = cls.load(str(resume), env=vec_env, tensorboard_log=str(run_dir / "tb"))
    else:
        model = cls(policy, vec_env, seed=seed, tensorboard_log=str(run_dir / "tb"), **algo_kwargs)
    obs_transform = _frozen_normalizer(vec_env) if normalize else None
    per_call = max(n_envs, 1)
    evaluation_cb = residual_swing_callback(
        eval_env, max(eval_freq // per_call, 1), eval_episodes, seed + 10_000, obs_transform
    )
    checkpoints = CheckpointCallback(
        save_freq=max(checkpoint_freq // per_call, 1),
        save_path=str(run_dir / "checkpoints"),
        name_prefix="model",
        save_vecnormalize=normalize,
    )
    remaining = total - int(model.num_timesteps) if resume is not None else total
    t0 = time.perf_counter()
    if remaining > 0:
        model.learn(
            total_timesteps=remaining,
            callback=CallbackList([checkpoints, evaluation_cb, *callbacks]),
            reset_num_timesteps=resume is None,
            progress_bar=progress,
            tb_log_name=algo,
        )
    seconds = time.perf_counter() - t0
    model_path = run_dir / "model.zip"
    model.save(str(model_path))
    if normalize:
        vec_env.save(str(run_dir / VECNORMALIZE))
    evaluation = evaluate_model(model, eval_env, eval_episodes, seed + 10_000, obs_transform)
    evaluation["timesteps"] = float(model.num_timesteps)
    evaluation["train_seconds"] = seconds
    import yaml

    resolved = {"algo": algo, "env_id": env_id, "seed": seed, "threads": threads, **config}
    (run_dir / "config.yml").write_text(yaml.safe_dump(resolved, sort_keys=True))
    (run_dir / "command.txt").write_text((command or "(called from Python)") + "\n")
    (run_dir / "eval.json").write_text(
        json.dumps({"final": evaluation, "history": evaluation_cb.history}, indent=2) + "\n"
    )
    vec_env.close()
    eval_env.close()
    return TrainResult(run_dir, model_path, resolved, int(model.num_timesteps), evaluation, seconds)


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(
        prog="python -m agents.train", description="Train a learned shaper with SB3."
    )
    parser.add_argument("--algo", required=True, choices=["ppo", "sac", "td3"])
    parser.add_argument("--env", required=True, help="env id, e.g. crane_envs/PlanarCrane-v0")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--env-kwargs",
        nargs="*",
        default=[],
        metavar="K=V",
        help="env arguments (values parsed as YAML)",
    )
    parser.add_argument(
        "--hyperparams",
        nargs="*",
        default=[],
        metavar="K=V",
        help="override config keys (values parsed as YAML)",
    )
    parser.add_argument("--timesteps", type=int, default=None, help="total env steps")
    parser.add_argument("--out", default=None, help="run folder")
    parser.add_argument("--resume", default=None, help="checkpoint .zip to continue from")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (default 1)")
    parser.add_argument("--eval-freq", type=int, default=10_000, help="env steps between evals")
    parser.add_argument("--eval-episodes", type=int, default=3)
    parser.add_argument("--checkpoint-freq", type=int, default=10_000, help="env steps")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    args = parser.parse_args(argv)
    try:
        env_kwargs = parse_pairs(args.env_kwargs, "--env-kwargs")
        hyper = parse_pairs(args.hyperparams, "--hyperparams")
        import gymnasium as gym

        import crane_envs  # noqa: F401

        if args.env not in gym.registry:
            known = sorted(k for k in gym.registry if k.startswith("crane_envs/"))
            raise ValueError(f"unknown env {args.env!r}; crane envs: {known}")
        command = "python -m agents.train " + " ".join(
            shlex.quote(a) for a in (sys.argv[1:] if argv is None else argv)
        )
        result = train(
            args.algo,
            args.env,
            args.seed,
            env_kwargs=env_kwargs,
            timesteps=args.timesteps,
            hyperparams=hyper,
            out=args.out,
            resume=args.resume,
            threads=args.threads,
            eval_freq=args.eval_freq,
            eval_episodes=args.eval_episodes,
            checkpoint_freq=args.checkpoint_freq,
            progress=not args.no_progress,
            command=command,
        )
    except (ValueError, TypeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    e = result.evaluation
    print(
        f"trained {result.timesteps} steps in {result.seconds:.1f} s; residual swing "
        f"{e['residual_swing_deg']:.3f} deg, move time {e['move_time']:.2f} s, reward "
        f"{e['mean_reward']:.1f}; saved {result.model_path}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
