r"""Drive models: how an actuator's velocity follows its velocity command.

A drive turns a velocity command (m/s for travel and hoist drives, rad/s for
slewing) into the actuator's motion. Three behaviours are modelled:

* **ideal** — the velocity equals the (speed-limited) command at once; used to
  validate the models against linear theory;
* **acceleration-limited** — the velocity moves toward the command at most at
  ``max_acceleration``;
* **lagged** — with ``time_constant > 0`` the velocity follows a first-order
  lag, :math:`\tau \dot v = v_c - v`, whose acceleration is also limited
  (the velocity snaps to the command once within 1e-6 of ``max_speed``).

The drive is advanced in fixed physics substeps of length ``dt``. Its motion
over a substep is a velocity jump at the start (an ideal drive following a new
command, or an end stop) and then a constant acceleration, so its position
advances by the mean of the velocities at the two ends of the substep, exactly
for that profile.

One implementation
------------------
Every drive of a model lives in a :class:`DriveTable`: one row of floats per
drive (its state, its limits and its spec; the columns are this module's
``POSITION``, ``VELOCITY``, ...), so that the crane models advance the drives
of all their cranes inside their compiled step (:func:`profile`, called by
the planar and tower kernels). :class:`Drive` is one row seen as an object
(a table of its own, or a row of a model's table), for the policies that
predict a drive's motion and for the paper's benchmark models; its
:meth:`Drive.profile` runs the same compiled :func:`profile`. The functions
are compiled by numba (IEEE arithmetic as written, no fast-math; compiled
code cached across processes: :mod:`crane_envs.physics.jit`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, overload

import numpy as np
from numpy.typing import NDArray

from crane_envs.checks import ACCELERATION_RANGE, SPEED_RANGE, flag, real
from crane_envs.physics.jit import jit

__all__ = [
    "ACCELERATION",
    "AMAX",
    "COMMAND",
    "IDEAL",
    "LOWER",
    "N_COLUMNS",
    "PENDING_JUMP",
    "POSITION",
    "TAU",
    "UPPER",
    "VARIATION",
    "VELOCITY",
    "VMAX",
    "Drive",
    "DriveBatch",
    "DriveColumns",
    "DriveSpec",
    "DriveTable",
    "advance",
    "check_drive_specs",
    "command_drives",
    "drive_spec",
    "profile",
]

FloatArray = NDArray[np.float64]


# Columns of a DriveTable row.
POSITION, VELOCITY, ACCELERATION, COMMAND, VARIATION, PENDING_JUMP = 0, 1, 2, 3, 4, 5
LOWER, UPPER, VMAX, AMAX, TAU, IDEAL = 6, 7, 8, 9, 10, 11
N_COLUMNS = 12


@jit
def lag_fraction(dt: float, time_constant: float) -> float:
    """Fraction of the gap to the command a lagged drive closes in one substep of ``dt`` s."""
    return 1.0 - math.exp(-dt / time_constant)


@jit
def substep_position(x: float, v0: float, v1: float, dt: float) -> float:
    """Position (m or rad) after a substep of constant acceleration from ``v0`` to ``v1``."""
    return x + 0.5 * (v0 + v1) * dt


@jit
def ramp_position(x: float, v0: float, a: float, n: int, dt: float) -> float:
    """Position after ``n`` substeps at constant acceleration ``a`` from velocity ``v0``."""
    return x + (v0 * n + 0.5 * a * n * n * dt) * dt


@jit
def cruise_position(x: float, cmd: float, n: int, dt: float) -> float:
    """Position after ``n`` substeps at the constant velocity ``cmd``."""
    return x + cmd * n * dt


@jit
def ramp_velocity(v0: float, a: float, k: int, dt: float) -> float:
    """Velocity after ``k`` substeps at constant acceleration ``a`` from ``v0``."""
    return v0 + a * k * dt


@jit
def ramp_cruise_position(
    x: float, v0: float, a: float, k: int, n: int, cmd: float, dt: float
) -> float:
    """Position after ``k`` substeps at ``a``, one reaching ``cmd``, the rest at ``cmd``."""
    v_k = ramp_velocity(v0, a, k, dt)
    return x + (v0 + 0.5 * a * k * dt) * k * dt + 0.5 * (v_k + cmd) * dt + cmd * (n - k - 1) * dt


@jit
def still_rows(
    d: FloatArray, n_inputs: int, n: int, speed_tol: float, acc_tol: float, out: Any
) -> None:
    """Write into ``out`` (shape ``(n,)``, bool) whether every drive of each crane is still.

    Drive ``j`` of crane ``i`` is row ``j * n + i`` of the table ``d``; see
    :meth:`DriveBatch.still` for the rule.
    """
    for i in range(n):
        ok = True
        for j in range(n_inputs):
            k = j * n + i
            v = d[k, VELOCITY]
            if d[k, PENDING_JUMP] != 0.0:
                ok = False
                break
            if v == 0.0:
                continue
            if speed_tol == 0.0 or abs(v) > speed_tol * d[k, VMAX]:
                ok = False
                break
            if d[k, IDEAL] == 0.0 and abs(d[k, ACCELERATION]) > acc_tol * d[k, AMAX]:
                ok = False
                break
        out[i] = ok


@jit
def _effective_command(d: FloatArray, k: int) -> float:
    """Drive ``k``'s command, or 0 where an end stop blocks it."""
    cmd = d[k, COMMAND]
    x = d[k, POSITION]
    if (x >= d[k, UPPER] and cmd > 0.0) or (x <= d[k, LOWER] and cmd < 0.0):
        return 0.0
    return cmd


@jit
def advance(d: FloatArray, k: int, dt: float) -> tuple[float, float]:
    """Advance drive ``k`` of table ``d`` one substep of ``dt`` s; return ``(jump, acceleration)``.

    ``jump`` is the velocity change at the start of the substep (m/s or
    rad/s), ``acceleration`` the constant acceleration over it (m/s^2 or
    rad/s^2). At an end stop the drive moves on at its velocity for this
    substep, lands on the limit and stops dead at the start of the next one.
    """
    jump = d[k, PENDING_JUMP]
    d[k, PENDING_JUMP] = 0.0
    v0 = d[k, VELOCITY] + jump
    cmd = _effective_command(d, k)
    if d[k, IDEAL] != 0.0:
        jump += cmd - v0
        v0 = cmd
        v1 = cmd
    else:
        target = cmd
        tau = d[k, TAU]
        if tau > 0.0:
            target = v0 + (cmd - v0) * lag_fraction(dt, tau)
            # the exponential approach never ends; snap once within 1e-6 of max_speed
            if abs(target - cmd) < 1e-6 * d[k, VMAX]:
                target = cmd
        dv_max = d[k, AMAX] * dt
        v1 = v0 + min(max(target - v0, -dv_max), dv_max)
    acc = (v1 - v0) / dt
    x = substep_position(d[k, POSITION], v0, v1, dt)
    d[k, VARIATION] += abs(jump) + abs(v1 - v0)
    upper, lower = d[k, UPPER], d[k, LOWER]
    if x > upper or x < lower:
        acc = 0.0
        x = upper if x > upper else lower
        d[k, PENDING_JUMP] = -v0
        d[k, VARIATION] -= abs(v1 - v0)
        v1 = v0
    d[k, POSITION] = x
    d[k, VELOCITY] = v1
    d[k, ACCELERATION] = acc
    return jump, acc


@jit
def profile(
    d: FloatArray, k: int, n: int, dt: float, jumps: FloatArray, accels: FloatArray
) -> None:
    """Advance drive ``k`` ``n`` substeps; write each substep's jump and acceleration.

    ``jumps`` and ``accels`` (length ``n``) receive the values of :func:`advance`
    for each substep. Ideal and acceleration-limited drives without lag take
    a closed form (the same motion; ``tests/crane_envs/physics/test_planar_physics.py`` checks
    it against substep-by-substep advances).
    """
    no_lag = d[k, TAU] == 0.0 and d[k, PENDING_JUMP] == 0.0
    ideal = d[k, IDEAL] != 0.0
    x0, v0 = d[k, POSITION], d[k, VELOCITY]
    lower, upper = d[k, LOWER], d[k, UPPER]
    if n == 1 and no_lag:
        # one substep (the tower's default): advance(), without the end-stop bookkeeping
        cmd = _effective_command(d, k)
        if ideal:
            x = cruise_position(x0, cmd, 1, dt)
            if lower <= x <= upper:
                d[k, VARIATION] += abs(cmd - v0)
                d[k, POSITION], d[k, VELOCITY], d[k, ACCELERATION] = x, cmd, 0.0
                jumps[0], accels[0] = cmd - v0, 0.0
                return
        else:
            dv_max = d[k, AMAX] * dt
            dv = cmd - v0
            if dv > dv_max:
                dv = dv_max
            elif dv < -dv_max:
                dv = -dv_max
            v1 = v0 + dv
            x = substep_position(x0, v0, v1, dt)
            if lower <= x <= upper:
                acc = (v1 - v0) / dt
                d[k, VARIATION] += abs(v1 - v0)
                d[k, POSITION], d[k, VELOCITY], d[k, ACCELERATION] = x, v1, acc
                jumps[0], accels[0] = 0.0, acc
                return
        jumps[0], accels[0] = advance(d, k, dt)
        return
    if no_lag:
        cmd = _effective_command(d, k)
        if ideal or v0 == cmd:
            x = cruise_position(x0, cmd, n, dt)
            v1 = cmd
            first_jump = cmd - v0
            a_max, steps, partial = 0.0, n, 0.0
        else:
            amax = d[k, AMAX]
            dv_max = amax * dt
            gap = cmd - v0
            a_max = amax if gap > 0 else -amax
            steps = int(abs(gap) / dv_max)
            first_jump = 0.0
            if steps >= n:
                partial = 0.0
                x = ramp_position(x0, v0, a_max, n, dt)
                v1 = ramp_velocity(v0, a_max, n, dt)
            else:
                partial = (gap - a_max * steps * dt) / dt
                x = ramp_cruise_position(x0, v0, a_max, steps, n, cmd, dt)
                v1 = cmd
        if lower <= x <= upper:
            for i in range(n):
                jumps[i] = 0.0
                if i < steps:
                    accels[i] = a_max
                elif i == steps:
                    accels[i] = partial
                else:
                    accels[i] = 0.0
            jumps[0] = first_jump
            d[k, VARIATION] += abs(v1 - v0)
            d[k, POSITION] = x
            d[k, VELOCITY] = v1
            d[k, ACCELERATION] = accels[n - 1]
            return
    for i in range(n):
        jumps[i], accels[i] = advance(d, k, dt)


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
        First-order lag time constant :math:`\tau` (s), >= 0; 0 means no lag.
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
    :data:`~crane_envs.checks.SPEED_RANGE`, accelerations in
    :data:`~crane_envs.checks.ACCELERATION_RANGE` or be ``inf``, the time
    constant be finite and >= 0 s; ``unit`` is the drive's length unit
    (``"m"`` or ``"rad"``) for the messages.
    """
    (vn, v), (an, a), (tn, t), (idn, i) = max_speed, max_acceleration, time_constant, ideal
    return DriveSpec(
        real(vn, v, *SPEED_RANGE, unit=f"{unit}/s"),
        real(an, a, *ACCELERATION_RANGE, unit=f"{unit}/s^2", allow_inf=True),
        real(tn, t, 0.0, unit="s"),
        flag(idn, i),
    )


class DriveTable:
    """The drives of a model, one row of floats each (state, limits, spec).

    Parameters
    ----------
    specs : sequence of DriveSpec
        One spec per drive (row).
    lower, upper : sequence of float
        Position limits of each drive (m or rad; ``-inf``/``inf`` for none).

    Attributes
    ----------
    rows : ndarray, shape (n_drives, N_COLUMNS)
        The table; column ``POSITION`` holds the positions, and so on.
    """

    def __init__(
        self, specs: Sequence[DriveSpec], lower: Sequence[float], upper: Sequence[float]
    ) -> None:
        n = len(specs)
        if not len(lower) == len(upper) == n:
            raise ValueError("specs, lower and upper must have one entry per drive")
        self.rows = np.zeros((n, N_COLUMNS))
        self.specs = tuple(specs)
        for k, (spec, lo, hi) in enumerate(zip(specs, lower, upper, strict=True)):
            self.rows[k, LOWER] = lo
            self.rows[k, UPPER] = hi
            self.rows[k, VMAX] = spec.max_speed
            self.rows[k, AMAX] = spec.max_acceleration
            self.rows[k, TAU] = spec.time_constant
            self.rows[k, IDEAL] = 1.0 if spec.ideal else 0.0

    def __len__(self) -> int:
        """Return the number of drives."""
        return self.rows.shape[0]

    def column(self, name: int, start: int = 0, stop: int | None = None) -> FloatArray:
        """Return a view of one column (e.g. ``POSITION``) of rows ``start:stop``."""
        return self.rows[start:stop, name]

    def place(self, k: int, position: float) -> None:
        """Put drive ``k`` at rest at ``position``: a fresh drive (m or rad)."""
        lo, hi = self.rows[k, LOWER], self.rows[k, UPPER]
        if not lo <= position <= hi:
            raise ValueError(f"position {position!r} must lie within [{lo!r}, {hi!r}]")
        self.rows[k, POSITION] = float(position)
        self.rows[k, VELOCITY : VARIATION + 2] = 0.0  # velocity .. pending jump


class DriveColumns:
    """One input's drives across the cranes of a batch: views of the drive table's columns.

    Attributes
    ----------
    position, velocity, acceleration, command, velocity_variation, pending_jump : ndarray
        Views, shape (n,) (writes go to the table); m or rad, m/s or rad/s, m/s^2 or rad/s^2.
    """

    def __init__(self, table: DriveTable, start: int, n: int) -> None:
        rows = table.rows[start : start + n]
        self.position = rows[:, POSITION]
        self.velocity = rows[:, VELOCITY]
        self.acceleration = rows[:, ACCELERATION]
        self.command = rows[:, COMMAND]
        self.velocity_variation = rows[:, VARIATION]
        self.pending_jump = rows[:, PENDING_JUMP]
        self.spec = table.specs[start]


class DriveBatch:
    """The drives of ``n`` cranes of one model: one :class:`DriveTable`, input-major.

    Drive ``j`` of crane ``i`` is row ``j * n + i``; :attr:`inputs` holds each
    input's :class:`DriveColumns` (the views of its drives across the cranes).

    Parameters
    ----------
    specs : sequence of DriveSpec
        One spec per input.
    limits : sequence of (float, float)
        Each input's position limits (m or rad; ``-inf``/``inf`` for none).
    n : int
        Number of cranes.
    """

    def __init__(
        self, specs: Sequence[DriveSpec], limits: Sequence[tuple[float, float]], n: int
    ) -> None:
        self.n = int(n)
        self.table = DriveTable(
            [spec for spec in specs for _ in range(self.n)],
            [lo for lo, _ in limits for _ in range(self.n)],
            [hi for _, hi in limits for _ in range(self.n)],
        )
        self._n_inputs = len(specs)
        self.inputs = self._columns()

    def _columns(self) -> list[DriveColumns]:
        return [DriveColumns(self.table, j * self.n, self.n) for j in range(self._n_inputs)]

    def place(self, i: int, positions: Sequence[float]) -> None:
        """Put crane ``i``'s drives at rest at ``positions`` (one per input, m or rad)."""
        for j, x in enumerate(positions):
            self.table.place(j * self.n + i, x)

    def copy_crane(self, i: int, other: DriveBatch, j: int) -> None:
        """Give crane ``i``'s drives the state of crane ``j``'s of ``other``."""
        for k in range(self._n_inputs):
            self.table.rows[k * self.n + i] = other.table.rows[k * other.n + j]

    def view(self, j: int, i: int = 0) -> Drive:
        """Return input ``j``'s drive of crane ``i`` as a :class:`Drive` (a view of the table)."""
        return Drive.of(self.table, j * self.n + i)

    def set_commands(self, commands: Any) -> None:
        """Velocity commands, shape ``(n_inputs, n)``, each clipped to its drive's top speed."""
        for drive, cmd in zip(self.inputs, commands, strict=True):
            vmax = drive.spec.max_speed
            np.minimum(np.maximum(cmd, -vmax), vmax, out=drive.command)

    def still(self, speed_tolerance: float = 0.0, acceleration_tolerance: float = 0.0) -> Any:
        """Whether every drive of each crane is still, shape ``(n,)`` (bool).

        Still: no end stop pending and the velocity zero, or the speed within
        ``speed_tolerance`` of the drive's top speed and the acceleration (over
        the last substep) within ``acceleration_tolerance`` of its limit (a
        fraction each; an ideal drive has no acceleration limit); with the
        default zeros, velocity exactly zero.
        """
        still = np.empty(self.n, dtype=bool)
        still_rows(
            self.table.rows,
            self._n_inputs,
            self.n,
            float(speed_tolerance),
            float(acceleration_tolerance),
            still,
        )
        return still

    def effort(self) -> list[FloatArray]:
        """Each input's velocity variation so far (m/s or rad/s), shape ``(n,)`` each."""
        return [d.velocity_variation for d in self.inputs]

    def __getstate__(self) -> dict[str, Any]:
        """Pickle the table; the column views are rebuilt on restore."""
        state = self.__dict__.copy()
        del state["inputs"]
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restore a pickled batch of drives."""
        self.__dict__.update(state)
        self.inputs = self._columns()


def command_drives(drives: Sequence[Drive], commands: Sequence[float]) -> None:
    """Set each drive's velocity command (m/s or rad/s), clipped to its top speed.

    Parameters
    ----------
    drives : sequence of Drive
        The drives, in input order.
    commands : sequence of float
        One command per drive.

    Raises
    ------
    ValueError
        When ``commands`` does not hold one value per drive (no command is set).
    """
    if len(commands) != len(drives):
        raise ValueError(f"commands must hold {len(drives)} values, got {len(commands)}")
    for drive, cmd in zip(drives, commands):  # noqa: B905 - the lengths are equal
        drive.set_command(cmd)


def check_drive_specs(config: object, names: Sequence[str]) -> None:
    """Refuse a configuration whose fields ``names`` are not all :class:`DriveSpec`.

    Raises
    ------
    TypeError
        Naming the first field that is not a :class:`DriveSpec`.
    """
    for name in names:
        if not isinstance(getattr(config, name), DriveSpec):
            raise TypeError(f"{name} must be a DriveSpec, got {getattr(config, name)!r}")


class _Column:
    """A column of a :class:`Drive`'s row, read as a float (and, if settable, written).

    A descriptor: one per column the drive exposes (``position``, ``velocity``, ...).
    """

    def __init__(self, column: int, doc: str, *, settable: bool = False) -> None:
        self.column = column
        self.settable = settable
        self.__doc__ = doc

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    @overload
    def __get__(self, drive: None, owner: type | None = None) -> _Column: ...

    @overload
    def __get__(self, drive: Drive, owner: type | None = None) -> float: ...

    def __get__(self, drive: Drive | None, owner: type | None = None) -> float | _Column:
        if drive is None:
            return self
        return drive._rows.item(drive._k, self.column)  # a Python float

    def __set__(self, drive: Drive, value: float) -> None:
        if not self.settable:
            raise AttributeError(f"Drive.{self.name} is read-only")
        drive._rows[drive._k, self.column] = value


class Drive:
    """One drive seen as an object: a row of a :class:`DriveTable`.

    ``Drive(spec, position, lower, upper)`` builds a drive with a table of its
    own; :meth:`of` gives a view of a row of a model's table. Over each
    substep the drive's motion is a velocity jump at the start (ideal drive,
    or an end stop) followed by a constant acceleration.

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

    __slots__ = ("_k", "_rows", "spec")

    def __init__(
        self,
        spec: DriveSpec,
        position: float = 0.0,
        lower: float = -math.inf,
        upper: float = math.inf,
    ) -> None:
        table = DriveTable([spec], [float(lower)], [float(upper)])
        table.place(0, position)
        self.spec = spec
        self._rows = table.rows
        self._k = 0

    @classmethod
    def of(cls, table: DriveTable, k: int) -> Drive:
        """Return a view of drive ``k`` of ``table`` (reads and writes go to the table)."""
        drive = cls.__new__(cls)
        drive.spec = table.specs[k]
        drive._rows = table.rows
        drive._k = int(k)
        return drive

    position = _Column(POSITION, "Position (m or rad).", settable=True)
    velocity = _Column(VELOCITY, "Velocity (m/s or rad/s).", settable=True)
    acceleration = _Column(ACCELERATION, "Acceleration over the last substep (m/s^2 or rad/s^2).")
    command = _Column(COMMAND, "Velocity command (m/s or rad/s), within ``max_speed``.")
    velocity_variation = _Column(
        VARIATION, "Total velocity change so far (m/s or rad/s): the drive's effort."
    )
    pending_jump = _Column(
        PENDING_JUMP,
        "Velocity jump due at the start of the next substep (an end stop), m/s or rad/s.",
    )
    lower = _Column(LOWER, "Lower position limit (m or rad).")
    upper = _Column(UPPER, "Upper position limit (m or rad).")

    def set_command(self, velocity: float) -> None:
        """Set the velocity command (m/s or rad/s), clipped to ``max_speed``."""
        vmax = self.spec.max_speed
        v = float(velocity)
        self._rows[self._k, COMMAND] = vmax if v > vmax else (-vmax if v < -vmax else v)

    def advance(self, dt: float) -> tuple[float, float]:
        """Advance one substep of ``dt`` s; return ``(jump, acceleration)`` (:func:`advance`)."""
        jump, acc = advance(self._rows, self._k, float(dt))
        return float(jump), float(acc)

    def profile(self, n: int, dt: float) -> tuple[list[float], list[float]]:
        """Advance ``n`` substeps; return the jumps and accelerations of each (:func:`profile`)."""
        jumps = np.empty(int(n))
        accels = np.empty(int(n))
        profile(self._rows, self._k, int(n), float(dt), jumps, accels)
        return jumps.tolist(), accels.tolist()

    @property
    def is_still(self) -> bool:
        """True when the drive's velocity is zero (and no end-stop jump is pending)."""
        return self.velocity == 0.0 and self.pending_jump == 0.0

    def __copy__(self) -> Drive:
        """Return a drive with a table of its own in this drive's state."""
        rows = self._rows[self._k : self._k + 1].copy()
        drive = Drive.__new__(Drive)
        drive.spec = self.spec
        drive._rows = rows
        drive._k = 0
        return drive

    def __getstate__(self) -> dict[str, Any]:
        """Pickle this drive's row and spec (a view pickles as a drive of its own)."""
        return {"spec": self.spec, "row": self._rows[self._k].copy()}

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restore a pickled drive."""
        self.spec = state["spec"]
        self._rows = np.array(state["row"], dtype=np.float64).reshape(1, N_COLUMNS)
        self._k = 0
