r"""Independent reference ODE models of the planar crane (scipy ``solve_ivp``).

This module is written independently of the pymunk models in
:mod:`crane_envs.physics` and is used to validate them: every equation below
is derived here from first principles (Newton for the single pendulum,
Lagrange for the double pendulum) and integrated with
:func:`scipy.integrate.solve_ivp` at tight tolerances. It imports only numpy,
scipy, the standard library and the argument checks of :mod:`crane_envs.checks`.

Conventions
-----------
SI units, ``y`` up, gravity :math:`g` (default 9.81 m/s^2) along :math:`-y`.
The crane moves in the vertical :math:`x`-:math:`y` plane. The suspension
point (trolley) sits at horizontal position :math:`s(t)` on a horizontal rail
at height :math:`y_s`; its horizontal acceleration :math:`a_s(t) = \ddot s` is
prescribed. Angles are measured from the downward vertical, positive when the
payload lies at :math:`+x` of its suspension point:

.. math::

    x_p = s + l \sin\theta, \qquad y_p = y_s - l \cos\theta .

Inputs that are discontinuous in time (piecewise-constant accelerations,
hoist profiles with corners) are handled by integrating segment by segment
between the ``breakpoints``; inside a segment the inputs are read at times
clamped one unit in the last place inside the segment, so a step input is read
on the correct side of its jump.

Public API
----------
- :func:`simulate_pendulum` -> :class:`PendulumSolution`
- :func:`simulate_double_pendulum` -> :class:`DoublePendulumSolution`
- :func:`double_pendulum_linear_matrices` -> :class:`LinearizedDoublePendulum`
- closed forms: :func:`small_swing_frequency`, :func:`large_swing_period`,
  :func:`double_pendulum_frequencies`, :func:`pendulum_energy`,
  :func:`double_pendulum_energy`
- rotating mobile tower crane (3-D, ``z`` up; see that section):
  :func:`tower_suspension`, :func:`simulate_spherical_pendulum` ->
  :class:`SphericalPendulumSolution`
- wind: every ``simulate_*`` function takes ``wind`` (the air velocity, a
  callable such as :class:`SampledWind`, or a constant) and ``drag_per_mass``
  (:math:`\kappa = k_d/m` in 1/m, :math:`k_d = \tfrac12\rho C_d A` in kg/m):
  the quadratic drag :math:`\kappa|u|u` per unit payload mass, with
  :math:`u` the air velocity minus the payload's absolute velocity. Without
  drag (the default) the calm equations are integrated exactly as before.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypedDict

import numpy as np
import numpy.typing as npt
from scipy.integrate import solve_ivp
from scipy.special import ellipk

from crane_envs.checks import (
    check_finite,
    check_output_times,
    check_positive,
    check_time_span,
    check_zeta,
)

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = [
    "DoublePendulumSolution",
    "IntegrationArgs",
    "LengthProfile",
    "LinearizedDoublePendulum",
    "MotionProfile",
    "PendulumSolution",
    "SampledWind",
    "ScalarProfile",
    "SphericalPendulumSolution",
    "SuspensionProfile",
    "WindProfile",
    "double_pendulum_energy",
    "double_pendulum_frequencies",
    "double_pendulum_linear_matrices",
    "large_swing_period",
    "pendulum_energy",
    "simulate_double_pendulum",
    "simulate_pendulum",
    "simulate_spherical_pendulum",
    "small_swing_frequency",
    "tower_suspension",
]

#: Standard gravity used as the default everywhere (m/s^2).
G_DEFAULT = 9.81

#: A scalar input profile ``t -> value`` (here: trolley acceleration, m/s^2).
ScalarProfile = Callable[[float], float]

#: A cable-length profile ``t -> (l, l_dot, l_ddot)`` in (m, m/s, m/s^2).
LengthProfile = Callable[[float], tuple[float, float, float]]

#: A prescribed coordinate ``t -> (q, q_dot, q_ddot)``: (m, m/s, m/s^2) for a
#: position, radius or length, (rad, rad/s, rad/s^2) for an angle.
MotionProfile = Callable[[float], tuple[float, float, float]]

_METHOD = "DOP853"


# --------------------------------------------------------------------------- #
# Inputs (the argument checks are those of crane_envs.checks)
# --------------------------------------------------------------------------- #
def _breakpoints(breakpoints: Sequence[float], t0: float, t1: float) -> np.ndarray:
    """Return the segment edges ``[t0, b..., t1]`` (sorted, unique, inside the span)."""
    b = np.asarray(breakpoints, dtype=float).ravel()
    if not np.all(np.isfinite(b)):
        raise ValueError("breakpoints must be finite times (s)")
    inner = np.unique(b[(b > t0) & (b < t1)])
    return np.concatenate(([t0], inner, [t1]))


def _acceleration_profile(
    suspension_acceleration: ScalarProfile | float | None,
) -> ScalarProfile:
    """Normalize the trolley acceleration input to a callable ``t -> a_s``."""
    if suspension_acceleration is None:
        return lambda t: 0.0
    if callable(suspension_acceleration):
        return suspension_acceleration
    a = check_finite(suspension_acceleration, "suspension_acceleration")
    return lambda t: a


def _motion_profile(
    name: str, profile: MotionProfile | float, *, positive: bool = False
) -> MotionProfile:
    """Normalize a coordinate to a checked callable ``t -> (q, q_dot, q_ddot)``.

    A number is a constant coordinate (finite; ``> 0`` with ``positive``). A
    callable is wrapped so that every value it returns is checked. The cable
    length (``positive``: it must stay > 0) and the tower's coordinates.
    """
    if callable(profile):
        func = profile

        def checked(t: float) -> tuple[float, float, float]:
            try:
                q, q_dot, q_ddot = (float(v) for v in func(t))
            except (TypeError, ValueError) as exc:
                raise ValueError(
                    f"{name} callable must return (q, q_dot, q_ddot) as three numbers"
                ) from exc
            if not (math.isfinite(q) and math.isfinite(q_dot) and math.isfinite(q_ddot)):
                raise ValueError(f"{name} profile is not finite at t = {t!r} s")
            if positive and q <= 0.0:
                raise ValueError(f"{name} must stay positive, got {q!r} at t = {t!r} s")
            return q, q_dot, q_ddot

        return checked
    if isinstance(profile, bool):  # a bool is not a coordinate
        raise ValueError(f"{name} must be a number or a callable, got {profile!r}")
    q0 = check_positive(profile, name) if positive else check_finite(profile, name)
    return lambda t: (q0, 0.0, 0.0)


# --------------------------------------------------------------------------- #
# Segment-by-segment integration
# --------------------------------------------------------------------------- #
def _clamp(t: float, lo: float, hi: float) -> float:
    """Clamp ``t`` to the open segment ``(lo, hi)``, one ulp inside each edge."""
    lo_in = math.nextafter(lo, math.inf)
    hi_in = math.nextafter(hi, -math.inf)
    return min(max(t, lo_in), hi_in)


@dataclass(frozen=True, eq=False)
class _Trajectory:
    t: np.ndarray  # (N,)
    y: np.ndarray  # (n, N)
    seg_lo: np.ndarray  # (N,) left edge of the segment each output belongs to
    seg_hi: np.ndarray  # (N,) right edge

    def input_times(self) -> list[float]:
        """Each output time clamped inside its segment: where the inputs are read there (s)."""
        return [
            _clamp(float(t), float(lo), float(hi))
            for t, lo, hi in zip(self.t, self.seg_lo, self.seg_hi, strict=True)
        ]


def _integrate(
    rhs: Callable[[float, np.ndarray, float, float], np.ndarray],
    y0: np.ndarray,
    edges: np.ndarray,
    t_eval: np.ndarray | None,
    rtol: float,
    atol: float,
) -> _Trajectory:
    """Integrate ``y' = rhs(t, y, lo, hi)`` over each segment ``[lo, hi]`` of ``edges``.

    The state is carried continuously across the edges. With ``t_eval`` the
    output is exactly ``t_eval`` (a time on an edge is reported once, from the
    earlier segment); without it, the solver's own steps are reported.
    """
    ts: list[np.ndarray] = []
    ys: list[np.ndarray] = []
    los: list[np.ndarray] = []
    his: list[np.ndarray] = []
    y = np.array(y0, dtype=float)
    n_seg = len(edges) - 1
    taken = 0  # number of t_eval points already reported
    for k in range(n_seg):
        lo, hi = float(edges[k]), float(edges[k + 1])
        if t_eval is not None:
            stop = int(np.searchsorted(t_eval, hi, side="right"))
            wanted = t_eval[taken:stop]
            taken = stop
            # Always evaluate at the segment end to carry the state over.
            extra = wanted.size == 0 or wanted[-1] < hi
            seg_eval = np.concatenate((wanted, [hi])) if extra else wanted
        else:
            seg_eval = None
        sol = solve_ivp(
            rhs,
            (lo, hi),
            y,
            method=_METHOD,
            t_eval=seg_eval,
            args=(lo, hi),
            rtol=rtol,
            atol=atol,
        )
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp failed on segment [{lo}, {hi}] s: {sol.message}")
        y = sol.y[:, -1].copy()
        if t_eval is not None:
            n_out = wanted.size
            t_out, y_out = sol.t[:n_out], sol.y[:, :n_out]
        elif k == 0:
            t_out, y_out = sol.t, sol.y
        else:  # the first point repeats the previous segment's last
            t_out, y_out = sol.t[1:], sol.y[:, 1:]
        ts.append(t_out)
        ys.append(y_out)
        los.append(np.full(t_out.shape, lo))
        his.append(np.full(t_out.shape, hi))
    return _Trajectory(
        t=np.concatenate(ts),
        y=np.concatenate(ys, axis=1),
        seg_lo=np.concatenate(los),
        seg_hi=np.concatenate(his),
    )


class IntegrationArgs(TypedDict, total=False):
    """The keywords every ``simulate_*`` function takes to control its integration."""

    breakpoints: Sequence[float]
    """Times (s) where an input is discontinuous: the integration restarts there."""
    t_eval: npt.ArrayLike | None
    """Output times (s), strictly increasing, inside the span; None: the solver's own steps."""
    rtol: float
    """Relative tolerance of :func:`scipy.integrate.solve_ivp` (DOP853); default 1e-10."""
    atol: float
    """Absolute tolerance; default 1e-12."""


@dataclass(frozen=True, eq=False)
class _Integration:
    """The checked integration of a span: segment edges, output times, tolerances."""

    edges: np.ndarray
    t_eval: np.ndarray | None
    rtol: float
    atol: float

    def check_on_edges(self, profile: Callable[[float], object]) -> None:
        """Read ``profile`` at both ends of every segment, so that it raises before integrating.

        A length reaching zero is a singularity the solver could only fail on.
        """
        for lo, hi in itertools.pairwise(self.edges):
            profile(_clamp(float(lo), float(lo), float(hi)))
            profile(_clamp(float(hi), float(lo), float(hi)))

    def solve(
        self, rhs: Callable[[float, np.ndarray, float, float], np.ndarray], y0: np.ndarray
    ) -> _Trajectory:
        """Integrate ``y' = rhs(t, y, lo, hi)`` from ``y0`` (see :func:`_integrate`)."""
        return _integrate(rhs, y0, self.edges, self.t_eval, self.rtol, self.atol)


def _integration(
    t0: float,
    t1: float,
    *,
    breakpoints: Sequence[float] = (),
    t_eval: npt.ArrayLike | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-12,
) -> _Integration:
    """Check the integration keywords (:class:`IntegrationArgs`) for the span ``[t0, t1]`` (s)."""
    return _Integration(
        _breakpoints(breakpoints, t0, t1), check_output_times(t_eval, t0, t1), rtol, atol
    )


def _frozen(a: np.ndarray) -> np.ndarray:
    """Return a read-only contiguous float copy of ``a``."""
    out = np.array(a, dtype=float)
    out.setflags(write=False)
    return out


def _link_end(length: str, angle: str, axis: str, doc: str) -> property:
    r"""Return a property: a link's end relative to its pivot along ``axis`` (m).

    ``x`` is :math:`l\sin\theta`, ``y`` is :math:`-l\cos\theta`, with
    :math:`l` and :math:`\theta` the solution's fields named ``length`` and
    ``angle``.
    """

    def end(self: Any) -> np.ndarray:
        ell, theta = getattr(self, length), getattr(self, angle)
        return ell * np.sin(theta) if axis == "x" else -ell * np.cos(theta)

    return property(end, doc=doc)


# --------------------------------------------------------------------------- #
# Wind drag on the payload
# --------------------------------------------------------------------------- #
#: Air velocity ``t -> w`` (m/s): a number (the along-rail x component) for the
#: planar models, a pair ``(w_x, w_y)`` (horizontal) for the tower crane.
WindProfile = Callable[[float], npt.ArrayLike]


@dataclass(frozen=True, eq=False)
class SampledWind:
    r"""A wind velocity series sampled at a fixed step, interpolated linearly (``t -> w``).

    The samples :math:`w_k` are taken at :math:`t_k = t_0 + k\,\Delta t`,
    :math:`k = 0 \dots m-1`; in between the velocity is interpolated linearly,
    before :math:`t_0` and after :math:`t_{m-1}` it is held:

    .. math::

        w(t) = w_k + (w_{k+1} - w_k)\,\frac{t - t_k}{\Delta t},
        \qquad t_k \le t < t_{k+1} .

    This is how the envs' wind series (``env.unwrapped.wind_series``, sampled
    at the control step) is meant to be read. Given as ``wind`` to a
    ``simulate_*`` function with drag, its sample times inside the span are
    added to the ``breakpoints`` (the wind has a corner at each of them).

    Parameters
    ----------
    samples : array_like
        Air velocity samples (m/s): shape (m,) for the planar models (the
        along-rail x component), (m, 2) for the tower crane
        (:math:`w_x, w_y`); finite, ``m >= 1``.
    dt : float
        Sampling step :math:`\Delta t` (s, > 0).
    t0 : float, optional
        Time of the first sample (s, default 0).

    Examples
    --------
    >>> wind = SampledWind([0.0, 2.0, 2.0], dt=0.5)
    >>> float(wind(0.25)), float(wind(0.75)), float(wind(9.0))
    (1.0, 2.0, 2.0)
    """

    samples: np.ndarray
    dt: float
    t0: float = 0.0

    def __post_init__(self) -> None:
        """Check and freeze the samples; check ``dt`` and ``t0``."""
        try:
            w = np.array(self.samples, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError("samples must be an array of finite numbers (m/s)") from exc
        if w.ndim not in (1, 2) or w.shape[0] < 1 or (w.ndim == 2 and w.shape[1] != 2):
            raise ValueError(f"samples must have shape (m,) or (m, 2), got {w.shape}")
        if not np.all(np.isfinite(w)):
            raise ValueError("samples must be finite (m/s)")
        w.setflags(write=False)
        object.__setattr__(self, "samples", w)
        object.__setattr__(self, "dt", check_positive(self.dt, "dt"))
        object.__setattr__(self, "t0", check_finite(self.t0, "t0"))

    @property
    def times(self) -> np.ndarray:
        """Sample times :math:`t_k` (s), shape (m,)."""
        return self.t0 + self.dt * np.arange(self.samples.shape[0])

    def __call__(self, t: float) -> np.ndarray:
        """Return the air velocity at ``t`` (s): shape () or (2,) like one sample (m/s)."""
        w = self.samples
        u = (t - self.t0) / self.dt
        if not u > 0.0:
            return w[0].copy() if w.ndim == 2 else np.asarray(w[0])
        k = int(u)
        if k >= w.shape[0] - 1:
            return w[-1].copy() if w.ndim == 2 else np.asarray(w[-1])
        return np.asarray(w[k] + (u - k) * (w[k + 1] - w[k]))


def _check_drag(drag_per_mass: float) -> float:
    """Return the drag factor per payload mass (1/m) if finite and >= 0."""
    kappa = check_finite(drag_per_mass, "drag_per_mass")
    if kappa < 0.0:
        raise ValueError(f"drag_per_mass must be >= 0 (1/m), got {drag_per_mass!r}")
    return kappa


def _wind_profile(
    wind: WindProfile | npt.ArrayLike | None, shape: tuple[int, ...]
) -> Callable[[float], np.ndarray]:
    """Normalize ``wind`` to a checked callable ``t -> w`` returning an array of ``shape``.

    ``None`` is still air; a callable is checked on every call; anything else
    is a constant velocity (m/s) of that shape.
    """
    what = "a number (m/s)" if shape == () else "a pair (w_x, w_y) (m/s)"
    if wind is None:
        zero = np.zeros(shape)
        return lambda t: zero
    if callable(wind):
        func = wind

        def checked(t: float) -> np.ndarray:
            try:
                w = np.asarray(func(t), dtype=float)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"wind callable must return {what}") from exc
            if w.shape != shape:
                raise ValueError(f"wind callable must return {what}, got shape {w.shape}")
            if not np.all(np.isfinite(w)):
                raise ValueError(f"wind is not finite at t = {t!r} s")
            return w

        return checked
    try:
        w0 = np.array(wind, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"wind must be None, a callable or {what}, got {wind!r}") from exc
    if w0.shape != shape or not np.all(np.isfinite(w0)):
        raise ValueError(f"wind must be None, a callable or {what}, got {wind!r}")
    return lambda t: w0


def _with_wind_knots(
    integration: IntegrationArgs, wind: object, t0: float, t1: float
) -> IntegrationArgs:
    """Add the sample times of a :class:`SampledWind` inside ``(t0, t1)`` to the breakpoints."""
    if not isinstance(wind, SampledWind):
        return integration
    knots = wind.times
    knots = knots[(knots > t0) & (knots < t1)]
    out = integration.copy()
    out["breakpoints"] = [*integration.get("breakpoints", ()), *knots.tolist()]
    return out


def _drag(kappa: float, ux: float, uy: float, uz: float = 0.0) -> tuple[float, float, float]:
    r"""Return the drag per unit mass :math:`\kappa\,|u|\,u` (m/s^2) for the air-relative ``u``."""
    s = kappa * math.hypot(ux, uy, uz)
    return s * ux, s * uy, s * uz


# --------------------------------------------------------------------------- #
# Single pendulum with hoisting
# --------------------------------------------------------------------------- #
@dataclass(frozen=True, eq=False)
class PendulumSolution:
    """Trajectory of the driven, hoisted single pendulum.

    Attributes
    ----------
    t : numpy.ndarray
        Times (s), shape (N,).
    theta : numpy.ndarray
        Cable angle from the downward vertical (rad), positive when the payload
        is at +x of the suspension point.
    theta_dot : numpy.ndarray
        Angular rate (rad/s).
    cable_length : numpy.ndarray
        Cable length :math:`l(t)` (m).
    cable_tension_per_mass : numpy.ndarray
        Cable tension divided by payload mass, :math:`T/m` (N/kg = m/s^2),
        from the radial balance of the exact equations.
    """

    t: np.ndarray
    theta: np.ndarray
    theta_dot: np.ndarray
    cable_length: np.ndarray
    cable_tension_per_mass: np.ndarray

    x_rel = _link_end("cable_length", "theta", "x", "Payload x from the suspension point (m).")
    y_rel = _link_end("cable_length", "theta", "y", "Payload y from the suspension point (m).")


def simulate_pendulum(
    t_span: Sequence[float],
    theta0: float,
    theta_dot0: float,
    *,
    cable_length: LengthProfile | float,
    suspension_acceleration: ScalarProfile | float | None = None,
    damping_ratio: float = 0.0,
    g: float = G_DEFAULT,
    wind: WindProfile | float | None = None,
    drag_per_mass: float = 0.0,
    suspension_velocity0: float = 0.0,
    **integration: Unpack[IntegrationArgs],
) -> PendulumSolution:
    r"""Integrate the exact planar pendulum with a moving trolley and a hoist.

    A point-mass payload :math:`m` hangs on a massless inextensible cable of
    length :math:`l(t)` from a suspension point accelerating horizontally at
    :math:`a_s(t)`. With the radial unit vector
    :math:`e_r = (\sin\theta, -\cos\theta)` (suspension point to payload) and
    :math:`e_\theta = (\cos\theta, \sin\theta)`, the payload acceleration is

    .. math::

        \ddot{\mathbf r}_p = a_s\,e_x
            + (\ddot l - l\dot\theta^2)\,e_r
            + (l\ddot\theta + 2\dot l\dot\theta)\,e_\theta .

    The forces per unit mass are gravity :math:`-g\,e_y`, the cable
    :math:`-(T/m)\,e_r` and the damping :math:`-c\,\mathbf v_{rel}` with
    :math:`\mathbf v_{rel} = \dot l\,e_r + l\dot\theta\,e_\theta` and
    :math:`c = 2\zeta\sqrt{g/l(t)}`. Projecting Newton's law on
    :math:`e_\theta` gives the equation of motion

    .. math::

        l\ddot\theta + 2\dot l\dot\theta + c\,l\dot\theta
            + g\sin\theta + a_s\cos\theta = 0 ,

    (Coriolis term :math:`2\dot l\dot\theta`, input term
    :math:`a_s\cos\theta`), whose linearization at constant :math:`l` is
    :math:`\ddot\theta + 2\zeta\omega\dot\theta + \omega^2\theta = -a_s/l`
    with :math:`\omega = \sqrt{g/l}`. Projecting on :math:`e_r` gives the
    tension

    .. math::

        \frac{T}{m} = g\cos\theta + l\dot\theta^2 - \ddot l
            - a_s\sin\theta - c\,\dot l .

    The last term is the radial part of the damping force, which the cable
    takes up; it vanishes at constant length.

    *Wind.* With ``drag_per_mass`` :math:`\kappa = k_d/m > 0` (1/m), where
    :math:`k_d = \tfrac12\rho C_d A` (kg/m), the air pulls the payload with
    the quadratic drag per unit mass

    .. math::

        \mathbf f = \kappa\,|\mathbf u|\,\mathbf u, \qquad
        \mathbf u = (w(t), 0) - \mathbf v_p, \qquad
        \mathbf v_p = (\dot s + \dot l\sin\theta + l\dot\theta\cos\theta,\;
                       -\dot l\cos\theta + l\dot\theta\sin\theta),

    with :math:`w(t)` the air velocity along the rail and :math:`\mathbf v_p`
    the payload's *absolute* velocity (both components), so
    :math:`|\mathbf u| = \sqrt{(w - v_{p,x})^2 + v_{p,y}^2}`. The trolley
    velocity :math:`\dot s = \dot s(t_0) + \int_{t_0}^t a_s\,dt` is
    integrated along with the swing, from ``suspension_velocity0``. Adding
    :math:`\mathbf f` to the forces, the two projections become

    .. math::

        l\ddot\theta + 2\dot l\dot\theta + c\,l\dot\theta
            + g\sin\theta + a_s\cos\theta = \mathbf f\cdot e_\theta
            = f_x\cos\theta + f_y\sin\theta, \qquad
        \frac{T}{m} = \dots + \mathbf f\cdot e_r
            = \dots + f_x\sin\theta - f_y\cos\theta .

    A constant wind :math:`w` holds the payload at rest relative to the
    still trolley at :math:`\tan\theta_s = \kappa w|w|/g`. Linearized about
    a swing with :math:`l|\dot\theta| \ll |w|` (constant :math:`l`, still
    trolley), :math:`f_x \approx \kappa(w|w| - 2|w|\,l\dot\theta)`: the
    drag adds the damping :math:`2\kappa|w|` (1/s) to :math:`2\zeta\omega`,

    .. math::

        \ddot\theta + (2\zeta\omega + 2\kappa|w|)\,\dot\theta + \omega^2\theta
            = \kappa w|w|/l .

    Without drag (``drag_per_mass = 0``, the default) ``wind`` and
    ``suspension_velocity0`` have no effect and the equations above are
    integrated exactly as without those arguments.

    Parameters
    ----------
    t_span : (float, float)
        Start and end time (s), ``t1 > t0``.
    theta0 : float
        Initial angle (rad).
    theta_dot0 : float
        Initial angular rate (rad/s).
    cable_length : float or callable
        Constant length (m, > 0), or ``t -> (l, l_dot, l_ddot)`` in
        (m, m/s, m/s^2); ``l`` must stay positive.
    suspension_acceleration : callable or float or None, optional
        Trolley acceleration ``t -> a_s`` (m/s^2); a number means a constant;
        ``None`` (default) keeps the trolley still.
    damping_ratio : float, optional
        Linear damping ratio :math:`\zeta \in [0, 1)` of the swing (default 0).
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).
    wind : callable or float or None, optional
        Air velocity along the rail :math:`w(t)` (m/s): a callable ``t -> w``
        (for instance a :class:`SampledWind` of the env's wind series), a
        constant, or ``None`` (default: still air).
    drag_per_mass : float, optional
        :math:`\kappa = k_d/m = \rho C_d A / (2m)` (1/m, >= 0, default 0):
        the drag force over payload mass per squared air-relative speed.
    suspension_velocity0 : float, optional
        Trolley velocity :math:`\dot s(t_0)` (m/s, default 0); with drag the
        trolley velocity is integrated from it.
    breakpoints : sequence of float, optional
        Times (s) where an input is discontinuous; the integration restarts
        there. Times outside the open span are ignored.
    t_eval : array_like, optional
        Output times (s), strictly increasing, inside ``t_span``. By default the
        solver's own steps are returned.
    rtol, atol : float, optional
        Tolerances passed to :func:`scipy.integrate.solve_ivp` (DOP853).

    Returns
    -------
    PendulumSolution
        Time, angle, rate, length and tension per mass.

    Raises
    ------
    ValueError
        If an argument is invalid (non-positive ``cable_length`` or ``g``,
        ``damping_ratio`` outside [0, 1), non-finite ``theta0`` /
        ``theta_dot0`` / ``suspension_velocity0``, negative ``drag_per_mass``,
        a ``wind`` that is not a number or does not return one, bad
        ``t_span`` / ``t_eval`` / ``breakpoints``), or if a length profile
        becomes non-positive.

    Examples
    --------
    >>> sol = simulate_pendulum((0.0, 1.0), 0.1, 0.0, cable_length=1.0)
    >>> bool(abs(sol.theta[0] - 0.1) < 1e-15)
    True
    """
    t0, t1 = check_time_span(t_span)
    th0 = check_finite(theta0, "theta0")
    thd0 = check_finite(theta_dot0, "theta_dot0")
    length = _motion_profile("cable_length", cable_length, positive=True)
    accel = _acceleration_profile(suspension_acceleration)
    zeta = check_zeta(damping_ratio, "damping_ratio")
    g = check_positive(g, "g")
    kappa = _check_drag(drag_per_mass)
    air = _wind_profile(wind, ())
    vs0 = check_finite(suspension_velocity0, "suspension_velocity0")
    if kappa > 0.0:
        return _windy_pendulum(
            (t0, t1),
            (th0, thd0, vs0),
            length,
            accel,
            air,
            zeta,
            g,
            kappa,
            _integration(t0, t1, **_with_wind_knots(integration, wind, t0, t1)),
        )
    run = _integration(t0, t1, **integration)
    run.check_on_edges(length)

    def rhs(t: float, y: np.ndarray, lo: float, hi: float) -> np.ndarray:
        tc = _clamp(t, lo, hi)
        ell, l_dot, _ = length(tc)
        a_s = float(accel(tc))
        c = 2.0 * zeta * math.sqrt(g / ell)
        th, thd = y[0], y[1]
        thdd = -(g * math.sin(th) + a_s * math.cos(th) + (2.0 * l_dot + c * ell) * thd) / ell
        return np.array([thd, thdd])

    traj = run.solve(rhs, np.array([th0, thd0]))

    n = traj.t.size
    lengths = np.empty(n)
    tension = np.empty(n)
    for i, tc in enumerate(traj.input_times()):
        ell, l_dot, l_ddot = length(tc)
        a_s = float(accel(tc))
        c = 2.0 * zeta * math.sqrt(g / ell)
        th, thd = traj.y[0, i], traj.y[1, i]
        lengths[i] = ell
        tension[i] = g * math.cos(th) + ell * thd * thd - l_ddot - a_s * math.sin(th) - c * l_dot
    return PendulumSolution(
        t=_frozen(traj.t),
        theta=_frozen(traj.y[0]),
        theta_dot=_frozen(traj.y[1]),
        cable_length=_frozen(lengths),
        cable_tension_per_mass=_frozen(tension),
    )


def _pendulum_drag(
    kappa: float, w: float, vs: float, th: float, thd: float, ell: float, l_dot: float
) -> tuple[float, float]:
    """Return the drag per mass on the single pendulum's payload (m/s^2), x and y."""
    ct, st = math.cos(th), math.sin(th)
    vx = vs + l_dot * st + ell * thd * ct
    vy = -l_dot * ct + ell * thd * st
    fx, fy, _ = _drag(kappa, w - vx, -vy)
    return fx, fy


def _windy_pendulum(
    span: tuple[float, float],
    state0: tuple[float, float, float],
    length: MotionProfile,
    accel: ScalarProfile,
    air: Callable[[float], np.ndarray],
    zeta: float,
    g: float,
    kappa: float,
    run: _Integration,
) -> PendulumSolution:
    """:func:`simulate_pendulum` with drag: the state ``(theta, theta_dot, s_dot)``."""
    run.check_on_edges(length)

    def rhs(t: float, y: np.ndarray, lo: float, hi: float) -> np.ndarray:
        tc = _clamp(t, lo, hi)
        ell, l_dot, _ = length(tc)
        a_s = float(accel(tc))
        c = 2.0 * zeta * math.sqrt(g / ell)
        th, thd, vs = float(y[0]), float(y[1]), float(y[2])
        fx, fy = _pendulum_drag(kappa, float(air(tc)), vs, th, thd, ell, l_dot)
        ct, st = math.cos(th), math.sin(th)
        drive = g * st + a_s * ct + (2.0 * l_dot + c * ell) * thd
        thdd = (fx * ct + fy * st - drive) / ell
        return np.array([thd, thdd, a_s])

    traj = run.solve(rhs, np.array(state0))

    n = traj.t.size
    lengths = np.empty(n)
    tension = np.empty(n)
    for i, tc in enumerate(traj.input_times()):
        ell, l_dot, l_ddot = length(tc)
        a_s = float(accel(tc))
        c = 2.0 * zeta * math.sqrt(g / ell)
        th, thd, vs = (float(v) for v in traj.y[:, i])
        fx, fy = _pendulum_drag(kappa, float(air(tc)), vs, th, thd, ell, l_dot)
        radial = fx * math.sin(th) - fy * math.cos(th)
        lengths[i] = ell
        tension[i] = (
            g * math.cos(th) + ell * thd * thd - l_ddot - a_s * math.sin(th) - c * l_dot + radial
        )
    return PendulumSolution(
        t=_frozen(traj.t),
        theta=_frozen(traj.y[0]),
        theta_dot=_frozen(traj.y[1]),
        cable_length=_frozen(lengths),
        cable_tension_per_mass=_frozen(tension),
    )


# --------------------------------------------------------------------------- #
# Double pendulum (hook + payload)
# --------------------------------------------------------------------------- #
@dataclass(frozen=True, eq=False)
class LinearizedDoublePendulum:
    r"""Linearization of the hook/payload double pendulum about hanging rest.

    The linear model is :math:`M_0\ddot q + C\dot q + K_0 q = -B\,a_s` with
    :math:`q = (\theta_1, \theta_2)`.

    Attributes
    ----------
    mass : numpy.ndarray
        :math:`M_0` (kg m^2), shape (2, 2).
    stiffness : numpy.ndarray
        :math:`K_0` (N m / rad), shape (2, 2).
    damping : numpy.ndarray
        Modal damping matrix :math:`C` (N m s / rad), shape (2, 2).
    input_vector : numpy.ndarray
        :math:`B` (kg m), shape (2,); generalized force per unit trolley
        acceleration is :math:`-B\,a_s`.
    frequencies : numpy.ndarray
        Undamped eigenfrequencies :math:`\omega_1 < \omega_2` (rad/s).
    """

    mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    input_vector: np.ndarray
    frequencies: np.ndarray


def _double_pendulum_parameters(
    cable_length: float, rigging_length: float, hook_mass: float, payload_mass: float, g: float
) -> tuple[float, float, float, float, float]:
    """Check the double pendulum's ``(l1, l2, m1, m2, g)`` (m, m, kg, kg, m/s^2), all > 0."""
    return (
        check_positive(cable_length, "cable_length"),
        check_positive(rigging_length, "rigging_length"),
        check_positive(hook_mass, "hook_mass"),
        check_positive(payload_mass, "payload_mass"),
        check_positive(g, "g"),
    )


def double_pendulum_frequencies(
    cable_length: float,
    rigging_length: float,
    hook_mass: float,
    payload_mass: float,
    g: float = G_DEFAULT,
) -> tuple[float, float]:
    r"""Return the two linear eigenfrequencies of the hook/payload pendulum.

    With :math:`l_1, l_2` the cable and rigging lengths and :math:`m_1, m_2`
    the hook and payload masses, the linearized mass and stiffness matrices
    are

    .. math::

        M_0 = \begin{pmatrix} (m_1+m_2) l_1^2 & m_2 l_1 l_2 \\
                              m_2 l_1 l_2 & m_2 l_2^2 \end{pmatrix}, \qquad
        K_0 = \begin{pmatrix} (m_1+m_2) g l_1 & 0 \\ 0 & m_2 g l_2 \end{pmatrix},

    and :math:`\det(K_0 - \omega^2 M_0) = 0`, divided by
    :math:`m_2 l_1 l_2`, is the quadratic in :math:`\lambda = \omega^2`

    .. math::

        m_1 l_1 l_2\,\lambda^2 - (m_1+m_2)\,g\,(l_1+l_2)\,\lambda
            + (m_1+m_2)\,g^2 = 0 .

    Its discriminant :math:`(m_1+m_2)g^2[(m_1+m_2)(l_1+l_2)^2 - 4 m_1 l_1 l_2]`
    is positive, so the roots are real, positive and distinct. The larger root
    is taken from the formula and the smaller from the product of the roots
    (no cancellation).

    Parameters
    ----------
    cable_length : float
        Suspension point to hook, :math:`l_1` (m, > 0).
    rigging_length : float
        Hook to payload, :math:`l_2` (m, > 0).
    hook_mass : float
        :math:`m_1` (kg, > 0).
    payload_mass : float
        :math:`m_2` (kg, > 0).
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).

    Returns
    -------
    (float, float)
        :math:`(\omega_1, \omega_2)` in rad/s, ascending.
    """
    l1, l2, m1, m2, g = _double_pendulum_parameters(
        cable_length, rigging_length, hook_mass, payload_mass, g
    )
    mt = m1 + m2
    a = m1 * l1 * l2
    b = mt * g * (l1 + l2)
    c = mt * g * g
    disc = mt * g * g * (mt * (l1 + l2) ** 2 - 4.0 * m1 * l1 * l2)
    lam_hi = (b + math.sqrt(disc)) / (2.0 * a)
    lam_lo = c / (a * lam_hi)
    return math.sqrt(lam_lo), math.sqrt(lam_hi)


def double_pendulum_linear_matrices(
    cable_length: float,
    rigging_length: float,
    hook_mass: float,
    payload_mass: float,
    damping_ratio: float = 0.0,
    g: float = G_DEFAULT,
) -> LinearizedDoublePendulum:
    r"""Return :math:`M_0`, :math:`K_0`, the modal damping :math:`C` and :math:`B`.

    The modal damping matrix is defined as
    :math:`C = M_0 \Phi\,\mathrm{diag}(2\zeta\omega_i)\,\Phi^{-1}`, with
    :math:`\Phi` the eigenvectors of :math:`A = M_0^{-1} K_0`, i.e.
    :math:`C = 2\zeta M_0 A^{1/2}`. For a 2x2 matrix with eigenvalues
    :math:`\omega_1^2, \omega_2^2`, Cayley-Hamilton gives
    :math:`A^{1/2} = (A + \omega_1\omega_2 I)/(\omega_1 + \omega_2)`, hence the
    closed form (a Rayleigh damping, symmetric)

    .. math::

        C = \frac{2\zeta}{\omega_1 + \omega_2}
            \left(K_0 + \omega_1 \omega_2 M_0\right),

    with which both linear modes have exactly the damping ratio :math:`\zeta`.
    The input vector is :math:`B = ((m_1+m_2) l_1,\; m_2 l_2)`.

    Parameters
    ----------
    cable_length, rigging_length : float
        :math:`l_1, l_2` (m, > 0).
    hook_mass, payload_mass : float
        :math:`m_1, m_2` (kg, > 0).
    damping_ratio : float, optional
        :math:`\zeta \in [0, 1)` of both modes (default 0).
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).

    Returns
    -------
    LinearizedDoublePendulum
        The matrices and the eigenfrequencies (rad/s).
    """
    l1, l2, m1, m2, g = _double_pendulum_parameters(
        cable_length, rigging_length, hook_mass, payload_mass, g
    )
    zeta = check_zeta(damping_ratio, "damping_ratio")
    w1, w2 = double_pendulum_frequencies(l1, l2, m1, m2, g)
    mass = np.array([[(m1 + m2) * l1 * l1, m2 * l1 * l2], [m2 * l1 * l2, m2 * l2 * l2]])
    stiffness = np.array([[(m1 + m2) * g * l1, 0.0], [0.0, m2 * g * l2]])
    damping = 2.0 * zeta / (w1 + w2) * (stiffness + w1 * w2 * mass)
    return LinearizedDoublePendulum(
        mass=_frozen(mass),
        stiffness=_frozen(stiffness),
        damping=_frozen(damping),
        input_vector=_frozen(np.array([(m1 + m2) * l1, m2 * l2])),
        frequencies=_frozen(np.array([w1, w2])),
    )


@dataclass(frozen=True, eq=False)
class DoublePendulumSolution:
    """Trajectory of the hook/payload double pendulum.

    Attributes
    ----------
    t : numpy.ndarray
        Times (s), shape (N,).
    theta1, theta2 : numpy.ndarray
        Cable and rigging angles, absolute from the downward vertical (rad).
    theta1_dot, theta2_dot : numpy.ndarray
        Their rates (rad/s).
    cable_length, rigging_length : float
        :math:`l_1, l_2` (m), kept for the position helpers.
    """

    t: np.ndarray
    theta1: np.ndarray
    theta2: np.ndarray
    theta1_dot: np.ndarray
    theta2_dot: np.ndarray
    cable_length: float
    rigging_length: float

    hook_x_rel = _link_end("cable_length", "theta1", "x", "Hook x from the suspension point (m).")
    hook_y_rel = _link_end("cable_length", "theta1", "y", "Hook y from the suspension point (m).")

    @property
    def payload_x_rel(self) -> np.ndarray:
        """Payload x relative to the suspension point (m)."""
        return self.hook_x_rel + self.rigging_length * np.sin(self.theta2)

    @property
    def payload_y_rel(self) -> np.ndarray:
        """Payload y relative to the suspension point (m)."""
        return self.hook_y_rel - self.rigging_length * np.cos(self.theta2)


def simulate_double_pendulum(
    t_span: Sequence[float],
    state0: Sequence[float],
    *,
    cable_length: float,
    rigging_length: float,
    hook_mass: float,
    payload_mass: float,
    suspension_acceleration: ScalarProfile | float | None = None,
    damping_ratio: float = 0.0,
    g: float = G_DEFAULT,
    wind: WindProfile | float | None = None,
    drag_per_mass: float = 0.0,
    suspension_velocity0: float = 0.0,
    **integration: Unpack[IntegrationArgs],
) -> DoublePendulumSolution:
    r"""Integrate the exact hook/payload double pendulum under a moving trolley.

    Positions relative to the suspension point at :math:`(s, y_s)`:

    .. math::

        x_1 = s + l_1\sin\theta_1,\; y_1 = y_s - l_1\cos\theta_1, \qquad
        x_2 = x_1 + l_2\sin\theta_2,\; y_2 = y_1 - l_2\cos\theta_2 .

    The Lagrangian :math:`L = \tfrac12 m_1 |\dot{\mathbf r}_1|^2
    + \tfrac12 m_2 |\dot{\mathbf r}_2|^2 - m_1 g y_1 - m_2 g y_2`, with
    :math:`\dot s` prescribed, yields
    :math:`M(q)\ddot q + h(q,\dot q) + G(q) + B(q)\,a_s = -C\dot q` where,
    with :math:`\delta = \theta_1 - \theta_2`,

    .. math::

        M(q) &= \begin{pmatrix} (m_1+m_2) l_1^2 & m_2 l_1 l_2 \cos\delta \\
                                m_2 l_1 l_2 \cos\delta & m_2 l_2^2 \end{pmatrix}, \\
        h(q,\dot q) &= m_2 l_1 l_2 \sin\delta
            \begin{pmatrix} \dot\theta_2^2 \\ -\dot\theta_1^2 \end{pmatrix}, \\
        G(q) &= g \begin{pmatrix} (m_1+m_2) l_1 \sin\theta_1 \\
                                  m_2 l_2 \sin\theta_2 \end{pmatrix}, \qquad
        B(q) = \begin{pmatrix} (m_1+m_2) l_1 \cos\theta_1 \\
                               m_2 l_2 \cos\theta_2 \end{pmatrix},

    and :math:`C` the constant modal damping matrix of
    :func:`double_pendulum_linear_matrices`. :math:`\det M = m_2 l_1^2 l_2^2
    (m_1 + m_2\sin^2\delta) > 0`, so the 2x2 system is solved explicitly.

    *Wind.* With ``drag_per_mass`` :math:`\kappa = k_d/m_2 > 0` (1/m), the
    air pulls the payload (not the hook) with
    :math:`\mathbf F = m_2\kappa\,|\mathbf u|\,\mathbf u`,
    :math:`\mathbf u = (w(t), 0) - \dot{\mathbf r}_2`, with the payload's
    absolute velocity

    .. math::

        \dot{\mathbf r}_2 = (\dot s + l_1\dot\theta_1\cos\theta_1
                              + l_2\dot\theta_2\cos\theta_2,\;
                              l_1\dot\theta_1\sin\theta_1
                              + l_2\dot\theta_2\sin\theta_2),

    and :math:`\dot s = \dot s(t_0) + \int a_s\,dt` integrated along from
    ``suspension_velocity0``. Its generalized forces
    :math:`Q_i = \mathbf F\cdot\partial\mathbf r_2/\partial\theta_i`
    join the right-hand side:

    .. math::

        M(q)\ddot q + h + G + B\,a_s = -C\dot q + Q, \qquad
        Q = \begin{pmatrix} l_1 (F_x\cos\theta_1 + F_y\sin\theta_1) \\
                             l_2 (F_x\cos\theta_2 + F_y\sin\theta_2) \end{pmatrix}.

    A constant wind :math:`w` holds the pendulum at rest at
    :math:`\tan\theta_1 = F/((m_1+m_2)g)`, :math:`\tan\theta_2 = F/(m_2 g)`,
    :math:`F = m_2\kappa w|w|`. Without drag (the default) ``wind`` and
    ``suspension_velocity0`` have no effect.

    Parameters
    ----------
    t_span : (float, float)
        Start and end time (s), ``t1 > t0``.
    state0 : sequence of 4 floats
        :math:`(\theta_1, \theta_2, \dot\theta_1, \dot\theta_2)` at ``t0``
        (rad, rad, rad/s, rad/s).
    cable_length : float
        Suspension point to hook, :math:`l_1` (m, > 0, constant).
    rigging_length : float
        Hook to payload, :math:`l_2` (m, > 0, constant).
    hook_mass : float
        :math:`m_1` (kg, > 0).
    payload_mass : float
        :math:`m_2` (kg, > 0).
    suspension_acceleration : callable or float or None, optional
        Trolley acceleration ``t -> a_s`` (m/s^2); a number means a constant;
        ``None`` (default) keeps the trolley still.
    damping_ratio : float, optional
        Damping ratio :math:`\zeta \in [0, 1)` of both linear modes (default 0).
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).
    wind : callable or float or None, optional
        Air velocity along the rail :math:`w(t)` (m/s): a callable ``t -> w``
        (e.g. a :class:`SampledWind`), a constant, or ``None`` (still air).
    drag_per_mass : float, optional
        :math:`\kappa = k_d/m_2` (1/m, >= 0, default 0), per *payload* mass.
    suspension_velocity0 : float, optional
        Trolley velocity :math:`\dot s(t_0)` (m/s, default 0).
    breakpoints : sequence of float, optional
        Times (s) where the input is discontinuous.
    t_eval : array_like, optional
        Output times (s), strictly increasing, inside ``t_span``.
    rtol, atol : float, optional
        Tolerances passed to :func:`scipy.integrate.solve_ivp` (DOP853).

    Returns
    -------
    DoublePendulumSolution
        Time, both angles and both rates.

    Raises
    ------
    ValueError
        If an argument is invalid; the message names it.
    """
    t0, t1 = check_time_span(t_span)
    try:
        s0 = np.asarray(state0, dtype=float).ravel()
    except (TypeError, ValueError) as exc:
        raise ValueError("state0 must be four finite numbers") from exc
    if s0.size != 4 or not np.all(np.isfinite(s0)):
        raise ValueError(
            "state0 must be four finite numbers (theta1, theta2, theta1_dot, theta2_dot)"
        )
    lin = double_pendulum_linear_matrices(
        cable_length, rigging_length, hook_mass, payload_mass, damping_ratio, g
    )
    l1, l2 = float(cable_length), float(rigging_length)
    m1, m2 = float(hook_mass), float(payload_mass)
    g = float(g)
    accel = _acceleration_profile(suspension_acceleration)
    kappa = _check_drag(drag_per_mass)
    air = _wind_profile(wind, ())
    vs0 = check_finite(suspension_velocity0, "suspension_velocity0")
    if kappa > 0.0:
        return _windy_double_pendulum(
            np.array([*s0, vs0]),
            (l1, l2, m1, m2, g),
            lin.damping,
            accel,
            air,
            kappa,
            _integration(t0, t1, **_with_wind_knots(integration, wind, t0, t1)),
        )
    run = _integration(t0, t1, **integration)

    mt = m1 + m2
    c11, c12 = float(lin.damping[0, 0]), float(lin.damping[0, 1])
    c21, c22 = float(lin.damping[1, 0]), float(lin.damping[1, 1])

    def rhs(t: float, y: np.ndarray, lo: float, hi: float) -> np.ndarray:
        a_s = float(accel(_clamp(t, lo, hi)))
        th1, th2, w1, w2 = y[0], y[1], y[2], y[3]
        d = th1 - th2
        cd, sd = math.cos(d), math.sin(d)
        m11 = mt * l1 * l1
        m12 = m2 * l1 * l2 * cd
        m22 = m2 * l2 * l2
        f1 = (
            -m2 * l1 * l2 * sd * w2 * w2
            - mt * g * l1 * math.sin(th1)
            - mt * l1 * math.cos(th1) * a_s
            - (c11 * w1 + c12 * w2)
        )
        f2 = (
            m2 * l1 * l2 * sd * w1 * w1
            - m2 * g * l2 * math.sin(th2)
            - m2 * l2 * math.cos(th2) * a_s
            - (c21 * w1 + c22 * w2)
        )
        det = m11 * m22 - m12 * m12
        acc1 = (m22 * f1 - m12 * f2) / det
        acc2 = (m11 * f2 - m12 * f1) / det
        return np.array([w1, w2, acc1, acc2])

    traj = run.solve(rhs, s0)
    return DoublePendulumSolution(
        t=_frozen(traj.t),
        theta1=_frozen(traj.y[0]),
        theta2=_frozen(traj.y[1]),
        theta1_dot=_frozen(traj.y[2]),
        theta2_dot=_frozen(traj.y[3]),
        cable_length=l1,
        rigging_length=l2,
    )


def _windy_double_pendulum(
    y0: np.ndarray,
    params: tuple[float, float, float, float, float],
    damping: np.ndarray,
    accel: ScalarProfile,
    air: Callable[[float], np.ndarray],
    kappa: float,
    run: _Integration,
) -> DoublePendulumSolution:
    """:func:`simulate_double_pendulum` with drag: state ``(theta1, theta2, w1, w2, s_dot)``."""
    l1, l2, m1, m2, g = params
    mt = m1 + m2
    c11, c12 = float(damping[0, 0]), float(damping[0, 1])
    c21, c22 = float(damping[1, 0]), float(damping[1, 1])

    def rhs(t: float, y: np.ndarray, lo: float, hi: float) -> np.ndarray:
        tc = _clamp(t, lo, hi)
        a_s = float(accel(tc))
        th1, th2, w1, w2, vs = (float(v) for v in y)
        c1, s1, c2, s2 = math.cos(th1), math.sin(th1), math.cos(th2), math.sin(th2)
        vx = vs + l1 * w1 * c1 + l2 * w2 * c2
        vy = l1 * w1 * s1 + l2 * w2 * s2
        fx, fy, _ = _drag(kappa, float(air(tc)) - vx, -vy)
        d = th1 - th2
        cd, sd = math.cos(d), math.sin(d)
        m11 = mt * l1 * l1
        m12 = m2 * l1 * l2 * cd
        m22 = m2 * l2 * l2
        f1 = (
            -m2 * l1 * l2 * sd * w2 * w2
            - mt * g * l1 * s1
            - mt * l1 * c1 * a_s
            - (c11 * w1 + c12 * w2)
            + m2 * l1 * (fx * c1 + fy * s1)
        )
        f2 = (
            m2 * l1 * l2 * sd * w1 * w1
            - m2 * g * l2 * s2
            - m2 * l2 * c2 * a_s
            - (c21 * w1 + c22 * w2)
            + m2 * l2 * (fx * c2 + fy * s2)
        )
        det = m11 * m22 - m12 * m12
        acc1 = (m22 * f1 - m12 * f2) / det
        acc2 = (m11 * f2 - m12 * f1) / det
        return np.array([w1, w2, acc1, acc2, a_s])

    traj = run.solve(rhs, y0)
    return DoublePendulumSolution(
        t=_frozen(traj.t),
        theta1=_frozen(traj.y[0]),
        theta2=_frozen(traj.y[1]),
        theta1_dot=_frozen(traj.y[2]),
        theta2_dot=_frozen(traj.y[3]),
        cable_length=l1,
        rigging_length=l2,
    )


# --------------------------------------------------------------------------- #
# Closed forms
# --------------------------------------------------------------------------- #
def small_swing_frequency(length: float, g: float = G_DEFAULT) -> float:
    r"""Return the small-swing angular frequency of a simple pendulum.

    .. math::

        \omega_0 = \sqrt{g / l}

    Parameters
    ----------
    length : float
        Cable length :math:`l` (m, > 0).
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).

    Returns
    -------
    float
        :math:`\omega_0` (rad/s).
    """
    return math.sqrt(check_positive(g, "g") / check_positive(length, "length"))


def large_swing_period(length: float, amplitude: float, g: float = G_DEFAULT) -> float:
    r"""Return the exact period of a free simple pendulum of given amplitude.

    From energy conservation, with :math:`k = \sin(\theta_0/2)` and the
    substitution :math:`\sin(\theta/2) = k\sin\phi`,

    .. math::

        T = 4\sqrt{l/g}\;K(k^2), \qquad
        K(m) = \int_0^{\pi/2} \frac{d\phi}{\sqrt{1 - m\sin^2\phi}},

    where :math:`K` is the complete elliptic integral of the first kind in the
    *parameter* :math:`m = k^2` (the convention of
    :func:`scipy.special.ellipk`).

    Parameters
    ----------
    length : float
        Cable length :math:`l` (m, > 0).
    amplitude : float
        Swing amplitude :math:`\theta_0` (rad), in ``[0, pi)``.
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).

    Returns
    -------
    float
        Period :math:`T` (s).
    """
    ell = check_positive(length, "length")
    g = check_positive(g, "g")
    amp = check_finite(amplitude, "amplitude")
    if not (0.0 <= amp < math.pi):
        raise ValueError(f"amplitude must be in [0, pi) rad, got {amplitude!r}")
    k = math.sin(0.5 * amp)
    return 4.0 * math.sqrt(ell / g) * float(ellipk(k * k))


def pendulum_energy(
    theta: npt.ArrayLike,
    theta_dot: npt.ArrayLike,
    length: float,
    mass: float,
    g: float = G_DEFAULT,
) -> Any:
    r"""Return the swing energy of a simple pendulum under a still suspension.

    .. math::

        E = \tfrac12 m l^2 \dot\theta^2 + m g l (1 - \cos\theta),

    zero at rest hanging.

    Parameters
    ----------
    theta : array_like
        Angle (rad).
    theta_dot : array_like
        Angular rate (rad/s).
    length : float
        Cable length (m, > 0).
    mass : float
        Payload mass (kg, > 0).
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).

    Returns
    -------
    float or numpy.ndarray
        Energy (J), broadcast over ``theta`` and ``theta_dot``.
    """
    ell = check_positive(length, "length")
    m = check_positive(mass, "mass")
    g = check_positive(g, "g")
    th = np.asarray(theta, dtype=float)
    thd = np.asarray(theta_dot, dtype=float)
    # 1 - cos(theta) = 2 sin^2(theta/2), without cancellation at small angles.
    energy = 0.5 * m * ell * ell * thd * thd + 2.0 * m * g * ell * np.sin(0.5 * th) ** 2
    return energy if energy.ndim else float(energy)


def double_pendulum_energy(
    theta1: npt.ArrayLike,
    theta2: npt.ArrayLike,
    theta1_dot: npt.ArrayLike,
    theta2_dot: npt.ArrayLike,
    *,
    cable_length: float,
    rigging_length: float,
    hook_mass: float,
    payload_mass: float,
    g: float = G_DEFAULT,
) -> Any:
    r"""Return the swing energy of the hook/payload pendulum (still suspension).

    .. math::

        E = \tfrac12 (m_1+m_2) l_1^2 \dot\theta_1^2
            + \tfrac12 m_2 l_2^2 \dot\theta_2^2
            + m_2 l_1 l_2 \cos(\theta_1-\theta_2)\,\dot\theta_1\dot\theta_2
            + (m_1+m_2) g l_1 (1-\cos\theta_1) + m_2 g l_2 (1-\cos\theta_2),

    zero at rest hanging.

    Parameters
    ----------
    theta1, theta2 : array_like
        Cable and rigging angles (rad).
    theta1_dot, theta2_dot : array_like
        Their rates (rad/s).
    cable_length, rigging_length : float
        :math:`l_1, l_2` (m, > 0).
    hook_mass, payload_mass : float
        :math:`m_1, m_2` (kg, > 0).
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).

    Returns
    -------
    float or numpy.ndarray
        Energy (J).
    """
    l1, l2, m1, m2, g = _double_pendulum_parameters(
        cable_length, rigging_length, hook_mass, payload_mass, g
    )
    th1 = np.asarray(theta1, dtype=float)
    th2 = np.asarray(theta2, dtype=float)
    w1 = np.asarray(theta1_dot, dtype=float)
    w2 = np.asarray(theta2_dot, dtype=float)
    mt = m1 + m2
    kinetic = (
        0.5 * mt * l1 * l1 * w1 * w1
        + 0.5 * m2 * l2 * l2 * w2 * w2
        + m2 * l1 * l2 * np.cos(th1 - th2) * w1 * w2
    )
    potential = 2.0 * g * (mt * l1 * np.sin(0.5 * th1) ** 2 + m2 * l2 * np.sin(0.5 * th2) ** 2)
    energy = kinetic + potential
    return energy if energy.ndim else float(energy)


# =========================================================================== #
# Rotating mobile tower crane: spherical pendulum under a moving suspension
# =========================================================================== #
# Conventions of this section (they differ from the planar part above): 3-D,
# z up, gravity g along -z; the horizontal plane is x-y, seen from above with
# angles counter-clockwise from +x. Written independently of the pymunk tower
# model; every equation is derived in the docstrings below.

#: Horizontal suspension-point kinematics ``t -> (S, S_dot, S_ddot)``, each a
#: numpy array of shape (2,) in (m, m/s, m/s^2), as built by :func:`tower_suspension`.
SuspensionProfile = Callable[[float], tuple[np.ndarray, np.ndarray, np.ndarray]]


def tower_suspension(
    base_x: MotionProfile | float,
    base_y: MotionProfile | float,
    slew: MotionProfile | float,
    radius: MotionProfile | float,
) -> SuspensionProfile:
    r"""Return the horizontal kinematics of the tower crane's suspension point.

    The base (mast foot) is at :math:`B = (b_x, b_y)`, the jib points along
    :math:`e_r(\psi) = (\cos\psi, \sin\psi)` (slew angle :math:`\psi` from
    :math:`+x`, counter-clockwise positive), and the trolley is at radius
    :math:`r` on the jib, so the suspension point (at constant height) is

    .. math::

        S = B + r\,e_r, \qquad
        e_t = \frac{d e_r}{d\psi} = (-\sin\psi, \cos\psi), \qquad
        \frac{d e_t}{d\psi} = -e_r .

    Differentiating twice with :math:`\dot e_r = \dot\psi\,e_t` and
    :math:`\dot e_t = -\dot\psi\,e_r`:

    .. math::

        \dot S &= \dot B + \dot r\,e_r + r\dot\psi\,e_t, \\
        \ddot S &= \ddot B + (\ddot r - r\dot\psi^2)\,e_r
                  + (r\ddot\psi + 2\dot r\dot\psi)\,e_t ,

    with the centripetal term :math:`-r\dot\psi^2 e_r`, the Euler term
    :math:`r\ddot\psi\,e_t` and the Coriolis term :math:`2\dot r\dot\psi\,e_t`.

    Parameters
    ----------
    base_x, base_y : callable or float
        Base position ``t -> (b, b_dot, b_ddot)`` in (m, m/s, m/s^2), or a
        constant (m).
    slew : callable or float
        Jib angle ``t -> (psi, psi_dot, psi_ddot)`` in (rad, rad/s, rad/s^2),
        or a constant (rad).
    radius : callable or float
        Trolley radius from the mast ``t -> (r, r_dot, r_ddot)`` in
        (m, m/s, m/s^2), or a constant (m); must stay positive.

    Returns
    -------
    callable
        ``t -> (S, S_dot, S_ddot)``, each a numpy array of shape (2,) in
        (m, m/s, m/s^2). The profiles are checked on every call.

    Raises
    ------
    ValueError
        If an argument is neither a finite number nor a callable, if
        ``radius`` is not positive, or (when called) if a profile returns
        something other than three finite numbers; the message names it.

    Examples
    --------
    >>> s = tower_suspension(0.0, 0.0, lambda t: (0.5 * t, 0.5, 0.0), 0.8)
    >>> pos, vel, acc = s(0.0)
    >>> [float(v) for v in acc]  # centripetal: -r psi_dot^2 along e_r
    [-0.2, 0.0]
    """
    px = _motion_profile("base_x", base_x)
    py = _motion_profile("base_y", base_y)
    pslew = _motion_profile("slew", slew)
    prad = _motion_profile("radius", radius, positive=True)

    def suspension(t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        bx, bx_d, bx_dd = px(t)
        by, by_d, by_dd = py(t)
        psi, w, w_d = pslew(t)
        r, r_d, r_dd = prad(t)
        c, s = math.cos(psi), math.sin(psi)
        v_t = r * w  # tangential speed of the trolley
        a_r = r_dd - r * w * w  # radial: trolley acceleration + centripetal
        a_t = r * w_d + 2.0 * r_d * w  # tangential: Euler + Coriolis
        pos = np.array([bx + r * c, by + r * s])
        vel = np.array([bx_d + r_d * c - v_t * s, by_d + r_d * s + v_t * c])
        acc = np.array([bx_dd + a_r * c - a_t * s, by_dd + a_r * s + a_t * c])
        return pos, vel, acc

    return suspension


def _suspension_motion(
    suspension: SuspensionProfile | None,
) -> Callable[[float], tuple[float, float, float, float]]:
    """Normalize ``suspension`` to a checked ``t -> (S_dot_x, S_dot_y, S_ddot_x, S_ddot_y)``."""
    if suspension is None:
        return lambda t: (0.0, 0.0, 0.0, 0.0)
    if not callable(suspension):
        raise ValueError(
            f"suspension must be None or a callable t -> (S, S_dot, S_ddot), got {suspension!r}"
        )
    func = suspension

    def checked(t: float) -> tuple[float, float, float, float]:
        try:
            parts = [np.asarray(v, dtype=float) for v in func(t)]
        except (TypeError, ValueError) as exc:
            raise ValueError(
                "suspension callable must return (S, S_dot, S_ddot), each of 2 numbers"
            ) from exc
        if len(parts) != 3 or any(p.shape != (2,) for p in parts):
            raise ValueError(
                "suspension callable must return (S, S_dot, S_ddot), each of shape (2,)"
            )
        if not all(np.all(np.isfinite(p)) for p in parts):
            raise ValueError(f"suspension profile is not finite at t = {t!r} s")
        vel, acc = parts[1], parts[2]
        return float(vel[0]), float(vel[1]), float(acc[0]), float(acc[1])

    return checked


def _suspension_acceleration(
    suspension: SuspensionProfile | None,
) -> Callable[[float], tuple[float, float]]:
    """Normalize ``suspension`` to a checked callable ``t -> (S_ddot_x, S_ddot_y)``."""
    motion = _suspension_motion(suspension)

    def acceleration(t: float) -> tuple[float, float]:
        return motion(t)[2:]

    return acceleration


@dataclass(frozen=True, eq=False)
class SphericalPendulumSolution:
    r"""Trajectory of the spherical pendulum under a moving suspension point.

    All positions and velocities are of the payload *relative to* the
    suspension point :math:`S` (a translating, non-rotating frame), with
    :math:`d = P - S = (x, y, z)`, :math:`|d| = l`.

    Attributes
    ----------
    t : numpy.ndarray
        Times (s), shape (N,).
    x, y : numpy.ndarray
        Horizontal relative position (m).
    z : numpy.ndarray
        Vertical relative position (m), :math:`-\sqrt{l^2 - x^2 - y^2} < 0`.
    x_dot, y_dot, z_dot : numpy.ndarray
        Relative velocity (m/s); ``z_dot`` from the constraint
        :math:`d\cdot\dot d = l\dot l`.
    cable_length : numpy.ndarray
        :math:`l(t)` (m).
    tension_per_mass : numpy.ndarray
        Cable tension over payload mass :math:`T/m` (N/kg). Negative values
        would mean a slack cable, outside the validity of the model.
    slew : numpy.ndarray
        Jib angle :math:`\psi` used for the jib-frame angles (rad); zero when
        no ``slew`` was given.
    radial_angle, tangential_angle : numpy.ndarray
        Swing in the jib frame (rad): :math:`\operatorname{atan2}(d\cdot e_r, -z)`,
        positive with the payload outward of :math:`S` (away from the mast),
        and :math:`\operatorname{atan2}(d\cdot e_t, -z)`, positive with the
        payload ahead of :math:`S` in the slewing direction :math:`+\psi`.
    radial_angle_rate, tangential_angle_rate : numpy.ndarray
        Their exact time derivatives (rad/s), including the jib rotation.
    swing_energy_per_mass : numpy.ndarray
        :math:`\tfrac12|v_\perp|^2 + g\,(l + z)` (J/kg), zero hanging at rest.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    x_dot: np.ndarray
    y_dot: np.ndarray
    z_dot: np.ndarray
    cable_length: np.ndarray
    tension_per_mass: np.ndarray
    slew: np.ndarray
    radial_angle: np.ndarray
    tangential_angle: np.ndarray
    radial_angle_rate: np.ndarray
    tangential_angle_rate: np.ndarray
    swing_energy_per_mass: np.ndarray


def _relative_state0(state0: Sequence[float], ell: float) -> np.ndarray:
    """Validate ``state0 = (x, y, x_dot, y_dot)`` with the offset inside the cable."""
    try:
        s0 = np.asarray(state0, dtype=float).ravel()
    except (TypeError, ValueError) as exc:
        raise ValueError("state0 must be four finite numbers (x, y, x_dot, y_dot)") from exc
    if s0.size != 4 or not np.all(np.isfinite(s0)):
        raise ValueError(f"state0 must be four finite numbers (x, y, x_dot, y_dot), got {state0!r}")
    rho = math.hypot(float(s0[0]), float(s0[1]))
    if not rho < ell:
        raise ValueError(
            f"state0: the horizontal offset {rho!r} m must be inside the cable length {ell!r} m"
        )
    return s0


def simulate_spherical_pendulum(
    t_span: Sequence[float],
    state0: Sequence[float],
    *,
    cable_length: LengthProfile | float,
    suspension: SuspensionProfile | None = None,
    slew: MotionProfile | float | None = None,
    damping_ratio: float = 0.0,
    g: float = G_DEFAULT,
    wind: WindProfile | Sequence[float] | None = None,
    drag_per_mass: float = 0.0,
    **integration: Unpack[IntegrationArgs],
) -> SphericalPendulumSolution:
    r"""Integrate the exact 3-D pendulum under a moving suspension point, with a hoist.

    A point mass :math:`m` hangs from the suspension point
    :math:`S(t) = (S_x, S_y, 0)` on a massless inextensible cable of length
    :math:`l(t)`; gravity is :math:`-g\,e_z`. With the relative position
    :math:`d = P - S = (x, y, z)`, the cable direction :math:`n = d/l` and
    the horizontal suspension acceleration :math:`A = (\ddot S_x, \ddot S_y, 0)`:

    .. math::

        |d|^2 = l^2, \qquad z = -\sqrt{l^2 - x^2 - y^2}, \qquad
        \dot z = \frac{l\dot l - x\dot x - y\dot y}{z} .

    Newton's law per unit mass in the translating frame of :math:`S`, with the
    cable force :math:`-(T/m)\,n` and the damping
    :math:`-c\,v_\perp`, :math:`v_\perp = \dot d - \dot l\,n` (relative velocity
    minus its component along the cable, since :math:`\dot d\cdot n = \dot l`),
    :math:`c = 2\zeta\sqrt{g/l(t)}`:

    .. math::

        \ddot d = -A - g\,e_z - \frac{T}{m}\,n - c\,v_\perp .

    The tension follows from the second derivative of the constraint,
    :math:`d\cdot\ddot d + |\dot d|^2 = \dot l^2 + l\ddot l`; with
    :math:`d\cdot v_\perp = 0` and :math:`|\dot d|^2 - \dot l^2 = |v_\perp|^2`,

    .. math::

        \frac{T}{m} = \frac{|v_\perp|^2 - g\,z - d\cdot A}{l} - \ddot l .

    The state integrated is the horizontal relative motion
    :math:`(x, y, \dot x, \dot y)`:

    .. math::

        \ddot x &= -\ddot S_x - \frac{T}{m}\frac{x}{l}
                   - c\left(\dot x - \dot l\,\frac{x}{l}\right), \\
        \ddot y &= -\ddot S_y - \frac{T}{m}\frac{y}{l}
                   - c\left(\dot y - \dot l\,\frac{y}{l}\right).

    *Why this formulation.* Spherical angles (polar, azimuth) are singular at
    the hanging position, where the azimuth is undefined. The horizontal
    coordinates are regular there; the vertical equation is satisfied exactly
    because :math:`T` is the constraint's own multiplier (the horizontal
    equations are those of the full 3-D Newton law, and :math:`z` is rebuilt
    from the constraint), so the cable length holds by construction, with no
    drift and no stabilization. The only singularity is :math:`z = 0` (a
    90-degree swing), far outside a crane's range; reaching it raises
    ``RuntimeError``.

    At constant :math:`l` the linearization about hanging rest is, per
    direction, :math:`\ddot x + 2\zeta\omega\dot x + \omega^2 x = -\ddot S_x`
    with :math:`\omega = \sqrt{g/l}`: the swing has exactly the damping ratio
    :math:`\zeta`. (Unlike :func:`simulate_pendulum`, whose damping acts on the
    full relative velocity, only :math:`v_\perp` is damped here, so the
    tension lacks that function's :math:`-c\dot l` term; the swing is the same.)

    Jib-frame swing, with :math:`e_r = (\cos\psi, \sin\psi, 0)`,
    :math:`e_t = (-\sin\psi, \cos\psi, 0)`, :math:`u_r = d\cdot e_r`,
    :math:`u_t = d\cdot e_t`, :math:`h = -z`:

    .. math::

        \theta_r = \operatorname{atan2}(u_r, h), \quad
        \theta_t = \operatorname{atan2}(u_t, h), \quad
        \dot\theta_{r,t} = \frac{\dot u_{r,t}\,h - u_{r,t}\,\dot h}{u_{r,t}^2 + h^2},

    .. math::

        \dot u_r = \dot d\cdot e_r + \dot\psi\,u_t, \qquad
        \dot u_t = \dot d\cdot e_t - \dot\psi\,u_r, \qquad \dot h = -\dot z .

    Swing energy per mass :math:`E/m = \tfrac12|v_\perp|^2 + g\,(l + z)`;
    with a still suspension, constant :math:`l` and :math:`\zeta = 0` it is
    conserved, and so is the vertical angular momentum per mass
    :math:`x\dot y - y\dot x` (gravity and cable exert no torque about the
    vertical through :math:`S`).

    *Wind.* With ``drag_per_mass`` :math:`\kappa = k_d/m > 0` (1/m),
    :math:`k_d = \tfrac12\rho C_d A` (kg/m), and the horizontal air velocity
    :math:`W(t) = (w_x, w_y, 0)`, the drag per unit mass on the payload is

    .. math::

        f = \kappa\,|u|\,u, \qquad u = W - \dot P = W - \dot S - \dot d
          = (w_x - \dot S_x - \dot x,\; w_y - \dot S_y - \dot y,\; -\dot z),

    with the payload's absolute velocity :math:`\dot P = \dot S + \dot d`
    in full, its vertical part :math:`\dot z` (from the constraint above)
    included. Newton's law gains :math:`+f`,
    :math:`\ddot d = -A - g\,e_z - (T/m)\,n - c\,v_\perp + f`, and the
    constraint's second derivative then gives the tension with the radial
    pull of the drag :math:`d\cdot f`:

    .. math::

        \frac{T}{m} = \frac{|v_\perp|^2 - g\,z - d\cdot A + d\cdot f}{l} - \ddot l,
        \qquad
        \ddot x = -\ddot S_x - \frac{T}{m}\frac{x}{l}
                  - c\left(\dot x - \dot l\,\frac{x}{l}\right) + f_x

    (and the same for :math:`y`). A constant wind with the suspension still
    holds the payload at rest deflected downwind by
    :math:`\tan\alpha = \kappa |W|^2/g`. Only :math:`\dot S` (besides
    :math:`\ddot S`) of ``suspension`` enters, through :math:`u`. Without
    drag (the default) ``wind`` has no effect.

    Parameters
    ----------
    t_span : (float, float)
        Start and end time (s), ``t1 > t0``.
    state0 : sequence of 4 floats
        :math:`(x, y, \dot x, \dot y)` at ``t0``: the payload's horizontal
        position (m) and velocity (m/s) relative to the suspension point, with
        :math:`\sqrt{x^2 + y^2} < l(t_0)`. The vertical position and velocity
        follow from the cable (payload below :math:`S`).
    cable_length : float or callable
        Constant length (m, > 0), or ``t -> (l, l_dot, l_ddot)`` in
        (m, m/s, m/s^2); ``l`` must stay positive.
    suspension : callable or None, optional
        ``t -> (S, S_dot, S_ddot)`` (arrays of shape (2,), m, m/s, m/s^2), for
        instance from :func:`tower_suspension`; only ``S_ddot`` enters the
        dynamics. ``None`` (default) keeps the suspension point still.
    slew : callable or float or None, optional
        Jib angle ``t -> (psi, psi_dot, psi_ddot)`` (rad, rad/s, rad/s^2), or a
        constant (rad), used only to express the swing in the jib frame.
        ``None`` (default) means :math:`\psi = 0`.
    damping_ratio : float, optional
        :math:`\zeta \in [0, 1)` of the linearized swing (default 0).
    g : float, optional
        Gravitational acceleration (m/s^2, default 9.81).
    wind : callable or sequence of 2 floats or None, optional
        Horizontal air velocity :math:`(w_x, w_y)` (m/s): a callable
        ``t -> (w_x, w_y)`` (e.g. a :class:`SampledWind` of shape (m, 2)), a
        constant pair, or ``None`` (default: still air).
    drag_per_mass : float, optional
        :math:`\kappa = k_d/m = \rho C_d A / (2m)` (1/m, >= 0, default 0).
    breakpoints : sequence of float, optional
        Times (s) where an input (suspension acceleration, ``l_ddot``) is
        discontinuous; the integration restarts there and inputs are read on
        the correct side of each jump. Times outside the open span are ignored.
    t_eval : array_like, optional
        Output times (s), strictly increasing, inside ``t_span``. By default the
        solver's own steps are returned.
    rtol, atol : float, optional
        Tolerances passed to :func:`scipy.integrate.solve_ivp` (DOP853).

    Returns
    -------
    SphericalPendulumSolution
        Relative motion, cable length, tension per mass, jib-frame angles and
        rates, swing energy per mass.

    Raises
    ------
    ValueError
        If an argument is invalid (non-positive ``cable_length`` or ``g``,
        ``damping_ratio`` outside [0, 1), non-finite ``state0`` or an offset not
        inside the cable, a non-callable ``suspension``, bad ``slew``,
        negative ``drag_per_mass``, a ``wind`` that is not a pair or does not
        return one, bad ``t_span``, ``t_eval`` or ``breakpoints``), or if a
        profile returns invalid values; the message names the argument.
    RuntimeError
        If the payload reaches the height of the suspension point (cable
        horizontal), or the solver fails.

    Examples
    --------
    >>> sol = simulate_spherical_pendulum((0.0, 1.0), (0.1, 0.0, 0.0, 0.2), cable_length=1.0)
    >>> bool(abs(sol.z[0] + (1.0 - 0.1**2) ** 0.5) < 1e-15)
    True
    """
    t0, t1 = check_time_span(t_span)
    length = _motion_profile("cable_length", cable_length, positive=True)
    zeta = check_zeta(damping_ratio, "damping_ratio")
    g = check_positive(g, "g")
    accel = _suspension_acceleration(suspension)
    psi_profile = None if slew is None else _motion_profile("slew", slew)
    kappa = _check_drag(drag_per_mass)
    air = _wind_profile(wind, (2,))
    if kappa > 0.0:
        integration = _with_wind_knots(integration, wind, t0, t1)
    run = _integration(t0, t1, **integration)
    run.check_on_edges(length)
    l_start = length(_clamp(t0, float(run.edges[0]), float(run.edges[1])))[0]
    s0 = _relative_state0(state0, l_start)

    def rhs(t: float, s: np.ndarray, lo: float, hi: float) -> np.ndarray:
        tc = _clamp(t, lo, hi)
        ell, l_dot, l_ddot = length(tc)
        ax, ay = accel(tc)
        x, y, vx, vy = float(s[0]), float(s[1]), float(s[2]), float(s[3])
        h2 = ell * ell - x * x - y * y
        if h2 <= 0.0:
            raise RuntimeError(
                f"the payload reached the height of the suspension point at t = {t!r} s "
                "(cable horizontal): the spherical pendulum model ends there"
            )
        z = -math.sqrt(h2)
        vz = (ell * l_dot - x * vx - y * vy) / z
        k = l_dot / ell
        px, py, pz = vx - k * x, vy - k * y, vz - k * z  # v_perp
        tension = (px * px + py * py + pz * pz - g * z - x * ax - y * ay) / ell - l_ddot
        c = 2.0 * zeta * math.sqrt(g / ell)
        ddx = -ax - tension * x / ell - c * px
        ddy = -ay - tension * y / ell - c * py
        return np.array([vx, vy, ddx, ddy])

    motion = _suspension_motion(suspension)

    def windy_rhs(t: float, s: np.ndarray, lo: float, hi: float) -> np.ndarray:
        tc = _clamp(t, lo, hi)
        ell, l_dot, l_ddot = length(tc)
        svx, svy, ax, ay = motion(tc)
        wx, wy = (float(v) for v in air(tc))
        x, y, vx, vy = float(s[0]), float(s[1]), float(s[2]), float(s[3])
        h2 = ell * ell - x * x - y * y
        if h2 <= 0.0:
            raise RuntimeError(
                f"the payload reached the height of the suspension point at t = {t!r} s "
                "(cable horizontal): the spherical pendulum model ends there"
            )
        z = -math.sqrt(h2)
        vz = (ell * l_dot - x * vx - y * vy) / z
        k = l_dot / ell
        px, py, pz = vx - k * x, vy - k * y, vz - k * z  # v_perp
        fx, fy, fz = _drag(kappa, wx - svx - vx, wy - svy - vy, -vz)
        pull = x * fx + y * fy + z * fz  # d . f
        tension = (px * px + py * py + pz * pz - g * z - x * ax - y * ay + pull) / ell - l_ddot
        c = 2.0 * zeta * math.sqrt(g / ell)
        ddx = -ax - tension * x / ell - c * px + fx
        ddy = -ay - tension * y / ell - c * py + fy
        return np.array([vx, vy, ddx, ddy])

    traj = run.solve(windy_rhs if kappa > 0.0 else rhs, s0)

    inputs = np.empty((7, traj.t.size))  # l, l_dot, l_ddot, ax, ay, psi, psi_dot
    for i, tc in enumerate(traj.input_times()):
        ell, l_dot, l_ddot = length(tc)
        ax, ay = accel(tc)
        psi, psi_dot = psi_profile(tc)[:2] if psi_profile is not None else (0.0, 0.0)
        inputs[:, i] = (ell, l_dot, l_ddot, ax, ay, psi, psi_dot)
    ell_a, l_dot_a, l_ddot_a, ax_a, ay_a, psi_a, psi_dot_a = inputs
    x, y, vx, vy = traj.y
    z = -np.sqrt(ell_a * ell_a - x * x - y * y)
    vz = (ell_a * l_dot_a - x * vx - y * vy) / z
    k = l_dot_a / ell_a
    px, py, pz = vx - k * x, vy - k * y, vz - k * z
    v_perp2 = px * px + py * py + pz * pz
    if kappa > 0.0:
        pull = np.empty(traj.t.size)  # d . f
        for i, tc in enumerate(traj.input_times()):
            svx, svy, _, _ = motion(tc)
            wx, wy = (float(v) for v in air(tc))
            fx, fy, fz = _drag(kappa, wx - svx - vx[i], wy - svy - vy[i], -vz[i])
            pull[i] = x[i] * fx + y[i] * fy + z[i] * fz
        tension = (v_perp2 - g * z - x * ax_a - y * ay_a + pull) / ell_a - l_ddot_a
    else:
        tension = (v_perp2 - g * z - x * ax_a - y * ay_a) / ell_a - l_ddot_a
    # l + z = l - sqrt(l^2 - rho^2) = rho^2 / (l - z), without cancellation near hanging.
    energy = 0.5 * v_perp2 + g * (x * x + y * y) / (ell_a - z)

    cos_psi, sin_psi = np.cos(psi_a), np.sin(psi_a)
    u_r = x * cos_psi + y * sin_psi
    u_t = -x * sin_psi + y * cos_psi
    h = -z
    u_r_dot = vx * cos_psi + vy * sin_psi + psi_dot_a * u_t
    u_t_dot = -vx * sin_psi + vy * cos_psi - psi_dot_a * u_r
    h_dot = -vz
    return SphericalPendulumSolution(
        t=_frozen(traj.t),
        x=_frozen(x),
        y=_frozen(y),
        z=_frozen(z),
        x_dot=_frozen(vx),
        y_dot=_frozen(vy),
        z_dot=_frozen(vz),
        cable_length=_frozen(ell_a),
        tension_per_mass=_frozen(tension),
        slew=_frozen(psi_a),
        radial_angle=_frozen(np.arctan2(u_r, h)),
        tangential_angle=_frozen(np.arctan2(u_t, h)),
        radial_angle_rate=_frozen((u_r_dot * h - u_r * h_dot) / (u_r * u_r + h * h)),
        tangential_angle_rate=_frozen((u_t_dot * h - u_t * h_dot) / (u_t * u_t + h * h)),
        swing_energy_per_mass=_frozen(energy),
    )
