r"""The two-mass-spring-damper of Vaughan & Singhose's multi-input shaping paper (Fig. 6).

Vaughan & Singhose use it to explain multi-input shaping (the paper's Sec. IV): two
inputs that excite one vibratory mode identically. It is built from pymunk
bodies and a :class:`~pymunk.DampedSpring` (the base and the numerical scheme
shared with the beam model are in :mod:`crane_envs.physics.spring`) so that
the paper's figures can be reproduced in the same kind of simulation as the
cranes.

Model
-----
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

SI units; the line is the x axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import pymunk

from crane_envs.checks import (
    FORCE_RANGE,
    MASS_RANGE,
    MAX_POSITION,
    interval,
    real,
)
from crane_envs.modal import ModalModel
from crane_envs.physics.drives import DriveSpec
from crane_envs.physics.spring import SpringConfig, SpringModel

__all__ = [
    "ONE_HZ_STIFFNESS",
    "TWO_MASS_INPUTS",
    "TwoMassConfig",
    "TwoMassModel",
    "force_input_spec",
]

TWO_MASS_INPUTS = ("u1", "u2")
"""Inputs of the two-mass model: forces (N)."""

ONE_HZ_STIFFNESS = 2.0 * math.pi**2
"""Spring stiffness (N/m) that puts two 1 kg masses' mode at 1 Hz: (2 pi)^2 / 2."""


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


@dataclass(frozen=True)
class TwoMassConfig(SpringConfig):
    """Physical configuration of the two-mass-spring-damper (the paper's Fig. 6).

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

    stiffness: float = ONE_HZ_STIFFNESS
    mass1: float = 1.0
    mass2: float = 1.0
    u2_on: str = "M1"
    max_force: float = 2.0
    track_limits: tuple[float, float] = (-5.0, 5.0)

    MODE_SET_BY = "stiffness, mass1 and mass2"

    def _checked_fields(self) -> dict[str, object]:
        """Check the masses, the force limit, the track and ``u2_on``; return their values."""
        if not isinstance(self.u2_on, str) or self.u2_on not in ("M1", "M2"):
            raise ValueError(f"u2_on must be 'M1' or 'M2', got {self.u2_on!r}")
        return {
            "mass1": real("mass1", self.mass1, *MASS_RANGE, unit="kg"),
            "mass2": real("mass2", self.mass2, *MASS_RANGE, unit="kg"),
            "max_force": real("max_force", self.max_force, *FORCE_RANGE, unit="N"),
            "track_limits": interval(
                "track_limits",
                self.track_limits,
                -MAX_POSITION,
                MAX_POSITION,
                strict=True,
                unit="m",
            ),
        }

    @property
    def total_mass(self) -> float:
        """:math:`M_1 + M_2`, kg."""
        return float(self.mass1 + self.mass2)

    @property
    def reduced_mass(self) -> float:
        r""":math:`\mu = M_1 M_2 / (M_1 + M_2)`, kg."""
        return float(self.mass1 * self.mass2 / (self.mass1 + self.mass2))

    @property
    def modal_mass(self) -> float:
        r"""The mode's mass: the reduced mass :math:`\mu`, kg."""
        return self.reduced_mass

    @property
    def input_gains(self) -> tuple[float, float]:
        """Modal gains of ``u1`` and ``u2`` (m/s^2 of spring deflection per N)."""
        b2 = -1.0 / self.mass1 if self.u2_on == "M1" else 1.0 / self.mass2
        return -1.0 / self.mass1, b2

    def modal_model(self) -> ModalModel:
        """Return the vibratory mode in the block-diagonal form (the paper's eq. 12).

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


class TwoMassModel(SpringModel[TwoMassConfig]):
    """The two-mass-spring-damper built in a fresh pymunk :class:`~pymunk.Space`.

    Parameters
    ----------
    config : TwoMassConfig
        Physical configuration.
    position : float
        Initial position of the centre of mass (m); the spring starts at its
        rest length plus ``deflection[0]``.
    deflection : sequence of float, optional
        Initial spring deflection and its rate ``(q, q_dot)`` (m, m/s),
        shared between the masses so the centre of mass starts at rest;
        default ``(0, 0)``. Build a new model for every episode.
    """

    input_names = TWO_MASS_INPUTS

    def _place(self, center: float, q0: float, qd0: float) -> None:
        cfg = self.config
        m1, m2, mt = cfg.mass1, cfg.mass2, cfg.total_mass
        span = cfg.rest_length + q0
        self.body1 = pymunk.Body(m1, math.inf)
        self.body2 = pymunk.Body(m2, math.inf)
        self.body1.position = (center - m2 / mt * span, 0.0)
        self.body2.position = (center + m1 / mt * span, 0.0)
        self.body1.velocity = (-m2 / mt * qd0, 0.0)
        self.body2.velocity = (m1 / mt * qd0, 0.0)
        self._attach_spring(self.body1, self.body2)
        self.forces = [0.0, 0.0]
        self.force_variation = 0.0
        """Total variation of the force commands so far, N (the effort)."""
        self._velocities = (-m2 / mt * qd0, m1 / mt * qd0)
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
