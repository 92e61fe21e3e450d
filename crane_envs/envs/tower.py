"""``crane_envs/TowerCrane-v0``: moves of a rotating mobile tower crane."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from crane_envs.checks import MAX_POSITION, real
from crane_envs.checks import distance_range as _range
from crane_envs.envs.base import WIND_DEFAULTS, CraneEnv, OutdoorEnvArgs, PulseReference, within
from crane_envs.envs.vector import CraneVectorEnv, termination
from crane_envs.modal import ModalModel
from crane_envs.physics import tower as phys_tower
from crane_envs.physics.tower import (
    INPUTS,
    TowerCraneBatch,
    TowerCraneConfig,
    TowerCraneModel,
)
from crane_envs.physics.wind import CALM

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["TowerCraneEnv", "TowerCraneVectorEnv"]

MAX_SLEW = 1e3
"""Largest slew move (rad), drawn or passed as ``reset(options={"slew_distance": ...})``."""

_OPTION_BOUNDS = {
    "base_distance": (MAX_POSITION, "m"),
    "base_direction": (math.inf, "rad"),
    "slew_distance": (MAX_SLEW, "rad"),
    "trolley_distance": (MAX_POSITION, "m"),
    "hoist_distance": (MAX_POSITION, "m"),
}
"""Largest magnitude and unit of each scalar reset option."""


def position_error(dx: Any, dy: Any, dl: Any, sqrt: Any = math.sqrt) -> Any:
    """Position error (m): ``sqrt(dx^2 + dy^2 + dl^2)``.

    ``dx``, ``dy``: the suspension point's offset from its target (m); ``dl``:
    the cable length's error (m); bounded by the workspace, the jib and the
    hoist (far below the 1e154 m at which the squares would overflow). One
    formula for the single env (floats, ``math.sqrt``) and the vector env
    (arrays, ``numpy.sqrt``): IEEE arithmetic and a correctly rounded square
    root give both the same result, bit for bit.
    """
    return sqrt(dx * dx + dy * dy + dl * dl)


class TowerCraneEnv(CraneEnv):
    r"""Move a mobile tower crane without leaving its payload swinging.

    ## Description

    Top view of a mobile tower crane (Vaughan & Singhose's multi-input
    shaping example): a base travelling in x and y, a jib slewing about the
    mast, a trolley along the jib at radius r and a hoist setting the cable
    length l. The payload hangs as a spherical pendulum; the pymunk model
    (:mod:`crane_envs.physics.tower`) applies the exact cable tension and is
    validated against an independent 3-D reference. At reset a move is
    drawn with the operator's *raw reference* for every input (rectangular
    velocity pulses at the drives' top speeds); the policy drives the inputs
    in ``actuated`` and the others follow their raw reference.

    The default is the paper's compensating scenario: the base travels
    perpendicular to the jib (the primary input, unshaped, following the raw
    reference), and the policy slews the jib to cancel the tangential swing
    the base excites; the jib's raw reference is to hold still. With
    l = 1.245 m and r = 0.8 m the swing frequency is
    sqrt(g/l) / 2 pi = 0.447 Hz (the paper's "approximately 0.22 Hz" does not
    follow from that length). The base's default top speed, 0.2 m/s, is a
    laboratory crane's: compensating slews turn at about 0.5 v / r, and the
    radial swing their centripetal acceleration leaves grows with the square
    of the base speed.

    ## Action Space

    ``Box(-1, 1, (len(actuated),), float32)``: velocity commands as fractions
    of each drive's top speed, in ``actuated`` order, for inputs among
    ``base_x``, ``base_y`` (m/s, world frame), ``slew`` (rad/s,
    counter-clockwise), ``trolley`` (m/s, outward), ``hoist`` (m/s, paying
    out). Actions outside [-1, 1] are clipped (counted in
    ``episode_metrics["clipped_steps"]``); a non-finite action, or one that
    is not an array (or list) of real numbers of shape
    ``(len(actuated),)``, raises ``ValueError`` and leaves the state
    unchanged.

    ## Observation Space

    ``Box(-inf, inf, (n,), float32)``:

    | block | unit |
    |---|---|
    | per input (base_x, base_y, slew, trolley, hoist): target minus position | m or rad |
    | ... drive velocity | m/s or rad/s |
    | ... raw reference velocity over the coming control step | m/s or rad/s |
    | radial and tangential swing angles (jib frame) | rad |
    | their rates seen from the jib | rad/s |
    | cos and sin of the jib angle | 1 |
    | trolley radius, cable length | m |
    | elapsed time, time left in the raw reference | s |
    | previous action (per actuated input) | 1 |

    ## Rewards

    As for ``PlanarCrane-v0``: per control step
    :math:`-w_s A_{deg}^2 \Delta t - w_p e \Delta t - w_e \lVert a_t - a_{t-1}\rVert^2`
    with :math:`A` the swing amplitude (the larger of the radial and
    tangential energy-equivalent angles), :math:`e` the distance of the
    suspension point from its target (m; with the hoist's length error
    added in quadrature), named in ``info["reward_terms"]``; weights
    ``reward_weights`` (defaults swing 1.0, position 1.0, effort 0.1).

    ## Starting State

    Payload hanging at rest; jib at ``slew_angle``; trolley at
    ``trolley_radius``. The base travel distance is drawn from
    ``base_distance`` along ``base_direction`` (``"perpendicular"`` to the
    jib with a random sign, ``"random"``, or an angle in rad), from
    ``-distance / 2`` to ``+distance / 2`` of the origin. Slew, trolley and
    hoist moves are drawn from ``slew_distance`` (rad), ``trolley_distance``
    and ``hoist_distance`` (m) with random signs, kept within the limits.
    ``reset(options=...)`` may fix ``base_distance`` (m), ``base_direction``
    (rad), ``slew_distance``, ``trolley_distance``, ``hoist_distance`` and
    ``swing`` (payload offset and relative velocity, m and m/s).

    ## Episode End

    Truncation after ``episode_duration`` seconds (20 s: 1000 steps of
    20 ms). Termination with ``info["termination_reason"]``: ``"swing_limit"``
    when the cable swings past 85 degrees from the vertical (the model's
    reach; that step reports the swing with the cable held at 85 degrees),
    ``"workspace_end"`` when the base leaves ``workspace``. The last
    step's ``info["episode_metrics"]`` is as for ``PlanarCrane-v0`` (effort
    sums m/s and rad/s). Every step's info has ``swing_amplitude``,
    ``swing_radial`` and ``swing_tangential`` (rad) and ``reward_terms``.
    The env truncates itself, whatever ``control_dt``: ``gymnasium.make``
    adds no ``TimeLimit`` and ``spec.max_episode_steps`` is None; the step
    limit is the ``episode_duration`` argument (``episode_duration /
    control_dt`` steps).

    ## Arguments

    | argument | default | range | meaning |
    |---|---|---|---|
    | ``cable_length`` | 1.245 | [0.001, 1000] | m |
    | ``payload_mass`` | 1.0 | [0.001, 1e6] | kg |
    | ``damping_ratio`` | 0.0 | [0, 1) | |
    | ``trolley_radius`` | 0.8 | [0.001, 1000] | initial radius, m |
    | ``slew_angle`` | 0.0 | finite | initial jib angle from +x, rad |
    | ``actuated`` | ``("slew",)`` | input names | inputs the policy drives |
    | ``base_direction`` | ``"perpendicular"`` | or ``"random"`` or a finite angle (rad) | |
    | ``base_distance`` | (0.5, 1.5) | 0 <= low <= high <= 1e4 | m |
    | ``slew_distance`` | (0, 0) | 0 <= low <= high <= 1000 | rad |
    | ``trolley_distance``, ``hoist_distance`` | (0, 0) | 0 <= low <= high <= 1e4 | m |
    | ``base_max_speed``, ``base_max_acceleration`` | 0.2 m/s, 0.5 m/s^2 | drive | base drives |
    | ``slew_max_speed``, ``slew_max_acceleration`` | 0.5 rad/s, 1.0 rad/s^2 | drive | slew |
    | ``trolley_max_speed``, ``trolley_max_acceleration`` | 0.3 m/s, 0.6 m/s^2 | drive | trolley |
    | ``hoist_max_speed``, ``hoist_max_acceleration`` | 0.2 m/s, 0.5 m/s^2 | drive | hoist |
    | ``ideal_drive`` | False | bool | velocities follow commands at once |
    | ``drive_time_constant`` | 0.0 s | >= 0, finite | first-order lag of every drive |
    | ``radius_limits`` | (0.2, 1.5) m | within [0, 1000], low < high | trolley travel |
    | ``cable_length_limits`` | (0.3, 2.5) m | within [0.001, 1000], low < high | hoist range |
    | ``workspace`` | (-3, 3) m | within ±1e4, low < high | base range in x and y |
    | ``wind_speed`` | 0.0 m/s | [0, 60] | mean wind speed; 0 is calm air (no drag) |
    | ``wind_direction`` | 0.0 rad | [-1000, 1000] | wind's heading from +x |
    | ``turbulence`` | ``"none"`` | ``"none"``, ``"kaimal"``, ``"dryden"`` | turbulence spectrum |
    | ``turbulence_intensity`` | 0.0 | [0, 1] | turbulence std / mean speed |
    | ``turbulence_length_scale`` | 10.0 m | (0, 1000] | integral length scale |
    | ``payload_area`` | 0.01 m^2 | [0, 100] | frontal area (a 0.1 m cube) |
    | ``drag_coefficient`` | 1.05 | [0, 5] | the payload's drag coefficient |
    | ``air_density`` | 1.225 kg/m^3 | (0, 2] | |
    | ``physics_dt``, ``control_dt`` | 0.02 s, 0.02 s | dt | substep, control step (below) |
    | ``episode_duration`` | 20.0 s | > 0, finite | time limit |
    | ``settle_tolerance`` | 0.5 deg (rad) | > 0, finite | settling threshold |
    | ``reward_weights`` | see Rewards | each in [0, 1e6] | |
    | ``render_mode`` | None | | ``"human"`` or ``"rgb_array"`` |

    Drive: top speeds in [0.001, 100] (m/s or rad/s), acceleration limits in
    [0.001, 1e4] (m/s^2 or rad/s^2) or inf. Dt: ``physics_dt`` in [1e-6, 0.1]
    s, ``control_dt`` in (0, 10] s, a whole multiple of ``physics_dt``, at
    most 10000 substeps. Numbers are ``int`` or ``float`` (numpy ones too),
    flags ``bool``. Invalid values (of the wrong type, or outside the ranges)
    raise ``ValueError`` naming the argument; an unknown keyword raises
    ``TypeError``. Scalar ``reset`` options are finite numbers (distances
    within ±1e4 m, ``slew_distance`` within ±1000 rad); ``swing`` is four
    finite numbers, the offset within the cable's reach and the velocities
    within ±1000 m/s.

    The physics substep defaults to the control step (20 ms): the tower's
    integrator is second order (velocity Verlet with the exact tension), and
    at 20 ms the swing stays within 1.5 % of the exact 3-D pendulum's peak
    over 20 s up to 30 degrees (``python -m crane_envs.physics.validate``
    prints the table; 0.4 % at 10 ms). Pass ``physics_dt=0.01`` or smaller
    for more accuracy at a proportional cost.

    Rendering: ``render_mode="rgb_array"`` returns 600 x 400 RGB frames: a
    top view (the base on its track, mast, jib, counter-jib and
    counterweight, trolley, the payload and its fading trace, the target, a
    scale bar) beside a side elevation in the jib's plane (the radial swing)
    and an end view (the tangential swing), each labelled with its angle;
    ``"human"`` shows the same frames in a window (pygame, the ``render``
    extra) at ``metadata["render_fps"]`` frames/s, the control rate
    1 / ``control_dt``. The header shows the time, the swing amplitude and
    ``env.unwrapped.render_label``, a name for the active policy (None, the
    default, shows none): ``env.unwrapped.render_label = "MI-ZV"``.

    ## Version History

    * v0: initial release.

    Examples
    --------
    >>> import gymnasium as gym
    >>> import crane_envs
    >>> env = gym.make("crane_envs/TowerCrane-v0")
    >>> obs, info = env.reset(seed=0)
    >>> obs, reward, terminated, truncated, info = env.step(env.unwrapped.raw_reference_action())
    >>> round(env.unwrapped.modal_model().frequencies_hz[0], 3)
    0.447
    """

    RESET_OPTIONS = frozenset(
        (
            "base_distance",
            "base_direction",
            "slew_distance",
            "trolley_distance",
            "hoist_distance",
            "swing",
        )
    )

    DEFAULTS: ClassVar[OutdoorEnvArgs] = {
        **CraneEnv.DEFAULTS,
        **WIND_DEFAULTS,
        "physics_dt": 0.02,
    }

    def __init__(
        self,
        *,
        cable_length: float = 1.245,
        payload_mass: float = 1.0,
        damping_ratio: float = 0.0,
        trolley_radius: float = 0.8,
        slew_angle: float = 0.0,
        actuated: Sequence[str] = ("slew",),
        base_direction: str | float = "perpendicular",
        base_distance: Sequence[float] = (0.5, 1.5),
        slew_distance: Sequence[float] = (0.0, 0.0),
        trolley_distance: Sequence[float] = (0.0, 0.0),
        hoist_distance: Sequence[float] = (0.0, 0.0),
        base_max_speed: float = 0.2,
        base_max_acceleration: float = 0.5,
        slew_max_speed: float = 0.5,
        slew_max_acceleration: float = 1.0,
        trolley_max_speed: float = 0.3,
        trolley_max_acceleration: float = 0.6,
        hoist_max_speed: float = 0.2,
        hoist_max_acceleration: float = 0.5,
        radius_limits: Sequence[float] = (0.2, 1.5),
        cable_length_limits: Sequence[float] = (0.3, 2.5),
        workspace: Sequence[float] = (-3.0, 3.0),
        **settings: Unpack[OutdoorEnvArgs],
    ) -> None:
        super().__init__(**settings)
        specs = {
            name: self._drive(f"{name}_", speed, accel, unit)
            for name, speed, accel, unit in (
                ("base", base_max_speed, base_max_acceleration, "m"),
                ("slew", slew_max_speed, slew_max_acceleration, "rad"),
                ("trolley", trolley_max_speed, trolley_max_acceleration, "m"),
                ("hoist", hoist_max_speed, hoist_max_acceleration, "m"),
            )
        }
        self.config = TowerCraneConfig(
            cable_length=cable_length,
            payload_mass=payload_mass,
            damping_ratio=damping_ratio,
            trolley_radius=trolley_radius,
            slew_angle=slew_angle,
            physics_dt=self.physics_dt,
            base=specs["base"],
            slew=specs["slew"],
            trolley=specs["trolley"],
            hoist=specs["hoist"],
            radius_limits=radius_limits,  # type: ignore[arg-type]
            cable_length_limits=cable_length_limits,  # type: ignore[arg-type]
            workspace=workspace,  # type: ignore[arg-type]
            wind=self.wind or CALM,
        )
        if isinstance(base_direction, str):
            if base_direction not in ("perpendicular", "random"):
                raise ValueError(
                    "base_direction must be 'perpendicular', 'random' or an angle in rad, "
                    f"got {base_direction!r}"
                )
        else:
            base_direction = real("base_direction", base_direction, unit="rad")
        self.base_direction = base_direction
        self.base_distance = _range("base_distance", base_distance)
        self.slew_distance = _range("slew_distance", slew_distance, upper=MAX_SLEW)
        self.trolley_distance = _range("trolley_distance", trolley_distance)
        self.hoist_distance = _range("hoist_distance", hoist_distance)
        lo, hi = self.config.workspace
        if not (lo < -0.5 * self.base_distance[1] and 0.5 * self.base_distance[1] < hi):
            raise ValueError(
                f"base_distance {base_distance!r} does not fit within workspace {workspace!r}"
            )
        cfg = self.config
        self._specs = {
            "base_x": cfg.base,
            "base_y": cfg.base,
            "slew": cfg.slew,
            "trolley": cfg.trolley,
            "hoist": cfg.hoist,
        }
        self._set_inputs(
            INPUTS,
            actuated,
            self._specs,
            (
                *(f"{n}.{q}" for n in INPUTS for q in ("error", "velocity", "reference")),
                "swing.radial",
                "swing.tangential",
                "swing.radial_rate",
                "swing.tangential_rate",
                "jib.cos",
                "jib.sin",
                "trolley_radius",
                "cable_length",
            ),
        )
        self.mode_names = ("radial", "tangential")
        self.model: TowerCraneModel | None = None
        self._swing_state: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        self._target_s = (0.0, 0.0)
        self._amplitudes: tuple[float, float] | None = None

    # ---------------------------------------------------------------- build
    def _signed(self, rng: np.random.Generator, bounds: tuple[float, float]) -> float:
        value = float(rng.uniform(*bounds)) if bounds[1] > 0 else 0.0
        return value if rng.random() < 0.5 else -value

    def _build(self, options: Mapping[str, Any]) -> None:
        cfg = self.config
        rng = self.np_random
        opts = {
            key: real(f"options[{key!r}]", value, -bound, bound, unit=unit)
            for key, value in options.items()
            if key != "swing"
            for bound, unit in (_OPTION_BOUNDS[key],)
        }
        dist = float(opts.get("base_distance", rng.uniform(*self.base_distance)))
        if "base_direction" in opts:
            angle = opts["base_direction"]
        elif self.base_direction == "perpendicular":
            angle = cfg.slew_angle + (0.5 * math.pi if rng.random() < 0.5 else -0.5 * math.pi)
        elif self.base_direction == "random":
            angle = float(rng.uniform(-math.pi, math.pi))
        else:
            angle = float(self.base_direction)
        ux, uy = math.cos(angle), math.sin(angle)
        lo, hi = cfg.workspace
        if not (lo < -0.5 * abs(dist) and 0.5 * abs(dist) < hi):
            raise ValueError(f"base_distance must fit within workspace {cfg.workspace}, got {dist}")
        slew = float(opts.get("slew_distance", self._signed(rng, self.slew_distance)))
        rlo, rhi = cfg.radius_limits
        dr = float(opts.get("trolley_distance", self._signed(rng, self.trolley_distance)))
        llo, lhi = cfg.cable_length_limits
        dl = float(opts.get("hoist_distance", self._signed(rng, self.hoist_distance)))
        if "trolley_distance" in opts and not rlo <= cfg.trolley_radius + dr <= rhi:
            raise ValueError(f"options['trolley_distance'] must keep r within {cfg.radius_limits}")
        if "hoist_distance" in opts and not llo <= cfg.cable_length + dl <= lhi:
            raise ValueError(
                f"options['hoist_distance'] must keep l within {cfg.cable_length_limits}"
            )
        dr = min(max(dr, rlo - cfg.trolley_radius), rhi - cfg.trolley_radius)
        dl = min(max(dl, llo - cfg.cable_length), lhi - cfg.cable_length)
        start = (-0.5 * dist * ux, -0.5 * dist * uy)
        self.move_options = {"base_distance": dist, "base_direction": angle, "slew_distance": slew}
        for key, value in (("trolley_distance", dr), ("hoist_distance", dl)):
            if value != 0.0:
                self.move_options[key] = value
        self.model = TowerCraneModel(cfg, start, options.get("swing"))
        moves = {"base_x": dist * ux, "base_y": dist * uy, "slew": slew, "trolley": dr, "hoist": dl}
        self._references = [
            PulseReference(moves[n], self._specs[n].max_speed, self.control_dt) for n in INPUTS
        ]
        starts = [start[0], start[1], cfg.slew_angle, cfg.trolley_radius, cfg.cable_length]
        self._targets = [s + moves[n] for s, n in zip(starts, INPUTS, strict=True)]
        psi, r = self._targets[2], self._targets[3]
        self._target_s = (
            self._targets[0] + r * math.cos(psi),
            self._targets[1] + r * math.sin(psi),
        )
        self._after_physics()

    # --------------------------------------------------------------- physics
    def _after_physics(self) -> None:
        assert self.model is not None
        self._swing_state = self.model.jib_frame_swing()
        self._amplitudes = None

    def modal_model(self) -> ModalModel:
        """Return the radial and tangential modes at the current configuration.

        See :meth:`crane_envs.physics.tower.TowerCraneModel.modal_model`; gains
        per input in ``input_names`` order (rad per m for travel, rad per rad
        for slewing, 0 for the hoist).
        """
        if self.model is None:
            return TowerCraneModel(self.config).modal_model()
        return self.model.modal_model()

    def swing_amplitudes(self) -> tuple[float, float]:
        """Energy-equivalent radial and tangential swing amplitudes now (rad)."""
        assert self.model is not None
        if self._amplitudes is None:
            self._amplitudes = self.model.swing_amplitudes()
        return self._amplitudes

    def _swing(self) -> float:
        return max(self.swing_amplitudes())

    def _mode_swings(self) -> tuple[float, ...]:
        return self.swing_amplitudes()

    def _state_values(self) -> list[float]:
        m = self.model
        assert m is not None
        tg = self._targets
        rf = self._reference_values()
        d0, d1, d2, d3, d4 = m._drive_list
        psi, r, ln = d2.position, d3.position, d4.position
        radial, tangential, radial_rate, tangential_rate = self._swing_state
        cos_psi, sin_psi = m.slew_cos_sin()
        return [
            tg[0] - d0.position, d0.velocity, rf[0],
            tg[1] - d1.position, d1.velocity, rf[1],
            tg[2] - psi, d2.velocity, rf[2],
            tg[3] - r, d3.velocity, rf[3],
            tg[4] - ln, d4.velocity, rf[4],
            radial, tangential, radial_rate, tangential_rate,
            cos_psi, sin_psi, r, ln,
        ]  # fmt: skip

    def _termination_reason(self) -> str | None:
        m = self.model
        assert m is not None
        if m.out_of_reach:
            return "swing_limit"
        if not within(self.config.workspace, *m.base_position):
            return "workspace_end"
        return None

    def _position_error(self) -> float:
        m = self.model
        assert m is not None
        sx, sy = m.suspension()
        return position_error(
            sx - self._target_s[0], sy - self._target_s[1], m.cable_length - self._targets[4]
        )

    def _step_info(self, info: dict[str, Any]) -> None:
        radial, tangential = self.swing_amplitudes()
        info["swing_radial"] = radial
        info["swing_tangential"] = tangential

    def _scene(self) -> dict[str, Any]:
        m = self.model
        assert m is not None
        cfg = self.config
        radial, tangential, _, _ = self._swing_state
        tx, ty = self._targets[0], self._targets[1]
        refs: list[Any] = self._references  # PulseReference: a distance each
        dx, dy, dz = m.relative_state()[:3]
        return {
            "kind": "tower",
            "workspace": cfg.workspace,
            "base": m.base_position,
            "base_start": (tx - refs[0].distance, ty - refs[1].distance),
            "base_target": (tx, ty),
            "slew_range": (self._targets[2] - refs[2].distance, self._targets[2]),
            "slew": m.slew_angle,
            "radius": m.trolley_radius,
            "jib_length": cfg.radius_limits[1],
            "suspension": m.suspension(),
            "payload": m.payload_position(),
            "offset": (dx, dy, dz),
            "target": self._target_s,
            "trace": list(self._trace),
            "time": self._time,
            "swing_deg": math.degrees(self._swing()),
            "radial": radial,
            "tangential": tangential,
            "cable_length": m.cable_length,
            "max_length": cfg.cable_length_limits[1],
        }


class TowerCraneVectorEnv(CraneVectorEnv):
    """Native vector env of ``crane_envs/TowerCrane-v0``: ``num_envs`` cranes in one space.

    ``gymnasium.make_vec("crane_envs/TowerCrane-v0", num_envs=N,
    vectorization_mode="vector_entry_point", **kwargs)`` builds it; ``kwargs``
    are :class:`TowerCraneEnv`'s, and crane ``i`` follows exactly the single
    env of the same arguments and seed (see :mod:`crane_envs.envs.vector`).
    Observations, actions, rewards and infos (``swing_radial`` and
    ``swing_tangential`` too) are those of the env card, batched over the
    cranes. Its physics is a :class:`~crane_envs.physics.tower.TowerCraneBatch`
    of ``num_envs`` cranes, the same compiled step as the single env's batch
    of one.
    """

    env_class = TowerCraneEnv
    env_id = "crane_envs/TowerCrane-v0"

    def _make_physics(self) -> TowerCraneBatch:
        n = self.num_envs
        self._target_s = np.zeros((2, n))
        return TowerCraneBatch(self.config, n)

    def _load_family(self, i: int, env: Any) -> None:
        self._target_s[:, i] = env._target_s

    def _observation_columns(self) -> list[Any]:
        d = self.physics.drives
        o = self.physics.observed
        tg, rf = self._targets, self._ref_now
        cols: list[Any] = []
        for j in range(5):
            cols += [tg[j] - d[j].position, d[j].velocity, rf[j]]
        r, ln = d[3].position, d[4].position
        t0 = self._time
        cols += [
            o[phys_tower.RADIAL], o[phys_tower.TANGENTIAL],
            o[phys_tower.RADIAL_RATE], o[phys_tower.TANGENTIAL_RATE],
            o[phys_tower.COS_SLEW], o[phys_tower.SIN_SLEW], r, ln,
            t0, np.maximum(self._reference_duration - t0, 0.0),
        ]  # fmt: skip
        cols += list(self._last_action)
        return cols

    def _amplitudes(self) -> np.ndarray:
        """Radial and tangential swing amplitudes, shape (2, num_envs) (a copy, rad)."""
        o = self.physics.observed
        return o[phys_tower.AMPLITUDE_RADIAL : phys_tower.AMPLITUDE_TANGENTIAL + 1].copy()

    def _swing(self) -> np.ndarray:
        a = self._amplitudes()
        return np.maximum(a[0], a[1])

    def _mode_swings(self) -> np.ndarray:
        return self._amplitudes()

    def _step_info(self) -> dict[str, np.ndarray]:
        a = self._amplitudes()
        return {"swing_radial": a[0], "swing_tangential": a[1]}

    def _termination(self) -> tuple[np.ndarray, list[str | None] | None]:
        phys = self.physics
        out = phys.out_of_reach
        lo, hi = self.config.workspace
        bx, by = phys.drives[0].position, phys.drives[1].position
        outside = (bx < lo) | (bx > hi) | (by < lo) | (by > hi)
        return termination(out, outside, "workspace_end")

    def _position_error(self) -> np.ndarray:
        phys = self.physics
        o = phys.observed
        sx, sy = o[phys_tower.SUSPENSION_X], o[phys_tower.SUSPENSION_Y]
        dl = phys.drives[4].position - self._targets[4]
        return position_error(sx - self._target_s[0], sy - self._target_s[1], dl, np.sqrt)
