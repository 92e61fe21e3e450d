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

So the horizontal dynamics are those of the exact 3-D pendulum; what the model
neglects is the cable's mass, stretch and sag, the payload's size and
rotation, aerodynamic forces, and any motion of the suspension point's height
(the jib is rigid and level). The numerical error is measured against the
independent 3-D reference (:func:`crane_envs.physics.reference.simulate_spherical_pendulum`)
in ``tests/test_tower_physics.py`` and by ``python -m crane_envs.physics.validate``.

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

Swing is reported in the jib frame: the radial angle
:math:`\operatorname{atan2}(d\cdot e_r, -d_z)` and the tangential angle
:math:`\operatorname{atan2}(d\cdot e_t, -d_z)`, with their rates seen from the
rotating jib. SI units; angles in radians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pymunk
from pymunk._chipmunk import lib as _cp

from crane_envs.modal import ModalModel
from crane_envs.physics import jit
from crane_envs.physics.checks import (
    LENGTH_RANGE,
    MASS_RANGE,
    MAX_POSITION,
    MAX_RATE,
    PHYSICS_DT_RANGE,
    interval,
    real,
    real_sequence,
)
from crane_envs.physics.chipmunk import RawSpace
from crane_envs.physics.drives import Drive, DriveBatch, DriveSpec, all_still
from crane_envs.physics.fastnp import all_true, count_nonzero
from crane_envs.physics.planar import GRAVITY, atan2_array

__all__ = ["TowerCraneBatch", "TowerCraneConfig", "TowerCraneModel"]

INPUTS = ("base_x", "base_y", "slew", "trolley", "hoist")
"""The tower crane's actuators, in input order."""

_get_position = _cp.cpBodyGetPosition
_get_velocity = _cp.cpBodyGetVelocity
_set_velocity = _cp.cpBodySetVelocity
_set_force = _cp.cpBodySetForce
_space_step = _cp.cpSpaceStep

MAX_SWING = math.radians(85.0)
"""Largest swing angle from the vertical the model integrates (rad)."""
_SIN_MAX = math.sin(MAX_SWING)
_COS_MAX = math.cos(MAX_SWING)


@dataclass(frozen=True)
class TowerCraneConfig:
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
    payload_mass: float = 1.0
    damping_ratio: float = 0.0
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
    gravity: float = GRAVITY

    def __post_init__(self) -> None:
        """Check every parameter (errors name the argument); store floats.

        Lengths lie in :data:`~crane_envs.physics.checks.LENGTH_RANGE`, the
        mass in :data:`~crane_envs.physics.checks.MASS_RANGE`, ``physics_dt``
        in :data:`~crane_envs.physics.checks.PHYSICS_DT_RANGE` and the
        workspace within ``±``:data:`~crane_envs.physics.checks.MAX_POSITION`.
        """
        values: dict[str, object] = {
            "cable_length": real("cable_length", self.cable_length, *LENGTH_RANGE, unit="m"),
            "payload_mass": real("payload_mass", self.payload_mass, *MASS_RANGE, unit="kg"),
            "damping_ratio": real("damping_ratio", self.damping_ratio, 0.0, 1.0, high_open=True),
            "trolley_radius": real("trolley_radius", self.trolley_radius, *LENGTH_RANGE, unit="m"),
            "slew_angle": real("slew_angle", self.slew_angle, unit="rad"),
            "physics_dt": real("physics_dt", self.physics_dt, *PHYSICS_DT_RANGE, unit="s"),
            "gravity": real("gravity", self.gravity, 0.0, 1e3, low_open=True, unit="m/s^2"),
            "radius_limits": interval(
                "radius_limits", self.radius_limits, 0.0, LENGTH_RANGE[1], strict=True, unit="m"
            ),
            "cable_length_limits": interval(
                "cable_length_limits",
                self.cable_length_limits,
                *LENGTH_RANGE,
                strict=True,
                unit="m",
            ),
            "workspace": interval(
                "workspace", self.workspace, -MAX_POSITION, MAX_POSITION, strict=True, unit="m"
            ),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)
        if not self.radius_limits[0] <= self.trolley_radius <= self.radius_limits[1]:
            raise ValueError(
                f"trolley_radius {self.trolley_radius!r} must lie within radius_limits "
                f"{self.radius_limits!r}"
            )
        if not self.cable_length_limits[0] <= self.cable_length <= self.cable_length_limits[1]:
            raise ValueError(
                f"cable_length {self.cable_length!r} must lie within cable_length_limits "
                f"{self.cable_length_limits!r}"
            )
        for name in ("base", "slew", "trolley", "hoist"):
            if not isinstance(getattr(self, name), DriveSpec):
                raise TypeError(f"{name} must be a DriveSpec, got {getattr(self, name)!r}")


# The model's formulas, written once over plain arithmetic (with ``sqrt``,
# ``maximum`` and ``atan2`` passed in) so that the single model (floats,
# ``math``) and the batch of a vector env (numpy arrays over the cranes) give
# the same result, bit for bit.
def suspension_kinematics(
    bx: Any, by: Any, bvx: Any, bvy: Any, ps: Any, pw: Any, r: Any, rd: Any, ln: Any, lr: Any,
    acc_in: tuple[Any, ...], c: Any, s: Any,
) -> tuple[Any, ...]:  # fmt: skip
    """Suspension point position, velocity and acceleration, and the hoist state.

    Returns ``(sx, sy, svx, svy, sax, say, l, l_dot, l_ddot)`` (m, m/s, m/s^2)
    from the drive coordinates, their rates, their accelerations ``acc_in``
    and ``c, s`` the cosine and sine of the slew angle ``ps``.
    """
    a_bx, a_by, a_ps, a_r, a_l = acc_in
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


def tension_acceleration(
    dx: Any, dy: Any, wx: Any, wy: Any, rho2: Any, kin: tuple[Any, ...], zeta: float, g: float,
    sqrt: Any,
) -> tuple[Any, Any]:  # fmt: skip
    """Payload's horizontal acceleration (m/s^2) under the exact cable tension (and damping).

    ``(dx, dy)`` and ``(wx, wy)`` are the payload's offset from the suspension
    point and relative velocity, ``rho2 = dx^2 + dy^2`` (within the cable's
    reach), ``kin`` :func:`suspension_kinematics`' result.
    """
    _, _, _, _, sax, say, ln, lr, la = kin
    dz = -sqrt(ln * ln - rho2)
    dzd = (ln * lr - (dx * wx + dy * wy)) / dz
    tm = (-g * dz - (dx * sax + dy * say) + wx * wx + wy * wy + dzd * dzd - ln * la - lr * lr) / ln
    neg_tm = -tm
    ax = neg_tm * dx / ln
    ay = neg_tm * dy / ln
    if zeta > 0.0:
        cd = 2.0 * zeta * sqrt(g / ln)
        ax = ax - cd * (wx - lr * dx / ln)
        ay = ay - cd * (wy - lr * dy / ln)
    return ax, ay


def tension_change(dx: Any, dy: Any, d_acc: Any, c: Any, s: Any, r: Any, ln: Any) -> Any:
    r"""Return the change of the tension per unit mass (m/s^2) as the drive accelerations change.

    Same state, drive accelerations changed by ``d_acc`` (``INPUTS`` order):
    only the tension's :math:`-(d \cdot \ddot S + l \ddot l)` part changes.
    ``(dx, dy)`` is the payload's offset from the suspension point, ``c, s``
    the slew angle's cosine and sine, ``r`` the radius and ``ln`` the length.
    """
    d_bx, d_by, d_ps, d_r, d_l = d_acc
    dsax = d_bx + d_r * c - r * d_ps * s
    dsay = d_by + d_r * s + r * d_ps * c
    return -(dx * dsax + dy * dsay + ln * d_l) / ln


def cable_impulse(
    dx: Any, dy: Any, vx: Any, vy: Any, svx0: Any, svy0: Any, svx1: Any, svy1: Any,
    ln: Any, lr0: Any, lr1: Any, sqrt: Any, maximum: Any,
) -> tuple[Any, Any]:  # fmt: skip
    """Payload velocity after the suspension point's velocity jumps from 0 to 1.

    The payload keeps its velocity except for an impulse along the cable
    that sets the cable's radial rate to the hoist's (``dx, dy``: offset
    from the suspension point, m).
    """
    dz = -sqrt(maximum(ln * ln - dx * dx - dy * dy, 1e-300))
    # the payload's vertical velocity just before the jump (constraint with old rates)
    vz = (ln * lr0 - (dx * (vx - svx0) + dy * (vy - svy0))) / dz
    wx, wy = vx - svx1, vy - svy1
    ux, uy, uz = dx / ln, dy / ln, dz / ln
    lam = lr1 - (wx * ux + wy * uy + vz * uz)
    return vx + lam * ux, vy + lam * uy


def advance_coordinate(q: Any, w: Any, a: Any, dt: Any) -> tuple[Any, Any]:
    """Drive coordinate and rate after a substep ``dt`` (s) at constant acceleration ``a``."""
    return q + (w + 0.5 * a * dt) * dt, w + a * dt


def beyond_reach(rho2: Any, ln: Any) -> Any:
    """Whether a payload offset ``rho2 = dx^2 + dy^2`` (m^2) leaves the reach of cable ``ln``.

    The model's reach ends where the swing reaches :data:`MAX_SWING`.
    """
    return rho2 >= (ln * _SIN_MAX) ** 2


def relative_height(dx: Any, dy: Any, wx: Any, wy: Any, ln: Any, lr: Any, sqrt: Any) -> tuple:
    """Height of the payload below the suspension point and its rate: ``(dz, dz_dot)``."""
    dz = -sqrt(ln * ln - dx * dx - dy * dy)
    return dz, (ln * lr - (dx * wx + dy * wy)) / dz


def jib_components(relative: tuple[Any, ...], c: Any, s: Any, w: Any) -> tuple[Any, ...]:
    """Return the payload's offset along and across the jib, their rates, and its depth.

    ``relative`` is :meth:`TowerCraneModel.relative_state`'s result, ``c, s``
    the cosine and sine of the slew angle and ``w`` its rate. Returns ``(a,
    b, a_dot, b_dot, h, h_dot)``: the offset along the jib (``e_r``) and
    across it (``e_t``, m), their rates in the jib's frame (m/s), and the
    payload's depth below the suspension point and its rate.
    """
    dx, dy, dz, wx, wy, dzd = relative
    a = dx * c + dy * s  # d . e_r
    b = -dx * s + dy * c  # d . e_t
    ad = wx * c + wy * s + w * b
    bd = -wx * s + wy * c - w * a
    return a, b, ad, bd, -dz, -dzd


def swing_angle_rate(a: Any, a_dot: Any, h: Any, h_dot: Any, atan2: Any) -> tuple[Any, Any]:
    """Swing angle ``atan2(a, h)`` (rad) of an offset ``a`` at depth ``h``, and its rate (rad/s)."""
    return atan2(a, h), (a_dot * h - a * h_dot) / (a * a + h * h)


def jib_frame(
    relative: tuple[Any, ...], c: Any, s: Any, w: Any, atan2: Any
) -> tuple[Any, Any, Any, Any]:
    """Radial and tangential swing angles (rad) and rates seen from the jib (rad/s).

    The arguments as for :func:`jib_components`; returns ``(radial,
    tangential, radial_rate, tangential_rate)``.
    """
    a, b, ad, bd, h, hd = jib_components(relative, c, s, w)
    radial, radial_rate = swing_angle_rate(a, ad, h, hd, atan2)
    tangential, tangential_rate = swing_angle_rate(b, bd, h, hd, atan2)
    return radial, tangential, radial_rate, tangential_rate


def _boundaries(drive: Drive, n: int, dt: float):
    """Advance ``drive`` n substeps; return its state at each substep boundary.

    Returns positions ``q`` (n+1), velocities before (``v_left``, n+1) and
    after (``v_right``, n) each boundary's jump, the acceleration of each
    substep (n) and the jumps (n).
    """
    q0, v0 = drive.position, drive.velocity
    if drive.is_still and drive.command == 0.0:
        zeros = [0.0] * n
        return [q0] * (n + 1), [0.0] * (n + 1), zeros, zeros, zeros
    jumps, accels = drive.profile(n, dt)
    q = [q0]
    v_left = [v0]
    v_right = []
    for j, a in zip(jumps, accels, strict=True):
        vr = v_left[-1] + j
        v_right.append(vr)
        q.append(q[-1] + (vr + 0.5 * a * dt) * dt)
        v_left.append(vr + a * dt)
    q[-1] = drive.position  # the drive's own position is authoritative (end stops)
    return q, v_left, v_right, accels, jumps


class TowerCraneModel:
    """A mobile tower crane built in a fresh pymunk :class:`~pymunk.Space`.

    Parameters
    ----------
    config : TowerCraneConfig
        Physical configuration.
    base_position : tuple of float
        Initial base position (m).
    swing : sequence of float
        Initial horizontal offset of the payload from the suspension point and
        its relative velocity, ``(x, y, x_dot, y_dot)`` (m, m/s); default at
        rest hanging.

    Notes
    -----
    Build a new model for every episode. Inputs are ``INPUTS`` in order.
    """

    input_names = INPUTS

    def __init__(
        self,
        config: TowerCraneConfig,
        base_position: tuple[float, float] = (0.0, 0.0),
        swing: Sequence[float] | None = None,
    ) -> None:
        cfg = config
        self.config = cfg
        self.dt = cfg.physics_dt
        self.time = 0.0
        self._g = cfg.gravity
        w = cfg.workspace
        self.drives = {
            "base_x": Drive(cfg.base, base_position[0], -math.inf, math.inf),
            "base_y": Drive(cfg.base, base_position[1], -math.inf, math.inf),
            "slew": Drive(cfg.slew, cfg.slew_angle),
            "trolley": Drive(cfg.trolley, cfg.trolley_radius, *cfg.radius_limits),
            "hoist": Drive(cfg.hoist, cfg.cable_length, *cfg.cable_length_limits),
        }
        self._drive_list = [self.drives[n] for n in INPUTS]
        self._workspace = w
        # the relative state and suspension point, cached from the end of a step
        self._relative: tuple[float, ...] | None = None
        self._suspension: tuple[float, float] | None = None
        state = [0.0] * 4 if swing is None else real_sequence("swing", swing, 4)
        if any(abs(v) > MAX_RATE for v in state[2:]):
            raise ValueError(f"swing velocities must lie within ±{MAX_RATE:g} m/s, got {swing!r}")
        if math.hypot(state[0], state[1]) >= cfg.cable_length * math.sin(MAX_SWING):
            raise ValueError(f"swing offset must be within the cable's reach, got {swing!r}")
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)  # gravity acts along z, through the tension
        m = cfg.payload_mass
        self.payload_body = pymunk.Body(m, pymunk.moment_for_circle(m, 0.0, 0.05))
        sx, sy = self.suspension()
        self.payload_body.position = (sx + state[0], sy + state[1])
        self.payload_body.velocity = (state[2], state[3])
        self.space.add(self.payload_body)
        self._ptr = self.payload_body._body
        self.out_of_reach = False
        self._fsal: tuple = (None, None, None)

        self._frame: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)

    def __getstate__(self) -> dict:
        """Pickle support: the cffi handle is rebuilt from the pymunk body."""
        state = self.__dict__.copy()
        del state["_ptr"]
        return state

    def __setstate__(self, state: dict) -> None:
        """Restore a pickled model."""
        self.__dict__.update(state)
        self._ptr = self.payload_body._body

    # ------------------------------------------------------------------ state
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
        if self._relative is not None and self._suspension is not None:
            return self._suspension
        d = self.drives
        psi, r = d["slew"].position, d["trolley"].position
        return d["base_x"].position + r * math.cos(psi), d["base_y"].position + r * math.sin(psi)

    def suspension_velocity(self) -> tuple[float, float]:
        """Horizontal velocity of the suspension point (m/s)."""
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
        (``dz < 0``: below the suspension point). Cached until the next step.
        """
        if self._relative is not None:
            return self._relative  # type: ignore[return-value]
        p, v = _get_position(self._ptr), _get_velocity(self._ptr)
        sx, sy = self.suspension()
        svx, svy = self.suspension_velocity()
        dx, dy, wx, wy = p.x - sx, p.y - sy, v.x - svx, v.y - svy
        hoist = self.drives["hoist"]
        ln, lr = hoist.position, hoist.velocity
        rho2 = dx * dx + dy * dy
        # within the model's reach (rho < l sin MAX_SWING) the first term is the larger;
        # past it (the step that sets out_of_reach, and after) the cable is held at
        # MAX_SWING so the reported swing and its rates stay finite
        dz = -math.sqrt(max(ln * ln - rho2, (ln * _COS_MAX) ** 2))
        dzd = (ln * lr - (dx * wx + dy * wy)) / dz
        self._relative = (dx, dy, dz, wx, wy, dzd)
        return self._relative

    def jib_frame_swing(self) -> tuple[float, float, float, float]:
        """Radial and tangential swing angles (rad) and their rates seen from the jib (rad/s)."""
        slew = self.drives["slew"]
        psi = slew.position
        return jib_frame(
            self.relative_state(), math.cos(psi), math.sin(psi), slew.velocity, math.atan2
        )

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
        return m * (0.5 * (vx * vx + vy * vy + vz * vz) + self._g * (ln + dz))

    def payload_position(self) -> tuple[float, float]:
        """Absolute horizontal payload position (m)."""
        p = _get_position(self._ptr)
        return float(p.x), float(p.y)

    # -------------------------------------------------------------- dynamics
    def set_commands(self, commands: Sequence[float]) -> None:
        """Velocity commands in ``INPUTS`` order (m/s, m/s, rad/s, m/s, m/s), clipped to speed."""
        if len(commands) != 5:
            raise ValueError(f"commands must hold 5 values, got {len(commands)}")
        for drive, cmd in zip(self._drive_list, commands, strict=True):
            vmax = drive.spec.max_speed
            drive.command = vmax if cmd > vmax else (-vmax if cmd < -vmax else float(cmd))

    def step(self, n_substeps: int) -> None:
        """Advance ``n_substeps`` physics substeps with the commands held.

        If the swing reaches :data:`MAX_SWING` the payload stops being
        integrated and :attr:`out_of_reach` is set (the env terminates).
        """
        dt = self.dt
        n = n_substeps
        if self.out_of_reach:
            for dr in self._drive_list:
                dr.profile(n, dt)
            self._relative = self._suspension = None
            self.time += n * dt
            return
        cos, sin = math.cos, math.sin
        # drive states at the start, then their (jump, acceleration) per substep
        d0, d1, d2, d3, d4 = self._drive_list
        bx, bvx, by, bvy = d0.position, d0.velocity, d1.position, d1.velocity
        ps, pw, r, rd, ln, lr = (
            d2.position,
            d2.velocity,
            d3.position,
            d3.velocity,
            d4.position,
            d4.velocity,
        )
        # a still drive commanded to stay still needs no profile (most of them, often)
        zeros = [0.0] * n
        jbx = abx = jby = aby = jps = aps = jr = ar = jl = al = zeros
        if d0.velocity != 0.0 or d0.command != 0.0 or d0._pending_jump != 0.0:
            jbx, abx = d0.profile(n, dt)
        if d1.velocity != 0.0 or d1.command != 0.0 or d1._pending_jump != 0.0:
            jby, aby = d1.profile(n, dt)
        if d2.velocity != 0.0 or d2.command != 0.0 or d2._pending_jump != 0.0:
            jps, aps = d2.profile(n, dt)
        if d3.velocity != 0.0 or d3.command != 0.0 or d3._pending_jump != 0.0:
            jr, ar = d3.profile(n, dt)
        if d4.velocity != 0.0 or d4.command != 0.0 or d4._pending_jump != 0.0:
            jl, al = d4.profile(n, dt)
        zeta = self.config.damping_ratio
        m = self.config.payload_mass
        ptr = self._ptr
        space_ptr = self.space._space
        accel = self._accel
        kinematics = suspension_kinematics
        p, v = _get_position(ptr), _get_velocity(ptr)
        px, py, vx, vy = p.x, p.y, v.x, v.y
        # first-same-as-last: while the accelerations hold and nothing jumps, the
        # end of one substep is the start of the next
        last_acc_in, end, last_a = self._fsal
        c, s = cos(ps), sin(ps)
        for i in range(n):
            acc_in = (abx[i], aby[i], aps[i], ar[i], al[i])
            j0, j1, j2, j3, j4 = jbx[i], jby[i], jps[i], jr[i], jl[i]
            jumped = j0 != 0.0 or j1 != 0.0 or j2 != 0.0 or j3 != 0.0 or j4 != 0.0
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
                    px - (bx + r * c),
                    py - (by + r * s),
                    vx,
                    vy,
                    svx0,
                    svy0,
                    bvx + rd * c - r * pw * s,
                    bvy + rd * s + r * pw * c,
                    ln,
                    lr0,
                    lr,
                    math.sqrt,
                    max,
                )
            if jumped or end is None:
                kin = kinematics(bx, by, bvx, bvy, ps, pw, r, rd, ln, lr, acc_in, c, s)
                a0 = accel(px, py, vx, vy, kin, zeta)
            elif acc_in != last_acc_in:
                # same state, new drive accelerations: only the tension's
                # -(d . S'' + l l'') part changes, so correct the last acceleration
                a_bx0, a_by0, a_ps0, a_r0, a_l0 = last_acc_in
                d_acc = (
                    abx[i] - a_bx0, aby[i] - a_by0, aps[i] - a_ps0, ar[i] - a_r0, al[i] - a_l0
                )  # fmt: skip
                dx, dy = px - end[0], py - end[1]
                dtm = tension_change(dx, dy, d_acc, c, s, r, ln)
                a0 = (last_a[0] - dtm * dx / ln, last_a[1] - dtm * dy / ln)
            else:
                a0 = last_a
            if a0 is None:
                self.out_of_reach = True
                break
            # advance the drives' coordinates to the end of the substep
            a_bx, a_by, a_ps, a_r, a_l = acc_in
            bx, bvx = advance_coordinate(bx, bvx, a_bx, dt)
            by, bvy = advance_coordinate(by, bvy, a_by, dt)
            ps, pw = advance_coordinate(ps, pw, a_ps, dt)
            r, rd = advance_coordinate(r, rd, a_r, dt)
            ln, lr = advance_coordinate(ln, lr, a_l, dt)
            c, s = cos(ps), sin(ps)
            end = kinematics(bx, by, bvx, bvy, ps, pw, r, rd, ln, lr, acc_in, c, s)
            hx, hy = vx + 0.5 * a0[0] * dt, vy + 0.5 * a0[1] * dt
            px, py = px + hx * dt, py + hy * dt
            # the end acceleration at the predicted velocity (no corrector pass:
            # python -m crane_envs.physics.validate measures the result)
            a1 = accel(px, py, hx + 0.5 * a0[0] * dt, hy + 0.5 * a0[1] * dt, end, zeta)
            if a1 is None:
                self.out_of_reach = True
                break
            _set_velocity(ptr, (hx, hy))
            _set_force(ptr, (0.5 * m * a1[0], 0.5 * m * a1[1]))
            _space_step(space_ptr, dt)
            p, v = _get_position(ptr), _get_velocity(ptr)  # pymunk's state is authoritative
            px, py, vx, vy = p.x, p.y, v.x, v.y
            last_acc_in, last_a = acc_in, a1
        self._fsal = (last_acc_in, end, last_a)
        self._relative = None
        self._suspension = None
        if not self.out_of_reach:
            sx, sy, svx, svy, _, _, ln, lr, _ = end
            dx, dy, wx, wy = px - sx, py - sy, vx - svx, vy - svy
            dz, dzd = relative_height(dx, dy, wx, wy, ln, lr, math.sqrt)
            self._relative = (dx, dy, dz, wx, wy, dzd)
            self._suspension = (sx, sy)
        self.time += n * dt

    def _accel(self, px, py, vx, vy, kin, zeta):
        """Payload's horizontal acceleration (m/s^2) under the exact cable tension.

        Returns None once the swing reaches :data:`MAX_SWING`.
        """
        sx, sy, svx, svy, _, _, ln, _, _ = kin
        dx, dy, wx, wy = px - sx, py - sy, vx - svx, vy - svy
        rho2 = dx * dx + dy * dy
        if beyond_reach(rho2, ln):
            return None
        return tension_acceleration(dx, dy, wx, wy, rho2, kin, zeta, self._g, math.sqrt)

    # ------------------------------------------------------------ modal model
    def modal_model(self) -> ModalModel:
        r"""Return the radial and tangential modes linearized about hanging, jib still.

        Both swing at :math:`\sqrt{g/l}`. Gains (modal coordinate: the jib-frame
        angle, rad) per unit acceleration of each input: radial
        ``[-cos psi, -sin psi, 0, -1, 0] / l``, tangential
        ``[sin psi, -cos psi, -r, 0, 0] / l`` (per m/s^2 for travel, per
        rad/s^2 for slewing, so the slew gain is proportional to r).
        """
        cfg = self.config
        ln = self.cable_length
        psi, r = self.slew_angle, self.trolley_radius
        c, s = math.cos(psi), math.sin(psi)
        gains = np.array(
            [[-c / ln, -s / ln, 0.0, -1.0 / ln, 0.0], [s / ln, -c / ln, -r / ln, 0.0, 0.0]]
        )
        w = math.sqrt(cfg.gravity / ln)
        z = cfg.damping_ratio
        return ModalModel([w, w], [z, z], gains, INPUTS, ("radial", "tangential"))


def _smooth_loop(
    q: Any, w: Any, acc: Any, pos: Any, vel: Any, last_acc: Any, end: Any, last_a: Any,
    c0: Any, s0: Any, dt: float, g: float, zeta: float, sqrt: Any,
    q1: Any, w1: Any, end1: Any, a1: Any, cs1: Any, h: Any, velocity: Any, force: Any,
    half_m: float,
) -> bool:  # fmt: skip
    """:meth:`TowerCraneBatch._smooth_substep` crane by crane, over floats (numba compiles it).

    The arrays as there (``end`` of shape (9, n)); writes the new drive
    coordinates and rates ``q1``, ``w1`` (5, n), end kinematics ``end1``
    (9, n), payload acceleration ``a1`` (2, n), slew cosine and sine ``cs1``
    (2, n), the payload's half-step velocity ``h`` (2, n) and, once every
    crane is within the cable's reach, the bodies' ``velocity`` (``h``) and
    ``force`` (n, 2). Returns False, with no body written,
    if a swing would leave the reach. The branch and formulas are those of
    :meth:`TowerCraneModel.step`'s substep.
    """
    n = q.shape[1]
    for i in range(n):
        a0x, a0y = last_a[0, i], last_a[1, i]
        changed = False
        for k in range(5):
            if acc[k, i] != last_acc[k, i]:
                changed = True
        if changed:
            # same state, new drive accelerations: correct the last acceleration
            ln = q[4, i]
            dx, dy = pos[0, i] - end[0, i], pos[1, i] - end[1, i]
            d_acc = (
                acc[0, i] - last_acc[0, i], acc[1, i] - last_acc[1, i],
                acc[2, i] - last_acc[2, i], acc[3, i] - last_acc[3, i],
                acc[4, i] - last_acc[4, i],
            )  # fmt: skip
            dtm = tension_change(dx, dy, d_acc, c0[i], s0[i], q[3, i], ln)
            a0x, a0y = a0x - dtm * dx / ln, a0y - dtm * dy / ln
        for k in range(5):
            q1[k, i], w1[k, i] = advance_coordinate(q[k, i], w[k, i], acc[k, i], dt)
        ps = q1[2, i]
        c, s = math.cos(ps), math.sin(ps)
        acc_in = (acc[0, i], acc[1, i], acc[2, i], acc[3, i], acc[4, i])
        kin = suspension_kinematics(
            q1[0, i], q1[1, i], w1[0, i], w1[1, i], ps, w1[2, i], q1[3, i], w1[3, i],
            q1[4, i], w1[4, i], acc_in, c, s,
        )  # fmt: skip
        half_x, half_y = 0.5 * a0x * dt, 0.5 * a0y * dt
        hx, hy = vel[0, i] + half_x, vel[1, i] + half_y
        px, py = pos[0, i] + hx * dt, pos[1, i] + hy * dt
        sx, sy, svx, svy = kin[0], kin[1], kin[2], kin[3]
        dx, dy, wx, wy = px - sx, py - sy, hx + half_x - svx, hy + half_y - svy
        rho2 = dx * dx + dy * dy
        if beyond_reach(rho2, kin[6]):
            return False
        ax, ay = tension_acceleration(dx, dy, wx, wy, rho2, kin, zeta, g, sqrt)
        for k in range(9):
            end1[k, i] = kin[k]
        a1[0, i], a1[1, i] = ax, ay
        cs1[0, i], cs1[1, i] = c, s
        h[0, i], h[1, i] = hx, hy
    for i in range(n):
        velocity[i, 0], velocity[i, 1] = h[0, i], h[1, i]
        force[i, 0], force[i, 1] = half_m * a1[0, i], half_m * a1[1, i]
    return True


_LOOP_FORMULAS = (
    advance_coordinate,
    beyond_reach,
    suspension_kinematics,
    tension_acceleration,
    tension_change,
)


def _with_column(rows: tuple[np.ndarray, ...], i: int, values: Sequence[float]) -> tuple:
    """Return copies of the arrays ``rows`` with element ``i`` of each set to ``values``."""
    out = tuple(row.copy() for row in rows)
    for row, value in zip(out, values, strict=True):
        row[i] = value
    return out


class TowerCraneBatch:
    """``n`` tower cranes of one configuration in one Chipmunk space: a vector env's physics.

    Each payload is a body of a :class:`~crane_envs.physics.chipmunk.RawSpace`
    (no shapes, no joints: nothing couples them); the velocity-Verlet
    substep of :meth:`TowerCraneModel.step` runs over numpy arrays with this
    module's shared formulas, taking for each crane the branch the single
    model takes (a jump, a fresh start, new drive accelerations or none), so
    crane ``i`` follows exactly the :class:`TowerCraneModel` it was loaded
    from (:meth:`load`).

    Parameters
    ----------
    config : TowerCraneConfig
        Physical configuration (shared).
    n : int
        Number of cranes, >= 1.
    """

    def __init__(self, config: TowerCraneConfig, n: int) -> None:
        cfg = config
        self.config = cfg
        self.n = int(n)
        self.dt = cfg.physics_dt
        self._g = cfg.gravity
        self.drives = [
            # (TowerCraneModel.step skips the profile of a still drive commanded still)
            DriveBatch(cfg.base, n, skip_still=True),
            DriveBatch(cfg.base, n, skip_still=True),
            DriveBatch(cfg.slew, n, skip_still=True),
            DriveBatch(cfg.trolley, n, *cfg.radius_limits, skip_still=True),
            DriveBatch(cfg.hoist, n, *cfg.cable_length_limits, skip_still=True),
        ]
        m = cfg.payload_mass
        moment = pymunk.moment_for_circle(m, 0.0, 0.05)
        self.space = RawSpace([m] * n, [moment] * n, [], (0.0, 0.0), 10, np.zeros((n, 2)))
        # each drive's top speed for every crane, shape (5, n) (no broadcasting per step)
        self._max_speeds = np.array([np.full(n, d.spec.max_speed) for d in self.drives])
        self._min_speeds = -self._max_speeds
        self.out_of_reach = np.zeros(n, dtype=bool)
        self._has_end = np.zeros(n, dtype=bool)
        self._last_acc = np.zeros((5, n))
        self._end: Any = np.zeros((9, n))
        self._last_a: Any = np.zeros((2, n))
        self._relative: tuple[np.ndarray, ...] = tuple(np.zeros(n) for _ in range(6))
        self._suspension: tuple[np.ndarray, ...] = (np.zeros(n), np.zeros(n))
        self._trig: tuple[np.ndarray, np.ndarray] | None = None

    def load(self, i: int, model: TowerCraneModel) -> None:
        """Give crane ``i`` the state of ``model`` (a freshly built crane, never stepped)."""
        sp = self.space
        p, v = model.payload_body.position, model.payload_body.velocity
        sp.set_positions(np.array([[p.x, p.y]]), [i])
        sp.velocity[i] = (v.x, v.y)
        sp.force[i] = 0.0
        for batch, drive in zip(self.drives, model._drive_list, strict=True):
            batch.load(i, drive)
        self.out_of_reach[i] = model.out_of_reach
        self._has_end[i] = False
        # (copies: the step's arrays may be its first-same-as-last state's too)
        self._relative = _with_column(self._relative, i, model.relative_state())
        self._suspension = _with_column(self._suspension, i, model.suspension())
        self._trig = None

    # ------------------------------------------------------------------ state
    def relative_state(self) -> tuple[np.ndarray, ...]:
        """Each payload's 3-D offset and rates: six arrays of shape (n,), as the single model's."""
        return self._relative

    def suspension(self) -> tuple[np.ndarray, ...]:
        """Horizontal position of each suspension point (m): x and y, shape (n,) each."""
        return self._suspension

    def slew_cos_sin(self) -> tuple[np.ndarray, np.ndarray]:
        """Cosine and sine of each jib's slew angle (computed once per step)."""
        if self._trig is None:
            psi = self.drives[2].position
            self._trig = (np.cos(psi), np.sin(psi))
        return self._trig

    def jib_frame_swing(self) -> tuple[np.ndarray, np.ndarray]:
        """Radial and tangential swing angles and their rates (as the single model's).

        Returns ``(angles, rates)``, shape ``(2, n)`` each: radial first,
        both swings of every crane through :func:`swing_angle_rate` at once.
        """
        c, s = self.slew_cos_sin()
        a, b, ad, bd, h, hd = jib_components(self._relative, c, s, self.drives[2].velocity)
        return swing_angle_rate(np.array([a, b]), np.array([ad, bd]), h, hd, atan2_array)

    def drives_still(self) -> np.ndarray:
        """Whether every drive of each crane is still."""
        return all_still(self.drives)

    def effort(self) -> list[np.ndarray]:
        """Each drive's velocity variation so far, in input order."""
        return [d.velocity_variation for d in self.drives]

    # -------------------------------------------------------------- dynamics
    def set_commands(self, commands: np.ndarray) -> None:
        """Velocity commands, shape ``(5, n)`` in ``INPUTS`` order.

        Clipped to each drive's ``max_speed`` as :meth:`DriveBatch.set_commands`
        does, all five drives in one operation.
        """
        clipped = np.minimum(np.maximum(commands, self._min_speeds), self._max_speeds)
        for drive, row in zip(self.drives, clipped, strict=True):
            drive.command = row

    def _accel(
        self, px: Any, py: Any, vx: Any, vy: Any, kin: tuple[Any, ...]
    ) -> tuple[Any, Any, np.ndarray]:
        """:meth:`TowerCraneModel._accel` of every crane, and where the swing is out of reach."""
        sx, sy, svx, svy, _, _, ln, _, _ = kin
        dx, dy, wx, wy = px - sx, py - sy, vx - svx, vy - svy
        rho2 = dx * dx + dy * dy
        out = beyond_reach(rho2, ln)
        if count_nonzero(out):
            rho2 = np.where(out, 0.0, rho2)
        ax, ay = tension_acceleration(
            dx, dy, wx, wy, rho2, kin, self.config.damping_ratio, self._g, np.sqrt
        )
        return ax, ay, out

    def step(self, n_substeps: int) -> None:
        """Advance every crane ``n_substeps`` substeps (as :meth:`TowerCraneModel.step`).

        The common case (no drive jumps, every crane integrated and past its
        first substep) takes :meth:`_smooth_substep`, with the drive
        coordinates stacked into ``(5, n)`` arrays and no per-crane branch;
        otherwise, from the substep where a swing would leave the cable's
        reach on, :meth:`_general_substeps` selects each crane's branch by masks.
        """
        dt = self.dt
        n = n_substeps
        sp = self.space
        drives = self.drives
        # the drive coordinates at the start (the profiles replace the drives' arrays)
        q = np.array([d.position for d in drives])
        w = np.array([d.velocity for d in drives])
        c, s = self.slew_cos_sin()
        profiles = [d.profile(n, dt) for d in drives]
        self._trig = None  # (the profiles moved the drives)
        frozen = self.out_of_reach.copy()  # cranes no longer integrated
        # the payloads' positions and velocities, shape (2, n) each: x, y
        pos, vel = sp.position.T.copy(), sp.velocity.T.copy()
        last_acc = self._last_acc
        end = self._end  # (9, n) rows: an array or a tuple of arrays
        last_a = self._last_a
        has_end = self._has_end
        i = 0
        if not any(d.jumped for d in drives) and all_true(has_end) and not count_nonzero(frozen):
            while i < n:
                acc = np.array([pr[1][i] for pr in profiles])
                result = self._smooth_substep(q, w, acc, pos, vel, last_acc, end, last_a, c, s)
                if result is None:  # a swing leaves the reach: the masked path takes over
                    break
                q, w, pos, vel, end, last_a, c, s = result
                last_acc = acc
                i += 1
        px, py, vx, vy = pos[0], pos[1], vel[0], vel[1]
        if i < n:
            state = (
                *q, *w, px, py, vx, vy, c, s, last_acc, end, (last_a[0], last_a[1]),
                has_end.copy(), frozen,
            )  # fmt: skip
            px, py, vx, vy, last_acc, end, last_a, has_end, frozen = self._general_substeps(
                i, n, state, profiles
            )
            last_a = np.array(last_a)
        sp.mark_stepped(dt)
        self._end = end
        self._last_acc = np.asarray(last_acc)
        self._last_a = last_a
        self._has_end = has_end
        # the relative state: from the end of the step, or from the drives once out of reach
        sx, sy, svx, svy = end[0], end[1], end[2], end[3]
        lnv, lrv = end[6], end[7]
        dx, dy, wx, wy = px - sx, py - sy, vx - svx, vy - svy
        if count_nonzero(frozen):
            d0, d1, d2, d3, d4 = drives
            cs = frozen
            psi, rr = d2.position, d3.position
            om, rdd = d2.velocity, d3.velocity
            cc, ss = np.cos(psi), np.sin(psi)
            fsx, fsy = d0.position + rr * cc, d1.position + rr * ss
            fsvx = d0.velocity + rdd * cc - rr * om * ss
            fsvy = d1.velocity + rdd * ss + rr * om * cc
            sx, sy = np.where(cs, fsx, sx), np.where(cs, fsy, sy)
            dx, dy = np.where(cs, px - fsx, dx), np.where(cs, py - fsy, dy)
            wx, wy = np.where(cs, vx - fsvx, wx), np.where(cs, vy - fsvy, wy)
            lnv, lrv = np.where(cs, d4.position, lnv), np.where(cs, d4.velocity, lrv)
            rho2 = dx * dx + dy * dy
            dz_out = -np.sqrt(np.maximum(lnv * lnv - rho2, (lnv * _COS_MAX) ** 2))
            # (the frozen cranes' value of this is discarded)
            dz_in = -np.sqrt(np.maximum(lnv * lnv - dx * dx - dy * dy, 0.0))
            dz = np.where(cs, dz_out, dz_in)
            dzd = (lnv * lrv - (dx * wx + dy * wy)) / dz
        else:
            dz, dzd = relative_height(dx, dy, wx, wy, lnv, lrv, np.sqrt)
        self._relative = (dx, dy, dz, wx, wy, dzd)
        self._suspension = (sx, sy)

    def _smooth_substep(
        self, q: np.ndarray, w: np.ndarray, acc: np.ndarray, pos: np.ndarray, vel: np.ndarray,
        last_acc: np.ndarray, end: tuple[Any, ...], last_a: np.ndarray, c: Any, s: Any,
    ) -> tuple[Any, ...] | None:  # fmt: skip
        """One substep of every crane when none jumps, starts afresh or is out of reach.

        ``q``, ``w`` and ``acc`` are the drive coordinates, rates and
        accelerations, shape ``(5, n)`` in ``INPUTS`` order; ``pos``, ``vel``
        and ``last_a`` the payloads' position, velocity and last acceleration,
        shape ``(2, n)`` (x, y); the rest as in :meth:`_general_substeps`.
        Returns the new ``(q, w, pos, vel, end, last_a, c, s)``, or None (with
        nothing changed) if a swing would leave the cable's reach.
        """
        dt = self.dt
        loop = jit.compiled(_smooth_loop, _LOOP_FORMULAS)
        if loop is not None:
            n = self.n
            end_rows = end if isinstance(end, np.ndarray) else np.array(end)
            q1, w1, end1 = np.empty((5, n)), np.empty((5, n)), np.empty((9, n))
            a1, cs1, h = np.empty((2, n)), np.empty((2, n)), np.empty((2, n))
            sp = self.space
            if not loop(
                q, w, acc, pos, vel, last_acc, end_rows, last_a, c, s, dt, self._g,
                self.config.damping_ratio, jit.math_function("sqrt"), q1, w1, end1, a1, cs1, h,
                sp.velocity, sp.force, 0.5 * self.config.payload_mass,
            ):  # fmt: skip
                return None
            _space_step(sp._space, dt)
            return q1, w1, sp.position.T.copy(), sp.velocity.T.copy(), end1, a1, cs1[0], cs1[1]
        a0 = last_a
        differs = acc != last_acc
        if count_nonzero(differs):
            changed = np.logical_or.reduce(differs, axis=0)
            # same state, new drive accelerations: correct the last acceleration
            ln = q[4]
            offset = np.array([pos[0] - end[0], pos[1] - end[1]])
            dtm = tension_change(offset[0], offset[1], acc - last_acc, c, s, q[3], ln)
            corrected = a0 - dtm * offset / ln
            a0 = corrected if all_true(changed) else np.where(changed, corrected, a0)
        # advance the drives' coordinates to the end of the substep
        q, w = advance_coordinate(q, w, acc, dt)
        bx, by, ps, r, ln = q
        bvx, bvy, pw, rd, lr = w
        c, s = np.cos(ps), np.sin(ps)
        new_end = suspension_kinematics(bx, by, bvx, bvy, ps, pw, r, rd, ln, lr, tuple(acc), c, s)
        half = 0.5 * a0 * dt
        h = vel + half
        new_pos = pos + h * dt
        hv = h + half
        a1x, a1y, out = self._accel(new_pos[0], new_pos[1], hv[0], hv[1], new_end)
        if count_nonzero(out):
            return None
        sp = self.space
        a1 = np.array([a1x, a1y])
        sp.velocity[:] = h.T
        np.multiply(0.5 * self.config.payload_mass, a1.T, out=sp.force)
        _space_step(sp._space, dt)
        return q, w, sp.position.T.copy(), sp.velocity.T.copy(), new_end, a1, c, s

    def _general_substeps(
        self, i0: int, n: int, state: tuple[Any, ...], profiles: list[tuple[Any, Any]]
    ) -> tuple[Any, ...]:
        """Substeps ``i0`` to ``n - 1`` with each crane's branch selected by masks.

        ``state`` holds the drive coordinates and rates, the payload's
        position and velocity, the slew angle's cosine and sine, the
        first-same-as-last values (the last drive accelerations, the last
        substep's end kinematics and payload acceleration) and which cranes
        have them, and which are frozen, at the start of substep ``i0``;
        returns ``(px, py, vx, vy, last_acc, end, last_a, has_end, frozen)``.
        """
        dt = self.dt
        sp = self.space
        m = self.config.payload_mass
        p, v = sp.position, sp.velocity
        (
            bx, by, ps, r, ln, bvx, bvy, pw, rd, lr,
            px, py, vx, vy, c, s, last_acc, end, last_a, has_end, frozen,
        ) = state  # fmt: skip
        any_jump = any(d.jumped for d in self.drives)
        for i in range(i0, n):
            acc_in = tuple(pr[1][i] for pr in profiles)
            jumps = [pr[0][i] for pr in profiles]
            jumped = np.zeros(self.n, dtype=bool)
            if any_jump:
                for j in jumps:
                    jumped |= j != 0.0
            if count_nonzero(jumped):
                j0, j1, j2, j3, j4 = jumps
                svx0 = bvx + rd * c - r * pw * s
                svy0 = bvy + rd * s + r * pw * c
                lr0 = lr
                bvx, bvy, pw, rd, lr = bvx + j0, bvy + j1, pw + j2, rd + j3, lr + j4
                ivx, ivy = cable_impulse(
                    px - (bx + r * c), py - (by + r * s), vx, vy, svx0, svy0,
                    bvx + rd * c - r * pw * s, bvy + rd * s + r * pw * c, ln, lr0, lr,
                    np.sqrt, np.maximum,
                )  # fmt: skip
                vx = np.where(jumped, ivx, vx)
                vy = np.where(jumped, ivy, vy)
            fresh = jumped | ~has_end
            changed = np.zeros(self.n, dtype=bool)
            for a_new, a_old in zip(acc_in, last_acc, strict=True):
                changed |= a_new != a_old
            changed &= ~fresh
            a0x, a0y = last_a
            out = np.zeros(self.n, dtype=bool)
            if count_nonzero(fresh):
                kin = suspension_kinematics(bx, by, bvx, bvy, ps, pw, r, rd, ln, lr, acc_in, c, s)
                fx, fy, out0 = self._accel(px, py, vx, vy, kin)
                a0x, a0y = np.where(fresh, fx, a0x), np.where(fresh, fy, a0y)
                out |= fresh & out0
            if count_nonzero(changed):
                # same state, new drive accelerations: correct the last acceleration
                d_acc = [a - b for a, b in zip(acc_in, last_acc, strict=True)]
                dx, dy = px - end[0], py - end[1]
                dtm = tension_change(dx, dy, d_acc, c, s, r, ln)
                a0x = np.where(changed, last_a[0] - dtm * dx / ln, a0x)
                a0y = np.where(changed, last_a[1] - dtm * dy / ln, a0y)
            # advance the drives' coordinates to the end of the substep
            a_bx, a_by, a_ps, a_r, a_l = acc_in
            bx, bvx = advance_coordinate(bx, bvx, a_bx, dt)
            by, bvy = advance_coordinate(by, bvy, a_by, dt)
            ps, pw = advance_coordinate(ps, pw, a_ps, dt)
            r, rd = advance_coordinate(r, rd, a_r, dt)
            ln, lr = advance_coordinate(ln, lr, a_l, dt)
            c, s = np.cos(ps), np.sin(ps)
            new_end = suspension_kinematics(bx, by, bvx, bvy, ps, pw, r, rd, ln, lr, acc_in, c, s)
            hx, hy = vx + 0.5 * a0x * dt, vy + 0.5 * a0y * dt
            nx, ny = px + hx * dt, py + hy * dt
            a1x, a1y, out1 = self._accel(nx, ny, hx + 0.5 * a0x * dt, hy + 0.5 * a0y * dt, new_end)
            out |= out1
            newly = out & ~frozen
            frozen |= out
            live = ~frozen
            if count_nonzero(newly):
                self.out_of_reach |= newly
            keep_p, keep_v = p[frozen].copy(), v[frozen].copy()
            v[:, 0], v[:, 1] = hx, hy
            sp.force[:, 0] = 0.5 * m * a1x
            sp.force[:, 1] = 0.5 * m * a1y
            _space_step(sp._space, dt)
            if count_nonzero(frozen):  # the single model stops integrating them
                p[frozen], v[frozen] = keep_p, keep_v
                sp.force[frozen] = 0.0
            px, py, vx, vy = p[:, 0].copy(), p[:, 1].copy(), v[:, 0].copy(), v[:, 1].copy()
            end = tuple(np.where(live, x, y) for x, y in zip(new_end, end, strict=True))
            last_acc = np.where(live, np.array(acc_in), last_acc)
            last_a = (np.where(live, a1x, last_a[0]), np.where(live, a1y, last_a[1]))
            has_end = has_end | live
        return px, py, vx, vy, last_acc, end, last_a, has_end, frozen
