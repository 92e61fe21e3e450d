"""``crane_envs/PlanarCrane-v0``: point-to-point moves of a planar crane."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from crane_envs.checks import distance_range as _range
from crane_envs.checks import reset_option as _option
from crane_envs.envs.base import WIND_DEFAULTS, CraneEnv, OutdoorEnvArgs, PulseReference, within
from crane_envs.envs.vector import CraneVectorEnv, termination
from crane_envs.modal import ModalModel
from crane_envs.physics.planar import (
    PlanarCraneBatch,
    PlanarCraneConfig,
    PlanarCraneModel,
    modal_decomposition,
    mode_amplitudes,
)
from crane_envs.physics.wind import CALM

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["PlanarCraneEnv", "PlanarCraneVectorEnv"]


class PlanarCraneEnv(CraneEnv):
    r"""Move a planar crane's payload over a distance without leaving it swinging.

    ## Description

    A trolley runs on a horizontal rail; a payload hangs from it on a cable
    in the vertical plane (gravity 9.81 m/s^2, SI units, y up). At reset a
    move is drawn: a travel distance (and, with the hoist, a change of cable
    length), together with the operator's *raw reference*, the unshaped
    velocity command that makes that move: a rectangular pulse at the drive's
    top speed. The policy drives the inputs named in ``actuated``; every
    other input follows its raw reference. The aim is to arrive with no
    residual payload swing. The physics is a pymunk model
    (:mod:`crane_envs.physics.planar`) validated against the exact equations
    (:mod:`crane_envs.physics.reference`); ``env.unwrapped.modal_model()``
    gives its linearization in the block-diagonal form of Vaughan &
    Singhose's multi-input shaping paper.

    Options: ``hoist`` (a cable-length input), ``double_pendulum`` (hook and
    rigging: two swing modes), ``two_drives`` (a bridge drive carrying the
    trolley on the same axis; the raw travel reference goes to the bridge,
    the trolley's is zero, and both excite the swing identically),
    ``damping_ratio`` (swing damping, exact for every linear mode).

    ## Action Space

    ``Box(-1, 1, (len(actuated),), float32)``: for each actuated input, in
    ``actuated`` order, the velocity command as a fraction of that drive's
    ``max_speed`` (travel m/s, hoist m/s, positive pays out). Actions outside
    [-1, 1] are clipped (and counted in ``episode_metrics["clipped_steps"]``);
    a non-finite action, or one that is not an array (or list) of real
    numbers of shape ``(len(actuated),)``, raises ``ValueError`` and leaves
    the state unchanged.

    ## Observation Space

    ``Box(-inf, inf, (n,), float32)``, in this order:

    | block (repeated per input in ``input_names`` order) | unit |
    |---|---|
    | target minus position (travel: the drive's position; hoist: cable length) | m |
    | drive velocity | m/s |
    | raw reference velocity over the coming control step | m/s |

    | block (once) | unit |
    |---|---|
    | swing angle of each link from the vertical (cable; then rigging) | rad |
    | swing rate of each link relative to its suspension point | rad/s |
    | cable length | m |
    | elapsed time | s |
    | time left in the raw reference | s |
    | previous action (per actuated input) | 1 |

    With ``two_drives`` the bridge's target is the move's end and the
    trolley's its start position on the bridge (0). The state of the drives
    (position, velocity), the swing, the time and the previous action make
    the observation Markov for the dynamics and the reward.

    ## Rewards

    Per step of ``control_dt`` seconds, the sum of the named terms in
    ``info["reward_terms"]``:

    .. math::

        r = -w_s\, A_{deg}^2\, \Delta t \;-\; w_p\, e\, \Delta t
            \;-\; w_e \lVert a_t - a_{t-1} \rVert^2

    with :math:`A_{deg}` the swing amplitude in degrees (energy-equivalent;
    the largest mode's for the double pendulum), :math:`e` the final position
    error now (m) and :math:`a` the action. Weights ``reward_weights``
    (defaults ``swing=1.0, position=1.0, effort=0.1``). The evaluation metrics
    (``info["episode_metrics"]``) do not depend on the weights.

    ## Starting State

    The payload hangs at rest. A travel distance is drawn uniformly from
    ``move_distance`` with a random sign; the suspension point starts at
    ``-distance / 2`` and the target is ``+distance / 2``. With the hoist a
    cable-length change is drawn from ``hoist_distance`` (random sign, kept
    within ``cable_length_limits``). ``reset(options=...)`` may fix
    ``distance`` (m, signed), ``hoist_distance`` (m) and ``swing``
    (initial link angles then rates, rad and rad/s).

    ## Episode End

    Truncation after ``episode_duration`` seconds of simulated time (20 s by
    default; 1000 steps at ``control_dt`` = 0.02 s). Termination, with
    ``info["termination_reason"]``, when a link swings past 90 degrees
    (``"swing_limit"``) or the suspension point leaves ``rail_limits``
    (``"rail_end"``). On the last step ``info["episode_metrics"]`` holds
    ``residual_swing`` (rad), ``peak_swing`` (rad), ``move_time`` (s),
    ``move_completed``, ``settling_time`` (s), ``settled``,
    ``final_position_error`` (m), ``effort`` (m/s), ``clipped_steps`` and
    ``terminated_early`` (see :mod:`crane_envs.metrics`). Every step's info has
    ``swing_amplitude`` (rad) and ``reward_terms``. The env truncates itself,
    whatever ``control_dt``: ``gymnasium.make`` adds no ``TimeLimit`` and
    ``spec.max_episode_steps`` is None; the step limit is the
    ``episode_duration`` argument (``episode_duration / control_dt`` steps).

    ## Arguments

    | argument | default | range | meaning |
    |---|---|---|---|
    | ``cable_length`` | 1.0 | [0.001, 1000] | m (to the hook with ``double_pendulum``) |
    | ``payload_mass`` | 1.0 | [0.001, 1e6] | payload mass, kg |
    | ``damping_ratio`` | 0.0 | [0, 1) | swing damping ratio |
    | ``actuated`` | ``("trolley",)`` | input names | inputs the policy drives |
    | ``hoist`` / ``double_pendulum`` / ``two_drives`` | False | bool | model options |
    | ``hook_mass``, ``rigging_length`` | 0.2 kg, 0.3 m | as the payload, cable | double pendulum |
    | ``max_speed``, ``max_acceleration`` | 0.5 m/s, 1.0 m/s^2 | drive | travel drives |
    | ``drive_time_constant`` | 0.0 s | >= 0, finite | first-order lag of travel drives |
    | ``ideal_drive`` | False | bool | velocity follows the command at once |
    | ``hoist_max_speed``, ``hoist_max_acceleration`` | 0.2 m/s, 0.5 m/s^2 | drive | hoist |
    | ``cable_length_limits`` | (0.3, 3.0) m | within [0.001, 1000], low < high | hoist range |
    | ``move_distance`` | (0.5, 2.0) m | 0 <= low <= high <= 1e4 | travel distance range |
    | ``hoist_distance`` | (0.0, 0.5) m | 0 <= low <= high <= 1e4 | hoist distance range |
    | ``rail_limits`` | (-3.0, 3.0) m | within ±1e4, low < high | suspension point range |
    | ``wind_speed`` | 0.0 m/s | [0, 60] | mean wind speed; 0 is calm air (no drag) |
    | ``wind_direction`` | 0.0 rad | [-1000, 1000] | heading from +x (its x part) |
    | ``turbulence`` | ``"none"`` | ``"none"``, ``"kaimal"``, ``"dryden"`` | turbulence spectrum |
    | ``turbulence_intensity`` | 0.0 | [0, 1] | turbulence std / mean speed |
    | ``turbulence_length_scale`` | 10.0 m | (0, 1000] | integral length scale |
    | ``payload_area`` | 0.01 m^2 | [0, 100] | frontal area (a 0.1 m cube) |
    | ``drag_coefficient`` | 1.05 | [0, 5] | the payload's drag coefficient |
    | ``air_density`` | 1.225 kg/m^3 | (0, 2] | |
    | ``physics_dt``, ``control_dt`` | 0.002 s, 0.02 s | dt | substep, control step |
    | ``episode_duration`` | 20.0 s | > 0, finite | time limit |
    | ``settle_tolerance`` | 0.5 deg (in rad) | > 0, finite | settling threshold |
    | ``reward_weights`` | see Rewards | each in [0, 1e6] | reward term weights |
    | ``render_mode`` | None | | ``"human"`` or ``"rgb_array"`` |

    Drive: top speeds in [0.001, 100] (m/s or rad/s), acceleration limits in
    [0.001, 1e4] (m/s^2 or rad/s^2) or inf. Dt: ``physics_dt`` in [1e-6, 0.1]
    s, ``control_dt`` in (0, 10] s, a whole multiple of ``physics_dt``, at
    most 10000 substeps. Numbers are ``int`` or ``float`` (numpy ones too),
    flags ``bool``. Invalid values (of the wrong type, or outside the ranges)
    raise ``ValueError`` naming the argument; an unknown keyword raises
    ``TypeError``. ``reset`` options: ``distance`` within the rail,
    ``hoist_distance`` keeping the cable within its limits, ``swing`` a
    sequence of finite numbers with angles within ±90 degrees and rates within
    ±1000 rad/s.

    Rendering: ``render_mode="rgb_array"`` returns 600 x 400 RGB frames of
    the crane in side view (the girder over the travel range, the trolley on
    its wheels, the cable, hook block and payload with its recent path, the
    target and a scale bar; the view fits the move and the cable's reach);
    ``"human"`` shows the same frames in a window (pygame, the ``render``
    extra) at ``metadata["render_fps"]`` frames/s, the control rate
    1 / ``control_dt``, so a recorded video plays in simulated time. The
    header shows the time, the cable's swing angle and amplitude, and
    ``env.unwrapped.render_label``, a name for the active policy (None, the
    default, shows none): ``env.unwrapped.render_label = "ZVD"``.

    ## Version History

    * v0: initial release.

    Examples
    --------
    >>> import gymnasium as gym
    >>> import crane_envs  # registers the ids
    >>> env = gym.make("crane_envs/PlanarCrane-v0")
    >>> obs, info = env.reset(seed=0)
    >>> obs, reward, terminated, truncated, info = env.step(env.unwrapped.raw_reference_action())
    >>> round(env.unwrapped.modal_model().frequencies[0], 4)
    3.1321
    """

    RESET_OPTIONS = frozenset(("distance", "hoist_distance", "swing"))
    DEFAULTS: ClassVar[OutdoorEnvArgs] = {**CraneEnv.DEFAULTS, **WIND_DEFAULTS}

    def __init__(
        self,
        *,
        cable_length: float = 1.0,
        payload_mass: float = 1.0,
        damping_ratio: float = 0.0,
        actuated: Sequence[str] = ("trolley",),
        hoist: bool = False,
        double_pendulum: bool = False,
        two_drives: bool = False,
        hook_mass: float = 0.2,
        rigging_length: float = 0.3,
        max_speed: float = 0.5,
        max_acceleration: float = 1.0,
        move_distance: Sequence[float] = (0.5, 2.0),
        rail_limits: Sequence[float] = (-3.0, 3.0),
        hoist_max_speed: float = 0.2,
        hoist_max_acceleration: float = 0.5,
        hoist_distance: Sequence[float] = (0.0, 0.5),
        cable_length_limits: Sequence[float] = (0.3, 3.0),
        **settings: Unpack[OutdoorEnvArgs],
    ) -> None:
        super().__init__(**settings)
        travel = self._drive("", max_speed, max_acceleration)
        self.config = PlanarCraneConfig(
            cable_length=cable_length,
            payload_mass=payload_mass,
            damping_ratio=damping_ratio,
            physics_dt=self.physics_dt,
            trolley=travel,
            two_drives=two_drives,
            bridge=travel,
            hoist=hoist,
            hoist_drive=self._drive("hoist_", hoist_max_speed, hoist_max_acceleration, lag=False),
            cable_length_limits=cable_length_limits,  # type: ignore[arg-type]
            double_pendulum=double_pendulum,
            hook_mass=hook_mass,
            rigging_length=rigging_length,
            rail_limits=rail_limits,  # type: ignore[arg-type]
            wind=self.wind or CALM,
        )
        self.move_distance = _range("move_distance", move_distance)
        self.hoist_distance = _range("hoist_distance", hoist_distance)
        half = 0.5 * self.move_distance[1]
        rlo, rhi = self.config.rail_limits
        if not (rlo < -half and half < rhi):
            raise ValueError(
                f"move_distance {move_distance!r} does not fit within rail_limits {rail_limits!r}"
            )
        self._n_links = 2 if self.config.double_pendulum else 1
        links = ("cable", "rigging")[: self._n_links]
        names = self.config.input_names
        self._set_inputs(
            names,
            actuated,
            self.config.drive_specs,
            (
                *(f"{n}.{q}" for n in names for q in ("error", "velocity", "reference")),
                *(f"{link}.angle" for link in links),
                *(f"{link}.rate" for link in links),
                "cable_length",
            ),
        )
        if self._n_links == 2:
            self.mode_names = ("low", "high")
        self.model: PlanarCraneModel | None = None
        self._links: tuple[list[float], list[float]] = ([], [])
        self._modal_cache: tuple[float, ModalModel, np.ndarray] | None = None

    # ---------------------------------------------------------------- build
    def _build(self, options: Mapping[str, Any]) -> None:
        cfg = self.config
        rng = self.np_random
        if "distance" in options:
            d = _option("distance", options["distance"], "m")
            half = 0.5 * abs(d)
            if not (cfg.rail_limits[0] < -half and half < cfg.rail_limits[1]):
                raise ValueError(f"options['distance'] must fit within rail_limits, got {d!r}")
        else:
            d = float(rng.uniform(*self.move_distance)) * (1.0 if rng.random() < 0.5 else -1.0)
        dh = 0.0
        if cfg.hoist:
            lo, hi = cfg.cable_length_limits
            if "hoist_distance" in options:
                dh = _option("hoist_distance", options["hoist_distance"], "m")
                if not lo <= cfg.cable_length + dh <= hi:
                    raise ValueError(
                        "options['hoist_distance'] must keep the cable within "
                        f"{cfg.cable_length_limits}, got {dh!r}"
                    )
            else:
                dh = float(rng.uniform(*self.hoist_distance)) * (
                    1.0 if rng.random() < 0.5 else -1.0
                )
                dh = min(max(dh, lo - cfg.cable_length), hi - cfg.cable_length)
        x0 = -0.5 * d
        self.move_options = {"distance": d, "hoist_distance": dh} if cfg.hoist else {"distance": d}
        self.model = PlanarCraneModel(cfg, x0, options.get("swing"))
        self._after_physics()
        specs = cfg.drive_specs
        moves = {"bridge" if cfg.two_drives else "trolley": d, "hoist": dh}
        self._references = [
            PulseReference(moves.get(n, 0.0), specs[n].max_speed, self.control_dt)
            for n in self.input_names
        ]
        starts = {"bridge": x0, "trolley": 0.0 if cfg.two_drives else x0, "hoist": cfg.cable_length}
        self._targets = [starts[n] + moves.get(n, 0.0) for n in self.input_names]
        self._suspension_target = x0 + d

    # --------------------------------------------------------------- physics
    def _after_physics(self) -> None:
        assert self.model is not None
        self._links = self.model.link_state()

    def _modal(self) -> tuple[ModalModel, np.ndarray]:
        assert self.model is not None
        length = self.model.cable_length
        if self._modal_cache is None or self._modal_cache[0] != length:
            mm, shapes = self.model.modal_decomposition()
            self._modal_cache = (length, mm, np.linalg.inv(shapes))
        return self._modal_cache[1], self._modal_cache[2]

    def modal_model(self) -> ModalModel:
        """Return the linearized crane at the current configuration (see :class:`ModalModel`).

        Frequencies in rad/s; input gains per input in ``input_names`` order
        (rad per m for travel, 0 for the hoist). Call after ``reset``; before
        it, the model of the nominal configuration is returned.
        """
        if self.model is None:
            return PlanarCraneModel(self.config).modal_model()
        return self._modal()[0]

    def mode_amplitudes(self) -> np.ndarray:
        """Linear amplitude of each mode's coordinate now (rad)."""
        assert self.model is not None
        angles, rates = self._links
        mm, phi_inv = self._modal()
        return mode_amplitudes(mm, phi_inv, angles, rates)

    def _mode_swings(self) -> tuple[float, ...]:
        if self._n_links == 1:
            return ()
        return tuple(self.mode_amplitudes().tolist())

    def _swing(self) -> float:
        assert self.model is not None
        if self._n_links == 1:
            return self.model.swing_amplitude
        return float(np.max(self.mode_amplitudes()))

    def _state_values(self) -> list[float]:
        m = self.model
        assert m is not None
        obs: list[float] = []
        refs = self._reference_values()
        for target, drive, ref in zip(self._targets, m._drive_list, refs, strict=True):
            obs += [target - drive.position, drive.velocity, ref]
        angles, rates = self._links
        obs += angles
        obs += rates
        obs.append(m.cable_length)
        return obs

    def _termination_reason(self) -> str | None:
        m = self.model
        assert m is not None
        for a in self._links[0]:
            if abs(a) > 0.5 * math.pi:
                return "swing_limit"
        if not within(self.config.rail_limits, m.suspension_x):
            return "rail_end"
        return None

    def _position_error(self) -> float:
        m = self.model
        assert m is not None
        err = m.suspension_x - self._suspension_target
        if self.config.hoist:
            return hoist_position_error(err, m.cable_length - self._targets[-1], math.sqrt)
        return abs(err)

    def _scene(self) -> dict[str, Any]:
        m = self.model
        assert m is not None
        cfg = self.config
        sx = m.suspension_x
        points = [(sx + x, y) for x, y in m.relative_positions()]
        refs: list[Any] = self._references  # PulseReference: a distance each
        travel = sum(
            r.distance for n, r in zip(self.input_names, refs, strict=True) if n != "hoist"
        )
        if cfg.hoist:
            depth = cfg.cable_length_limits[1]
        else:
            depth = cfg.cable_length + (cfg.rigging_length if self._n_links == 2 else 0.0)
        return {
            "kind": "planar",
            "rail": cfg.rail_limits,
            "travel": (self._suspension_target - travel, self._suspension_target),
            "suspension": (sx, 0.0),
            "links": points,
            "target": self._suspension_target,
            "trace": list(self._trace),
            "time": self._time,
            "swing_deg": math.degrees(self._swing()),
            "angle_deg": math.degrees(self._links[0][0]),
            "max_length": depth,
        }


def hoist_position_error(dx: Any, dl: Any, sqrt: Any) -> Any:
    """Position error (m) of a hoisted crane: ``sqrt(dx^2 + dl^2)``.

    ``dx``: the suspension point's offset from its target (m); ``dl``: the
    cable length's error (m). One formula for the single env (floats,
    ``math.sqrt``) and the vector env (arrays, ``numpy.sqrt``): IEEE
    arithmetic and a correctly rounded square root give both the same
    result, bit for bit.
    """
    return sqrt(dx * dx + dl * dl)


class PlanarCraneVectorEnv(CraneVectorEnv):
    """Native vector env of ``crane_envs/PlanarCrane-v0``: ``num_envs`` cranes in one space.

    ``gymnasium.make_vec("crane_envs/PlanarCrane-v0", num_envs=N,
    vectorization_mode="vector_entry_point", **kwargs)`` builds it; ``kwargs``
    are :class:`PlanarCraneEnv`'s, and crane ``i`` follows exactly the single
    env of the same arguments and seed (see :mod:`crane_envs.envs.vector`).
    Observations, actions, rewards and infos are those of the env card,
    batched over the cranes.
    """

    env_class = PlanarCraneEnv
    env_id = "crane_envs/PlanarCrane-v0"

    def _make_physics(self) -> PlanarCraneBatch:
        n = self.num_envs
        self._suspension_target = np.zeros(n)
        self._links: tuple[list[np.ndarray], list[np.ndarray]] = ([], [])
        self._modal_cache: list[tuple[float, ModalModel, np.ndarray] | None] = [None] * n
        return PlanarCraneBatch(self.config, n)

    def _load_family(self, i: int, env: Any) -> None:
        self._suspension_target[i] = env._suspension_target

    def _after_physics(self) -> None:
        self._links = self.physics.link_state()

    def _observation_columns(self) -> list[Any]:
        phys = self.physics
        cols: list[Any] = []
        for j, d in enumerate(phys.drives):
            cols += [self._targets[j] - d.position, d.velocity, self._ref_now[j]]
        angles, rates = self._links
        cols += angles
        cols += rates
        t0 = self._time
        cols += [phys.cable_length, t0, np.maximum(self._reference_duration - t0, 0.0)]
        cols += list(self._last_action)
        return cols

    def _mode_table(self) -> np.ndarray:
        """Mode amplitudes of the double pendulum, shape (2, num_envs) (crane by crane)."""
        angles, rates = self._links
        lengths = np.broadcast_to(self.physics.cable_length, (self.num_envs,)).tolist()
        a0, a1, r0, r1 = (x.tolist() for x in (*angles, *rates))
        out = np.empty((2, self.num_envs))
        for i, length in enumerate(lengths):
            cache = self._modal_cache[i]
            if cache is None or cache[0] != length:
                mm, shapes = modal_decomposition(self._crane(i).config, length)
                cache = (length, mm, np.linalg.inv(shapes))
                self._modal_cache[i] = cache
            out[:, i] = mode_amplitudes(cache[1], cache[2], [a0[i], a1[i]], [r0[i], r1[i]])
        return out

    def _swing(self) -> np.ndarray:
        if self.config.double_pendulum:
            self._modes_now = self._mode_table()
            return np.maximum(self._modes_now[0], self._modes_now[1])
        return self.physics.amplitude.copy()

    def _mode_swings(self) -> np.ndarray | None:
        return self._modes_now if self.config.double_pendulum else None

    def _termination(self) -> tuple[np.ndarray, list[str | None] | None]:
        limit = 0.5 * math.pi
        angles = self._links[0]
        over = np.abs(angles[0]) > limit
        for a in angles[1:]:
            over |= np.abs(a) > limit
        sx = self.physics.suspension_x
        lo, hi = self.config.rail_limits
        rail = (sx < lo) | (sx > hi)  # not lo <= sx <= hi (sx is finite)
        return termination(over, rail, "rail_end")

    def _position_error(self) -> np.ndarray:
        phys = self.physics
        err = phys.suspension_x - self._suspension_target
        if self.config.hoist:
            return hoist_position_error(err, phys.cable_length - self._targets[-1], np.sqrt)
        return np.abs(err)
