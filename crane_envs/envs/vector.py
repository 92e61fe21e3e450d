"""Native vector envs: ``num_envs`` cranes of one configuration stepped at once.

With ``randomize`` (domain randomization) the cranes differ in their plant:
each draws its cable length, payload mass, damping ratio and wind per
episode from its own seed, as :class:`~crane_envs.wrappers.DomainRandomization`
does for a single env, and the batched physics holds every crane's own.

:class:`CraneVectorEnv` runs the template step of :class:`~crane_envs.envs.base.CraneEnv`
over ``num_envs`` cranes with numpy arrays, on a batched physics model
(:class:`~crane_envs.physics.planar.PlanarCraneBatch`,
:class:`~crane_envs.physics.tower.TowerCraneBatch`: every crane in one pymunk
space), behind gymnasium 1.x's :class:`~gymnasium.vector.VectorEnv` API:
batched observations, rewards and flags, infos as dicts of arrays with
``_key`` masks (the layout of gymnasium's ``SyncVectorEnv``), ``NEXT_STEP``
autoreset (the step after an episode ends resets that env, ignores its
action and returns its first observation with reward 0) and per-env seeding
(``reset(seed=s)`` seeds env ``i`` with ``s + i``; a list gives each its own).

One implementation serves both kinds of env: the vector env keeps one single
env per crane, which draws each new episode (``reset``: the move, the raw
reference, the initial state, from that env's own random generator) and
computes the episode's metrics; the physics formulas are functions shared
by the single and the batched models. So crane ``i`` of a vector env reset
with seed ``s + i`` follows exactly the single env reset with seed ``s + i``,
observation and reward, bit for bit (``tests/crane_envs/envs/test_vector_envs.py`` checks it
against ``SyncVectorEnv``).

Bad input: actions that are not real numbers of shape ``(num_envs,
len(actuated))``, or that are non-finite for an env being stepped, raise
``ValueError`` naming ``actions`` and leave every env as it was.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import Any, ClassVar

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space
from numpy.typing import NDArray

from crane_envs.envs.base import CraneEnv, real_array, reward_terms
from crane_envs.metrics import (
    MOVE_ACCELERATION_TOLERANCE,
    MOVE_POSITION_TOLERANCE,
    MOVE_SPEED_TOLERANCE,
    episode_metrics,
)

__all__ = ["CraneVectorEnv", "termination"]

_FloatArray = NDArray[np.float64]
_BoolArray = NDArray[np.bool_]


def termination(
    swing_limit: _BoolArray, other: _BoolArray, other_reason: str
) -> tuple[_BoolArray, list[str | None] | None]:
    """Return which cranes terminate and, if any does, each one's reason (or None).

    ``swing_limit`` marks the cranes whose swing reached its limit
    (``"swing_limit"``), ``other`` those that ended for the family's other
    reason (``other_reason``, e.g. ``"rail_end"``); the swing limit wins.
    """
    terminated = swing_limit | other
    if not terminated.any():
        return terminated, None
    reasons: list[str | None] = [
        "swing_limit" if s else (other_reason if o else None)
        for s, o in zip(swing_limit.tolist(), other.tolist(), strict=True)
    ]
    return terminated, reasons


def _scalar(value: float) -> NDArray[np.float64]:
    """Return ``value`` as a read-only 0-d float64 array."""
    out = np.array(float(value))
    out.setflags(write=False)
    return out


def _num_envs(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or int(value) < 1:
        raise ValueError(f"num_envs must be an integer >= 1, got {value!r}")
    return int(value)


class CraneVectorEnv(VectorEnv):
    """``num_envs`` crane envs of one configuration stepped together (see the module notes).

    Subclasses set :attr:`env_class` and implement the hooks ``_make_physics``,
    ``_load_family``, ``_observation_columns``, ``_swing``, ``_termination``,
    ``_position_error`` and optionally ``_mode_swings`` and ``_step_info``.

    Parameters
    ----------
    num_envs : int
        Number of cranes, >= 1.
    max_episode_steps : int or None
        Accepted for ``gymnasium.make_vec`` and ignored: the envs truncate
        themselves after ``episode_duration`` seconds.
    randomize : mapping of str to (float, float), optional
        Domain randomization: each crane draws its plant at every reset from
        these uniform ranges, from its own seed, exactly as
        :class:`~crane_envs.wrappers.DomainRandomization` (the names of
        :data:`~crane_envs.wrappers.RANDOMIZABLE`: ``frequency_error``,
        ``cable_length``, ``payload_mass``, ``damping_ratio``, ``wind_speed``,
        ``wind_direction``; see there). The batched physics holds each
        crane's own cable length, payload mass, damping ratio and wind. Crane
        ``i`` reset with seed ``s + i`` then follows
        ``DomainRandomization(env_id, randomize, **kwargs)`` reset with seed
        ``s + i``, and each reset's info holds its ``plant``.
    **kwargs
        The single env's arguments (see its env card); checked by it. With
        ``randomize`` they are the nominal plant's.
    """

    metadata: ClassVar[dict[str, Any]] = {  # type: ignore[misc]
        "autoreset_mode": AutoresetMode.NEXT_STEP,
        "render_modes": [],
    }
    env_class: ClassVar[type[CraneEnv]]
    env_id: ClassVar[str]
    """The registered id of :attr:`env_class` (what domain randomization rebuilds)."""

    def __init__(
        self,
        num_envs: int = 1,
        max_episode_steps: int | None = None,
        randomize: Any = None,
        **kwargs: Any,
    ):
        n = _num_envs(num_envs)
        if kwargs.get("render_mode") is not None:
            raise ValueError("render_mode must be None for a native vector env (render one env)")
        kwargs.pop("render_mode", None)
        self.randomize: dict[str, tuple[float, float]] | None = None
        """The domain randomization's ranges (None: every crane is the nominal plant)."""
        if randomize:
            from crane_envs.wrappers import DomainRandomization

            self.envs: list[Any] = [
                DomainRandomization(self.env_id, randomize, **kwargs) for _ in range(n)
            ]
            self.randomize = dict(self.envs[0].ranges)
        else:
            self.envs = [self.env_class(**kwargs) for _ in range(n)]
        """One single env per crane: draws its episodes and computes their metrics."""
        e0 = self._crane(0)
        self.num_envs = n
        self.single_observation_space = e0.observation_space
        self.single_action_space = e0.action_space
        self.observation_space = batch_space(self.single_observation_space, n)
        self.action_space = batch_space(self.single_action_space, n)
        self.render_mode = None
        self.spec = None
        self.input_names: tuple[str, ...] = e0.input_names
        self.actuated: tuple[str, ...] = e0.actuated
        self.observation_names: tuple[str, ...] = e0.observation_names
        self.config = e0.config
        self.control_dt: float = e0.control_dt
        self.n_substeps: int = e0.n_substeps
        self.episode_duration: float = e0.episode_duration
        self.mode_names: tuple[str, ...] = e0.mode_names
        self._wind = e0.wind
        self._act_index = list(e0._act_index)
        # the step's constants as 0-d arrays (numpy operates faster with them than with floats)
        self._dt0 = _scalar(e0.control_dt)
        nw = e0._neg_weights
        self._neg_weights = (_scalar(nw[0]), _scalar(nw[1]), _scalar(nw[2]))
        self._swing_scale0 = _scalar(e0.SWING_REWARD_SCALE)
        self._max_speed0 = [_scalar(v) for v in e0._max_speed]
        self._settle_tolerance = e0.settle_tolerance
        n_in, n_act = len(self.input_names), len(self.actuated)
        self._n_act = n_act
        self.physics: Any = self._make_physics()
        self._steps = np.zeros(n, dtype=np.int64)
        self._time: Any = np.zeros(n)
        self._last_action = np.zeros((n_act, n))
        self._ref_velocity = np.zeros((n_in, n))
        self._ref_duration = np.zeros((n_in, n))
        self._ref_now = np.zeros((n_in, n))
        self._ref_end = 0.0
        """An upper bound of every crane's reference durations (s)."""
        self._targets = np.zeros((n_in, n))
        self._reference_duration = np.zeros(n)
        self._clipped = np.zeros(n, dtype=np.int64)
        rows = math.ceil(self.episode_duration / self.control_dt) + 3
        self._amps = np.zeros((rows, n))
        self._rest = np.zeros((rows, n), dtype=bool)
        self._modes = np.zeros((rows, len(self.mode_names), n))
        self._autoreset = np.zeros(n, dtype=bool)
        self._aligned = True
        """Whether every crane has taken as many steps of its episode as the others."""
        self._started = False
        self._all = np.arange(n)

    # ------------------------------------------------------------------ hooks
    def _make_physics(self) -> Any:  # pragma: no cover - abstract
        raise NotImplementedError

    def _load_family(self, i: int, env: Any) -> None:  # pragma: no cover - abstract
        """Copy the family's own per-episode state of crane ``i`` from its fresh single env."""
        raise NotImplementedError

    def _observation_columns(self) -> list[Any]:  # pragma: no cover - abstract
        raise NotImplementedError

    def _swing(self) -> _FloatArray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _termination(self) -> tuple[_BoolArray, list[str | None] | None]:  # pragma: no cover
        """Return which cranes terminate and, if any does, each crane's reason (or None)."""
        raise NotImplementedError

    def _position_error(self) -> _FloatArray:  # pragma: no cover - abstract
        raise NotImplementedError

    def _mode_swings(self) -> _FloatArray | None:
        """Swing of each of ``mode_names``, shape ``(n_modes, num_envs)``; None without modes."""
        return None

    def _step_info(self) -> dict[str, _FloatArray]:
        """Family-specific per-step info arrays (default: none)."""
        return {}

    def _after_physics(self) -> None:
        """Refresh what the hooks read after a physics step (default: nothing)."""

    # ------------------------------------------------------------- reset
    def _restart(self, index: Sequence[int], seeds: Sequence[int | None], options: Any) -> dict:
        """Start a new episode for cranes ``index``; return their reset infos (vector layout)."""
        infos: dict[str, Any] = {}
        obs = self._obs
        for i, seed in zip(index, seeds, strict=True):
            env = self.envs[i]
            o, info = env.reset(seed=seed, options=options)
            obs[i] = o
            self._load(i, self._crane(i))
            infos = self._add_info(infos, info, i)
        return infos

    def position_error(self) -> _FloatArray:
        """Each crane's distance from its move's target now (m), as the single env's."""
        return np.asarray(self._position_error(), dtype=float)

    def _crane(self, i: int) -> Any:
        """Crane ``i``'s single env as it is now (with randomization, the current plant's)."""
        env = self.envs[i]
        return env.env if self.randomize else env

    def _load(self, i: int, env: Any) -> None:
        """Copy crane ``i``'s fresh episode from its single env."""
        self.physics.load(i, env.model.batch, 0)
        for j, r in enumerate(env._references):
            self._ref_velocity[j, i] = r.velocity
            self._ref_duration[j, i] = r.duration
            self._ref_end = max(self._ref_end, r.duration)
        self._ref_now[:, i] = env._reference_values()
        self._targets[:, i] = env._targets
        self._reference_duration[i] = env._reference_duration
        self._steps[i] = 0
        self._time[i] = 0.0
        self._last_action[:, i] = 0.0
        self._clipped[i] = 0
        rec = env._recorder
        self._amps[0, i] = rec.amplitudes[0]
        self._rest[0, i] = rec.at_rest[0]
        if self.mode_names:
            self._modes[0, :, i] = rec.modes[0]
        self._load_family(i, env)

    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Reset every env: env ``i`` gets ``seed + i`` (or ``seed[i]``); see the env card.

        ``options`` go to every env's reset (the single env's options), and
        ``options["reset_mask"]`` (a bool array of shape ``(num_envs,)``)
        resets only the envs it selects.
        """
        n = self.num_envs
        if seed is None:
            seeds: list[int | None] = [None] * n
        elif isinstance(seed, numbers.Integral) and not isinstance(seed, bool):
            seeds = [int(seed) + i for i in range(n)]
        elif isinstance(seed, Sequence) and not isinstance(seed, str) and len(seed) == n:
            seeds = list(seed)
        else:
            raise ValueError(f"seed must be None, an int or a list of {n} seeds, got {seed!r}")
        super().reset(seed=seeds[0])
        opts = dict(options) if options else {}
        index = self._all
        if "reset_mask" in opts:
            mask = opts.pop("reset_mask")
            if not (isinstance(mask, np.ndarray) and mask.shape == (n,) and mask.dtype == bool):
                raise ValueError(f"options['reset_mask'] must be a bool array of shape ({n},)")
            index = np.flatnonzero(mask)
        if not self._started:
            self._obs = np.zeros((n, len(self.observation_names)), np.float32)
        ids = index.tolist()
        infos = self._restart(ids, [seeds[i] for i in ids], opts or None)
        self._autoreset[index] = False
        self._ref_end = float(self._ref_duration.max())
        self._aligned = bool(self._steps.min() == self._steps.max())
        self._started = True
        self._after_physics()
        return self._obs.copy(), infos

    # -------------------------------------------------------------- step
    def _check_actions(self, actions: Any) -> _FloatArray:
        n, k = self.num_envs, self._n_act
        expected = (
            f"actions must be an array of real numbers of shape ({n}, {k}) for actuated inputs "
            f"{list(self.actuated)}"
        )
        return real_array(actions, (n, k), expected)

    def step(
        self, actions: Any
    ) -> tuple[NDArray[np.float32], _FloatArray, _BoolArray, _BoolArray, dict[str, Any]]:
        """Step every env one control step; envs whose episode ended last step are reset."""
        if not self._started:
            raise RuntimeError("call reset() before step()")
        a = self._check_actions(actions)
        resetting = self._autoreset
        some_reset = bool(np.count_nonzero(resetting))
        in_range = bool(np.all(np.abs(a) <= 1.0))  # the common case: nothing to clip (not NaN)
        if not in_range and not bool(np.all(np.isfinite(a))):
            finite = np.isfinite(a).all(axis=1)
            bad = np.flatnonzero(~finite & ~resetting)
            if bad.size:
                raise ValueError(
                    f"actions must be finite; envs {bad.tolist()} got {a[bad].tolist()}; "
                    "the state is unchanged"
                )
            a[~finite] = 0.0  # envs being reset ignore their action
        reset_ids = np.flatnonzero(resetting).tolist() if some_reset else []
        reset_infos: dict[str, Any] = {}
        if some_reset:
            # new episodes first, so the (discarded) step below starts from a sane state
            reset_infos = self._restart(reset_ids, [None] * len(reset_ids), None)
            reset_obs: Any = self._obs[reset_ids].copy()
        # clip, the commands (the raw reference for the inputs the policy does not
        # drive) and the effort term, as CraneEnv.step
        was_clipped = None
        c = a
        if not in_range:
            c = np.minimum(np.maximum(a, -1.0), 1.0)
            was_clipped = (c != a).any(axis=1)
        commands = self._ref_now  # recomputed below, after the physics step
        effort: Any = None
        last = self._last_action
        for j, idx in enumerate(self._act_index):
            cj = c[:, j]
            np.multiply(cj, self._max_speed0[idx], out=commands[idx])
            d = cj - last[j]
            d *= d
            if effort is None:
                effort = d  # 0.0 + d * d is d * d
            else:
                effort += d
        phys = self.physics
        phys.set_commands(commands)
        phys.step(self.n_substeps)
        self._steps += 1
        steps = self._steps
        self._time = time = steps * self._dt0
        self._last_action = c.T.copy()
        self._after_physics()
        # every crane as far into its episode as the others: one time for all
        aligned = self._aligned and not some_reset
        # the raw reference over the coming control step (PulseReference.mean_velocity)
        earliest = float(time[0]) if aligned else float(time.min())
        if earliest >= self._ref_end:  # every reference is over: no overlap
            self._ref_now = np.zeros(self._ref_velocity.shape)
        else:
            t1 = time + self._dt0
            overlap = np.minimum(t1, self._ref_duration) - time  # time >= 0: max(t0, 0) is t0
            self._ref_now = np.where(overlap > 0.0, self._ref_velocity * overlap / (t1 - time), 0.0)
        # one cast of every column (float64 to float32, as the single env's np.array)
        cols = self._observation_columns()
        obs: Any = np.concatenate(cols, dtype=np.float32, casting="same_kind")
        obs = obs.reshape(len(cols), self.num_envs).T
        amp = self._swing()
        err = self._position_error()
        r_swing, r_position, r_effort = reward_terms(
            amp, err, effort, self._neg_weights, self._swing_scale0, self._dt0
        )
        reward = r_swing + r_position + r_effort
        terminated, reasons = self._termination()
        truncated = time >= self.episode_duration - 1e-9
        if np.count_nonzero(truncated) and reasons is not None:
            truncated &= ~terminated
        at_rest = time >= self._reference_duration
        if np.count_nonzero(at_rest):
            at_rest &= err <= MOVE_POSITION_TOLERANCE
            at_rest &= phys.drives_still(MOVE_SPEED_TOLERANCE, MOVE_ACCELERATION_TOLERANCE)
        # this step's row of each crane's episode history (one row for all when every
        # crane is as far into its episode as the others: no fancy indexing)
        first = int(steps[0])
        last_row = first if aligned else int(steps.max())
        if last_row >= self._amps.shape[0]:  # pragma: no cover - by the row count
            raise RuntimeError("episode longer than its duration (please report this)")
        rows: Any = first if aligned else steps
        cranes: Any = slice(None) if aligned else self._all
        self._amps[rows, cranes] = amp
        self._rest[rows, cranes] = at_rest
        modes = self._mode_swings()
        if modes is not None:
            if aligned:
                self._modes[first] = modes
            else:
                self._modes[rows, :, cranes] = modes.T
        if was_clipped is not None:
            self._clipped += was_clipped
        extra = self._step_info()
        if self._wind is not None:
            extra["wind_velocity"] = (
                phys.wind_velocity()[:, 0] if phys.WIND_AXES == 1 else (phys.wind_velocity())
            )
        ended = terminated | truncated
        if some_reset:
            for i in reset_ids:  # the step of a crane being reset is discarded
                self._load(i, self._crane(i))
            obs[reset_ids] = reset_obs
            stepped = ~resetting
            reward = np.where(resetting, 0.0, reward)
            terminated = terminated & stepped
            truncated = truncated & stepped
            ended = ended & stepped
        self._obs = obs
        if not bool(np.all(np.isfinite(obs))):  # pragma: no cover - guarded by the physics tests
            bad = np.flatnonzero(~np.isfinite(obs).all(axis=1)).tolist()
            raise RuntimeError(
                f"non-finite observation in envs {bad}; the simulation diverged "
                "(please report this)"
            )
        infos = self._step_infos(
            resetting if some_reset else None, reset_infos, amp, (r_swing, r_position, r_effort),
            extra, terminated, reasons, ended, err,
        )  # fmt: skip
        self._autoreset = ended.copy()
        if some_reset:
            self._aligned = bool(steps.min() == steps.max())
        return obs.copy(), reward, terminated, truncated, infos  # (a C-ordered copy)

    def _step_infos(
        self,
        resetting: _BoolArray | None,
        reset_infos: dict[str, Any],
        amp: _FloatArray,
        terms: tuple[_FloatArray, _FloatArray, _FloatArray],
        extra: dict[str, _FloatArray],
        terminated: _BoolArray,
        reasons: list[str | None] | None,
        ended: _BoolArray,
        err: _FloatArray,
    ) -> dict[str, Any]:
        """Return the infos of a step in ``SyncVectorEnv``'s layout (stepped envs, then resets)."""
        infos: dict[str, Any] = {}
        if resetting is None:
            stepped = np.empty(self.num_envs, dtype=bool)
            stepped.fill(True)
        else:
            stepped = ~resetting
        if np.count_nonzero(stepped):
            masked = resetting is not None

            def keep(x: _FloatArray) -> _FloatArray:
                if not masked:
                    return x
                return np.where(stepped if x.ndim == 1 else stepped[:, None], x, 0.0)

            infos["swing_amplitude"] = keep(amp)
            infos["_swing_amplitude"] = stepped.copy()
            names = ("swing", "position", "effort")
            rt: dict[str, Any] = {}
            for name, values in zip(names, terms, strict=True):
                rt[name] = keep(values)
                rt[f"_{name}"] = stepped
            infos["reward_terms"] = rt
            infos["_reward_terms"] = stepped
            for key, values in extra.items():
                infos[key] = keep(values)
                infos[f"_{key}"] = stepped
            if np.count_nonzero(ended):  # (terminated ones among them)
                for i in np.flatnonzero(ended).tolist():
                    env_info: dict[str, Any] = {}
                    reason = reasons[i] if (reasons is not None and terminated[i]) else None
                    if terminated[i]:
                        env_info["termination_reason"] = reason
                    env_info["episode_metrics"] = self._metrics(i, float(err[i]), reason)
                    infos = self._add_info(infos, env_info, i)
        if resetting is not None:
            for key, value in reset_infos.items():
                if key.startswith("_"):
                    continue
                mask = reset_infos[f"_{key}"]
                if key in infos:
                    infos[key][mask] = value[mask]
                    infos[f"_{key}"] = infos[f"_{key}"] | mask
                else:
                    infos[key], infos[f"_{key}"] = value, mask
        return infos

    def _metrics(self, i: int, final_error: float, reason: str | None) -> dict[str, Any]:
        """``episode_metrics`` of crane ``i`` (computed by its single env's recorder)."""
        k = int(self._steps[i]) + 1
        effort = sum(float(v[i]) for v in self.physics.effort())
        return episode_metrics(
            np.arange(k) * self.control_dt,
            self._amps[:k, i],
            self._rest[:k, i],
            self._settle_tolerance,
            self.mode_names,
            self._modes[:k, :, i],
            int(self._clipped[i]),
            final_error,
            effort,
            reason,
        )

    def close_extras(self, **kwargs: Any) -> None:
        """Close the single envs (nothing else to release)."""
        for env in self.envs:
            env.close()
