r"""Loading agents without unpickling: weights, normalization statistics and the policy.

An SB3 archive (``model.zip``) holds the policy's weights as ``.pth`` state
dicts beside a ``data`` entry whose class parameters, spaces and schedules
are cloudpickled; ``VecNormalize.save`` writes a pickle. Unpickling runs
whatever code the file names, so a downloaded agent could run anything on
load. The safe path reads neither:

- the weights through SB3's ``load_from_zip_file(..., load_data=False)``,
  which reads only the ``.pth`` entries, with ``torch.load(...,
  weights_only=True)`` (tensors and plain containers, no code);
- the policy rebuilt from the run's ``config.yml`` (``yaml.safe_load``: the
  algorithm, its hyperparameters and the env the spaces come from), then
  ``set_parameters`` with an exact match of every state dict;
- the observation-normalization statistics from ``normalization.npz``
  (:data:`NORMALIZATION`, ``numpy.load(..., allow_pickle=False)``).

:func:`agents.train.load_agent` takes this path unless called with
``trusted=True``, which restores SB3's own ``Model.load`` and a pickled
``vecnormalize.pkl`` for folders you trust (e.g. your own runs of an older
version). :func:`convert_run` writes the safe statistics of such a folder.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "NORMALIZATION",
    "PICKLED_NORMALIZATION",
    "NormalizationStats",
    "UnsafeArchiveError",
    "convert_run",
    "load_model",
]

NORMALIZATION = "normalization.npz"
"""Observation-normalization statistics beside a model trained with ``normalize`` (numpy)."""

PICKLED_NORMALIZATION = "vecnormalize.pkl"
"""SB3's pickled ``VecNormalize`` (written by earlier versions; loaded only when trusted)."""


class UnsafeArchiveError(ValueError):
    """A run folder can be loaded only by unpickling: pass ``trusted=True`` if you trust it."""


@dataclass(frozen=True)
class NormalizationStats:
    r"""Running mean and variance of observations (and returns), as SB3's ``VecNormalize``.

    :meth:`normalize_obs` is ``VecNormalize.normalize_obs`` for a flat
    ``Box`` observation: :math:`\mathrm{clip}((o - \mu) / \sqrt{\sigma^2 +
    \epsilon}, -c, c)` in float32 when ``norm_obs``, else the observation.

    Attributes
    ----------
    obs_mean, obs_var : ndarray
        Mean and variance of each observation component (its units, squared
        for the variance).
    obs_count : float
        Number of observations the moments were estimated from.
    ret_mean, ret_var, ret_count : float
        The same for the discounted return (reward normalization only).
    epsilon : float
        Added to the variance before the square root.
    clip_obs, clip_reward : float
        Bounds of the normalized observation and reward.
    gamma : float
        Discount of the return estimate.
    norm_obs, norm_reward : bool
        Which normalizations are on.
    """

    obs_mean: NDArray[np.float64]
    obs_var: NDArray[np.float64]
    obs_count: float
    ret_mean: float = 0.0
    ret_var: float = 1.0
    ret_count: float = 1e-4
    epsilon: float = 1e-8
    clip_obs: float = 10.0
    clip_reward: float = 10.0
    gamma: float = 0.99
    norm_obs: bool = True
    norm_reward: bool = True

    def normalize_obs(self, obs: NDArray[Any]) -> NDArray[Any]:
        """Return ``obs`` normalized with the saved statistics (float32), or ``obs`` itself."""
        if not self.norm_obs:
            return obs
        scaled = (np.asarray(obs) - self.obs_mean) / np.sqrt(self.obs_var + self.epsilon)
        return np.clip(scaled, -self.clip_obs, self.clip_obs).astype(np.float32)

    @classmethod
    def from_vecnormalize(cls, venv: Any) -> NormalizationStats:
        """Read the statistics of an SB3 ``VecNormalize`` (flat ``Box`` observations)."""
        if isinstance(venv.obs_rms, Mapping):
            raise ValueError("NormalizationStats holds the statistics of a flat Box observation")
        return cls(
            obs_mean=np.array(venv.obs_rms.mean, dtype=float),
            obs_var=np.array(venv.obs_rms.var, dtype=float),
            obs_count=float(venv.obs_rms.count),
            ret_mean=float(np.asarray(venv.ret_rms.mean)),
            ret_var=float(np.asarray(venv.ret_rms.var)),
            ret_count=float(venv.ret_rms.count),
            epsilon=float(venv.epsilon),
            clip_obs=float(venv.clip_obs),
            clip_reward=float(venv.clip_reward),
            gamma=float(venv.gamma),
            norm_obs=bool(venv.norm_obs),
            norm_reward=bool(venv.norm_reward),
        )

    def apply_to(self, venv: Any) -> Any:
        """Set these statistics on an SB3 ``VecNormalize`` (to resume training); return it."""
        venv.obs_rms.mean = self.obs_mean.copy()
        venv.obs_rms.var = self.obs_var.copy()
        venv.obs_rms.count = self.obs_count
        venv.ret_rms.mean = np.float64(self.ret_mean)
        venv.ret_rms.var = np.float64(self.ret_var)
        venv.ret_rms.count = self.ret_count
        venv.epsilon, venv.gamma = self.epsilon, self.gamma
        venv.clip_obs, venv.clip_reward = self.clip_obs, self.clip_reward
        venv.norm_obs, venv.norm_reward = self.norm_obs, self.norm_reward
        return venv

    def save(self, path: str | Path) -> Path:
        """Write the statistics as a numpy ``.npz`` archive (no pickles); return the path."""
        path = Path(path)
        fields = {k: np.asarray(v) for k, v in self.__dict__.items()}
        with path.open("wb") as f:
            np.savez(f, allow_pickle=False, **fields)
        return path

    @classmethod
    def load(cls, path: str | Path) -> NormalizationStats:
        """Read statistics written by :meth:`save` (``allow_pickle=False``: arrays only).

        Raises
        ------
        ValueError
            If the file is not such an archive (a missing or unexpected field).
        """
        with np.load(Path(path), allow_pickle=False) as data:
            names = set(data.files)
            expected = set(cls.__dataclass_fields__)
            if names != expected:
                raise ValueError(
                    f"{path} is not a normalization archive: fields {sorted(names)}, "
                    f"expected {sorted(expected)}"
                )
            values = {k: data[k] for k in expected}
        return cls(
            obs_mean=np.array(values["obs_mean"], dtype=float),
            obs_var=np.array(values["obs_var"], dtype=float),
            obs_count=float(values["obs_count"]),
            ret_mean=float(values["ret_mean"]),
            ret_var=float(values["ret_var"]),
            ret_count=float(values["ret_count"]),
            epsilon=float(values["epsilon"]),
            clip_obs=float(values["clip_obs"]),
            clip_reward=float(values["clip_reward"]),
            gamma=float(values["gamma"]),
            norm_obs=bool(values["norm_obs"]),
            norm_reward=bool(values["norm_reward"]),
        )


def load_model(
    path: str | Path,
    algorithm: Any,
    policy: str,
    algo_kwargs: Mapping[str, Any],
    spaces_env: Any,
) -> Any:
    """Rebuild an SB3 model from its config and load its weights without unpickling.

    Parameters
    ----------
    path : path
        The SB3 archive (``model.zip``).
    algorithm : type
        The SB3 algorithm class (``stable_baselines3.PPO``, ...) of the run.
    policy, algo_kwargs : str, mapping
        The policy and the algorithm's keyword arguments as the run's
        ``config.yml`` gives them (:func:`agents.train.algo_arguments`).
    spaces_env : gymnasium.Env
        An env with the observation and action spaces the model was trained
        on (only its spaces are read).

    Returns
    -------
    stable_baselines3 model
        On the CPU, with every state dict of the archive loaded (an exact
        match). Built for prediction: an off-policy algorithm gets a replay
        buffer of one transition.

    Raises
    ------
    ValueError
        For weights that do not fit the policy the config describes.
    """
    from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm
    from stable_baselines3.common.save_util import load_from_zip_file

    # load_data=False: the cloudpickled "data" entry is never read; the .pth entries go
    # through torch.load(..., weights_only=True)
    _, params, _ = load_from_zip_file(str(path), load_data=False, device="cpu")
    kwargs = dict(algo_kwargs)
    if issubclass(algorithm, OffPolicyAlgorithm):
        kwargs["buffer_size"] = 1
    with warnings.catch_warnings():
        # one env instead of the run's n_envs: PPO's warning on the rollout buffer's size
        # concerns training, not the loaded policy
        warnings.filterwarnings("ignore", message="You have specified a mini-batch size")
        model = algorithm(policy, spaces_env, device="cpu", **kwargs)
    try:
        model.set_parameters(params, exact_match=True, device="cpu")
    except (RuntimeError, ValueError, KeyError) as exc:
        raise ValueError(
            f"the weights of {path} do not fit the {algorithm.__name__} policy its config.yml "
            f"describes: {exc}"
        ) from exc
    return model


def convert_run(run_dir: str | Path) -> Path | None:
    """Write ``normalization.npz`` for a trusted run folder that has only ``vecnormalize.pkl``.

    Unpickles ``vecnormalize.pkl``: call it only on folders you trust. The
    pickle is left in place (delete it once the folder loads safely).

    Returns
    -------
    Path or None
        The file written, or None if the run has no pickled statistics.
    """
    import pickle

    run = Path(run_dir)
    pkl = run / PICKLED_NORMALIZATION
    if not pkl.is_file():
        return None
    with pkl.open("rb") as f:
        venv = pickle.load(f)  # the caller trusts this folder
    return NormalizationStats.from_vecnormalize(venv).save(run / NORMALIZATION)
