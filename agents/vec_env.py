"""stable-baselines3 ``VecEnv`` adapter for the native crane vector envs (the ``train`` extra).

``gymnasium.make_vec(id, num_envs=N, vectorization_mode="vector_entry_point")``
steps N cranes at once with gymnasium 1.x's vector API; SB3 expects its own
``VecEnv`` interface. The two differ in how an episode ends:

* gymnasium (``NEXT_STEP`` autoreset): the step that ends env ``i``'s episode
  returns its final observation; the *next* step resets it (ignoring its
  action) and returns its first observation with reward 0;
* SB3: the step that ends the episode already returns the *reset*
  observation, with ``dones[i]`` true and the final observation in
  ``infos[i]["terminal_observation"]``.

:class:`NativeVecEnv` converts: when envs end their episode it resets exactly
those at once (``reset(options={"reset_mask": ...})``, which also clears the
pending autoreset), so the next step steps them normally. It reports
``TimeLimit.truncated`` (truncated and not terminated), ``episode_metrics``
and, as SB3's ``Monitor`` would, ``episode`` (``r``, ``l``, ``t``) in the
infos of the envs whose episode ended. Seeding follows gymnasium's vector
env: ``seed(s)`` before ``reset()`` gives env ``i`` the seed ``s + i``.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np

__all__ = ["make_native_vec_env"]  # and NativeVecEnv, built on first use


def _vec_env_base() -> Any:
    try:
        from stable_baselines3.common.vec_env.base_vec_env import VecEnv
    except ImportError as exc:  # pragma: no cover - exercised without the extra only
        raise ImportError(
            'the SB3 adapter needs the train extra: pip install "crane-shaping[train]"'
        ) from exc
    return VecEnv


def make_native_vec_env(
    env_id: str, n_envs: int, seed: int | None = None, **env_kwargs: Any
) -> Any:
    """Return an SB3 ``VecEnv`` over the native vector env of ``env_id`` (``n_envs`` cranes).

    ``env_kwargs`` go to the env (as for ``gymnasium.make``); ``seed`` seeds
    env ``i`` with ``seed + i`` at the first reset.
    """
    import gymnasium as gym

    import crane_envs  # noqa: F401  (registers the ids)

    vec = gym.make_vec(
        env_id, num_envs=n_envs, vectorization_mode="vector_entry_point", **env_kwargs
    )
    adapter = _adapter_class()(vec)
    if seed is not None:
        adapter.seed(seed)
    return adapter


def __getattr__(name: str) -> Any:
    """``NativeVecEnv``: the adapter class, built on first use (SB3 is imported then)."""
    if name == "NativeVecEnv":
        return _adapter_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


_ADAPTER: Any = None


def _adapter_class() -> Any:
    global _ADAPTER
    if _ADAPTER is not None:
        return _ADAPTER
    base = _vec_env_base()

    class NativeVecEnv(base):  # type: ignore[misc, valid-type]
        """SB3 ``VecEnv`` over a gymnasium ``NEXT_STEP`` vector env (see :mod:`agents.vec_env`).

        Parameters
        ----------
        vector_env : gymnasium.vector.VectorEnv
            A native crane vector env (``make_vec(...,
            vectorization_mode="vector_entry_point")``).
        """

        def __init__(self, vector_env: Any) -> None:
            self.venv = vector_env
            super().__init__(
                vector_env.num_envs,
                vector_env.single_observation_space,
                vector_env.single_action_space,
            )
            self._actions: np.ndarray | None = None
            self._seed: int | None = None
            self._options: dict[str, Any] = {}
            self._returns = np.zeros(self.num_envs)
            self._lengths = np.zeros(self.num_envs, dtype=np.int64)
            self._t0 = time.perf_counter()

        # --------------------------------------------------------- VecEnv API
        def reset(self) -> np.ndarray:
            """Reset every env (seeded by the last ``seed()`` call, once)."""
            obs, _ = self.venv.reset(seed=self._seed, options=self._options or None)
            self._seed = None
            self.reset_infos = [dict[str, Any]() for _ in range(self.num_envs)]
            self._returns[:] = 0.0
            self._lengths[:] = 0
            return obs

        def step_async(self, actions: np.ndarray) -> None:
            """Remember the actions (shape ``(num_envs, n_act)``)."""
            self._actions = np.asarray(actions)

        def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
            """Step; envs whose episode ended are reset at once (SB3's semantics)."""
            assert self._actions is not None, "step_async() first"
            n = self.num_envs
            actions = self._actions.reshape(n, -1)
            obs, rewards, terminated, truncated, info = self.venv.step(actions)
            dones = terminated | truncated
            self._returns += rewards
            self._lengths += 1
            infos: list[dict[str, Any]] = [{} for _ in range(n)]
            if dones.any():
                ended = np.flatnonzero(dones)
                metrics = info.get("episode_metrics", {})
                now = time.perf_counter() - self._t0
                for i in ended.tolist():
                    d = infos[i]
                    d["terminal_observation"] = obs[i].copy()
                    d["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
                    d["episode"] = {
                        "r": float(self._returns[i]),
                        "l": int(self._lengths[i]),
                        "t": round(now, 6),
                    }
                    if metrics:
                        d["episode_metrics"] = {
                            k: v[i].item() if hasattr(v[i], "item") else v[i]
                            for k, v in metrics.items()
                            if not k.startswith("_")
                        }
                    if "termination_reason" in info and info["_termination_reason"][i]:
                        d["termination_reason"] = info["termination_reason"][i]
                reset_obs, _ = self.venv.reset(options={"reset_mask": dones})
                obs[ended] = reset_obs[ended]
                self._returns[ended] = 0.0
                self._lengths[ended] = 0
            return obs, rewards.astype(np.float32), dones, infos

        def close(self) -> None:
            """Close the vector env."""
            self.venv.close()

        def seed(self, seed: int | None = None) -> Sequence[int | None]:
            """Seed the next reset: env ``i`` gets ``seed + i``."""
            self._seed = seed
            return [None if seed is None else seed + i for i in range(self.num_envs)]

        def get_attr(self, attr_name: str, indices: Any = None) -> list[Any]:
            """Return the vector env's attribute, once per selected env."""
            value = getattr(self.venv, attr_name)
            return [value for _ in self._get_indices(indices)]

        def set_attr(self, attr_name: str, value: Any, indices: Any = None) -> None:
            """Set an attribute of the vector env (shared by every env)."""
            setattr(self.venv, attr_name, value)

        def env_method(
            self, method_name: str, *method_args: Any, indices: Any = None, **method_kwargs: Any
        ) -> list[Any]:
            """Call a method of the vector env once (its result repeated per selected env)."""
            result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
            return [result for _ in self._get_indices(indices)]

        def env_is_wrapped(self, wrapper_class: type, indices: Any = None) -> list[bool]:
            """Return False for every env (the native envs are not wrapped)."""
            return [False for _ in self._get_indices(indices)]

        def get_images(self) -> Sequence[np.ndarray | None]:
            """No rendering."""
            return [None for _ in range(self.num_envs)]

    _ADAPTER = NativeVecEnv
    return _ADAPTER
