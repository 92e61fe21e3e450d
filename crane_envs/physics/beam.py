r"""The beam-spring-mass model of Vaughan & Singhose's multi-input shaping paper (Fig. 8).

Vaughan & Singhose use it to explain multi-input shaping (the paper's Sec. V): two
inputs, a translation and a rotation, that excite one vibratory mode
unequally. It is built from pymunk bodies and a :class:`~pymunk.DampedSpring`
(the base and the numerical scheme shared with the two-mass model are in
:mod:`crane_envs.physics.spring`) so that the paper's figures can be
reproduced in the same kind of simulation as the cranes.

Model (the paper's eqs. 2-3)
----------------------------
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

which for small :math:`\theta` is the paper's eq. 3,
:math:`\ddot x_3 = -\frac{k}{m} x_3 + \frac{k}{m} x_1 - \frac{k}{m} L\theta`
(without damping): gains per unit actuator acceleration :math:`b_{x_1} = -1`,
:math:`b_\theta = +L` (m per rad), whose ratio is the paper's eq. 10 scaling
:math:`-1/L`. The model keeps :math:`\sin\theta`; at the
:math:`\theta` of the paper's commands (under 0.1 rad) it differs from
:math:`\theta` by under 0.2 %.

SI units; the line is the x axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import ClassVar

import pymunk

from crane_envs.checks import (
    LENGTH_RANGE,
    MASS_RANGE,
    interval,
    real,
)
from crane_envs.modal import ModalModel
from crane_envs.physics.drives import Drive, DriveSpec, command_drives
from crane_envs.physics.spring import SpringConfig, SpringModel

__all__ = ["BEAM_INPUTS", "BeamSpringMassConfig", "BeamSpringMassModel"]

BEAM_INPUTS = ("x1", "theta")
"""Inputs of the beam model: base translation (m) and beam rotation (rad)."""


@dataclass(frozen=True)
class BeamSpringMassConfig(SpringConfig):
    r"""Physical configuration of the beam-spring-mass model (the paper's Fig. 8).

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
        Damper coefficient :math:`c`, N s/m, >= 0 (the paper's model has none).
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
    x1: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 2.0))
    theta: DriveSpec = field(default_factory=lambda: DriveSpec(0.5, 2.0))
    theta_limits: tuple[float, float] = (-0.5 * math.pi, 0.5 * math.pi)

    DRIVES: ClassVar[tuple[str, ...]] = ("x1", "theta")

    def _checked_fields(self) -> dict[str, object]:
        """Check the beam, the mass and the rotation's end stops; return their values."""
        limits = interval("theta_limits", self.theta_limits, strict=True, unit="rad")
        lo, hi = limits
        if not (-0.5 * math.pi <= lo <= 0.0 <= hi <= 0.5 * math.pi):
            raise ValueError(
                f"theta_limits must lie within [-pi/2, pi/2] and include 0, got {limits!r}"
            )
        return {
            "beam_length": real("beam_length", self.beam_length, *LENGTH_RANGE, unit="m"),
            "mass": real("mass", self.mass, *MASS_RANGE, unit="kg"),
            "theta_limits": limits,
        }

    @property
    def modal_mass(self) -> float:
        """The mode's mass: the mass :math:`m`, kg."""
        return self.mass

    def modal_model(self, theta: float = 0.0) -> ModalModel:
        r"""Return the mode linearized about rest at beam angle ``theta`` (rad).

        Modal coordinate: the spring deflection :math:`x_3 - e - L_0` (m).
        Gains per unit actuator acceleration: ``x1`` :math:`-1` (m per m),
        ``theta`` :math:`L\cos\theta` (m per rad); at :math:`\theta = 0` their
        ratio is the paper's eq. 10, :math:`-1/L`.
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


class BeamSpringMassModel(SpringModel[BeamSpringMassConfig]):
    r"""The beam-spring-mass model built in a fresh pymunk :class:`~pymunk.Space`.

    Parameters
    ----------
    config : BeamSpringMassConfig
        Physical configuration.
    position : float
        Initial translation :math:`x_1` of the beam's base (m); the beam
        starts at :math:`\theta = 0`, the mass at the spring's rest length
        plus ``deflection[0]`` beyond the beam end.
    deflection : sequence of float, optional
        Initial spring deflection and its rate ``(q, q_dot)`` (m, m/s);
        default ``(0, 0)``. Build a new model for every episode.
    """

    input_names = BEAM_INPUTS

    def _place(self, x1: float, q0: float, qd0: float) -> None:
        cfg = self.config
        self.drives = {
            "x1": Drive(cfg.x1, x1),
            "theta": Drive(cfg.theta, 0.0, *cfg.theta_limits),
        }
        self._drive_list = [self.drives[n] for n in BEAM_INPUTS]
        self.anchor = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.anchor.position = (x1, 0.0)
        self.mass_body = pymunk.Body(cfg.mass, math.inf)
        self.mass_body.position = (x1 + cfg.rest_length + q0, 0.0)
        self.mass_body.velocity = (qd0, 0.0)
        self._attach_spring(self.anchor, self.mass_body)
        self._velocity = qd0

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
        return self.deflection_amplitude()

    # -------------------------------------------------------------- dynamics
    def set_commands(self, commands: Sequence[float]) -> None:
        """Velocity commands ``(x1, theta)`` (m/s, rad/s), clipped to the drives' speeds."""
        command_drives(self._drive_list, commands)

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
