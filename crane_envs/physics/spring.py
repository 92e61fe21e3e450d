r"""What the paper's two spring models share: one damped spring on a line, in pymunk.

The two-mass-spring-damper (:mod:`crane_envs.physics.two_mass`, the paper's Fig. 6)
and the beam-spring-mass model (:mod:`crane_envs.physics.beam`, the paper's Fig. 8)
are both a single :class:`~pymunk.DampedSpring` between two bodies on the
x axis, in a fresh gravity-free :class:`~pymunk.Space`; this module holds
their common base, :class:`SpringModel` (the space, the spring, the initial
deflection and the free-oscillation amplitude), and their configurations'
base, :class:`SpringConfig` (the spring, its mode and their checks).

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
(0.01 % once the delay is accounted for). ``tests/crane_envs/envs/test_two_mass_beam_envs.py``
measures all of these against scipy solutions of the linear equations.

SI units; the line is the x axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Generic, TypeVar

import pymunk

from crane_envs.checks import (
    LENGTH_RANGE,
    MAX_RATE,
    PHYSICS_DT_RANGE,
    STIFFNESS_RANGE,
    check_resolution,
    real,
    real_sequence,
    set_checked,
    viscous_damping_ratio,
)
from crane_envs.physics.drives import check_drive_specs

__all__ = [
    "SpringConfig",
    "SpringModel",
    "free_amplitude",
    "initial_deflection",
]


@dataclass(frozen=True)
class SpringConfig:
    """What the spring models' configurations share: the spring, its damper, the substep.

    The base of :class:`~crane_envs.physics.beam.BeamSpringMassConfig` and
    :class:`~crane_envs.physics.two_mass.TwoMassConfig` (which document these
    fields with their own defaults); the mode is the spring's on the
    subclass's :attr:`modal_mass`.

    Parameters
    ----------
    stiffness : float
        Spring stiffness :math:`k`, N/m, > 0.
    damping : float
        Damper coefficient :math:`c`, N s/m, >= 0, below critical.
    rest_length : float
        Spring rest length :math:`L_0`, m, > 0.
    physics_dt : float
        Physics substep, s, > 0.
    """

    stiffness: float = 4.0 * math.pi**2
    damping: float = 0.0
    rest_length: float = 1.0
    physics_dt: float = 0.001

    DRIVES: ClassVar[tuple[str, ...]] = ()
    """The fields that hold a :class:`~crane_envs.physics.drives.DriveSpec` (the subclass's)."""
    MODE_SET_BY: ClassVar[str] = "stiffness and mass"
    """The arguments that set the mode's frequency (for the messages)."""

    def __post_init__(self) -> None:
        """Check every field (errors name the argument) and store them as floats.

        The spring's stiffness, rest length and the substep, then the
        subclass's own fields (``_checked_fields``), its :attr:`DRIVES` (drive
        specs) and the mode: the substep must resolve it and the damper stay
        below critical.
        """
        set_checked(
            self,
            {
                "stiffness": real("stiffness", self.stiffness, *STIFFNESS_RANGE, unit="N/m"),
                "rest_length": real("rest_length", self.rest_length, *LENGTH_RANGE, unit="m"),
                "physics_dt": real("physics_dt", self.physics_dt, *PHYSICS_DT_RANGE, unit="s"),
            },
        )
        set_checked(self, self._checked_fields())
        check_drive_specs(self, self.DRIVES)
        check_resolution(self.natural_frequency, self.physics_dt, self.MODE_SET_BY)
        viscous_damping_ratio("damping", self.damping, self.modal_mass, self.natural_frequency)
        object.__setattr__(self, "damping", float(self.damping))

    def _checked_fields(self) -> dict[str, object]:
        """Check the subclass's own fields (the spring's are checked); return their values."""
        return {}

    @property
    def modal_mass(self) -> float:
        """The mode's mass, kg (the subclass's)."""
        raise NotImplementedError  # pragma: no cover - abstract

    @property
    def natural_frequency(self) -> float:
        r"""Undamped frequency of the mode, :math:`\sqrt{k/m}` of the modal mass, rad/s."""
        return math.sqrt(self.stiffness / self.modal_mass)

    @property
    def damping_ratio(self) -> float:
        r"""Damping ratio of the mode, :math:`c / (2 m \omega)` of the modal mass."""
        return self.damping / (2.0 * self.modal_mass * self.natural_frequency)


C = TypeVar("C", bound=SpringConfig)


def free_amplitude(q: float, q_dot: float, omega: float, zeta: float) -> float:
    r"""Return the amplitude of the free damped oscillation through ``(q, q_dot)`` now.

    .. math:: \sqrt{q^2 + \left(\frac{\dot q + \zeta\omega q}{\omega_d}\right)^2},
        \qquad \omega_d = \omega\sqrt{1 - \zeta^2},

    exactly :math:`A e^{-\zeta\omega t}` for
    :math:`q = A e^{-\zeta\omega t}\cos(\omega_d t + \phi)`.

    Parameters
    ----------
    q, q_dot : float
        Deflection (m) and its rate (m/s).
    omega : float
        Undamped natural frequency, rad/s, > 0.
    zeta : float
        Damping ratio, in [0, 1).

    Returns
    -------
    float
        The amplitude, m.
    """
    wd = omega * math.sqrt(1.0 - zeta * zeta)
    r = (q_dot + zeta * omega * q) / wd
    return math.sqrt(q * q + r * r)


def initial_deflection(
    deflection: Sequence[float] | None, rest_length: float
) -> tuple[float, float]:
    """Check an initial ``(q, q_dot)`` spring deflection (m, m/s); default at rest.

    Parameters
    ----------
    deflection : sequence of 2 float or None
        Deflection (m) and its rate (m/s); ``None`` for ``(0, 0)``.
    rest_length : float
        The spring's rest length, m: ``|q|`` must stay below it.

    Returns
    -------
    tuple of float
        ``(q, q_dot)``.

    Raises
    ------
    ValueError
        Naming ``deflection`` and the rule.
    """
    if deflection is None:
        return 0.0, 0.0
    values = real_sequence("deflection", deflection, 2)
    if abs(values[0]) >= rest_length or abs(values[1]) > MAX_RATE:
        raise ValueError(
            f"deflection must be two finite values with |q| < rest_length and "
            f"|q_dot| <= {MAX_RATE:g} m/s, got {deflection!r}"
        )
    return values[0], values[1]


class SpringModel(Generic[C]):
    """Base of the spring models: a fresh pymunk space holding one damped spring.

    Parameters
    ----------
    config : SpringConfig
        The model's configuration.
    position : float
        Where the model starts (m): the subclass's ``_place`` puts its bodies
        there.
    deflection : sequence of float, optional
        Initial spring deflection and its rate ``(q, q_dot)`` (m, m/s),
        checked by :func:`initial_deflection`; default ``(0, 0)``.

    Notes
    -----
    Build a new model for every episode; the ``Space`` is never reused.
    """

    space: pymunk.Space
    spring: pymunk.DampedSpring

    def __init__(
        self, config: C, position: float = 0.0, deflection: Sequence[float] | None = None
    ) -> None:
        self.config = config
        self.dt = config.physics_dt
        self.time = 0.0
        self.initial_deflection = initial_deflection(deflection, config.rest_length)
        """The checked initial ``(q, q_dot)``, m and m/s."""
        self._omega = config.natural_frequency
        self._zeta = config.damping_ratio
        self._place(float(position), *self.initial_deflection)

    def _place(self, position: float, q0: float, qd0: float) -> None:
        """Build the bodies at ``position`` (m) with the deflection ``q0`` (m), ``qd0`` (m/s).

        The subclass's; it calls :meth:`_attach_spring`.
        """
        raise NotImplementedError  # pragma: no cover - abstract

    def _attach_spring(self, body_a: pymunk.Body, body_b: pymunk.Body) -> None:
        """Build the space (no gravity) with both bodies and the spring between their centres."""
        cfg = self.config
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.spring = pymunk.DampedSpring(
            body_a, body_b, (0.0, 0.0), (0.0, 0.0), cfg.rest_length, cfg.stiffness, 0.0
        )
        self.spring.damping = cfg.damping
        self.space.add(body_a, body_b, self.spring)

    @property
    def deflection(self) -> tuple[float, float]:
        """Spring deflection (m) and its rate (m/s); defined by each model."""
        raise NotImplementedError

    def deflection_amplitude(self) -> float:
        """Amplitude of the spring's free oscillation through the current state, m."""
        q, qd = self.deflection
        return free_amplitude(q, qd, self._omega, self._zeta)
