r"""Sensor realism: noise, quantization, dropout and latency on the swing sensors.

:class:`SensorNoise` wraps a single crane env (``gymnasium.make(...)``) and
:class:`SensorNoiseVector` a vector env (the native ones of
``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``, or a
``SyncVectorEnv`` of crane envs); both corrupt the *swing sensor* entries of
the observation and pass every other entry through untouched (drive encoders,
targets, references and time are taken as exact).

Swing sensors
-------------
The entries are found by name in the unwrapped env's ``observation_names``
(:func:`swing_sensor_entries`):

=====================================  ================================  ===========================
env                                    swing angles                      swing rates
=====================================  ================================  ===========================
``PlanarCrane-v0``                     ``cable.angle`` (and              ``cable.rate`` (and
                                       ``rigging.angle``), rad           ``rigging.rate``), rad/s
``TowerCrane-v0``                      ``swing.radial``,                 ``swing.radial_rate``,
                                       ``swing.tangential``, rad         ``swing.tangential_rate``,
                                                                         rad/s
``TwoMassSpringDamper-v0``             ``deflection``, m                 ``deflection_rate``, m/s
``BeamSpringMass-v0``                  ``deflection``, m                 ``deflection_rate``, m/s
=====================================  ================================  ===========================

The paper's benchmark models have no pendulum: their vibration sensor
measures the spring deflection, so there the arguments given in rad and
rad/s below are in m and m/s.

Units
-----
Every env of the suite observes these entries unscaled, in the physical
units of its env card (rad, rad/s; m, m/s for the spring models): one
observation unit is one physical unit, so ``angle_noise`` and ``rate_noise``
are added as they are (``tests/crane_envs/test_sensors.py`` checks the
observation against the models' own swing figures, so a future scaling of
the observation would be caught).

Model
-----
Each control step the sensor takes one sample of the true swing entries
:math:`y_t` and the policy receives :math:`\tilde y_t`; in this order:

1. noise: :math:`y_t + \sigma \, n_t`, :math:`n_t` standard normal, independent
   per entry and step; :math:`\sigma` = ``angle_noise`` (rad) on the angles,
   ``rate_noise`` (rad/s) on the rates;
2. quantization: the angles rounded to the nearest multiple of
   :math:`\Delta` = ``quantization`` (rad, the encoder's resolution), the
   rates to the nearest multiple of :math:`\Delta / \Delta t` (rad/s, with
   :math:`\Delta t` the env's ``control_dt``: the resolution of a rate
   estimated by differencing the encoder over one control step); ties to
   even (:func:`numpy.round`);
3. dropout: with probability ``dropout`` the sample is lost and the sensor
   holds its last delivered value (zero-order hold; the swing entries drop
   together, as one packet). The first sample of an episode is always
   delivered;
4. latency: the policy sees the delivered sample from ``latency`` control
   steps ago; for the first ``latency`` steps of an episode, the episode's
   first sample. Only the swing entries are late; the rest of the
   observation is the current one.

The computation runs in float64 on the float32 observation and the result
is cast back to float32 (so a quantized entry is the float32 nearest to a
multiple of its resolution). Every ``info`` (reset and step) holds the
uncorrupted observation under :data:`TRUE_OBSERVATION_KEY`
(``"sensor_true_observation"``; in a vector env, an array of shape
``(num_envs, n)`` with its ``_`` mask).

Randomness
----------
The wrapper draws from its own :class:`numpy.random.Generator`, never from
the env's: ``reset(seed=s)`` seeds it with ``SeedSequence(s,
spawn_key=(SPAWN_KEY,))``, a stream independent of the env's own
``SeedSequence(s)``; a first reset without a seed seeds it from fresh
entropy, a later one continues its stream (as gymnasium's envs do). Each
sample uses the next row of a block of draws taken ahead, so the stream
depends only on the seed and the number of samples. In
:class:`SensorNoiseVector` sub-env ``i`` has its own generator, seeded with
``s + i`` (or ``seed[i]``) as the vector env seeds its sub-envs: sub-env
``i`` then sees exactly, bit for bit, what :class:`SensorNoise` on the single
env reset with seed ``s + i`` sees, across autoresets too (an autoreset
restarts the sub-env's latency buffer and continues its generator, as a
``reset()`` without seed does).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv, VectorWrapper
from numpy.typing import NDArray

from crane_envs.checks import real

__all__ = [
    "MAX_ANGLE_NOISE",
    "MAX_LATENCY",
    "MAX_QUANTIZATION",
    "MAX_RATE_NOISE",
    "SPAWN_KEY",
    "SWING_ANGLE_ENTRIES",
    "SWING_RATE_ENTRIES",
    "TRUE_OBSERVATION_KEY",
    "SensorNoise",
    "SensorNoiseVector",
    "swing_sensor_entries",
]

SWING_ANGLE_ENTRIES: tuple[str, ...] = (
    "cable.angle",
    "rigging.angle",
    "swing.radial",
    "swing.tangential",
    "deflection",
)
"""Observation names read by the swing-angle sensor (rad; ``deflection`` in m)."""
SWING_RATE_ENTRIES: tuple[str, ...] = (
    "cable.rate",
    "rigging.rate",
    "swing.radial_rate",
    "swing.tangential_rate",
    "deflection_rate",
)
"""Observation names read by the swing-rate sensor (rad/s; ``deflection_rate`` in m/s)."""
TRUE_OBSERVATION_KEY = "sensor_true_observation"
"""The ``info`` key of the uncorrupted observation."""
SPAWN_KEY = 0x53454E53
"""Spawn key that sets the sensor's random stream apart from the env's (``"SENS"``)."""
MAX_ANGLE_NOISE = 0.5
"""Largest ``angle_noise`` (rad)."""
MAX_RATE_NOISE = 5.0
"""Largest ``rate_noise`` (rad/s)."""
MAX_QUANTIZATION = 0.1
"""Largest ``quantization`` (rad)."""
MAX_LATENCY = 50
"""Largest ``latency`` (control steps)."""

_BLOCK = 256
"""Samples drawn ahead at a time by each generator."""

_FloatArray = NDArray[np.float64]
_BoolArray = NDArray[np.bool_]


def swing_sensor_entries(observation_names: Sequence[str]) -> tuple[list[int], list[int]]:
    """Return the indices of the swing-angle and swing-rate entries of an observation.

    Parameters
    ----------
    observation_names : sequence of str
        The env's ``observation_names``.

    Returns
    -------
    angles, rates : list of int
        Positions in ``observation_names`` of the names in
        :data:`SWING_ANGLE_ENTRIES` and :data:`SWING_RATE_ENTRIES`, in
        observation order.
    """
    names = list(observation_names)
    angles = [i for i, n in enumerate(names) if n in SWING_ANGLE_ENTRIES]
    rates = [i for i, n in enumerate(names) if n in SWING_RATE_ENTRIES]
    return angles, rates


def _settings(
    angle_noise: Any, rate_noise: Any, quantization: Any, latency: Any, dropout: Any
) -> tuple[float, float, float, int, float]:
    """Check the sensor arguments; return them as floats (and ``latency`` as an int).

    Raises
    ------
    ValueError
        Naming the first invalid argument and its allowed range.
    """
    a = real("angle_noise", angle_noise, 0.0, MAX_ANGLE_NOISE, unit="rad")
    r = real("rate_noise", rate_noise, 0.0, MAX_RATE_NOISE, unit="rad/s")
    q = real("quantization", quantization, 0.0, MAX_QUANTIZATION, unit="rad")
    if (
        isinstance(latency, (bool, np.bool_))
        or not isinstance(latency, numbers.Integral)
        or not 0 <= int(latency) <= MAX_LATENCY
    ):
        raise ValueError(
            f"latency must be an integer in [0, {MAX_LATENCY}] control steps, got {latency!r}"
        )
    p = real("dropout", dropout, 0.0, 1.0, high_open=True)
    return a, r, q, int(latency), p


def _observation_layout(names: Any, control_dt: Any, size: int, what: str) -> tuple[Any, float]:
    """Check an env's ``observation_names`` and ``control_dt``; return the swing columns and dt.

    Raises
    ------
    ValueError
        Naming ``env`` when it has no swing sensor entry (or no usable names or control step).
    """
    if (
        not isinstance(names, Sequence)
        or isinstance(names, str)
        or not all(isinstance(n, str) for n in names)
        or len(names) != size
    ):
        raise ValueError(
            f"env must be a crane env whose unwrapped env has observation_names naming each of "
            f"its {size} observation entries, got {what}"
        )
    angles, rates = swing_sensor_entries(names)
    if not angles and not rates:
        raise ValueError(
            f"env has no swing sensor entry (one of {SWING_ANGLE_ENTRIES + SWING_RATE_ENTRIES}) "
            f"in its observation_names {tuple(names)}"
        )
    if not (isinstance(control_dt, numbers.Real) and 0.0 < float(control_dt) < math.inf):
        raise ValueError(f"env must have a control_dt > 0 (s), got {control_dt!r} ({what})")
    return (angles, rates), float(control_dt)


class _SensorBank:
    """The sensors of ``n`` envs: generators, draws ahead, held samples and latency buffers.

    One implementation for :class:`SensorNoise` (``n = 1``) and
    :class:`SensorNoiseVector`; arrays over the envs, float64.
    """

    def __init__(
        self,
        n: int,
        angles: list[int],
        rates: list[int],
        control_dt: float,
        settings: tuple[float, float, float, int, float],
    ) -> None:
        angle_noise, rate_noise, quantization, latency, dropout = settings
        self.n = n
        self.columns = np.array(angles + rates, dtype=np.intp)
        m = len(self.columns)
        na = len(angles)
        self.std = np.array([angle_noise] * na + [rate_noise] * (m - na))
        self.noisy = angle_noise > 0.0 or rate_noise > 0.0
        self.resolution: _FloatArray | None = None
        if quantization > 0.0:
            self.resolution = np.array([quantization] * na + [quantization / control_dt] * (m - na))
        self.dropout = dropout
        self.latency = latency
        self.rngs: list[np.random.Generator | None] = [None] * n
        self.normals = np.zeros((n, _BLOCK, m))
        self.uniforms = np.zeros((n, _BLOCK))
        self.position = np.full(n, _BLOCK, dtype=np.intp)
        self.common = _BLOCK
        """The row every env's block is at, or -1 if they differ."""
        self.held = np.zeros((n, m))
        self.ring = np.zeros((latency + 1, n, m))
        self.head = 0
        self.all = np.arange(n)

    def seed(self, i: int, seed: int | None) -> None:
        """Seed env ``i``'s generator (None: fresh entropy if it has none, else keep it)."""
        if seed is None and self.rngs[i] is not None:
            return
        sequence = (
            np.random.SeedSequence()
            if seed is None
            else np.random.SeedSequence(seed, spawn_key=(SPAWN_KEY,))
        )
        self.rngs[i] = np.random.default_rng(sequence)
        self.position[i] = _BLOCK
        first = self.position[0]
        self.common = int(first) if bool(np.all(self.position == first)) else -1

    def _refill(self, i: int) -> None:
        """Draw env ``i``'s next block of normals and uniforms."""
        rng = self.rngs[i]
        if rng is None:
            raise RuntimeError("call reset() before step()")
        if self.noisy:
            self.normals[i] = rng.standard_normal(self.normals.shape[1:])
        if self.dropout > 0.0:
            self.uniforms[i] = rng.random(_BLOCK)
        self.position[i] = 0

    def _draw(self, ids: NDArray[np.intp] | None) -> tuple[_FloatArray | None, _FloatArray | None]:
        """Return the next row of draws of envs ``ids`` (None: all): normals (len, m), uniforms.

        While every env is at the same row of its block (``common``), the
        rows are one slice of the blocks.
        """
        if not (self.noisy or self.dropout > 0.0):
            return None, None
        row: Any
        if ids is None and self.common >= 0:
            row = self.common
            if row >= _BLOCK:
                for i in range(self.n):
                    self._refill(i)
                row = 0
            self.position.fill(row + 1)
            self.common = row + 1
            ids_: Any = slice(None)
        else:
            ids_ = self.all if ids is None else ids
            for i in ids_[self.position[ids_] >= _BLOCK].tolist():
                self._refill(i)
            row = self.position[ids_]
            self.position[ids_] = row + 1
            first = self.position[0]
            self.common = int(first) if bool(np.all(self.position == first)) else -1
        normals = self.normals[ids_, row] if self.noisy else None
        uniforms = self.uniforms[ids_, row] if self.dropout > 0.0 else None
        return normals, uniforms

    def _corrupt(self, true: _FloatArray, normals: _FloatArray | None) -> _FloatArray:
        """Return the noisy, quantized sample of ``true`` (rows: envs)."""
        x = true
        if normals is not None:
            x = self.std * normals
            x += true
        if self.resolution is not None:
            x = x / self.resolution
            np.round(x, out=x)
            x *= self.resolution
        return x

    def restart(self, ids: NDArray[np.intp], true: _FloatArray) -> _FloatArray:
        """Take the first sample of a new episode of envs ``ids``; return what they see."""
        normals, _ = self._draw(ids)
        x = self._corrupt(true, normals)
        self.held[ids] = x
        self.ring[:, ids] = x
        return x

    def sample(self, true: _FloatArray, first: _BoolArray | None) -> _FloatArray:
        """Take one sample of every env (``first``: those starting an episode); return the seen."""
        normals, uniforms = self._draw(None)
        x = self._corrupt(true, normals)
        if uniforms is not None:
            dropped = uniforms < self.dropout
            if first is not None:
                dropped &= ~first
            if dropped.any():
                x = np.where(dropped[:, None], self.held, x)
        self.held = x
        if self.latency == 0:
            return x
        ring = self.ring
        ring[self.head] = x
        if first is not None and first.any():
            ring[:, first] = x[first]
        self.head = (self.head + 1) % ring.shape[0]
        return ring[self.head].copy()


class SensorNoise(gym.Wrapper[Any, Any, Any, Any], gym.utils.RecordConstructorArgs):
    """A crane env whose swing sensors are noisy, quantized, lossy and late.

    See the module notes for the sensor model, the entries it corrupts and
    the units. The observation and action spaces are the env's; every
    ``info`` gains ``"sensor_true_observation"``, the uncorrupted
    observation (float32).

    Parameters
    ----------
    env : gymnasium.Env
        A crane env of the suite (from ``gymnasium.make``); its unwrapped
        env's ``observation_names`` name the swing entries.
    angle_noise : float
        Standard deviation of the Gaussian noise on the swing angles (rad;
        m on a spring model's deflection), in [0, 0.5].
    rate_noise : float
        Standard deviation of the noise on the swing rates (rad/s; m/s), in [0, 5].
    quantization : float
        Encoder resolution (rad; m), in [0, 0.1]: angles rounded to multiples
        of it, rates to multiples of ``quantization / control_dt``; 0 disables.
    latency : int
        Delay of the swing entries in control steps, in [0, 50].
    dropout : float
        Probability that a sample is lost (the last delivered one is held), in [0, 1).

    Raises
    ------
    ValueError
        Naming the argument that is out of range, or ``env`` when it has no
        swing sensor entry; nothing is wrapped then.

    Examples
    --------
    >>> import gymnasium as gym
    >>> import crane_envs
    >>> from crane_envs.sensors import SensorNoise
    >>> env = SensorNoise(gym.make("crane_envs/PlanarCrane-v0"), angle_noise=0.002, latency=2)
    >>> obs, info = env.reset(seed=0)
    >>> bool(obs[3] != info["sensor_true_observation"][3])  # cable.angle
    True
    """

    def __init__(
        self,
        env: gym.Env[Any, Any],
        *,
        angle_noise: float = 0.0,
        rate_noise: float = 0.0,
        quantization: float = 0.0,
        latency: int = 0,
        dropout: float = 0.0,
    ) -> None:
        settings = _settings(angle_noise, rate_noise, quantization, latency, dropout)
        if not isinstance(env, gym.Env):
            raise ValueError(f"env must be a gymnasium.Env, got {env!r}")
        base: Any = env.unwrapped
        size = int(np.prod(env.observation_space.shape or (0,)))
        (angles, rates), dt = _observation_layout(
            getattr(base, "observation_names", None),
            getattr(base, "control_dt", None),
            size,
            repr(base),
        )
        gym.utils.RecordConstructorArgs.__init__(
            self,
            angle_noise=angle_noise,
            rate_noise=rate_noise,
            quantization=quantization,
            latency=latency,
            dropout=dropout,
        )
        gym.Wrapper.__init__(self, env)
        self.angle_noise, self.rate_noise, self.quantization, self.latency, self.dropout = settings
        self.swing_angle_names = tuple(base.observation_names[i] for i in angles)
        """Names of the entries the angle sensor corrupts."""
        self.swing_rate_names = tuple(base.observation_names[i] for i in rates)
        """Names of the entries the rate sensor corrupts."""
        self._bank = _SensorBank(1, angles, rates, dt, settings)
        self._zero = np.zeros(1, dtype=np.intp)
        self._started = False

    def _seen(self, obs: np.ndarray, x: _FloatArray) -> np.ndarray:
        out = np.array(obs, dtype=np.float32, copy=True)
        out[self._bank.columns] = x[0]
        return out

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset the env and the sensor (``seed`` seeds both, independently)."""
        obs, info = self.env.reset(seed=seed, options=options)
        bank = self._bank
        bank.seed(0, seed)
        true = np.asarray(obs, dtype=np.float64)[bank.columns][None, :]
        x = bank.restart(self._zero, true)
        self._started = True
        info[TRUE_OBSERVATION_KEY] = np.array(obs, dtype=np.float32, copy=True)
        return self._seen(obs, x), info

    def step(self, action: Any) -> tuple[np.ndarray, Any, bool, bool, dict[str, Any]]:
        """Step the env; return the observation as the sensors deliver it."""
        if not self._started:
            raise RuntimeError("call reset() on the SensorNoise wrapper before step()")
        obs, reward, terminated, truncated, info = self.env.step(action)
        bank = self._bank
        true = np.asarray(obs, dtype=np.float64)[bank.columns][None, :]
        x = bank.sample(true, None)
        info[TRUE_OBSERVATION_KEY] = np.array(obs, dtype=np.float32, copy=True)
        return self._seen(obs, x), reward, terminated, truncated, info


def _vector_seeds(seed: Any, n: int) -> list[int | None]:
    """Return each sub-env's seed as a vector env derives it (``s + i``, or ``seed[i]``)."""
    if seed is None:
        return [None] * n
    if isinstance(seed, numbers.Integral) and not isinstance(seed, (bool, np.bool_)):
        return [int(seed) + i for i in range(n)]
    if isinstance(seed, Sequence) and not isinstance(seed, str) and len(seed) == n:
        return [None if s is None else int(s) for s in seed]
    raise ValueError(f"seed must be None, an int or a list of {n} seeds, got {seed!r}")


class SensorNoiseVector(VectorWrapper, gym.utils.RecordConstructorArgs):
    """:class:`SensorNoise` over the sub-envs of a vector env (``NEXT_STEP`` autoreset).

    Each sub-env has its own sensor generator (seeded with ``s + i``) and
    latency buffer, restarted when that sub-env autoresets; sub-env ``i``
    sees exactly what :class:`SensorNoise` on the single env of seed ``s +
    i`` sees. ``infos["sensor_true_observation"]`` holds the uncorrupted
    observations, shape ``(num_envs, n)``. The arguments are those of
    :class:`SensorNoise`.

    Parameters
    ----------
    env : gymnasium.vector.VectorEnv
        A vector env of crane envs with ``NEXT_STEP`` autoreset: a native one
        (its unwrapped env has ``observation_names`` and ``control_dt``) or a
        ``SyncVectorEnv`` / ``AsyncVectorEnv`` of crane envs.
    angle_noise, rate_noise, quantization, latency, dropout
        As :class:`SensorNoise`.

    Raises
    ------
    ValueError
        Naming the argument that is out of range, or ``env`` when it has no
        swing sensor entry or another autoreset mode.
    """

    def __init__(
        self,
        env: VectorEnv,
        *,
        angle_noise: float = 0.0,
        rate_noise: float = 0.0,
        quantization: float = 0.0,
        latency: int = 0,
        dropout: float = 0.0,
    ) -> None:
        settings = _settings(angle_noise, rate_noise, quantization, latency, dropout)
        if not isinstance(env, VectorEnv):
            raise ValueError(f"env must be a gymnasium.vector.VectorEnv, got {env!r}")
        mode = env.metadata.get("autoreset_mode", AutoresetMode.NEXT_STEP)
        if mode != AutoresetMode.NEXT_STEP:
            raise ValueError(f"env must autoreset in NEXT_STEP mode, got {mode!r}")
        base: Any = env.unwrapped
        names: Any = getattr(base, "observation_names", None)
        control_dt = getattr(base, "control_dt", None)
        if names is None and hasattr(base, "get_attr"):  # a Sync/AsyncVectorEnv of crane envs
            try:
                names = base.get_attr("observation_names")[0]
                control_dt = base.get_attr("control_dt")[0]
            except AttributeError:
                names = None
        size = int(np.prod(env.single_observation_space.shape or (0,)))
        (angles, rates), dt = _observation_layout(names, control_dt, size, repr(base))
        gym.utils.RecordConstructorArgs.__init__(
            self,
            angle_noise=angle_noise,
            rate_noise=rate_noise,
            quantization=quantization,
            latency=latency,
            dropout=dropout,
        )
        VectorWrapper.__init__(self, env)
        self.angle_noise, self.rate_noise, self.quantization, self.latency, self.dropout = settings
        self.swing_angle_names = tuple(names[i] for i in angles)
        """Names of the entries the angle sensor corrupts."""
        self.swing_rate_names = tuple(names[i] for i in rates)
        """Names of the entries the rate sensor corrupts."""
        n = int(env.num_envs)
        self._bank = _SensorBank(n, angles, rates, dt, settings)
        self._autoreset = np.zeros(n, dtype=bool)
        self._seen_obs: np.ndarray | None = None

    def _true(self, obs: np.ndarray) -> _FloatArray:
        return np.asarray(obs, dtype=np.float64)[:, self._bank.columns]

    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Reset the sub-envs and their sensors (``options["reset_mask"]``: only those)."""
        n = self.num_envs
        seeds = _vector_seeds(seed, n)
        obs, infos = self.env.reset(seed=seed, options=options)  # type: ignore[arg-type]
        mask = None if options is None else options.get("reset_mask")
        ids = np.arange(n) if mask is None else np.flatnonzero(mask)
        bank = self._bank
        for i in ids.tolist():
            bank.seed(i, seeds[i])
        for i in range(n):  # a first reset that leaves some sub-envs out still seeds them
            if bank.rngs[i] is None:
                bank.seed(i, seeds[i])
        if self._seen_obs is None:
            self._seen_obs = np.array(obs, dtype=np.float32, copy=True)
        seen = self._seen_obs
        true = self._true(obs)[ids]
        x = bank.restart(ids, true)
        seen[ids] = obs[ids]
        seen[ids[:, None], bank.columns[None, :]] = x
        self._autoreset[ids] = False
        selected = np.zeros(n, dtype=bool)
        selected[ids] = True
        infos[TRUE_OBSERVATION_KEY] = np.array(obs, dtype=np.float32, copy=True)
        infos[f"_{TRUE_OBSERVATION_KEY}"] = selected
        return seen.copy(), infos

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Step the sub-envs; return the observations as their sensors deliver them."""
        if self._seen_obs is None:
            raise RuntimeError("call reset() on the SensorNoiseVector wrapper before step()")
        obs, rewards, terminated, truncated, infos = self.env.step(actions)
        first = self._autoreset
        x = self._bank.sample(self._true(obs), first if first.any() else None)
        seen = np.array(obs, dtype=np.float32, copy=True)
        seen[:, self._bank.columns] = x
        self._seen_obs = seen
        self._autoreset = np.logical_or(terminated, truncated)
        infos[TRUE_OBSERVATION_KEY] = np.array(obs, dtype=np.float32, copy=True)
        infos[f"_{TRUE_OBSERVATION_KEY}"] = np.ones(self.num_envs, dtype=bool)
        return seen.copy(), rewards, terminated, truncated, infos
