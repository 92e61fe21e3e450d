r"""Swing and episode metrics: the definitions every evaluation in the suite uses.

Definitions
-----------
swing amplitude
    The energy-equivalent swing angle of a pendulum relative to its suspension
    point, :math:`A = \\arccos(1 - E/(m g l))` with the swing energy
    :math:`E = \\tfrac12 m l^2 \\dot\\theta^2 + m g l (1 - \\cos\\theta)` in
    the pendulum's own frame. For a free undamped swing it is the amplitude
    (the largest angle reached); it is :math:`\\pi` once the energy would carry
    the payload over the top. For several modes, each mode's linear amplitude
    :math:`\\sqrt{\\eta_l^2 + (\\dot\\eta_l/\\omega_l)^2}` of its modal coordinate.
end of the move
    The first sample from which on, to the end of the episode, the raw
    reference has ended, every drive is still within a tolerance (speed
    within :data:`MOVE_SPEED_TOLERANCE` of its top speed, acceleration within
    :data:`MOVE_ACCELERATION_TOLERANCE` of its limit, no end stop pending;
    a force-driven model: its forces zero) and the position error is within
    :data:`MOVE_POSITION_TOLERANCE`. A shaped command brings the drives
    exactly to rest; a feedback controller only within the tolerances; a
    drive still in its last deceleration (at its acceleration limit) has not
    stopped. If the episode ends before that, the move is not completed
    (``move_completed`` False).
residual swing
    The largest swing amplitude over the :data:`RESIDUAL_WINDOW` (5 s) that
    starts at the end of the move (or up to the episode's end, if that comes
    first); for a move not completed, over the episode's last
    :data:`RESIDUAL_WINDOW`. The maximum, not a mean or a percentile: for a
    free swing after an exact stop the amplitude is constant, or falls with
    damping, so the maximum is the amplitude at the moment of rest, the
    figure earlier versions of the suite reported; in wind or under feedback
    the amplitude varies over the window, and ``residual_swing_rms`` (root
    mean square) and ``residual_swing_p95`` (95th percentile) describe it
    too. Identical for shapers, feedback controllers and agents.
peak swing
    The largest swing amplitude during the episode.
move time
    The time of the end of the move (s, to the control step): the sample
    before it (the drives stopped between the two, for an exact stop: the
    last moment a drive moved); 0 if at rest throughout; the episode's end
    if the move was not completed.
settling time
    The time after which the swing amplitude stays at or below
    ``settle_tolerance``, s.
final position error
    Distance between the target and the final position of the suspension
    point (and the hoist), m.
effort
    Total velocity change of all drives, :math:`\\sum_k \\int |a_k|\\,dt`
    (m/s for travel and hoist drives, rad/s for slewing).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from crane_envs.physics.jit import jit

MOVE_SPEED_TOLERANCE = 1e-4
"""A drive counts as still within this fraction of its top speed (of ``max_speed``)."""
MOVE_ACCELERATION_TOLERANCE = 1e-3
"""... and this fraction of its acceleration limit (any acceleration for an ideal drive)."""
MOVE_POSITION_TOLERANCE = 0.01
"""A move ends within this distance of its target (m): 1 % of a 1 m move."""
RESIDUAL_WINDOW = 5.0
"""Length of the window after the end of a move over which residual swing is measured (s)."""

__all__ = [
    "MOVE_ACCELERATION_TOLERANCE",
    "MOVE_POSITION_TOLERANCE",
    "MOVE_SPEED_TOLERANCE",
    "RESIDUAL_WINDOW",
    "EpisodeRecorder",
    "episode_metrics",
    "modal_amplitude",
    "move_end",
    "residual_statistics",
    "residual_swing",
    "swing_amplitude",
    "swing_amplitude_scalar",
    "swing_cosine",
]


def swing_cosine(cos_theta: Any, theta_dot: Any, length: Any, g: float) -> Any:
    r"""Return :math:`\cos A = \cos\theta - l\dot\theta^2/(2g)` of the swing amplitude A.

    Plain arithmetic, for floats or arrays alike (the single and the vector envs).
    """
    return cos_theta - length * theta_dot * theta_dot / (2.0 * g)


@jit
def swing_amplitude_scalar(theta: float, theta_dot: float, length: float, g: float) -> float:
    """Return the energy-equivalent swing amplitude (rad) of one state (:func:`swing_amplitude`).

    Compiled (:mod:`crane_envs.physics.jit`): the crane models' kernels call
    it for every crane, and Python callers get the same value.
    """
    c = math.cos(theta) - length * theta_dot * theta_dot / (2.0 * g)  # swing_cosine
    if c <= -1.0:
        return math.pi
    return math.acos(c) if c < 1.0 else 0.0


def swing_amplitude(
    theta: ArrayLike, theta_dot: ArrayLike, length: ArrayLike, g: float = 9.81
) -> NDArray[np.float64]:
    r"""Energy-equivalent swing amplitude of a pendulum (rad).

    .. math::

        A = \\arccos\\left(1 - \\frac{E}{m g l}\\right)
          = \\arccos\\left(\\cos\\theta - \\frac{l \\dot\\theta^2}{2 g}\\right)

    Parameters
    ----------
    theta : array_like
        Swing angle from the downward vertical (rad).
    theta_dot : array_like
        Swing rate relative to the suspension point (rad/s).
    length : array_like
        Cable length (m), > 0.
    g : float
        Gravitational acceleration (m/s^2).

    Returns
    -------
    ndarray
        Amplitude in [0, pi] rad.
    """
    th = np.asarray(theta, dtype=float)
    w = np.asarray(theta_dot, dtype=float)
    ln = np.asarray(length, dtype=float)
    c = np.cos(th) - ln * w * w / (2.0 * g)
    return np.arccos(np.clip(c, -1.0, 1.0))


def modal_amplitude(eta: ArrayLike, eta_dot: ArrayLike, omega: ArrayLike) -> NDArray[np.float64]:
    r"""Linear amplitude :math:`\\sqrt{\\eta^2 + (\\dot\\eta/\\omega)^2}` of modal coordinates.

    Parameters
    ----------
    eta, eta_dot : array_like
        Modal coordinates and rates (modal units, per second).
    omega : array_like
        Natural frequencies (rad/s).
    """
    e = np.asarray(eta, dtype=float)
    ed = np.asarray(eta_dot, dtype=float)
    return np.sqrt(e * e + (ed / np.asarray(omega, dtype=float)) ** 2)


def move_end(at_rest: ArrayLike) -> int | None:
    """Index of the first sample from which on the crane stays at rest; None if not at the end.

    ``at_rest`` (bool, one per sample) marks the samples at which the raw
    reference has ended and the drives and the position are within their
    tolerances (the module's *end of the move*).
    """
    rest = np.asarray(at_rest, dtype=bool)
    if rest.size == 0 or not rest[-1]:
        return None
    moving = np.flatnonzero(~rest)
    return 0 if moving.size == 0 else int(moving[-1]) + 1


def _window(t: NDArray[np.float64], end: int | None, window: float) -> tuple[int, int]:
    """Sample range ``[start, stop)`` of the residual window (see :func:`residual_swing`)."""
    if end is None:
        return int(np.searchsorted(t, t[-1] - window - 1e-9, side="left")), t.size
    return end, int(np.searchsorted(t, t[end] + window + 1e-9, side="right"))


def residual_swing(
    times: ArrayLike, amplitudes: ArrayLike, at_rest: ArrayLike, window: float = RESIDUAL_WINDOW
) -> tuple[float, float, bool]:
    """Residual swing, move time and completion from sampled amplitudes (module definitions).

    Parameters
    ----------
    times : array_like, shape (n,)
        Sample times (s), ascending.
    amplitudes : array_like, shape (n,)
        Swing amplitude at each sample (rad, or m for the two-mass model).
    at_rest : array_like of bool, shape (n,)
        True where the raw reference has ended and the drives and the position
        are within their tolerances at the sample.
    window : float
        Length of the residual window (s), > 0.

    Returns
    -------
    residual : float
        Largest amplitude over the window from the end of the move (over the
        last ``window`` seconds if the move did not end).
    move_time : float
        Time (s) of the sample before the end of the move (0 if at rest
        throughout); the last sample time if the move did not end.
    completed : bool
        Whether the move ended (the crane is at rest at the last sample).
    """
    t = np.asarray(times, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    rest = np.asarray(at_rest, dtype=bool)
    if t.size == 0:
        raise ValueError("times must hold at least one sample")
    if not (t.shape == a.shape == rest.shape):
        raise ValueError("times, amplitudes and at_rest must have the same shape")
    end = move_end(rest)
    start, stop = _window(t, end, window)
    residual = float(np.max(a[start:stop]))
    if end is None:
        return residual, float(t[-1]), False
    return residual, float(t[max(end - 1, 0)]), True


def residual_statistics(
    times: ArrayLike, amplitudes: ArrayLike, at_rest: ArrayLike, window: float = RESIDUAL_WINDOW
) -> tuple[float, float]:
    """RMS and 95th percentile of the amplitude over the residual window (as the input's unit)."""
    t = np.asarray(times, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    start, stop = _window(t, move_end(at_rest), window)
    part = a[start:stop]
    return float(np.sqrt(np.mean(part * part))), float(np.percentile(part, 95.0))


@dataclass
class EpisodeRecorder:
    """Accumulates one episode's samples and returns its metrics.

    Parameters
    ----------
    settle_tolerance : float
        Amplitude under which the swing counts as settled (rad).
    mode_names : tuple of str
        Names of the modes whose amplitudes are recorded too (their residual
        and peak swing appear as ``residual_swing_<mode>`` and
        ``peak_swing_<mode>``).
    """

    settle_tolerance: float
    mode_names: tuple[str, ...] = ()
    times: list[float] = field(default_factory=list)
    amplitudes: list[float] = field(default_factory=list)
    modes: list[tuple[float, ...]] = field(default_factory=list)
    at_rest: list[bool] = field(default_factory=list)
    clipped_steps: int = 0

    def record(
        self,
        time: float,
        amplitude: float,
        at_rest: bool,
        clipped: bool,
        modes: tuple[float, ...] = (),
    ) -> None:
        """Add the sample after one control step (time in s, amplitudes in rad)."""
        self.times.append(time)
        self.amplitudes.append(amplitude)
        self.at_rest.append(at_rest)
        self.clipped_steps += int(clipped)
        if self.mode_names:
            self.modes.append(modes)

    def metrics(
        self, final_position_error: float, effort: float, termination_reason: str | None
    ) -> dict:
        """Return the ``episode_metrics`` dict (see the module docstring for definitions).

        Parameters
        ----------
        final_position_error : float
            Distance from the target at the end (m).
        effort : float
            Total velocity change of all drives over the episode (m/s).
        termination_reason : str or None
            Why the episode ended early, if it did.
        """
        return episode_metrics(
            self.times,
            self.amplitudes,
            self.at_rest,
            self.settle_tolerance,
            self.mode_names,
            self.modes,
            self.clipped_steps,
            final_position_error,
            effort,
            termination_reason,
        )


def episode_metrics(
    times: ArrayLike,
    amplitudes: ArrayLike,
    at_rest: ArrayLike,
    settle_tolerance: float,
    mode_names: tuple[str, ...],
    modes: ArrayLike,
    clipped_steps: int,
    final_position_error: float,
    effort: float,
    termination_reason: str | None,
) -> dict:
    """Return the ``episode_metrics`` dict of one episode's samples (see :class:`EpisodeRecorder`).

    ``times`` (s), ``amplitudes`` (rad) and ``at_rest`` hold one sample per
    control step, ``modes`` one row of mode amplitudes per sample (ignored
    without ``mode_names``); lists or arrays alike (the vector envs pass
    arrays).
    """
    t = np.asarray(times, dtype=float)
    if t.size == 0:
        raise ValueError("no samples recorded")
    residual, move_time, completed = residual_swing(t, amplitudes, at_rest)
    rms, p95 = residual_statistics(t, amplitudes, at_rest)
    amp = np.asarray(amplitudes, dtype=float)
    above = np.flatnonzero(amp > settle_tolerance)
    settling = 0.0 if above.size == 0 else float(t[int(above[-1])])
    per_mode: dict[str, float] = {}
    if mode_names:
        table = np.asarray(modes, dtype=float)
        for j, name in enumerate(mode_names):
            res, _, _ = residual_swing(t, table[:, j], at_rest)
            per_mode[f"residual_swing_{name}"] = res
            per_mode[f"peak_swing_{name}"] = float(np.max(table[:, j]))
    return {
        "residual_swing": residual,
        "residual_swing_rms": rms,
        "residual_swing_p95": p95,
        "peak_swing": float(amp.max()),
        "move_time": move_time,
        "move_completed": completed,
        "settling_time": settling,
        "settled": bool(amp[-1] <= settle_tolerance),
        "final_position_error": float(final_position_error),
        "effort": float(effort),
        "clipped_steps": int(clipped_steps),
        "terminated_early": termination_reason is not None,
        **per_mode,
    }
