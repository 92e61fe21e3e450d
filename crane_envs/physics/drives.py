r"""Drive models: how an actuator's velocity follows its velocity command.

A drive turns a velocity command (m/s for travel and hoist drives, rad/s for
slewing) into the actuator's motion. Three behaviours are modelled:

* **ideal** — the velocity equals the (speed-limited) command at once; used to
  validate the models against linear theory;
* **acceleration-limited** — the velocity moves toward the command at most at
  ``max_acceleration``;
* **lagged** — with ``time_constant > 0`` the velocity follows a first-order
  lag, :math:`\\tau \\dot v = v_c - v`, whose acceleration is also limited
  (the velocity snaps to the command once within 1e-6 of ``max_speed``).

The drive is advanced in fixed physics substeps of length ``dt``. Its motion
over a substep is a velocity jump at the start (an ideal drive following a new
command, or an end stop) and then a constant acceleration, so its position
advances by the mean of the velocities at the two ends of the substep, exactly
for that profile.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from crane_envs.physics.checks import ACCELERATION_RANGE, SPEED_RANGE, flag, real

__all__ = ["Drive", "DriveSpec", "drive_spec"]


@dataclass(frozen=True)
class DriveSpec:
    r"""Limits and behaviour of one drive.

    Parameters
    ----------
    max_speed : float
        Largest speed the drive is commanded to (m/s or rad/s), > 0. Action
        +1 maps to ``+max_speed``.
    max_acceleration : float
        Acceleration limit (m/s^2 or rad/s^2), > 0; ``math.inf`` with
        ``time_constant == 0`` gives the ideal drive.
    time_constant : float
        First-order lag time constant :math:`\\tau` (s), >= 0; 0 means no lag.
    ideal : bool
        If true the velocity follows the command at once (``max_acceleration``
        and ``time_constant`` are then ignored).
    """

    max_speed: float = 0.5
    max_acceleration: float = 1.0
    time_constant: float = 0.0
    ideal: bool = False

    def __post_init__(self) -> None:
        """Check the limits (errors name the field) and store them as floats."""
        fields = (
            ("max_speed", real("max_speed", self.max_speed, 0.0, low_open=True)),
            (
                "max_acceleration",
                real("max_acceleration", self.max_acceleration, 0.0, low_open=True, allow_inf=True),
            ),
            ("time_constant", real("time_constant", self.time_constant, 0.0, unit="s")),
            ("ideal", flag("ideal", self.ideal)),
        )
        for name, value in fields:
            object.__setattr__(self, name, value)


def drive_spec(
    max_speed: tuple[str, Any],
    max_acceleration: tuple[str, Any],
    time_constant: tuple[str, Any],
    ideal: tuple[str, Any],
    unit: str = "m",
) -> DriveSpec:
    """Build a :class:`DriveSpec` from env arguments, checked under the env's own names.

    Each parameter is ``(argument name, value)``, e.g.
    ``("hoist_max_speed", 0.2)``. Speeds must lie in
    :data:`~crane_envs.physics.checks.SPEED_RANGE`, accelerations in
    :data:`~crane_envs.physics.checks.ACCELERATION_RANGE` or be ``inf``, the
    time constant be finite and >= 0 s; ``unit`` is the drive's length unit
    (``"m"`` or ``"rad"``) for the messages.
    """
    (vn, v), (an, a), (tn, t), (idn, i) = max_speed, max_acceleration, time_constant, ideal
    return DriveSpec(
        real(vn, v, *SPEED_RANGE, unit=f"{unit}/s"),
        real(an, a, *ACCELERATION_RANGE, unit=f"{unit}/s^2", allow_inf=True),
        real(tn, t, 0.0, unit="s"),
        flag(idn, i),
    )


class Drive:
    """State of one drive (position, velocity) advanced substep by substep.

    Over each substep the drive's motion is a velocity jump at the start of
    the substep (ideal drive, or an end stop) followed by a constant
    acceleration, so the models can apply it exactly.

    Parameters
    ----------
    spec : DriveSpec
        The drive's limits.
    position : float
        Initial position (m or rad).
    lower, upper : float
        Position limits (m or rad), ``lower <= position <= upper``. The drive
        stops dead at a limit (an end stop), and a command that would move it
        further is treated as zero.
    """

    __slots__ = (
        "_pending_jump",
        "acceleration",
        "command",
        "lower",
        "position",
        "spec",
        "upper",
        "velocity",
        "velocity_variation",
    )

    def __init__(
        self,
        spec: DriveSpec,
        position: float = 0.0,
        lower: float = -math.inf,
        upper: float = math.inf,
    ) -> None:
        if not lower <= position <= upper:
            raise ValueError(f"position {position!r} must lie within [{lower!r}, {upper!r}]")
        self.spec = spec
        self.position = float(position)
        self.velocity = 0.0
        self.acceleration = 0.0
        self.command = 0.0
        self.velocity_variation = 0.0
        self.lower = float(lower)
        self.upper = float(upper)
        self._pending_jump = 0.0

    def set_command(self, velocity: float) -> None:
        """Set the velocity command (m/s or rad/s), clipped to ``max_speed``."""
        vmax = self.spec.max_speed
        v = float(velocity)
        self.command = vmax if v > vmax else (-vmax if v < -vmax else v)

    def _effective_command(self) -> float:
        cmd = self.command
        if (self.position >= self.upper and cmd > 0.0) or (
            self.position <= self.lower and cmd < 0.0
        ):
            return 0.0
        return cmd

    def advance(self, dt: float) -> tuple[float, float]:
        """Advance one substep of ``dt`` seconds.

        Returns
        -------
        jump : float
            Velocity change at the start of the substep (m/s or rad/s).
        acceleration : float
            Constant acceleration over the substep (m/s^2 or rad/s^2).
        """
        spec = self.spec
        jump = self._pending_jump
        self._pending_jump = 0.0
        v0 = self.velocity + jump
        cmd = self._effective_command()
        if spec.ideal:
            jump += cmd - v0
            v0 = v1 = cmd
        else:
            target = cmd
            if spec.time_constant > 0.0:
                target = v0 + (cmd - v0) * (1.0 - math.exp(-dt / spec.time_constant))
                # the exponential approach never ends; snap once within 1e-6 of max_speed
                if abs(target - cmd) < 1e-6 * spec.max_speed:
                    target = cmd
            dv_max = spec.max_acceleration * dt
            v1 = v0 + min(max(target - v0, -dv_max), dv_max)
        acc = (v1 - v0) / dt
        x = self.position + 0.5 * (v0 + v1) * dt
        self.velocity_variation += abs(jump) + abs(v1 - v0)
        if x > self.upper or x < self.lower:
            # end stop: the drive moves on at v0 for this substep, lands on the
            # limit and stops dead at the start of the next one
            acc = 0.0
            x = self.upper if x > self.upper else self.lower
            self._pending_jump = -v0
            self.velocity_variation -= abs(v1 - v0)
            v1 = v0
        self.position = x
        self.velocity = v1
        self.acceleration = acc
        return jump, acc

    def profile(self, n: int, dt: float) -> tuple[list[float], list[float]]:
        """Advance ``n`` substeps; return the jumps and accelerations of each.

        Equivalent to ``n`` calls of :meth:`advance` (the tests check this);
        ideal and acceleration-limited drives without lag take a closed form.
        """
        spec = self.spec
        if n == 1 and spec.time_constant == 0.0 and self._pending_jump == 0.0:
            # one substep (the tower's default): the same as advance(), inlined
            v0 = self.velocity
            cmd = self.command
            x0 = self.position
            if (x0 >= self.upper and cmd > 0.0) or (x0 <= self.lower and cmd < 0.0):
                cmd = 0.0
            if spec.ideal:
                x = x0 + cmd * dt
                if self.lower <= x <= self.upper:
                    self.velocity_variation += abs(cmd - v0)
                    self.position, self.velocity, self.acceleration = x, cmd, 0.0
                    return [cmd - v0], [0.0]
            else:
                dv_max = spec.max_acceleration * dt
                dv = cmd - v0
                if dv > dv_max:
                    dv = dv_max
                elif dv < -dv_max:
                    dv = -dv_max
                v1 = v0 + dv
                x = x0 + 0.5 * (v0 + v1) * dt
                if self.lower <= x <= self.upper:
                    acc = (v1 - v0) / dt
                    self.velocity_variation += abs(v1 - v0)
                    self.position, self.velocity, self.acceleration = x, v1, acc
                    return [0.0], [acc]
            jump, acc = self.advance(dt)
            return [jump], [acc]
        if spec.time_constant == 0.0 and self._pending_jump == 0.0:
            v0 = self.velocity
            cmd = self._effective_command()
            jumps = [0.0] * n
            if spec.ideal or v0 == cmd:
                jumps[0] = cmd - v0
                accels = [0.0] * n
                x = self.position + cmd * n * dt
                v1 = cmd
            else:
                dv_max = spec.max_acceleration * dt
                gap = cmd - v0
                a_max = spec.max_acceleration if gap > 0 else -spec.max_acceleration
                k = int(abs(gap) / dv_max)
                if k >= n:
                    accels = [a_max] * n
                    v1 = v0 + a_max * n * dt
                    x = self.position + (v0 * n + 0.5 * a_max * n * n * dt) * dt
                else:
                    partial = (gap - a_max * k * dt) / dt
                    accels = [a_max] * k + [partial] + [0.0] * (n - k - 1)
                    v_k = v0 + a_max * k * dt
                    x = (
                        self.position
                        + (v0 + 0.5 * a_max * k * dt) * k * dt
                        + 0.5 * (v_k + cmd) * dt
                        + cmd * (n - k - 1) * dt
                    )
                    v1 = cmd
            if self.lower <= x <= self.upper:
                self.velocity_variation += abs(v1 - v0)
                self.position = x
                self.velocity = v1
                self.acceleration = accels[-1]
                return jumps, accels
        out = [self.advance(dt) for _ in range(n)]
        return [j for j, _ in out], [a for _, a in out]

    @property
    def is_still(self) -> bool:
        """True when the drive's velocity is zero (and no end-stop jump is pending)."""
        return self.velocity == 0.0 and self._pending_jump == 0.0
