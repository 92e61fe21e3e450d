r"""The seed paper's benchmark models on pymunk: two-mass-spring-damper and beam-spring-mass.

Two small linear systems that Vaughan & Singhose use to explain multi-input
shaping (seed Secs. IV-V), built from pymunk bodies and a
:class:`~pymunk.DampedSpring` so that their figures can be reproduced in the
same kind of simulation as the cranes.

Two-mass-spring-damper (seed Fig. 6)
------------------------------------
Masses :math:`M_1` and :math:`M_2` on a frictionless line, joined by a spring
:math:`k` and a damper :math:`c` (rest length :math:`L_0`). Two force inputs
:math:`u_1, u_2` (N) act on :math:`M_1` (or :math:`u_2` on :math:`M_2`,
``u2_on="M2"``). With the spring deflection :math:`q = x_2 - x_1 - L_0` (m)
as the modal coordinate,

.. math::

    \ddot q + \frac{c}{\mu}\dot q + \frac{k}{\mu} q = -\frac{u_1}{M_1}
        + b_2 u_2, \qquad \mu = \frac{M_1 M_2}{M_1 + M_2}, \qquad
    b_2 = \begin{cases} -1/M_1 & u_2 \text{ on } M_1 \\ +1/M_2 & u_2
        \text{ on } M_2 \end{cases}

so :math:`\omega = \sqrt{k (1/M_1 + 1/M_2)}` and :math:`\zeta = c / (2 \mu
\omega)`; the rigid-body motion is that of the centre of mass under
:math:`u_1 + u_2`. Both bodies have infinite moment of inertia and lie on
:math:`y = 0`, so every force (the inputs and the spring's, along the line
joining them) is along :math:`x` and the motion stays one-dimensional
without a constraint.

Beam-spring-mass (seed Fig. 8, eqs. 2-3)
----------------------------------------
A massless beam of length :math:`L` whose base translates by :math:`x_1`
and which rotates by :math:`\theta`, both prescribed by drives
(:mod:`crane_envs.physics.drives`); its end, at :math:`e = x_1 - L\sin\theta`,
is a kinematic pymunk body, joined by the spring :math:`k` (and an optional
damper :math:`c`) to a dynamic mass :math:`m` that only translates, at
:math:`x_3`. With :math:`q = x_3 - e - L_0`,

.. math::

    m \ddot x_3 = -k q - c \dot q, \qquad
    \ddot q + \frac{c}{m} \dot q + \frac{k}{m} q = -\ddot x_1
        + L\cos\theta\,\ddot\theta - L \sin\theta\,\dot\theta^2,

which for small :math:`\theta` is the seed's eq. 3,
:math:`\ddot x_3 = -\frac{k}{m} x_3 + \frac{k}{m} x_1 - \frac{k}{m} L\theta`
(without damping): gains per unit actuator acceleration :math:`b_{x_1} = -1`,
:math:`b_\theta = +L` (m per rad), whose ratio is the seed's eq. 10 scaling
:math:`-1/L`. The model keeps :math:`\sin\theta`; at the
:math:`\theta` of the paper's commands (under 0.1 rad) it differs from
:math:`\theta` by under 0.2 %.

Numerical scheme
----------------
pymunk (Chipmunk) moves positions with the current velocities, then applies
the spring's force (from the new positions) and the inputs to the
velocities, and removes the damper's share of the relative velocity
exponentially. For a linear spring this is the leapfrog scheme with the
body velocities at half substeps; the frequency error is of order
:math:`(\omega\,dt)^2/24` (under 2e-6 at 1 Hz and 1 ms). The damper's
treatment is first order: it lengthens the damped period by about
:math:`\zeta\omega\,dt/2` (0.07 % at :math:`\zeta = 0.19`, 7.6 rad/s,
1 ms). Velocities are reported at the sample instants as the mean of the
half-step velocities on either side. The beam end's position is set exactly
at every substep boundary (the drives' own motion), so the undamped beam
model matches eq. 3 to 0.005 % of the peak deflection; the two-mass
model's forces take effect half a substep (0.5 ms by default) late, a pure
delay that costs 0.35 % of the peak deflection against the analytic model
(0.01 % once the delay is accounted for). ``tests/test_benchmark_envs.py``
measures all of these against scipy solutions of the linear equations.

SI units; the line is the x axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import pymunk

from crane_envs.modal import ModalModel
from crane_envs.physics.checks import (
    FORCE_RANGE,
    LENGTH_RANGE,
    MASS_RANGE,
    MAX_POSITION,
    MAX_RATE,
    PHYSICS_DT_RANGE,
    STIFFNESS_RANGE,
    interval,
    real,
    real_sequence,
)
from crane_envs.physics.drives import Drive, DriveSpec

__all__ = [
    "BEAM_INPUTS",
    "TWO_MASS_INPUTS",
    "BeamSpringMassConfig",
    "BeamSpringMassModel",
    "TwoMassConfig",
    "TwoMassModel",
    "force_input_spec",
]

TWO_MASS_INPUTS = ("u1", "u2")
"""Inputs of the two-mass model: forces (N)."""

BEAM_INPUTS = ("x1", "theta")
"""Inputs of the beam model: base translation (m) and beam rotation (rad)."""

ONE_HZ_STIFFNESS = 2.0 * math.pi**2
"""Spring stiffness (N/m) that puts two 1 kg masses' mode at 1 Hz: (2 pi)^2 / 2."""


def _damping_ratio(name: str, c: float, reduced_mass: float, omega: float) -> float:
    c = real(name, c, 0.0, unit="N s/m")
    zeta = c / (2.0 * reduced_mass * omega)
    if zeta >= 1.0:
        raise ValueError(
            f"{name} = {c!r} N s/m gives a damping ratio of {zeta:.3g}; it must stay below 1 "
            f"(c < {2.0 * reduced_mass * omega:.6g} N s/m)"
        )
    return zeta


MAX_OMEGA_DT = 1.0
"""Largest ``natural_frequency * physics_dt``: at least 2 pi substeps per period.

The leapfrog scheme is unstable beyond 2; at 1 its frequency error is about 4 %.
"""


def _check_resolution(omega: float, physics_dt: float, names: str) -> None:
    """Refuse a substep too long for the mode (``omega * physics_dt > MAX_OMEGA_DT``)."""
    if omega * physics_dt > MAX_OMEGA_DT:
        raise ValueError(
            f"physics_dt = {physics_dt!r} s does not resolve the mode at {omega:.6g} rad/s set by "
            f"{names}: natural_frequency * physics_dt must be <= {MAX_OMEGA_DT:g}"
        )


def force_input_spec(max_force: float) -> DriveSpec:
    """Return the :class:`DriveSpec` of an ideal force input (the force follows its command).

    The env base is built around drives with velocity commands; a force input
    is an ideal "drive" whose commanded quantity is the force, so
    ``max_speed`` is the force limit (N) and action +1 commands
    ``+max_force``.

    Parameters
    ----------
    max_force : float
        Force limit, N, > 0.
    """
    return DriveSpec(real("max_force", max_force, *FORCE_RANGE, unit="N"), math.inf, 0.0, True)


def _envelope(q: float, q_dot: float, omega: float, zeta: float) -> float:
    r"""Amplitude of the free damped oscillation through ``(q, q_dot)`` now.

    :math:`\sqrt{q^2 + ((\dot q + \zeta\omega q)/\omega_d)^2}`, exactly
    :math:`A e^{-\zeta\omega t}` for :math:`q = A e^{-\zeta\omega t}\cos(\omega_d t + \phi)`.
    """
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    r = (q_dot + zeta * omega * q) / wd
    return math.sqrt(q * q + r * r)


def _initial_deflection(
    deflection: Sequence[float] | None, rest_length: float
) -> tuple[float, float]:
    """Check an initial ``(q, q_dot)`` spring deflection (m, m/s); default at rest."""
    if deflection is None:
        return 0.0, 0.0
    values = real_sequence("deflection", deflection, 2)
    if abs(values[0]) >= rest_length or abs(values[1]) > MAX_RATE:
        raise ValueError(
            f"deflection must be two finite values with |q| < rest_length and "
            f"|q_dot| <= {MAX_RATE:g} m/s, got {deflection!r}"
        )
    return values[0], values[1]


# --------------------------------------------------------------------------- two masses


@dataclass(frozen=True)
class TwoMassConfig:
    """Physical configuration of the two-mass-spring-damper (seed Fig. 6).

    Parameters
    ----------
    mass1, mass2 : float
        Masses :math:`M_1`, :math:`M_2`, kg, > 0.
    stiffness : float
        Spring stiffness :math:`k`, N/m, > 0 (default :data:`ONE_HZ_STIFFNESS`:
        the mode at 1 Hz with the default masses).
    damping : float
        Damper coefficient :math:`c`, N s/m, >= 0, below critical.
    rest_length : float
        Spring rest length :math:`L_0`, m, > 0.
    u2_on : {"M1", "M2"}
        The mass the second force acts on; the first always acts on ``M1``.
    max_force : float
        Force limit of each input, N, > 0.
    physics_dt : float
        Physics substep, s, > 0.
    track_limits : tuple of float
        The line's ends, m.
    """

    mass1: float = 1.0
    mass2: float = 1.0
    stiffness: float = ONE_HZ_STIFFNESS
    damping: float = 0.0
    rest_length: float = 1.0
    u2_on: str = "M1"
    max_force: float = 2.0
    physics_dt: float = 0.001
    track_limits: tuple[float, float] = (-5.0, 5.0)

    def __post_init__(self) -> None:
        """Check every parameter; errors name the argument."""
        values: dict[str, object] = {
            "mass1": real("mass1", self.mass1, *MASS_RANGE, unit="kg"),
            "mass2": real("mass2", self.mass2, *MASS_RANGE, unit="kg"),
            "stiffness": real("stiffness", self.stiffness, *STIFFNESS_RANGE, unit="N/m"),
            "rest_length": real("rest_length", self.rest_length, *LENGTH_RANGE, unit="m"),
            "max_force": real("max_force", self.max_force, *FORCE_RANGE, unit="N"),
            "physics_dt": real("physics_dt", self.physics_dt, *PHYSICS_DT_RANGE, unit="s"),
            "track_limits": interval(
                "track_limits",
                self.track_limits,
                -MAX_POSITION,
                MAX_POSITION,
                strict=True,
                unit="m",
            ),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)
        if not isinstance(self.u2_on, str) or self.u2_on not in ("M1", "M2"):
            raise ValueError(f"u2_on must be 'M1' or 'M2', got {self.u2_on!r}")
        _check_resolution(self.natural_frequency, self.physics_dt, "stiffness, mass1 and mass2")
        _damping_ratio("damping", self.damping, self.reduced_mass, self.natural_frequency)
        object.__setattr__(self, "damping", float(self.damping))

    @property
    def total_mass(self) -> float:
        """:math:`M_1 + M_2`, kg."""
        return float(self.mass1 + self.mass2)

    @property
    def reduced_mass(self) -> float:
        r""":math:`\mu = M_1 M_2 / (M_1 + M_2)`, kg."""
        return float(self.mass1 * self.mass2 / (self.mass1 + self.mass2))

    @property
    def natural_frequency(self) -> float:
        r"""Undamped frequency of the vibratory mode, :math:`\sqrt{k/\mu}`, rad/s."""
        return math.sqrt(self.stiffness / self.reduced_mass)

    @property
    def damping_ratio(self) -> float:
        r"""Damping ratio of the mode, :math:`c / (2\mu\omega)`."""
        return self.damping / (2.0 * self.reduced_mass * self.natural_frequency)

    @property
    def input_gains(self) -> tuple[float, float]:
        """Modal gains of ``u1`` and ``u2`` (m/s^2 of spring deflection per N)."""
        b2 = -1.0 / self.mass1 if self.u2_on == "M1" else 1.0 / self.mass2
        return -1.0 / self.mass1, b2

    def modal_model(self) -> ModalModel:
        """Return the vibratory mode in the block-diagonal form (seed eq. 12).

        The modal coordinate is the spring deflection :math:`x_2 - x_1 - L_0`
        (m); the gains are per unit force (m/s^2 per N): both inputs are
        forces, so the multi-input design, which only needs every input in
        the same differential order, applies to them as it is.
        """
        return ModalModel(
            [self.natural_frequency],
            [self.damping_ratio],
            [list(self.input_gains)],
            TWO_MASS_INPUTS,
            ("deflection",),
        )


class TwoMassModel:
    """The two-mass-spring-damper built in a fresh pymunk :class:`~pymunk.Space`.

    Parameters
    ----------
    config : TwoMassConfig
        Physical configuration.
    center : float
        Initial position of the centre of mass (m); the spring starts at its
        rest length plus ``deflection[0]``.
    deflection : sequence of float, optional
        Initial spring deflection and its rate ``(q, q_dot)`` (m, m/s),
        shared between the masses so the centre of mass starts at rest;
        default ``(0, 0)``.

    Notes
    -----
    Build a new model for every episode; the ``Space`` is never reused.
    """

    input_names = TWO_MASS_INPUTS

    def __init__(
        self,
        config: TwoMassConfig,
        center: float = 0.0,
        deflection: Sequence[float] | None = None,
    ) -> None:
        cfg = config
        self.config = cfg
        self.dt = cfg.physics_dt
        self.time = 0.0
        q0, qd0 = _initial_deflection(deflection, cfg.rest_length)
        m1, m2, mt = cfg.mass1, cfg.mass2, cfg.total_mass
        span = cfg.rest_length + q0
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.body1 = pymunk.Body(m1, math.inf)
        self.body2 = pymunk.Body(m2, math.inf)
        self.body1.position = (center - m2 / mt * span, 0.0)
        self.body2.position = (center + m1 / mt * span, 0.0)
        self.body1.velocity = (-m2 / mt * qd0, 0.0)
        self.body2.velocity = (m1 / mt * qd0, 0.0)
        self.spring = pymunk.DampedSpring(
            self.body1, self.body2, (0.0, 0.0), (0.0, 0.0), cfg.rest_length, cfg.stiffness, 0.0
        )
        self.spring.damping = cfg.damping
        self.space.add(self.body1, self.body2, self.spring)
        self.forces = [0.0, 0.0]
        self.force_variation = 0.0
        """Total variation of the force commands so far, N (the effort)."""
        self._velocities = (-m2 / mt * qd0, m1 / mt * qd0)
        self._omega = cfg.natural_frequency
        self._zeta = cfg.damping_ratio
        self._fmax = cfg.max_force
        self._u2_on_m1 = cfg.u2_on == "M1"

    # ------------------------------------------------------------------ state
    @property
    def positions(self) -> tuple[float, float]:
        """Positions ``(x1, x2)`` of the masses, m."""
        return float(self.body1.position.x), float(self.body2.position.x)

    @property
    def velocities(self) -> tuple[float, float]:
        """Velocities of the masses at the sample instant, m/s (see the module notes)."""
        return self._velocities

    @property
    def center_of_mass(self) -> float:
        """Position of the centre of mass, m."""
        cfg = self.config
        x1, x2 = self.positions
        return (cfg.mass1 * x1 + cfg.mass2 * x2) / cfg.total_mass

    @property
    def deflection(self) -> tuple[float, float]:
        """Spring deflection :math:`q = x_2 - x_1 - L_0` (m) and its rate (m/s)."""
        x1, x2 = self.positions
        v1, v2 = self._velocities
        return x2 - x1 - self.config.rest_length, v2 - v1

    def deflection_amplitude(self) -> float:
        """Amplitude of the spring's free oscillation through the current state, m."""
        q, qd = self.deflection
        return _envelope(q, qd, self._omega, self._zeta)

    def vibration_amplitude(self) -> float:
        """Amplitude of :math:`x_2`'s oscillation about the centre of mass, m.

        :math:`x_2 - x_{cm} = M_1 (x_2 - x_1) / (M_1 + M_2)`, so this is
        :math:`M_1 / (M_1 + M_2)` times :meth:`deflection_amplitude`.
        """
        cfg = self.config
        return cfg.mass1 / cfg.total_mass * self.deflection_amplitude()

    # -------------------------------------------------------------- dynamics
    def set_commands(self, forces: Sequence[float]) -> None:
        """Force commands ``(u1, u2)``, N, clipped to ``max_force``."""
        fmax = self._fmax
        old = self.forces
        new = [fmax if f > fmax else (-fmax if f < -fmax else float(f)) for f in forces]
        if len(new) != 2:
            raise ValueError(f"forces must hold 2 values, got {len(new)}")
        self.force_variation += abs(new[0] - old[0]) + abs(new[1] - old[1])
        self.forces = new

    def step(self, n_substeps: int) -> None:
        """Advance ``n_substeps`` physics substeps with the forces held."""
        u1, u2 = self.forces
        f1, f2 = (u1 + u2, 0.0) if self._u2_on_m1 else (u1, u2)
        b1, b2, space, dt = self.body1, self.body2, self.space, self.dt
        v1 = v2 = 0.0
        for _ in range(n_substeps):
            v1, v2 = b1.velocity.x, b2.velocity.x
            if f1 != 0.0:
                b1.force = (f1, 0.0)
            if f2 != 0.0:
                b2.force = (f2, 0.0)
            space.step(dt)
        self._velocities = (0.5 * (v1 + b1.velocity.x), 0.5 * (v2 + b2.velocity.x))
        self.time += n_substeps * dt

    def modal_model(self) -> ModalModel:
        """Return the modal model (see :meth:`TwoMassConfig.modal_model`)."""
        return self.config.modal_model()


# --------------------------------------------------------------------------- beam


@dataclass(frozen=True)
class BeamSpringMassConfig:
    r"""Physical configuration of the beam-spring-mass model (seed Fig. 8).

    Parameters
    ----------
    beam_length : float
        Beam length :math:`L`, m, > 0.
    mass : float
        Mass :math:`m`, kg, > 0.
    stiffness : float
        Spring stiffness :math:`k`, N/m, > 0 (default :math:`4\pi^2`: 1 Hz
        with 1 kg).
    damping : float
        Damper coefficient :math:`c`, N s/m, >= 0 (the seed's model has none).
    rest_length : float
        Spring rest length :math:`L_0`, m, > 0.
    physics_dt : float
        Physics substep, s, > 0.
    x1, theta : DriveSpec
        The translation (m/s) and rotation (rad/s) drives.
    theta_limits : tuple of float
        End stops of the rotation, rad, within (-pi/2, pi/2).
    """

    beam_length: float = 2.0
    mass: float = 1.0
    stiffness: float = 4.0 * math.pi**2
    damping: float = 0.0
    rest_length: float = 1.0
    physics_dt: float = 0.001
    x1: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 2.0))
    theta: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 2.0))
    theta_limits: tuple[float, float] = (-0.5 * math.pi, 0.5 * math.pi)

    def __post_init__(self) -> None:
        """Check every parameter; errors name the argument."""
        values: dict[str, object] = {
            "beam_length": real("beam_length", self.beam_length, *LENGTH_RANGE, unit="m"),
            "mass": real("mass", self.mass, *MASS_RANGE, unit="kg"),
            "stiffness": real("stiffness", self.stiffness, *STIFFNESS_RANGE, unit="N/m"),
            "rest_length": real("rest_length", self.rest_length, *LENGTH_RANGE, unit="m"),
            "physics_dt": real("physics_dt", self.physics_dt, *PHYSICS_DT_RANGE, unit="s"),
            "theta_limits": interval("theta_limits", self.theta_limits, strict=True, unit="rad"),
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)
        lo, hi = self.theta_limits
        if not (-0.5 * math.pi <= lo <= 0.0 <= hi <= 0.5 * math.pi):
            raise ValueError(
                f"theta_limits must lie within [-pi/2, pi/2] and include 0, got "
                f"{self.theta_limits!r}"
            )
        _check_resolution(self.natural_frequency, self.physics_dt, "stiffness and mass")
        for name in ("x1", "theta"):
            if not isinstance(getattr(self, name), DriveSpec):
                raise TypeError(f"{name} must be a DriveSpec, got {getattr(self, name)!r}")
        _damping_ratio("damping", self.damping, self.mass, self.natural_frequency)
        object.__setattr__(self, "damping", float(self.damping))

    @property
    def natural_frequency(self) -> float:
        r""":math:`\sqrt{k/m}`, rad/s."""
        return math.sqrt(self.stiffness / self.mass)

    @property
    def damping_ratio(self) -> float:
        r""":math:`c / (2 m \omega)`."""
        return self.damping / (2.0 * self.mass * self.natural_frequency)

    def modal_model(self, theta: float = 0.0) -> ModalModel:
        r"""Return the mode linearized about rest at beam angle ``theta`` (rad).

        Modal coordinate: the spring deflection :math:`x_3 - e - L_0` (m).
        Gains per unit actuator acceleration: ``x1`` :math:`-1` (m per m),
        ``theta`` :math:`L\cos\theta` (m per rad); at :math:`\theta = 0` their
        ratio is the seed's eq. 10, :math:`-1/L`.
        """
        return ModalModel(
            [self.natural_frequency],
            [self.damping_ratio],
            [[-1.0, self.beam_length * math.cos(theta)]],
            BEAM_INPUTS,
            ("deflection",),
        )


def _boundary_positions(drive: Drive, n: int, dt: float) -> list[float]:
    """Advance ``drive`` n substeps; return its position at each substep boundary (n + 1)."""
    q0, v = drive.position, drive.velocity
    if drive.is_still and drive.command == 0.0:
        return [q0] * (n + 1)
    jumps, accels = drive.profile(n, dt)
    q = [q0]
    for j, a in zip(jumps, accels, strict=True):
        v += j
        q.append(q[-1] + (v + 0.5 * a * dt) * dt)
        v += a * dt
    q[-1] = drive.position  # the drive's own position is authoritative (end stops)
    return q


class BeamSpringMassModel:
    r"""The beam-spring-mass model built in a fresh pymunk :class:`~pymunk.Space`.

    Parameters
    ----------
    config : BeamSpringMassConfig
        Physical configuration.
    x1 : float
        Initial translation of the beam's base (m); the beam starts at
        :math:`\theta = 0`, the mass at the spring's rest length plus
        ``deflection[0]`` beyond the beam end.
    deflection : sequence of float, optional
        Initial spring deflection and its rate ``(q, q_dot)`` (m, m/s);
        default ``(0, 0)``.

    Notes
    -----
    Build a new model for every episode; the ``Space`` is never reused.
    """

    input_names = BEAM_INPUTS

    def __init__(
        self,
        config: BeamSpringMassConfig,
        x1: float = 0.0,
        deflection: Sequence[float] | None = None,
    ) -> None:
        cfg = config
        self.config = cfg
        self.dt = cfg.physics_dt
        self.time = 0.0
        q0, qd0 = _initial_deflection(deflection, cfg.rest_length)
        self.drives = {
            "x1": Drive(cfg.x1, float(x1)),
            "theta": Drive(cfg.theta, 0.0, *cfg.theta_limits),
        }
        self._drive_list = [self.drives[n] for n in BEAM_INPUTS]
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.anchor = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.anchor.position = (float(x1), 0.0)
        self.mass_body = pymunk.Body(cfg.mass, math.inf)
        self.mass_body.position = (float(x1) + cfg.rest_length + q0, 0.0)
        self.mass_body.velocity = (qd0, 0.0)
        self.spring = pymunk.DampedSpring(
            self.anchor, self.mass_body, (0.0, 0.0), (0.0, 0.0), cfg.rest_length, cfg.stiffness, 0.0
        )
        self.spring.damping = cfg.damping
        self.space.add(self.anchor, self.mass_body, self.spring)
        self._velocity = qd0
        self._omega = cfg.natural_frequency
        self._zeta = cfg.damping_ratio

    # ------------------------------------------------------------------ state
    @property
    def beam_end(self) -> float:
        r"""Position of the beam end, :math:`x_1 - L\sin\theta`, m."""
        return self.drives["x1"].position - self.config.beam_length * math.sin(
            self.drives["theta"].position
        )

    @property
    def beam_end_velocity(self) -> float:
        r"""Velocity of the beam end, :math:`\dot x_1 - L\cos\theta\,\dot\theta`, m/s."""
        th = self.drives["theta"]
        return (
            self.drives["x1"].velocity
            - self.config.beam_length * math.cos(th.position) * th.velocity
        )

    @property
    def mass_position(self) -> float:
        """Position :math:`x_3` of the mass, m."""
        return float(self.mass_body.position.x)

    @property
    def mass_velocity(self) -> float:
        """Velocity of the mass at the sample instant, m/s (see the module notes)."""
        return self._velocity

    @property
    def deflection(self) -> tuple[float, float]:
        """Spring deflection :math:`q = x_3 - e - L_0` (m) and its rate (m/s)."""
        return (
            self.mass_position - self.beam_end - self.config.rest_length,
            self._velocity - self.beam_end_velocity,
        )

    def vibration_amplitude(self) -> float:
        """Amplitude of the mass's free oscillation relative to the beam end, m."""
        q, qd = self.deflection
        return _envelope(q, qd, self._omega, self._zeta)

    # -------------------------------------------------------------- dynamics
    def set_commands(self, commands: Sequence[float]) -> None:
        """Velocity commands ``(x1, theta)`` (m/s, rad/s), clipped to the drives' speeds."""
        if len(commands) != 2:
            raise ValueError(f"commands must hold 2 values, got {len(commands)}")
        for drive, cmd in zip(self._drive_list, commands, strict=True):
            drive.set_command(cmd)

    def step(self, n_substeps: int) -> None:
        """Advance ``n_substeps`` physics substeps with the commands held."""
        n, dt = n_substeps, self.dt
        x1 = _boundary_positions(self.drives["x1"], n, dt)
        th = _boundary_positions(self.drives["theta"], n, dt)
        length = self.config.beam_length
        if all(t == th[0] for t in th):
            s = length * math.sin(th[0])
            ends = [x - s for x in x1]
        else:
            ends = [x - length * math.sin(t) for x, t in zip(x1, th, strict=True)]
        anchor, body, space = self.anchor, self.mass_body, self.space
        moving = any(e != ends[0] for e in ends)
        v = 0.0
        for i in range(n):
            if moving:
                anchor.position = (ends[i], 0.0)
                anchor.velocity = ((ends[i + 1] - ends[i]) / dt, 0.0)
            elif i == 0:
                anchor.velocity = (0.0, 0.0)
            v = body.velocity.x
            space.step(dt)
        anchor.position = (ends[-1], 0.0)
        self._velocity = 0.5 * (v + body.velocity.x)
        self.time += n * dt

    @property
    def drive_effort(self) -> float:
        """Total velocity change of both drives so far (m/s + rad/s)."""
        return sum(d.velocity_variation for d in self._drive_list)

    def modal_model(self) -> ModalModel:
        """Return the mode at the current beam angle (:meth:`BeamSpringMassConfig.modal_model`)."""
        return self.config.modal_model(self.drives["theta"].position)
