r"""Planar crane on pymunk: trolley on a rail, cable, payload (vertical plane, gravity).

The suspension point (trolley) is moved by one or two travel drives (an
optional bridge drive carries the trolley along the same axis, so both inputs
excite the swing identically). The payload is a dynamic point mass held by an
inextensible cable, a pymunk :class:`~pymunk.PinJoint`. An optional hook and
rigging (a second dynamic body and pin joint) make a double pendulum with two
modes. An optional hoist drive changes the cable length.

Frame
-----
The pymunk space is the frame of the trolley: the cable hangs from the space's
static body at the origin, and the trolley's acceleration :math:`a_s` enters as
the inertial force :math:`-m a_s` on every body, set as the body's force over
each substep (the space's gravity is :math:`(0, -g)`). The drive model makes
:math:`a_s` piecewise constant per substep (plus velocity jumps for an ideal
drive or an end stop, applied as opposite jumps of the bodies' velocities), so
the trolley's motion enters the dynamics exactly. In an inertial frame the same
motion would need a kinematic trolley body whose velocity is rewritten every
substep, at several times the cost. A force rather than the space's gravity
carries the inertial term so that many cranes, each with its own trolley
acceleration, can share one space (:class:`PlanarCraneBatch`, the native
vector env's physics) and follow exactly the single model.

Numerical scheme
----------------
pymunk (Chipmunk) integrates positions, then velocities, then solves the
constraints with impulses. The pin joints are given ``error_bias = 0``, so
the whole length error left by a substep is removed in the next one, and the
cable's velocity constraint carries the payload along with the hoist: the
joint's ``distance`` set before the substep that starts at :math:`t_i` is the
length at :math:`t_{i+2}` (the constraint's correction shows up in the
position update of the following substep). The single pendulum's space runs
one solver iteration per substep: each body has one constraint, which one
Gauss-Seidel pass (warm-started with the previous impulse) solves; more
iterations change the trajectories only at the level of rounding (about
1e-15 relative over an episode). The double pendulum keeps Chipmunk's 10.
The accuracy at the default
``physics_dt`` of 2 ms is measured in ``tests/test_planar_physics.py``
against :mod:`crane_envs.physics.reference` and closed forms; the error is
first order in ``physics_dt``.

Swing damping is a force on each swinging body, perpendicular to its link,
equal to the generalized force :math:`-C \\dot q` of a damping matrix chosen so
that every mode of the linearized model has exactly the requested damping
ratio (for the single pendulum :math:`F = -2 \\zeta \\sqrt{g/l}\\, m\\, v_t`,
with :math:`v_t` the payload velocity across the cable relative to the
trolley).

Angles are measured from the downward vertical, positive when the body lies at
+x of its suspension point. SI units, y up.
"""

from __future__ import annotations

import contextlib
import functools
import math
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pymunk
from pymunk._chipmunk import ffi as _ffi
from pymunk._chipmunk import lib as _cp

from crane_envs.modal import ModalModel
from crane_envs.physics.checks import (
    LENGTH_RANGE,
    MASS_RANGE,
    MAX_POSITION,
    MAX_RATE,
    PHYSICS_DT_RANGE,
    flag,
    interval,
    real,
    real_sequence,
)
from crane_envs.physics.chipmunk import RawSpace
from crane_envs.physics.drives import Drive, DriveBatch, DriveSpec, all_still

__all__ = [
    "GRAVITY",
    "PlanarCraneBatch",
    "PlanarCraneConfig",
    "PlanarCraneModel",
    "double_pendulum_linearization",
    "modal_decomposition",
    "mode_amplitudes",
]

GRAVITY = 9.81
"""Standard gravity used by every model (m/s^2)."""

# The substep loop calls Chipmunk through pymunk's cffi handles: pymunk's
# ``Space.step`` wrapper adds deferred-removal and callback bookkeeping (unused
# here) that cost more than the physics of one small crane. A test checks that
# this path gives bit-identical results to the public API
# (``PlanarCraneModel(..., public_api=True)``).
_space_step = _cp.cpSpaceStep
_set_velocity = _cp.cpBodySetVelocity
_get_position = _cp.cpBodyGetPosition
_get_velocity = _cp.cpBodyGetVelocity
_set_force = _cp.cpBodySetForce

SOLVER_ITERATIONS = {1: 1, 2: 10}
"""Chipmunk solver iterations per substep for 1 and 2 links (see the module notes)."""


# The model's formulas, written once over plain arithmetic (and the ``sqrt`` /
# ``hypot`` passed in) so that the single model (floats, ``math``) and the
# batch of a vector env (numpy arrays over the cranes) give the same result,
# bit for bit.
def link_rate(dx: Any, dy: Any, dvx: Any, dvy: Any) -> Any:
    """Return a link's angular rate (rad/s) from its offset and relative velocity (m, m/s)."""
    return (dx * dvy - dy * dvx) / (dx * dx + dy * dy)


def hoist_lengths(
    position: Any, velocity: Any, jumps: Any, accels: Any, end: Any, dt: float
) -> list[Any]:
    """Return the cable joint's length before each substep (m), given the hoist's profile.

    ``position`` and ``velocity`` are the hoist's state before the substeps,
    ``jumps`` and ``accels`` its profile, ``end`` the length the last
    substep's correction reaches (the hoist's new position plus its new
    velocity times ``dt``). The joint set before the substep that starts at
    :math:`t_i` holds the length at :math:`t_{i+2}` (see the module notes).
    """
    l_now, r_now = position, velocity
    lengths = []
    for hj, ha in zip(jumps, accels, strict=True):
        r_now = r_now + hj
        l_now = l_now + (r_now + 0.5 * ha * dt) * dt
        r_now = r_now + ha * dt
        lengths.append(l_now)
    return [*lengths[1:], end]


def pendulum_damping_force(
    dx: Any, dy: Any, vx: Any, vy: Any, two_zeta: float, g: float, mass: float, sqrt: Any
) -> tuple[Any, Any]:
    r"""Damping force (N) on a single pendulum's payload at ``(dx, dy)`` moving at ``(vx, vy)``.

    :math:`F = -2\zeta\sqrt{g/r}\, m\, v_t` along the tangent, with
    :math:`v_t` the velocity across the cable (``two_zeta`` is :math:`2\zeta`).
    """
    r2 = dx * dx + dy * dy
    # force along the tangent e_t = (-dy, dx) / r, against the tangential velocity
    vt_over_r = (dx * vy - dy * vx) / r2
    c = two_zeta * sqrt(g / sqrt(r2))
    f = -c * mass * vt_over_r
    return -dy * f, dx * f


def double_pendulum_damping_forces(
    hook: tuple[Any, Any, Any, Any],
    payload: tuple[Any, Any, Any, Any],
    matrix: tuple[Any, ...],
    hypot: Any,
) -> tuple[Any, Any, Any, Any]:
    r"""Damping forces (N) on the hook and the payload: ``(f1x, f1y, f2x, f2y)``.

    ``hook`` and ``payload`` are ``(x, y, vx, vy)`` relative to the trolley;
    ``matrix`` is :func:`_double_pendulum_damping`'s ``C``; the forces are the
    generalized force :math:`-C \dot q` on the link angles.
    """
    c11, c12, c21, c22 = matrix
    x1, y1, v1x, v1y = hook
    x2, y2, v2x, v2y = payload
    d2x, d2y, w2x, w2y = x2 - x1, y2 - y1, v2x - v1x, v2y - v1y
    r1 = hypot(x1, y1)
    r2 = hypot(d2x, d2y)
    q1d = (x1 * v1y - y1 * v1x) / (r1 * r1)
    q2d = (d2x * w2y - d2y * w2x) / (r2 * r2)
    gq1 = -(c11 * q1d + c12 * q2d)
    gq2 = -(c21 * q1d + c22 * q2d)
    # unit tangents e_i = (cos th_i, sin th_i) = (-d_y, d_x) / r
    e1x, e1y = -y1 / r1, x1 / r1
    e2x, e2y = -d2y / r2, d2x / r2
    f2 = gq2 / r2
    f1 = gq1 / r1 - f2 * (e1x * e2x + e1y * e2y)
    return f1 * e1x, f1 * e1y, f2 * e2x, f2 * e2y


@dataclass(frozen=True)
class PlanarCraneConfig:
    """Physical configuration of a planar crane.

    Parameters
    ----------
    cable_length : float
        Cable length from trolley to payload (to the hook with
        ``double_pendulum``), m, > 0.
    payload_mass : float
        Payload mass, kg, > 0.
    damping_ratio : float
        Swing damping ratio of every linear mode, in [0, 1).
    physics_dt : float
        Physics substep, s, > 0 (default 2 ms).
    trolley : DriveSpec
        Trolley travel drive.
    two_drives : bool
        Add a bridge drive carrying the trolley on the same axis (inputs
        ``"bridge"`` then ``"trolley"``).
    bridge : DriveSpec
        Bridge travel drive (used with ``two_drives``).
    trolley_travel : float
        With ``two_drives``: the trolley's travel on the bridge is
        ``[-trolley_travel, trolley_travel]`` m.
    hoist : bool
        Add a hoist drive (input ``"hoist"``, velocity of the cable length,
        m/s, positive pays out).
    hoist_drive : DriveSpec
        Hoist drive.
    cable_length_limits : tuple of float
        Hoist limits (m): the cable length stays within them.
    double_pendulum : bool
        Hook + rigging: a hook of ``hook_mass`` at ``cable_length`` and the
        payload ``rigging_length`` below it.
    hook_mass : float
        Hook mass, kg, > 0.
    rigging_length : float
        Rigging length from hook to payload, m, > 0.
    rail_limits : tuple of float
        The suspension point's allowed x range (m).
    gravity : float
        Gravitational acceleration, m/s^2.
    """

    cable_length: float = 1.0
    payload_mass: float = 1.0
    damping_ratio: float = 0.0
    physics_dt: float = 0.002
    trolley: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 1.0))
    two_drives: bool = False
    bridge: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 1.0))
    trolley_travel: float = 1.0
    hoist: bool = False
    hoist_drive: DriveSpec = field(default_factory=lambda: DriveSpec(0.2, 0.5))
    cable_length_limits: tuple[float, float] = (0.3, 3.0)
    double_pendulum: bool = False
    hook_mass: float = 0.2
    rigging_length: float = 0.3
    rail_limits: tuple[float, float] = (-3.0, 3.0)
    gravity: float = GRAVITY

    def __post_init__(self) -> None:
        """Check every physical parameter (errors name the argument); store floats and bools.

        Lengths lie in :data:`~crane_envs.physics.checks.LENGTH_RANGE`, masses in
        :data:`~crane_envs.physics.checks.MASS_RANGE`, ``physics_dt`` in
        :data:`~crane_envs.physics.checks.PHYSICS_DT_RANGE` and the rail within
        ``±``:data:`~crane_envs.physics.checks.MAX_POSITION`.
        """
        values: dict[str, object] = {
            "cable_length": real("cable_length", self.cable_length, *LENGTH_RANGE, unit="m"),
            "payload_mass": real("payload_mass", self.payload_mass, *MASS_RANGE, unit="kg"),
            "damping_ratio": real("damping_ratio", self.damping_ratio, 0.0, 1.0, high_open=True),
            "physics_dt": real("physics_dt", self.physics_dt, *PHYSICS_DT_RANGE, unit="s"),
            "gravity": real("gravity", self.gravity, 0.0, 1e3, low_open=True, unit="m/s^2"),
            "hook_mass": real("hook_mass", self.hook_mass, *MASS_RANGE, unit="kg"),
            "rigging_length": real("rigging_length", self.rigging_length, *LENGTH_RANGE, unit="m"),
            "trolley_travel": real(
                "trolley_travel", self.trolley_travel, 0.0, MAX_POSITION, low_open=True, unit="m"
            ),
            "cable_length_limits": interval(
                "cable_length_limits",
                self.cable_length_limits,
                *LENGTH_RANGE,
                strict=True,
                unit="m",
            ),
            "rail_limits": interval(
                "rail_limits", self.rail_limits, -MAX_POSITION, MAX_POSITION, strict=True, unit="m"
            ),
            "two_drives": flag("two_drives", self.two_drives),
            "hoist": flag("hoist", self.hoist),
            "double_pendulum": flag("double_pendulum", self.double_pendulum),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)
        lo, hi = self.cable_length_limits
        if self.hoist and not lo <= self.cable_length <= hi:
            raise ValueError(
                f"cable_length {self.cable_length!r} must lie within cable_length_limits "
                f"{self.cable_length_limits!r}"
            )
        for name in ("trolley", "bridge", "hoist_drive"):
            if not isinstance(getattr(self, name), DriveSpec):
                raise TypeError(f"{name} must be a DriveSpec, got {getattr(self, name)!r}")

    @property
    def input_names(self) -> tuple[str, ...]:
        """Actuators in input order: ``bridge`` (two drives), ``trolley``, ``hoist`` (hoist)."""
        names: tuple[str, ...] = ("bridge", "trolley") if self.two_drives else ("trolley",)
        return (*names, "hoist") if self.hoist else names

    @property
    def drive_specs(self) -> dict[str, DriveSpec]:
        """The drive of each input."""
        specs = {"bridge": self.bridge, "trolley": self.trolley, "hoist": self.hoist_drive}
        return {n: specs[n] for n in self.input_names}


_JN_ACC_UNKNOWN = -1
_jn_acc_index: int | None = None


def _pin_joint_impulse_index() -> int:
    """Return where Chipmunk keeps a pin joint's accumulated impulse (``jnAcc``), in doubles.

    The solver warm-starts every substep from each joint's impulse of the
    previous one, so a pickled model continues bit for bit only if that
    impulse comes back too; pymunk neither pickles it nor exposes it (only
    its magnitude, ``PinJoint.impulse``), and its struct is opaque to cffi.
    Chipmunk's ``cpPinJoint`` holds ``anchorA, anchorB, dist, r1, r2, n,
    nMass, jnAcc`` in that order, so this finds a probe joint's anchors and
    distance in its memory and checks the double 12 places on against the
    public ``impulse``. Returns -1 if the layout is not the expected one.
    """
    global _jn_acc_index
    if _jn_acc_index is not None:
        return _jn_acc_index
    space = pymunk.Space()
    space.gravity = (0.3, -9.81)
    body = pymunk.Body(1.0, 1.0)
    body.position = (0.5, -1.0)
    body.velocity = (0.2, 0.1)
    joint = pymunk.PinJoint(space.static_body, body, (0.25, -0.5), (0.75, 0.125))
    joint.distance = 1.125
    space.add(body, joint)
    space.step(0.002)
    words = _ffi.cast("double *", joint._constraint)
    pattern = [0.25, -0.5, 0.75, 0.125, 1.125]
    index = _JN_ACC_UNKNOWN
    for i in range(14):
        if [words[i + k] for k in range(5)] == pattern:
            j = i + 12
            nx, ny = words[j - 3], words[j - 2]
            if (
                words[j] != 0.0
                and abs(words[j]) == joint.impulse
                and abs(nx * nx + ny * ny - 1) < 1e-12
            ):
                index = j
            break
    _jn_acc_index = index
    return index


def _joint_impulses(joints: Sequence[pymunk.PinJoint]) -> list[float] | None:
    """Read each pin joint's accumulated impulse (None if the layout is unknown)."""
    index = _pin_joint_impulse_index()
    if index == _JN_ACC_UNKNOWN:
        return None
    return [float(_ffi.cast("double *", j._constraint)[index]) for j in joints]


def _set_joint_impulses(joints: Sequence[pymunk.PinJoint], impulses: Sequence[float]) -> None:
    """Write back what :func:`_joint_impulses` read (the layout is known then)."""
    index = _pin_joint_impulse_index()
    for joint, value in zip(joints, impulses, strict=True):
        _ffi.cast("double *", joint._constraint)[index] = value


def double_pendulum_linearization(
    cable_length: float,
    rigging_length: float,
    hook_mass: float,
    payload_mass: float,
    gravity: float = GRAVITY,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Linearized mass, stiffness and input matrices of the hook + payload pendulum.

    With :math:`q = (\\theta_1, \\theta_2)` (cable and rigging angles) and the
    suspension point's acceleration :math:`a`:

    .. math::

        M \\ddot q + K q = F a, \\quad
        M = \\begin{bmatrix} (m_1+m_2) l_1^2 & m_2 l_1 l_2 \\\\
                             m_2 l_1 l_2 & m_2 l_2^2 \\end{bmatrix}, \\quad
        K = \\operatorname{diag}((m_1+m_2) g l_1,\\; m_2 g l_2), \\quad
        F = -\\begin{bmatrix} (m_1+m_2) l_1 \\\\ m_2 l_2 \\end{bmatrix}.

    Returns
    -------
    M : ndarray, shape (2, 2)
        kg m^2.
    K : ndarray, shape (2, 2)
        N m (per rad).
    F : ndarray, shape (2,)
        kg m (generalized force per unit suspension acceleration).
    """
    l1, l2, m1, m2, g = cable_length, rigging_length, hook_mass, payload_mass, gravity
    m = np.array([[(m1 + m2) * l1 * l1, m2 * l1 * l2], [m2 * l1 * l2, m2 * l2 * l2]])
    k = np.diag([(m1 + m2) * g * l1, m2 * g * l2])
    f = -np.array([(m1 + m2) * l1, m2 * l2])
    return m, k, f


def _double_pendulum_modes(
    cfg: PlanarCraneConfig, cable_length: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    r"""Frequencies (ascending), mode shapes, modal input gain and damping matrix.

    The damping matrix here is built from the eigenvectors,
    :math:`C = M \Phi\,\mathrm{diag}(2\zeta\omega)\,\Phi^{-1}`; the simulation uses the
    closed form of :func:`_double_pendulum_damping` (a test checks they agree).
    """
    m, k, f = double_pendulum_linearization(
        cable_length, cfg.rigging_length, cfg.hook_mass, cfg.payload_mass, cfg.gravity
    )
    evals, evecs = np.linalg.eig(np.linalg.solve(m, k))
    order = np.argsort(evals.real)
    w2 = evals.real[order]
    phi = evecs.real[:, order]
    # each mode shape scaled so that its larger link angle is +1 rad
    for j in range(2):
        col = phi[:, j]
        phi[:, j] = col / col[np.argmax(np.abs(col))]
    w = np.sqrt(w2)
    phi_inv = np.linalg.inv(phi)
    gain = phi_inv @ np.linalg.solve(m, f)
    c = m @ phi @ np.diag(2.0 * cfg.damping_ratio * w) @ phi_inv
    return w, phi, gain, c


def _double_pendulum_damping(
    cfg: PlanarCraneConfig, cable_length: Any, sqrt: Any = math.sqrt
) -> tuple[Any, ...]:
    r"""Modal damping matrix :math:`C = 2\zeta M (M^{-1}K)^{1/2}` of the linearization, closed form.

    For 2x2 matrices :math:`\sqrt{A} = (A + \omega_1\omega_2 I)/(\omega_1 + \omega_2)`, so
    :math:`C = 2\zeta (K + \omega_1\omega_2 M)/(\omega_1+\omega_2)`, with
    :math:`\omega_1\omega_2 = \sqrt{\det K/\det M}` and
    :math:`(\omega_1+\omega_2)^2 = \operatorname{tr}(M^{-1}K) + 2\omega_1\omega_2`.
    Returns ``(C11, C12, C21, C22)``; every linear mode then has damping ratio zeta.
    """
    l1, l2, m1, m2, g = (
        cable_length,
        cfg.rigging_length,
        cfg.hook_mass,
        cfg.payload_mass,
        cfg.gravity,
    )
    m11, m12, m22 = (m1 + m2) * l1 * l1, m2 * l1 * l2, m2 * l2 * l2
    k11, k22 = (m1 + m2) * g * l1, m2 * g * l2
    det_m = m11 * m22 - m12 * m12
    w1w2 = sqrt(k11 * k22 / det_m)
    w_sum = sqrt((m22 * k11 + m11 * k22) / det_m + 2.0 * w1w2)
    f = 2.0 * cfg.damping_ratio / w_sum
    return f * (k11 + w1w2 * m11), f * w1w2 * m12, f * w1w2 * m12, f * (k22 + w1w2 * m22)


def modal_decomposition(cfg: PlanarCraneConfig, length: float) -> tuple[ModalModel, np.ndarray]:
    """Modal model and mode shapes (columns, in link angles) at cable length ``length`` (m).

    See :meth:`PlanarCraneModel.modal_model` and :meth:`PlanarCraneModel.mode_shapes`.
    """
    names = cfg.input_names
    if cfg.double_pendulum:
        w, phi, gain, _ = _double_pendulum_modes(cfg, length)
        gains = np.zeros((2, len(names)))
        for j, name in enumerate(names):
            if name != "hoist":
                gains[:, j] = gain
        mm = ModalModel(w, [cfg.damping_ratio] * 2, gains, names, ("low", "high"))
        return mm, phi
    w0 = math.sqrt(cfg.gravity / length)
    gains = np.array([[0.0 if n == "hoist" else -1.0 / length for n in names]])
    return ModalModel([w0], [cfg.damping_ratio], gains, names, ("swing",)), np.ones((1, 1))


def mode_amplitudes(
    modal: ModalModel, phi_inv: np.ndarray, angles: Sequence[float], rates: Sequence[float]
) -> np.ndarray:
    """Linear amplitude of each mode's coordinate (rad) from the link angles and rates."""
    eta = phi_inv @ np.asarray(angles)
    eta_dot = phi_inv @ np.asarray(rates)
    return np.sqrt(eta**2 + (eta_dot / modal.frequencies) ** 2)


class PlanarCraneModel:
    """A planar crane built in a fresh pymunk :class:`~pymunk.Space`.

    The space is the frame of the suspension point (the trolley), which the
    drives accelerate along x: the cable is a pin joint to the space's static
    body at the origin, and over each substep every body's force is the
    inertial force :math:`-m a_s` of the trolley's acceleration :math:`a_s`
    (constant over a substep, exactly as the drive model has it); a velocity
    jump of the trolley (ideal drive, end stop) shifts every body's velocity
    by the opposite amount. Absolute positions are the trolley's position
    (from its drives) plus the relative ones.
    Damping acts on velocities relative to each link's suspension point.

    Parameters
    ----------
    config : PlanarCraneConfig
        Physical configuration.
    suspension_x : float
        Initial x of the suspension point (m). With two drives the bridge
        starts there and the trolley at 0 on the bridge.
    swing : sequence of float
        Initial ``(theta, theta_dot)`` (rad, rad/s), or for the double
        pendulum ``(theta1, theta2, theta1_dot, theta2_dot)``; default at rest.
        The trolley starts at rest.
    public_api : bool
        Step through pymunk's public API instead of its cffi handles (slower,
        bit-identical; used by the tests to check the fast path).

    Notes
    -----
    Build a new model for every episode; the ``Space`` is never reused.
    """

    def __init__(
        self,
        config: PlanarCraneConfig,
        suspension_x: float = 0.0,
        swing: Sequence[float] | None = None,
        public_api: bool = False,
    ) -> None:
        cfg = config
        self.config = cfg
        self._public_api = bool(public_api)
        self.dt = cfg.physics_dt
        self.time = 0.0
        self.input_names = cfg.input_names
        specs = cfg.drive_specs
        self.drives: dict[str, Drive] = {}
        if cfg.two_drives:
            self.drives["bridge"] = Drive(specs["bridge"], suspension_x)
            self.drives["trolley"] = Drive(
                specs["trolley"], 0.0, -cfg.trolley_travel, cfg.trolley_travel
            )
        else:
            self.drives["trolley"] = Drive(specs["trolley"], suspension_x)
        self._travel = [self.drives[n] for n in ("bridge", "trolley") if n in self.drives]
        self._hoist: Drive | None = None
        if cfg.hoist:
            lo, hi = cfg.cable_length_limits
            self._hoist = Drive(specs["hoist"], cfg.cable_length, lo, hi)
            self.drives["hoist"] = self._hoist
        self._drive_list = [self.drives[n] for n in self.input_names]

        n = 2 if cfg.double_pendulum else 1
        self.space = pymunk.Space()
        self.space.iterations = SOLVER_ITERATIONS[n]
        self._g = cfg.gravity
        self._frame_acc = 0.0
        self.space.gravity = (0.0, -cfg.gravity)

        state = [0.0] * (2 * n) if swing is None else real_sequence("swing", swing, 2 * n)
        angles, rates = state[:n], state[n:]
        if any(abs(a) >= 0.5 * math.pi for a in angles):
            raise ValueError(f"swing angles must lie within (-90, 90) degrees, got {angles!r}")
        if any(abs(w) > MAX_RATE for w in rates):
            raise ValueError(f"swing rates must lie within ±{MAX_RATE:g} rad/s, got {rates!r}")
        lengths = [cfg.cable_length, cfg.rigging_length][:n]
        masses = [cfg.hook_mass, cfg.payload_mass] if n == 2 else [cfg.payload_mass]
        px = py = vx = vy = 0.0
        self.bodies: list[pymunk.Body] = []
        self.joints: list[pymunk.PinJoint] = []
        parent = self.space.static_body
        for th, om, ln, ms in zip(angles, rates, lengths, masses, strict=True):
            px, py = px + ln * math.sin(th), py - ln * math.cos(th)
            vx, vy = vx + ln * om * math.cos(th), vy + ln * om * math.sin(th)
            body = pymunk.Body(ms, pymunk.moment_for_circle(ms, 0.0, 0.05))
            body.position = (px, py)
            body.velocity = (vx, vy)
            joint = pymunk.PinJoint(parent, body, (0.0, 0.0), (0.0, 0.0))
            joint.error_bias = 0.0
            joint.distance = ln
            self.space.add(body, joint)
            self.bodies.append(body)
            self.joints.append(joint)
            parent = body
        self.payload_body = self.bodies[-1]
        self._neg_masses = [-m for m in masses]
        self._body_ptrs = [b._body for b in self.bodies]
        self._cable = self.joints[0]
        self._damped = cfg.damping_ratio > 0.0
        self._damping_matrix: tuple[float, ...] = ()
        self._damping_length = -1.0

    def __getstate__(self) -> dict:
        """Pickle support: the cffi handles are rebuilt from the pymunk objects.

        pymunk pickles the bodies, the joints and the space's last time step but
        not the joints' accumulated impulses, from which Chipmunk warm-starts
        the next substep's solver; with two chained joints (the double
        pendulum) the solver's result depends on them, so they are saved here
        (see :func:`_pin_joint_impulse_index`).
        """
        state = self.__dict__.copy()
        del state["_body_ptrs"]
        impulses = _joint_impulses(self.joints)
        if impulses is None and len(self.joints) > 1:
            warnings.warn(
                "this pymunk's pin joint layout is unknown: a copy of a double-pendulum "
                "model continues only approximately",
                RuntimeWarning,
                stacklevel=2,
            )
        state["_joint_impulses"] = impulses
        return state

    def __setstate__(self, state: dict) -> None:
        """Restore a pickled model, the joints' accumulated impulses included."""
        state = dict(state)
        impulses = state.pop("_joint_impulses", None)
        self.__dict__.update(state)
        self._body_ptrs = [b._body for b in self.bodies]
        if impulses is not None:
            _set_joint_impulses(self.joints, impulses)

    # ------------------------------------------------------------------ state
    @property
    def suspension_x(self) -> float:
        """X of the suspension point (m)."""
        travel = self._travel
        return travel[0].position if len(travel) == 1 else travel[0].position + travel[1].position

    @property
    def suspension_velocity(self) -> float:
        """Velocity of the suspension point (m/s)."""
        travel = self._travel
        return travel[0].velocity if len(travel) == 1 else travel[0].velocity + travel[1].velocity

    @property
    def suspension_acceleration(self) -> float:
        """Acceleration of the suspension point over the last substep (m/s^2)."""
        return self._frame_acc

    @property
    def cable_length(self) -> float:
        """Current cable length (m)."""
        return self._hoist.position if self._hoist is not None else self.config.cable_length

    @property
    def cable_rate(self) -> float:
        """Current hoist velocity (m/s)."""
        return self._hoist.velocity if self._hoist is not None else 0.0

    def link_state(self) -> tuple[list[float], list[float]]:
        """Angles (rad) and angular rates (rad/s) of each link, cable first.

        Read from the body positions and velocities relative to each link's
        suspension point, so they stay exact for large swings.
        """
        angles, rates = [], []
        sx = sy = svx = svy = 0.0
        for ptr in self._body_ptrs:
            p, v = _get_position(ptr), _get_velocity(ptr)
            x, y, vx, vy = p.x, p.y, v.x, v.y
            dx, dy, dvx, dvy = x - sx, y - sy, vx - svx, vy - svy
            angles.append(math.atan2(dx, -dy))
            rates.append(link_rate(dx, dy, dvx, dvy))
            sx, sy, svx, svy = x, y, vx, vy
        return angles, rates

    def relative_positions(self) -> list[tuple[float, float]]:
        """Position of each body (hook, payload) relative to the suspension point (m)."""
        return [(float(b.position.x), float(b.position.y)) for b in self.bodies]

    def payload_position(self) -> tuple[float, float]:
        """Absolute payload position (m)."""
        p = self.payload_body.position
        return self.suspension_x + float(p.x), float(p.y)

    def payload_velocity(self) -> tuple[float, float]:
        """Absolute payload velocity (m/s)."""
        v = self.payload_body.velocity
        return self.suspension_velocity + float(v.x), float(v.y)

    def swing_energy(self) -> float:
        r"""Swing energy in the trolley frame (J): link-relative kinetic plus potential.

        For the single pendulum, :math:`\\tfrac12 m l^2 \\dot\\theta^2 + m g l (1-\\cos\\theta)`
        (the hoist's radial motion excluded); for the double pendulum the exact
        energy of both bodies relative to the suspension point.
        """
        cfg = self.config
        g = cfg.gravity
        angles, rates = self.link_state()
        if not cfg.double_pendulum:
            lnl = self.cable_length
            return cfg.payload_mass * (
                0.5 * (lnl * rates[0]) ** 2 + g * lnl * (1.0 - math.cos(angles[0]))
            )
        l1, l2 = self.cable_length, cfg.rigging_length
        m1, m2 = cfg.hook_mass, cfg.payload_mass
        t1, t2 = angles
        w1, w2 = rates
        v1x, v1y = l1 * w1 * math.cos(t1), l1 * w1 * math.sin(t1)
        v2x, v2y = v1x + l2 * w2 * math.cos(t2), v1y + l2 * w2 * math.sin(t2)
        kin = 0.5 * m1 * (v1x**2 + v1y**2) + 0.5 * m2 * (v2x**2 + v2y**2)
        y1 = -l1 * math.cos(t1)
        y2 = y1 - l2 * math.cos(t2)
        pot = m1 * g * (y1 + l1) + m2 * g * (y2 + l1 + l2)
        return kin + pot

    # -------------------------------------------------------------- dynamics
    def set_commands(self, commands: Sequence[float]) -> None:
        """Velocity commands, one per input in ``input_names`` order (m/s)."""
        for drive, cmd in zip(self._drive_list, commands, strict=True):
            drive.set_command(cmd)

    def step(self, n_substeps: int) -> None:
        """Advance ``n_substeps`` physics substeps of ``physics_dt`` with the commands held."""
        dt = self.dt
        n = n_substeps
        travel = self._travel
        if len(travel) == 1:
            jumps, accels = travel[0].profile(n, dt)
        else:
            (j1, a1), (j2, a2) = travel[0].profile(n, dt), travel[1].profile(n, dt)
            jumps = [x + y for x, y in zip(j1, j2, strict=True)]
            accels = [x + y for x, y in zip(a1, a2, strict=True)]
        lengths: list[float] | None = None
        if self._hoist is not None:
            hoist = self._hoist
            l_now, r_now = hoist.position, hoist.velocity
            h_jumps, h_accels = hoist.profile(n, dt)
            end = hoist.position + hoist.velocity * dt
            lengths = hoist_lengths(l_now, r_now, h_jumps, h_accels, end, dt)
        space_ptr = self.space._space
        ptrs = self._body_ptrs
        cable = self._cable
        damped = self._damped
        if self._public_api:
            self._step_public(jumps, accels, lengths)
            return
        single = len(ptrs) == 1
        neg_m = self._neg_masses
        for i in range(n):
            jump = jumps[i]
            if jump != 0.0:
                for ptr in ptrs:
                    v = _get_velocity(ptr)
                    _set_velocity(ptr, (v.x - jump, v.y))
            acc = accels[i]
            if lengths is not None:
                cable.distance = lengths[i]
            if damped:
                self._apply_damping(acc)
            elif acc != 0.0:
                # the inertial force of the trolley's acceleration (forces are
                # zero again after every step)
                if single:
                    _set_force(ptrs[0], (neg_m[0] * acc, 0.0))
                else:
                    for ptr, nm in zip(ptrs, neg_m, strict=True):
                        _set_force(ptr, (nm * acc, 0.0))
            _space_step(space_ptr, dt)
        self._frame_acc = accels[-1]
        self.time += n * dt

    def _step_public(
        self, jumps: list[float], accels: list[float], lengths: list[float] | None
    ) -> None:
        """Run the substep loop of :meth:`step` through pymunk's public API only."""
        for i, (jump, acc) in enumerate(zip(jumps, accels, strict=True)):
            if jump != 0.0:
                for body in self.bodies:
                    body.velocity = (body.velocity.x - jump, body.velocity.y)
            if lengths is not None:
                self._cable.distance = lengths[i]
            if self._damped:
                self._apply_damping(acc)
            else:
                for body, nm in zip(self.bodies, self._neg_masses, strict=True):
                    body.force = (nm * acc, 0.0)
            self.space.step(self.dt)
        self._frame_acc = accels[-1]
        self.time += len(accels) * self.dt

    def _apply_damping(self, acc: float) -> None:
        """Set each body's force: the inertial force of ``acc`` plus the swing damping."""
        cfg = self.config
        neg_m = self._neg_masses
        if not cfg.double_pendulum:
            body = self.payload_body
            (dx, dy), (vx, vy) = body.position, body.velocity
            fx, fy = pendulum_damping_force(
                dx, dy, vx, vy, 2.0 * cfg.damping_ratio, cfg.gravity, cfg.payload_mass, math.sqrt
            )
            body.force = (neg_m[0] * acc + fx, fy)
            return
        length = self.cable_length
        if length != self._damping_length:
            self._damping_matrix = _double_pendulum_damping(cfg, length)
            self._damping_length = length
        hook, payload = self.bodies
        (x1, y1), (v1x, v1y) = hook.position, hook.velocity
        (x2, y2), (v2x, v2y) = payload.position, payload.velocity
        f1x, f1y, f2x, f2y = double_pendulum_damping_forces(
            (x1, y1, v1x, v1y), (x2, y2, v2x, v2y), self._damping_matrix, math.hypot
        )
        hook.force = (neg_m[0] * acc + f1x, f1y)
        payload.force = (neg_m[1] * acc + f2x, f2y)

    # ------------------------------------------------------------ modal model
    def modal_decomposition(self) -> tuple[ModalModel, np.ndarray]:
        """Return the modal model and the mode shapes (columns, in link angles) together.

        See :meth:`modal_model` and :meth:`mode_shapes`; one eigen-decomposition.
        """
        return modal_decomposition(self.config, self.cable_length)

    def modal_model(self) -> ModalModel:
        """Return the linearized crane in block-diagonal form at the current cable length.

        Modal coordinates are swing angles (rad): the cable angle for the
        single pendulum; for the double pendulum each mode shape is scaled so
        its larger link angle is 1 rad. Travel inputs (m/s^2) have gains in
        rad/m; the hoist does not excite swing about the hanging equilibrium
        (gain 0).
        """
        return self.modal_decomposition()[0]

    def mode_shapes(self) -> np.ndarray:
        """Mode shapes (columns) in link angles, scaled as in :meth:`modal_model`."""
        return self.modal_decomposition()[1]


def map_float(function: Any, *columns: np.ndarray) -> np.ndarray:
    """Apply a ``math`` function element by element (exactly the scalar model's values).

    numpy's ``hypot`` (the C library's) differs from ``math.hypot`` (CPython's
    own) in the last bit for some inputs, and so may its ``arctan2`` and
    ``arccos`` (see :func:`numpy_matches_math`); the batch models call this
    instead where they must, so that every crane follows the single model
    bit for bit. The columns broadcast against each other (as numpy's own
    functions' arguments do); the result has their broadcast shape.
    """
    if len(columns) > 1 and any(c.shape != columns[0].shape for c in columns):
        columns = tuple(np.broadcast_arrays(*columns))
    shape = columns[0].shape
    lists = [c.ravel().tolist() for c in columns]
    out = np.fromiter(map(function, *lists), dtype=np.float64, count=len(lists[0]))
    return out.reshape(shape) if len(shape) != 1 else out


def _check_sample() -> tuple[np.ndarray, np.ndarray]:
    """Test inputs for :func:`numpy_matches_math`: wide magnitudes, both signs, edges."""
    rng = np.random.default_rng(20261216)
    size = 50_000
    y = rng.standard_normal(size) * 10.0 ** rng.uniform(-6.0, 3.0, size)
    x = rng.standard_normal(size) * 10.0 ** rng.uniform(-6.0, 3.0, size)
    edges = np.array([0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 0.5, -0.5, 1.0 - 1e-16, -1.0 + 1e-16])
    return np.concatenate([y, edges, edges]), np.concatenate([x, edges, edges[::-1]])


@functools.cache
def numpy_matches_math(name: str) -> bool:
    """Whether numpy's ``arctan2`` (``"atan2"``) or ``arccos`` (``"acos"``) is ``math``'s here.

    Where numpy has a SIMD version of the function for this CPU (SVML on
    AVX-512 machines), it differs from ``math``'s (the C library's) in the
    last bit for a few percent of inputs; elsewhere numpy calls the C
    library's function too. Checked once per process on 50 000 inputs over
    wide magnitudes and the edges: any difference and the batch models apply
    ``math``'s function element by element instead (:func:`map_float`).
    """
    y, x = _check_sample()
    if name == "atan2":
        fast, exact = np.arctan2(y, x), map_float(math.atan2, y, x)
    elif name == "acos":
        c = np.concatenate([np.tanh(y), np.linspace(-1.0, 1.0, 10_001)])
        fast, exact = np.arccos(c), map_float(math.acos, c)
    else:
        raise ValueError(f"name must be 'atan2' or 'acos', got {name!r}")
    return bool(np.array_equal(fast.view(np.int64), exact.view(np.int64)))


_ELEMENT_BY_ELEMENT = [False]
"""Whether :func:`maths_element_by_element` is in force (a one-item list: set in place)."""


@contextlib.contextmanager
def maths_element_by_element() -> Iterator[None]:
    """Within the block, apply ``math``'s atan2 and acos element by element, numpy's or not.

    The path the batch models take on CPUs where numpy's functions differ
    from ``math``'s (:func:`numpy_matches_math`), on any machine: to time it
    (``python -m crane_envs.bench --maths-element-by-element``) and test it.
    """
    before = _ELEMENT_BY_ELEMENT[0]
    _ELEMENT_BY_ELEMENT[0] = True
    try:
        yield
    finally:
        _ELEMENT_BY_ELEMENT[0] = before


def atan2_array(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``math.atan2`` element by element (bit for bit): numpy's where it is the same."""
    if not _ELEMENT_BY_ELEMENT[0] and numpy_matches_math("atan2"):
        return np.arctan2(y, x)
    return map_float(math.atan2, y, x)


def acos_array(c: np.ndarray) -> np.ndarray:
    """``math.acos`` element by element (bit for bit), ``-1 <= c <= 1``: numpy's where the same."""
    if not _ELEMENT_BY_ELEMENT[0] and numpy_matches_math("acos"):
        return np.arccos(c)
    return map_float(math.acos, c)


def _hypot(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    return map_float(math.hypot, x, y)


class PlanarCraneBatch:
    """``n`` planar cranes of one configuration in one Chipmunk space: a vector env's physics.

    The cranes share nothing but the space's static body (no shapes, so no
    collisions), and one ``cpSpaceStep`` advances them all. The bodies and
    joints live in a :class:`~crane_envs.physics.chipmunk.RawSpace`, whose
    numpy views let one operation write every crane's inertial force (the
    frame of each crane's own trolley, see the module notes), velocity jump
    and hoist length per substep. The formulas are this module's shared
    functions and the drives are :class:`~crane_envs.physics.drives.DriveBatch`
    es, so crane ``i`` follows exactly the :class:`PlanarCraneModel` it was
    loaded from (:meth:`load`).

    Parameters
    ----------
    config : PlanarCraneConfig
        Physical configuration (shared).
    n : int
        Number of cranes, >= 1.

    Notes
    -----
    Bodies are numbered link-major: body ``link * n + i`` is link ``link``
    (hook or payload) of crane ``i``, and so are the joints.
    """

    def __init__(self, config: PlanarCraneConfig, n: int) -> None:
        cfg = config
        self.config = cfg
        self.n = int(n)
        self.dt = cfg.physics_dt
        self.n_links = 2 if cfg.double_pendulum else 1
        specs = cfg.drive_specs
        drives: dict[str, DriveBatch] = {}
        if cfg.two_drives:
            drives["bridge"] = DriveBatch(specs["bridge"], n)
            drives["trolley"] = DriveBatch(
                specs["trolley"], n, -cfg.trolley_travel, cfg.trolley_travel
            )
        else:
            drives["trolley"] = DriveBatch(specs["trolley"], n)
        self._hoist: DriveBatch | None = None
        if cfg.hoist:
            self._hoist = DriveBatch(specs["hoist"], n, *cfg.cable_length_limits)
            drives["hoist"] = self._hoist
        self.drives = [drives[k] for k in cfg.input_names]
        self._travel = [drives[k] for k in ("bridge", "trolley") if k in drives]
        masses = [cfg.hook_mass, cfg.payload_mass] if self.n_links == 2 else [cfg.payload_mass]
        body_masses = np.repeat(np.array(masses, dtype=float), self.n)
        moments = [pymunk.moment_for_circle(float(m), 0.0, 0.05) for m in body_masses]
        joints = [(-1, i) for i in range(self.n)]
        if self.n_links == 2:
            joints += [(i, self.n + i) for i in range(self.n)]
        self.space = RawSpace(
            body_masses,
            moments,
            joints,
            (0.0, -cfg.gravity),
            SOLVER_ITERATIONS[self.n_links],
            np.zeros((len(body_masses), 2)),
        )
        self._neg_masses = [-m for m in masses]
        self._damped = cfg.damping_ratio > 0.0

    def load(self, i: int, model: PlanarCraneModel) -> None:
        """Give crane ``i`` the state of ``model`` (a freshly built crane, never stepped)."""
        sp = self.space
        n = self.n
        for link, (body, joint) in enumerate(zip(model.bodies, model.joints, strict=True)):
            b = link * n + i
            p, v = body.position, body.velocity
            sp.set_positions(np.array([[p.x, p.y]]), [b])
            sp.velocity[b] = (v.x, v.y)
            sp.force[b] = 0.0
            sp.distance[b] = joint.distance
            sp.impulse[b] = 0.0  # as for a fresh joint
        for batch, drive in zip(self.drives, model._drive_list, strict=True):
            batch.load(i, drive)

    # ------------------------------------------------------------------ state
    @property
    def suspension_x(self) -> np.ndarray:
        """X of each suspension point (m)."""
        travel = self._travel
        return travel[0].position if len(travel) == 1 else travel[0].position + travel[1].position

    @property
    def cable_length(self) -> np.ndarray | float:
        """Each crane's cable length (m); the configuration's (a float) without the hoist."""
        return self._hoist.position if self._hoist is not None else self.config.cable_length

    def link_state(self) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Angles (rad) and rates (rad/s) of each link, cable first (as the single model's)."""
        p, v = self.space.position, self.space.velocity
        n = self.n
        angles, rates = [], []
        sx: Any = 0.0
        sy: Any = 0.0
        svx: Any = 0.0
        svy: Any = 0.0
        for link in range(self.n_links):
            rows = slice(link * n, (link + 1) * n)
            x, y, vx, vy = p[rows, 0], p[rows, 1], v[rows, 0], v[rows, 1]
            if link == 0:  # relative to the trolley at the origin (x - 0.0 is x)
                dx, dy, dvx, dvy = x, y, vx, vy
            else:
                dx, dy, dvx, dvy = x - sx, y - sy, vx - svx, vy - svy
            angles.append(atan2_array(dx, -dy))
            rates.append(link_rate(dx, dy, dvx, dvy))
            sx, sy, svx, svy = x, y, vx, vy
        return angles, rates

    def drives_still(self) -> np.ndarray:
        """Whether every drive of each crane is still."""
        return all_still(self.drives)

    def effort(self) -> list[np.ndarray]:
        """Each drive's velocity variation so far (m/s), in input order."""
        return [d.velocity_variation for d in self.drives]

    # -------------------------------------------------------------- dynamics
    def set_commands(self, commands: np.ndarray) -> None:
        """Velocity commands, shape ``(n_inputs, n)`` (m/s)."""
        for drive, cmd in zip(self.drives, commands, strict=True):
            drive.set_commands(cmd)

    def step(self, n_substeps: int) -> None:
        """Advance every crane ``n_substeps`` substeps (as :meth:`PlanarCraneModel.step`)."""
        dt = self.dt
        n = self.n
        travel = self._travel
        if len(travel) == 1:
            jumps, accels = travel[0].profile(n_substeps, dt)
        else:
            (j1, a1), (j2, a2) = (
                travel[0].profile(n_substeps, dt),
                travel[1].profile(n_substeps, dt),
            )
            jumps, accels = j1 + j2, a1 + a2
        lengths: list[Any] | None = None
        hoist = self._hoist
        if hoist is not None:
            l_now, r_now = hoist.position.copy(), hoist.velocity.copy()
            h_jumps, h_accels = hoist.profile(n_substeps, dt)
            end = hoist.position + hoist.velocity * dt
            lengths = hoist_lengths(l_now, r_now, h_jumps, h_accels, end, dt)
        sp = self.space
        space_ptr = sp._space
        vx = sp.velocity[:, 0]
        fx = sp.force[:, 0]
        distance = sp.distance[:n]
        jumped: list[bool]
        if any(d.jumped for d in travel):
            jumped = np.asarray(jumps.any(axis=1)).tolist()
        else:
            jumped = [False] * n_substeps
        two = self.n_links == 2
        neg_m = self._neg_masses
        matrix: tuple[Any, ...] = ()
        if self._damped and two:
            matrix = _double_pendulum_damping(self.config, self.cable_length, np.sqrt)
        for i in range(n_substeps):
            acc = accels[i]
            if jumped[i]:
                if two:
                    vx[:n] -= jumps[i]
                    vx[n:] -= jumps[i]
                else:
                    vx -= jumps[i]
            if lengths is not None:
                distance[:] = lengths[i]
            if self._damped:
                self._apply_damping(acc, matrix)
            elif two:
                np.multiply(neg_m[0], acc, out=fx[:n])
                np.multiply(neg_m[1], acc, out=fx[n:])
            else:
                np.multiply(neg_m[0], acc, out=fx)
            _space_step(space_ptr, dt)
        sp.mark_stepped(dt)

    def _apply_damping(self, acc: np.ndarray, matrix: tuple[Any, ...]) -> None:
        """Set every body's force: inertial force plus swing damping (as the single model)."""
        cfg = self.config
        sp = self.space
        p, v, f = sp.position, sp.velocity, sp.force
        neg_m = self._neg_masses
        n = self.n
        if self.n_links == 1:
            fx, fy = pendulum_damping_force(
                p[:, 0], p[:, 1], v[:, 0], v[:, 1],
                2.0 * cfg.damping_ratio, cfg.gravity, cfg.payload_mass, np.sqrt,
            )  # fmt: skip
            f[:, 0] = neg_m[0] * acc + fx
            f[:, 1] = fy
            return
        hook = (p[:n, 0], p[:n, 1], v[:n, 0], v[:n, 1])
        payload = (p[n:, 0], p[n:, 1], v[n:, 0], v[n:, 1])
        f1x, f1y, f2x, f2y = double_pendulum_damping_forces(
            hook,
            payload,
            matrix,
            _hypot,
        )
        f[:n, 0] = neg_m[0] * acc + f1x
        f[:n, 1] = f1y
        f[n:, 0] = neg_m[1] * acc + f2x
        f[n:, 1] = f2y
