"""``crane_envs/TwoMassSpringDamper-v0``: the two-mass-spring-damper of Vaughan & Singhose (Fig. 6).

The env (:class:`TwoMassSpringDamperEnv`, on the shared
:class:`~crane_envs.envs.spring.SpringEnv`) over the pymunk model of
:mod:`crane_envs.physics.two_mass`, and its raw reference: the bang-coast-bang
force that moves the masses from rest to rest (:class:`BangCoastBangReference`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from crane_envs.checks import SPEED_RANGE, distance_range, real
from crane_envs.envs.base import within
from crane_envs.envs.spring import SPRING_LIMIT, SpringEnv
from crane_envs.modal import ModalModel
from crane_envs.physics.two_mass import (
    ONE_HZ_STIFFNESS,
    TWO_MASS_INPUTS,
    TwoMassConfig,
    TwoMassModel,
    force_input_spec,
)

if TYPE_CHECKING:
    from typing_extensions import Unpack

    from crane_envs.envs.base import EnvArgs

__all__ = ["BangCoastBangReference", "TwoMassSpringDamperEnv"]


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


class TwoMassSpringDamperEnv(SpringEnv):
    r"""Move two masses joined by a spring without leaving them vibrating (the paper's Fig. 6).

    ## Description

    The two-mass-spring-damper of Vaughan & Singhose's multi-input shaping
    paper (Fig. 6): masses :math:`M_1` and :math:`M_2` on a frictionless line,
    joined by a spring :math:`k` and a damper :math:`c`, pymunk bodies and a
    :class:`~pymunk.DampedSpring` (:mod:`crane_envs.physics.two_mass`). Two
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
    is the force (:func:`crane_envs.physics.two_mass.force_input_spec`):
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
    The env truncates itself, whatever ``control_dt``: ``gymnasium.make``
    adds no ``TimeLimit`` and ``spec.max_episode_steps`` is None; the step
    limit is the ``episode_duration`` argument (``episode_duration /
    control_dt`` steps).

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

    Rendering: ``render_mode="rgb_array"`` returns 600 x 200 RGB frames drawn
    with numpy alone (no pygame): the masses on their track (positions to
    scale, with a scale bar), the spring (and damper), the force inputs as
    arrows and the masses' targets, labelled; ``metadata["render_fps"]`` is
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
    >>> env = gym.make("crane_envs/TwoMassSpringDamper-v0")
    >>> obs, info = env.reset(seed=0, options={"distance": 0.75})
    >>> obs, reward, terminated, truncated, info = env.step(env.unwrapped.raw_reference_action())
    >>> round(float(env.unwrapped.modal_model().frequencies_hz[0]), 6)
    1.0
    """

    config: TwoMassConfig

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
        **settings: Unpack[EnvArgs],
    ) -> None:
        super().__init__(**settings)
        self.config = TwoMassConfig(
            mass1=mass1,
            mass2=mass2,
            stiffness=stiffness,
            damping=damping,
            physics_dt=self.physics_dt,
            rest_length=rest_length,
            u2_on=u2_on,
            max_force=max_force,
            track_limits=track_limits,  # type: ignore[arg-type]
        )
        self.max_speed = real("max_speed", max_speed, *SPEED_RANGE, unit="m/s")
        self.move_distance = distance_range("move_distance", move_distance)
        lo, hi = self.config.track_limits
        # a mass can be (1 + 0.9) L0 from the centre of mass before the spring limit
        reach = 0.5 * self.move_distance[1] + (1.0 + SPRING_LIMIT) * self.config.rest_length
        if not (lo < -reach and reach < hi):
            raise ValueError(
                f"move_distance {move_distance!r} does not fit within track_limits "
                f"{track_limits!r} with the masses {rest_length!r} m apart"
            )
        spec = force_input_spec(max_force)
        self._set_inputs(
            TWO_MASS_INPUTS,
            actuated,
            {"u1": spec, "u2": spec},
            (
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
            ),
        )
        self.model: TwoMassModel | None = None
        self._center_target = 0.0

    # ---------------------------------------------------------------- build
    def _build(self, options: Mapping[str, Any]) -> None:
        cfg = self.config
        margin = (1.0 + SPRING_LIMIT) * cfg.rest_length
        d = self._move_distance(options, cfg.track_limits, margin, "track_limits")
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
    def modal_model(self) -> ModalModel:
        """Return the vibratory mode (see the env card): deflection in m, gains in m/s^2 per N."""
        return self.config.modal_model()

    def _state_values(self) -> list[float]:
        m = self.model
        assert m is not None
        refs = self._reference_values()
        (x1, x2), (v1, v2) = m.positions, m.velocities
        q, qd = m.deflection
        return [
            refs[0], m.forces[0], refs[1], m.forces[1],
            self._targets[0] - x1, self._targets[1] - x2, v1, v2, q, qd,
        ]  # fmt: skip

    def _limit_reason(self) -> str | None:
        m = self.model
        assert m is not None
        if not within(self.config.track_limits, *m.positions):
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

    def _scene(self) -> dict[str, Any]:
        m = self.model
        assert m is not None
        cfg = self.config
        x1, x2 = m.positions
        t1, t2 = self._targets
        ref: Any = self._references[0]  # a distance of its own
        d = ref.distance
        fmax = cfg.max_force
        on = (0, 0 if cfg.u2_on == "M1" else 1)
        pad = 0.2 * cfg.rest_length  # room for the vibration
        return {
            "kind": "two_mass",
            "extent": (min(t1 - d, t1) - pad, max(t2 - d, t2) + pad),
            "bodies": (x1, x2),
            "masses": [(x1, "M1"), (x2, "M2")],
            "targets": [t1, t2],
            "forces": [(on[i], m.forces[i] / fmax, name) for i, name in enumerate(("u1", "u2"))],
            "damper": cfg.damping > 0.0,
            "time": self._time,
            "deflection": m.deflection[0],
            "swing": self._swing(),
        }
