r"""Planar crane on pymunk: trolley on a rail, cable, payload (vertical plane, gravity).

The suspension point (trolley) is moved by one or two travel drives (an
optional bridge drive carries the trolley along the same axis, so both inputs
excite the swing identically). The payload is a dynamic point mass held by an
inextensible cable, a pin joint of Chipmunk (pymunk's physics engine). An
optional hook and rigging (a second dynamic body and pin joint) make a double
pendulum with two modes. An optional hoist drive changes the cable length.

Frame
-----
The space is the frame of the trolley: the cable hangs from the space's
static body at the origin, and the trolley's acceleration :math:`a_s` enters as
the inertial force :math:`-m a_s` on every body, set as the body's force over
each substep (the space's gravity is :math:`(0, -g)`). The drive model makes
:math:`a_s` piecewise constant per substep (plus velocity jumps for an ideal
drive or an end stop, applied as opposite jumps of the bodies' velocities), so
the trolley's motion enters the dynamics exactly. A force rather than the
space's gravity carries the inertial term so that many cranes, each with its
own trolley acceleration, can share one space.

Numerical scheme
----------------
Chipmunk integrates positions, then velocities, then solves the constraints
with impulses. The pin joints are given ``error_bias = 0``, so the whole
length error left by a substep is removed in the next one, and the cable's
velocity constraint carries the payload along with the hoist: the joint's
``distance`` set before the substep that starts at :math:`t_i` is the length
at :math:`t_{i+2}` (the constraint's correction shows up in the position
update of the following substep). The single pendulum's space runs one
solver iteration per substep: each body has one constraint, which one
Gauss-Seidel pass (warm-started with the previous impulse) solves; more
iterations change the trajectories only at the level of rounding (about
1e-15 relative over an episode). The double pendulum keeps Chipmunk's 10.
The accuracy at the default ``physics_dt`` of 2 ms is measured in
``tests/crane_envs/physics/test_planar_physics.py`` against
:mod:`crane_envs.physics.reference` and closed forms; the error is first
order in ``physics_dt``.

Swing damping is a force on each swinging body, perpendicular to its link,
equal to the generalized force :math:`-C \dot q` of a damping matrix chosen so
that every mode of the linearized model has exactly the requested damping
ratio (for the single pendulum :math:`F = -2 \zeta \sqrt{g/l}\, m\, v_t`,
with :math:`v_t` the payload velocity across the cable relative to the
trolley).

Wind (:mod:`crane_envs.physics.wind`) blows along the rail and pulls the
payload (not the hook) with the drag :func:`payload_drag` of the air's
velocity relative to the payload's absolute one (its vertical velocity
included), computed at each substep's start from the body's velocity, the
trolley's and the wind interpolated within the control step; in calm air
no drag is applied.

One implementation
------------------
:class:`PlanarCraneBatch` is the model: ``n`` cranes of one configuration in
one Chipmunk space (a :class:`~crane_envs.physics.chipmunk.RawSpace`; the
cranes share no body and have no shapes, so nothing couples them), stepped by
one compiled kernel per control step (:func:`step_cranes`: the drives'
profiles, every substep's velocity jumps, forces and hoist lengths, and
Chipmunk's ``cpSpaceStep``), which then computes every crane's link angles,
rates and swing amplitude (:func:`observe_cranes`). The native vector env
steps a batch of ``num_envs`` cranes; the single env, and
:class:`PlanarCraneModel`, a batch of one. So crane ``i`` of a vector env
follows the single env exactly because it runs the same code.

Angles are measured from the downward vertical, positive when the body lies at
+x of its suspension point. SI units, y up.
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
    MASS_RANGE,
    MAX_POSITION,
    MAX_RATE,
    flag,
    interval,
    real,
    real_sequence,
)
from crane_envs.metrics import swing_amplitude_scalar
from crane_envs.modal import ModalModel
from crane_envs.physics.chipmunk import RawSpace, space_step
from crane_envs.physics.crane import GRAVITY, CraneBatch, CraneConfig, FirstCrane, OneCrane
from crane_envs.physics.drives import POSITION, VELOCITY, DriveSpec, profile
from crane_envs.physics.jit import jit
from crane_envs.physics.wind import DRAG_RELAXATION_LIMIT

__all__ = [
    "GRAVITY",
    "PlanarCraneBatch",
    "PlanarCraneConfig",
    "PlanarCraneModel",
    "double_pendulum_damping",
    "double_pendulum_linearization",
    "modal_damping_matrix",
    "modal_decomposition",
    "mode_amplitudes",
    "observe_cranes",
    "payload_drag",
    "step_cranes",
]

SOLVER_ITERATIONS = {1: 1, 2: 10}
"""Chipmunk solver iterations per substep for 1 and 2 links (see the module notes)."""

FloatArray = NDArray[np.float64]


# ------------------------------------------------------------------ formulas
@jit
def link_rate(dx: float, dy: float, dvx: float, dvy: float) -> float:
    """Return a link's angular rate (rad/s) from its offset and relative velocity (m, m/s)."""
    return (dx * dvy - dy * dvx) / (dx * dx + dy * dy)


@jit
def payload_drag(
    air: float, vx: float, vy: float, factor: float, limit: float
) -> tuple[float, float]:
    r"""Drag (N) on a payload moving at ``(vx, vy)`` (m/s, absolute) in a wind ``air`` along x.

    :math:`F = k\,|v_{rel}|\,v_{rel}` with :math:`v_{rel} = (w - v_x, -v_y)` and
    ``factor`` :math:`k = \tfrac12 \rho C_d A` (kg/m; :mod:`crane_envs.physics.wind`),
    its coefficient :math:`k|v_{rel}|` at most ``limit`` (kg/s; see
    :data:`~crane_envs.physics.wind.DRAG_RELAXATION_LIMIT`).
    """
    rx, ry = air - vx, -vy
    c = min(factor * math.sqrt(rx * rx + ry * ry), limit)
    return c * rx, c * ry


@jit
def pendulum_damping_force(
    dx: float, dy: float, vx: float, vy: float, two_zeta: float, g: float, mass: float
) -> tuple[float, float]:
    r"""Damping force (N) on a single pendulum's payload at ``(dx, dy)`` moving at ``(vx, vy)``.

    :math:`F = -2\zeta\sqrt{g/r}\, m\, v_t` along the tangent, with
    :math:`v_t` the velocity across the cable (``two_zeta`` is :math:`2\zeta`).
    """
    r2 = dx * dx + dy * dy
    # force along the tangent e_t = (-dy, dx) / r, against the tangential velocity
    vt_over_r = (dx * vy - dy * vx) / r2
    c = two_zeta * math.sqrt(g / math.sqrt(r2))
    f = -c * mass * vt_over_r
    return -dy * f, dx * f


@jit
def double_pendulum_damping(
    cable_length: float,
    rigging_length: float,
    hook_mass: float,
    payload_mass: float,
    gravity: float,
    damping_ratio: float,
) -> tuple[float, float, float, float]:
    r"""Modal damping matrix :math:`C = 2\zeta M (M^{-1}K)^{1/2}` of the linearization, closed form.

    For 2x2 matrices :math:`\sqrt{A} = (A + \omega_1\omega_2 I)/(\omega_1 + \omega_2)`, so
    :math:`C = 2\zeta (K + \omega_1\omega_2 M)/(\omega_1+\omega_2)`, with
    :math:`\omega_1\omega_2 = \sqrt{\det K/\det M}` and
    :math:`(\omega_1+\omega_2)^2 = \operatorname{tr}(M^{-1}K) + 2\omega_1\omega_2`.
    Returns ``(C11, C12, C21, C22)``; every linear mode then has damping ratio zeta.
    """
    l1, l2, m1, m2, g = cable_length, rigging_length, hook_mass, payload_mass, gravity
    m11, m12, m22 = (m1 + m2) * l1 * l1, m2 * l1 * l2, m2 * l2 * l2
    k11, k22 = (m1 + m2) * g * l1, m2 * g * l2
    det_m = m11 * m22 - m12 * m12
    w1w2 = math.sqrt(k11 * k22 / det_m)
    w_sum = math.sqrt((m22 * k11 + m11 * k22) / det_m + 2.0 * w1w2)
    f = 2.0 * damping_ratio / w_sum
    return f * (k11 + w1w2 * m11), f * w1w2 * m12, f * w1w2 * m12, f * (k22 + w1w2 * m22)


@jit
def double_pendulum_damping_forces(
    x1: float, y1: float, v1x: float, v1y: float,
    x2: float, y2: float, v2x: float, v2y: float,
    c11: float, c12: float, c21: float, c22: float,
) -> tuple[float, float, float, float]:  # fmt: skip
    r"""Damping forces (N) on the hook and the payload: ``(f1x, f1y, f2x, f2y)``.

    ``(x1, y1, v1x, v1y)`` and ``(x2, y2, v2x, v2y)`` are the hook's and the
    payload's positions and velocities relative to the trolley; ``C`` is
    :func:`double_pendulum_damping`'s; the forces are the generalized force
    :math:`-C \dot q` on the link angles.
    """
    d2x, d2y, w2x, w2y = x2 - x1, y2 - y1, v2x - v1x, v2y - v1y
    # (no hypot: the C library's, which compiled code calls, is not CPython's)
    r1 = math.sqrt(x1 * x1 + y1 * y1)
    r2 = math.sqrt(d2x * d2x + d2y * d2y)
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
class PlanarCraneConfig(CraneConfig):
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

    trolley: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 1.0))
    two_drives: bool = False
    bridge: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 1.0))
    trolley_travel: float = 1.0
    hoist: bool = False
    hoist_drive: DriveSpec = field(default_factory=lambda: DriveSpec(0.2, 0.5))
    double_pendulum: bool = False
    hook_mass: float = 0.2
    rigging_length: float = 0.3
    rail_limits: tuple[float, float] = (-3.0, 3.0)

    DRIVES: ClassVar[tuple[str, ...]] = ("trolley", "bridge", "hoist_drive")

    def _checked_fields(self) -> dict[str, object]:
        """Check the hook, rigging, trolley travel, rail and the options; return their values.

        The hook and rigging as the payload and the cable, the trolley's
        travel up to, and the rail within, ``±``:data:`~crane_envs.checks.MAX_POSITION`;
        with the hoist, ``cable_length`` within ``cable_length_limits``.
        """
        hoist = flag("hoist", self.hoist)
        lo, hi = self.cable_length_limits
        if hoist and not lo <= self.cable_length <= hi:
            raise ValueError(
                f"cable_length {self.cable_length!r} must lie within cable_length_limits "
                f"{self.cable_length_limits!r}"
            )
        return {
            "hook_mass": real("hook_mass", self.hook_mass, *MASS_RANGE, unit="kg"),
            "rigging_length": real("rigging_length", self.rigging_length, *LENGTH_RANGE, unit="m"),
            "trolley_travel": real(
                "trolley_travel", self.trolley_travel, 0.0, MAX_POSITION, low_open=True, unit="m"
            ),
            "rail_limits": interval(
                "rail_limits", self.rail_limits, -MAX_POSITION, MAX_POSITION, strict=True, unit="m"
            ),
            "two_drives": flag("two_drives", self.two_drives),
            "hoist": hoist,
            "double_pendulum": flag("double_pendulum", self.double_pendulum),
        }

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


def modal_damping_matrix(cfg: PlanarCraneConfig, cable_length: float) -> np.ndarray:
    r"""Damping matrix :math:`C = M \Phi\,\mathrm{diag}(2\zeta\omega)\,\Phi^{-1}` (2, 2).

    The double pendulum's damping built from its eigenvectors, the check of
    the closed form :func:`double_pendulum_damping` the simulation uses.
    """
    return _double_pendulum_modes(cfg, cable_length)[3]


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


# ------------------------------------------------------------------ kernels
@jit
def step_cranes(
    rows: FloatArray,
    n: int,
    n_substeps: int,
    dt: float,
    travel: tuple[int, int],
    hoist: int,
    position: FloatArray,
    velocity: FloatArray,
    force: FloatArray,
    distance: FloatArray,
    n_links: int,
    params: tuple[float, float, float],
    zetas: FloatArray,
    payload_masses: FloatArray,
    fixed_lengths: FloatArray,
    space: int,
    scratch: FloatArray,
    damping: FloatArray,
    frame_acc: FloatArray,
    wind: FloatArray,
    wind_index: NDArray[np.int64],
    drag: FloatArray,
) -> None:
    """Advance ``n`` planar cranes ``n_substeps`` substeps of ``dt`` s with their commands held.

    ``rows`` is the drives' table (input-major: drive ``j`` of crane ``i`` is
    row ``j * n + i``), ``travel`` the indices of the travel inputs (the
    second -1 with one drive), ``hoist`` the hoist's input (-1 without);
    ``position``, ``velocity``, ``force`` (shape ``(n_links * n, 2)``) and
    ``distance`` (``(n_links * n,)``) are views of the bodies and joints in
    Chipmunk's memory, link-major (body ``link * n + i``); ``params``
    ``(g, hook_mass, rigging_length)`` (shared), ``zetas``, ``payload_masses``
    and ``fixed_lengths`` each crane's damping ratio, payload mass (kg) and
    cable length without a hoist (m); ``space`` the ``cpSpace``'s
    address, ``scratch`` a work array of shape ``(5, n, n_substeps)``,
    ``damping`` one of shape ``(n, 4)`` (the double pendulum's damping
    matrices) and ``frame_acc`` receives each trolley's acceleration over the
    last substep (m/s^2). ``wind`` (``(n, m, 1)``) holds each crane's wind
    samples along the rail (m/s, one per control step, ``wind_index`` the
    step's; advanced here) and ``drag`` each crane's drag factor per unit
    payload mass (1/m): a crane with a nonzero one feels the drag
    :func:`payload_drag` at each substep's start, with the wind interpolated
    linearly within the control step; ``scratch`` then has 6 rows (the last
    receives the trolley's velocity at each substep's start).
    """
    g, hook_mass, rigging_length = params
    jumps, accels, lengths = scratch[0], scratch[1], scratch[2]
    pj, pa = scratch[3], scratch[4]
    t0, t1 = travel
    last_sample = wind.shape[1] - 1
    for i in range(n):
        if drag[i] != 0.0:  # the trolley's velocity before the step, for the drag
            v0 = rows[t0 * n + i, VELOCITY]
            scratch[5, i, 0] = v0 if t1 < 0 else v0 + rows[t1 * n + i, VELOCITY]
        profile(rows, t0 * n + i, n_substeps, dt, jumps[i], accels[i])
        if t1 >= 0:
            profile(rows, t1 * n + i, n_substeps, dt, pj[i], pa[i])
            for s in range(n_substeps):
                jumps[i, s] = jumps[i, s] + pj[i, s]
                accels[i, s] = accels[i, s] + pa[i, s]
        length = fixed_lengths[i]
        if hoist >= 0:
            k = hoist * n + i
            l_now, r_now = rows[k, POSITION], rows[k, VELOCITY]
            profile(rows, k, n_substeps, dt, pj[i], pa[i])
            # the joint set before the substep that starts at t_s holds the
            # length at t_{s+2} (see the module notes)
            for s in range(n_substeps):
                r_now = r_now + pj[i, s]
                l_now = l_now + (r_now + 0.5 * pa[i, s] * dt) * dt
                r_now = r_now + pa[i, s] * dt
                if s > 0:
                    lengths[i, s - 1] = l_now
            length = rows[k, POSITION]
            lengths[i, n_substeps - 1] = length + rows[k, VELOCITY] * dt
        if zetas[i] > 0.0 and n_links == 2:
            c = double_pendulum_damping(
                length, rigging_length, hook_mass, payload_masses[i], g, zetas[i]
            )
            for q in range(4):
                damping[i, q] = c[q]
        if drag[i] != 0.0:  # the trolley's velocity at each substep's start (after its jump)
            v = scratch[5, i, 0]
            for s in range(n_substeps):
                v = v + jumps[i, s]
                scratch[5, i, s] = v
                v = v + accels[i, s] * dt
    for s in range(n_substeps):
        for i in range(n):
            zeta = zetas[i]
            payload_mass = payload_masses[i]
            neg_m1 = -payload_mass
            neg_m0 = neg_m1 if n_links == 1 else -hook_mass
            jump = jumps[i, s]
            if jump != 0.0:
                for link in range(n_links):
                    b = link * n + i
                    velocity[b, 0] = velocity[b, 0] - jump
            if hoist >= 0:
                distance[i] = lengths[i, s]
            acc = accels[i, s]
            if zeta > 0.0:
                if n_links == 1:
                    fx, fy = pendulum_damping_force(
                        position[i, 0], position[i, 1], velocity[i, 0], velocity[i, 1],
                        2.0 * zeta, g, payload_mass,
                    )  # fmt: skip
                    force[i, 0] = neg_m0 * acc + fx
                    force[i, 1] = fy
                else:
                    h = n + i
                    f1x, f1y, f2x, f2y = double_pendulum_damping_forces(
                        position[i, 0], position[i, 1], velocity[i, 0], velocity[i, 1],
                        position[h, 0], position[h, 1], velocity[h, 0], velocity[h, 1],
                        damping[i, 0], damping[i, 1], damping[i, 2], damping[i, 3],
                    )  # fmt: skip
                    force[i, 0] = neg_m0 * acc + f1x
                    force[i, 1] = f1y
                    force[h, 0] = neg_m1 * acc + f2x
                    force[h, 1] = f2y
            else:
                force[i, 0] = neg_m0 * acc
                if n_links == 2:
                    force[n + i, 0] = neg_m1 * acc
            if drag[i] != 0.0:
                k = wind_index[i]
                w0 = wind[i, min(k, last_sample), 0]
                w1 = wind[i, min(k + 1, last_sample), 0]
                b = (n_links - 1) * n + i
                if zeta == 0.0:
                    force[b, 1] = 0.0
                fx, fy = payload_drag(
                    w0 + (w1 - w0) * (s / n_substeps),
                    scratch[5, i, s] + velocity[b, 0],
                    velocity[b, 1],
                    drag[i] * payload_mass,
                    DRAG_RELAXATION_LIMIT * payload_mass / dt,
                )
                force[b, 0] = force[b, 0] + fx
                force[b, 1] = force[b, 1] + fy
        space_step(space, dt)
    for i in range(n):
        frame_acc[i] = accels[i, n_substeps - 1]
        wind_index[i] = wind_index[i] + 1


@jit
def observe_cranes(
    n: int,
    n_links: int,
    position: FloatArray,
    velocity: FloatArray,
    lengths: FloatArray,
    g: float,
    angles: FloatArray,
    rates: FloatArray,
    amplitude: FloatArray,
) -> None:
    """Compute every crane's link angles (rad) and rates (rad/s), and the swing amplitude.

    Angles and rates are read from the bodies' positions and velocities
    relative to each link's suspension point, so they stay exact for large
    swings; ``angles`` and ``rates`` have shape ``(n_links, n)``.
    ``amplitude`` receives the single pendulum's energy-equivalent swing
    amplitude (:func:`crane_envs.metrics.swing_amplitude_scalar`, rad;
    cable lengths ``lengths``, m); the double pendulum's, from its modes,
    is computed by the caller.
    """
    for i in range(n):
        sx = sy = svx = svy = 0.0
        for link in range(n_links):
            b = link * n + i
            x, y, vx, vy = position[b, 0], position[b, 1], velocity[b, 0], velocity[b, 1]
            dx, dy, dvx, dvy = x - sx, y - sy, vx - svx, vy - svy
            angles[link, i] = math.atan2(dx, -dy)
            rates[link, i] = link_rate(dx, dy, dvx, dvy)
            sx, sy, svx, svy = x, y, vx, vy
        if n_links == 1:
            amplitude[i] = swing_amplitude_scalar(angles[0, i], rates[0, i], lengths[i], g)


# ------------------------------------------------------------------ the model
class PlanarCraneBatch(CraneBatch[PlanarCraneConfig]):
    """``n`` planar cranes of one configuration in one Chipmunk space (see the module notes).

    Parameters
    ----------
    config : PlanarCraneConfig
        Physical configuration (shared).
    n : int
        Number of cranes, >= 1.

    Notes
    -----
    Crane ``i`` starts at rest with its trolley at 0; :meth:`place` gives it
    an episode's initial state, and :meth:`load` copies a crane from another
    batch. Bodies and joints are numbered link-major: body ``link * n + i``
    is link ``link`` (hook or payload) of crane ``i``, and so are the joints.
    """

    SCRATCH_ROWS = 6
    WIND_AXES = 1

    def __init__(self, config: PlanarCraneConfig, n: int) -> None:
        super().__init__(config, n)
        cfg = config
        self.n_links = 2 if cfg.double_pendulum else 1
        self.input_names = cfg.input_names
        specs = cfg.drive_specs
        limits = {
            "bridge": (-math.inf, math.inf),
            "trolley": (-cfg.trolley_travel, cfg.trolley_travel)
            if cfg.two_drives
            else (-math.inf, math.inf),
            "hoist": cfg.cable_length_limits,
        }
        self._set_drives(specs, limits)
        names = self.input_names
        travel = [names.index(m) for m in ("bridge", "trolley") if m in names]
        self._travel = (travel[0], travel[1] if len(travel) > 1 else -1)
        self._hoist = names.index("hoist") if cfg.hoist else -1
        masses = [cfg.hook_mass, cfg.payload_mass] if self.n_links == 2 else [cfg.payload_mass]
        self._masses = masses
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
        self._params = (cfg.gravity, cfg.hook_mass, cfg.rigging_length)
        self._damping = np.zeros((self.n, 4))
        self.frame_acceleration = np.zeros(self.n)
        """Each trolley's acceleration over the last substep (m/s^2)."""
        self.angles = np.zeros((self.n_links, self.n))
        """Link angles (rad), cable first, after the last step (or :meth:`place`)."""
        self.rates = np.zeros((self.n_links, self.n))
        """Link angular rates (rad/s), as :attr:`angles`."""
        self.amplitude = np.zeros(self.n)
        """Single pendulum: the swing amplitude (rad); zero for the double pendulum."""
        self._fixed_length = np.full(self.n, cfg.cable_length)  # (copied by load)
        self._place_all()

    # ------------------------------------------------------------------ state
    @property
    def suspension_x(self) -> FloatArray:
        """X of each suspension point (m)."""
        t0, t1 = self._travel
        x = self.drives[t0].position
        return x if t1 < 0 else x + self.drives[t1].position

    @property
    def suspension_velocity(self) -> FloatArray:
        """Velocity of each suspension point (m/s)."""
        t0, t1 = self._travel
        v = self.drives[t0].velocity
        return v if t1 < 0 else v + self.drives[t1].velocity

    @property
    def cable_length(self) -> FloatArray:
        """Each crane's cable length (m)."""
        if self._hoist >= 0:
            return self.drives[self._hoist].position
        view = self._fixed_length.view()
        view.setflags(write=False)  # set by load() alone
        return view

    @property
    def cable_rate(self) -> FloatArray:
        """Each crane's hoist velocity (m/s; zero without a hoist)."""
        if self._hoist >= 0:
            return self.drives[self._hoist].velocity
        return np.zeros(self.n)

    def link_state(self) -> tuple[list[FloatArray], list[FloatArray]]:
        """Angles (rad) and rates (rad/s) of each link, cable first, shape ``(n,)`` each."""
        return list(self.angles), list(self.rates)

    def positions(self, i: int) -> list[tuple[float, float]]:
        """Position of each body of crane ``i`` (hook, payload) relative to its trolley (m)."""
        p = self.space.position
        return [
            (float(p[link * self.n + i, 0]), float(p[link * self.n + i, 1]))
            for link in range(self.n_links)
        ]

    def velocities(self, i: int) -> list[tuple[float, float]]:
        """Velocity of each body of crane ``i`` relative to its trolley (m/s)."""
        v = self.space.velocity
        return [
            (float(v[link * self.n + i, 0]), float(v[link * self.n + i, 1]))
            for link in range(self.n_links)
        ]

    # ---------------------------------------------------------------- episode
    def _place(self, i: int, start: float | None, swing: Sequence[float] | None) -> None:
        """Place crane ``i`` (see :meth:`place`): the suspension point at x = ``start`` (m).

        With two drives the bridge starts there and the trolley at 0 on the
        bridge; ``swing`` is ``(theta, theta_dot)`` (rad, rad/s), or for the
        double pendulum ``(theta1, theta2, theta1_dot, theta2_dot)``.
        """
        suspension_x = 0.0 if start is None else start
        cfg = self.config
        n_links = self.n_links
        state = (
            [0.0] * (2 * n_links) if swing is None else real_sequence("swing", swing, 2 * n_links)
        )
        angles, rates = state[:n_links], state[n_links:]
        if any(abs(a) >= 0.5 * math.pi for a in angles):
            raise ValueError(
                f"swing angles must lie within (-pi/2, pi/2) rad (+-90 deg), got {angles!r} rad"
            )
        if any(abs(w) > MAX_RATE for w in rates):
            raise ValueError(f"swing rates must lie within ±{MAX_RATE:g} rad/s, got {rates!r}")
        starts = {"bridge": suspension_x, "trolley": 0.0 if cfg.two_drives else suspension_x}
        starts["hoist"] = cfg.cable_length
        self.drive_batch.place(i, [starts[name] for name in self.input_names])
        lengths = [cfg.cable_length, cfg.rigging_length][:n_links]
        sp = self.space
        px = py = vx = vy = 0.0
        for link, (th, om, ln) in enumerate(zip(angles, rates, lengths, strict=True)):
            px, py = px + ln * math.sin(th), py - ln * math.cos(th)
            vx, vy = vx + ln * om * math.cos(th), vy + ln * om * math.sin(th)
            b = link * self.n + i
            sp.set_positions(np.array([[px, py]]), [b])
            sp.velocity[b] = (vx, vy)
            sp.force[b] = 0.0
            sp.distance[b] = ln
            sp.impulse[b] = 0.0  # as for a fresh joint
        self.frame_acceleration[i] = 0.0

    def load(self, i: int, other: PlanarCraneBatch, j: int = 0) -> None:
        """Give crane ``i`` the state of crane ``j`` of ``other`` (a fresh, unstepped crane).

        Its plant comes along: cable length, payload mass and damping ratio,
        so ``other`` may be of a configuration that differs from this batch's
        in those (a domain-randomized plant); the rest must be the same.
        """
        sp, osp = self.space, other.space
        for link in range(self.n_links):
            b, ob = link * self.n + i, link * other.n + j
            sp.set_positions(osp.position[ob : ob + 1], [b])
            sp.velocity[b] = osp.velocity[ob]
            sp.force[b] = 0.0
            sp.distance[b] = osp.distance[ob]
            sp.impulse[b] = 0.0
        self._fixed_length[i] = other._fixed_length[j]
        self._load_plant(i, other, j, (self.n_links - 1) * self.n + i)
        self.drive_batch.copy_crane(i, other.drive_batch, j)
        self._load_wind(i, other, j)
        self.frame_acceleration[i] = other.frame_acceleration[j]
        self.angles[:, i] = other.angles[:, j]
        self.rates[:, i] = other.rates[:, j]
        self.amplitude[i] = other.amplitude[j]

    # -------------------------------------------------------------- dynamics
    def _step(self, n_substeps: int, scratch: FloatArray) -> None:
        sp = self.space
        step_cranes(
            self.drive_table.rows,
            self.n,
            n_substeps,
            self.dt,
            self._travel,
            self._hoist,
            sp.position,
            sp.velocity,
            sp.force,
            sp.distance,
            self.n_links,
            self._params,
            self.damping_ratio,
            self.payload_mass,
            self._fixed_length,
            sp.address,
            scratch,
            self._damping,
            self.frame_acceleration,
            self.wind_samples,
            self.wind_index,
            self.drag_per_mass,
        )
        self._observe()

    def _observe(self, cranes: NDArray[np.int64] | None = None) -> None:
        """Compute every crane's link angles, rates and swing amplitude (``cranes`` among them)."""
        sp = self.space
        observe_cranes(
            self.n,
            self.n_links,
            sp.position,
            sp.velocity,
            self.cable_length,
            self.config.gravity,
            self.angles,
            self.rates,
            self.amplitude,
        )

    def swing_energy(self, i: int) -> float:
        r"""Swing energy of crane ``i`` in its trolley's frame (J): kinetic plus potential.

        For the single pendulum, :math:`\tfrac12 m l^2 \dot\theta^2 + m g l (1-\cos\theta)`
        (the hoist's radial motion excluded); for the double pendulum the exact
        energy of both bodies relative to the suspension point.
        """
        cfg = self.config
        g = cfg.gravity
        angles = self.angles[:, i].tolist()
        rates = self.rates[:, i].tolist()
        length = float(self.cable_length[i])
        if self.n_links == 1:
            return float(self.payload_mass[i]) * (
                0.5 * (length * rates[0]) ** 2 + g * length * (1.0 - math.cos(angles[0]))
            )
        l1, l2 = length, cfg.rigging_length
        m1, m2 = cfg.hook_mass, float(self.payload_mass[i])
        t1, t2 = angles
        w1, w2 = rates
        v1x, v1y = l1 * w1 * math.cos(t1), l1 * w1 * math.sin(t1)
        v2x, v2y = v1x + l2 * w2 * math.cos(t2), v1y + l2 * w2 * math.sin(t2)
        kin = 0.5 * m1 * (v1x**2 + v1y**2) + 0.5 * m2 * (v2x**2 + v2y**2)
        y1 = -l1 * math.cos(t1)
        y2 = y1 - l2 * math.cos(t2)
        pot = m1 * g * (y1 + l1) + m2 * g * (y2 + l1 + l2)
        return kin + pot


class PlanarCraneModel(OneCrane[PlanarCraneConfig]):
    """One planar crane: a :class:`PlanarCraneBatch` of one, seen through floats.

    Parameters
    ----------
    config : PlanarCraneConfig
        Physical configuration.
    start : float
        Initial x of the suspension point (m), default 0. With two drives
        the bridge starts there and the trolley at 0 on the bridge.
    swing : sequence of float
        Initial ``(theta, theta_dot)`` (rad, rad/s), or for the double
        pendulum ``(theta1, theta2, theta1_dot, theta2_dot)``; default at rest.
        The trolley starts at rest.

    Notes
    -----
    Build a new model for every episode: its Chipmunk space is new.
    """

    batch_class = PlanarCraneBatch

    # ------------------------------------------------------------------ state
    suspension_x = FirstCrane("suspension_x", "X of the suspension point (m).")
    suspension_velocity = FirstCrane(
        "suspension_velocity", "Velocity of the suspension point (m/s)."
    )
    suspension_acceleration = FirstCrane(
        "frame_acceleration", "Acceleration of the suspension point over the last substep (m/s^2)."
    )
    cable_length = FirstCrane("cable_length", "Current cable length (m).")
    cable_rate = FirstCrane("cable_rate", "Current hoist velocity (m/s).")
    swing_amplitude = FirstCrane(
        "amplitude", "Single pendulum: the energy-equivalent swing amplitude (rad) now."
    )

    def link_state(self) -> tuple[list[float], list[float]]:
        """Angles (rad) and angular rates (rad/s) of each link, cable first."""
        b = self.batch
        return b.angles[:, 0].tolist(), b.rates[:, 0].tolist()

    def relative_positions(self) -> list[tuple[float, float]]:
        """Position of each body (hook, payload) relative to the suspension point (m)."""
        return self.batch.positions(0)

    def payload_position(self) -> tuple[float, float]:
        """Absolute payload position (m)."""
        x, y = self.batch.positions(0)[-1]
        return self.suspension_x + x, y

    def payload_velocity(self) -> tuple[float, float]:
        """Absolute payload velocity (m/s)."""
        vx, vy = self.batch.velocities(0)[-1]
        return self.suspension_velocity + vx, vy

    def swing_energy(self) -> float:
        """Swing energy in the trolley frame (J); see :meth:`PlanarCraneBatch.swing_energy`."""
        return self.batch.swing_energy(0)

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
