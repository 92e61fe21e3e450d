"""Shared base of the crane environments: shared arguments, template step, raw reference.

Every env family takes its own keyword arguments and, stated once here, the
shared ones (:class:`EnvArgs`; :class:`DrivenEnvArgs` for an env of drives),
which :class:`CraneEnv` checks over the family's defaults (``DEFAULTS``,
whose keys are the shared keywords the family accepts: any other raises
``TypeError``). ``step`` = check and clip the action -> velocity commands
(policy-driven inputs from the action, the others from the raw operator
reference) -> physics substeps -> observation -> named reward terms ->
termination and truncation -> info. Each crane family says only what
differs.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable, Mapping, Sequence
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, TypedDict

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from crane_envs.checks import (
    MAX_CONTROL_DT,
    MAX_SUBSTEPS,
    MAX_WEIGHT,
    PHYSICS_DT_RANGE,
    real,
)
from crane_envs.metrics import (
    MOVE_ACCELERATION_TOLERANCE,
    MOVE_POSITION_TOLERANCE,
    MOVE_SPEED_TOLERANCE,
    EpisodeRecorder,
)
from crane_envs.modal import ModalModel
from crane_envs.physics.drives import Drive, DriveSpec, drive_spec
from crane_envs.physics.wind import AIR_DENSITY, LABORATORY, WindSpec, wind_series

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = [
    "DRIVE_DEFAULTS",
    "WIND_DEFAULTS",
    "CraneEnv",
    "DrivenEnvArgs",
    "EnvArgs",
    "OutdoorEnvArgs",
    "PulseReference",
    "RawReference",
    "within",
]

_FLOAT32_MAX = float(np.finfo(np.float32).max)
"""Largest finite float32; a larger observation value would be cast to inf."""


class EnvArgs(TypedDict, total=False):
    """The keyword arguments every crane env takes, checked by :class:`CraneEnv`.

    Each env's card documents them (Arguments) with that env's defaults, its
    class's :attr:`CraneEnv.DEFAULTS`.
    """

    physics_dt: float
    """Physics substep (s), in :data:`~crane_envs.checks.PHYSICS_DT_RANGE`."""
    control_dt: float
    """Control step (s): the action is held over it; a whole multiple of ``physics_dt``."""
    episode_duration: float
    """Time limit of an episode (s), > 0."""
    settle_tolerance: float
    """Swing amplitude under which the payload counts as settled (rad; m for a spring model)."""
    reward_weights: Mapping[str, float] | None
    """Weights of the named reward terms, each in [0, 1e6]; None for the defaults."""
    render_mode: str | None
    """One of the env's ``metadata["render_modes"]``, or None."""


class DrivenEnvArgs(EnvArgs, total=False):
    """:class:`EnvArgs` and the arguments every drive of an env takes (:meth:`CraneEnv._drive`)."""

    drive_time_constant: float
    """First-order lag of the drives (s), >= 0, finite."""
    ideal_drive: bool
    """Whether the drives' velocities follow their commands at once."""


DRIVE_DEFAULTS: DrivenEnvArgs = {"drive_time_constant": 0.0, "ideal_drive": False}
"""Defaults of the drive arguments of :class:`DrivenEnvArgs` (every env with drives)."""


class OutdoorEnvArgs(DrivenEnvArgs, total=False):
    """:class:`DrivenEnvArgs` and the wind on the payload (:mod:`crane_envs.physics.wind`).

    Each new episode draws its turbulence from the env's random generator
    (after everything else the episode draws); a calm env draws nothing.
    """

    wind_speed: float
    """Mean wind speed (m/s), in [0, 60]; 0 is calm air (no drag at all)."""
    wind_direction: float
    """Direction the wind blows toward (rad from +x; the planar crane takes its x part)."""
    turbulence: str
    """``"none"``, ``"kaimal"`` or ``"dryden"``: the turbulence spectrum."""
    turbulence_intensity: float
    """Standard deviation of the turbulence over the mean speed, in [0, 1]."""
    turbulence_length_scale: float
    """Integral length scale of the turbulence (m), in (0, 1000]."""
    payload_area: float
    """The payload's frontal area (m^2), in [0, 100]."""
    drag_coefficient: float
    """The payload's drag coefficient, in [0, 5]."""
    air_density: float
    """kg/m^3, in (0, 2]."""


WIND_DEFAULTS: OutdoorEnvArgs = {
    "wind_speed": 0.0,
    "wind_direction": 0.0,
    "turbulence": "none",
    "turbulence_intensity": 0.0,
    "turbulence_length_scale": 10.0,
    "payload_area": LABORATORY.payload_area,
    "drag_coefficient": LABORATORY.drag_coefficient,
    "air_density": AIR_DENSITY,
}
"""Defaults of the wind arguments of :class:`OutdoorEnvArgs`: calm, a laboratory payload."""


class RawReference(Protocol):
    """What the base env reads from an input's raw reference.

    :class:`PulseReference` (a velocity pulse) is one; the two-mass
    benchmark's bang-coast-bang force profile is another.
    """

    duration: float
    """Time at which the reference has ended (s)."""

    def mean_velocity(self, t0: float, t1: float) -> float:
        """Mean of the commanded quantity over ``[t0, t1]`` (a velocity, or a force, N)."""
        ...


class PulseReference:
    """The operator's raw velocity command for one actuator: a rectangular pulse.

    The velocity is ``±speed`` from 0 to ``duration`` and 0 after, with the
    duration a whole number of control steps and the speed at most
    ``max_speed``: ``duration = ceil(|distance| / (max_speed * control_dt))
    * control_dt`` and ``speed = |distance| / duration``. A command held
    over each control step then reproduces it exactly, and an ideal or
    symmetric acceleration-limited drive covers exactly ``distance``.

    Parameters
    ----------
    distance : float
        Move distance (m or rad); 0 for an actuator that holds still.
    max_speed : float
        Top speed of the drive (m/s or rad/s), > 0.
    control_dt : float
        Control step (s), > 0.
    """

    __slots__ = ("distance", "duration", "velocity")

    def __init__(self, distance: float, max_speed: float, control_dt: float) -> None:
        self.distance = float(distance)
        steps = math.ceil(abs(self.distance) / (max_speed * control_dt) - 1e-9)
        self.duration = steps * control_dt
        self.velocity = self.distance / self.duration if steps else 0.0

    def mean_velocity(self, t0: float, t1: float) -> float:
        """Mean of the pulse over ``[t0, t1]`` (what a held command must be to match it)."""
        overlap = min(t1, self.duration) - max(t0, 0.0)
        return self.velocity * overlap / (t1 - t0) if overlap > 0.0 else 0.0


def real_array(value: Any, shape: tuple[int, ...], expected: str) -> np.ndarray:
    """Return ``value`` as a float64 array of ``shape``, or raise ``ValueError``.

    Accepts arrays, lists and tuples of real numbers (floats and integers,
    not booleans, strings, complex numbers or dates); the error message is
    ``expected`` followed by what was given. The actions of the single and
    the vector envs.
    """
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{expected}, got {value!r}") from exc
    if arr.shape != shape:
        raise ValueError(f"{expected}, got shape {arr.shape}: {value!r}")
    kind = arr.dtype.kind
    if kind in "fiu":
        return arr.astype(np.float64)
    if kind == "O" and all(
        isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_)) for v in arr.flat
    ):
        try:
            return arr.astype(np.float64)
        except (TypeError, ValueError, OverflowError) as exc:
            raise ValueError(f"{expected}, got {value!r}") from exc
    raise ValueError(f"{expected}, got dtype {arr.dtype}: {value!r}")


def within(limits: tuple[float, float], *values: float) -> bool:
    """Whether every one of ``values`` lies within ``limits = (low, high)`` (NaN does not).

    The position limits of the families' endings (rail, workspace, track; m).
    """
    lo, hi = limits
    for v in values:
        if not lo <= v <= hi:
            return False
    return True


def reward_terms(
    amplitude: Any, error: Any, effort: Any, neg_weights: tuple[Any, Any, Any], scale: Any, dt: Any
) -> tuple[Any, Any, Any]:
    """Return the reward's swing, position and effort terms (the env cards' Rewards).

    ``amplitude``: swing amplitude (rad), ``error``: position error (m),
    ``effort``: squared action change; ``neg_weights``: the negated weights of
    swing, position and effort; ``scale``: rad to the swing term's unit (deg);
    ``dt``: control step (s). Floats for the single env, arrays over the cranes
    (and 0-d array constants) for the vector env: one formula, the same
    result bit for bit.
    """
    neg_swing, neg_position, neg_effort = neg_weights
    amp_deg = amplitude * scale
    return neg_swing * amp_deg * amp_deg * dt, neg_position * error * dt, neg_effort * effort


class CraneEnv(gym.Env):
    """Base class: shared arguments, template ``step``, action checks, raw reference and metrics.

    A family's ``__init__`` takes its own arguments and, as ``**settings``,
    the shared ones (:class:`EnvArgs`; :class:`DrivenEnvArgs` for an env of
    drives), which ``CraneEnv.__init__`` checks over the family's
    :attr:`DEFAULTS`; it then builds its model's configuration (drives from
    :meth:`_drive`) and calls :meth:`_set_inputs`. It implements the hooks
    ``_build``, ``_state_values``, ``_swing``, ``_termination_reason``,
    ``_position_error``, ``_scene`` and ``modal_model``; optionally
    ``_after_physics``, ``_drives`` (default ``model._drive_list``),
    ``_drives_still``, ``_drive_effort``, ``_step_info`` and
    ``_mode_swings``. ``self.model`` is the family's model (None before the
    first reset): ``set_commands``, ``step`` and, for the trace drawn with a
    render mode, ``payload_position``.
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}  # noqa: RUF012

    DEFAULTS: ClassVar[DrivenEnvArgs] = {
        "physics_dt": 0.002,
        "control_dt": 0.02,
        "episode_duration": 20.0,
        "settle_tolerance": math.radians(0.5),
        "reward_weights": None,
        "render_mode": None,
        **DRIVE_DEFAULTS,
    }
    """The shared arguments a family takes, with its defaults (here the planar crane's).

    Its keys are the keywords ``**settings`` accepts: :class:`DrivenEnvArgs`'
    for an env of drives, :class:`EnvArgs`' for one without.
    """
    DEFAULT_REWARD_WEIGHTS: ClassVar[dict[str, float]] = {
        "swing": 1.0,
        "position": 1.0,
        "effort": 0.1,
    }
    RESET_OPTIONS: ClassVar[frozenset[str]] = frozenset()
    """Keys ``reset(options=...)`` accepts; any other raises ``ValueError``."""
    SWING_REWARD_SCALE: ClassVar[float] = 180.0 / math.pi
    """Factor turning the swing amplitude into the unit the swing reward squares.

    Degrees per radian for the cranes; an env whose swing is a length (m)
    sets its own (the benchmark models: 1000, millimetres).
    """

    def __init__(self, **settings: Unpack[OutdoorEnvArgs]) -> None:
        """Check and keep the shared arguments: ``settings`` over the family's :attr:`DEFAULTS`.

        Raises
        ------
        TypeError
            Naming a keyword that is not one of :attr:`DEFAULTS` (an unknown
            argument of the env: its own are taken before).
        ValueError
            Naming the argument whose value is invalid.
        """
        unknown = [k for k in settings if k not in self.DEFAULTS]
        if unknown:
            raise TypeError(
                f"{type(self).__name__}() got an unexpected keyword argument {unknown[0]!r}"
            )
        args = self.DEFAULTS | settings
        super().__init__()
        self.physics_dt = real("physics_dt", args["physics_dt"], *PHYSICS_DT_RANGE, unit="s")
        self.control_dt = real(
            "control_dt", args["control_dt"], 0.0, MAX_CONTROL_DT, low_open=True, unit="s"
        )
        self.episode_duration = real(
            "episode_duration", args["episode_duration"], 0.0, low_open=True, unit="s"
        )
        self.settle_tolerance = real(
            "settle_tolerance", args["settle_tolerance"], 0.0, low_open=True
        )
        n_sub = self.control_dt / self.physics_dt
        if abs(n_sub - round(n_sub)) > 1e-9 or round(n_sub) < 1:
            raise ValueError(
                f"control_dt ({self.control_dt!r} s) must be a whole multiple of physics_dt "
                f"({self.physics_dt!r} s)"
            )
        if round(n_sub) > MAX_SUBSTEPS:
            raise ValueError(
                f"control_dt ({self.control_dt!r} s) must be at most {MAX_SUBSTEPS} physics_dt "
                f"({self.physics_dt!r} s) long"
            )
        self.n_substeps = round(n_sub)
        rate = 1.0 / self.control_dt
        self.metadata = {
            **type(self).metadata,
            "render_fps": round(rate) if abs(rate - round(rate)) <= 1e-9 * rate else rate,
        }
        """The class's metadata with ``render_fps`` the control rate, ``1 / control_dt`` (an int
        when it is a whole number): a recorded video plays in simulated time."""
        modes = self.metadata["render_modes"]
        render_mode = args["render_mode"]
        if render_mode is not None and not (isinstance(render_mode, str) and render_mode in modes):
            raise ValueError(f"render_mode must be one of {modes} or None, got {render_mode!r}")
        self.render_mode = render_mode
        weights = dict(self.DEFAULT_REWARD_WEIGHTS)
        reward_weights = args["reward_weights"]
        if reward_weights is not None:
            if not isinstance(reward_weights, Mapping):
                raise ValueError(
                    f"reward_weights must be a mapping of term names to weights, "
                    f"got {reward_weights!r}"
                )
            bad = [k for k in reward_weights if k not in weights]
            if bad:
                raise ValueError(
                    f"reward_weights has unknown terms {bad!r}; known: {sorted(weights)}"
                )
            for k, v in reward_weights.items():
                weights[k] = real(f"reward_weights[{k!r}]", v, 0.0, MAX_WEIGHT)
        self.reward_weights = weights
        self._weights = (weights["swing"], weights["position"], weights["effort"])
        self._neg_weights = (-weights["swing"], -weights["position"], -weights["effort"])
        self._renderer: Any = None
        self.render_label: str | None = None
        """Name drawn on the rendered frames (the active policy's, e.g. ``"ZVD"``); None for none.

        Set it on the unwrapped env: ``env.unwrapped.render_label = "ZVD"``.
        """
        self._references: list[RawReference] = []
        self._targets: list[float] = []
        self.move_options: dict[str, float] = {}
        """The ``reset`` options that give the current episode's move again (set at reset).

        ``env.reset(options=env.unwrapped.move_options)`` repeats the move (on
        whatever plant and initial swing the env draws; the crane envs set
        it, the spring models leave it empty); the residual training
        gives every crane of a vector env the same move this way.
        """
        self._time = 0.0
        self._steps = 0
        self._ref_time = -1.0
        self._ref_now: list[float] = []
        self.mode_names: tuple[str, ...] = ()
        """Modes whose swing is recorded per episode (set by the subclass)."""
        self._recorder = EpisodeRecorder(self.settle_tolerance)
        self._trace: list[tuple[float, float]] = []
        self._drive_arguments = (
            args.get("drive_time_constant", 0.0),
            args.get("ideal_drive", False),
        )
        self.wind: WindSpec | None = None
        """The wind on the payload (:class:`OutdoorEnvArgs`), None for an env without wind."""
        if "wind_speed" in self.DEFAULTS:
            w: Any = args
            self.wind = WindSpec(
                mean_speed=w["wind_speed"],
                direction=w["wind_direction"],
                turbulence=w["turbulence"],
                intensity=w["turbulence_intensity"],
                length_scale=w["turbulence_length_scale"],
                payload_area=w["payload_area"],
                drag_coefficient=w["drag_coefficient"],
                air_density=w["air_density"],
            )
        self._wind_now: list[Any] = []

    def _drive(
        self,
        prefix: str,
        max_speed: Any,
        max_acceleration: Any,
        unit: str = "m",
        *,
        lag: bool = True,
    ) -> DriveSpec:
        """Return the drive that the env arguments ``{prefix}max_speed`` and ``...`` describe.

        With the shared ``drive_time_constant`` and ``ideal_drive``
        (:class:`DrivenEnvArgs`), checked under the env's argument names.

        Parameters
        ----------
        prefix : str
            The drive's argument prefix (``""``, ``"hoist_"``, ``"slew_"``, ...).
        max_speed : float
            Its top speed (m/s or rad/s), the argument ``{prefix}max_speed``.
        max_acceleration : float
            Its acceleration limit (m/s^2 or rad/s^2, or inf), ``{prefix}max_acceleration``.
        unit : str
            The drive's length unit, ``"m"`` or ``"rad"`` (for the messages).
        lag : bool
            Whether ``drive_time_constant`` applies (False: no lag).

        Raises
        ------
        ValueError
            Naming the env argument that is out of range (:func:`drive_spec`).
        """
        time_constant, ideal = self._drive_arguments
        return drive_spec(
            (f"{prefix}max_speed", max_speed),
            (f"{prefix}max_acceleration", max_acceleration),
            ("drive_time_constant", time_constant if lag else 0.0),
            ("ideal_drive", ideal),
            unit,
        )

    def _set_inputs(
        self,
        input_names: Sequence[str],
        actuated: Sequence[str],
        drive_specs: Mapping[str, DriveSpec],
        state_names: Sequence[str],
    ) -> None:
        """Set the inputs, those the policy drives, their drives and the observation's entries.

        Parameters
        ----------
        input_names : sequence of str
            Every input, in the model's order.
        actuated : sequence of str
            The argument ``actuated``: distinct names among ``input_names``.
        drive_specs : mapping of str to DriveSpec
            The drive of each input.
        state_names : sequence of str
            Names of the entries of ``_state_values``; the observation goes on
            with ``time``, ``reference_time_left`` and each actuated input's
            ``previous_action``.

        Raises
        ------
        ValueError
            Naming ``actuated`` when it is not such a choice of inputs.
        """
        self.input_names = tuple(input_names)
        if isinstance(actuated, str):
            actuated = (actuated,)
        choice = (
            f"actuated must be a non-empty list of distinct inputs from {list(self.input_names)}"
        )
        if isinstance(actuated, Mapping) or not isinstance(actuated, Iterable):
            raise ValueError(f"{choice}, got {actuated!r}")
        act = tuple(actuated)
        unknown = [a for a in act if not (isinstance(a, str) and a in self.input_names)]
        if not act or unknown or len(set(act)) != len(act):
            raise ValueError(f"{choice}, got {list(act)}")
        self.actuated = act
        self._act_index = [self.input_names.index(a) for a in act]
        self.drive_specs: dict[str, DriveSpec] = {n: drive_specs[n] for n in self.input_names}
        """The drive of each input (speed and acceleration limits, lag, ideal)."""
        self._max_speed = [float(drive_specs[n].max_speed) for n in self.input_names]
        specs = [drive_specs[n] for n in self.input_names]
        self._still_tolerances = (
            [MOVE_SPEED_TOLERANCE * d.max_speed for d in specs],
            [
                math.inf if d.ideal else MOVE_ACCELERATION_TOLERANCE * d.max_acceleration
                for d in specs
            ],
        )
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(act),), dtype=np.float32)
        self._action_shape = (len(act),)
        self._last_action = [0.0] * len(act)
        self.observation_names: tuple[str, ...] = (
            *state_names,
            "time",
            "reference_time_left",
            *(f"{a}.previous_action" for a in act),
        )
        """Name of each observation entry (``input.error``, ``input.reference``, ``time``, ...)."""
        self.observation_space = spaces.Box(
            -np.inf, np.inf, shape=(len(self.observation_names),), dtype=np.float32
        )

    # ---------------------------------------------------------------- hooks
    def _build(self, options: Mapping[str, Any]) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def _simulate(self, commands: list[float]) -> None:
        """Hold ``commands`` over ``n_substeps`` substeps of the model; then ``_after_physics``."""
        model = self.model  # type: ignore[attr-defined]
        model.set_commands(commands)
        model.step(self.n_substeps)
        self._after_physics()

    def _after_physics(self) -> None:
        """Refresh what the other hooks read of the model after a physics step (default: none)."""

    def _state_values(self) -> list[float]:  # pragma: no cover - abstract
        """Return the family's observation entries (``state_names`` of :meth:`_set_inputs`)."""
        raise NotImplementedError

    def _observation(self) -> np.ndarray:
        """Return the observation as float32; raise if it holds a non-finite value.

        The family's ``_state_values``, then the time, the time left in the
        raw reference and the previous action (the names of
        :meth:`_set_inputs`). A finite value too large for float32 would become
        inf in the cast, so the values are checked against float32's range:
        their Euclidean norm (``math.hypot``, NaN or inf if any value is, and
        never overflowing) bounds every one of them; only when it reaches
        float32's largest value are the cast values checked one by one.
        """
        values = self._state_values()
        t0 = self._time
        values += (t0, max(self._reference_duration - t0, 0.0))
        values += self._last_action
        if self.render_mode is not None:
            self._record_trace()
        obs = np.array(values, dtype=np.float32)
        if not math.hypot(*values) < _FLOAT32_MAX and not np.isfinite(obs).all():
            raise RuntimeError(  # pragma: no cover - guarded by the physics tests
                f"non-finite observation {values}; the simulation diverged (please report this)"
            )
        return obs

    def _swing(self) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    def _termination_reason(self) -> str | None:  # pragma: no cover - abstract
        raise NotImplementedError

    def _position_error(self) -> float:  # pragma: no cover - abstract
        raise NotImplementedError

    def _drives(self) -> Sequence[Drive]:
        """Return the current model's drives in ``input_names`` order (``model._drive_list``)."""
        return self.model._drive_list  # type: ignore[attr-defined]

    def _drives_still(self) -> bool:
        """Whether every drive is still within the move's tolerances (:mod:`crane_envs.metrics`)."""
        for d, v_tol, a_tol in zip(self._drives(), *self._still_tolerances, strict=True):
            v = d.velocity
            if v != 0.0 and (abs(v) > v_tol or abs(d.acceleration) > a_tol):
                return False
            if d.pending_jump != 0.0:
                return False
        return True

    def _set_wind(self) -> None:
        """Draw the episode's wind (after ``_build``) and give it to the model."""
        spec = self.wind
        if spec is None:
            return
        model: Any = self.model  # type: ignore[attr-defined]
        batch = model.batch
        if spec.calm:
            self._wind_now = [0.0] if batch.WIND_AXES == 1 else [np.zeros(2)]
            return
        speed = wind_series(spec, self.episode_duration, self.control_dt, self.np_random)
        c, s_ = math.cos(spec.direction), math.sin(spec.direction)
        if batch.WIND_AXES == 1:
            samples = speed * c
            self._wind_now = samples.tolist()
        else:
            samples = np.stack([speed * c, speed * s_], axis=1)
            self._wind_now = list(samples)
        batch.set_wind(0, samples)

    @property
    def wind_series(self) -> np.ndarray:
        """The episode's wind velocity samples (m/s), one per control step from 0.

        Shape ``(m,)`` along the planar crane's rail, ``(m, 2)`` (x, y) for the
        tower; linearly interpolated within a control step, the last held
        after the end. Zeros in calm air.
        """
        model: Any = self.model  # type: ignore[attr-defined]
        if model is None:
            raise RuntimeError("call reset() before reading wind_series")
        samples = model.batch.wind_samples[0]
        return samples[:, 0].copy() if samples.shape[1] == 1 else samples.copy()

    def _drive_effort(self) -> float:
        """Total velocity change of every drive so far (m/s, rad/s)."""
        return sum(d.velocity_variation for d in self._drives())

    def _record_trace(self) -> None:
        """Keep the payload's last 250 positions for rendering (called with a render mode)."""
        self._trace.append(self.model.payload_position())  # type: ignore[attr-defined]
        if len(self._trace) > 250:
            del self._trace[0]

    def _step_info(self, info: dict[str, Any]) -> None:
        """Add family-specific entries to a step's info (default: none)."""

    def _mode_swings(self) -> tuple[float, ...]:
        """Swing amplitude of each of ``mode_names`` now (rad); default none."""
        return ()

    def modal_model(self) -> ModalModel:  # pragma: no cover - abstract
        """Modal model of the current configuration."""
        raise NotImplementedError

    # ------------------------------------------------------------ reference
    def raw_reference(self, t: float | None = None) -> np.ndarray:
        """Raw operator velocity command of every input over the control step at ``t``.

        Returns the mean of each input's pulse over ``[t, t + control_dt]``
        (m/s or rad/s), in ``input_names`` order; ``t`` defaults to now.
        """
        t0 = self._time if t is None else float(t)
        t1 = t0 + self.control_dt
        return np.array([r.mean_velocity(t0, t1) for r in self._references])

    def raw_reference_now(self) -> list[float]:
        """Raw reference of every input over the coming control step (list, m/s or rad/s).

        The same values as :meth:`raw_reference`, cached per control step.
        """
        return list(self._reference_values())

    def _reference_values(self) -> list[float]:
        """Return the cached list behind :meth:`raw_reference_now` (do not modify it)."""
        if self._ref_time != self._time:
            t0 = self._time
            t1 = t0 + self.control_dt
            self._ref_now = [r.mean_velocity(t0, t1) for r in self._references]
            self._ref_time = t0
        return self._ref_now

    def raw_reference_action(self) -> np.ndarray:
        """Return the action that makes the policy-driven inputs follow the raw reference now."""
        ref = self.raw_reference()
        a = [ref[i] / self._max_speed[i] for i in self._act_index]
        return np.clip(np.array(a, dtype=np.float32), -1.0, 1.0)

    @property
    def max_speeds(self) -> dict[str, float]:
        """Top speed of each input's drive (m/s or rad/s): action 1 commands this speed."""
        return dict(zip(self.input_names, self._max_speed, strict=True))

    def drive_replica(self, name: str) -> Drive:
        """Return a new drive at rest behaving as input ``name``'s (no position limits).

        Policies use it to predict the motion a drive makes from a command.
        """
        return Drive(self.drive_specs[name])

    @property
    def reference_duration(self) -> float:
        """Time at which every raw reference pulse has ended (s)."""
        return self._reference_duration

    def position_error(self) -> float:
        """Distance of the suspension point (and the hoist) from the move's target now (m)."""
        return float(self._position_error())

    @property
    def time(self) -> float:
        """Simulated time since reset (s)."""
        return self._time

    # --------------------------------------------------------------- gym API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start a new move; the physics world is rebuilt from scratch."""
        super().reset(seed=seed)
        self._time = 0.0
        self._last_action = [0.0] * len(self.actuated)
        self._reference_duration = 0.0
        self._recorder = EpisodeRecorder(self.settle_tolerance, self.mode_names)
        self._ref_time = -1.0
        self._steps = 0
        opts = {} if options is None else dict(options)
        bad = set(opts) - self.RESET_OPTIONS
        if bad:
            known = sorted(self.RESET_OPTIONS)
            raise ValueError(f"unknown reset options {sorted(bad)}; known: {known}")
        self._build(opts)
        self._set_wind()
        self._reference_duration = max((r.duration for r in self._references), default=0.0)
        self._trace = []
        obs = self._observation()
        amp = self._swing()
        at_rest = (
            self._reference_duration == 0.0
            and self._drives_still()
            and self._position_error() <= MOVE_POSITION_TOLERANCE
        )
        self._recorder.record(0.0, amp, at_rest, False, self._mode_swings())
        info = {"swing_amplitude": amp, "reference_duration": self._reference_duration}
        if self.render_mode == "human":
            self.render()
        return obs, info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Apply one action for ``control_dt`` seconds (see the env card)."""
        if not self._references:
            raise RuntimeError("call reset() before step()")
        # the common case, a float array of the right shape, costs three checks
        if (
            type(action) is np.ndarray
            and action.shape == self._action_shape
            and action.dtype.kind == "f"
        ):
            a = action.tolist()
        else:
            a = self._action_values(action)
        if not math.isfinite(sum(a)):  # any NaN or inf makes the sum non-finite
            if not all(math.isfinite(v) for v in a):  # (or huge finite values overflow it)
                raise ValueError(f"action must be finite, got {a}; the state is unchanged")
        # clip, build the commands (the raw reference for the inputs the policy
        # does not drive) and the action change, in one pass
        if self._ref_time == self._time:
            commands = list(self._ref_now)
        else:
            commands = list(self._reference_values())
        clipped = []
        effort = 0.0
        speeds = self._max_speed
        for v, i, u in zip(a, self._act_index, self._last_action, strict=True):
            c = 1.0 if v > 1.0 else (-1.0 if v < -1.0 else v)
            clipped.append(c)
            commands[i] = c * speeds[i]
            effort += (c - u) * (c - u)
        was_clipped = clipped != a
        self._simulate(commands)
        self._steps += 1
        self._time = self._steps * self.control_dt
        # the observation holds the action just applied (the next effort term's reference)
        self._last_action = clipped

        obs = self._observation()
        amp = self._swing()
        err = self._position_error()
        r_swing, r_position, r_effort = reward_terms(
            amp, err, effort, self._neg_weights, self.SWING_REWARD_SCALE, self.control_dt
        )
        terms = {"swing": r_swing, "position": r_position, "effort": r_effort}
        reward = r_swing + r_position + r_effort
        reason = self._termination_reason()
        terminated = reason is not None
        truncated = not terminated and self._time >= self.episode_duration - 1e-9
        at_rest = (
            self._time >= self._reference_duration
            and err <= MOVE_POSITION_TOLERANCE
            and self._drives_still()
        )
        rec = self._recorder  # EpisodeRecorder.record, inlined on the hot path
        rec.times.append(self._time)
        rec.amplitudes.append(amp)
        rec.at_rest.append(at_rest)
        if was_clipped:
            rec.clipped_steps += 1
        if rec.mode_names:
            rec.modes.append(self._mode_swings())
        info: dict[str, Any] = {"swing_amplitude": amp, "reward_terms": terms}
        if self.wind is not None:
            wind = self._wind_now
            now = wind[min(self._steps, len(wind) - 1)]
            info["wind_velocity"] = now if type(now) is float else now.copy()
        self._step_info(info)
        if terminated:
            info["termination_reason"] = reason
        if terminated or truncated:
            info["episode_metrics"] = self._recorder.metrics(err, self._drive_effort(), reason)
        if self.render_mode == "human":
            self.render()
        return obs, reward, terminated, truncated, info

    def _action_values(self, action: Any) -> list[float]:
        """Return an action that is not a float array of the right shape as a list of floats.

        See :func:`real_array`; anything but real numbers of shape
        ``(len(actuated),)`` raises ``ValueError`` before the state is touched.
        """
        n_act = len(self.actuated)
        expected = (
            f"action must be an array of real numbers of shape ({n_act},) for actuated inputs "
            f"{list(self.actuated)}"
        )
        return real_array(action, (n_act,), expected).tolist()

    def render(self) -> np.ndarray | None:
        """Draw the crane (``rgb_array``: a (400, 600, 3) uint8 array; ``human``: a window).

        Both modes draw the same frames (:class:`crane_envs.rendering.CraneRenderer`),
        with the time, the swing and :attr:`render_label` in the header;
        ``human`` shows them at ``metadata["render_fps"]``, the control rate.
        """
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode= to make()")
            return None
        if self._renderer is None:
            from crane_envs.rendering import CraneRenderer

            self._renderer = CraneRenderer(self.render_mode, self.metadata["render_fps"])
        return self._renderer.draw(self._render_scene())

    def _render_scene(self) -> dict[str, Any]:
        """Return the scene to draw: the family's :meth:`_scene` and :attr:`render_label`."""
        if self.model is None:  # type: ignore[attr-defined]
            raise RuntimeError("call reset() before render()")
        scene = self._scene()
        label = self.render_label
        scene["label"] = None if label is None else str(label)
        return scene

    def _scene(self) -> dict[str, Any]:  # pragma: no cover - abstract
        """Return what the renderer draws (see :class:`crane_envs.rendering.CraneRenderer`)."""
        raise NotImplementedError

    def close(self) -> None:
        """Close the render window, if any."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
