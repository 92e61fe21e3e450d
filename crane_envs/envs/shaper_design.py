"""``crane_envs/ShaperDesign-v0``: design an impulse sequence for a vibratory mode."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from crane_envs.checks import check_zeta, integer, real
from crane_envs.modal import ModalModel

__all__ = ["ShaperDesignEnv", "residual_vibration"]


def residual_vibration(
    amplitudes: NDArray[np.float64],
    times: NDArray[np.float64],
    omega: NDArray[np.float64],
    zeta: float,
) -> NDArray[np.float64]:
    r"""Percentage residual vibration of an impulse sequence at each of ``omega`` (fraction).

    .. math::

        V(\omega) = \Bigl|\sum_i A_i\, e^{(\zeta\omega + j\omega\sqrt{1-\zeta^2})(t_i - t_n)}\Bigr|

    the amplitude of the vibration the sequence leaves after its last
    impulse :math:`t_n`, per unit of that a single unit impulse leaves.

    Parameters
    ----------
    amplitudes : ndarray, shape (n,)
        Impulse amplitudes (summing to 1 for a unity-gain shaper).
    times : ndarray, shape (n,)
        Impulse times (s), ascending.
    omega : ndarray, shape (m,)
        Natural frequencies (rad/s), > 0.
    zeta : float
        Damping ratio, in [0, 1).
    """
    w = np.asarray(omega, dtype=float)[:, None]
    lag = np.asarray(times, dtype=float)[None, :] - float(times[-1])
    phase = (zeta * w + 1j * w * math.sqrt(1.0 - zeta * zeta)) * lag
    return np.abs(np.exp(phase) @ np.asarray(amplitudes, dtype=float))


class ShaperDesignEnv(gym.Env):
    r"""Design a robust input shaper in one step: an impulse sequence for a given mode.

    ## Description

    A one-step design task (a contextual bandit). At reset a vibratory mode
    is drawn: natural frequency :math:`\omega_m` (rad/s) and damping ratio
    :math:`\zeta`. The action is an impulse sequence of ``n_impulses``
    positive impulses within a duration bound; the reward is the worst
    residual vibration the sequence leaves over the frequency band
    :math:`\omega \in [(1 - b)\,\omega_m, (1 + b)\,\omega_m]` minus a duration
    penalty. A trained policy is a *shaper generator*: ``info["shaper"]``
    holds the impulse amplitudes and times, which
    :class:`baselines.shapers.Shaper` takes as they are, so the shaper
    library analyses learned shapers like any other (insensitivity,
    sensitivity curves).

    ## Action Space

    ``Box(-1, 1, (2 n - 1,), float32)`` with ``n = n_impulses``:

    * entries ``0 .. n-1``: impulse amplitudes, mapped from [-1, 1] to [0, 1]
      and divided by their sum (unity gain: the command still reaches its
      value). Impulses below ``min_amplitude`` of the sum are dropped; if
      every amplitude is 0 the sequence is a single unit impulse.
    * entries ``n .. 2n-2``: the gaps between consecutive impulses, mapped
      from [-1, 1] to [0, ``max_duration`` / (n - 1)] s; the first impulse is
      at t = 0, so the sequence lasts at most ``max_duration``.

    Actions outside [-1, 1] are clipped; a non-finite action raises
    ``ValueError`` and leaves the state unchanged.

    ## Observation Space

    ``Box(low, high, (2,), float32)``: the mode's natural frequency (rad/s,
    within ``frequency_range``) and damping ratio (in [0, 1]; drawn within
    ``damping_range``).

    ## Rewards

    .. math::

        r = -\max_{\omega \in \text{band}} V(\omega) - w_d\, \frac{t_n\, \omega_m}{2\pi}

    with :math:`V` the percentage residual vibration (fraction, exact with
    damping; :func:`residual_vibration`) sampled at ``n_band`` frequencies
    evenly over the band and :math:`t_n / T_m` the duration in periods of the
    design mode; ``duration_weight`` :math:`w_d`. ``info["reward_terms"]``
    holds ``vibration`` and ``duration``.

    ## Starting State

    :math:`\omega_m` uniform in ``frequency_range`` (or uniform over the
    discrete ``frequencies`` when given: a training set that leaves out the
    frequencies a test uses), :math:`\zeta` uniform in ``damping_range``.
    ``reset(options=...)`` may fix ``frequency`` (rad/s, within
    ``frequency_range``) and ``damping_ratio`` (in [0, 1)).

    ## Episode End

    Every episode is one step: ``terminated`` is True after it. Its info
    holds ``shaper`` (``{"amplitudes": [...], "times": [...]}``, s),
    ``worst_vibration`` (fraction), ``design_vibration`` (at
    :math:`\omega_m`), ``duration`` (s) and ``duration_periods``.
    The env ends its episodes itself, after one step: ``gymnasium.make``
    adds no ``TimeLimit`` and ``spec.max_episode_steps`` is None (there is
    no step limit argument to set). It has no render modes.

    ## Arguments

    | argument | default | meaning |
    |---|---|---|
    | ``n_impulses`` | 5 | impulses per sequence, >= 2 |
    | ``frequency_range`` | (2.0, 8.0) rad/s | modes drawn from it |
    | ``frequencies`` | None | discrete training frequencies (rad/s) instead |
    | ``damping_range`` | (0.0, 0.0) | damping ratios drawn from it, in [0, 1) |
    | ``band`` | 0.2 | half-width of the robustness band (fraction), in [0, 1) |
    | ``max_duration`` | 5.0 s | longest sequence |
    | ``duration_weight`` | 0.05 | penalty per period of duration |
    | ``n_band`` | 41 | frequencies sampled over the band, >= 2 |
    | ``min_amplitude`` | 0.001 | impulses below this fraction are dropped |

    Invalid values raise ``ValueError`` naming the argument; an unknown
    keyword raises ``TypeError``.

    ## Version History

    * v0: initial release.

    Examples
    --------
    >>> import gymnasium as gym
    >>> import crane_envs
    >>> env = gym.make("crane_envs/ShaperDesign-v0")
    >>> obs, info = env.reset(seed=0, options={"frequency": 3.0})
    >>> obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    >>> terminated
    True
    """

    metadata = {"render_modes": []}  # noqa: RUF012
    RESET_OPTIONS = frozenset(("frequency", "damping_ratio"))

    def __init__(
        self,
        *,
        n_impulses: int = 5,
        n_band: int = 41,
        frequency_range: Sequence[float] = (2.0, 8.0),
        frequencies: Sequence[float] | None = None,
        damping_range: Sequence[float] = (0.0, 0.0),
        band: float = 0.2,
        max_duration: float = 5.0,
        duration_weight: float = 0.05,
        min_amplitude: float = 0.001,
        render_mode: str | None = None,
    ) -> None:
        super().__init__()
        n_impulses = integer("n_impulses", n_impulses, 2)
        lo, hi = (float(v) for v in frequency_range)
        if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo <= hi):
            raise ValueError(
                f"frequency_range must be (low, high) rad/s with 0 < low <= high, "
                f"got {frequency_range!r}"
            )
        self.frequencies: tuple[float, ...] | None = None
        if frequencies is not None:
            fs = tuple(float(f) for f in frequencies)
            if not fs or not all(math.isfinite(f) and lo <= f <= hi for f in fs):
                raise ValueError(
                    f"frequencies must be a non-empty list within frequency_range {(lo, hi)}, "
                    f"got {frequencies!r}"
                )
            self.frequencies = fs
        zlo, zhi = (float(v) for v in damping_range)
        if not (math.isfinite(zlo) and math.isfinite(zhi) and 0.0 <= zlo <= zhi < 1.0):
            raise ValueError(
                "damping_range must be (low, high) with 0 <= low <= high < 1, "
                f"got {damping_range!r}"
            )
        band = real("band", band, 0.0, 1.0, high_open=True)
        max_duration = real("max_duration", max_duration, 0.0, low_open=True, unit="s")
        duration_weight = real("duration_weight", duration_weight, 0.0)
        min_amplitude = real("min_amplitude", min_amplitude, 0.0, 1.0, high_open=True)
        n_band = integer("n_band", n_band, 2)
        if render_mode is not None:
            raise ValueError(
                f"ShaperDesign-v0 has no render modes, got render_mode={render_mode!r}"
            )
        self.n_impulses = int(n_impulses)
        self.frequency_range = (lo, hi)
        self.damping_range = (zlo, zhi)
        self.band = float(band)
        self.max_duration = float(max_duration)
        self.duration_weight = float(duration_weight)
        self.n_band = int(n_band)
        self.min_amplitude = float(min_amplitude)
        self.render_mode = None
        self.action_space = spaces.Box(
            -1.0, 1.0, shape=(2 * self.n_impulses - 1,), dtype=np.float32
        )
        self.observation_space = spaces.Box(
            np.array([lo, 0.0], dtype=np.float32),
            np.array([hi, 1.0], dtype=np.float32),
            dtype=np.float32,
        )
        self.observation_names = ("frequency", "damping_ratio")
        self._mode: tuple[float, float] | None = None

    def reset(
        self, *, seed: int | None = None, options: Mapping[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """Draw the mode to design for (or take it from ``options``)."""
        super().reset(seed=seed)
        opts = dict(options or {})
        bad = set(opts) - self.RESET_OPTIONS
        if bad:
            raise ValueError(
                f"unknown reset options {sorted(bad)}; known: {sorted(self.RESET_OPTIONS)}"
            )
        if "frequency" in opts:
            w = float(opts["frequency"])
            lo, hi = self.frequency_range
            if not (math.isfinite(w) and lo <= w <= hi):
                raise ValueError(
                    f"options['frequency'] must be within frequency_range {self.frequency_range} "
                    f"rad/s, got {w!r}"
                )
        elif self.frequencies is not None:
            w = self.frequencies[int(self.np_random.integers(len(self.frequencies)))]
        else:
            w = float(self.np_random.uniform(*self.frequency_range))
        if "damping_ratio" in opts:
            z = check_zeta(opts["damping_ratio"], "options['damping_ratio']")
        else:
            z = float(self.np_random.uniform(*self.damping_range))
        self._mode = (w, z)
        return np.array([w, z], dtype=np.float32), {}

    def shaper_from_action(self, action: Any) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Return the impulse amplitudes and times (s) an action stands for (see the env card)."""
        a = np.asarray(action, dtype=np.float64).ravel()
        if a.shape != self.action_space.shape:
            raise ValueError(f"action must have shape {self.action_space.shape}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {a.tolist()}; the state is unchanged")
        a = np.clip(a, -1.0, 1.0)
        n = self.n_impulses
        amps = 0.5 * (a[:n] + 1.0)
        gaps = 0.5 * (a[n:] + 1.0) * (self.max_duration / (n - 1))
        times = np.concatenate([[0.0], np.cumsum(gaps)])
        total = amps.sum()
        if total <= 0.0:
            return np.array([1.0]), np.array([0.0])
        amps = amps / total
        keep = amps >= self.min_amplitude
        amps, times = amps[keep], times[keep]
        return amps / amps.sum(), times - times[0]

    def step(self, action: Any) -> tuple[NDArray[np.float32], float, bool, bool, dict[str, Any]]:
        """Score the impulse sequence ``action`` stands for; the episode ends."""
        if self._mode is None:
            raise RuntimeError("call reset() before step()")
        amps, times = self.shaper_from_action(action)
        w, z = self._mode
        band = np.linspace((1.0 - self.band) * w, (1.0 + self.band) * w, self.n_band)
        worst = float(np.max(residual_vibration(amps, times, band, z)))
        design = float(residual_vibration(amps, times, np.array([w]), z)[0])
        duration = float(times[-1])
        periods = duration * w / (2.0 * math.pi)
        terms = {"vibration": -worst, "duration": -self.duration_weight * periods}
        obs = np.array([w, z], dtype=np.float32)
        self._mode = None
        info = {
            "shaper": {"amplitudes": amps.tolist(), "times": times.tolist()},
            "worst_vibration": worst,
            "design_vibration": design,
            "duration": duration,
            "duration_periods": periods,
            "reward_terms": terms,
        }
        return obs, float(sum(terms.values())), True, False, info

    def modal_model(self) -> ModalModel:
        """Return the mode being designed for: one mode, one input of unit gain."""
        w, z = self._mode if self._mode is not None else (sum(self.frequency_range) / 2, 0.0)
        return ModalModel([w], [z], [[1.0]], ("command",), ("mode",))
