r"""Robust slew compensation of a base-travel move, designed on the jib's exact kinematics.

On the tower crane the base travels perpendicular to the jib, across it, and
the jib's slew is the only other input: MI-ZV (the paper's Sec. IV) slews the jib so
that the suspension point's tangential motion is a ZV-shaped move. That
cancels the tangential swing at the design frequency, but slewing also
accelerates the suspension point radially, by :math:`-r\dot\psi^2`, and the
radial swing it leaves (0.37 deg on the default crane) is not in the linear
modal model; nor is a ZV design robust to a frequency error. MI-ZVD
(Sec. V) gets both by shaping the base too. :func:`slew_compensation` keeps
the base unshaped and designs the slew alone, by least squares on the
suspension point's exact planar kinematics

.. math::

    S = B + r\,(\cos\psi, \sin\psi), \qquad
    \dot S = \dot B + r\dot\psi\,(-\sin\psi, \cos\psi),

with the jib along +x and the base along +y. The slew's velocity is the base
drive's motion convolved with an impulse sequence on a regular grid (so a
:class:`~baselines.policies.ShapedCommandPolicy` applies it like any shaper);
the residual swing a move leaves on a linear pendulum of frequency
:math:`\omega` is :math:`\omega/g\,\lvert\int \ddot S(t)\,e^{i\omega t}dt\rvert`
per axis (an angle, rad). The design minimizes, over frequencies spread across
``±band`` of the nominal one, the swing of the move's start and of its stop
*separately*, both axes, so the result holds for every move longer than the
sequence; the sequence sums to zero (the slew stops) and so does its first
moment (the jib comes back to its angle); the slew's speed and acceleration
stay within the given fractions of its drive's limits. The payload's own
dynamics are those of the linear pendulum, so the figures are checked on the
nonlinear pymunk model in ``tests/baselines/test_slew.py``.

Why it can work with the base unshaped: the slew must carry the
suspension point back against the base's start (its tangential motion
cancels the base's swing), but the radial excitation depends on
:math:`\psi^2` and :math:`\dot\psi^2`, so a jib that swings out and back
around its angle, rather than holding MI-ZV's 8 deg offset through the move,
excites far less of it. The solution is a local minimum of a smooth problem
(Levenberg-Marquardt from a zero start, run to tolerances of 1e-12 because
the cost has a flat valley along which an earlier stop lands wherever
rounding steers it; 1.4-1.8 s on one core, in real arithmetic and with
single-threaded BLAS, whatever else the machine runs); it cancels what the
kinematics allow within the slew's limits, not the swing exactly. Measured
on the default tower crane (realistic drives, seeds 0..2, nominal and ±10/20 %
frequency error, ``python -m agents.compare``): mean
residual swing 0.186 deg (MI-ZV 0.681 deg, MI-ZVD 0.200 deg with the base
shaped), move time 8.54 s (MI-ZVD 7.50 s).
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import null_space
from scipy.optimize import least_squares
from threadpoolctl import threadpool_limits

from baselines._validation import check_positive
from baselines.shapers import Shaper

__all__ = ["SlewDesign", "slew_compensation"]

GRAVITY = 9.81
"""Gravitational acceleration of the design model (m/s^2), as in ``crane_envs``."""


class SlewDesign:
    """A designed slew sequence and its predicted residual swing.

    Attributes
    ----------
    shaper : Shaper
        Slew impulses in rad/m (slew rad/s per m/s of base travel) at their
        times (s): the route ``slew <- base`` of a shaped-command policy.
    frequencies : ndarray
        The design frequencies (rad/s).
    start_swing, stop_swing : ndarray
        Predicted residual swing (rad) of the move's start and stop at each
        design frequency (both axes, root sum of squares).
    peak_rate, peak_acceleration : float
        The slew's largest speed (rad/s) and acceleration (rad/s^2) for a
        full-speed move.
    """

    def __init__(
        self,
        shaper: Shaper,
        frequencies: NDArray[np.float64],
        start_swing: NDArray[np.float64],
        stop_swing: NDArray[np.float64],
        peak_rate: float,
        peak_acceleration: float,
    ) -> None:
        for array in (frequencies, start_swing, stop_swing):
            array.setflags(write=False)  # designs are cached and shared
        self.shaper = shaper
        self.frequencies = frequencies
        self.start_swing = start_swing
        self.stop_swing = stop_swing
        self.peak_rate = peak_rate
        self.peak_acceleration = peak_acceleration

    def __repr__(self) -> str:
        """Size, duration, worst predicted swing and peak rate of the design."""
        worst = math.degrees(float(max(self.start_swing.max(), self.stop_swing.max())))
        return (
            f"SlewDesign({self.shaper.amplitudes.size} impulses over "
            f"{self.shaper.duration:.3g} s, worst predicted swing {worst:.3g} deg, "
            f"peak rate {self.peak_rate:.3g} rad/s)"
        )


def _positive_or_inf(value: float, name: str) -> float:
    """Return ``value`` as a float if it is > 0 (``inf`` allowed)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isinf(value):
        if value > 0:
            return math.inf
    return check_positive(value, name)


def _within(
    value: float, name: str, lo: float, hi: float, *, low_open: bool = True, high_open: bool = False
) -> float:
    """Return ``value`` as a float if it lies between ``lo`` and ``hi`` (ends as flagged)."""
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if ok:
        above = lo < value if low_open else lo <= value
        ok = above and (value < hi if high_open else value <= hi)
    if not ok:
        left, right = "(" if low_open else "[", ")" if high_open else "]"
        raise ValueError(f"{name} must lie in {left}{lo:g}, {hi:g}{right}, got {value!r}")
    return float(value)


def _ramp_velocity(
    t: NDArray[np.float64], speed: float, acceleration: float
) -> NDArray[np.float64]:
    """Velocity of a drive starting at t = 0 toward ``speed`` at ``acceleration`` (inf: a step)."""
    if math.isinf(acceleration):
        return np.where(t >= 0.0, speed, 0.0)
    return np.clip(t * acceleration, 0.0, speed)


@functools.lru_cache(maxsize=32)
def slew_compensation(
    frequency: float,
    trolley_radius: float,
    base_speed: float,
    base_acceleration: float,
    slew_max_speed: float,
    slew_max_acceleration: float,
    *,
    band: float = 0.2,
    periods: float = 1.5,
    control_dt: float = 0.02,
    grid_steps: int = 4,
    n_frequencies: int = 9,
    regularization: float = 1e-4,
    limit_fraction: float = 0.9,
    gravity: float = GRAVITY,
    lag: float | None = None,
) -> SlewDesign:
    r"""Design the slew sequence that compensates an unshaped base move (see the module docstring).

    Parameters
    ----------
    frequency : float
        Nominal swing frequency (rad/s), :math:`\sqrt{g/l}`.
    trolley_radius : float
        Radius of the suspension point from the mast (m).
    base_speed : float
        Speed of the base's move (m/s); the design scales with it
        (centripetal effects grow with its square), so pass the top speed.
    base_acceleration : float
        The base drive's acceleration limit (m/s^2; ``inf`` for an ideal drive).
    slew_max_speed, slew_max_acceleration : float
        The slew drive's limits (rad/s, rad/s^2; ``inf`` allowed).
    band : float
        Relative frequency band, in (0, 0.9): frequencies from
        ``(1 - band)`` to ``(1 + band)`` times ``frequency``.
    periods : float
        Length of the sequence in nominal periods, in (0, 10].
    control_dt : float
        Control step (s): the sequence's grid is ``grid_steps`` of them.
    grid_steps : int
        Impulse spacing in control steps, >= 1.
    n_frequencies : int
        Design frequencies across the band, >= 2.
    regularization : float
        Weight of the amplitudes' norm (m: the residuals are angles, the
        amplitudes rad/m), >= 0: smaller cancels more and slews harder.
    limit_fraction : float
        Fraction of the slew's speed and acceleration limits the design may
        use, in (0, 1].
    gravity : float
        m/s^2.
    lag : float, optional
        Delay (s) of the slew's motion behind its command in the design
        model, in [0, 10 * control_dt]. Default: half a control step for a
        rate-limited slew (at the design's acceleration the drive spends
        most of each step ramping to the step's command, so its motion lags
        the command by about half a step), 0 for an ideal one.

    Returns
    -------
    SlewDesign

    Raises
    ------
    ValueError
        For an argument outside its range (the message names it).
    """
    frequency = check_positive(frequency, "frequency")
    r = check_positive(trolley_radius, "trolley_radius")
    v = check_positive(base_speed, "base_speed")
    ab = _positive_or_inf(base_acceleration, "base_acceleration")
    smax = _positive_or_inf(slew_max_speed, "slew_max_speed")
    amax = _positive_or_inf(slew_max_acceleration, "slew_max_acceleration")
    dt = check_positive(control_dt, "control_dt")
    g = check_positive(gravity, "gravity")
    band = _within(band, "band", 0.0, 0.9, high_open=True)
    periods = _within(periods, "periods", 0.0, 10.0)
    limit_fraction = _within(limit_fraction, "limit_fraction", 0.0, 1.0)
    regularization = _within(regularization, "regularization", 0.0, 1e6, low_open=False)
    if lag is None:
        lag = 0.0 if math.isinf(amax) else 0.5 * dt
    lag = _within(lag, "lag", 0.0, 10.0 * dt, low_open=False)
    for name, value, lo in (("grid_steps", grid_steps, 1), ("n_frequencies", n_frequencies, 2)):
        if isinstance(value, bool) or not isinstance(value, int) or value < lo:
            raise ValueError(f"{name} must be an int >= {lo}, got {value!r}")

    period = 2.0 * math.pi / frequency
    step = grid_steps * dt
    m = int(periods * period / step) + 1  # impulses at 0, step, ..., (m-1) step
    ramp = 0.0 if math.isinf(ab) else v / ab
    length = (m - 1) * step + ramp + 0.5  # the start's transient is over by then
    t = np.arange(0.0, 2.0 * length + 0.5, dt)
    stop = t >= length
    vb = _ramp_velocity(t, v, ab) - _ramp_velocity(t - length, v, ab)
    vb_lag = _ramp_velocity(t - lag, v, ab) - _ramp_velocity(t - length - lag, v, ab)
    # psi_dot = C a: each impulse starts a copy of the base's velocity, shifted
    cols = np.zeros((t.size, m))
    for k in range(m):
        s = k * grid_steps
        cols[s:, k] = vb_lag[: t.size - s]
    cum = np.cumsum(cols, axis=0) * dt  # psi = P a
    # a = N z: the slew stops (sum 0) and returns to its angle (first moment 0)
    times = np.arange(m) * step
    basis = null_space(np.vstack([np.ones(m), times]))
    cn, pn = cols @ basis, cum @ basis

    w = frequency * np.linspace(1.0 - band, 1.0 + band, n_frequencies)
    e = np.exp(1j * np.outer(w, t)) * (w / g)[:, None]  # swing per unit of S_ddot dt
    # Each part's operator on S_dot: the backward difference (times dt), then
    # the part's e; column j of e @ D is e[:, j] - e[:, j + 1] (the last e[:, -1]).
    a_start, a_stop = e * ~stop, e * stop
    for op in (a_start, a_stop):
        op[:, :-1] -= op[:, 1:].copy()
    # One real operator for both parts of the move, real and imaginary rows
    # apart (start re, start im, stop re, stop im): real products only, no
    # complex-by-real ones.
    nf = w.size
    ops = np.vstack((a_start.real, a_start.imag, a_stop.real, a_stop.imag))
    rate_cap, acc_cap = limit_fraction * smax, limit_fraction * amax

    def by_part(fx: NDArray[np.float64], fy: NDArray[np.float64]) -> list[NDArray[np.float64]]:
        """Rows of ``ops @ S_x``, ``ops @ S_y``: start (x re, x im, y re, y im), then stop."""
        start = [fx[:nf], fx[nf : 2 * nf], fy[:nf], fy[nf : 2 * nf]]
        stop = [fx[2 * nf : 3 * nf], fx[3 * nf :], fy[2 * nf : 3 * nf], fy[3 * nf :]]
        return start + stop

    def kinematics(z: NDArray[np.float64]) -> tuple[NDArray[np.float64], ...]:
        rate = cn @ z
        psi = pn @ z
        sx = -r * np.sin(psi) * rate
        sy = vb + r * np.cos(psi) * rate
        return rate, psi, sx, sy

    def residuals(z: NDArray[np.float64]) -> NDArray[np.float64]:
        rate, _, sx, sy = kinematics(z)
        parts = by_part(ops @ sx, ops @ sy)
        parts.append(regularization * (basis @ z))
        parts.append(30.0 * np.maximum(np.abs(rate) - rate_cap, 0.0))
        acc = np.diff(rate) / dt
        parts.append(3.0 * np.maximum(np.abs(acc) - acc_cap, 0.0))
        return np.concatenate(parts)

    def jacobian(z: NDArray[np.float64]) -> NDArray[np.float64]:
        rate, psi, _, _ = kinematics(z)
        s, c = np.sin(psi)[:, None], np.cos(psi)[:, None]
        dsx = -r * (c * rate[:, None] * pn + s * cn)
        dsy = r * (-s * rate[:, None] * pn + c * cn)
        rows = by_part(ops @ dsx, ops @ dsy)
        rows.append(regularization * basis)
        over = (np.abs(rate) > rate_cap)[:, None]
        rows.append(30.0 * over * np.sign(rate)[:, None] * cn)
        acc = np.diff(rate) / dt
        dacc = np.diff(cn, axis=0) / dt
        rows.append(3.0 * (np.abs(acc) > acc_cap)[:, None] * np.sign(acc)[:, None] * dacc)
        return np.vstack(rows)

    # Small dense products, hundreds of them: BLAS threads cost more than they
    # give, and on a busy machine they spin against the other processes.
    with threadpool_limits(limits=1, user_api="blas"):
        # Tolerances far below scipy's defaults (1e-8): the cost has a flat
        # valley, along which the default stop lands where rounding steers it
        # (two orders of the same arithmetic gave designs 50 % apart); run to
        # 1e-12 the rate-limited design is the same to 1e-11 either way. With
        # an ideal slew drive the rate limit is reached, its penalty is not
        # smooth, and the two agree to about 3 %.
        sol = least_squares(
            residuals,
            np.zeros(basis.shape[1]),
            jac=jacobian,
            method="lm",
            ftol=1e-12,
            xtol=1e-12,
            gtol=1e-12,
        )
    amps = basis @ sol.x
    rate, _, sx, sy = kinematics(sol.x)

    def swing(op: NDArray[Any]) -> NDArray[np.float64]:
        return np.hypot(np.abs(op @ sx), np.abs(op @ sy))

    keep = np.abs(amps) > 1e-12 * max(1.0, float(np.abs(amps).max()))
    keep[0] = True
    shaper = Shaper(amps[keep], times[keep])
    return SlewDesign(
        shaper,
        w,
        swing(a_start),
        swing(a_stop),
        float(np.abs(rate).max()),
        float(np.abs(np.diff(rate)).max() / dt),
    )
