r"""Residual learned shapers: an analytical shaper's command plus a learned feedback correction.

A *residual* agent drives the same inputs as a baseline policy of
:mod:`baselines.evaluation` (``zvd`` on the planar crane, ``robust_slew`` on the tower
crane), designed on the **nominal** model. Once the baseline's command has
ended, the agent sees the swing it left (the plant may differ from the
model) and has a correction ``window`` of a few tenths of a second (planar)
or seconds (tower) to cancel it with a bounded feedback command:

.. math::

    u_t = \operatorname{clip}\bigl(u^{\mathrm{base}}_t + d(s\, a_t),\; -1,\; 1\bigr),
    \qquad d(x) = \begin{cases} 0 & |x| < \delta \\ x & \text{otherwise} \end{cases}

with :math:`a_t \in [-1, 1]` the learned action, :math:`s` the correction's
``scale`` and :math:`\delta` the ``deadband`` (fractions of each drive's top
speed); before the window and after it the command is the baseline's alone
(zero once it has ended). A residual agent's move therefore lasts at most
``window`` (plus the drive's stopping time) longer than its baseline's, and
it stops the crane exactly, as the analytical shapers do: the residual
swing and the move time keep their definitions (:mod:`crane_envs.metrics`:
the crane is at rest when every drive's velocity is zero). The learned
policy sees the env's observation with the base command, a flag (1 once the
window has opened) and the time since then appended.

With ``start: reference_end`` in the ``residual`` block the window opens
instead when the raw reference ends, while the shaped command is still
running its tail (a ZVD shaper's last period): the corrections then act
during the move's deceleration, and a window no longer than that tail keeps
the move's length.

:class:`ResidualShaping` is the training wrapper: its episodes are the
correction windows (the steps before and after, where the action has no
effect, are run inside it) and its reward is the residual swing that is left;
:class:`ResidualCommand` holds the arithmetic both the wrapper and a loaded
agent (:func:`agents.train.load_agent`, which acts on every step of a full
episode) use.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

__all__ = [
    "DEFAULT_CORRECTION",
    "DEFAULT_REWARD",
    "RESIDUAL_KEYS",
    "ResidualCommand",
    "ResidualShaping",
    "build_base_policy",
    "correction_settings",
    "outcome_reward",
    "residual_base",
    "reward_weights",
]

DEFAULT_CORRECTION: dict[str, float] = {"scale": 0.25, "deadband": 0.01, "window": 0.3}
"""Correction of a config's ``residual`` block where it gives none (fractions of top speed, s)."""

DEFAULT_REWARD: dict[str, float] = {
    "swing": 1.0,
    "position": 10.0,
    "effort": 0.0,
    "incomplete": 0.0,
}
"""Weights of :class:`ResidualShaping`'s reward (see its docstring)."""


WINDOW_STARTS = ("base_end", "reference_end")
"""When a correction window opens: the base command's end (after the move) or the raw
reference's end (during the move's shaped tail; see :class:`ResidualCommand`)."""


def correction_settings(block: Mapping[str, Any]) -> dict[str, Any]:
    """Return a ``residual`` block's ``scale``, ``deadband``, ``window`` and ``start``.

    Defaults filled in (:data:`DEFAULT_CORRECTION`, ``start`` ``"base_end"``).
    """
    out: dict[str, Any] = {k: float(block.get(k, v)) for k, v in DEFAULT_CORRECTION.items()}
    out["start"] = block.get("start", "base_end")
    return out


def reward_weights(reward: Mapping[str, float] | None, window: float) -> dict[str, float]:
    """Return the training reward's weights (:data:`DEFAULT_REWARD` updated by ``reward``).

    Also checks the training ``window`` (s), which must be > 0 for an episode
    to hold a step. Raises ``ValueError`` naming a bad weight or the window.
    """
    weights = dict(DEFAULT_REWARD)
    for k, v in (reward or {}).items():
        if k not in weights:
            raise ValueError(f"reward has unknown weight {k!r}; known: {sorted(weights)}")
        if not (math.isfinite(v) and v >= 0):
            raise ValueError(f"reward[{k!r}] must be finite and >= 0, got {v!r}")
        weights[k] = float(v)
    if not (math.isfinite(window) and window > 0.0):
        raise ValueError(f"window must be finite and > 0 s, got {window!r}")
    return weights


def outcome_reward(weights: Mapping[str, float], swing: Any, error: Any) -> Any:
    r"""Return the reward for a residual episode's outcome (a float, or an array of them).

    .. math::

        -\bigl(w_s A_{deg} + w_p e + w_i [e > e_{tol}]\bigr)

    with ``swing`` :math:`A` the swing left (rad, counted in degrees), ``error``
    :math:`e` the position error (m) and :math:`e_{tol}` a finished move's
    :data:`crane_envs.metrics.MOVE_POSITION_TOLERANCE` (1 cm): ``incomplete``
    charges a move that does not count as finished. Arrays give one per crane.
    """
    from crane_envs.metrics import MOVE_POSITION_TOLERANCE

    a = np.degrees(np.asarray(swing, dtype=float))
    e = np.asarray(error, dtype=float)
    r = -(
        weights["swing"] * a
        + weights["position"] * e
        + weights["incomplete"] * (e > MOVE_POSITION_TOLERANCE)
    )
    return float(r) if r.ndim == 0 else r


RESIDUAL_KEYS = ("base", "scale", "deadband", "window", "reward", "start")
"""Keys of a config's ``residual`` block."""


def residual_base(
    env_id: str, env_kwargs: Mapping[str, Any], residual: Mapping[str, Any], env: Any = None
) -> Any:
    """Build a residual agent's base policy on the nominal ``env`` (default: of ``env_kwargs``).

    ``residual`` is a config's ``residual`` block, checked here (its keys
    among :data:`RESIDUAL_KEYS`, ``base`` given); ``env_kwargs`` are the
    nominal env's arguments, as ``gymnasium.make`` takes them.
    """
    import crane_envs  # noqa: F401  (registers the ids)

    unknown = sorted(set(residual) - set(RESIDUAL_KEYS))
    if unknown:
        raise ValueError(f"residual has unknown keys {unknown}; known: {list(RESIDUAL_KEYS)}")
    if "base" not in residual:
        raise ValueError("residual needs 'base', the baseline policy to correct (e.g. zvd)")
    if env is not None:
        return build_base_policy(env_id, str(residual["base"]), env)
    nominal = gym.make(env_id, **env_kwargs)
    try:
        return build_base_policy(env_id, str(residual["base"]), nominal)
    finally:
        nominal.close()


def build_base_policy(env_id: str, name: str, env: Any) -> Any:
    """Build the baseline policy ``name`` of the evaluation harness on the nominal ``env``.

    Parameters
    ----------
    env_id : str
        ``crane_envs/PlanarCrane-v0`` or ``crane_envs/TowerCrane-v0``.
    name : str
        A policy of :func:`baselines.evaluation.policy_specs` (e.g. ``"zvd"``,
        ``"mi_zv"``); ``env`` must drive the inputs that policy drives.
    env : gymnasium.Env
        The nominal env (the design model).
    """
    from baselines.evaluation import policy_specs

    specs = policy_specs(env_id)
    if name not in specs:
        raise ValueError(f"unknown base policy {name!r} for {env_id}; known: {sorted(specs)}")
    return specs[name].build(env)


class ResidualCommand:
    """The arithmetic of a residual agent: base command, observation, combined action.

    Parameters
    ----------
    base : policy
        A deterministic policy with SB3's ``predict`` and ``reset`` (a
        :class:`baselines.policies.ShapedCommandPolicy`) on the same env.
    n_actions : int
        Number of actuated inputs.
    scale : float
        Largest correction, fraction of top speed, in (0, 2].
    deadband : float
        Corrections smaller than this (fraction of top speed) are zero, in [0, scale).
    window : float
        Seconds from the window's start during which corrections are
        allowed (>= 0).
    time_index, reference_left_index : int
        Positions of ``time`` and ``reference_time_left`` in the observation.
    start : {"base_end", "reference_end"}
        When the window opens: once the base command has ended (the default:
        corrections after the move, which lengthen it by up to ``window``), or
        once the raw reference has ended, so that the window covers the
        shaped command's tail (a ZVD shaper's last period; corrections during
        the move's deceleration, which keep its length if ``window`` ends
        with the base command).
    """

    def __init__(
        self,
        base: Any,
        n_actions: int,
        scale: float,
        deadband: float,
        window: float,
        time_index: int,
        reference_left_index: int,
        start: str = "base_end",
    ) -> None:
        if start not in WINDOW_STARTS:
            raise ValueError(f"start must be one of {WINDOW_STARTS}, got {start!r}")
        if not (math.isfinite(scale) and 0.0 < scale <= 2.0):
            raise ValueError(f"scale must be in (0, 2], got {scale!r}")
        if not (math.isfinite(deadband) and 0.0 <= deadband < scale):
            raise ValueError(f"deadband must be in [0, scale), got {deadband!r}")
        if not (math.isfinite(window) and window >= 0.0):
            raise ValueError(f"window must be finite and >= 0 s, got {window!r}")
        self.window = float(window)
        self.base = base
        self.n_actions = int(n_actions)
        self.scale = float(scale)
        self.deadband = float(deadband)
        self._time_index = time_index
        self._left_index = reference_left_index
        self.start = start
        self._after = False
        self._end = math.inf  # time the base command ended (s)
        self._opened = False
        self._open = math.inf  # time the window opened (s)
        self._now = 0.0

    @classmethod
    def for_env(
        cls,
        base: Any,
        env: Any,
        scale: float,
        deadband: float,
        window: float,
        start: str = "base_end",
    ) -> ResidualCommand:
        """Build it for ``env`` (observation layout from ``unwrapped.observation_names``)."""
        u = env.unwrapped
        names = list(u.observation_names)
        return cls(
            base,
            len(u.actuated),
            scale,
            deadband,
            window,
            names.index("time"),
            names.index("reference_time_left"),
            start,
        )

    def reset(self) -> None:
        """Start an episode."""
        self.base.reset()
        self._after = False
        self._end = math.inf
        self._opened = False
        self._open = math.inf
        self._now = 0.0

    def base_action(self, obs: NDArray[Any], start: bool) -> NDArray[np.float64]:
        """Return the base policy's action for the raw observation ``obs``."""
        action, _ = self.base.predict(obs, None, np.array([start]), True)
        base = np.asarray(action, dtype=np.float64).reshape(self.n_actions)
        self._now = float(obs[self._time_index])
        reference_over = obs[self._left_index] == 0.0
        if not self._after and reference_over and not base.any():
            self._after = True  # the base command has ended (it stays 0 from now)
            self._end = self._now
        if not self._opened and (self._after if self.start == "base_end" else reference_over):
            self._opened = True
            self._open = self._now
        return base

    @property
    def after(self) -> bool:
        """Whether the base command has ended."""
        return self._after

    @property
    def opened(self) -> bool:
        """Whether the window has opened (it may have closed again)."""
        return self._opened

    @property
    def in_window(self) -> bool:
        """Whether the correction acts on the coming step."""
        return self._opened and self._now - self._open < self.window - 1e-9

    def observation(self, obs: NDArray[Any], base: NDArray[np.float64]) -> NDArray[np.float32]:
        """Return the learned policy's observation: ``obs``, the base action, window flag, time.

        The last two entries: 1 once the window has opened (with ``start``
        ``"base_end"``: once the base command has ended), and the time since
        it opened (s; 0 before). ``obs`` may be a batch, shape ``(n, n_obs)``,
        of cranes that share this base command (the same entries are appended
        to each row).
        """
        since = self._now - self._open if self._opened else 0.0
        extra = np.concatenate([base, [1.0 if self._opened else 0.0, since]]).astype(np.float32)
        o = np.asarray(obs, dtype=np.float32)
        if o.ndim == 2:
            return np.concatenate([o, np.broadcast_to(extra, (o.shape[0], extra.size))], axis=1)
        return np.concatenate([o, extra])

    def combine(self, base: NDArray[np.float64], action: Any) -> NDArray[np.float32]:
        """Return the env action: base plus the deadbanded, scaled correction, clipped.

        The correction acts only in the window (:attr:`in_window`); otherwise
        the action is ignored (it may be None). ``action`` may be a batch,
        shape ``(n, n_actions)``, for cranes sharing this base command (the
        result then has that shape).
        """
        if not self.in_window:
            return np.clip(base, -1.0, 1.0).astype(np.float32)
        a = np.asarray(action, dtype=np.float64)
        shape = (-1, self.n_actions) if a.ndim == 2 else (self.n_actions,)
        a = np.clip(a.reshape(shape), -1.0, 1.0)
        correction = self.scale * a
        correction[np.abs(correction) < self.deadband] = 0.0
        return np.clip(base + correction, -1.0, 1.0).astype(np.float32)


class ResidualShaping(gym.Wrapper):
    r"""Train the correction of a baseline policy over its correction window.

    An episode of this wrapper is one correction window: ``reset`` resets the
    env and runs the baseline until its command has ended; each ``step``
    applies the correction for one control step; after the window's last
    step the wrapper runs the env on (the baseline's zero command) until
    every drive is still and ends the episode with the reward

    .. math::

        r = -w_s\, A_{deg} - w_p\, e - w_i\,[e > 1\,\mathrm{cm}]
            - w_e \sum \lVert a_t - a_{t-1} \rVert^2

    with :math:`A_{deg}` the swing amplitude left at rest (deg; the residual
    swing of :mod:`crane_envs.metrics`), :math:`e` the position error then
    (m) and :math:`w_i` a charge for a move left outside a finished move's
    1 cm (:func:`outcome_reward`); the steps inside the window earn only the
    effort term. Weights
    ``reward`` (defaults :data:`DEFAULT_REWARD`). ``info["residual_swing"]``
    (rad) and ``info["final_position_error"]`` (m) are set on the last step.
    If the env's episode ends before the window (a termination), the
    episode ends there with the swing of that moment.

    Parameters
    ----------
    env : gymnasium.Env
        The crane env the agent acts in (possibly domain-randomized).
    base : policy
        The baseline policy, built on the nominal env
        (:func:`build_base_policy`).
    scale : float
        Largest correction (fraction of top speed).
    deadband : float
        Smallest nonzero correction (fraction of top speed).
    window : float
        Seconds from the window's start during which corrections act, > 0.
    reward : mapping, optional
        Weights among :data:`DEFAULT_REWARD` (others keep their defaults).
    start : {"base_end", "reference_end"}
        When the window opens (see :class:`ResidualCommand`).
    """

    def __init__(
        self,
        env: gym.Env,
        base: Any,
        *,
        scale: float = DEFAULT_CORRECTION["scale"],
        deadband: float = DEFAULT_CORRECTION["deadband"],
        window: float = DEFAULT_CORRECTION["window"],
        reward: Mapping[str, float] | None = None,
        start: str = "base_end",
    ) -> None:
        super().__init__(env)
        self.weights = reward_weights(reward, window)
        self.command = ResidualCommand.for_env(base, env, scale, deadband, window, start)
        inner = env.observation_space
        assert isinstance(inner, spaces.Box)
        n_extra = self.command.n_actions + 2
        low = np.concatenate([inner.low, np.full(n_extra, -np.inf, np.float32)])
        high = np.concatenate([inner.high, np.full(n_extra, np.inf, np.float32)])
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        crane: Any = env.unwrapped
        names = list(crane.observation_names)
        self._velocity_index = [i for i, n in enumerate(names) if n.endswith(".velocity")]
        self._base = np.zeros(self.command.n_actions)
        self._obs: NDArray[Any] = np.zeros(0)
        self._done = False
        self._last_info: dict[str, Any] = {}

    def _advance(self) -> tuple[bool, bool, dict[str, Any]]:
        """Run the baseline alone while the window is not open; return the end flags."""
        terminated = truncated = False
        info: dict[str, Any] = self._last_info
        while not self.command.in_window:
            still = self.command.after and not any(
                self._obs[i] != 0.0 for i in self._velocity_index
            )
            if still or terminated or truncated:
                break
            self._obs, _, terminated, truncated, info = self.env.step(
                np.clip(self._base, -1.0, 1.0).astype(np.float32)
            )
            self._base = self.command.base_action(self._obs, False)
        return terminated, truncated, info

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Reset the env and run the baseline to the start of its correction window."""
        self._obs, info = self.env.reset(seed=seed, options=options)
        self.command.reset()
        self._base = self.command.base_action(self._obs, True)
        self._last_info = info
        terminated, truncated, _ = self._advance()
        self._done = terminated or truncated
        return self.command.observation(self._obs, self._base), info

    def _swing(self, info: Mapping[str, Any]) -> float:
        return float(info.get("swing_amplitude", 0.0))

    def step(self, action: Any) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """Apply one step of correction; after the window, the residual swing is the reward."""
        if not math.isfinite(float(np.sum(np.asarray(action, dtype=np.float64)))):
            raise ValueError(f"action must be finite, got {action!r}; the state is unchanged")
        w = self.weights
        reward = 0.0
        terminated = truncated = self._done
        info = dict(self._last_info)
        if not self._done:
            env_action = self.command.combine(self._base, action)
            self._obs, _, terminated, truncated, info = self.env.step(env_action)
            self._last_info = info  # what _advance starts from (the crane may be still now)
            reward += w["effort"] * info["reward_terms"]["effort"]
            self._base = self.command.base_action(self._obs, False)
            if not (terminated or truncated) and not self.command.in_window:
                _, _, info = self._advance()
                # the window is over and the crane still (or the env's time is up):
                # the episode's outcome is decided, which is a termination here
                terminated, truncated = True, False
        self._last_info = info
        if terminated or truncated:
            amp = self._swing(info)
            crane: Any = self.env.unwrapped
            error = float(crane.position_error())
            reward += outcome_reward(w, amp, error)
            info = {**info, "residual_swing": amp, "final_position_error": error}
            self._done = True
        return self.command.observation(self._obs, self._base), reward, terminated, truncated, info
