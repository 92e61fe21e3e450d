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

import numpy as np
from numpy.typing import NDArray

from crane_envs.physics.checks import ACCELERATION_RANGE, SPEED_RANGE, flag, real
from crane_envs.physics.fastnp import all_true, count_nonzero

__all__ = ["Drive", "DriveBatch", "DriveSpec", "all_still", "drive_spec"]


# The formulas of the drive model, shared by :class:`Drive` (floats) and
# :class:`DriveBatch` (numpy arrays over many cranes): arithmetic only, so both
# give the same result bit for bit.
def lag_fraction(dt: float, time_constant: float) -> float:
    """Fraction of the gap to the command a lagged drive closes in one substep of ``dt`` s."""
    return 1.0 - math.exp(-dt / time_constant)


def substep_position(x: Any, v0: Any, v1: Any, dt: float) -> Any:
    """Position (m or rad) after a substep of constant acceleration from ``v0`` to ``v1``."""
    return x + 0.5 * (v0 + v1) * dt


def ramp_position(x: Any, v0: Any, a: Any, n: int, dt: float) -> Any:
    """Position after ``n`` substeps at constant acceleration ``a`` from velocity ``v0``."""
    return x + (v0 * n + 0.5 * a * n * n * dt) * dt


def cruise_position(x: Any, cmd: Any, n: int, dt: float) -> Any:
    """Position after ``n`` substeps at the constant velocity ``cmd``."""
    return x + cmd * n * dt


def ramp_velocity(v0: Any, a: Any, k: Any, dt: float) -> Any:
    """Velocity after ``k`` substeps at constant acceleration ``a`` from ``v0``."""
    return v0 + a * k * dt


def ramp_cruise_position(x: Any, v0: Any, a: Any, k: Any, n: int, cmd: Any, dt: float) -> Any:
    """Position after ``k`` substeps at ``a``, one reaching ``cmd``, the rest at ``cmd``."""
    v_k = ramp_velocity(v0, a, k, dt)
    return x + (v0 + 0.5 * a * k * dt) * k * dt + 0.5 * (v_k + cmd) * dt + cmd * (n - k - 1) * dt


def ramp_to_command(
    x: float, v0: float, cmd: float, max_acceleration: float, n: int, dt: float
) -> tuple[float, int, float, float, float]:
    """``n`` substeps of full acceleration towards ``cmd`` (``v0 != cmd``), cruising once there.

    Returns ``(a, k, partial, position, velocity)``: ``k`` substeps at ``a``
    (``+-max_acceleration``), then, if ``k < n``, one at ``partial`` that
    reaches ``cmd`` and the rest at zero acceleration; the position and
    velocity after the ``n`` substeps.
    """
    dv_max = max_acceleration * dt
    gap = cmd - v0
    a = max_acceleration if gap > 0 else -max_acceleration
    k = int(abs(gap) / dv_max)
    if k >= n:
        return a, k, 0.0, ramp_position(x, v0, a, n, dt), ramp_velocity(v0, a, n, dt)
    partial = (gap - a * k * dt) / dt
    return a, k, partial, ramp_cruise_position(x, v0, a, k, n, cmd, dt), cmd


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
                target = v0 + (cmd - v0) * lag_fraction(dt, spec.time_constant)
                # the exponential approach never ends; snap once within 1e-6 of max_speed
                if abs(target - cmd) < 1e-6 * spec.max_speed:
                    target = cmd
            dv_max = spec.max_acceleration * dt
            v1 = v0 + min(max(target - v0, -dv_max), dv_max)
        acc = (v1 - v0) / dt
        x = substep_position(self.position, v0, v1, dt)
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
                x = cruise_position(x0, cmd, 1, dt)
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
                x = substep_position(x0, v0, v1, dt)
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
                x = cruise_position(self.position, cmd, n, dt)
                v1 = cmd
            else:
                a_max, k, partial, x, v1 = ramp_to_command(
                    self.position, v0, cmd, spec.max_acceleration, n, dt
                )
                if k >= n:
                    accels = [a_max] * n
                else:
                    accels = [a_max] * k + [partial] + [0.0] * (n - k - 1)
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


_Array = NDArray[np.float64]


class DriveBatch:
    """``n`` drives of one spec (one per crane of a vector env), their state as arrays.

    Follows :class:`Drive` exactly, crane by crane: :meth:`profile` takes the
    same closed form where :meth:`Drive.profile` does and the substep-by-substep
    :meth:`Drive.advance` elsewhere, with the same formulas (the module's
    shared functions), so each crane's drive moves bit for bit as a
    :class:`Drive` would.

    Parameters
    ----------
    spec : DriveSpec
        The drives' limits (shared).
    n : int
        Number of drives.
    lower, upper : float
        Position limits (m or rad), shared.
    skip_still : bool
        Whether the model these drives belong to skips :meth:`Drive.profile`
        for a drive that is still and commanded to stay still (as
        :class:`~crane_envs.physics.tower.TowerCraneModel` does; the planar
        model profiles every drive, which turns a -0.0 velocity or command
        into the command's sign and a -0.0 position into +0.0).

    Attributes
    ----------
    position, velocity, command, velocity_variation, pending_jump : ndarray, shape (n,)
        As the :class:`Drive` attributes of the same names (``pending_jump``:
        ``Drive._pending_jump``).
    """

    def __init__(
        self,
        spec: DriveSpec,
        n: int,
        lower: float = -math.inf,
        upper: float = math.inf,
        skip_still: bool = False,
    ) -> None:
        self.spec = spec
        self.skip_still = bool(skip_still)
        self.n = int(n)
        self.lower = float(lower)
        self.upper = float(upper)
        self._bounded = math.isfinite(self.lower) or math.isfinite(self.upper)
        self.position = np.zeros(self.n)
        self.velocity = np.zeros(self.n)
        self.command = np.zeros(self.n)
        self.velocity_variation = np.zeros(self.n)
        self.pending_jump = np.zeros(self.n)
        self.jumped = False
        """Whether the last :meth:`profile` had a nonzero jump (an ideal drive, an end stop)."""
        self._zeros: dict[int, _Array] = {}
        self._ones = np.ones(self.n)
        # a Drive of the same spec and limits, to run the scalar model on single cranes
        self._scalar = Drive(spec, min(max(0.0, self.lower), self.upper), self.lower, self.upper)

    def load(self, i: int, drive: Drive) -> None:
        """Copy the state of ``drive`` (a fresh crane's) into slot ``i``."""
        self.position[i] = drive.position
        self.velocity[i] = drive.velocity
        self.command[i] = drive.command
        self.velocity_variation[i] = drive.velocity_variation
        self.pending_jump[i] = drive._pending_jump

    def set_commands(self, velocity: _Array) -> None:
        """Set the velocity commands (m/s or rad/s), clipped to ``max_speed``."""
        vmax = self.spec.max_speed
        np.minimum(np.maximum(velocity, -vmax), vmax, out=self.command)

    def still(self) -> NDArray[np.bool_]:
        """Whether each drive's velocity is zero with no end-stop jump pending."""
        if not count_nonzero(self.pending_jump):
            return self.velocity == 0.0
        return (self.velocity == 0.0) & (self.pending_jump == 0.0)

    def _effective_command(self, position: _Array, command: _Array) -> _Array:
        if not self._bounded:
            return command
        blocked = ((position >= self.upper) & (command > 0.0)) | (
            (position <= self.lower) & (command < 0.0)
        )
        return np.where(blocked, 0.0, command)

    def _advance(self, index: NDArray[np.intp] | None, dt: float) -> tuple[_Array, _Array]:
        """Run :meth:`Drive.advance` on drives ``index`` (None: all); return jumps, accels."""
        sel = slice(None) if index is None else index
        spec = self.spec
        jump = self.pending_jump[sel].copy()  # (a view for index None, rewritten below)
        v0 = self.velocity[sel] + jump
        position = self.position[sel]
        cmd = self._effective_command(position, self.command[sel])
        if spec.ideal:
            jump = jump + (cmd - v0)
            v0 = v1 = cmd
        else:
            target = cmd
            if spec.time_constant > 0.0:
                target = v0 + (cmd - v0) * lag_fraction(dt, spec.time_constant)
                target = np.where(np.abs(target - cmd) < 1e-6 * spec.max_speed, cmd, target)
            dv_max = spec.max_acceleration * dt
            v1 = v0 + np.minimum(np.maximum(target - v0, -dv_max), dv_max)
        acc = (v1 - v0) / dt
        x = substep_position(position, v0, v1, dt)
        dv = np.abs(v1 - v0)
        variation = self.velocity_variation[sel] + (np.abs(jump) + dv)
        pending = np.zeros_like(v0)
        if self._bounded:
            out = (x > self.upper) | (x < self.lower)
            if count_nonzero(out):
                acc = np.where(out, 0.0, acc)
                x = np.where(x > self.upper, self.upper, np.where(x < self.lower, self.lower, x))
                pending = np.where(out, -v0, 0.0)
                variation = np.where(out, variation - dv, variation)
                v1 = np.where(out, v0, v1)
        self.position[sel] = x
        self.velocity[sel] = v1
        self.velocity_variation[sel] = variation
        self.pending_jump[sel] = pending
        return jump, acc

    def _in_limits(self, x: _Array) -> bool:
        """Whether every position ``x`` lies within the limits (False for a NaN)."""
        if self._bounded:
            return all_true((x >= self.lower) & (x <= self.upper))
        return all_true(x == x)  # not NaN (as Python's chained comparison with infinities)

    def _scalar_profile(self, i: int, n: int, dt: float) -> tuple[list[float], list[float]]:
        """Run :meth:`Drive.profile` on drive ``i`` alone (the scalar model itself)."""
        d = self._scalar
        d.position = float(self.position[i])
        d.velocity = float(self.velocity[i])
        d.command = float(self.command[i])
        d.velocity_variation = float(self.velocity_variation[i])
        d._pending_jump = float(self.pending_jump[i])
        jumps, accels = d.profile(n, dt)
        return jumps, accels

    def _limited_profile(self, n: int, dt: float) -> tuple[_Array, _Array] | None:
        """:meth:`profile` of acceleration-limited drives without lag or pending jumps.

        The common case in few numpy operations: every drive ramping at the
        full acceleration for all ``n`` substeps (or cruising at its command)
        takes the closed form of :meth:`Drive.profile` over all drives at
        once; the few that reach their command within the step run the
        scalar :meth:`Drive.profile`. Returns None (nothing changed) when a
        drive sits at an end stop or would pass one: :meth:`profile` then
        takes its general path.
        """
        x0, v0, cmd = self.position, self.velocity, self.command
        if self._bounded and not all_true((x0 > self.lower) & (x0 < self.upper)):
            return None  # a command may be blocked by an end stop
        amax = self.spec.max_acceleration
        dv_max = amax * dt
        if n == 1:  # Drive.profile's one-substep form (that of Drive.advance)
            dv = cmd - v0
            np.minimum(dv, dv_max, out=dv)
            np.maximum(dv, -dv_max, out=dv)
            v1 = v0 + dv
            x = substep_position(x0, v0, v1, dt)
            if not self._in_limits(x):
                return None
            change = v1 - v0
            acc = change / dt
            np.abs(change, out=change)
            self.velocity_variation = self.velocity_variation + change
            self.position, self.velocity = x, v1
            return self._zero_profile(1)[0], acc[None, :]
        gap = cmd - v0
        steps = np.abs(gap)
        steps /= dv_max  # k = int(steps) substeps at full acceleration
        # a full-acceleration ramp over all n substeps (k >= n): a_max = +-amax, and
        # ramp_velocity / ramp_position's acceleration terms are +-constants (the
        # sign of gap times each constant: copysign, exactly)
        sign = np.copysign(self._ones, gap)
        a_max = sign * amax
        x = v0 * n
        x += sign * (0.5 * amax * n * n * dt)
        x *= dt
        x += x0
        v1 = v0 + sign * (amax * n * dt)
        acc_row: Any = a_max
        scalar: list[int] = []
        short = steps < n
        if count_nonzero(short):  # some drives cruise (v0 == cmd) or reach cmd within the step
            flat = gap == 0.0
            if count_nonzero(flat):
                x = np.where(flat, cruise_position(x0, cmd, n, dt), x)
                v1 = np.where(flat, cmd, v1)
                acc_row = np.where(flat, 0.0, a_max)
                short &= ~flat
            scalar = short.nonzero()[0].tolist()
        if not self._in_limits(x):
            if self._bounded:
                out = (x < self.lower) | (x > self.upper)
            else:
                out = x != x
            scalar = sorted(set(scalar) | set(out.nonzero()[0].tolist()))
        accels = np.empty((n, self.n))
        accels[:] = acc_row
        jumps = self._zero_profile(n)[0]  # (copied before a scalar profile writes to it)
        if scalar:
            # the drives reaching their command within the step: Drive.profile's closed
            # form (ramp_to_command) on each, unless it would pass an end stop
            lo, hi = self.lower, self.upper
            rest = []
            for i in scalar:
                x0i, v0i, cmdi = float(x0[i]), float(v0[i]), float(cmd[i])
                if v0i == cmdi:  # cruising (at an end stop's reach): Drive.profile
                    rest.append(i)
                    continue
                _, k, partial, xi, _ = ramp_to_command(x0i, v0i, cmdi, amax, n, dt)
                if k < n and lo <= xi <= hi:
                    x[i], v1[i] = xi, cmdi
                    accels[k, i] = partial  # (a_max before it, as filled)
                    accels[k + 1 :, i] = 0.0
                else:
                    rest.append(i)
            scalar = rest
        variation = self.velocity_variation + np.abs(v1 - v0)
        if scalar:
            d = self._scalar
            jumps = jumps.copy()
            for i in scalar:
                j, a = self._scalar_profile(i, n, dt)
                x[i], v1[i], variation[i] = d.position, d.velocity, d.velocity_variation
                self.pending_jump[i] = d._pending_jump
                jumps[:, i] = j
                accels[:, i] = a
                if any(j):
                    self.jumped = True
        self.position, self.velocity, self.velocity_variation = x, v1, variation
        return jumps, accels

    def _zero_profile(self, n: int) -> tuple[_Array, _Array]:
        """Zero jumps and accelerations, shape ``(n, self.n)``: one read-only array per ``n``."""
        zeros = self._zeros.get(n)
        if zeros is None:
            zeros = np.zeros((n, self.n))
            zeros.setflags(write=False)
            self._zeros[n] = zeros
        return zeros, zeros

    def profile(self, n: int, dt: float) -> tuple[_Array, _Array]:
        """Advance ``n`` substeps; return the jumps and accelerations, shape ``(n, self.n)`` each.

        Crane by crane the same as :meth:`Drive.profile` (or, with
        ``skip_still``, nothing for a drive still and commanded still).
        :attr:`jumped` tells whether any jump is nonzero.
        """
        moving = count_nonzero(self.velocity)
        commanded = count_nonzero(self.command)
        still = not (moving or commanded or count_nonzero(self.pending_jump))
        if self.skip_still and still:  # the model skips the drive: nothing moves
            self.jumped = False
            return self._zero_profile(n)
        if not self.skip_still or still or moving == self.n or commanded == self.n:
            return self._profile(n, dt, still)  # (no crane whose drive the model skips)
        # the model skips its still drives: they keep their state (its signed zeros too)
        idle = (self.velocity == 0.0) & (self.command == 0.0) & (self.pending_jump == 0.0)
        if not count_nonzero(idle):
            return self._profile(n, dt, still)
        kept = (self.position.copy(), self.velocity.copy(), self.velocity_variation.copy())
        jumps, accels = self._profile(n, dt, still)
        self.position = np.where(idle, kept[0], self.position)
        self.velocity = np.where(idle, kept[1], self.velocity)
        self.velocity_variation = np.where(idle, kept[2], self.velocity_variation)
        self.pending_jump[idle] = 0.0
        if jumps.flags.writeable:  # (not the shared zero profile, zero already)
            jumps[:, idle] = 0.0
        accels[:, idle] = 0.0
        return jumps, accels

    def _profile(self, n: int, dt: float, still: bool) -> tuple[_Array, _Array]:
        """:meth:`profile` of every drive (``still``: every one still, commanded still)."""
        spec = self.spec
        rest: NDArray[np.bool_] | None = None  # drives left to advance substep by substep
        self.jumped = False
        if still:
            # every drive still and commanded to stay still: nothing moves (with
            # skip_still, profile returned the shared zero profile before this)
            if not count_nonzero(np.signbit(self.velocity) | np.signbit(self.command)):
                # every velocity and command +0.0: Drive.profile only adds +0.0 to
                # the position (which makes a -0.0 one +0.0)
                self.position = self.position + 0.0
                return np.zeros((n, self.n)), np.zeros((n, self.n))
        if spec.time_constant == 0.0 and not spec.ideal and not count_nonzero(self.pending_jump):
            fast = self._limited_profile(n, dt)
            if fast is not None:
                return fast
        jumps = np.zeros((n, self.n))
        if n > 1 and spec.time_constant == 0.0:
            x0, v0 = self.position, self.velocity
            cmd = self._effective_command(x0, self.command)
            with np.errstate(invalid="ignore", over="ignore"):
                if spec.ideal:
                    x = cruise_position(x0, cmd, n, dt)
                    v1 = cmd
                    acc_rows: Any = 0.0
                else:
                    gap = cmd - v0
                    flat = gap == 0.0  # v0 == cmd
                    any_flat = bool(count_nonzero(flat))
                    # the sign of gap where it is nonzero (flat drives do not use it)
                    a_max = np.copysign(spec.max_acceleration, gap)
                    k = (np.abs(gap) / (spec.max_acceleration * dt)).astype(np.int64)
                    full = k >= n
                    x = ramp_position(x0, v0, a_max, n, dt)
                    v1 = ramp_velocity(v0, a_max, n, dt)
                    acc_rows = a_max
                    if any_flat:
                        full |= flat
                        x = np.where(flat, cruise_position(x0, cmd, n, dt), x)
                        v1 = np.where(flat, cmd, v1)
                        acc_rows = np.where(flat, 0.0, a_max)
                    if not all_true(full):
                        partial = (gap - a_max * k * dt) / dt
                        x = np.where(full, x, ramp_cruise_position(x0, v0, a_max, k, n, cmd, dt))
                        v1 = np.where(full, v1, cmd)
                        t = np.arange(n)[:, None]
                        acc_rows = np.where(
                            full | (t < k), acc_rows, np.where(t == k, partial, 0.0)
                        )
                if self._bounded:
                    ok = (self.lower <= x) & (x <= self.upper)
                else:
                    ok = x == x  # not NaN (as Python's chained comparison with infinities)
                if count_nonzero(self.pending_jump):
                    ok &= self.pending_jump == 0.0
            all_ok = all_true(ok)
            if spec.ideal:
                jumps[0] = cmd - v0 if all_ok else np.where(ok, cmd - v0, 0.0)
                self.jumped = True
            accels = np.empty((n, self.n))
            accels[:] = acc_rows if all_ok else np.where(ok, acc_rows, 0.0)
            if all_ok:
                self.velocity_variation = self.velocity_variation + np.abs(v1 - v0)
                self.position = x
                self.velocity = np.array(v1, dtype=np.float64)
            else:
                self.velocity_variation = np.where(
                    ok, self.velocity_variation + np.abs(v1 - v0), self.velocity_variation
                )
                self.position = np.where(ok, x, x0)
                self.velocity = np.where(ok, v1, v0)
                rest = ~ok
        else:
            accels = np.zeros((n, self.n))
            rest = np.ones(self.n, dtype=bool)
        if rest is not None:
            index = None if rest.all() else np.flatnonzero(rest)
            for i in range(n):
                j, a = self._advance(index, dt)
                if index is None:
                    jumps[i], accels[i] = j, a
                else:
                    jumps[i, index], accels[i, index] = j, a
            self.jumped = True
        return jumps, accels


def all_still(drives: list[DriveBatch]) -> NDArray[np.bool_]:
    """Whether every one of ``drives`` (of the same cranes) is still, crane by crane."""
    if len(drives) == 1:
        return drives[0].still()
    if any(count_nonzero(d.pending_jump) for d in drives):
        still = drives[0].still()
        for d in drives[1:]:
            still &= d.still()
        return still
    # (the drives whose every velocity is zero leave the answer to the others)
    moving = [d.velocity for d in drives if count_nonzero(d.velocity)]
    if not moving:
        still = np.empty(drives[0].n, dtype=bool)
        still.fill(True)
        return still
    if len(moving) == 1:
        return moving[0] == 0.0
    return np.logical_not(np.logical_or.reduce(moving, axis=0))
