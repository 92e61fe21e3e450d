r"""Train a learned shaper with stable-baselines3 (the ``train`` extra).

Command line::

    python -m agents.train --algo ppo --env crane_envs/PlanarCrane-v0 --seed 0 \
        [--env-kwargs ideal_drive=true ...] [--timesteps N] [--out DIR] [--resume CKPT]

Hyperparameters come from ``agents/hyperparams/<algo>.yml`` (``yaml.safe_load``),
the env's block over the ``default`` block, then ``--hyperparams k=v``
overrides. The crane envs train on their native vector env by default
(``n_envs`` cranes in one physics batch, :mod:`agents.vec_env`;
``vec_env: dummy`` in the config gives SB3's ``DummyVecEnv`` of single envs).
``randomize`` in the config trains on a band of plants, each crane drawing its
own per episode (:class:`crane_envs.wrappers.DomainRandomization`), and
``residual`` on the correction windows of a baseline
(:mod:`agents.residual`); ``normalize`` wraps the
training envs in SB3's ``VecNormalize`` and saves its statistics as
``normalization.npz`` (:func:`load_agent` applies them). Each run writes into its
folder: ``model.zip``, the resolved ``config.yml``, the exact ``command.txt``,
``eval.json`` (residual swing of the final evaluation), ``checkpoints/`` and
TensorBoard logs in ``tb/``. An evaluation callback reports the mean residual
swing (``crane_envs.metrics``) as well as the reward.

Loading unpickles nothing by default (:mod:`agents.archive`): the policy is
rebuilt from ``config.yml`` and gets the archive's weights through
``torch.load(..., weights_only=True)``; the statistics are numpy arrays.
``load_agent(..., trusted=True)`` and ``--resume`` use SB3's own loading,
which unpickles: only for files you trust (your own runs and checkpoints).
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
from typing import TYPE_CHECKING, Any

from agents.archive import NORMALIZATION
from agents.residual import RESIDUAL_KEYS
from crane_envs.extras import entry_point

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import NDArray
    from stable_baselines3.common.vec_env import VecEnv, VecNormalize

__all__ = [
    "HYPERPARAMS",
    "NORMALIZATION",
    "RESIDUAL_KEYS",
    "RUN_KEYS",
    "VECNORMALIZE",
    "Agent",
    "TrainResult",
    "add_pairs_option",
    "algo_arguments",
    "default_vec_env",
    "env_kwargs_from_config",
    "evaluate_model",
    "load_agent",
    "load_config",
    "main",
    "make_env",
    "parse_pairs",
    "parse_value",
    "policy_from_model",
    "require_train_extra",
    "residual_base",
    "residual_swing_callback",
    "train",
]

HYPERPARAMS = Path(__file__).parent / "hyperparams"
RUN_KEYS = ("n_timesteps", "n_envs", "env_kwargs", "randomize", "normalize", "residual", "vec_env")
"""Config keys that belong to the run, not to the SB3 algorithm."""

_RESOLVED_KEYS = ("algo", "env_id", "seed", "threads")
# the keys train() adds to a run's config.yml beside the config's own


def algo_arguments(config: Mapping[str, Any]) -> tuple[str, dict[str, Any]]:
    """Return a config's SB3 policy and the keyword arguments of its algorithm.

    Every key but the run's (:data:`RUN_KEYS`), those a saved ``config.yml``
    adds (``algo``, ``env_id``, ``seed``, ``threads``) and ``policy``
    (default ``"MlpPolicy"``) goes to the algorithm.
    """
    kwargs = {k: v for k, v in config.items() if k not in RUN_KEYS + _RESOLVED_KEYS}
    return str(kwargs.pop("policy", "MlpPolicy")), kwargs


def require_train_extra(what: str = "training") -> tuple[Any, Any]:
    """Return the ``stable_baselines3`` and ``torch`` modules, or raise naming the train extra.

    Raises
    ------
    crane_envs.extras.MissingExtraError
        If a module of the ``train`` extra is not installed.
    """
    from crane_envs.extras import require

    require("train", what)
    import stable_baselines3 as sb3
    import torch

    return sb3, torch


def _algorithms() -> dict[str, Any]:
    sb3, _ = require_train_extra()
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


def add_pairs_option(parser: argparse.ArgumentParser, option: str, description: str) -> None:
    """Add a ``KEY=VALUE ...`` option to ``parser``; read it back with :func:`parse_pairs`.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    option : str
        The option, e.g. ``"--hyperparams"``.
    description : str
        Its help text.
    """
    parser.add_argument(option, nargs="*", default=[], metavar="KEY=VALUE", help=description)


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


def env_kwargs_from_config(env_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """Return a config's ``env_kwargs`` as env keyword arguments: YAML lists become tuples.

    Parameters
    ----------
    env_kwargs : mapping
        The ``env_kwargs`` block of a config (e.g. ``{"actuated": ["slew"]}``).

    Returns
    -------
    dict
        The same keys, lists as tuples (``{"actuated": ("slew",)}``).
    """
    return {k: tuple(v) if isinstance(v, list) else v for k, v in env_kwargs.items()}


def residual_base(
    env_id: str, env_kwargs: Mapping[str, Any], residual: Mapping[str, Any], env: Any = None
) -> Any:
    """Build a residual agent's base policy on the nominal ``env`` (default: of ``env_kwargs``).

    ``env_kwargs`` as a config holds them (YAML lists allowed); see
    :func:`agents.residual.residual_base`, which checks the ``residual`` block.
    """
    from agents.residual import residual_base as build

    return build(env_id, env_kwargs_from_config(env_kwargs), residual, env)


def default_vec_env(env_id: str) -> str:
    """Return ``"native"`` if ``env_id`` has a native vector env, else ``"dummy"``."""
    import gymnasium as gym

    import crane_envs  # noqa: F401  (registers the ids)

    return "native" if gym.spec(env_id).vector_entry_point is not None else "dummy"


def make_env(
    env_id: str,
    env_kwargs: Mapping[str, Any],
    randomize: Mapping[str, Any],
    residual: Mapping[str, Any] | None = None,
) -> Any:
    """One training env: the registered env or its domain-randomized version, and the residual.

    ``residual`` (the config's block: ``base``, ``scale``, ``deadband``,
    ``reward``) wraps the env in :class:`agents.residual.ResidualShaping`
    with the base policy designed on the nominal env.
    """
    import gymnasium as gym

    import crane_envs  # noqa: F401  (registers the ids)
    from crane_envs.wrappers import DomainRandomization

    kwargs = env_kwargs_from_config(env_kwargs)
    if randomize:
        ranges = {k: tuple(v) for k, v in randomize.items()}
        env: Any = DomainRandomization(env_id, ranges, **kwargs)
    else:
        env = gym.make(env_id, **kwargs)
    if not residual:
        return env
    from agents.residual import ResidualShaping, correction_settings

    base = residual_base(env_id, kwargs, residual)
    return ResidualShaping(
        env, base, **correction_settings(residual), reward=residual.get("reward")
    )


def residual_swing_callback(
    eval_env: Any, eval_freq: int, n_episodes: int, seed: int, policy: Any = None
) -> Any:
    """Return an SB3 callback logging :func:`evaluate_model`'s figures (``eval/...``).

    ``policy`` is what is evaluated (default the model being trained); pass
    the model's :class:`Agent` (:func:`policy_from_model`) for normalized
    observations or a residual agent.
    """
    require_train_extra()
    from stable_baselines3.common.callbacks import BaseCallback

    class ResidualSwingEval(BaseCallback):
        """Evaluate every ``eval_freq`` calls; log ``eval/residual_swing_deg`` and the rest."""

        def __init__(self) -> None:
            super().__init__()
            self.history: list[dict[str, float]] = []

        def _on_step(self) -> bool:
            if self.n_calls % eval_freq == 0:
                evaluated = self.model if policy is None else policy
                result = evaluate_model(evaluated, eval_env, n_episodes, seed)
                for key, value in result.items():
                    self.logger.record(f"eval/{key}", value)
                self.history.append({"timesteps": float(self.num_timesteps), **result})
            return True

    return ResidualSwingEval()


def evaluate_model(
    model: Any, env: Any, n_episodes: int, seed: int, normalize: Any = None
) -> dict[str, float]:
    """Run ``n_episodes`` deterministic episodes; return the means of their figures.

    For a crane env: ``residual_swing_deg``, ``move_time`` (s) and
    ``mean_reward``; for ``ShaperDesign-v0`` (no episode metrics):
    ``worst_vibration`` (fraction), ``duration`` (s) and ``mean_reward``.
    ``normalize`` maps a raw observation to the model's input (a
    ``VecNormalize.normalize_obs``), if the model was trained on normalized
    observations.
    """
    figures: dict[str, list[float]] = {}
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
        metrics = info.get("episode_metrics")
        if metrics is not None:
            episode_figures = {
                "residual_swing_deg": math.degrees(metrics["residual_swing"]),
                "move_time": float(metrics["move_time"]),
            }
        else:
            episode_figures = {
                k: float(info[k]) for k in ("worst_vibration", "duration") if k in info
            }
        episode_figures["mean_reward"] = total
        for k, v in episode_figures.items():
            figures.setdefault(k, []).append(v)
    return {k: sum(v) / len(v) for k, v in figures.items()}


VECNORMALIZE = "vecnormalize.pkl"
"""SB3's pickled ``VecNormalize`` (checkpoints; run folders of earlier versions)."""


def _vecnormalize_beside(checkpoint: Path) -> Path | None:
    """Return the statistics saved with a checkpoint (``model_N_steps.zip``), if any.

    Those of a checkpoint (SB3's ``model_vecnormalize_N_steps.pkl``) first,
    then the folder's ``normalization.npz``, then its ``vecnormalize.pkl``.
    """
    stem = checkpoint.stem  # model_1024_steps
    prefix, _, rest = stem.partition("_")
    candidate = checkpoint.with_name(f"{prefix}_vecnormalize_{rest}.pkl")
    if candidate.is_file():
        return candidate
    for name in (NORMALIZATION, VECNORMALIZE):
        beside = checkpoint.with_name(name)
        if beside.is_file():
            return beside
    return None


def _spaces_env(config: Mapping[str, Any]) -> Any:
    """Return the env whose spaces a run's model has (the training env, not randomized)."""
    return make_env(
        config["env_id"], config.get("env_kwargs") or {}, {}, config.get("residual") or None
    )


def load_agent(run_dir: str | Path, env: Any = None, *, trusted: bool = False) -> Any:
    """Load a trained agent as a policy with SB3's ``predict`` on the env's raw observations.

    Reads ``config.yml``, ``model.zip`` and, if present,
    ``normalization.npz`` (observations are then normalized with the saved
    statistics). By default nothing is unpickled (:mod:`agents.archive`):
    the policy is rebuilt from the config and loaded with the archive's
    weights only. A residual agent (config key ``residual``) gets its base
    policy designed on ``env`` (the nominal env; default: built from the
    run's ``env_id`` and ``env_kwargs``).

    Parameters
    ----------
    run_dir : path
        A run folder of :func:`train` (or a shipped agent in ``agents/models``).
    env : gymnasium.Env, optional
        The nominal env a residual agent's base policy is designed on.
    trusted : bool
        Load with SB3's ``Model.load`` and unpickle ``vecnormalize.pkl`` if the
        folder has no ``normalization.npz`` (runs of earlier versions). Either
        runs any code the files name: only for folders you trust.

    Raises
    ------
    agents.archive.UnsafeArchiveError
        Without ``trusted``, for a folder whose statistics exist only as a pickle.
    FileNotFoundError
        For a folder without ``config.yml`` or ``model.zip``, or without the
        statistics of a model trained on normalized observations.
    """
    import yaml

    from agents.archive import NormalizationStats, UnsafeArchiveError, load_model

    run = Path(run_dir)
    for name in ("config.yml", "model.zip"):
        if not (run / name).is_file():
            raise FileNotFoundError(f"run_dir {str(run)!r} has no {name}: not a run folder")
    config = yaml.safe_load((run / "config.yml").read_text())
    safe_stats, pickled_stats = run / NORMALIZATION, run / VECNORMALIZE
    stats: Any = None
    if trusted:
        import pickle

        model = _algorithms()[config["algo"]].load(str(run / "model.zip"), device="cpu")
        if not safe_stats.is_file() and pickled_stats.is_file():
            with pickled_stats.open("rb") as f:
                stats = pickle.load(f)  # the caller trusts this folder
    elif not safe_stats.is_file() and pickled_stats.is_file():
        raise UnsafeArchiveError(
            f"{run} keeps its normalization statistics only as a pickle ({VECNORMALIZE}), "
            "which can run code when loaded: if you trust the folder, pass trusted=True, or "
            f"write {NORMALIZATION} once with agents.archive.convert_run({str(run)!r})"
        )
    else:
        algorithms = _algorithms()
        if config.get("algo") not in algorithms:
            raise ValueError(
                f"config.yml's algo must be one of {sorted(algorithms)}, got {config.get('algo')!r}"
            )
        spaces = _spaces_env(config)
        try:
            model = load_model(
                run / "model.zip", algorithms[config["algo"]], *algo_arguments(config), spaces
            )
        finally:
            spaces.close()
    if stats is None and safe_stats.is_file():
        stats = NormalizationStats.load(safe_stats)
    if stats is None and config.get("normalize"):
        raise FileNotFoundError(
            f"run_dir {str(run)!r} was trained on normalized observations (normalize: true) "
            f"but has no {NORMALIZATION}: its actions would be wrong without it"
        )
    return policy_from_model(model, config, stats, env)


def policy_from_model(
    model: Any, config: Mapping[str, Any], stats: Any = None, env: Any = None
) -> Any:
    """Wrap a model (trained or in training) as the policy :func:`load_agent` returns.

    Parameters
    ----------
    model : stable_baselines3 model
        The model.
    config : mapping
        Its resolved config (``env_id``, ``env_kwargs``, ``residual``).
    stats : VecNormalize or agents.archive.NormalizationStats, optional
        Observation statistics to normalize with (``model.get_vec_normalize_env()``).
    env : gymnasium.Env, optional
        The nominal env a residual agent's base policy is designed on
        (default: built from ``env_id`` and ``env_kwargs``).
    """
    residual = config.get("residual")
    command = None
    if residual:
        import gymnasium as gym

        import crane_envs  # noqa: F401  (registers the ids)
        from agents.residual import ResidualCommand, correction_settings

        nominal = env
        if nominal is None:
            nominal = gym.make(
                config["env_id"], **env_kwargs_from_config(config.get("env_kwargs") or {})
            )
        base = residual_base(config["env_id"], {}, residual, nominal)
        command = ResidualCommand.for_env(base, nominal, **correction_settings(residual))
        if env is None:
            nominal.close()
    return Agent(model, dict(config), stats, command)


class Agent:
    """A trained agent as a policy: observation normalization and the residual command.

    Parameters
    ----------
    model : stable_baselines3 model
        The trained model.
    config : dict
        The run's resolved config.
    stats : VecNormalize, agents.archive.NormalizationStats or None
        Observation statistics the model was trained with.
    command : ResidualCommand or None
        For a residual agent, its base policy and combination rule.
    """

    def __init__(self, model: Any, config: dict[str, Any], stats: Any, command: Any) -> None:
        self.model = model
        self.config = config
        self._stats = stats
        self.command = command
        self._time_index = None if command is None else command._time_index

    def predict(
        self,
        observation: NDArray[Any],
        state: tuple[NDArray[Any], ...] | None = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[Any], tuple[NDArray[Any], ...] | None]:
        """Return the action for one raw observation (SB3's ``predict`` signature and types)."""
        obs = observation
        if self.command is None:
            if self._stats is not None:
                obs = self._stats.normalize_obs(obs)
            action, next_state = self.model.predict(obs, state, episode_start, deterministic)
            return action, next_state
        import numpy as np

        obs = np.asarray(obs)
        if obs.ndim != 1:
            raise ValueError("a residual agent acts on one env: observation must be 1-D")
        start = (
            bool(np.asarray(episode_start).reshape(-1)[0])
            if episode_start is not None
            else obs[self._time_index] == 0.0
        )
        if start:
            self.command.reset()
        base = self.command.base_action(obs, bool(start))
        if not self.command.in_window:  # the correction would be ignored: skip the network
            return self.command.combine(base, None), None
        aug = self.command.observation(obs, base)
        if self._stats is not None:
            aug = self._stats.normalize_obs(aug)
        action, _ = self.model.predict(aug, None, None, deterministic)
        return self.command.combine(base, action), None

    def reset(self) -> None:
        """Start an episode (the residual base policy forgets its history)."""
        if self.command is not None:
            self.command.reset()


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
    _, torch = require_train_extra()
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

    residual = config.get("residual") or None
    kind = config.get("vec_env") or default_vec_env(env_id)
    config["vec_env"] = kind  # recorded in config.yml
    if kind not in ("dummy", "native"):
        raise ValueError(f"vec_env must be 'dummy' or 'native', got {kind!r}")
    if kind == "native":
        # the native vector env of N cranes in one space, through the SB3 adapters
        if default_vec_env(env_id) != "native":
            raise ValueError(f"vec_env 'native': {env_id} has no native vector env; use 'dummy'")
        from stable_baselines3.common.vec_env import VecMonitor

        from agents.vec_env import make_native_residual_vec_env, make_native_vec_env

        native_kwargs = env_kwargs_from_config(merged_env_kwargs)
        ranges = {k: tuple(v) for k, v in randomize.items()} or None
        if residual:
            native: Any = make_native_residual_vec_env(
                env_id, n_envs, seed, residual, ranges, **native_kwargs
            )
        else:
            native = make_native_vec_env(env_id, n_envs, seed, randomize=ranges, **native_kwargs)
        vec_env: VecEnv = VecMonitor(native)
    else:
        vec_env = make_vec_env(
            lambda: make_env(env_id, merged_env_kwargs, randomize, residual),
            n_envs=n_envs,
            seed=seed,
            wrapper_class=Monitor,
        )
    # evaluated on full episodes of the band it trains on (fixed seeds draw the same
    # plants each time)
    eval_env = make_env(env_id, merged_env_kwargs, randomize)
    normalize = bool(config.get("normalize", False))
    normalizer: VecNormalize | None = None
    if normalize:
        from stable_baselines3.common.vec_env import VecNormalize

        stats = None if resume is None else _vecnormalize_beside(Path(resume))
        if stats is not None and stats.suffix == ".npz":
            from agents.archive import NormalizationStats

            normalizer = NormalizationStats.load(stats).apply_to(VecNormalize(vec_env))
        elif stats is not None:
            normalizer = VecNormalize.load(str(stats), vec_env)  # a checkpoint of this run
        else:
            normalizer = VecNormalize(vec_env, gamma=float(config.get("gamma", 0.99)))
        vec_env = normalizer
    policy, algo_kwargs = algo_arguments(config)
    cls = algorithms[algo]
    if resume is not None:
        model = cls.load(str(resume), env=vec_env, tensorboard_log=str(run_dir / "tb"))
    else:
        model = cls(policy, vec_env, seed=seed, tensorboard_log=str(run_dir / "tb"), **algo_kwargs)
    # the policy as load_agent will return it: the normalization's current
    # statistics (no update) and, for a residual agent, its base command
    live = policy_from_model(model, {**config, "env_id": env_id}, vec_env if normalize else None)
    per_call = max(n_envs, 1)
    evaluation_cb = residual_swing_callback(
        eval_env, max(eval_freq // per_call, 1), eval_episodes, seed + 10_000, live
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
    if normalizer is not None:
        from agents.archive import NormalizationStats

        NormalizationStats.from_vecnormalize(normalizer).save(run_dir / NORMALIZATION)
    evaluation = evaluate_model(live, eval_env, eval_episodes, seed + 10_000)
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


@entry_point("python -m agents.train")
def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point."""
    parser = argparse.ArgumentParser(
        prog="python -m agents.train", description="Train a learned shaper with SB3."
    )
    parser.add_argument(
        "--algo",
        required=True,
        choices=["ppo", "sac", "td3"],
        help="stable-baselines3 algorithm; its settings come from agents/hyperparams/<algo>.yml",
    )
    parser.add_argument("--env", required=True, help="env id, e.g. crane_envs/PlanarCrane-v0")
    parser.add_argument(
        "--seed", type=int, default=0, help="seed of the agent and the envs (default 0)"
    )
    add_pairs_option(parser, "--env-kwargs", "env arguments (values parsed as YAML)")
    add_pairs_option(parser, "--hyperparams", "override config keys (values parsed as YAML)")
    parser.add_argument(
        "--timesteps",
        type=int,
        default=None,
        help="total env steps (default: the config's n_timesteps)",
    )
    parser.add_argument(
        "--out", default=None, help="run folder (default runs/<algo>-<env>-s<seed>)"
    )
    parser.add_argument("--resume", default=None, help="checkpoint .zip to continue from")
    parser.add_argument("--threads", type=int, default=1, help="torch threads (default 1)")
    parser.add_argument(
        "--eval-freq", type=int, default=10_000, help="env steps between evals (default 10000)"
    )
    parser.add_argument(
        "--eval-episodes",
        type=int,
        default=3,
        help="episodes per evaluation (default 3)",
    )
    parser.add_argument(
        "--checkpoint-freq",
        type=int,
        default=10_000,
        help="env steps between checkpoints (default 10000)",
    )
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
    if "residual_swing_deg" in e:
        figures = (
            f"residual swing {e['residual_swing_deg']:.3f} deg, move time {e['move_time']:.2f} s"
        )
    else:
        figures = f"worst vibration {e['worst_vibration']:.4f}, duration {e['duration']:.3f} s"
    print(
        f"trained {result.timesteps} steps in {result.seconds:.1f} s; {figures}, reward "
        f"{e['mean_reward']:.1f}; saved {result.model_path}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
