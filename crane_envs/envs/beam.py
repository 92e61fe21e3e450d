"""``crane_envs/BeamSpringMass-v0``: the beam-spring-mass model of Vaughan & Singhose (Fig. 8).

The env (:class:`BeamSpringMassEnv`, on the shared
:class:`~crane_envs.envs.spring.SpringEnv`) over the pymunk model of
:mod:`crane_envs.physics.beam`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, ClassVar

from crane_envs.checks import MAX_POSITION, distance_range, interval
from crane_envs.envs.base import DRIVE_DEFAULTS, DrivenEnvArgs, PulseReference, within
from crane_envs.envs.spring import SpringEnv
from crane_envs.modal import ModalModel
from crane_envs.physics.beam import BEAM_INPUTS, BeamSpringMassConfig, BeamSpringMassModel

if TYPE_CHECKING:
    from typing_extensions import Unpack

__all__ = ["BeamSpringMassEnv"]


class BeamSpringMassEnv(SpringEnv):
    r"""Move a spring-mass with a translating and rotating beam without leaving it vibrating.

    ## Description

    The beam-spring-mass model of Vaughan & Singhose's multi-input shaping
    paper (Fig. 8, eqs. 2-3): a massless beam of length :math:`L` whose base
    translates by ``x1`` and which rotates by ``theta``; a spring :math:`k`
    from the beam end, at :math:`x_1 - L\sin\theta`, to a mass :math:`m` that
    only translates (:math:`x_3`). The beam end is a kinematic pymunk body,
    the mass a dynamic one, the spring a :class:`~pymunk.DampedSpring`
    (:mod:`crane_envs.physics.beam`). The two inputs excite the mode
    unequally: ``modal_model()`` has the spring deflection
    :math:`x_3 - e - L_0` (m) as modal coordinate and, per unit actuator
    acceleration, gains :math:`-1` for ``x1`` and :math:`+L\cos\theta` (m per
    rad) for ``theta``, whose ratio at :math:`\theta = 0` is the paper's
    eq. 10 scaling :math:`-1/L`. At reset a move is drawn with the raw
    reference: a rectangular velocity pulse of ``x1`` at its top speed
    (:class:`~crane_envs.envs.base.PulseReference`); ``theta``'s is to hold
    still. The policy drives the inputs in ``actuated`` (default ``theta``,
    the compensating input); the others follow their raw reference. Each
    input has the crane drive model (acceleration limit, optional lag, or
    ``ideal_drive``).

    ## Action Space

    ``Box(-1, 1, (len(actuated),), float32)``: velocity commands as fractions
    of each drive's top speed (``x1`` m/s, ``theta`` rad/s), in ``actuated``
    order. Actions outside [-1, 1] are clipped (counted in
    ``episode_metrics["clipped_steps"]``); a non-finite action, or one that
    is not an array (or list) of real numbers of shape ``(len(actuated),)``,
    raises ``ValueError`` and leaves the state unchanged.

    ## Observation Space

    ``Box(-inf, inf, (n,), float32)``, named by ``observation_names``:

    | entry | unit |
    |---|---|
    | ``x1.error`` (target minus position), ``x1.velocity`` | m, m/s |
    | ``x1.reference`` (raw reference over the coming step) | m/s |
    | ``theta.error``, ``theta.velocity``, ``theta.reference`` | rad, rad/s, rad/s |
    | ``mass.error`` (target minus :math:`x_3`), ``mass.velocity`` | m, m/s |
    | ``deflection`` :math:`x_3 - e - L_0`, ``deflection_rate`` | m, m/s |
    | ``time``, ``reference_time_left`` | s |
    | ``<input>.previous_action`` per actuated input | 1 |

    ## Rewards

    Per control step,
    :math:`-w_s (1000 A)^2 \Delta t - w_p e \Delta t - w_e \lVert a_t - a_{t-1}\rVert^2`
    with :math:`A` the vibration amplitude (m, squared in mm) and :math:`e`
    the distance of the beam end from its target (m), named in
    ``info["reward_terms"]``; weights ``reward_weights`` (defaults swing 1.0,
    position 1.0, effort 0.1).

    ## Starting State

    Beam at :math:`\theta = 0`, its base at ``-distance / 2``, the mass at
    rest at the spring's rest length beyond the beam end; the ``x1`` move is
    drawn from ``move_distance`` with a random sign. ``reset(options=...)``
    may fix ``distance`` (m, signed) and ``deflection`` (m, m/s).

    ## Episode End

    Truncation after ``episode_duration`` seconds (10 s: 1000 steps of
    10 ms). Termination with ``info["termination_reason"]``:
    ``"spring_limit"`` when the spring is stretched or compressed by 90 % of
    its rest length, ``"rail_end"`` when ``x1`` leaves ``rail_limits``. The
    rotation stops dead at ``theta_limits`` (end stops). Every step's info
    has ``reward_terms``, ``deflection`` (m) and ``swing_amplitude``: the
    amplitude of the mass's free oscillation relative to the beam end (m,
    exact with damping); ``episode_metrics`` is
    as for the cranes with that amplitude, ``final_position_error`` of the
    beam end (m) and ``effort`` in m/s + rad/s.
    The env truncates itself, whatever ``control_dt``: ``gymnasium.make``
    adds no ``TimeLimit`` and ``spec.max_episode_steps`` is None; the step
    limit is the ``episode_duration`` argument (``episode_duration /
    control_dt`` steps).

    ## Arguments

    | argument | default | range | meaning |
    |---|---|---|---|
    | ``beam_length`` | 2.0 | [0.001, 1000] | L, m |
    | ``mass`` | 1.0 | [0.001, 1e6] | kg |
    | ``stiffness`` | :math:`4\pi^2` = 39.48 | [0.001, 1e9] | N/m (1 Hz) |
    | ``damping`` | 0.0 | >= 0, below critical | N s/m |
    | ``rest_length`` | 1.0 | [0.001, 1000] | m |
    | ``actuated`` | ``("theta",)`` | input names | inputs the policy drives |
    | ``max_speed``, ``max_acceleration`` | 0.5 m/s, 2.0 m/s^2 | drive | ``x1`` drive |
    | ``theta_max_speed``, ``theta_max_acceleration`` | 0.5 rad/s, 2.0 rad/s^2 | drive | ``theta`` |
    | ``drive_time_constant`` | 0.0 s | >= 0, finite | first-order lag of both drives |
    | ``ideal_drive`` | False | bool | velocities follow the commands at once |
    | ``theta_limits`` | (-pi/2, pi/2) | within [-pi/2, pi/2], around 0 | rad |
    | ``move_distance`` | (0.2, 1.0) | 0 <= low <= high <= 1e4 | m |
    | ``rail_limits`` | (-5, 5) | within ±1e4, low < high | m |
    | ``physics_dt``, ``control_dt`` | 0.001 s, 0.01 s | dt | substep, control step |
    | ``episode_duration`` | 10.0 | > 0, finite | s |
    | ``settle_tolerance`` | 0.001 | > 0, finite | m |
    | ``reward_weights`` | see Rewards | each in [0, 1e6] | |
    | ``render_mode`` | None | | ``"rgb_array"`` (numpy, no pygame) |

    Drive: top speeds in [0.001, 100] (m/s or rad/s), acceleration limits in
    [0.001, 1e4] (m/s^2 or rad/s^2) or inf. Dt: ``physics_dt`` in [1e-6, 0.1]
    s, ``control_dt`` in (0, 10] s, a whole multiple of ``physics_dt``, at
    most 10000 substeps, and ``physics_dt`` must resolve the mode:
    ``natural_frequency * physics_dt <= 1``. Numbers are ``int`` or ``float``
    (numpy ones too), flags ``bool``. Invalid values (of the wrong type, or
    outside the ranges) raise ``ValueError`` naming the argument; an unknown
    keyword raises ``TypeError``. ``reset`` options as for
    ``TwoMassSpringDamper-v0`` (``distance`` within the rail).

    Rendering: ``render_mode="rgb_array"`` returns 600 x 200 RGB frames drawn
    with numpy alone (no pygame): the base on its rail and the mass (positions to scale, with
    a scale bar; heights schematic), the beam at its angle, the spring and
    the targets, labelled; ``metadata["render_fps"]`` is
    the control rate 1 / ``control_dt``. The header shows the time, the
    spring deflection and ``env.unwrapped.render_label``, a name for the
    active policy (None, the default, shows none):
    ``env.unwrapped.render_label = "MI-ZV"``.

    ## Version History

    * v0: initial release.

    Examples
    --------
    >>> import gymnasium as gym
    >>> import crane_envs
    >>> env = gym.make("crane_envs/BeamSpringMass-v0")
    >>> obs, info = env.reset(seed=0)
    >>> obs, reward, terminated, truncated, info = env.step(env.unwrapped.raw_reference_action())
    >>> env.unwrapped.modal_model().input_gains.tolist()
    [[-1.0, 2.0]]
    """

    config: BeamSpringMassConfig
    DEFAULTS: ClassVar[DrivenEnvArgs] = {**SpringEnv.DEFAULTS, **DRIVE_DEFAULTS}

    def __init__(
        self,
        *,
        beam_length: float = 2.0,
        mass: float = 1.0,
        stiffness: float = 4.0 * math.pi**2,
        damping: float = 0.0,
        rest_length: float = 1.0,
        actuated: Sequence[str] = ("theta",),
        move_distance: Sequence[float] = (0.2, 1.0),
        rail_limits: Sequence[float] = (-5.0, 5.0),
        max_speed: float = 0.5,
        max_acceleration: float = 2.0,
        theta_max_speed: float = 0.5,
        theta_max_acceleration: float = 2.0,
        theta_limits: Sequence[float] = (-0.5 * math.pi, 0.5 * math.pi),
        **settings: Unpack[DrivenEnvArgs],
    ) -> None:
        super().__init__(**settings)
        self.config = BeamSpringMassConfig(
            physics_dt=self.physics_dt,
            beam_length=beam_length,
            mass=mass,
            stiffness=stiffness,
            damping=damping,
            rest_length=rest_length,
            x1=self._drive("", max_speed, max_acceleration),
            theta=self._drive("theta_", theta_max_speed, theta_max_acceleration, "rad"),
            theta_limits=theta_limits,  # type: ignore[arg-type]
        )
        self.move_distance = distance_range("move_distance", move_distance)
        rlo, rhi = interval(
            "rail_limits", rail_limits, -MAX_POSITION, MAX_POSITION, strict=True, unit="m"
        )
        half = 0.5 * self.move_distance[1]
        if not (rlo < -half and half < rhi):
            raise ValueError(
                f"move_distance {move_distance!r} does not fit within rail_limits {rail_limits!r}"
            )
        self.rail_limits = (rlo, rhi)
        cfg = self.config
        self._set_inputs(
            BEAM_INPUTS,
            actuated,
            {"x1": cfg.x1, "theta": cfg.theta},
            (
                *(f"{n}.{q}" for n in BEAM_INPUTS for q in ("error", "velocity", "reference")),
                "mass.error",
                "mass.velocity",
                "deflection",
                "deflection_rate",
            ),
        )
        self.model: BeamSpringMassModel | None = None
        self._end_target = 0.0
        self._mass_target = 0.0

    # ---------------------------------------------------------------- build
    def _build(self, options: Mapping[str, Any]) -> None:
        d = self._move_distance(options, self.rail_limits, 0.0, "rail_limits")
        x0 = -0.5 * d
        self.model = BeamSpringMassModel(self.config, x0, options.get("deflection"))
        self._references = [
            PulseReference(d, self.config.x1.max_speed, self.control_dt),
            PulseReference(0.0, self.config.theta.max_speed, self.control_dt),
        ]
        self._targets = [x0 + d, 0.0]
        self._end_target = x0 + d
        self._mass_target = self.model.mass_position + d

    # --------------------------------------------------------------- physics
    def modal_model(self) -> ModalModel:
        """Return the mode linearized at the current beam angle (nominal before ``reset``).

        Deflection in m; gains per unit actuator acceleration, ``[-1, L cos(theta)]``.
        """
        if self.model is None:
            return self.config.modal_model()
        return self.model.modal_model()

    def _state_values(self) -> list[float]:
        m = self.model
        assert m is not None
        refs = self._reference_values()
        d0, d1 = m._drive_list
        q, qd = m.deflection
        return [
            self._targets[0] - d0.position, d0.velocity, refs[0],
            self._targets[1] - d1.position, d1.velocity, refs[1],
            self._mass_target - m.mass_position, m.mass_velocity, q, qd,
        ]  # fmt: skip

    def _limit_reason(self) -> str | None:
        m = self.model
        assert m is not None
        if not within(self.rail_limits, m.drives["x1"].position):
            return "rail_end"
        return None

    def _position_error(self) -> float:
        assert self.model is not None
        return abs(self.model.beam_end - self._end_target)

    def _scene(self) -> dict[str, Any]:
        m = self.model
        assert m is not None
        x1, e, x3 = m.drives["x1"].position, m.beam_end, m.mass_position
        ref: Any = self._references[0]  # a distance of its own
        d = ref.distance
        tb, tm = self._targets[0], self._mass_target
        pad = 0.2 * self.config.rest_length  # room for the vibration
        return {
            "kind": "beam",
            "extent": (min(tb - d, tb) - pad, max(tm - d, tm) + pad),
            "bodies": (x1, e, x3),
            "base": x1,
            "end": e,
            "theta": m.drives["theta"].position,
            "mass": x3,
            "mass_start": tm - d,
            "targets": (tb, tm),
            "time": self._time,
            "deflection": m.deflection[0],
            "swing": self._swing(),
        }
