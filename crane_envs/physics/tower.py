r"""Rotating mobile tower crane on pymunk (top view, horizontal plane).

A mobile base travels in x and y; a jib slews about the mast at angle
:math:`\psi` (from +x, counter-clockwise); a trolley runs along the jib at
radius :math:`r`; a hoist sets the cable length :math:`l`. Each is a coordinate
moved by the drive model of :mod:`crane_envs.physics.drives`. The suspension
point is

.. math::

    S = B + r\,e_r, \qquad e_r = (\cos\psi, \sin\psi), \quad
    e_t = (-\sin\psi, \cos\psi),

and its acceleration, from differentiating that twice,
:math:`\ddot S = \ddot B + (\ddot r - r\dot\psi^2)\,e_r
+ (2\dot r\dot\psi + r\ddot\psi)\,e_t`, is kinematics of the prescribed
motion; the payload's response to it, centripetal and Coriolis effects of
slewing included, comes out of its dynamics.

Model
-----
The payload is a pymunk dynamic body moving in the horizontal plane (its
absolute horizontal position and velocity), a point mass on a massless,
inextensible cable: a spherical pendulum. Its height follows from the cable,
:math:`d_z = -\sqrt{l^2 - |p|^2}` with :math:`p` the horizontal offset from the
suspension point, and it is pulled toward the suspension point by the
horizontal component :math:`-T\,p/l` of the cable tension. The tension is the
exact one that keeps the cable taut given the suspension point's acceleration
and the hoist, from differentiating :math:`|d|^2 = l^2` twice:

.. math::

    \frac{T}{m} = \frac{-g\,d_z - p\cdot\ddot S + |\dot d|^2
                  - l\ddot l - \dot l^2}{l},
    \qquad \dot d_z = \frac{l\dot l - p\cdot\dot p}{d_z}.

So the horizontal dynamics are those of the exact 3-D pendulum. In a wind
(:mod:`crane_envs.physics.wind`) the air's drag :math:`f` per unit mass adds
to the payload's acceleration, horizontal part directly and, through
:math:`d \cdot f`, to the tension (:func:`tension_acceleration`). What the
model neglects is the cable's mass, stretch, sag and drag, the payload's
size and rotation, and any motion of the suspension point's height (the jib
is rigid and level). The numerical error is measured against the
independent 3-D reference (:func:`crane_envs.physics.reference.simulate_spherical_pendulum`)
in ``tests/crane_envs/physics/test_tower_physics.py`` and by
``python -m crane_envs.physics.validate``.

Integration
-----------
Velocity Verlet, second order: with the payload's acceleration :math:`a_0` at
the start of a substep (with the drives' new accelerations) and :math:`a_1` at
its end (with their old ones; the velocity-dependent part of the tension at
the predicted velocity :math:`V + a_0 dt`), the body's velocity is set to
:math:`V + a_0\,dt/2` and its force to :math:`m a_1 / 2`, so pymunk's step
lands on :math:`P + (V + a_0 dt/2) dt` and :math:`V + (a_0 + a_1) dt/2`. A
velocity jump of the suspension point (ideal drive, end stop) acts as an
impulse along the cable that keeps its radial rate equal to the hoist's. Swing damping is a force
:math:`-2\zeta\sqrt{g/l}\,m\,v_\perp`, with :math:`v_\perp` the payload's
velocity relative to the suspension point across the cable (exactly
:math:`\zeta` for the linearized swing).

One implementation: :class:`TowerCraneBatch` is the model, ``n`` cranes in
one Chipmunk space stepped by one compiled kernel per control step
(:func:`step_towers`); the native vector env steps a batch of ``num_envs``
cranes, the single env (and :class:`TowerCraneModel`) a batch of one.

Swing is reported in the jib frame: the radial angle
:math:`\operatorname{atan2}(d\cdot e_r, -d_z)` and the tangential angle
:math:`\operatorname{atan2}(d\cdot e_t, -d_z)`, with their rates seen from the
rotating jib. SI units; angles in radians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import pymunk
from numpy.typing import NDArray

from crane_envs.checks import (
    LENGTH_RANGE,
    MAX_POSITION,
    MAX_RATE,
    interval,
    real,
    real_sequence,
)
from crane_envs.metrics import swing_amplitude_scalar
from crane_envs.modal import ModalModel
from crane_envs.physics.chipmunk import RawSpace, space_step
from crane_envs.physics.crane import CraneBatch, CraneConfig, OneCrane
from crane_envs.physics.drives import COMMAND, PENDING_JUMP, POSITION, VELOCITY, DriveSpec, profile
from crane_envs.physics.jit import jit
from crane_envs.physics.wind import DRAG_RELAXATION_LIMIT

__all__ = [
    "INPUTS",
    "MAX_SWING",
    "N_OBSERVED",
    "TowerCraneBatch",
    "TowerCraneConfig",
    "TowerCraneModel",
    "observe_towers",
    "step_towers",
]

INPUTS = ("base_x", "base_y", "slew", "trolley", "hoist")
"""The tower crane's actuators, in input order."""

MAX_SWING = math.radians(85.0)
"""Largest swing angle from the vertical the model integrates (rad)."""
_SIN_MAX = math.sin(MAX_SWING)
_COS_MAX = math.cos(MAX_SWING)

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TowerCraneConfig(CraneConfig):
    """Physical configuration of the mobile tower crane.

    Parameters
    ----------
    cable_length : float
        Cable length, m, > 0 (default 1.245 m, the multi-input shaping
        paper's configuration).
    payload_mass : float
        Payload mass, kg, > 0.
    damping_ratio : float
        Swing damping ratio, [0, 1).
    trolley_radius : float
        Initial trolley radius on the jib, m (default 0.8 m).
    slew_angle : float
        Initial jib angle from +x, rad.
    physics_dt : float
        Physics substep, s (default 20 ms; the integrator is second order).
    base, slew, trolley, hoist : DriveSpec
        The drives (travel m/s, slew rad/s).
    radius_limits : tuple of float
        Trolley travel on the jib, m.
    cable_length_limits : tuple of float
        Hoist range, m.
    workspace : tuple of float
        The base may travel within ``[-w, w]`` in x and y for
        ``workspace = (-w, w)``, m.
    gravity : float
        m/s^2.
    """

    cable_length: float = 1.245
    trolley_radius: float = 0.8
    slew_angle: float = 0.0
    physics_dt: float = 0.02
    base: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 1.0))
    slew: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 1.0))
    trolley: DriveSpec = field(default_factory=lambda: DriveSpec(0.3, 0.6))
    hoist: DriveSpec = field(default_factory=lambda: DriveSpec(0.2, 0.5))
    radius_limits: tuple[float, float] = (0.2, 1.5)
    cable_length_limits: tuple[float, float] = (0.3, 2.5)
    workspace: tuple[float, float] = (-3.0, 3.0)

    DRIVES: ClassVar[tuple[str, ...]] = ("base", "slew", "trolley", "hoist")

    def _checked_fields(self) -> dict[str, object]:
        """Check the trolley, the jib's start and the workspace; return their values.

        The trolley's radius within ``radius_limits`` (lengths), the
        workspace within ``±``:data:`~crane_envs.checks.MAX_POSITION` and
        ``cable_length`` within ``cable_length_limits``.
        """
        radius = real("trolley_radius", self.trolley_radius, *LENGTH_RANGE, unit="m")
        rlo, rhi = interval(
            "radius_limits", self.radius_limits, 0.0, LENGTH_RANGE[1], strict=True, unit="m"
        )
        if not rlo <= radius <= rhi:
            raise ValueError(
                f"trolley_radius {radius!r} must lie within radius_limits {(rlo, rhi)!r}"
            )
        lo, hi = self.cable_length_limits
        if not lo <= self.cable_length <= hi:
            raise ValueError(
                f"cable_length {self.cable_length!r} must lie within cable_length_limits "
                f"{self.cable_length_limits!r}"
            )
        return {
            "trolley_radius": radius,
            "slew_angle": real("slew_angle", self.slew_angle, unit="rad"),
            "radius_limits": (rlo, rhi),
            "workspace": interval(
                "workspace", self.workspace, -MAX_POSITION, MAX_POSITION, strict=True, unit="m"
            ),
        }


# ------------------------------------------------------------------ formulas
@jit
def suspension_kinematics(
    bx: float, by: float, bvx: float, bvy: float, pw: float, r: float, rd: float,
    ln: float, lr: float, a_bx: float, a_by: float, a_ps: float, a_r: float, a_l: float,
    c: float, s: float,
) -> tuple[float, float, float, float, float, float, float, float, float]:  # fmt: skip
    """Suspension point position, velocity and acceleration, and the hoist state.

    Returns ``(sx, sy, svx, svy, sax, say, l, l_dot, l_ddot)`` (m, m/s, m/s^2)
    from the drive coordinates, their rates, their accelerations and ``c, s``
    the cosine and sine of the slew angle.
    """
    r_pw = r * pw
    radial = a_r - r_pw * pw
    tangential = 2.0 * rd * pw + r * a_ps
    return (
        bx + r * c,
        by + r * s,
        bvx + rd * c - r_pw * s,
        bvy + rd * s + r_pw * c,
        a_bx + radial * c - tangential * s,
        a_by + radial * s + tangential * c,
        ln,
        lr,
        a_l,
    )


@jit
def beyond_reach(rho2: float, ln: float) -> bool:
    """Whether a payload offset ``rho2 = dx^2 + dy^2`` (m^2) leaves the reach of cable ``ln``.

    The model's reach ends where the swing reaches :data:`MAX_SWING`.
    """
    return rho2 >= (ln * _SIN_MAX) ** 2


@jit
def tension_acceleration(
    px: float, py: float, vx: float, vy: float,
    kin: tuple[float, float, float, float, float, float, float, float, float],
    zeta: float, g: float, air_x: float, air_y: float, drag: float, drag_limit: float,
) -> tuple[bool, float, float]:  # fmt: skip
    r"""Payload's horizontal acceleration (m/s^2) under the exact cable tension (damping, drag).

    ``(px, py)`` and ``(vx, vy)`` are the payload's position and velocity,
    ``kin`` :func:`suspension_kinematics`' result. Returns ``(ok, ax, ay)``,
    ``ok`` False (and zeros) once the swing reaches :data:`MAX_SWING`.
    With ``drag`` (the drag factor per unit payload mass, 1/m) nonzero, the
    wind ``(air_x, air_y)`` (m/s, horizontal) pulls the payload with
    :math:`f = k\,|v_{rel}|\,v_{rel}` per unit mass, :math:`v_{rel}` the
    air's velocity relative to the payload in 3-D (its vertical velocity
    from the cable); the tension then carries :math:`d \cdot f` too
    (:math:`T/m = (\dots + d \cdot f)/l`) and the payload's horizontal
    acceleration adds :math:`f`'s horizontal part. The coefficient :math:`k|v_{rel}|`
    is at most ``drag_limit`` (1/s; :data:`~crane_envs.physics.wind.DRAG_RELAXATION_LIMIT`).
    """
    sx, sy, svx, svy, sax, say, ln, lr, la = kin
    dx, dy, wx, wy = px - sx, py - sy, vx - svx, vy - svy
    rho2 = dx * dx + dy * dy
    if beyond_reach(rho2, ln):
        return False, 0.0, 0.0
    dz = -math.sqrt(ln * ln - rho2)
    dzd = (ln * lr - (dx * wx + dy * wy)) / dz
    num = -g * dz - (dx * sax + dy * say) + wx * wx + wy * wy + dzd * dzd - ln * la - lr * lr
    fx = fy = 0.0
    if drag != 0.0:
        # the payload's vertical velocity is dz's rate: the suspension point stays level
        rx, ry, rz = air_x - vx, air_y - vy, -dzd
        c = min(drag * math.sqrt(rx * rx + ry * ry + rz * rz), drag_limit)
        fx, fy = c * rx, c * ry
        num = num + (dx * fx + dy * fy + dz * (c * rz))
    tm = num / ln
    neg_tm = -tm
    ax = neg_tm * dx / ln
    ay = neg_tm * dy / ln
    if drag != 0.0:
        ax = ax + fx
        ay = ay + fy
    if zeta > 0.0:
        cd = 2.0 * zeta * math.sqrt(g / ln)
        ax = ax - cd * (wx - lr * dx / ln)
        ay = ay - cd * (wy - lr * dy / ln)
    return True, ax, ay


@jit
def tension_change(
    dx: float, dy: float, d_bx: float, d_by: float, d_ps: float, d_r: float, d_l: float,
    c: float, s: float, r: float, ln: float,
) -> float:  # fmt: skip
    r"""Return the change of the tension per unit mass (m/s^2) as the drive accelerations change.

    Same state, drive accelerations changed by ``d_*`` (``INPUTS`` order):
    only the tension's :math:`-(d \cdot \ddot S + l \ddot l)` part changes.
    ``(dx, dy)`` is the payload's offset from the suspension point, ``c, s``
    the slew angle's cosine and sine, ``r`` the radius and ``ln`` the length.
    """
    dsax = d_bx + d_r * c - r * d_ps * s
    dsay = d_by + d_r * s + r * d_ps * c
    return -(dx * dsax + dy * dsay + ln * d_l) / ln


@jit
def cable_impulse(
    dx: float, dy: float, vx: float, vy: float, svx0: float, svy0: float, svx1: float,
    svy1: float, ln: float, lr0: float, lr1: float,
) -> tuple[float, float]:  # fmt: skip
    """Payload velocity after the suspension point's velocity jumps from 0 to 1.

    The payload keeps its velocity except for an impulse along the cable
    that sets the cable's radial rate to the hoist's (``dx, dy``: offset
    from the suspension point, m).
    """
    dz = -math.sqrt(max(ln * ln - dx * dx - dy * dy, 1e-300))
    # the payload's vertical velocity just before the jump (constraint with old rates)
    vz = (ln * lr0 - (dx * (vx - svx0) + dy * (vy - svy0))) / dz
    wx, wy = vx - svx1, vy - svy1
    ux, uy, uz = dx / ln, dy / ln, dz / ln
    lam = lr1 - (wx * ux + wy * uy + vz * uz)
    return vx + lam * ux, vy + lam * uy


@jit
def advance_coordinate(q: float, w: float, a: float, dt: float) -> tuple[float, float]:
    """Drive coordinate and rate after a substep ``dt`` (s) at constant acceleration ``a``."""
    return q + (w + 0.5 * a * dt) * dt, w + a * dt


@jit
def swing_angle_rate(a: float, a_dot: float, h: float, h_dot: float) -> tuple[float, float]:
    """Swing angle ``atan2(a, h)`` (rad) of an offset ``a`` at depth ``h``, and its rate (rad/s)."""
    return math.atan2(a, h), (a_dot * h - a * h_dot) / (a * a + h * h)


# Rows of a TowerCraneBatch's ``observed`` table (one column per crane).
RADIAL, TANGENTIAL, RADIAL_RATE, TANGENTIAL_RATE = 0, 1, 2, 3
AMPLITUDE_RADIAL, AMPLITUDE_TANGENTIAL, COS_SLEW, SIN_SLEW = 4, 5, 6, 7
SUSPENSION_X, SUSPENSION_Y = 8, 9
DX, DY, DZ, WX, WY, DZD = 10, 11, 12, 13, 14, 15
N_OBSERVED = 16

# Columns of the per-crane state a step carries to the next (first-same-as-last).
_HAS_END, _ACC = 0, 1  # 1..5: the last substep's drive accelerations
_END = 6  # 6..14: its end kinematics
_LAST_A = 15  # 15, 16: its end acceleration of the payload
_N_FSAL = 17


@jit
def _observe_from_drives(rows: FloatArray, n: int, i: int, p: FloatArray, v: FloatArray,
                         observed: FloatArray) -> None:  # fmt: skip
    """Relative state of crane ``i`` from its drives and its payload (fresh, or out of reach).

    Past the model's reach (the step that sets ``out_of_reach``, and after)
    the cable is held at :data:`MAX_SWING` so the reported swing and its
    rates stay finite.
    """
    psi, r = rows[2 * n + i, POSITION], rows[3 * n + i, POSITION]
    w, rd = rows[2 * n + i, VELOCITY], rows[3 * n + i, VELOCITY]
    c, s = math.cos(psi), math.sin(psi)
    sx = rows[i, POSITION] + r * c
    sy = rows[n + i, POSITION] + r * s
    svx = rows[i, VELOCITY] + rd * c - r * w * s
    svy = rows[n + i, VELOCITY] + rd * s + r * w * c
    dx, dy, wx, wy = p[i, 0] - sx, p[i, 1] - sy, v[i, 0] - svx, v[i, 1] - svy
    ln, lr = rows[4 * n + i, POSITION], rows[4 * n + i, VELOCITY]
    rho2 = dx * dx + dy * dy
    dz = -math.sqrt(max(ln * ln - rho2, (ln * _COS_MAX) ** 2))
    dzd = (ln * lr - (dx * wx + dy * wy)) / dz
    observed[SUSPENSION_X, i], observed[SUSPENSION_Y, i] = sx, sy
    observed[DX, i], observed[DY, i], observed[DZ, i] = dx, dy, dz
    observed[WX, i], observed[WY, i], observed[DZD, i] = wx, wy, dzd


@jit
def _observe_swing(rows: FloatArray, n: int, i: int, g: float, observed: FloatArray) -> None:
    """Jib-frame swing angles and rates of crane ``i``, and their swing amplitudes."""
    psi, w = rows[2 * n + i, POSITION], rows[2 * n + i, VELOCITY]
    c, s = math.cos(psi), math.sin(psi)
    dx, dy, dz = observed[DX, i], observed[DY, i], observed[DZ, i]
    wx, wy, dzd = observed[WX, i], observed[WY, i], observed[DZD, i]
    a = dx * c + dy * s  # d . e_r
    b = -dx * s + dy * c  # d . e_t
    ad = wx * c + wy * s + w * b
    bd = -wx * s + wy * c - w * a
    h, hd = -dz, -dzd
    radial, radial_rate = swing_angle_rate(a, ad, h, hd)
    tangential, tangential_rate = swing_angle_rate(b, bd, h, hd)
    ln = rows[4 * n + i, POSITION]
    observed[RADIAL, i], observed[TANGENTIAL, i] = radial, tangential
    observed[RADIAL_RATE, i], observed[TANGENTIAL_RATE, i] = radial_rate, tangential_rate
    observed[AMPLITUDE_RADIAL, i] = swing_amplitude_scalar(radial, radial_rate, ln, g)
    observed[AMPLITUDE_TANGENTIAL, i] = swing_amplitude_scalar(tangential, tangential_rate, ln, g)
    observed[COS_SLEW, i], observed[SIN_SLEW, i] = c, s


@jit
def observe_towers(rows: FloatArray, n: int, cranes: NDArray[np.int64], p: FloatArray,
                   v: FloatArray, g: float, observed: FloatArray) -> None:  # fmt: skip
    """Compute the observed figures of ``cranes`` from their drives and payloads (fresh ones)."""
    for i in cranes:
        _observe_from_drives(rows, n, i, p, v, observed)
        _observe_swing(rows, n, i, g, observed)


@jit
def step_towers(
    rows: FloatArray,
    n: int,
    n_substeps: int,
    dt: float,
    p: FloatArray,
    v: FloatArray,
    f: FloatArray,
    space: int,
    g: float,
    zetas: FloatArray,
    masses: FloatArray,
    out_of_reach: NDArray[np.bool_],
    fsal: FloatArray,
    scratch: FloatArray,
    state: FloatArray,
    observed: FloatArray,
    wind: FloatArray,
    wind_index: NDArray[np.int64],
    drag: FloatArray,
) -> None:
    """Advance ``n`` tower cranes ``n_substeps`` substeps of ``dt`` s with their commands held.

    ``rows`` is the drives' table (input-major over ``INPUTS``: drive ``j``
    of crane ``i`` is row ``j * n + i``); ``p``, ``v``, ``f`` (shape
    ``(n, 2)``) are views of the payloads in Chipmunk's memory; ``space``
    the ``cpSpace``'s address; ``g`` gravity (m/s^2), ``zetas`` and
    ``masses`` each crane's damping ratio and payload mass (kg);
    ``out_of_reach`` flags the cranes whose swing reached :data:`MAX_SWING`
    (set here; they are no longer integrated); ``fsal`` (``(n, 17)``) the
    state a step hands to the next; ``scratch`` (``(10, n, n_substeps)``)
    and ``state`` (``(n, 16)``) work arrays; ``observed`` (``(16, n)``)
    receives the figures of the module's rows ``RADIAL``, ...; ``wind``
    (``(n, m, 2)``) holds each crane's wind samples (m/s, one per control
    step, ``wind_index`` the step's, advanced here), interpolated linearly
    within the step, and ``drag`` each crane's drag factor per unit payload
    mass (1/m; zero: no drag, see :func:`tension_acceleration`).

    Velocity Verlet per substep and crane (see the module notes); while the
    drive accelerations hold and nothing jumps, the end of one substep is
    the start of the next (first-same-as-last), and a change of the drive
    accelerations alone corrects the last acceleration by the change of the
    tension.
    """
    last_sample = wind.shape[1] - 1
    drag_limit = DRAG_RELAXATION_LIMIT / dt
    # per crane: 0 live, 1 frozen at the start (out of reach), 2 frozen in this step
    for i in range(n):
        if out_of_reach[i]:
            for j in range(5):
                profile(rows, j * n + i, n_substeps, dt, scratch[2 * j, i], scratch[2 * j + 1, i])
            state[i, 15] = 1.0
            continue
        state[i, 15] = 0.0
        for j in range(5):
            k = j * n + i
            state[i, 2 * j] = rows[k, POSITION]
            state[i, 2 * j + 1] = rows[k, VELOCITY]
            # a still drive commanded to stay still needs no profile
            if rows[k, VELOCITY] != 0.0 or rows[k, COMMAND] != 0.0 or rows[k, PENDING_JUMP] != 0.0:
                profile(rows, k, n_substeps, dt, scratch[2 * j, i], scratch[2 * j + 1, i])
            else:
                for s_ in range(n_substeps):
                    scratch[2 * j, i, s_] = 0.0
                    scratch[2 * j + 1, i, s_] = 0.0
    for sub in range(n_substeps):
        for i in range(n):
            if state[i, 15] != 0.0:
                continue
            bx, bvx, by, bvy = state[i, 0], state[i, 1], state[i, 2], state[i, 3]
            ps, pw, r, rd = state[i, 4], state[i, 5], state[i, 6], state[i, 7]
            ln, lr = state[i, 8], state[i, 9]
            px, py, vx, vy = p[i, 0], p[i, 1], v[i, 0], v[i, 1]
            c, s = math.cos(ps), math.sin(ps)
            a_bx, a_by = scratch[1, i, sub], scratch[3, i, sub]
            a_ps, a_r, a_l = scratch[5, i, sub], scratch[7, i, sub], scratch[9, i, sub]
            j0, j1, j2 = scratch[0, i, sub], scratch[2, i, sub], scratch[4, i, sub]
            j3, j4 = scratch[6, i, sub], scratch[8, i, sub]
            jumped = j0 != 0.0 or j1 != 0.0 or j2 != 0.0 or j3 != 0.0 or j4 != 0.0
            k_d = drag[i]
            zeta = zetas[i]
            wsx = wsy = wex = wey = 0.0
            if k_d != 0.0:  # the wind at the substep's start and end
                k = wind_index[i]
                a0, a1 = wind[i, min(k, last_sample)], wind[i, min(k + 1, last_sample)]
                f0, f1 = sub / n_substeps, (sub + 1) / n_substeps
                wsx, wsy = a0[0] + (a1[0] - a0[0]) * f0, a0[1] + (a1[1] - a0[1]) * f0
                wex, wey = a0[0] + (a1[0] - a0[0]) * f1, a0[1] + (a1[1] - a0[1]) * f1
            if jumped:
                svx0 = bvx + rd * c - r * pw * s
                svy0 = bvy + rd * s + r * pw * c
                lr0 = lr
                bvx += j0
                bvy += j1
                pw += j2
                rd += j3
                lr += j4
                vx, vy = cable_impulse(
                    px - (bx + r * c), py - (by + r * s), vx, vy, svx0, svy0,
                    bvx + rd * c - r * pw * s, bvy + rd * s + r * pw * c, ln, lr0, lr,
                )  # fmt: skip
            ok = True
            if jumped or fsal[i, _HAS_END] == 0.0:
                kin = suspension_kinematics(
                    bx, by, bvx, bvy, pw, r, rd, ln, lr, a_bx, a_by, a_ps, a_r, a_l, c, s
                )
                ok, a0x, a0y = tension_acceleration(
                    px, py, vx, vy, kin, zeta, g, wsx, wsy, k_d, drag_limit
                )
            elif (
                a_bx != fsal[i, _ACC] or a_by != fsal[i, _ACC + 1] or a_ps != fsal[i, _ACC + 2]
                or a_r != fsal[i, _ACC + 3] or a_l != fsal[i, _ACC + 4]
            ):  # fmt: skip
                # same state, new drive accelerations: only the tension's
                # -(d . S'' + l l'') part changes, so correct the last acceleration
                dx, dy = px - fsal[i, _END], py - fsal[i, _END + 1]
                dtm = tension_change(
                    dx, dy,
                    a_bx - fsal[i, _ACC], a_by - fsal[i, _ACC + 1], a_ps - fsal[i, _ACC + 2],
                    a_r - fsal[i, _ACC + 3], a_l - fsal[i, _ACC + 4], c, s, r, ln,
                )  # fmt: skip
                a0x = fsal[i, _LAST_A] - dtm * dx / ln
                a0y = fsal[i, _LAST_A + 1] - dtm * dy / ln
            else:
                a0x, a0y = fsal[i, _LAST_A], fsal[i, _LAST_A + 1]
            if not ok:
                out_of_reach[i] = True
                state[i, 15] = 2.0
                continue
            # advance the drives' coordinates to the end of the substep
            bx, bvx = advance_coordinate(bx, bvx, a_bx, dt)
            by, bvy = advance_coordinate(by, bvy, a_by, dt)
            ps, pw = advance_coordinate(ps, pw, a_ps, dt)
            r, rd = advance_coordinate(r, rd, a_r, dt)
            ln, lr = advance_coordinate(ln, lr, a_l, dt)
            c, s = math.cos(ps), math.sin(ps)
            end = suspension_kinematics(
                bx, by, bvx, bvy, pw, r, rd, ln, lr, a_bx, a_by, a_ps, a_r, a_l, c, s
            )
            for q in range(9):
                fsal[i, _END + q] = end[q]
            hx, hy = vx + 0.5 * a0x * dt, vy + 0.5 * a0y * dt
            px, py = px + hx * dt, py + hy * dt
            # the end acceleration at the predicted velocity (no corrector pass:
            # python -m crane_envs.physics.validate measures the result)
            ok, a1x, a1y = tension_acceleration(
                px,
                py,
                hx + 0.5 * a0x * dt,
                hy + 0.5 * a0y * dt,
                end,
                zeta,
                g,
                wex,
                wey,
                k_d,
                drag_limit,
            )
            state[i, 0], state[i, 1], state[i, 2], state[i, 3] = bx, bvx, by, bvy
            state[i, 4], state[i, 5], state[i, 6], state[i, 7] = ps, pw, r, rd
            state[i, 8], state[i, 9] = ln, lr
            if not ok:
                out_of_reach[i] = True
                state[i, 15] = 2.0
                continue
            v[i, 0], v[i, 1] = hx, hy
            f[i, 0], f[i, 1] = 0.5 * masses[i] * a1x, 0.5 * masses[i] * a1y
            fsal[i, _ACC], fsal[i, _ACC + 1], fsal[i, _ACC + 2] = a_bx, a_by, a_ps
            fsal[i, _ACC + 3], fsal[i, _ACC + 4] = a_r, a_l
            fsal[i, _LAST_A], fsal[i, _LAST_A + 1] = a1x, a1y
            fsal[i, _HAS_END] = 1.0
        # the frozen payloads are no longer integrated: keep their state through the step
        for i in range(n):
            if state[i, 15] != 0.0:
                state[i, 10], state[i, 11] = p[i, 0], p[i, 1]
                state[i, 12], state[i, 13] = v[i, 0], v[i, 1]
                f[i, 0], f[i, 1] = 0.0, 0.0
        space_step(space, dt)
        for i in range(n):
            if state[i, 15] != 0.0:
                p[i, 0], p[i, 1] = state[i, 10], state[i, 11]
                v[i, 0], v[i, 1] = state[i, 12], state[i, 13]
                f[i, 0], f[i, 1] = 0.0, 0.0
    for i in range(n):
        wind_index[i] = wind_index[i] + 1
        if state[i, 15] != 0.0:
            _observe_from_drives(rows, n, i, p, v, observed)
        else:
            sx, sy, svx, svy = (
                fsal[i, _END],
                fsal[i, _END + 1],
                fsal[i, _END + 2],
                fsal[i, _END + 3],
            )
            ln, lr = fsal[i, _END + 6], fsal[i, _END + 7]
            dx, dy, wx, wy = p[i, 0] - sx, p[i, 1] - sy, v[i, 0] - svx, v[i, 1] - svy
            dz = -math.sqrt(ln * ln - dx * dx - dy * dy)
            observed[SUSPENSION_X, i], observed[SUSPENSION_Y, i] = sx, sy
            observed[DX, i], observed[DY, i], observed[DZ, i] = dx, dy, dz
            observed[WX, i], observed[WY, i] = wx, wy
            observed[DZD, i] = (ln * lr - (dx * wx + dy * wy)) / dz
        _observe_swing(rows, n, i, g, observed)


# ------------------------------------------------------------------ the model
class TowerCraneBatch(CraneBatch[TowerCraneConfig]):
    """``n`` tower cranes of one configuration in one Chipmunk space (see the module notes).

    Each payload is a body of a :class:`~crane_envs.physics.chipmunk.RawSpace`
    (no gravity: it acts through the tension); one compiled kernel per
    control step (:func:`step_towers`) advances every crane's drives and
    payload and computes the figures the envs observe, into
    :attr:`observed` (rows ``RADIAL``, ``TANGENTIAL``, ..., one column per
    crane). The native vector env steps a batch of ``num_envs`` cranes; the
    single env, and :class:`TowerCraneModel`, a batch of one.

    Parameters
    ----------
    config : TowerCraneConfig
        Physical configuration (shared).
    n : int
        Number of cranes, >= 1.
    """

    input_names = INPUTS
    SCRATCH_ROWS = 10
    WIND_AXES = 2

    def __init__(self, config: TowerCraneConfig, n: int) -> None:
        super().__init__(config, n)
        cfg = config
        limits = {
            "base_x": (-math.inf, math.inf),
            "base_y": (-math.inf, math.inf),
            "slew": (-math.inf, math.inf),
            "trolley": cfg.radius_limits,
            "hoist": cfg.cable_length_limits,
        }
        specs = {"base_x": cfg.base, "base_y": cfg.base, "slew": cfg.slew}
        specs.update(trolley=cfg.trolley, hoist=cfg.hoist)
        self._set_drives(specs, limits)
        m = cfg.payload_mass
        moment = pymunk.moment_for_circle(m, 0.0, 0.05)
        self.space = RawSpace(
            [m] * self.n, [moment] * self.n, [], (0.0, 0.0), 10, np.zeros((self.n, 2))
        )
        self.out_of_reach = np.zeros(self.n, dtype=bool)
        """Whether each crane's swing reached :data:`MAX_SWING` (it is no longer integrated)."""
        self._fsal = np.zeros((self.n, _N_FSAL))
        self._state = np.zeros((self.n, 16))
        self.observed = np.zeros((N_OBSERVED, self.n))
        """The figures the envs observe, one column per crane (rows ``RADIAL``, ...)."""
        self._place_all()

    # ---------------------------------------------------------------- episode
    def _place(
        self, i: int, start: tuple[float, float] | None, swing: Sequence[float] | None
    ) -> None:
        """Place crane ``i`` (see :meth:`place`): its base at ``start`` (m).

        ``swing`` is the payload's horizontal offset from the suspension point
        and its relative velocity, ``(x, y, x_dot, y_dot)`` (m, m/s).
        """
        base_position = (0.0, 0.0) if start is None else start
        cfg = self.config
        state = [0.0] * 4 if swing is None else real_sequence("swing", swing, 4)
        if any(abs(w) > MAX_RATE for w in state[2:]):
            raise ValueError(f"swing velocities must lie within ±{MAX_RATE:g} m/s, got {swing!r}")
        if math.hypot(state[0], state[1]) >= cfg.cable_length * math.sin(MAX_SWING):
            raise ValueError(f"swing offset must be within the cable's reach, got {swing!r}")
        self.drive_batch.place(
            i,
            [
                base_position[0],
                base_position[1],
                cfg.slew_angle,
                cfg.trolley_radius,
                cfg.cable_length,
            ],
        )
        psi, r = cfg.slew_angle, cfg.trolley_radius
        sx = base_position[0] + r * math.cos(psi)
        sy = base_position[1] + r * math.sin(psi)
        sp = self.space
        sp.set_positions(np.array([[sx + state[0], sy + state[1]]]), [i])
        sp.velocity[i] = (state[2], state[3])
        sp.force[i] = 0.0
        self.out_of_reach[i] = False
        self._fsal[i] = 0.0

    def load(self, i: int, other: TowerCraneBatch, j: int = 0) -> None:
        """Give crane ``i`` the state of crane ``j`` of ``other`` (a fresh, unstepped crane).

        Its plant comes along (the cable length is the hoist drive's; payload
        mass and damping ratio), so ``other`` may be of a configuration that
        differs from this batch's in those (a domain-randomized plant).
        """
        sp, osp = self.space, other.space
        self._load_plant(i, other, j, i)
        sp.set_positions(osp.position[j : j + 1], [i])
        sp.velocity[i] = osp.velocity[j]
        sp.force[i] = 0.0
        self.drive_batch.copy_crane(i, other.drive_batch, j)
        self._load_wind(i, other, j)
        self.out_of_reach[i] = other.out_of_reach[j]
        self._fsal[i] = other._fsal[j]
        self.observed[:, i] = other.observed[:, j]

    def _observe(self, cranes: NDArray[np.int64]) -> None:
        sp = self.space
        observe_towers(
            self.drive_table.rows,
            self.n,
            cranes.astype(np.int64),
            sp.position,
            sp.velocity,
            self.config.gravity,
            self.observed,
        )

    # -------------------------------------------------------------- dynamics
    def _step(self, n_substeps: int, scratch: FloatArray) -> None:
        sp = self.space
        step_towers(
            self.drive_table.rows,
            self.n,
            n_substeps,
            self.dt,
            sp.position,
            sp.velocity,
            sp.force,
            sp.address,
            self.config.gravity,
            self.damping_ratio,
            self.payload_mass,
            self.out_of_reach,
            self._fsal,
            scratch,
            self._state,
            self.observed,
            self.wind_samples,
            self.wind_index,
            self.drag_per_mass,
        )

    # ------------------------------------------------------------ modal model
    def modal_model(self, i: int = 0) -> ModalModel:
        r"""Return crane ``i``'s radial and tangential modes linearized about hanging, jib still.

        Both swing at :math:`\sqrt{g/l}`. Gains (modal coordinate: the jib-frame
        angle, rad) per unit acceleration of each input: radial
        ``[-cos psi, -sin psi, 0, -1, 0] / l``, tangential
        ``[sin psi, -cos psi, -r, 0, 0] / l`` (per m/s^2 for travel, per
        rad/s^2 for slewing, so the slew gain is proportional to r).
        """
        cfg = self.config
        ln = float(self.drives[4].position[i])
        psi, r = float(self.drives[2].position[i]), float(self.drives[3].position[i])
        c, s = math.cos(psi), math.sin(psi)
        gains = np.array(
            [[-c / ln, -s / ln, 0.0, -1.0 / ln, 0.0], [s / ln, -c / ln, -r / ln, 0.0, 0.0]]
        )
        w = math.sqrt(cfg.gravity / ln)
        z = float(self.damping_ratio[i])
        return ModalModel([w, w], [z, z], gains, INPUTS, ("radial", "tangential"))


class TowerCraneModel(OneCrane[TowerCraneConfig]):
    """One tower crane: a :class:`TowerCraneBatch` of one, seen through floats.

    Parameters
    ----------
    config : TowerCraneConfig
        Physical configuration.
    start : tuple of float
        Initial base position (m), default the origin.
    swing : sequence of float
        Initial horizontal offset of the payload from the suspension point and
        its relative velocity, ``(x, y, x_dot, y_dot)`` (m, m/s); default at
        rest hanging.

    Notes
    -----
    Build a new model for every episode. Inputs are ``INPUTS`` in order. If
    the swing reaches :data:`MAX_SWING` the payload stops being integrated
    and :attr:`out_of_reach` is set (the env terminates).
    """

    batch_class = TowerCraneBatch

    def _get(self, row: int) -> float:
        return float(self.batch.observed[row, 0])

    # ------------------------------------------------------------------ state
    @property
    def out_of_reach(self) -> bool:
        """Whether the swing reached :data:`MAX_SWING` (the payload is no longer integrated)."""
        return bool(self.batch.out_of_reach[0])

    @property
    def slew_angle(self) -> float:
        """Jib angle from +x (rad)."""
        return self.drives["slew"].position

    @property
    def trolley_radius(self) -> float:
        """Trolley radius on the jib (m)."""
        return self.drives["trolley"].position

    @property
    def cable_length(self) -> float:
        """Cable length (m)."""
        return self.drives["hoist"].position

    @property
    def base_position(self) -> tuple[float, float]:
        """Base position (m)."""
        return self.drives["base_x"].position, self.drives["base_y"].position

    def suspension(self) -> tuple[float, float]:
        """Horizontal position of the suspension point (m)."""
        return self._get(SUSPENSION_X), self._get(SUSPENSION_Y)

    def suspension_velocity(self) -> tuple[float, float]:
        """Horizontal velocity of the suspension point (m/s), from the drives."""
        d = self.drives
        psi, r = d["slew"].position, d["trolley"].position
        w, rd = d["slew"].velocity, d["trolley"].velocity
        c, s = math.cos(psi), math.sin(psi)
        return (
            d["base_x"].velocity + rd * c - r * w * s,
            d["base_y"].velocity + rd * s + r * w * c,
        )

    def relative_state(self) -> tuple[float, float, float, float, float, float]:
        """Payload offset from the suspension point and its rates, 3-D.

        Returns ``(dx, dy, dz, dx_dot, dy_dot, dz_dot)`` in m and m/s
        (``dz < 0``: below the suspension point).
        """
        g = self._get
        return g(DX), g(DY), g(DZ), g(WX), g(WY), g(DZD)

    def jib_frame_swing(self) -> tuple[float, float, float, float]:
        """Radial and tangential swing angles (rad) and their rates seen from the jib (rad/s)."""
        g = self._get
        return g(RADIAL), g(TANGENTIAL), g(RADIAL_RATE), g(TANGENTIAL_RATE)

    def swing_amplitudes(self) -> tuple[float, float]:
        """Energy-equivalent radial and tangential swing amplitudes (rad)."""
        return self._get(AMPLITUDE_RADIAL), self._get(AMPLITUDE_TANGENTIAL)

    def slew_cos_sin(self) -> tuple[float, float]:
        """Cosine and sine of the slew angle."""
        return self._get(COS_SLEW), self._get(SIN_SLEW)

    def swing_angle(self) -> float:
        """Angle between the cable and the vertical (rad)."""
        dx, dy, dz, *_ = self.relative_state()
        return math.atan2(math.hypot(dx, dy), -dz)

    def swing_energy(self) -> float:
        r"""Swing energy relative to the suspension point (J), hoist rate excluded.

        :math:`\tfrac12 m |v_\perp|^2 + m g (l + d_z)`.
        """
        dx, dy, dz, wx, wy, dzd = self.relative_state()
        ln, lr = self.cable_length, self.drives["hoist"].velocity
        vx, vy, vz = wx - lr * dx / ln, wy - lr * dy / ln, dzd - lr * dz / ln
        m = self.config.payload_mass
        return m * (0.5 * (vx * vx + vy * vy + vz * vz) + self.config.gravity * (ln + dz))

    def payload_position(self) -> tuple[float, float]:
        """Absolute horizontal payload position (m)."""
        p = self.batch.space.position
        return float(p[0, 0]), float(p[0, 1])

    def modal_model(self) -> ModalModel:
        """Return the radial and tangential modes (see :meth:`TowerCraneBatch.modal_model`)."""
        return self.batch.modal_model(0)
