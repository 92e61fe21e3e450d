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

:class:`NativeResidualVecEnv` (:func:`make_native_residual_vec_env`) is the
native counterpart of :class:`agents.residual.ResidualShaping`: residual
episodes of every crane of one batch at once, each crane with its own
randomized plant. ``agents.train`` uses one or the other for the crane envs
unless the config says ``vec_env: dummy``.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

__all__ = ["make_native_residual_vec_env", "make_native_vec_env"]
# and NativeVecEnv, NativeResidualVecEnv: built on first use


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


def make_native_residual_vec_env(
    env_id: str,
    n_envs: int,
    seed: int | None,
    residual: Mapping[str, Any],
    randomize: Mapping[str, Any] | None = None,
    **env_kwargs: Any,
) -> Any:
    """Return an SB3 ``VecEnv`` of residual episodes on the native vector env of ``env_id``.

    The native counterpart of ``n_envs`` :class:`agents.residual.ResidualShaping`
    envs (see :class:`NativeResidualVecEnv`): ``residual`` is a config's
    ``residual`` block (``base``, ``scale``, ``deadband``, ``window``,
    ``reward``, ``start``), ``randomize`` the domain randomization's ranges (each crane
    draws its own plant), ``env_kwargs`` the nominal env's arguments (the
    base policy is designed on that nominal env).
    """
    import gymnasium as gym

    from agents.residual import correction_settings, residual_base

    base = residual_base(env_id, env_kwargs, residual)  # checks the block's keys too
    vec = gym.make_vec(
        env_id,
        num_envs=n_envs,
        vectorization_mode="vector_entry_point",
        randomize=dict(randomize) if randomize else None,
        **env_kwargs,
    )
    adapter = _residual_class()(
        vec.unwrapped, base, reward=residual.get("reward"), **correction_settings(residual)
    )
    if seed is not None:
        adapter.seed(seed)
    return adapter


def __getattr__(name: str) -> Any:
    """``NativeVecEnv``, ``NativeResidualVecEnv``: the classes, built on first use (SB3 then)."""
    if name == "NativeVecEnv":
        return _adapter_class()
    if name == "NativeResidualVecEnv":
        return _residual_class()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@functools.cache
def _plumbing_class() -> Any:
    """Return the class of the SB3 ``VecEnv`` methods both adapters share (built once)."""
    base = _vec_env_base()

    class _Plumbing(base):  # type: ignore[misc, valid-type]
        """Closing, seeding, attributes and methods of the wrapped native vector env."""

        venv: Any
        _seed: int | None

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

    return _Plumbing


@functools.cache
def _adapter_class() -> Any:
    base = _plumbing_class()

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

    return NativeVecEnv


@functools.cache
def _residual_class() -> Any:
    base_class = _plumbing_class()
    from agents.residual import ResidualCommand, outcome_reward, reward_weights

    class NativeResidualVecEnv(base_class):  # type: ignore[misc, valid-type]
        """Residual episodes (:class:`agents.residual.ResidualShaping`) on a native vector env.

        Every crane of the vector env runs one residual episode at a time:
        the base command until it ends, the correction window (the agent's
        steps), then the base's zero command until the crane is still; the
        reward is the single wrapper's (the effort term in the window, then
        minus the weighted swing left, deg, and position error, m).

        All cranes start their episodes together with **the same move**
        (crane 0 draws it; the others are reset with its ``move_options``),
        while each draws its own plant and disturbances from its own seed.
        The base command, designed on the nominal plant and open loop, is
        then one command for all: every crane's window opens and closes on
        the same step, the agent acts on all cranes at once, and the steps
        before and after the window run inside :meth:`reset` and
        :meth:`step_wait`. A crane whose env ends early (a termination, or
        its time up) gets its outcome then and stays in that absorbing state
        (reward 0, the same observation) until the others are done; after
        the window a crane's outcome is taken on the step it is still.

        Parameters
        ----------
        vector_env : crane_envs.envs.vector.CraneVectorEnv
            The native vector env (possibly domain-randomized).
        base : policy
            The base policy (:func:`agents.residual.build_base_policy` on the
            nominal env).
        scale, deadband, window : float
            The correction (see :class:`agents.residual.ResidualCommand`);
            ``window`` > 0 s.
        start : str
            When the window opens (:class:`agents.residual.ResidualCommand`).
        reward : mapping, optional
            Weights among :data:`agents.residual.DEFAULT_REWARD`
            (:func:`agents.residual.reward_weights`).
        """

        def __init__(
            self,
            vector_env: Any,
            base: Any,
            *,
            scale: float,
            deadband: float,
            window: float,
            reward: Mapping[str, float] | None = None,
            start: str = "base_end",
        ) -> None:
            from gymnasium import spaces

            self.weights = reward_weights(reward, window)
            self.venv = vector_env
            self.command = ResidualCommand.for_env(base, vector_env, scale, deadband, window, start)
            n = vector_env.num_envs
            inner = vector_env.single_observation_space
            n_extra = self.command.n_actions + 2
            low = np.concatenate([inner.low, np.full(n_extra, -np.inf, np.float32)])
            high = np.concatenate([inner.high, np.full(n_extra, np.inf, np.float32)])
            space = spaces.Box(low, high, dtype=np.float32)
            super().__init__(n, space, vector_env.single_action_space)
            names = list(vector_env.observation_names)
            self._velocity = [i for i, m in enumerate(names) if m.endswith(".velocity")]
            self._reference = [i for i, m in enumerate(names) if m.endswith(".reference")]
            self._seed: int | None = None
            self._actions: np.ndarray | None = None
            self._raw = np.zeros((n, len(names)), np.float32)
            self._base = np.zeros(self.command.n_actions)
            self._done = np.zeros(n, dtype=bool)  # the crane's outcome is decided
            self._pending = np.zeros(n, dtype=bool)  # ... and still to be paid
            self._outcome = np.zeros(n)  # the outcome term of the reward
            self._swing = np.zeros(n)
            self._error = np.zeros(n)
            self._returns = np.zeros(n)
            self._length = 0
            self._final_obs = np.zeros((n, space.shape[0]), np.float32)
            self._t0 = time.perf_counter()

        # ------------------------------------------------------------ episodes
        def _obs(self) -> np.ndarray:
            return self.command.observation(self._raw, self._base)

        def _finish(self, cranes: np.ndarray, swing: np.ndarray, error: np.ndarray) -> None:
            """Decide the outcome of ``cranes`` (bool mask): swing (rad), position error (m)."""
            self._outcome[cranes] = outcome_reward(self.weights, swing[cranes], error[cranes])
            self._swing[cranes] = swing[cranes]
            self._error[cranes] = error[cranes]
            self._final_obs[cranes] = self._obs()[cranes]
            self._done |= cranes
            self._pending |= cranes

        def _advance(self, env_actions: np.ndarray) -> np.ndarray:
            """Step every crane once; return the effort reward terms (one per crane)."""
            obs, _, terminated, truncated, info = self.venv.step(env_actions)
            live = ~self._done
            self._raw[live] = obs[live]
            effort = np.asarray(info["reward_terms"]["effort"], dtype=float)
            swing = np.asarray(info["swing_amplitude"], dtype=float)
            error = self.venv.position_error()
            first = int(np.argmax(live)) if live.any() else 0
            ref = self._raw[live][:, self._reference]
            if ref.size and not np.all(ref == ref[0]):  # pragma: no cover - by construction
                raise RuntimeError("the cranes' moves differ: their base commands would too")
            self._base = self.command.base_action(self._raw[first], False)
            ended = live & (terminated | truncated)
            if self.command.after and not self.command.in_window:
                still = ~np.any(obs[:, self._velocity] != 0.0, axis=1)
                ended |= live & still
            if ended.any():
                self._finish(ended, swing, error)
            return effort

        def _base_actions(self) -> np.ndarray:
            b = np.clip(self._base, -1.0, 1.0).astype(np.float32)
            return np.broadcast_to(b, (self.num_envs, b.size)).copy()

        def _start(self) -> np.ndarray:
            n = self.num_envs
            first = np.zeros(n, dtype=bool)
            first[0] = True
            seeds: Any = None if self._seed is None else [self._seed + i for i in range(n)]
            obs, _ = self.venv.reset(seed=seeds, options={"reset_mask": first})
            if n > 1:
                move = dict(self.venv._crane(0).move_options)
                rest, _ = self.venv.reset(seed=seeds, options={"reset_mask": ~first, **move})
                obs[1:] = rest[1:]
            self._seed = None
            self._raw[:] = obs
            self.command.reset()
            self._base = self.command.base_action(self._raw[0], True)
            self._done[:] = False
            self._pending[:] = False
            self._outcome[:] = 0.0
            self._returns[:] = 0.0
            self._length = 0
            while not self.command.in_window and not self._done.all():
                self._advance(self._base_actions())
            return self._obs()

        # --------------------------------------------------------- VecEnv API
        def reset(self) -> np.ndarray:
            """Start every crane's episode (the same move) and run to the correction window."""
            self.reset_infos = [dict[str, Any]() for _ in range(self.num_envs)]
            return self._start()

        def step_async(self, actions: np.ndarray) -> None:
            """Remember the actions (shape ``(num_envs, n_act)``)."""
            self._actions = np.asarray(actions)

        def step_wait(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[dict[str, Any]]]:
            """One correction step for every crane; at the window's end, every episode's end."""
            assert self._actions is not None, "step_async() first"
            n = self.num_envs
            actions = np.asarray(self._actions, dtype=np.float64).reshape(n, -1)
            if not np.all(np.isfinite(actions)):
                raise ValueError("actions must be finite; the state is unchanged")
            acting = ~self._done
            env_actions = self._base_actions()
            env_actions[acting] = self.command.combine(self._base, actions[acting])
            effort = self._advance(env_actions)
            rewards = np.where(acting, self.weights["effort"] * effort, 0.0)
            self._length += 1
            while not self.command.in_window and not self._done.all():
                self._advance(self._base_actions())  # after the window: until every crane is still
            rewards += np.where(self._pending, self._outcome, 0.0)
            self._pending[:] = False
            self._returns += rewards
            if not self._done.all():
                obs = self._obs()
                obs[self._done] = self._final_obs[self._done]  # the absorbing states
                no_info: list[dict[str, Any]] = [{} for _ in range(n)]
                return obs, rewards.astype(np.float32), np.zeros(n, dtype=bool), no_info
            now = round(time.perf_counter() - self._t0, 6)
            infos: list[dict[str, Any]] = [
                {
                    "terminal_observation": self._final_obs[i].copy(),
                    "TimeLimit.truncated": False,
                    "episode": {"r": float(self._returns[i]), "l": self._length, "t": now},
                    "residual_swing": float(self._swing[i]),
                    "final_position_error": float(self._error[i]),
                }
                for i in range(n)
            ]
            obs = self._start()
            return obs, rewards.astype(np.float32), np.ones(n, dtype=bool), infos

    return NativeResidualVecEnv
