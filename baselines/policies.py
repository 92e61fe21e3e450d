r"""Open-loop shaped-command policies with stable-baselines3's ``predict`` API.

A policy shapes the operator's raw reference, which every crane env puts in
its observation (the ``<input>.reference`` entries: the raw velocity command
over the coming control step), and returns the shaped velocity commands of the
inputs it drives as the env's normalized action. Shaping is causal: the
command at step :math:`n` is

.. math::

    u_d[n] = \sum_{s} \sum_{(m, w) \in \mathrm{taps}(S_{d \leftarrow s})} w\, r_s[n - m],

where :math:`r_s` is the raw reference of source input :math:`s` and
:math:`S_{d \leftarrow s}` the impulse sequence that carries it to driven input
:math:`d` (in :math:`d`'s units per unit of :math:`s`), with off-grid impulses
split between neighbouring samples (:func:`baselines.reference_commands.sample_taps`).
Single-input shapers route each input's reference to itself; multi-input
shapers route the primary's reference to the secondary too (the paper's Sec. IV).
A driven input with no route follows its own raw reference.

What is shaped (``shape``):

* ``"motion"`` (default): the motion the source's drive makes from its raw
  reference, :math:`r_s[n]` being the drive's mean velocity over step
  :math:`n` (predicted with a replica of the drive, so for an ideal drive it
  is the raw reference itself). A rate-limited drive turns a velocity step
  into a ramp whose length grows with the step, which shifts the phases of a
  shaped command's unequal steps; shaping the drive's own smooth motion
  instead keeps the shaped command within the drive's limits (for shapers
  with positive impulses) so that the drive follows it.
* ``"command"``: the raw reference itself, as the command the operator gives.

Every builder designs its shapers at construction from the modal model of the
env it is given, which must be the **nominal** plant: evaluation on a plant
with other parameters reuses the policy unchanged.

The policies only read ``env.unwrapped``'s ``input_names``, ``actuated``,
``observation_names``, ``max_speeds``, ``drive_specs``, ``drive_replica``,
``control_dt``, ``physics_dt``, ``n_substeps`` and ``modal_model()``; this
module imports neither gymnasium nor crane_envs.
"""

from __future__ import annotations

import copy
import inspect
import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from baselines import multi_input as mi
from baselines.reference_commands import sample_taps
from baselines.shapers import SHAPERS, Shaper, convolve

__all__ = [
    "POLICIES",
    "ShapedCommandPolicy",
    "general_solver_policy",
    "make_policy",
    "mi_zv_policy",
    "mi_zvd_policy",
    "robust_slew_policy",
    "shaper_policy",
    "unshaped_policy",
]

UNIT = Shaper([1.0], [0.0])


def _unwrapped(env: Any) -> Any:
    return getattr(env, "unwrapped", env)


@dataclass(frozen=True)
class _Route:
    source: int  # index into the env's inputs
    taps: tuple[tuple[int, float], ...]


class ShapedCommandPolicy:
    """Shapes raw references into velocity commands, step by step.

    Parameters
    ----------
    env : gymnasium.Env
        The env (or its wrapper) the policy acts in; its unwrapped env gives
        the inputs, the observation layout, the drive speeds and the control
        step.
    routes : mapping of str to mapping of str to Shaper
        ``routes[driven][source]``: the impulse sequence carrying the raw
        reference of ``source`` into the command of ``driven`` (amplitudes in
        the driven input's units per unit of the source's). Every driven input
        must be in ``env.actuated``; actuated inputs not listed follow their
        own raw reference.
    name : str
        Label used in reports.
    shapers : mapping, optional
        The designed shapers, kept for reports (e.g. a ``MultiInputShaper``).
    shape : {"motion", "command"}
        Shape the motion the source drives make from their raw references
        (default) or the raw references themselves (see the module docstring).
    within_speed : bool
        At each episode's start, predict the whole shaped command of the
        move (the raw references are rectangular pulses of the observed
        distances at the top speeds) and scale each driven input's routes
        down where it would exceed its drive's top speed or change faster
        than its acceleration limit allows. Meant for compensating routes: a
        sequence that sums to zero still does after scaling, so the input
        still returns (a route that carries the move itself would fall short
        of its target). Without this (default) such a command is clipped,
        and the clipped part of its motion is lost.

    Notes
    -----
    The policy keeps the raw-reference history of each env of a batch. It
    restarts an env's history when ``episode_start`` says so or when the
    observation's ``time`` entry is 0; steps must then arrive in order.
    Commands beyond a drive's top speed are clipped to the action box.
    """

    def __init__(
        self,
        env: Any,
        routes: Mapping[str, Mapping[str, Shaper]],
        name: str,
        shapers: Any = None,
        shape: str = "motion",
        within_speed: bool = False,
    ) -> None:
        u = _unwrapped(env)
        if shape not in ("motion", "command"):
            raise ValueError(f"shape must be 'motion' or 'command', got {shape!r}")
        self.name = name
        self.shapers = shapers
        self.shape = shape
        self.input_names: tuple[str, ...] = tuple(u.input_names)
        self.actuated: tuple[str, ...] = tuple(u.actuated)
        self.control_dt = float(u.control_dt)
        speeds = u.max_speeds
        self._speed_list = [float(speeds[a]) for a in self.actuated]
        names = list(u.observation_names)
        self._ref_index = [names.index(f"{n}.reference") for n in self.input_names]
        self._time_index = names.index("time")
        unknown = [d for d in routes if d not in self.actuated]
        if unknown:
            raise ValueError(
                f"policy {name!r} drives {unknown}, which the env does not let the policy "
                f"drive; create the env with actuated including {sorted(routes)} "
                f"(it has {list(self.actuated)})"
            )
        self._routes: list[list[_Route]] = []
        depth = 1
        for driven in self.actuated:
            table = routes.get(driven, {driven: UNIT})
            out = []
            for source, shaper in table.items():
                taps = tuple(sample_taps(shaper, self.control_dt))
                depth = max(depth, taps[-1][0] + 1 if taps else 1)
                out.append(_Route(self.input_names.index(source), taps))
            self._routes.append(out)
        self._depth = depth
        self._history: dict[int, tuple[int, list[list[float]]]] = {}
        sources = sorted({r.source for routes_ in self._routes for r in routes_})
        self._sources = sources
        # replicas of the source drives, copied for each episode ("motion")
        self._prototypes = {
            i: u.drive_replica(self.input_names[i])
            for i in sources
            if shape == "motion" and not u.drive_specs[self.input_names[i]].ideal
        }
        self._replicas: dict[int, dict[int, Any]] = {}
        self._physics_dt = float(u.physics_dt)
        self._n_substeps = int(u.n_substeps)
        self.within_speed = bool(within_speed)
        self._scales: dict[int, list[float]] = {}
        self._error_index: list[int] = []
        self._source_speeds: dict[int, float] = {}
        self._driven_dv: list[float] = []
        if self.within_speed:
            missing = [n for n in self.input_names if f"{n}.error" not in names]
            if missing:
                raise ValueError(
                    f"within_speed needs each input's distance to go (<input>.error) in the "
                    f"observation; this env has none for {missing}"
                )
            self._error_index = [names.index(f"{n}.error") for n in self.input_names]
            self._source_speeds = {i: float(speeds[self.input_names[i]]) for i in sources}
            specs = u.drive_specs
            self._driven_dv = [
                math.inf if specs[a].ideal else float(specs[a].max_acceleration) * self.control_dt
                for a in self.actuated
            ]

    def reset(self) -> None:
        """Forget every env's reference history."""
        self._history.clear()
        self._replicas.clear()
        self._scales.clear()

    def move_scales(self, observation: Any) -> list[float]:
        """Each driven input's route scale for the move starting at ``observation`` (``<= 1``).

        The raw reference of every source is the rectangular pulse of its
        observed distance (``<input>.error``) at its top speed; in ``"motion"``
        mode shaped through a replica of its drive, as :meth:`predict` does
        step by step. A scale is 1 where the command stays within the driven
        drive's top speed and its steps within what its acceleration limit
        allows in one control step.
        """
        from crane_envs.envs.base import PulseReference

        if not self.within_speed:
            raise ValueError(f"policy {self.name!r} was built without within_speed=True")
        values = np.asarray(observation, dtype=float).tolist()
        dt = self.control_dt
        pulses = {
            i: PulseReference(values[self._error_index[i]], self._source_speeds[i], dt)
            for i in self._sources
        }
        duration = max((p.duration for p in pulses.values()), default=0.0)
        n_steps = math.ceil(duration / dt + 1e-9) + self._depth + 2
        replicas = {i: copy.copy(d) for i, d in self._prototypes.items()}
        signal = {i: [0.0] * n_steps for i in self._sources}
        for k in range(n_steps):
            for i, pulse in pulses.items():
                ref = pulse.mean_velocity(k * dt, (k + 1) * dt)
                drive = replicas.get(i)
                signal[i][k] = ref if drive is None else self._motion(drive, ref)
        scales = []
        for routes, speed, dv in zip(self._routes, self._speed_list, self._driven_dv, strict=True):
            peak, jump, last = 0.0, 0.0, 0.0
            for k in range(n_steps):
                total = 0.0
                for route in routes:
                    src = signal.get(route.source)
                    if src is None:
                        continue
                    for delay, weight in route.taps:
                        if k >= delay:
                            total += weight * src[k - delay]
                peak = max(peak, abs(total))
                jump = max(jump, abs(total - last))
                last = total
            scale = 1.0 if peak <= speed else speed / peak
            if jump > dv:
                scale = min(scale, dv / jump)
            scales.append(scale)
        return scales

    def _samples(self, env_index: int, refs: list[float], restart: bool) -> None:
        """Turn raw references into the shaped signal (drive motion) in place."""
        if not self._prototypes:
            return
        if restart or env_index not in self._replicas:
            self._replicas[env_index] = {i: copy.copy(d) for i, d in self._prototypes.items()}
        for i, drive in self._replicas[env_index].items():
            refs[i] = self._motion(drive, refs[i])

    def _motion(self, drive: Any, ref: float) -> float:
        """Step a source drive's replica one control step on ``ref``; return its mean velocity."""
        x0 = drive.position
        drive.set_command(ref)
        drive.profile(self._n_substeps, self._physics_dt)
        return (drive.position - x0) / self.control_dt

    def _command(self, env_index: int, obs: NDArray[Any], restart: bool) -> list[float]:
        """Return the normalized command of every driven input for one env's observation.

        The reference history is a ring of ``depth`` rows (one list of floats
        per step, plain Python arithmetic: a step costs a few microseconds);
        row ``k % depth`` holds step ``k``, so a tap of delay ``m`` reads row
        ``(k - m) % depth`` (zeros before the episode's first step).
        """
        values = obs.tolist()
        k = round(values[self._time_index] / self.control_dt)
        refs = [float(values[i]) for i in self._ref_index]
        entry = self._history.get(env_index)
        start = restart or k == 0
        depth = self._depth
        if start or entry is None:
            if k != 0:
                raise ValueError(
                    f"policy {self.name!r} must see its episodes from their start "
                    f"(got an observation at time {k * self.control_dt:g} s first)"
                )
            ring = [[0.0] * len(self.input_names) for _ in range(depth)]
            start = True
        else:
            last, ring = entry
            if k != last + 1:
                raise ValueError(
                    f"policy {self.name!r} got step {k} after step {last}; call predict once "
                    "per step, in order, or pass episode_start"
                )
        if self.within_speed and start:
            self._scales[env_index] = self.move_scales(obs)
        self._samples(env_index, refs, start)
        ring[k % depth] = refs
        self._history[env_index] = (k, ring)
        scales = self._scales.get(env_index) if self.within_speed else None
        cmd = []
        for j, (routes, speed) in enumerate(zip(self._routes, self._speed_list, strict=True)):
            total = 0.0
            for route in routes:
                src = route.source
                for delay, weight in route.taps:
                    total += weight * ring[(k - delay) % depth][src]
            if scales is not None:
                total *= scales[j]
            c = total / speed
            cmd.append(1.0 if c > 1.0 else (-1.0 if c < -1.0 else c))
        return cmd

    def predict(
        self,
        observation: NDArray[Any],
        state: Any = None,
        episode_start: NDArray[np.bool_] | None = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], None]:
        """Return the action for an observation (or a batch of them), as SB3 policies do.

        Parameters
        ----------
        observation : ndarray, shape (n_obs,) or (n_envs, n_obs)
            Observations of the env the policy was built for.
        state : None
            Unused (no recurrent state); returned as None.
        episode_start : array_like of bool, shape (n_envs,), optional
            True where an episode starts (as SB3's vec envs report).
        deterministic : bool
            Unused: the policy is deterministic.

        Returns
        -------
        action : ndarray of float32, shape (n_act,) or (n_envs, n_act)
        state : None
        """
        obs = np.asarray(observation)
        if obs.ndim == 1:
            start = (
                bool(np.asarray(episode_start).reshape(-1)[0])
                if episode_start is not None
                else False
            )
            return np.array(self._command(0, obs, start), dtype=np.float32), None
        starts = (
            np.zeros(obs.shape[0], bool) if episode_start is None else np.asarray(episode_start)
        )
        actions = [self._command(i, obs[i], bool(starts[i])) for i in range(obs.shape[0])]
        return np.array(actions, dtype=np.float32).reshape(obs.shape[0], -1), None

    def __repr__(self) -> str:
        """Name and the inputs it drives."""
        return f"ShapedCommandPolicy({self.name!r}, drives={list(self.actuated)})"


# ---------------------------------------------------------------- design helpers
def _excited_modes(model: Any, inputs: Sequence[str]) -> list[int]:
    gains = np.abs(np.asarray(model.input_gains)[:, [model.input_index(n) for n in inputs]])
    scale = float(np.max(np.abs(model.input_gains))) or 1.0
    return [m for m in range(model.n_modes) if np.max(gains[m]) > 1e-12 * scale]


def _distinct_modes(model: Any, modes: Sequence[int]) -> list[int]:
    """Modes with distinct (frequency, damping): equal ones need one shaper."""
    out: list[int] = []
    for m in modes:
        w, z = model.frequencies[m], model.damping_ratios[m]
        if not any(
            math.isclose(w, model.frequencies[o], rel_tol=1e-9)
            and math.isclose(z, model.damping_ratios[o], abs_tol=1e-12)
            for o in out
        ):
            out.append(m)
    return out


def _check_inputs(env: Any, inputs: Sequence[str], policy: str) -> None:
    u = _unwrapped(env)
    unknown = [n for n in inputs if n not in u.input_names]
    if unknown:
        raise ValueError(f"{policy}: unknown inputs {unknown}; the env has {list(u.input_names)}")


# ---------------------------------------------------------------------- builders
def unshaped_policy(env: Any) -> ShapedCommandPolicy:
    """Follow the raw reference on every driven input (the baseline to beat)."""
    return ShapedCommandPolicy(env, {}, "unshaped", shape="command")


def shaper_policy(
    env: Any,
    shaper: str = "zv",
    inputs: Sequence[str] | None = None,
    *,
    shape: str = "motion",
    **shaper_kwargs: Any,
) -> ShapedCommandPolicy:
    """Shape each driven input's own reference with a single-input shaper from the registry.

    For each input the shaper is designed for every mode that input excites
    (modes of equal frequency and damping share one design) and the designs
    are convolved (multi-mode shaping). Inputs that excite no mode (a hoist)
    follow their raw reference.

    Parameters
    ----------
    env : gymnasium.Env
        The nominal plant.
    shaper : str
        A name of :data:`baselines.shapers.SHAPERS` (``"zv"``, ``"zvd"``, ``"ei"``,
        ``"um_zv"``, ...).
    inputs : sequence of str, optional
        Inputs to shape (default: every actuated input).
    shape : {"motion", "command"}
        What is shaped (see :class:`ShapedCommandPolicy`).
    **shaper_kwargs
        Passed to the shaper function (e.g. ``vtol`` for EI).
    """
    if shaper not in SHAPERS:
        raise ValueError(f"unknown shaper {shaper!r}; known shapers: {sorted(SHAPERS)}")
    u = _unwrapped(env)
    model = u.modal_model()
    chosen = tuple(u.actuated if inputs is None else inputs)
    _check_inputs(env, chosen, shaper)
    design = SHAPERS[shaper]
    routes: dict[str, dict[str, Shaper]] = {}
    for name in chosen:
        modes = _distinct_modes(model, _excited_modes(model, [name]))
        parts = [
            design(float(model.frequencies[m]), float(model.damping_ratios[m]), **shaper_kwargs)
            for m in modes
        ]
        routes[name] = {name: convolve(*parts) if parts else UNIT}
    return ShapedCommandPolicy(env, routes, shaper, shapers=routes, shape=shape)


def _multi_input_policy(
    env: Any,
    design: str,
    primary: str | Sequence[str],
    secondary: str,
    mode: int | str | None,
    shape: str,
) -> ShapedCommandPolicy:
    u = _unwrapped(env)
    primaries = [primary] if isinstance(primary, str) else list(primary)
    if design == "mi_zvd":  # MI-ZVD drives the primary too (its ZV-limited sequence)
        missing = [p for p in [*primaries, secondary] if p not in u.actuated]
        if missing:
            raise ValueError(
                f"mi_zvd drives {missing} too; create the env with actuated including "
                f"{[*primaries, secondary]}"
            )
    model = u.modal_model()
    _check_inputs(env, [*primaries, secondary], design)
    if mode is None:
        sec_modes = set(_excited_modes(model, [secondary]))
        candidates = [m for m in _excited_modes(model, primaries) if m in sec_modes]
        if not candidates:
            raise ValueError(f"{design}: no mode is excited by both {primaries} and {secondary!r}")
        gains = np.asarray(model.input_gains)
        idx = [model.input_index(p) for p in primaries]
        mode = max(candidates, key=lambda m: float(np.max(np.abs(gains[m, idx]))))
    build = mi.mi_zv if design == "mi_zv" else mi.mi_zvd
    routes: dict[str, dict[str, Shaper]] = {secondary: {}}
    designs = {}
    mode_row = mi.mode_index(model, mode)
    for p in primaries:
        if len(primaries) > 1 and model.input_gains[mode_row, model.input_index(p)] == 0.0:
            continue  # this primary does not excite the mode: nothing to cancel
        shaper = build(model, p, secondary, mode)
        designs[p] = shaper
        names = shaper.input_names
        routes[secondary][p] = shaper.shapers[names.index(secondary)]
        if design == "mi_zvd" or p in u.actuated:
            # MI-ZVD drives the primary with its ZV-limited sequence; MI-ZV's
            # primary sequence is the unit impulse (unshaped)
            routes[p] = {p: shaper.shapers[names.index(p)]}
    if secondary in u.actuated and secondary not in routes[secondary]:
        routes[secondary][secondary] = UNIT  # its own raw reference, unshaped
    return ShapedCommandPolicy(env, routes, design, shapers=designs, shape=shape)


def mi_zv_policy(
    env: Any,
    primary: str | Sequence[str],
    secondary: str,
    mode: int | str | None = None,
    *,
    shape: str = "motion",
) -> ShapedCommandPolicy:
    """MI-ZV: the primary input unshaped, the secondary cancels its vibration (the paper's Sec. IV).

    The secondary's command is the primary's raw reference convolved with the
    secondary sequence of :func:`baselines.multi_input.mi_zv` (scaled by the
    input gains, eqs. 6-10). The primary may follow its raw reference outside
    the policy (not actuated) or be driven unshaped. Several primaries (e.g.
    ``("base_x", "base_y")``) each get their own compensation.

    Parameters
    ----------
    env : gymnasium.Env
        The nominal plant; ``secondary`` must be actuated.
    primary : str or sequence of str
        The unshaped input(s).
    secondary : str
        The compensating input.
    mode : int or str, optional
        The mode to cancel (default: the one the primary excites most among
        those the secondary also excites).
    shape : {"motion", "command"}
        Shape the primary drive's motion (default) or its raw reference.
    """
    return _multi_input_policy(env, "mi_zv", primary, secondary, mode, shape)


def mi_zvd_policy(
    env: Any,
    primary: str | Sequence[str],
    secondary: str,
    mode: int | str | None = None,
    *,
    shape: str = "motion",
) -> ShapedCommandPolicy:
    """MI-ZVD: the primary limited to a ZV command, the secondary makes the sum ZVD (Sec. V).

    Both the primary and the secondary must be actuated.
    """
    return _multi_input_policy(env, "mi_zvd", primary, secondary, mode, shape)


def general_solver_policy(
    env: Any,
    primary: str,
    secondary: str | Sequence[str],
    *,
    n_impulses: Mapping[str, int] | None = None,
    derivatives: int = 0,
    amplitude_bounds: Mapping[str, tuple[float, float]] | None = None,
    seed: int = 0,
    shape: str = "motion",
) -> ShapedCommandPolicy:
    """Shortest multi-input shaper from :func:`baselines.multi_input.solve_multi_input`.

    The primary's sequence sums to one (it makes the move), each secondary's
    to zero; every mode the inputs excite is constrained. The primary's
    sequence is applied to it if it is actuated (otherwise it follows its raw
    reference, and its sequence is fixed to a unit impulse at 0), the
    secondaries' to the primary's reference.

    Parameters
    ----------
    env : gymnasium.Env
        The nominal plant.
    primary : str
        The input that makes the move.
    secondary : str or sequence of str
        Compensating inputs.
    n_impulses : mapping of str to int, optional
        Impulses per input (default: 1 for an unactuated primary, else 2; 2
        per secondary).
    derivatives : int
        Derivative (robustness) constraints per mode.
    amplitude_bounds : mapping of str to (float, float), optional
        Bounds on each input's impulses (default: primary [0, 1], secondaries
        [-2, 2] in their units per unit of the primary).
    seed : int
        Seed of the solver's random starts.
    shape : {"motion", "command"}
        What is shaped (see :class:`ShapedCommandPolicy`).
    """
    u = _unwrapped(env)
    model = u.modal_model()
    secondaries = [secondary] if isinstance(secondary, str) else list(secondary)
    _check_inputs(env, [primary, *secondaries], "solver")
    driven_primary = primary in u.actuated
    counts = {primary: 2 if driven_primary else 1, **{s: 2 for s in secondaries}}
    if n_impulses is not None:
        counts.update(n_impulses)
    bounds = {primary: (0.0, 1.0), **{s: (-2.0, 2.0) for s in secondaries}}
    if amplitude_bounds is not None:
        bounds.update(amplitude_bounds)
    names = list(model.input_names)
    modes = _excited_modes(model, [primary, *secondaries])
    solution = mi.solve_multi_input(
        model,
        {n: counts.get(n, 0) for n in names},
        rigid_body={n: (1.0 if n == primary else 0.0) for n in names},
        derivatives=derivatives,
        amplitude_bounds={n: bounds.get(n, (0.0, 0.0)) for n in names},
        modes=modes,
        fixed_start=[primary] if not driven_primary else [],
        seed=seed,
    )
    shaper = solution.shaper
    seqs = dict(zip(shaper.input_names, shaper.shapers, strict=True))
    routes: dict[str, dict[str, Shaper]] = {s: {primary: seqs[s]} for s in secondaries}
    if driven_primary:
        routes[primary] = {primary: seqs[primary]}
    return ShapedCommandPolicy(env, routes, "solver", shapers=solution, shape=shape)


def robust_slew_policy(
    env: Any,
    *,
    band: float = 0.2,
    periods: float = 1.5,
    shape: str = "motion",
) -> ShapedCommandPolicy:
    """Tower crane: the base unshaped, the jib slews a robust compensation (:mod:`baselines.slew`).

    The slew's sequence (:func:`baselines.slew.slew_compensation`) is designed
    on the jib's exact kinematics, centripetal acceleration included, for the
    nominal swing frequency ``±band``, the base's top speed and acceleration
    and the slew drive's limits; it is applied to the base's motion along
    the jib's tangent (the base must travel perpendicular to the jib). The
    design holds for base moves longer than its sequence; on a shorter one
    the slew's command would exceed its top speed, so that move's slew is
    scaled down to it (``within_speed``): the jib still returns to its
    angle, and compensates less.

    Parameters
    ----------
    env : gymnasium.Env
        The nominal tower crane; ``slew`` must be actuated and ``base_direction``
        ``"perpendicular"``.
    band : float
        Relative frequency band of the design, in (0, 0.9).
    periods : float
        Length of the slew's sequence in nominal periods, in (0, 10].
    shape : {"motion", "command"}
        What is shaped (see :class:`ShapedCommandPolicy`).
    """
    from baselines.slew import slew_compensation

    u = _unwrapped(env)
    _check_inputs(env, ["base_x", "base_y", "slew"], "robust_slew")
    if getattr(u, "base_direction", None) != "perpendicular":
        raise ValueError(
            "robust_slew compensates a base move across the jib; create the env with "
            f"base_direction='perpendicular' (it has {getattr(u, 'base_direction', None)!r})"
        )
    cfg = u.config
    model = u.modal_model()
    gains = np.abs(np.asarray(model.input_gains)[:, model.input_index("base_y")])
    frequency = float(np.asarray(model.frequencies)[int(np.argmax(gains))])
    base, slew = u.drive_specs["base_y"], u.drive_specs["slew"]
    inf = math.inf
    design = slew_compensation(
        frequency,
        float(cfg.trolley_radius),
        float(base.max_speed),
        inf if base.ideal else float(base.max_acceleration),
        float(slew.max_speed),
        inf if slew.ideal else float(slew.max_acceleration),
        band=band,
        periods=periods,
        control_dt=float(u.control_dt),
        gravity=float(cfg.gravity),
    )
    # the base's velocity along the jib's tangent (-sin psi0, cos psi0)
    psi0 = float(cfg.slew_angle)
    routes: dict[str, Shaper] = {}
    for source, factor in (("base_x", -math.sin(psi0)), ("base_y", math.cos(psi0))):
        if abs(factor) > 1e-12:
            seq = design.shaper
            routes[source] = Shaper(seq.amplitudes * factor, seq.times)
    return ShapedCommandPolicy(
        env, {"slew": routes}, "robust_slew", shapers=design, shape=shape, within_speed=True
    )


def _by_name(name: str) -> Any:
    def build(env: Any, **kwargs: Any) -> ShapedCommandPolicy:
        return shaper_policy(env, name, **kwargs)

    build.__doc__ = f"Single-input {name} shaping of every driven input."
    return build


_MULTI_INPUT_BUILDERS: dict[str, Any] = {
    "mi_zv": mi_zv_policy,
    "mi_zvd": mi_zvd_policy,
    "solver": general_solver_policy,
    "robust_slew": robust_slew_policy,
}


class _PolicyBuilders(Mapping[str, Any]):
    """``unshaped``, one builder per single-input shaper of SHAPERS (live), the multi-input ones."""

    def _table(self) -> dict[str, Any]:
        return {
            "unshaped": unshaped_policy,
            **{name: _by_name(name) for name in SHAPERS},
            **_MULTI_INPUT_BUILDERS,
        }

    def __getitem__(self, name: str) -> Any:
        """Return the builder ``name``."""
        return self._table()[name]

    def __iter__(self) -> Iterator[str]:
        """Iterate over the names."""
        return iter(self._table())

    def __len__(self) -> int:
        """Return the number of builders."""
        return len(self._table())

    def __repr__(self) -> str:
        """List the names."""
        return f"POLICIES({list(self._table())})"


POLICIES: Mapping[str, Any] = _PolicyBuilders()
"""Policy builders by name: ``POLICIES[name](env, **kwargs)``; the single-input shapers are
those of :data:`baselines.shapers.SHAPERS` (a shaper registered later is included)."""


def make_policy(name: str, env: Any, **kwargs: Any) -> ShapedCommandPolicy:
    """Build the policy ``name`` for the (nominal) ``env``.

    Raises
    ------
    ValueError
        For an unknown name (the message lists the known ones).
    """
    if name not in POLICIES:
        raise ValueError(f"unknown policy {name!r}; known policies: {sorted(POLICIES)}")
    build = POLICIES[name]
    params = inspect.signature(build).parameters
    missing = [
        p
        for p, spec in list(params.items())[1:]
        if spec.default is inspect.Parameter.empty
        and spec.kind in (spec.POSITIONAL_OR_KEYWORD, spec.KEYWORD_ONLY)
        and p not in kwargs
    ]
    if missing:
        example = {"primary": ("base_x", "base_y"), "secondary": "slew"}
        shown = ", ".join(f"{p}={example.get(p, '...')!r}" for p in missing)
        raise ValueError(
            f"policy {name!r} needs {', '.join(missing)}: make_policy({name!r}, env, {shown})"
        )
    return build(env, **kwargs)
