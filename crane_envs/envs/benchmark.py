"""The seed paper's benchmark models as envs: ``TwoMassSpringDamper-v0`` and ``BeamSpringMass-v0``.

Both are built on :class:`crane_envs.envs.base.CraneEnv` (template step, raw
reference, metrics) with the pymunk models of
:mod:`crane_envs.physics.benchmark`. Their swing is a length: the amplitude
of the vibration in metres.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from crane_envs.envs.base import CraneEnv, PulseReference
from crane_envs.envs.planar import _option, _range
from crane_envs.modal import ModalModel
from crane_envs.physics.benchmark import (
    BEAM_INPUTS,
    ONE_HZ_STIFFNESS,
    TWO_MASS_INPUTS,
    BeamSpringMassConfig,
    BeamSpringMassModel,
    TwoMassConfig,
    TwoMassModel,
    force_input_spec,
)
from crane_envs.physics.checks import MAX_POSITION, SPEED_RANGE, interval, real
from crane_envs.physics.drives import drive_spec

__all__ = ["BangCoastBangReference", "BeamSpringMassEnv", "TwoMassSpringDamperEnv"]

_SPRING_LIMIT = 0.9
"""Fraction of the rest length the spring may be compressed or stretched by."""


class BangCoastBangReference:
    r"""Raw force command that moves a rigid mass from rest to rest: bang, coast, bang.

    The force is :math:`+F` for :math:`\tau`, zero for :math:`t_c`, then
    :math:`-F` for :math:`\tau` (signs flipped for a negative distance); the
    rigid mass :math:`M` then travels :math:`F\tau(\tau + t_c)/M`. The bang
    lasts what reaches ``max_speed`` at full force, :math:`\tau = M v / F_{max}`
    (or :math:`\sqrt{|d| M / F_{max}}` for a short move, with no coast), both
    phases rounded up to whole control steps, and :math:`F \le F_{max}` is
    then set to cover exactly ``distance``. Same interface as
    :class:`~crane_envs.envs.base.PulseReference` (``mean_velocity`` is the
    mean force here).

    Parameters
    ----------
    distance : float
        Move distance, m (signed).
    total_mass : float
        Mass moved, kg, > 0.
    max_force : float
        Force limit, N, > 0.
    max_speed : float
        Top speed of the move, m/s, > 0.
    control_dt : float
        Control step, s, > 0.
    """

    __slots__ = ("_edges", "bang_time", "coast_time", "distance", "duration", "force")

    def __init__(
        self,
        distance: float,
        total_mass: float,
        max_force: float,
        max_speed: float,
        control_dt: float,
    ) -> None:
        d = float(distance)
        mass, fmax, dt = float(total_mass), float(max_force), float(control_dt)
        self.distance = d
        if d == 0.0:
            n_bang = n_coast = 0
            force = 0.0
        else:
            tau = mass * max_speed / fmax
            if abs(d) < fmax * tau * tau / mass:  # triangular: top speed not reached
                tau = math.sqrt(abs(d) * mass / fmax)
            n_bang = max(1, math.ceil(tau / dt - 1e-9))
            tau = n_bang * dt
            coast = abs(d) * mass / (fmax * tau) - tau
            n_coast = max(0, math.ceil(coast / dt - 1e-9))
            force = math.copysign(abs(d) * mass / (tau * (tau + n_coast * dt)), d)
        self.force = force
        """Bang level F (N, signed)."""
        self.bang_time = n_bang * dt
        """Duration of each bang (s)."""
        self.coast_time = n_coast * dt
        """Duration of the coast (s)."""
        # phase boundaries as whole steps times dt, as the env's clock counts time
        self._edges = (n_bang * dt, (n_bang + n_coast) * dt, (2 * n_bang + n_coast) * dt)
        self.duration = self._edges[2]

    def mean_velocity(self, t0: float, t1: float) -> float:
        """Mean force over ``[t0, t1]``, N (the name is the base env's interface)."""
        if self.force == 0.0:
            return 0.0
        a, b, c = self._edges
        up = min(t1, a) - max(t0, 0.0)
        down = min(t1, c) - max(t0, b)
        span = t1 - t0
        tol = 1e-9 * span
        return self.force * ((up if up > tol else 0.0) - (down if down > tol else 0.0)) / span

    def remaining(self, t: float) -> float:
        """Time left in the reference at ``t`` (s)."""
        return max(self.duration - t, 0.0)


class _ZeroReference:
    """The raw reference of an input that holds still (zero)."""

    __slots__ = ("duration",)

    def __init__(self) -> None:
        self.duration = 0.0

    def mean_velocity(self, t0: float, t1: float) -> float:
        return 0.0


# --------------------------------------------------------------------------- rendering


def _draw(scene: Mapping[str, Any], width: int = 600, height: int = 200) -> np.ndarray:
    """Draw a 1-D scene (numpy only): boxes on a line, springs between, a target mark."""
    img = np.full((height, width, 3), 255, dtype=np.uint8)
    lo, hi = scene["limits"]
    y0 = height // 2

    def px(x: float) -> int:
        return round((x - lo) / (hi - lo) * (width - 1))

    img[y0 + 21 : y0 + 23, :] = (120, 120, 120)  # the line
    tx = px(scene["target"])
    img[y0 + 24 : y0 + 40, max(tx - 1, 0) : tx + 2] = (200, 40, 40)
    for a, b in scene["springs"]:
        xa, xb = sorted((px(a), px(b)))
        img[y0 - 1 : y0 + 2, max(xa, 0) : max(min(xb, width), 0)] = (30, 30, 30)
    for x, half in scene["boxes"]:
        c = px(x)
        w = max(3, int(half / (hi - lo) * width))
        img[y0 - 20 : y0 + 21, max(c - w, 0) : max(min(c + w, width), 0)] = (40, 90, 200)
    for x in scene.get("beams", ()):
        c = px(x)
        img[y0 - 40 : y0 + 21, max(c - 2, 0) : max(min(c + 3, width), 0)] = (60, 160, 60)
    return img


class _LineEnv(CraneEnv):
    """What the two benchmark envs share: swing in metres, a numpy renderer."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}  # noqa: RUF012
    SWING_REWARD_SCALE = 1000.0  # the swing reward squares millimetres

    RESET_OPTIONS = frozenset(("distance", "deflection"))

    def render(self) -> np.ndarray | None:
        """Return an (H, W, 3) uint8 image of the scene (``rgb_array``; numpy, no pygame)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode= to make()")
            return None
        return _draw(self._scene())

    def close(self) -> None:
        """Nothing to close (the renderer holds no window)."""


# --------------------------------------------------------------------------- two masses


class TwoMassSpringDamperEnv(_LineEnv):
    r"""Move two masses joined by a spring without leaving them vibrating (seed Fig. 6).

    ## Description

    The two-mass-spring-damper of Vaughan & Singhose's multi-input shaping
    paper (Fig. 6): masses :math:`M_1` and :math:`M_2` on a frictionless line,
    joined by a spring :math:`k` and a damper :math:`c`, pymunk bodies and a
    :class:`~pymunk.DampedSpring` (:mod:`crane_envs.physics.benchmark`). Two
    force inputs, ``u1`` and ``u2`` (N), both act on :math:`M_1` by default,
    so they excite the vibratory mode identically, as the paper has it;
    ``u2_on="M2"`` puts ``u2`` on the other mass (its modal gain then has the
    opposite sign, and the multi-input scaling follows it). At reset a move
    is drawn with the operator's *raw reference*: for ``u1`` a bang-coast-bang
    force (:class:`BangCoastBangReference`, +F, coast, -F) that moves the
    masses from rest to rest; ``u2``'s is zero. The policy drives the inputs
    in ``actuated`` (default ``u2``, the paper's compensating input; ``u1``
    then follows its bang-coast-bang reference, unshaped). The default mode
    is at 1 Hz, undamped.

    The force inputs are modelled as ideal "drives" whose commanded quantity
    is the force (:func:`crane_envs.physics.benchmark.force_input_spec`):
    ``max_speeds`` and ``drive_specs`` give the force limit (N) where the
    cranes give speeds, and ``raw_reference`` forces (N).
    ``modal_model()`` has the spring deflection :math:`x_2 - x_1 - L_0` (m) as
    modal coordinate, :math:`\omega = \sqrt{k(1/M_1 + 1/M_2)}`,
    :math:`\zeta = c/(2\mu\omega)` and gains per newton (m/s^2 per N):
    :math:`-1/M_1` for a force on :math:`M_1`, :math:`+1/M_2` on :math:`M_2`.

    ## Action Space

    ``Box(-1, 1, (len(actuated),), float32)``: each actuated input's force as
    a fraction of ``max_force``. Actions outside [-1, 1] are clipped (counted
    in ``episode_metrics["clipped_steps"]``); a non-finite action, or one
    that is not an array (or list) of real numbers of shape
    ``(len(actuated),)``, raises ``ValueError`` and leaves the state
    unchanged.

    ## Observation Space

    ``Box(-inf, inf, (n,), float32)``, named by ``observation_names``:

    | entry | unit |
    |---|---|
    | ``u1.reference``: raw reference over the coming step | N |
    | ``u1.force``: force applied over the last step | N |
    | ``u2.reference``, ``u2.force`` | N |
    | ``m1.error``, ``m2.error``: target minus position of each mass | m |
    | ``m1.velocity``, ``m2.velocity`` | m/s |
    | ``deflection`` :math:`x_2 - x_1 - L_0`, ``deflection_rate`` | m, m/s |
    | ``time``, ``reference_time_left`` | s |
    | ``<input>.previous_action`` per actuated input | 1 |

    ## Rewards

    Per step of ``control_dt`` seconds, the sum of the named terms in
    ``info["reward_terms"]``:

    .. math::

        r = -w_s\, (1000 A)^2\, \Delta t - w_p\, e\, \Delta t
            - w_e \lVert a_t - a_{t-1} \rVert^2

    with :math:`A` the vibration amplitude (m; squared in mm), :math:`e` the
    distance of the centre of mass from its target (m) and :math:`a` the
    action. Weights ``reward_weights`` (defaults swing 1.0, position 1.0,
    effort 0.1).

    ## Starting State

    Both masses at rest, the spring at its rest length, the centre of mass
    at ``-distance / 2``, its target at ``+distance / 2``; the distance is
    drawn from ``move_distance`` with a random sign. ``reset(options=...)``
    may fix ``distance`` (m, signed) and ``deflection`` (initial spring
    deflection and rate, m and m/s).

    ## Episode End

    Truncation after ``episode_duration`` seconds (10 s: 1000 steps of
    10 ms). Termination with ``info["termination_reason"]``:
    ``"spring_limit"`` when the spring is stretched or compressed by 90 % of
    its rest length, ``"track_end"`` when a mass leaves ``track_limits``.
    Every step's info has ``reward_terms``, ``deflection`` (the spring
    deflection, m) and ``swing_amplitude``: the amplitude of :math:`x_2`'s
    oscillation about the centre of mass (m), :math:`M_1/(M_1+M_2)` times the
    amplitude of the spring's free oscillation through the current state
    (exact with damping); on the last step ``info["episode_metrics"]`` is as
    for the cranes with that amplitude (``residual_swing``, ``peak_swing`` in
    m), ``final_position_error`` of the centre of mass (m) and ``effort`` the
    total variation of the forces (N). The masses count as at rest when the
    raw reference has ended and both forces are zero.

    ## Arguments

    | argument | default | range | meaning |
    |---|---|---|---|
    | ``mass1``, ``mass2`` | 1.0, 1.0 | [0.001, 1e6] | kg |
    | ``stiffness`` | :math:`2\pi^2` = 19.74 | [0.001, 1e9] | N/m (the mode at 1 Hz) |
    | ``damping`` | 0.0 | >= 0, below critical | N s/m |
    | ``rest_length`` | 1.0 | [0.001, 1000] | m |
    | ``u2_on`` | ``"M1"`` | ``"M1"`` or ``"M2"`` | the mass ``u2`` pushes |
    | ``actuated`` | ``("u2",)`` | input names | inputs the policy drives |
    | ``max_force`` | 2.0 | [0.001, 1e9] | force limit of each input, N |
    | ``max_speed`` | 0.5 | [0.001, 100] | raw move's top speed, m/s (bang M v / F = 0.5 s) |
    | ``move_distance`` | (0.5, 1.5) | 0 <= low <= high <= 1e4 | m |
    | ``track_limits`` | (-5, 5) | within ±1e4, low < high | m |
    | ``physics_dt``, ``control_dt`` | 0.001 s, 0.01 s | dt | substep, control step |
    | ``episode_duration`` | 10.0 | > 0, finite | s |
    | ``settle_tolerance`` | 0.001 | > 0, finite | settling threshold, m |
    | ``reward_weights`` | see Rewards | each in [0, 1e6] | |
    | ``render_mode`` | None | | ``"rgb_array"`` (numpy, no pygame) |

    Drive: top speeds in [0.001, 100] (m/s or rad/s), acceleration limits in
    [0.001, 1e4] (m/s^2 or rad/s^2) or inf. Dt: ``physics_dt`` in [1e-6, 0.1]
    s, ``control_dt`` in (0, 10] s, a whole multiple of ``physics_dt``, at
    most 10000 substeps, and ``physics_dt`` must resolve the mode:
    ``natural_frequency * physics_dt <= 1`` (the leapfrog scheme is unstable
    beyond 2). Numbers are ``int`` or ``float`` (numpy ones too). Invalid
    values (of the wrong type, or outside the ranges) raise ``ValueError``
    naming the argument; an unknown keyword raises ``TypeError``. ``reset``
    options: ``distance`` keeping the masses on the track, ``deflection`` two
    finite numbers with :math:`|q| <` ``rest_length`` and :math:`|\dot q| \le`
    1000 m/s.

    ## Version History

    * v0: initial release.

    Examples
    --------
    >>> import gymnasium as gym
    >>> import crane_envs
    >>> env = gym.make("crane_envs/TwoMassSpringDamper-v0")
    >>> obs, info = env.reset(seed=0, options={"distance": 0.75})
    >>> obs, reward, terminated, truncated, info = env.step(env.unwrapped.raw_reference_action())
    >>> round(float(env.unwrapped.modal_model().frequencies_hz[0]), 6)
    1.0
    """

    def __init__(
        self,
        *,
        mass1: float = 1.0,
        mass2: float = 1.0,
        stiffness: float = ONE_HZ_STIFFNESS,
        damping: float = 0.0,
        rest_length: float = 1.0,
        u2_on: str = "M1",
        actuated: Sequence[str] = ("u2",),
        max_force: float = 2.0,
        max_speed: float = 0.5,
        move_distance: Sequence[float] = (0.5, 1.5),
        track_limits: Sequence[float] = (-5.0, 5.0),
        physics_dt: float = 0.001,
        control_dt: float = 0.01,
        episode_duration: float = 10.0,
        settle_tolerance: float = 0.001,
        reward_weights: Mapping[str, float] | None = None,
        render_mode: str | None = None,
    ) -> None:
        self.config = TwoMassConfig(
            mass1=mass1,
            mass2=mass2,
            stiffness=stiffness,
            damping=damping,
            rest_length=rest_length,
            u2_on=u2_on,
            max_force=max_force,
            physics_dt=physics_dt,
            track_limits=track_limits,  # type: ignore[arg-type]
        )
        self.max_speed = real("max_speed", max_speed, *SPEED_RANGE, unit="m/s")
        self.move_distance = _range("move_distance", move_distance)
        lo, hi = self.config.track_limits
        # a mass can be (1 + 0.9) L0 from the centre of mass before the spring limit
        reach = 0.5 * self.move_distance[1] + (1.0 + _SPRING_LIMIT) * self.config.rest_length
        if not (lo < -reach and reach < hi):
            raise ValueError(
                f"move_distance {move_distance!r} does not fit within track_limits "
                f"{track_limits!r} with the masses {rest_length!r} m apart"
            )
        spec = force_input_spec(max_force)
        super().__init__(
            input_names=TWO_MASS_INPUTS,
            actuated=actuated,
            drive_specs={"u1": spec, "u2": spec},
            physics_dt=physics_dt,
            control_dt=control_dt,
            episode_duration=episode_duration,
            reward_weights=reward_weights,
            settle_tolerance=settle_tolerance,
            render_mode=render_mode,
        )
        self.observation_names: tuple[str, ...] = (
            "u1.reference",
            "u1.force",
            "u2.reference",
            "u2.force",
            "m1.error",
            "m2.error",
            "m1.velocity",
            "m2.velocity",
            "deflection",
            "deflection_rate",
            "time",
            "reference_time_left",
            *(f"{a}.previous_action" for a in self.actuated),
        )
        """Name of each observation entry."""
        self.observation_space = self._observation_box()
        self.model: TwoMassModel | None = None
        self._center_target = 0.0

    # ---------------------------------------------------------------- build
    def _build(self, options: Mapping[str, Any]) -> None:
        cfg = self.config
        rng = self.np_random
        if "distance" in options:
            d = _option("distance", options["distance"], "m")
            lo, hi = cfg.track_limits
            reach = 0.5 * abs(d) + (1.0 + _SPRING_LIMIT) * cfg.rest_length
            if not (lo < -reach and reach < hi):
                raise ValueError(f"options['distance'] must fit within track_limits, got {d!r}")
        else:
            d = float(rng.uniform(*self.move_distance)) * (1.0 if rng.random() < 0.5 else -1.0)
        self.model = TwoMassModel(cfg, -0.5 * d, options.get("deflection"))
        self._references = [
            BangCoastBangReference(
                d, cfg.total_mass, cfg.max_force, self.max_speed, self.control_dt
            ),
            _ZeroReference(),
        ]
        x1, x2 = self.model.positions
        self._targets = [x1 + d, x2 + d]
        self._center_target = 0.5 * d

    # --------------------------------------------------------------- physics
    def _simulate(self, commands: list[float]) -> None:
        assert self.model is not None
        self.model.set_commands(commands)
        self.model.step(self.n_substeps)

    def modal_model(self) -> ModalModel:
        """Return the vibratory mode (see the env card): deflection in m, gains in m/s^2 per N."""
        return self.config.modal_model()

    def _swing(self) -> float:
        assert self.model is not None
        return self.model.vibration_amplitude()

    def _observation_values(self) -> list[float]:
        m = self.model
        assert m is not None
        refs = self._reference_values()
        (x1, x2), (v1, v2) = m.positions, m.velocities
        q, qd = m.deflection
        t0 = self._time
        obs = [
            refs[0], m.forces[0], refs[1], m.forces[1],
            self._targets[0] - x1, self._targets[1] - x2, v1, v2,
            q, qd, t0, max(self._reference_duration - t0, 0.0),
        ]  # fmt: skip
        obs += self._last_action
        return obs

    def _termination_reason(self) -> str | None:
        m = self.model
        assert m is not None
        if abs(m.deflection[0]) >= _SPRING_LIMIT * self.config.rest_length:
            return "spring_limit"
        lo, hi = self.config.track_limits
        x1, x2 = m.positions
        if not (lo <= x1 <= hi and lo <= x2 <= hi):
            return "track_end"
        return None

    def _position_error(self) -> float:
        assert self.model is not None
        return abs(self.model.center_of_mass - self._center_target)

    def _drives_still(self) -> bool:
        assert self.model is not None
        f = self.model.forces
        return f[0] == 0.0 and f[1] == 0.0

    def _drive_effort(self) -> float:
        assert self.model is not None
        return self.model.force_variation

    def _step_info(self, info: dict[str, Any]) -> None:
        assert self.model is not None
        info["deflection"] = self.model.deflection[0]

    def _scene(self) -> dict[str, Any]:
        m = self.model
        assert m is not None
        x1, x2 = m.positions
        return {
            "limits": self.config.track_limits,
            "boxes": [(x1, 0.1), (x2, 0.1)],
            "springs": [(x1, x2)],
            "target": self._targets[1],
        }


# --------------------------------------------------------------------------- beam


class BeamSpringMassEnv(_LineEnv):
    r"""Move a spring-mass with a translating and rotating beam without leaving it vibrating.

    ## Description

    The beam-spring-mass model of Vaughan & Singhose's multi-input shaping
    paper (Fig. 8, eqs. 2-3): a massless beam of length :math:`L` whose base
    translates by ``x1`` and which rotates by ``theta``; a spring :math:`k`
    from the beam end, at :math:`x_1 - L\sin\theta`, to a mass :math:`m` that
    only translates (:math:`x_3`). The beam end is a kinematic pymunk body,
    the mass a dynamic one, the spring a :class:`~pymunk.DampedSpring`
    (:mod:`crane_envs.physics.benchmark`). The two inputs excite the mode
    unequally: ``modal_model()`` has the spring deflection
    :math:`x_3 - e - L_0` (m) as modal coordinate and, per unit actuator
    acceleration, gains :math:`-1` for ``x1`` and :math:`+L\cos\theta` (m per
    rad) for ``theta``, whose ratio at :math:`\theta = 0` is the seed's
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

    def __init__(
        self,
        *,
        beam_length: float = 2.0,
        mass: float = 1.0,
        stiffness: float = 4.0 * math.pi**2,
        damping: float = 0.0,
        rest_length: float = 1.0,
        actuated: Sequence[str] = ("theta",),
        max_speed: float = 0.5,
        max_acceleration: float = 2.0,
        theta_max_speed: float = 0.5,
        theta_max_acceleration: float = 2.0,
        drive_time_constant: float = 0.0,
        ideal_drive: bool = False,
        theta_limits: Sequence[float] = (-0.5 * math.pi, 0.5 * math.pi),
        move_distance: Sequence[float] = (0.2, 1.0),
        rail_limits: Sequence[float] = (-5.0, 5.0),
        physics_dt: float = 0.001,
        control_dt: float = 0.01,
        episode_duration: float = 10.0,
        settle_tolerance: float = 0.001,
        reward_weights: Mapping[str, float] | None = None,
        render_mode: str | None = None,
    ) -> None:
        tau, ideal = ("drive_time_constant", drive_time_constant), ("ideal_drive", ideal_drive)
        self.config = BeamSpringMassConfig(
            beam_length=beam_length,
            mass=mass,
            stiffness=stiffness,
            damping=damping,
            rest_length=rest_length,
            physics_dt=physics_dt,
            x1=drive_spec(
                ("max_speed", max_speed), ("max_acceleration", max_acceleration), tau, ideal
            ),
            theta=drive_spec(
                ("theta_max_speed", theta_max_speed),
                ("theta_max_acceleration", theta_max_acceleration),
                tau,
                ideal,
                "rad",
            ),
            theta_limits=theta_limits,  # type: ignore[arg-type]
        )
        self.move_distance = _range("move_distance", move_distance)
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
        super().__init__(
            input_names=BEAM_INPUTS,
            actuated=actuated,
            drive_specs={"x1": cfg.x1, "theta": cfg.theta},
            physics_dt=physics_dt,
            control_dt=control_dt,
            episode_duration=episode_duration,
            reward_weights=reward_weights,
            settle_tolerance=settle_tolerance,
            render_mode=render_mode,
        )
        self.observation_names: tuple[str, ...] = (
            *(f"{n}.{q}" for n in BEAM_INPUTS for q in ("error", "velocity", "reference")),
            "mass.error",
            "mass.velocity",
            "deflection",
            "deflection_rate",
            "time",
            "reference_time_left",
            *(f"{a}.previous_action" for a in self.actuated),
        )
        """Name of each observation entry."""
        self.observation_space = self._observation_box()
        self.model: BeamSpringMassModel | None = None
        self._end_target = 0.0
        self._mass_target = 0.0

    # ---------------------------------------------------------------- build
    def _build(self, options: Mapping[str, Any]) -> None:
        rng = self.np_random
        rlo, rhi = self.rail_limits
        if "distance" in options:
            d = _option("distance", options["distance"], "m")
            if not (rlo < -0.5 * abs(d) and 0.5 * abs(d) < rhi):
                raise ValueError(f"options['distance'] must fit within rail_limits, got {d!r}")
        else:
            d = float(rng.uniform(*self.move_distance)) * (1.0 if rng.random() < 0.5 else -1.0)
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
    def _simulate(self, commands: list[float]) -> None:
        assert self.model is not None
        self.model.set_commands(commands)
        self.model.step(self.n_substeps)

    def modal_model(self) -> ModalModel:
        """Return the mode linearized at the current beam angle (nominal before ``reset``).

        Deflection in m; gains per unit actuator acceleration, ``[-1, L cos(theta)]``.
        """
        if self.model is None:
            return self.config.modal_model()
        return self.model.modal_model()

    def _swing(self) -> float:
        assert self.model is not None
        return self.model.vibration_amplitude()

    def _observation_values(self) -> list[float]:
        m = self.model
        assert m is not None
        refs = self._reference_values()
        d0, d1 = m._drive_list
        q, qd = m.deflection
        t0 = self._time
        obs = [
            self._targets[0] - d0.position, d0.velocity, refs[0],
            self._targets[1] - d1.position, d1.velocity, refs[1],
            self._mass_target - m.mass_position, m.mass_velocity,
            q, qd, t0, max(self._reference_duration - t0, 0.0),
        ]  # fmt: skip
        obs += self._last_action
        return obs

    def _termination_reason(self) -> str | None:
        m = self.model
        assert m is not None
        if abs(m.deflection[0]) >= _SPRING_LIMIT * self.config.rest_length:
            return "spring_limit"
        lo, hi = self.rail_limits
        if not lo <= m.drives["x1"].position <= hi:
            return "rail_end"
        return None

    def _position_error(self) -> float:
        assert self.model is not None
        return abs(self.model.beam_end - self._end_target)

    def _step_info(self, info: dict[str, Any]) -> None:
        assert self.model is not None
        info["deflection"] = self.model.deflection[0]

    def _scene(self) -> dict[str, Any]:
        m = self.model
        assert m is not None
        x1, e, x3 = m.drives["x1"].position, m.beam_end, m.mass_position
        return {
            "limits": self.rail_limits,
            "boxes": [(x3, 0.08)],
            "beams": [x1, e],
            "springs": [(e, x3), (x1, e)],
            "target": self._mass_target,
        }
