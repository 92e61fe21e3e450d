"""What the crane models share: the plant's checks, a batch of cranes, the model of one.

:mod:`crane_envs.physics.planar` and :mod:`crane_envs.physics.tower` model
``n`` cranes of one configuration as a batch, a subclass of
:class:`CraneBatch` (its configuration, drives, commands, effort and the
work arrays of its compiled step), and one crane as a batch of one seen
through floats, a subclass of :class:`OneCrane`. Both configurations
extend :class:`CraneConfig`, the nominal plant every crane has.
"""

from __future__ import annotations

import operator
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar, Generic, TypeVar, overload

import numpy as np
import pymunk
from numpy.typing import NDArray

from crane_envs.checks import (
    LENGTH_RANGE,
    MASS_RANGE,
    PHYSICS_DT_RANGE,
    interval,
    real,
    set_checked,
)
from crane_envs.physics.chipmunk import RawSpace
from crane_envs.physics.drives import (
    DriveBatch,
    DriveColumns,
    DriveSpec,
    DriveTable,
    check_drive_specs,
    command_drives,
)
from crane_envs.physics.wind import CALM, WindSpec

__all__ = ["GRAVITY", "CraneBatch", "CraneConfig", "FirstCrane", "OneCrane"]

FloatArray = NDArray[np.float64]


GRAVITY = 9.81
"""Standard gravity used by every model (m/s^2)."""


@dataclass(frozen=True)
class CraneConfig:
    """What every crane configuration holds: the nominal plant, the hoist range, the substep.

    The base of :class:`~crane_envs.physics.planar.PlanarCraneConfig` and
    :class:`~crane_envs.physics.tower.TowerCraneConfig` (which document these
    fields with their own defaults).

    Parameters
    ----------
    cable_length : float
        Cable length, m, > 0.
    payload_mass : float
        Payload mass, kg, > 0.
    damping_ratio : float
        Swing damping ratio, in [0, 1).
    physics_dt : float
        Physics substep, s, > 0.
    cable_length_limits : tuple of float
        Hoist range, m.
    gravity : float
        Gravitational acceleration, m/s^2.
    wind : WindSpec
        The wind on the payload and the payload's drag
        (:mod:`crane_envs.physics.wind`); calm by default. The model applies
        drag only in a wind (``wind.calm`` False): in still air the payload
        moves without aerodynamic force.
    """

    cable_length: float = 1.0
    payload_mass: float = 1.0
    damping_ratio: float = 0.0
    physics_dt: float = 0.002
    cable_length_limits: tuple[float, float] = (0.3, 3.0)
    gravity: float = GRAVITY
    wind: WindSpec = CALM

    DRIVES: ClassVar[tuple[str, ...]] = ()
    """The fields that hold a :class:`~crane_envs.physics.drives.DriveSpec` (the subclass's)."""

    def __post_init__(self) -> None:
        """Check the fields (errors name them) and store them as floats.

        Lengths lie in :data:`~crane_envs.checks.LENGTH_RANGE`, the mass in
        :data:`~crane_envs.checks.MASS_RANGE`, ``damping_ratio`` in [0, 1),
        ``physics_dt`` in :data:`~crane_envs.checks.PHYSICS_DT_RANGE`,
        ``gravity`` in (0, 1000] m/s^2; then the subclass's own fields
        (``_checked_fields``), and the :attr:`DRIVES` are drive specs.
        """
        limits = self.cable_length_limits
        set_checked(
            self,
            {
                "cable_length": real("cable_length", self.cable_length, *LENGTH_RANGE, unit="m"),
                "payload_mass": real("payload_mass", self.payload_mass, *MASS_RANGE, unit="kg"),
                "damping_ratio": real(
                    "damping_ratio", self.damping_ratio, 0.0, 1.0, high_open=True
                ),
                "physics_dt": real("physics_dt", self.physics_dt, *PHYSICS_DT_RANGE, unit="s"),
                "gravity": real("gravity", self.gravity, 0.0, 1e3, low_open=True, unit="m/s^2"),
                "cable_length_limits": interval(
                    "cable_length_limits", limits, *LENGTH_RANGE, strict=True, unit="m"
                ),
            },
        )
        if not isinstance(self.wind, WindSpec):
            raise ValueError(f"wind must be a WindSpec, got {self.wind!r}")
        set_checked(self, self._checked_fields())
        check_drive_specs(self, self.DRIVES)

    def _checked_fields(self) -> dict[str, object]:
        """Check the subclass's own fields (the plant's are checked); return their values."""
        return {}


C = TypeVar("C", bound=CraneConfig)


class CraneBatch(Generic[C]):
    """What every crane model's batch shares: its drives, commands, effort and work arrays.

    Subclasses call ``CraneBatch.__init__``, set ``input_names``, their
    drives (:meth:`_set_drives`) and ``space`` and then :meth:`_place_all`;
    they implement ``_place`` (:meth:`place` but the observation),
    ``_observe`` and ``_step`` (the call of their compiled kernel).

    Parameters
    ----------
    config : CraneConfig
        Physical configuration, shared by the cranes.
    n : int
        Number of cranes, >= 1.
    """

    drive_batch: DriveBatch
    input_names: tuple[str, ...]
    space: RawSpace
    SCRATCH_ROWS: ClassVar[int]
    """Rows of the work array of the model's kernel (each of shape ``(n, n_substeps)``)."""
    WIND_AXES: ClassVar[int]
    """Components of the wind velocity: 1 along the planar crane's rail, 2 for the tower."""

    def __init__(self, config: C, n: int) -> None:
        self.config = config
        self.n = int(n)
        if self.n < 1:
            raise ValueError(f"n must be >= 1, got {n!r}")
        self.dt = config.physics_dt
        self.damping_ratio = np.full(self.n, float(config.damping_ratio))
        """Each crane's damping ratio of the swing (1).

        The configuration's, unless :meth:`load` copied a crane of another
        configuration (a domain-randomized plant).
        """
        self.payload_mass = np.full(self.n, float(config.payload_mass))
        """Each crane's payload mass (kg), as :attr:`damping_ratio`."""
        wind = config.wind
        self.drag_per_mass = np.full(
            self.n, 0.0 if wind.calm else wind.drag_factor / config.payload_mass
        )
        """Each crane's drag factor per unit payload mass :math:`\\tfrac12\\rho C_d A/m` (1/m).

        Zero in calm air: the kernels then apply no drag at all.
        """
        self.wind_samples = np.zeros((self.n, 2, self.WIND_AXES))
        """Each crane's wind velocity samples (m/s), shape ``(n, m, WIND_AXES)``: sample ``k``
        at ``k`` control steps into the episode, linearly interpolated within a step and
        held after the last (:meth:`set_wind`)."""
        self.wind_index = np.zeros(self.n, dtype=np.int64)
        """Each crane's control steps since its wind samples were set (its sample index)."""
        self._still_air = True  # no crane has been given a non-zero wind sample yet

    @property
    def windy(self) -> bool:
        """Whether any crane has a wind (a nonzero drag factor)."""
        return bool(np.any(self.drag_per_mass))

    def set_wind(self, i: int, samples: Any, drag_per_mass: float | None = None) -> None:
        """Give crane ``i`` its episode's wind velocity samples, one per control step (m/s).

        Parameters
        ----------
        i : int
            The crane.
        samples : array_like, shape (m,) or (m, WIND_AXES)
            Wind velocity at ``0, control_dt, 2 control_dt, ...`` (m/s; the
            planar crane's along its rail, the tower's x and y), m >= 2, finite.
        drag_per_mass : float, optional
            Its drag factor per unit payload mass (1/m), in [0, 1e6]; default
            the configuration's.

        Raises
        ------
        ValueError
            If the samples are not finite or of the wrong shape (nothing changes).
        """
        w = np.asarray(samples, dtype=float)
        axes = self.WIND_AXES
        if w.ndim == 1 and axes == 1:
            w = w[:, None]
        if w.ndim != 2 or w.shape[1] != axes or w.shape[0] < 2:
            raise ValueError(
                f"wind samples must have shape (m, {axes}) with m >= 2, got {np.shape(samples)}"
            )
        if not np.all(np.isfinite(w)):
            raise ValueError("wind samples must be finite (a NaN wind never reaches the physics)")
        k = (
            self.drag_per_mass[i]
            if drag_per_mass is None
            else real("drag_per_mass", drag_per_mass, 0.0, 1e6, unit="1/m")
        )
        m = w.shape[0]
        held = self.wind_samples
        if m > held.shape[1]:  # grow, holding every crane's last sample
            grown = np.empty((self.n, m, axes))
            grown[:, : held.shape[1]] = held
            grown[:, held.shape[1] :] = held[:, -1:]
            self.wind_samples = held = grown
        held[i, :m] = w
        held[i, m:] = w[-1]
        self.wind_index[i] = 0
        self.drag_per_mass[i] = k
        if self._still_air and np.any(w):
            self._still_air = False

    def wind_velocity(self) -> FloatArray:
        """Each crane's wind velocity now (m/s), shape ``(n, WIND_AXES)``."""
        if getattr(self, "_still_air", False):
            return np.zeros((self.n, self.WIND_AXES))
        last = self.wind_samples.shape[1] - 1
        return self.wind_samples[np.arange(self.n), np.minimum(self.wind_index, last)]

    def _load_plant(self, i: int, other: CraneBatch[Any], j: int, payload: int) -> None:
        """Give crane ``i`` the damping ratio and payload mass of crane ``j`` of ``other``.

        ``payload`` is crane ``i``'s payload body in :attr:`space`; its mass
        (and moment, of a 5 cm ball as every model's) are set to the other's.
        """
        self.damping_ratio[i] = other.damping_ratio[j]
        mass = float(other.payload_mass[j])
        if mass != self.payload_mass[i]:
            self.space.set_mass(payload, mass, pymunk.moment_for_circle(mass, 0.0, 0.05))
            self.payload_mass[i] = mass

    def _load_wind(self, i: int, other: CraneBatch[Any], j: int) -> None:
        """Give crane ``i`` the wind, drag and sample index of crane ``j`` of ``other``."""
        self.set_wind(i, other.wind_samples[j], float(other.drag_per_mass[j]))
        self.wind_index[i] = other.wind_index[j]

    def _set_drives(
        self, specs: Mapping[str, DriveSpec], limits: Mapping[str, tuple[float, float]]
    ) -> None:
        """Build every crane's drives: the spec and position limits (m or rad) of each input."""
        names = self.input_names
        self.drive_batch = DriveBatch([specs[m] for m in names], [limits[m] for m in names], self.n)

    def _place_all(self) -> None:
        """Put every crane at its default start, at rest, and compute what the envs observe."""
        for i in range(self.n):
            self._place(i, None, None)
        self._observe(np.arange(self.n))

    def place(self, i: int, start: Any = None, swing: Sequence[float] | None = None) -> None:
        """Give crane ``i`` a fresh episode's state: its drives at rest, its swing ``swing``.

        Parameters
        ----------
        i : int
            The crane.
        start : object, optional
            Where it starts (the planar crane's suspension point x, m; the
            tower's base position, m); None for the origin.
        swing : sequence of float, optional
            Its initial swing (the model's own coordinates); None at rest.
        """
        self._place(i, start, swing)
        self._observe(np.array([i]))

    def _place(self, i: int, start: Any, swing: Sequence[float] | None) -> None:
        raise NotImplementedError  # pragma: no cover - abstract

    def step(self, n_substeps: int) -> None:
        """Advance every crane ``n_substeps`` substeps of ``physics_dt`` with the commands held.

        One call of the model's compiled kernel (``_step``) with a work array
        of :attr:`SCRATCH_ROWS` rows.
        """
        self._step(n_substeps, self._work(self.SCRATCH_ROWS, n_substeps))
        self.space.mark_stepped(self.dt)

    def _step(self, n_substeps: int, scratch: FloatArray) -> None:
        raise NotImplementedError  # pragma: no cover - abstract

    def _observe(self, cranes: NDArray[np.int64]) -> None:
        """Compute the figures the envs observe of ``cranes`` (after a step or a placement)."""
        raise NotImplementedError  # pragma: no cover - abstract

    @property
    def drives(self) -> list[DriveColumns]:
        """Each input's drives across the cranes (views of :attr:`drive_batch`'s table)."""
        return self.drive_batch.inputs

    @property
    def drive_table(self) -> DriveTable:
        """The drives' table (input-major: drive ``j`` of crane ``i`` is row ``j * n + i``)."""
        return self.drive_batch.table

    def drives_still(
        self, speed_tolerance: float = 0.0, acceleration_tolerance: float = 0.0
    ) -> NDArray[np.bool_]:
        """Whether every drive of each crane is still (:meth:`DriveBatch.still`'s tolerances)."""
        return self.drive_batch.still(speed_tolerance, acceleration_tolerance)

    def effort(self) -> list[FloatArray]:
        """Each drive's velocity variation so far (m/s or rad/s), in input order."""
        return self.drive_batch.effort()

    def set_commands(self, commands: Any) -> None:
        """Velocity commands, shape ``(n_inputs, n)``, each clipped to its drive's top speed."""
        self.drive_batch.set_commands(commands)

    def _work(self, rows: int, n_substeps: int) -> FloatArray:
        """Return a work array of shape ``(rows, n, n_substeps)`` for a step's kernel (kept)."""
        cache: dict[tuple[int, int], FloatArray] = self.__dict__.setdefault("_work_arrays", {})
        key = (rows, n_substeps)
        if key not in cache:
            cache[key] = np.zeros((rows, self.n, n_substeps))
        return cache[key]


class OneCrane(Generic[C]):
    """A crane model of one crane: a batch of one (:attr:`batch`), seen through floats.

    Subclasses set :attr:`batch_class`; ``drives`` maps each input to its
    :class:`~crane_envs.physics.drives.Drive` (a view of the batch's table).

    Parameters
    ----------
    config : CraneConfig
        Physical configuration.
    start : object, optional
        Where the crane starts (the batch's ``place``: the suspension point's
        x of the planar crane, m; the tower's base position, m); None for the
        origin.
    swing : sequence of float, optional
        The initial swing (the batch's ``place``); default at rest.

    Notes
    -----
    Build a new model for every episode: its Chipmunk space is new.
    """

    batch_class: ClassVar[type[CraneBatch[Any]]]
    batch: Any

    def __init__(self, config: C, start: Any = None, swing: Sequence[float] | None = None) -> None:
        self.config = config
        self.batch = self.batch_class(config, 1)
        self.batch.place(0, start, swing)
        self.dt = config.physics_dt
        self.time = 0.0
        self.input_names: tuple[str, ...] = self.batch.input_names
        self._bind_drives()

    def _bind_drives(self) -> None:
        drives = self.batch.drive_batch
        self.drives = {name: drives.view(j) for j, name in enumerate(self.input_names)}
        self._drive_list = [self.drives[m] for m in self.input_names]

    def set_commands(self, commands: Sequence[float]) -> None:
        """Velocity commands in ``input_names`` order (m/s or rad/s), clipped to speed."""
        command_drives(self._drive_list, commands)

    def step(self, n_substeps: int) -> None:
        """Advance ``n_substeps`` physics substeps of ``physics_dt`` with the commands held."""
        self.batch.step(n_substeps)
        self.time += n_substeps * self.dt

    def __getstate__(self) -> dict[str, Any]:
        """Pickle the model; its drive views are rebuilt on restore."""
        state = self.__dict__.copy()
        del state["drives"], state["_drive_list"]
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        """Restore a pickled model."""
        self.__dict__.update(state)
        self._bind_drives()


class FirstCrane:
    """Crane 0's entry of an array attribute of a model's batch, read as a float.

    A descriptor of :class:`OneCrane` subclasses, one per figure the batch
    holds per crane: ``cable_length = FirstCrane("cable_length", "Cable length (m).")``.
    """

    def __init__(self, attribute: str, doc: str) -> None:
        self.attribute = attribute
        self._array = operator.attrgetter(f"batch.{attribute}")
        self.__doc__ = doc

    @overload
    def __get__(self, crane: None, owner: type | None = None) -> FirstCrane: ...

    @overload
    def __get__(self, crane: OneCrane[Any], owner: type | None = None) -> float: ...

    def __get__(self, crane: OneCrane[Any] | None, owner: type | None = None) -> float | FirstCrane:
        """Return crane 0's figure (the descriptor itself when read from the class)."""
        if crane is None:
            return self
        return self._array(crane).item(0)  # a Python float
