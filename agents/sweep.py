r"""Training sweeps of learned shapers on Ray Tune (the ``train`` and ``ray`` extras).

Command line::

    python -m agents.sweep SWEEP.yml [--out DIR] [--resume] [--address ADDR] \
        [--num-cpus N] [--storage URI]

A sweep file (``yaml.safe_load``; :func:`load_sweep` checks it) gives the
grid of algorithms, env ids and seeds, the number of samples drawn from the
search space per grid point, the training steps and the search space of the
env arguments, the domain-randomization ranges (``randomize`` of the train
config) and the hyperparameters of each algorithm. A value is fixed unless it
is a one-key mapping naming a sampler::

    name: planar_ppo
    algorithms: [ppo]
    envs: [crane_envs/PlanarCrane-v0]
    seeds: [0, 1]
    num_samples: 1               # draws of the search space per grid point
    timesteps: 20000             # env steps per trial
    report_every: 5000           # env steps between reports and checkpoints
    env_kwargs: {}               # on top of agents/hyperparams/<algo>.yml's
    randomize: {choice: [{frequency_error: [-0.1, 0.1]}, {frequency_error: [-0.2, 0.2]}]}
    hyperparams:
      ppo: {learning_rate: {loguniform: [1.0e-4, 1.0e-3]}, n_steps: 256}
    evaluation: {frequency_errors: [-0.2, -0.1, 0.1, 0.2], seeds: 3, env_kwargs: {}}
    resources: {cpu: 1}          # per trial
    max_failures: 2              # retries of a failed trial, from its last checkpoint
    max_concurrent_trials: null
    search_seed: 0

Samplers (Ray Tune's): ``choice: [values]``, ``grid: [values]`` (every
value, a grid axis), ``uniform: [low, high]``, ``loguniform: [low, high]``,
``randint: [low, high]`` (high excluded), ``qrandint: [low, high, q]``,
``quniform: [low, high, q]``.

Each trial trains through :func:`agents.train.train` with a callback that,
every ``report_every`` env steps, saves the model (and its observation
normalization) as a Tune checkpoint and reports the trial's residual swing
on the evaluation harness (:func:`baselines.evaluation.evaluate`) to Tune: the
*robust residual swing* is the mean residual swing (deg) over the nominal
plant and the natural-frequency errors of ``evaluation`` (by cable length,
:func:`baselines.evaluation.frequency_scenarios`), ``evaluation.seeds`` moves
each, of the policy designed on the nominal configuration. A trial whose
worker fails is restarted from its last checkpoint (``max_failures`` times,
Tune's ``FailureConfig``); the step count goes on from there. The last
report of a trial evaluates the saved agent (:func:`agents.train.load_agent`)
and checkpoints its whole run folder.

The output folder (``--out``, default ``sweeps/<name>``) holds:

``results.md``, ``results.csv``
    One row per trial ranked by robust residual swing (best first): the
    trial's algorithm, env, seed and sampled values, the robust, worst and
    nominal residual swing (deg), the mean move time (s), the steps trained
    and the step its last attempt started from (a retry's checkpoint).
``best/``
    The best trial's run folder as :func:`agents.train.train` writes it
    (``model.zip``, ``config.yml``, ``command.txt`` with the equivalent
    ``python -m agents.train`` command, ``eval.json`` with the frequency sweep
    and the reports, ``normalization.npz`` if the observations are
    normalized): :func:`agents.train.load_agent` loads it without unpickling.
``ray/<name>/``
    Tune's experiment: per trial its reported results and checkpoints, and
    the experiment state that ``--resume`` continues (:meth:`ray.tune.Tuner.restore`:
    finished trials are kept, not trained again; unfinished and failed ones
    continue from their last checkpoints).
``sweep.yml``
    The sweep file as given.

Local Ray by default (``--num-cpus``, default all); ``--address`` runs on an
existing cluster, whose nodes need the packages (``pip install
"crane-shaping[train,ray]"``) and, with more than one node, a ``--storage``
that every node reaches (a shared folder or a cloud URI). Ray and
stable-baselines3 are imported only when a sweep runs. The trials'
checkpoints in Tune's experiment are SB3 archives that ``--resume`` loads with
SB3's own loading, which unpickles: resume only sweeps you trust; the
``best/`` export loads safely (:mod:`agents.archive`).
"""

from __future__ import annotations

import argparse
import csv
import functools
import json
import math
import os
import shlex
import shutil
import sys
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from crane_envs.extras import MissingExtraError, entry_point

__all__ = [
    "EXPORT_FILES",
    "SAMPLERS",
    "SweepResult",
    "SweepSpec",
    "load_sweep",
    "main",
    "robust_evaluation",
    "sweep",
    "train_command",
    "write_tables",
]

SAMPLERS: dict[str, int | None] = {
    "choice": None,
    "grid": None,
    "uniform": 2,
    "loguniform": 2,
    "randint": 2,
    "qrandint": 3,
    "quniform": 3,
}
"""Sampler names of a sweep file and their number of arguments (None: a non-empty list)."""

EXPORT_FILES = ("model.zip", "config.yml", "command.txt", "eval.json", "normalization.npz")
"""Files of a run folder that a trial's final checkpoint and the ``best/`` export hold."""

STATE_FILE = "sweep_state.json"
"""A trial checkpoint's progress: whether it is final, its metrics and the reports so far."""

ALGORITHMS = ("ppo", "sac", "td3")

_KEYS = {
    "name",
    "algorithms",
    "envs",
    "seeds",
    "num_samples",
    "timesteps",
    "report_every",
    "env_kwargs",
    "randomize",
    "hyperparams",
    "evaluation",
    "resources",
    "max_failures",
    "max_concurrent_trials",
    "search_seed",
}
_EVALUATION_KEYS = {"frequency_errors", "seeds", "env_kwargs"}
METRIC = "robust_residual_swing_deg"
"""The metric trials are ranked by (deg, lower is better)."""


# ------------------------------------------------------------------ the sweep file
def _is_sampler(value: Any) -> bool:
    return isinstance(value, Mapping) and len(value) == 1 and next(iter(value)) in SAMPLERS


def _check_space(value: Any, where: str) -> list[str]:
    """Check the samplers in ``value``; return the paths (``a.b``) of those found."""
    if _is_sampler(value):
        ((name, args),) = value.items()
        n = SAMPLERS[name]
        if not isinstance(args, list) or not args:
            raise ValueError(f"{where}: {name} takes a non-empty list, got {args!r}")
        if n is not None:
            if len(args) != n or not all(isinstance(a, (int, float)) for a in args):
                raise ValueError(f"{where}: {name} takes {n} numbers, got {args!r}")
            if not args[0] < args[1]:
                raise ValueError(f"{where}: {name} needs low < high, got {args!r}")
            if name == "loguniform" and args[0] <= 0:
                raise ValueError(f"{where}: loguniform needs low > 0, got {args!r}")
        return [where]
    if isinstance(value, Mapping):
        paths: list[str] = []
        for k, v in value.items():
            paths += _check_space(v, f"{where}.{k}")
        return paths
    return []


def _int_list(value: Any, key: str) -> list[int]:
    if isinstance(value, int) and not isinstance(value, bool):
        if value < 1:
            raise ValueError(f"{key} must be >= 1 or a list of seeds, got {value!r}")
        return list(range(value))
    if not isinstance(value, list) or not value:
        raise ValueError(f"{key} must be a number >= 1 or a non-empty list, got {value!r}")
    if not all(isinstance(v, int) and not isinstance(v, bool) for v in value):
        raise ValueError(f"{key} must hold whole numbers, got {value!r}")
    return list(value)


def _positive_int(value: Any, key: str) -> int:
    if not isinstance(value, int) or isinstance(value, bool) or value < 1:
        raise ValueError(f"{key} must be a whole number >= 1, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class SweepSpec:
    """A checked sweep file (:func:`load_sweep`); see the module docstring for the keys.

    Attributes
    ----------
    name : str
        Experiment name (Tune's, and of the default output folder).
    algorithms, envs : list of str
        Grid axes: SB3 algorithms and registered env ids.
    seeds : list of int
        Grid axis: training seeds.
    num_samples : int
        Draws of the search space per grid point.
    timesteps, report_every : int
        Env steps per trial, and between two reports (and checkpoints).
    env_kwargs : dict
        Env arguments (may hold samplers) on top of the train config's.
    randomize : dict or None
        Domain-randomization ranges (may be a sampler); None keeps each train
        config's ``randomize``.
    hyperparams : dict of str to dict
        Per algorithm, overrides of its train config (may hold samplers).
    frequency_errors : list of float
        Natural-frequency errors (fractions) of the robust evaluation, beside
        the nominal plant.
    evaluation_seeds : int
        Moves (seeds 0..n-1) per plant of the robust evaluation.
    evaluation_env_kwargs : dict
        Env arguments of the evaluation on top of the trial's (e.g. the drive).
    cpus_per_trial : float
        CPUs Ray reserves per trial.
    max_failures : int
        Retries of a failed trial from its last checkpoint.
    max_concurrent_trials : int or None
        Limit of trials running at once (None: as many as the CPUs allow).
    search_seed : int
        Seed of Tune's random search.
    source : dict
        The sweep file as loaded.
    """

    name: str
    algorithms: list[str]
    envs: list[str]
    seeds: list[int]
    timesteps: int
    report_every: int
    num_samples: int = 1
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    randomize: Any = None
    hyperparams: dict[str, dict[str, Any]] = field(default_factory=dict)
    frequency_errors: list[float] = field(default_factory=lambda: [-0.2, -0.1, 0.1, 0.2])
    evaluation_seeds: int = 3
    evaluation_env_kwargs: dict[str, Any] = field(default_factory=dict)
    cpus_per_trial: float = 1.0
    max_failures: int = 2
    max_concurrent_trials: int | None = None
    search_seed: int = 0
    source: dict[str, Any] = field(default_factory=dict)

    @classmethod
    def from_mapping(cls, doc: Mapping[str, Any], default_name: str = "sweep") -> SweepSpec:
        """Check a loaded sweep file and return its spec.

        Raises
        ------
        ValueError
            For an unknown key, algorithm, env or sampler, or a bad value (the
            message names the key).
        """
        if not isinstance(doc, Mapping):
            raise ValueError(f"a sweep file holds a mapping, got {type(doc).__name__}")
        unknown = sorted(set(doc) - _KEYS)
        if unknown:
            raise ValueError(f"unknown sweep keys {unknown}; known: {sorted(_KEYS)}")
        for key in ("algorithms", "envs", "timesteps"):
            if key not in doc:
                raise ValueError(f"the sweep file needs {key!r}")
        name = str(doc.get("name", default_name))
        if not name or any(c in name for c in "/\\") or name.startswith("."):
            raise ValueError(f"name must be a plain folder name, got {name!r}")
        algorithms = doc["algorithms"]
        if not isinstance(algorithms, list) or not algorithms:
            raise ValueError(f"algorithms must be a non-empty list, got {algorithms!r}")
        bad = [a for a in algorithms if a not in ALGORITHMS]
        if bad:
            raise ValueError(f"unknown algorithms {bad}; known: {list(ALGORITHMS)}")
        envs = doc["envs"]
        if not isinstance(envs, list) or not envs or not all(isinstance(e, str) for e in envs):
            raise ValueError(f"envs must be a non-empty list of env ids, got {envs!r}")
        import gymnasium as gym

        import crane_envs  # noqa: F401  (registers the ids)

        unknown_envs = [e for e in envs if e not in gym.registry]
        if unknown_envs:
            known = sorted(k for k in gym.registry if k.startswith("crane_envs/"))
            raise ValueError(f"unknown envs {unknown_envs}; crane envs: {known}")
        timesteps = _positive_int(doc["timesteps"], "timesteps")
        report_every = _positive_int(
            doc.get("report_every", max(timesteps // 4, 1)), "report_every"
        )
        env_kwargs = doc.get("env_kwargs") or {}
        if not isinstance(env_kwargs, Mapping) or _is_sampler(env_kwargs):
            raise ValueError(f"env_kwargs must map argument names to values, got {env_kwargs!r}")
        _check_space(env_kwargs, "env_kwargs")
        randomize = doc.get("randomize")
        if randomize is not None:
            if not isinstance(randomize, Mapping):
                raise ValueError(f"randomize must be a mapping or a sampler, got {randomize!r}")
            _check_space(randomize, "randomize")
        hyper = doc.get("hyperparams") or {}
        if not isinstance(hyper, Mapping):
            raise ValueError(f"hyperparams must map algorithms to overrides, got {hyper!r}")
        extra = sorted(set(hyper) - set(algorithms))
        if extra:
            raise ValueError(
                f"hyperparams has blocks {extra} for algorithms the sweep does not run "
                f"({algorithms}); hyperparams is keyed by algorithm"
            )
        for algo, block in hyper.items():
            if not isinstance(block, Mapping) or _is_sampler(block):
                raise ValueError(f"hyperparams.{algo} must map config keys to values")
            _check_space(block, f"hyperparams.{algo}")
        evaluation = doc.get("evaluation") or {}
        if not isinstance(evaluation, Mapping):
            raise ValueError(f"evaluation must be a mapping, got {evaluation!r}")
        bad_eval = sorted(set(evaluation) - _EVALUATION_KEYS)
        if bad_eval:
            raise ValueError(
                f"unknown evaluation keys {bad_eval}; known: {sorted(_EVALUATION_KEYS)}"
            )
        errors = evaluation.get("frequency_errors", [-0.2, -0.1, 0.1, 0.2])
        if not isinstance(errors, list) or not all(
            isinstance(e, (int, float)) and math.isfinite(e) and e > -1.0 and e != 0.0
            for e in errors
        ):
            raise ValueError(
                "evaluation.frequency_errors must be a list of nonzero fractions > -1 "
                f"(the nominal plant is always evaluated), got {errors!r}"
            )
        eval_kwargs = evaluation.get("env_kwargs") or {}
        if not isinstance(eval_kwargs, Mapping):
            raise ValueError(f"evaluation.env_kwargs must be a mapping, got {eval_kwargs!r}")
        resources = doc.get("resources") or {}
        if not isinstance(resources, Mapping) or sorted(resources) not in ([], ["cpu"]):
            raise ValueError(f"resources takes {{cpu: N}}, got {resources!r}")
        cpus = float(resources.get("cpu", 1.0))
        if not cpus > 0:
            raise ValueError(f"resources.cpu must be > 0, got {cpus!r}")
        max_failures = doc.get("max_failures", 2)
        if not isinstance(max_failures, int) or max_failures < -1:
            raise ValueError(f"max_failures must be a whole number >= -1, got {max_failures!r}")
        concurrent = doc.get("max_concurrent_trials")
        if concurrent is not None:
            concurrent = _positive_int(concurrent, "max_concurrent_trials")
        search_seed = doc.get("search_seed", 0)
        if not isinstance(search_seed, int):
            raise ValueError(f"search_seed must be a whole number, got {search_seed!r}")
        return cls(
            name=name,
            algorithms=list(algorithms),
            envs=list(envs),
            seeds=_int_list(doc.get("seeds", [0]), "seeds"),
            timesteps=timesteps,
            report_every=report_every,
            num_samples=_positive_int(doc.get("num_samples", 1), "num_samples"),
            env_kwargs=dict(env_kwargs),
            randomize=None if randomize is None else dict(randomize),
            hyperparams={a: dict(b) for a, b in hyper.items()},
            frequency_errors=[float(e) for e in errors],
            evaluation_seeds=_positive_int(evaluation.get("seeds", 3), "evaluation.seeds"),
            evaluation_env_kwargs=dict(eval_kwargs),
            cpus_per_trial=cpus,
            max_failures=int(max_failures),
            max_concurrent_trials=concurrent,
            search_seed=int(search_seed),
            source=dict(doc),
        )

    @property
    def n_trials(self) -> int:
        """Trials of the sweep: grid points (with ``grid`` samplers) times ``num_samples``."""
        n = len(self.algorithms) * len(self.envs) * len(self.seeds) * self.num_samples
        for path in self.searched():
            value: Any = self._value_at(path)
            if next(iter(value)) == "grid":
                n *= len(value["grid"])
        return n

    def _value_at(self, path: str) -> Any:
        head, *rest = path.split(".")
        roots = {
            "env_kwargs": self.env_kwargs,
            "randomize": self.randomize,
            "hyperparams": self.hyperparams,
        }
        value: Any = roots[head]
        for k in rest:
            value = value[k]
        return value

    def searched(self) -> list[str]:
        """Paths (``hyperparams.ppo.learning_rate``, ``env_kwargs.x``, ...) of the samplers."""
        paths = _check_space(self.env_kwargs, "env_kwargs")
        if self.randomize is not None:
            paths += _check_space(self.randomize, "randomize")
        for algo, block in self.hyperparams.items():
            paths += _check_space(block, f"hyperparams.{algo}")
        return paths


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and check a sweep file (YAML); the name defaults to the file's stem."""
    import yaml

    file = Path(path)
    if not file.is_file():
        raise ValueError(f"no sweep file at {file}")
    doc = yaml.safe_load(file.read_text(encoding="utf-8"))
    return SweepSpec.from_mapping(doc or {}, default_name=file.stem)


# ------------------------------------------------------------------ search space
def _domain(value: Any) -> Any:
    """Turn the samplers of a checked value into Ray Tune domains."""
    from ray import tune

    if _is_sampler(value):
        ((name, args),) = value.items()
        if name == "choice":
            return tune.choice(list(args))
        if name == "grid":
            return tune.grid_search(list(args))
        if name == "uniform":
            return tune.uniform(*args)
        if name == "loguniform":
            return tune.loguniform(*args)
        if name == "randint":
            return tune.randint(*args)
        if name == "qrandint":
            return tune.qrandint(*args)
        return tune.quniform(*args)
    if isinstance(value, Mapping):
        return {k: _domain(v) for k, v in value.items()}
    return value


def _axis(values: Sequence[Any]) -> Any:
    from ray import tune

    return tune.grid_search(list(values)) if len(values) > 1 else values[0]


def _param_space(spec: SweepSpec) -> dict[str, Any]:
    return {
        "algo": _axis(spec.algorithms),
        "env_id": _axis(spec.envs),
        "seed": _axis(spec.seeds),
        "env_kwargs": _domain(spec.env_kwargs),
        "randomize": None if spec.randomize is None else _domain(spec.randomize),
        "hyperparams": {a: _domain(spec.hyperparams.get(a, {})) for a in spec.algorithms},
        "settings": {
            "timesteps": spec.timesteps,
            "report_every": spec.report_every,
            "frequency_errors": list(spec.frequency_errors),
            "evaluation_seeds": spec.evaluation_seeds,
            "evaluation_env_kwargs": dict(spec.evaluation_env_kwargs),
        },
    }


def _trial_dirname(trial: Any) -> str:
    return str(trial.trial_id)


# ------------------------------------------------------------------ evaluation
def _plain(value: Any) -> Any:
    """Numpy scalars and tuples to plain Python values (for YAML, JSON and commands)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    item = getattr(value, "item", None)
    if callable(item) and type(value).__module__ == "numpy":
        return item()
    return value


def _load_agent_policy(run_dir: str, env: Any) -> Any:
    """PolicySpec builder: the trained agent of ``run_dir`` (the env is not needed)."""
    from agents.train import load_agent

    return load_agent(run_dir)


def _same_policy(policy: Any, env: Any) -> Any:
    return policy


def robust_evaluation(
    build: Any,
    env_id: str,
    env_kwargs: Mapping[str, Any],
    frequency_errors: Sequence[float],
    seeds: int,
) -> dict[str, Any]:
    """Residual swing of a policy over the nominal plant and natural-frequency errors.

    The policy is built by ``build(env)`` on the nominal env (a
    :class:`baselines.evaluation.PolicySpec`) and run by
    :func:`baselines.evaluation.evaluate` on the nominal plant and on the
    plants of :func:`baselines.evaluation.frequency_scenarios`, ``seeds`` moves
    each.

    Parameters
    ----------
    build : callable
        ``build(env) -> policy`` with SB3's ``predict``.
    env_id : str
        Env id.
    env_kwargs : mapping
        The nominal configuration.
    frequency_errors : sequence of float
        Relative natural-frequency errors (fractions), 0 excluded.
    seeds : int
        Moves (seeds 0..seeds-1) per plant.

    Returns
    -------
    dict
        ``robust_residual_swing_deg`` (mean over every episode, deg),
        ``worst_residual_swing_deg`` (largest mean of one plant, deg),
        ``nominal_residual_swing_deg`` (deg), ``move_time_s`` (mean, s) and
        ``by_error``: the mean residual swing (deg) per frequency error
        (keys like ``"-0.2"``, ``"0"`` the nominal plant).
    """
    from baselines import evaluation as ev

    kwargs = dict(env_kwargs)
    spec = ev.PolicySpec("agent", build)
    scenarios = ev.nominal_scenarios(env_id, seeds, env_kwargs=kwargs)
    scenarios += ev.frequency_scenarios(
        env_id, seeds, errors=tuple(frequency_errors), env_kwargs=kwargs
    )
    result = ev.evaluate([spec], scenarios, progress=False)
    by_error: dict[str, float] = {}
    for e in sorted({float(x) for x in result.column("frequency_error")}):
        swings = result.select(frequency_error=e).values("residual_swing")
        by_error[f"{e:g}"] = math.degrees(float(swings.mean()))
    swings = result.values("residual_swing")
    return {
        "robust_residual_swing_deg": math.degrees(float(swings.mean())),
        "worst_residual_swing_deg": max(by_error.values()),
        "nominal_residual_swing_deg": by_error["0"],
        "move_time_s": float(result.values("move_time").mean()),
        "by_error": by_error,
    }


# ------------------------------------------------------------------ commands
def _yaml_text(value: Any) -> str:
    """Write a value as YAML flow text that ``yaml.safe_load`` reads back as the same value."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        text = repr(value)
        if "e" in text and "." not in text.split("e")[0]:
            mantissa, exponent = text.split("e")
            text = f"{mantissa}.0e{exponent}"  # PyYAML reads 1e-05 as a string
        return text
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {_yaml_text(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_text(v) for v in value) + "]"
    raise ValueError(f"cannot write {value!r} as a command-line value")


def train_command(
    algo: str,
    env_id: str,
    seed: int,
    timesteps: int,
    env_kwargs: Mapping[str, Any],
    hyperparams: Mapping[str, Any],
) -> str:
    """Return the ``python -m agents.train`` command that trains one trial's configuration."""
    parts = ["python", "-m", "agents.train", "--algo", algo, "--env", env_id]
    parts += ["--seed", str(int(seed)), "--timesteps", str(int(timesteps))]
    if env_kwargs:
        parts += ["--env-kwargs", *(f"{k}={_yaml_text(v)}" for k, v in env_kwargs.items())]
    if hyperparams:
        parts += ["--hyperparams", *(f"{k}={_yaml_text(v)}" for k, v in hyperparams.items())]
    return " ".join(shlex.quote(p) for p in parts)


# ------------------------------------------------------------------ the trial
def _reporter(report: Any, every: int, total: int) -> Any:
    """Return an SB3 callback calling ``report(model)`` every ``every`` env steps before ``total``.

    The trial reports once more after training, on the saved agent.
    """
    from stable_baselines3.common.callbacks import BaseCallback

    class TuneReporter(BaseCallback):
        """Report to Tune (metrics and a checkpoint) every ``every`` env steps."""

        def __init__(self) -> None:
            super().__init__()
            self.next_report = every

        def _on_training_start(self) -> None:
            self.next_report = (self.num_timesteps // every + 1) * every

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next_report:
                while self.next_report <= self.num_timesteps:
                    self.next_report += every
                if self.num_timesteps < total:
                    report(self.model)
            return True

    return TuneReporter()


def _trial(config: dict[str, Any]) -> None:
    """Tune trainable: train one configuration, reporting and checkpointing as it goes."""
    from ray import tune

    from agents import train as T
    from agents.archive import NormalizationStats

    config = _plain(config)
    algo, env_id, seed = config["algo"], config["env_id"], int(config["seed"])
    settings = config["settings"]
    total = int(settings["timesteps"])
    hyper = dict(config["hyperparams"].get(algo) or {})
    if config.get("randomize") is not None:
        hyper["randomize"] = config["randomize"]
    env_kwargs = dict(config["env_kwargs"] or {})
    resolved = T.load_config(algo, env_id, hyper)
    eval_kwargs = {
        **(resolved.get("env_kwargs") or {}),
        **env_kwargs,
        **settings["evaluation_env_kwargs"],
    }
    evaluation = functools.partial(
        robust_evaluation,
        env_id=env_id,
        env_kwargs=eval_kwargs,
        frequency_errors=settings["frequency_errors"],
        seeds=int(settings["evaluation_seeds"]),
    )
    work = Path(tempfile.mkdtemp(prefix="crane-sweep-"))
    try:
        reports: list[dict[str, Any]] = []
        resume: Path | None = None
        start = 0
        checkpoint = tune.get_checkpoint()
        if checkpoint is not None:
            restored = work / "restored"
            checkpoint.to_directory(str(restored))
            state = json.loads((restored / STATE_FILE).read_text())
            if state["final"]:  # the worker stopped after its last report
                tune.report(state["metrics"], checkpoint=tune.Checkpoint.from_directory(restored))
                return
            reports = state["reports"]
            start = int(state["metrics"]["timesteps"])
            resume = restored / "model.zip"

        def metrics_of(result: Mapping[str, Any], timesteps: int, final: bool) -> dict[str, Any]:
            out = {k: v for k, v in result.items() if k != "by_error"}
            out.update(timesteps=int(timesteps), start_timesteps=start, final=int(final))
            return out

        policy_config = {
            **resolved,
            "env_id": env_id,
            "env_kwargs": {**(resolved.get("env_kwargs") or {}), **env_kwargs},
        }

        def report(model: Any) -> None:
            live = T.policy_from_model(model, policy_config, model.get_vec_normalize_env())
            result = evaluation(functools.partial(_same_policy, live))
            metrics = metrics_of(result, model.num_timesteps, final=False)
            reports.append({**metrics, "by_error": result["by_error"]})
            with tempfile.TemporaryDirectory(dir=work) as folder:
                model.save(str(Path(folder) / "model.zip"))
                stats = model.get_vec_normalize_env()
                if stats is not None:
                    NormalizationStats.from_vecnormalize(stats).save(Path(folder) / T.NORMALIZATION)
                state = {"final": False, "metrics": metrics, "reports": reports,
                         "worker_pid": os.getpid()}  # fmt: skip
                (Path(folder) / STATE_FILE).write_text(json.dumps(state, indent=1))
                tune.report(metrics, checkpoint=tune.Checkpoint.from_directory(folder))

        run_dir = work / "run"
        command = train_command(algo, env_id, seed, total, env_kwargs, hyper)
        trained = T.train(
            algo,
            env_id,
            seed,
            env_kwargs=env_kwargs,
            timesteps=total,
            hyperparams=hyper,
            out=run_dir,
            resume=resume,
            threads=1,
            eval_freq=max(total, 1),
            eval_episodes=1,
            checkpoint_freq=total + 1,  # Tune's checkpoints replace the run's own
            progress=False,
            command=command,
            callbacks=[_reporter(report, int(settings["report_every"]), total)],
        )
        final = evaluation(functools.partial(_load_agent_policy, str(run_dir)))
        metrics = metrics_of(final, trained.timesteps, final=True)
        metrics["train_seconds"] = float(trained.seconds)
        doc = json.loads((run_dir / "eval.json").read_text())
        doc["frequency_sweep"] = {
            "frequency_errors": settings["frequency_errors"],
            "seeds": int(settings["evaluation_seeds"]),
            "env_kwargs": eval_kwargs,
            **final,
        }
        doc["reports"] = reports
        doc["sweep"] = {"trial_id": tune.get_context().get_trial_id(), "config": config}
        (run_dir / "eval.json").write_text(json.dumps(doc, indent=2) + "\n")
        export = work / "export"
        export.mkdir()
        for name in EXPORT_FILES:
            if (run_dir / name).is_file():
                shutil.copy2(run_dir / name, export / name)
        state = {"final": True, "metrics": metrics, "reports": reports, "worker_pid": os.getpid()}
        (export / STATE_FILE).write_text(json.dumps(state, indent=1))
        tune.report(metrics, checkpoint=tune.Checkpoint.from_directory(export))
    finally:
        shutil.rmtree(work, ignore_errors=True)


# ------------------------------------------------------------------ the driver
@dataclass(frozen=True)
class SweepResult:
    """What a sweep produced.

    Attributes
    ----------
    out : Path
        Output folder (``results.csv``, ``results.md``, ``best/``).
    rows : list of dict
        One per trial, ranked (the rows of ``results.csv``).
    best_dir : Path or None
        The exported run folder of the best finished trial.
    experiment_path : str
        Tune's experiment folder (what ``--resume`` restores).
    complete : bool
        Whether every trial finished.
    """

    out: Path
    rows: list[dict[str, Any]]
    best_dir: Path | None
    experiment_path: str
    complete: bool


_COLUMNS = (
    "rank",
    "trial_id",
    "status",
    "algo",
    "env_id",
    "seed",
)
_METRIC_COLUMNS = (
    "robust_residual_swing_deg",
    "worst_residual_swing_deg",
    "nominal_residual_swing_deg",
    "move_time_s",
    "timesteps",
    "start_timesteps",
    "train_seconds",
)


def _searched_value(config: Mapping[str, Any], path: str) -> Any:
    head, *rest = path.split(".")
    value: Any = config.get(head)
    for k in rest:
        if not isinstance(value, Mapping) or k not in value:
            return None
        value = value[k]
    return _plain(value)


def _column_of(path: str) -> str:
    parts = path.split(".")
    return ".".join(parts[2:]) if parts[0] == "hyperparams" else path


def _rows(grid: Any, spec: SweepSpec) -> list[dict[str, Any]]:
    searched = spec.searched()
    rows = []
    for result in grid:
        metrics = dict(result.metrics or {})
        config = dict(result.config or {})
        trial_id = metrics.get("trial_id") or Path(str(result.path)).name
        if metrics.get("final") == 1:
            status = "finished"
        elif result.error is not None:
            status = "error"
        else:
            status = "unfinished"
        row: dict[str, Any] = {
            "rank": None,
            "trial_id": trial_id,
            "status": status,
            "algo": config.get("algo"),
            "env_id": config.get("env_id"),
            "seed": config.get("seed"),
        }
        for path in searched:
            parts = path.split(".")
            if parts[0] == "hyperparams" and parts[1] != config.get("algo"):
                continue
            row[_column_of(path)] = _searched_value(config, path)
        for c in _METRIC_COLUMNS:
            row[c] = metrics.get(c)
        row["error"] = None if result.error is None else type(result.error).__name__
        row["_checkpoint"] = result.checkpoint if status == "finished" else None
        rows.append(row)

    def key(r: Mapping[str, Any]) -> tuple[int, float, str]:
        value = r["robust_residual_swing_deg"]
        ok = r["status"] == "finished" and value is not None and math.isfinite(value)
        return (0 if ok else 1, float(value) if ok else math.inf, str(r["trial_id"]))

    rows.sort(key=key)
    for i, r in enumerate(rows, 1):
        r["rank"] = i if r["status"] == "finished" else None
    return rows


def _columns(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    seen: dict[str, None] = {}
    for r in rows:
        for k in r:
            if not k.startswith("_"):
                seen.setdefault(k, None)
    return list(seen)


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (dict, list)):
        return json.dumps(value)
    return str(value)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def write_tables(rows: Sequence[Mapping[str, Any]], out: Path, spec: SweepSpec) -> list[Path]:
    """Write ``results.csv`` (full precision) and ``results.md`` (the ranking) into ``out``."""
    columns = _columns(rows)
    csv_path = out / "results.csv"
    with csv_path.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(columns)
        for r in rows:
            values = [r.get(c) for c in columns]
            writer.writerow(
                [
                    "" if v is None else (json.dumps(v) if isinstance(v, (dict, list)) else v)
                    for v in values
                ]
            )
    errors = ", ".join(f"{100 * e:+g} %" for e in spec.frequency_errors)
    lines = [
        f"# Sweep {spec.name}",
        "",
        f"{_count(len(rows), 'trial')} ({sum(r['status'] == 'finished' for r in rows)} "
        f"finished), {spec.timesteps} env steps each, ranked by the robust residual swing: the "
        f"mean residual swing (deg) over the nominal plant and the natural-frequency errors "
        f"{errors} (by cable length), {_count(spec.evaluation_seeds, 'move')} each. Worst: the "
        "largest mean of one plant. start_timesteps: where the trial's last attempt started "
        "(a retry continues from its last checkpoint).",
        "",
        "| " + " | ".join(columns) + " |",
        "|" + "---|" * len(columns),
    ]
    lines += ["| " + " | ".join(_cell(r.get(c)) for c in columns) + " |" for r in rows]
    md_path = out / "results.md"
    md_path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return [csv_path, md_path]


def _export_best(rows: Sequence[Mapping[str, Any]], out: Path) -> Path | None:
    best = next((r for r in rows if r["status"] == "finished" and r["_checkpoint"]), None)
    target = out / "best"
    if target.exists():
        shutil.rmtree(target)
    if best is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        best["_checkpoint"].to_directory(tmp)
        target.mkdir(parents=True)
        for name in EXPORT_FILES:
            if (Path(tmp) / name).is_file():
                shutil.copy2(Path(tmp) / name, target / name)
    return target


_SIGNALS = ("SIGINT", "SIGUSR1")


def _signal_handlers() -> dict[int, Any]:
    """Return the handlers Tune replaces during a run (Ctrl+C stops a sweep gracefully)."""
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        return {}
    numbers = [getattr(signal, name) for name in _SIGNALS if hasattr(signal, name)]
    return {n: signal.getsignal(n) for n in numbers}


def _restore_signal_handlers(handlers: Mapping[int, Any]) -> None:
    import signal

    for number, handler in handlers.items():
        if handler is not None:
            signal.signal(number, handler)


def sweep(
    spec: SweepSpec | str | Path,
    *,
    out: str | Path | None = None,
    resume: bool = False,
    address: str | None = None,
    num_cpus: int | None = None,
    storage: str | None = None,
    verbose: int = 1,
    callbacks: Sequence[Any] = (),
) -> SweepResult:
    """Run (or resume) a sweep on Ray Tune; write the ranking and export the best trial.

    Parameters
    ----------
    spec : SweepSpec or path
        The sweep, or its YAML file (:func:`load_sweep`).
    out : path, optional
        Output folder (default ``sweeps/<name>``).
    resume : bool
        Continue the interrupted sweep of ``out`` (Tune's
        :meth:`~ray.tune.Tuner.restore`): finished trials are kept, unfinished
        and failed ones continue from their last checkpoints. The sweep file
        must be the one the sweep started with (``<out>/sweep.yml``).
    address : str, optional
        An existing Ray cluster (default: a local Ray, shut down at the end;
        a Ray session already running in this process is used as it is).
    num_cpus : int, optional
        CPUs of the local Ray (default: all).
    storage : str, optional
        Where Tune keeps results and checkpoints (default ``<out>/ray``); on a
        multi-node cluster, a folder or URI every node reaches.
    verbose : int
        Tune's console output (0 silent, 1 status, 2 every result).
    callbacks : sequence of ray.tune.Callback
        Extra Tune callbacks of the driver, for a new sweep (Tune saves them
        with the experiment: a resumed sweep runs the original ones).

    Returns
    -------
    SweepResult

    Raises
    ------
    ImportError
        Without the ``ray`` or ``train`` extra (the message names it).
    ValueError
        For a bad sweep file, resuming where there is no sweep, or starting
        a new sweep where one already is.
    """
    from baselines.evaluation.ray_backend import ray_session, require_ray

    require_ray("agents.sweep")
    from agents.train import require_train_extra

    require_train_extra()
    from ray import tune
    from ray.tune.search.basic_variant import BasicVariantGenerator

    source_file = None if isinstance(spec, SweepSpec) else Path(spec)
    spec = spec if isinstance(spec, SweepSpec) else load_sweep(spec)
    out_dir = Path(out if out is not None else Path("sweeps") / spec.name).resolve()
    storage_path = storage if storage is not None else str(out_dir / "ray")
    local_storage = "://" not in storage_path
    if local_storage:
        storage_path = str(Path(storage_path).resolve())
    experiment = f"{storage_path.rstrip('/')}/{spec.name}"
    if resume:
        if not tune.Tuner.can_restore(experiment):
            raise ValueError(f"there is no sweep to resume at {experiment}")
    elif local_storage and Path(experiment).exists():
        raise ValueError(
            f"{experiment} holds a sweep already: pass --resume to continue it, or another --out"
        )
    recorded = out_dir / "sweep.yml"
    if resume and recorded.is_file() and spec.source:
        import yaml

        if yaml.safe_load(recorded.read_text(encoding="utf-8")) != spec.source:
            raise ValueError(
                f"the sweep file differs from the one this sweep started with ({recorded}); "
                "--resume continues the sweep as it was started"
            )
    out_dir.mkdir(parents=True, exist_ok=True)
    if source_file is not None:
        shutil.copyfile(source_file, out_dir / "sweep.yml")
    elif spec.source:
        import yaml

        (out_dir / "sweep.yml").write_text(yaml.safe_dump(spec.source, sort_keys=False))
    trainable = tune.with_resources(_trial, {"cpu": spec.cpus_per_trial})
    with ray_session(address, num_cpus):
        if resume:
            tuner = tune.Tuner.restore(
                experiment, trainable, resume_unfinished=True, resume_errored=True
            )
        else:
            tuner = tune.Tuner(
                trainable,
                param_space=_param_space(spec),
                tune_config=tune.TuneConfig(
                    num_samples=spec.num_samples,
                    # the generator limits the trials itself: Tune ignores max_concurrent_trials
                    # beside a SearchGenerator (it wraps only a Searcher)
                    search_alg=BasicVariantGenerator(
                        random_state=spec.search_seed,
                        max_concurrent=spec.max_concurrent_trials or 0,
                    ),
                    trial_dirname_creator=_trial_dirname,
                    reuse_actors=True,  # a worker's imports (torch, SB3) serve its next trials
                ),
                run_config=tune.RunConfig(
                    name=spec.name,
                    storage_path=storage_path,
                    failure_config=tune.FailureConfig(max_failures=spec.max_failures),
                    # every checkpoint is kept (a few small SB3 archives per trial)
                    checkpoint_config=tune.CheckpointConfig(num_to_keep=None),
                    verbose=verbose,
                    callbacks=list(callbacks) or None,
                ),
            )
        handlers = _signal_handlers()
        try:
            grid = tuner.fit()
        finally:
            _restore_signal_handlers(handlers)
        rows = _rows(grid, spec)
        write_tables(rows, out_dir, spec)
        best = _export_best(rows, out_dir)
    complete = all(r["status"] == "finished" for r in rows) and len(rows) == spec.n_trials
    return SweepResult(
        out_dir,
        [{k: v for k, v in r.items() if not k.startswith("_")} for r in rows],
        best,
        experiment,
        complete,
    )


_PROG = "python -m agents.sweep"
_DESCRIPTION = (
    "Run a sweep of learned-shaper trainings on Ray Tune, rank the trials by robust residual "
    "swing and export the best one."
)


@entry_point(_PROG)
def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry point; exit status 0 when every trial finished, 1 if not, 2 on errors."""
    parser = argparse.ArgumentParser(prog=_PROG, description=_DESCRIPTION)
    parser.add_argument("sweep_file", metavar="SWEEP.yml", help="the sweep file (YAML)")
    parser.add_argument("--out", default=None, help="output folder (default sweeps/<name>)")
    parser.add_argument(
        "--resume",
        action="store_true",
        help="continue the interrupted sweep of --out; finished trials are not trained again",
    )
    parser.add_argument(
        "--address",
        default=None,
        metavar="ADDR",
        help="an existing Ray cluster (auto, ray://HOST:10001, HOST:6379); default: local Ray",
    )
    parser.add_argument("--num-cpus", type=int, default=None, help="CPUs of the local Ray")
    parser.add_argument(
        "--storage",
        default=None,
        metavar="URI",
        help="Tune's results and checkpoints (default OUT/ray); on a multi-node cluster, "
        "a folder or URI every node reaches",
    )
    parser.add_argument("--quiet", action="store_true", help="no Tune status output")
    args = parser.parse_args(argv)
    try:
        result = sweep(
            args.sweep_file,
            out=args.out,
            resume=args.resume,
            address=args.address,
            num_cpus=args.num_cpus,
            storage=args.storage,
            verbose=0 if args.quiet else 1,
        )
    except (MissingExtraError, ModuleNotFoundError):
        raise  # entry_point prints a missing extra
    except (ValueError, ImportError, ConnectionError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print((result.out / "results.md").read_text(encoding="utf-8"))
    if result.best_dir is not None:
        print(f"best trial exported to {result.best_dir}")
    if not result.complete:
        print(
            f"not every trial finished; continue with: {_PROG} "
            f"{shlex.quote(args.sweep_file)} --out {shlex.quote(str(result.out))} --resume",
            file=sys.stderr,
        )
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
