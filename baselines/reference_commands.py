r"""Reference commands and the shaping of sampled commands.

A sampled command holds value :math:`u_n` over :math:`[n\,dt, (n+1)\,dt)`
(zero-order hold, as a drive that receives one command per control step).
Shaping convolves it with a shaper's impulses. An impulse at a time
:math:`t_i = (m + f)\,dt` that is not on the grid (:math:`0 < f < 1`) is split
between its two neighbouring samples, :math:`(1-f)A_i` at :math:`m` and
:math:`f A_i` at :math:`m+1`: the split keeps the DC gain exactly
:math:`\sum_i A_i` and places the impulse's centroid at :math:`t_i`, so the
vibration the rounding leaves is of order :math:`(\omega\,dt)^2 f(1-f)`
instead of the :math:`\omega\,dt` of rounding to the nearest sample.

Reference commands are sampled as cell averages,
:math:`u_n = \frac{1}{dt}\int_{n\,dt}^{(n+1)\,dt} u(t)\,dt`, so that a
zero-order-hold drive integrates them exactly (a trapezoidal velocity command
travels exactly its distance).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from baselines._validation import check_positive
from baselines.multi_input import MultiInputShaper
from baselines.shapers import Shaper

__all__ = [
    "SampledCommand",
    "TrapezoidalMove",
    "bang_coast_bang_command",
    "pulse_command",
    "sample_taps",
    "shape_command",
    "shape_multi_input",
    "shape_samples",
    "step_command",
    "trapezoidal_move",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class SampledCommand:
    """A command sampled at a fixed step, each value held for one step.

    Parameters
    ----------
    values : array_like, shape (n,)
        Command values (in the actuator's units, e.g. m/s for a velocity
        command), finite.
    dt : float
        Sample period in s, > 0.

    Raises
    ------
    ValueError
        If ``values`` is not a non-empty one-dimensional finite array or
        ``dt`` is not positive.
    """

    values: FloatArray
    dt: float

    def __init__(self, values: ArrayLike, dt: float) -> None:
        v = np.array(values, dtype=float)
        if v.ndim != 1 or v.size == 0:
            raise ValueError(f"values must be a non-empty 1-D array, got shape {v.shape}")
        if not np.all(np.isfinite(v)):
            raise ValueError("values must be finite")
        v.setflags(write=False)
        object.__setattr__(self, "values", v)
        object.__setattr__(self, "dt", check_positive(dt, "dt"))

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return int(self.values.size)

    @property
    def times(self) -> FloatArray:
        """Start time of each sample in s, ``n * dt``."""
        return np.arange(self.n_samples, dtype=np.float64) * self.dt

    @property
    def duration(self) -> float:
        """Time covered by the samples in s, ``n_samples * dt``."""
        return self.n_samples * self.dt

    def integral(self) -> float:
        """Zero-order-hold integral of the command, ``sum(values) * dt``."""
        return float(np.sum(self.values) * self.dt)


def sample_taps(shaper: Shaper, dt: float) -> list[tuple[int, float]]:
    r"""Return the shaper as weights on delayed samples: ``[(delay, weight), ...]``.

    Each impulse :math:`A_i` at :math:`t_i/dt = m_i + f_i` becomes
    :math:`(m_i, (1-f_i)A_i)` and, when :math:`f_i > 0`,
    :math:`(m_i + 1, f_i A_i)`, so that
    :math:`y_n = \sum (w\,u_{n-d})` over the taps (the rule of
    :func:`shape_samples`; :math:`f` within 1e-9 of 0 or 1 is rounded).
    Taps with the same delay are merged.
    """
    step = check_positive(dt, "dt")
    taps: dict[int, float] = {}
    for a, t in zip(shaper.amplitudes, shaper.times, strict=True):
        s = float(t) / step
        m = math.floor(s)
        f = s - m
        if f < 1e-9:
            f = 0.0
        elif f > 1.0 - 1e-9:
            m, f = m + 1, 0.0
        taps[m] = taps.get(m, 0.0) + (1.0 - f) * float(a)
        if f > 0.0:
            taps[m + 1] = taps.get(m + 1, 0.0) + f * float(a)
    return sorted(taps.items())


def shape_samples(
    values: ArrayLike,
    dt: float,
    shaper: Shaper,
    *,
    extend: Literal["hold", "zero"] = "hold",
) -> FloatArray:
    r"""Convolve a sampled command with a shaper, splitting off-grid impulses.

    .. math::

        y_n = \sum_i A_i\left[(1 - f_i)\,u_{n - m_i} + f_i\,u_{n - m_i - 1}\right],
        \qquad t_i / dt = m_i + f_i,\ 0 \le f_i < 1,

    with :math:`u_n = 0` for :math:`n < 0`. The output is longer than the
    input by :math:`\lceil t_n/dt \rceil + 1` samples, so it holds the whole
    shaped command.

    Parameters
    ----------
    values : array_like, shape (n,)
        The command samples.
    dt : float
        Sample period in s, > 0.
    shaper : Shaper
        The impulse sequence.
    extend : {"hold", "zero"}, optional
        How the command continues past its last sample: held at its last
        value (a step stays on) or zero.

    Returns
    -------
    ndarray, shape (n + ceil(duration / dt) + 1,)
        The shaped samples; with ``"hold"`` the last one is
        ``values[-1] * sum(A)`` exactly up to rounding.
    """
    u = np.asarray(values, dtype=float)
    if u.ndim != 1 or u.size == 0:
        raise ValueError(f"values must be a non-empty 1-D array, got shape {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ValueError("values must be finite")
    step = check_positive(dt, "dt")
    if extend not in ("hold", "zero"):
        raise ValueError(f"extend must be 'hold' or 'zero', got {extend!r}")
    extra = math.ceil(shaper.duration / step - 1e-9) + 1
    total = u.size + extra
    fill = u[-1] if extend == "hold" else 0.0
    u_ext = np.concatenate((u, np.full(extra, fill)))
    out = np.zeros(total)
    for m, w in sample_taps(shaper, step):
        if m < total:
            out[m:] += w * u_ext[: total - m]
    return out


def shape_command(
    command: SampledCommand, shaper: Shaper, *, extend: Literal["hold", "zero"] = "hold"
) -> SampledCommand:
    """Shaped copy of a sampled command (see :func:`shape_samples`).

    Parameters
    ----------
    command : SampledCommand
        The reference command.
    shaper : Shaper
        The impulse sequence.
    extend : {"hold", "zero"}, optional
        How the command continues past its last sample.

    Returns
    -------
    SampledCommand
        Longer than ``command`` by the shaper's duration (rounded up) plus one sample.
    """
    return SampledCommand(
        shape_samples(command.values, command.dt, shaper, extend=extend), command.dt
    )


def shape_multi_input(
    command: SampledCommand,
    shaper: MultiInputShaper,
    *,
    extend: Literal["hold", "zero"] = "hold",
) -> dict[str, SampledCommand]:
    """Each input's command: the common reference shaped by that input's sequence.

    Parameters
    ----------
    command : SampledCommand
        The reference command (in the primary input's units).
    shaper : MultiInputShaper
        One sequence per input; its amplitudes convert the reference to each
        input's units.
    extend : {"hold", "zero"}, optional
        How the reference continues past its last sample.

    Returns
    -------
    dict of str to SampledCommand
        By input name, all of the same length (that of the longest sequence).
    """
    extra = math.ceil(shaper.duration / command.dt - 1e-9) + 1
    n = command.n_samples + extra
    out: dict[str, SampledCommand] = {}
    for name, seq in shaper.items():
        y = shape_samples(command.values, command.dt, seq, extend=extend)
        if y.size < n:
            fill = y[-1] if extend == "hold" else 0.0
            y = np.concatenate((y, np.full(n - y.size, fill)))
        out[name] = SampledCommand(y, command.dt)
    return out


# --------------------------------------------------------------------------- references


def _grid(t_final: float, dt: float) -> tuple[float, int]:
    """Return the checked sample period (s) and the number of samples covering ``t_final`` s."""
    step = check_positive(dt, "dt")
    tf = check_positive(t_final, "t_final")
    return step, max(1, math.ceil(tf / step - 1e-9))


def _nonnegative_time(value: float, name: str) -> float:
    """Return a time ``value`` (s) if it is finite and >= 0, else raise naming ``name``."""
    if not (math.isfinite(value) and value >= 0.0):
        raise ValueError(f"{name} must be finite and >= 0 s, got {value!r}")
    return value


def _cell_averages(
    antiderivative: Callable[[FloatArray], FloatArray], n: int, dt: float
) -> SampledCommand:
    """Sample a command as the cell averages of its ``antiderivative`` over ``n`` steps ``dt``."""
    edges = antiderivative(np.arange(n + 1, dtype=np.float64) * dt)
    return SampledCommand(np.asarray(np.diff(edges) / dt, dtype=float), dt)


def _ramps(t: FloatArray, t_ramp: float, t_coast: float) -> tuple[FloatArray, FloatArray]:
    """Time (s) spent by ``t`` in the rising and in the falling ramp of a trapezoid.

    The ramps last ``t_ramp`` each, the first from 0, the second from
    ``t_ramp + t_coast``; ``up - down`` is the trapezoid of unit slope.
    """
    return np.clip(t, 0.0, t_ramp), np.clip(t - t_ramp - t_coast, 0.0, t_ramp)


def step_command(
    t_final: float, dt: float, amplitude: float = 1.0, t_step: float = 0.0
) -> SampledCommand:
    """Step of ``amplitude`` at ``t_step`` s, sampled over ``[0, t_final)``.

    The reference of the paper's Fig. 1 (a step convolved with a ZV shaper).

    Parameters
    ----------
    t_final : float
        Length of the command in s, > 0.
    dt : float
        Sample period in s, > 0.
    amplitude : float, optional
        Step height (command units).
    t_step : float, optional
        Step time in s, >= 0 (an off-grid time gives a fractional sample).

    Returns
    -------
    SampledCommand
        Zero before ``t_step``, ``amplitude`` after it.
    """
    step, n = _grid(t_final, dt)
    t0 = _nonnegative_time(t_step, "t_step")
    a = float(amplitude)
    return _cell_averages(lambda t: a * np.maximum(t - t0, 0.0), n, step)


def pulse_command(
    t_final: float, dt: float, width: float, amplitude: float = 1.0, t_start: float = 0.0
) -> SampledCommand:
    """Rectangular pulse (e.g. a velocity command that moves and stops).

    Parameters
    ----------
    t_final : float
        Length of the command in s, > 0.
    dt : float
        Sample period in s, > 0.
    width : float
        Pulse width in s, > 0.
    amplitude : float, optional
        Pulse height (command units).
    t_start : float, optional
        Start time in s, >= 0.

    Returns
    -------
    SampledCommand
        ``amplitude`` over ``[t_start, t_start + width)``, zero elsewhere.
    """
    step, n = _grid(t_final, dt)
    w = check_positive(width, "width")
    t0 = _nonnegative_time(t_start, "t_start")
    a = float(amplitude)
    return _cell_averages(lambda t: a * np.clip(t - t0, 0.0, w), n, step)


def bang_coast_bang_command(
    t_final: float,
    dt: float,
    t_bang: float,
    t_coast: float,
    amplitude: float = 1.0,
    t_start: float = 0.0,
) -> SampledCommand:
    """Bang-coast-bang command: ``+amplitude`` for ``t_bang``, zero, then ``-amplitude``.

    The acceleration of a trapezoidal velocity profile (the paper's Fig. 7 drives
    the two-mass model with one).

    Parameters
    ----------
    t_final : float
        Length of the command in s, > 0.
    dt : float
        Sample period in s, > 0.
    t_bang : float
        Duration of each bang in s, > 0.
    t_coast : float
        Duration of the coast in s, >= 0.
    amplitude : float, optional
        Bang level (e.g. m/s^2).
    t_start : float, optional
        Start time in s, >= 0.

    Returns
    -------
    SampledCommand
        ``+amplitude`` over the first bang, ``-amplitude`` over the second, zero
        elsewhere.
    """
    step, n = _grid(t_final, dt)
    tb = check_positive(t_bang, "t_bang")
    tc = _nonnegative_time(t_coast, "t_coast")
    t0 = _nonnegative_time(t_start, "t_start")
    a = float(amplitude)

    def velocity(t: FloatArray) -> FloatArray:
        up, down = _ramps(t - t0, tb, tc)
        return np.asarray(a * (up - down), dtype=float)

    return _cell_averages(velocity, n, step)


@dataclass(frozen=True)
class TrapezoidalMove:
    """Time-optimal move of a given distance under velocity and acceleration limits.

    Attributes
    ----------
    distance : float
        Signed move distance (m, or rad for slewing).
    v_peak : float
        Signed peak velocity reached (units/s); below ``v_max`` for a short
        (triangular) move.
    a_max : float
        Acceleration limit (units/s^2), > 0.
    t_accel : float
        Duration of the acceleration (and of the deceleration) in s.
    t_coast : float
        Duration of the constant-velocity phase in s (0 for a triangle).
    """

    distance: float
    v_peak: float
    a_max: float
    t_accel: float
    t_coast: float

    @property
    def duration(self) -> float:
        """Total move time in s."""
        return 2.0 * self.t_accel + self.t_coast

    def _signed_acceleration(self) -> float:
        """Return the acceleration limit with the sign of the move (units/s^2)."""
        return (1.0 if self.distance >= 0.0 else -1.0) * self.a_max

    def acceleration(self, t: ArrayLike) -> FloatArray:
        """Acceleration at times ``t`` (s): the bang-coast-bang profile."""
        tt = np.asarray(t, dtype=float)
        a = self._signed_acceleration()
        t1, t2 = self.t_accel, self.t_accel + self.t_coast
        out = np.where(tt < 0.0, 0.0, np.where(tt < t1, a, np.where(tt < t2, 0.0, -a)))
        return np.asarray(np.where(tt >= self.duration, 0.0, out), dtype=float)

    def velocity(self, t: ArrayLike) -> FloatArray:
        """Velocity at times ``t`` (s): the trapezoid."""
        up, down = _ramps(np.asarray(t, dtype=float), self.t_accel, self.t_coast)
        return np.asarray(self._signed_acceleration() * (up - down), dtype=float)

    def position(self, t: ArrayLike) -> FloatArray:
        """Position at times ``t`` (s), from 0 to ``distance``."""
        tt = np.asarray(t, dtype=float)
        a = self._signed_acceleration()
        t1 = self.t_accel
        up, down = _ramps(tt, t1, self.t_coast)
        x_up = 0.5 * a * up**2 + a * t1 * np.maximum(tt - t1, 0.0)
        x_down = 0.5 * a * down**2 + a * t1 * np.maximum(tt - self.duration, 0.0)
        return np.asarray(x_up - x_down, dtype=float)

    def _sampled(
        self, antiderivative: Callable[[FloatArray], FloatArray], dt: float, t_final: float | None
    ) -> SampledCommand:
        """Cell averages over ``[0, t_final)`` (default the move time) of a derivative."""
        step, n = _grid(self.duration if t_final is None else t_final, dt)
        return _cell_averages(antiderivative, n, step)

    def velocity_command(self, dt: float, t_final: float | None = None) -> SampledCommand:
        """Velocity sampled as cell averages over ``[0, t_final)`` (default the move time).

        A zero-order-hold drive integrating it travels exactly ``distance``
        once ``t_final`` covers the move.
        """
        return self._sampled(self.position, dt, t_final)

    def acceleration_command(self, dt: float, t_final: float | None = None) -> SampledCommand:
        """Acceleration sampled as cell averages over ``[0, t_final)``."""
        return self._sampled(self.velocity, dt, t_final)


def trapezoidal_move(distance: float, v_max: float, a_max: float) -> TrapezoidalMove:
    r"""Trapezoidal velocity profile for a move of ``distance`` under ``v_max`` and ``a_max``.

    .. math::

        t_a = \frac{v_{max}}{a_{max}},\quad t_c = \frac{|d|}{v_{max}} - t_a
        \quad\text{if } |d| \ge \frac{v_{max}^2}{a_{max}};\qquad
        t_a = \sqrt{\frac{|d|}{a_{max}}},\quad t_c = 0 \quad\text{otherwise.}

    Parameters
    ----------
    distance : float
        Signed distance (m, or rad), finite.
    v_max : float
        Velocity limit (units/s), > 0.
    a_max : float
        Acceleration limit (units/s^2), > 0.

    Returns
    -------
    TrapezoidalMove

    Examples
    --------
    >>> mv = trapezoidal_move(2.0, 1.0, 1.0)
    >>> mv.duration
    3.0
    """
    d = float(distance)
    if not math.isfinite(d):
        raise ValueError(f"distance must be finite, got {distance!r}")
    v = check_positive(v_max, "v_max")
    a = check_positive(a_max, "a_max")
    if abs(d) >= v * v / a:
        ta, tc, vp = v / a, abs(d) / v - v / a, v
    else:
        ta = math.sqrt(abs(d) / a)
        tc, vp = 0.0, a * ta
    return TrapezoidalMove(d, math.copysign(vp, d) if d != 0.0 else 0.0, a, ta, tc)
