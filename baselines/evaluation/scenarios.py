r"""Scenarios: the episodes an evaluation runs, and the named sets of them.

A :class:`Scenario` is one episode to run: an env id, the nominal
configuration (the env keyword arguments the policies are designed on), the
plant deviation (keyword arguments that override the nominal on the plant the
episode runs on: a cable length, a payload mass, a damping ratio), the reset
options and the seed. :data:`SCENARIO_SETS` names the sets the comparison
offers (nominal plant, natural-frequency, mass and damping errors, an
initial swing); :data:`DRIVES` the nominal configurations of the ideal and
the realistic drive.

Natural-frequency errors are made by the cable length: for a frequency error
:math:`e` the plant's cable is

.. math::

    l = \frac{l_0}{(1 + e)^2}, \qquad \omega = \sqrt{g / l} = (1 + e)\, \omega_0 ,

exact for a simple pendulum (the planar crane and the tower crane's two
modes). Gymnasium and ``crane_envs`` are imported only inside the functions
that make envs (:func:`make_env`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = [
    "CAMPAIGN_DRAWS",
    "CAMPAIGN_RANGES",
    "DEFAULT_SCENARIO_SETS",
    "DRIVES",
    "FULL_SIZE_SCALE",
    "SCENARIO_SETS",
    "SENSORS",
    "WIND_DIRECTION",
    "WIND_PLANT",
    "WIND_SPEEDS",
    "Scenario",
    "ScenarioSet",
    "build_scenarios",
    "campaign_scenarios",
    "damping_scenarios",
    "disturbance_scenarios",
    "env_name",
    "freeze",
    "frequency_scenarios",
    "frozen_items",
    "make_env",
    "mass_scenarios",
    "nominal_plant",
    "nominal_scenarios",
    "sensor_scenarios",
    "wide_scenarios",
    "wind_scenarios",
]


def freeze(value: Any) -> Any:
    """Return a hashable copy of a value, recursively.

    Mappings become sorted ``(key, value)`` tuples, sequences and arrays
    tuples, numpy scalars Python scalars. Scenarios and policy specs store
    their keyword arguments so, and the runner keys the envs and policies it
    reuses by them.
    """
    if isinstance(value, Mapping):
        return tuple(sorted((str(k), freeze(v)) for k, v in value.items()))
    if isinstance(value, (list, tuple)):
        return tuple(freeze(v) for v in value)
    if isinstance(value, np.ndarray):
        return tuple(freeze(v) for v in value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def frozen_items(value: Mapping[str, Any] | Iterable[tuple[str, Any]] | None) -> tuple[Any, ...]:
    """Return a mapping (or ``(key, value)`` pairs, or None) as :func:`freeze`'s sorted tuples."""
    if value is None:
        return ()
    mapping = value if isinstance(value, Mapping) else dict(value)
    frozen: tuple[Any, ...] = freeze(mapping)
    return frozen


def env_name(env_id: str) -> str:
    """Return the env's name without its namespace (``"PlanarCrane-v0"``)."""
    return env_id.rsplit("/", 1)[-1]


def make_env(env_id: str, **kwargs: Any) -> Any:
    """Return ``gymnasium.make(env_id, **kwargs)`` with the crane ids registered.

    Parameters
    ----------
    env_id : str
        A registered id, e.g. ``"crane_envs/PlanarCrane-v0"``.
    **kwargs
        Env keyword arguments.
    """
    import gymnasium as gym

    import crane_envs  # noqa: F401  (registers the ids)

    return gym.make(env_id, **kwargs)


def nominal_plant(env_id: str, env_kwargs: Mapping[str, Any] | None = None) -> dict[str, float]:
    """Cable length (m), payload mass (kg) and damping ratio of a nominal configuration.

    Values given in ``env_kwargs`` are returned as they are; the others are
    the env's defaults (read from ``env.unwrapped.config``).

    Parameters
    ----------
    env_id : str
        Env id.
    env_kwargs : mapping, optional
        The nominal env keyword arguments.
    """
    kwargs = dict(env_kwargs or {})
    keys = ("cable_length", "payload_mass", "damping_ratio")
    if all(k in kwargs for k in keys):
        return {k: float(kwargs[k]) for k in keys}
    env = make_env(env_id, **kwargs)
    try:
        config = env.unwrapped.config
        return {k: float(kwargs.get(k, getattr(config, k))) for k in keys}
    except AttributeError as exc:
        raise ValueError(
            f"{env_id}: pass cable_length, payload_mass and damping_ratio in env_kwargs "
            "(its env has no config to read the defaults from)"
        ) from exc
    finally:
        env.close()


@dataclass(frozen=True)
class Scenario:
    """One episode to evaluate: env, nominal configuration, plant deviation, move and seed.

    Mappings given for ``env_kwargs``, ``plant`` and ``options`` are stored
    as sorted ``(key, value)`` tuples (lists become tuples) so that a
    scenario is hashable; read them back with :meth:`nominal_env_kwargs`,
    :meth:`plant_env_kwargs` and :meth:`reset_options`.

    Parameters
    ----------
    env_id : str
        Env id, e.g. ``"crane_envs/PlanarCrane-v0"``.
    scenario_set : str
        Label of the set the scenario belongs to (``"nominal"``,
        ``"frequency"``, ``"mass"``, ``"damping"``, ``"disturbance"``, ...).
    name : str
        Label of the scenario within its set (e.g. ``"frequency -10%"``).
    seed : int
        Reset seed: it alone draws the move (the same for every policy).
    env_kwargs : mapping, optional
        The nominal configuration (e.g. ``{"ideal_drive": True}``): keyword
        arguments of both the design env and the plant env.
    plant : mapping, optional
        Keyword arguments of the plant that differ from the nominal (e.g.
        ``{"cable_length": 0.83}``); never seen by the policy's design.
    options : mapping, optional
        Reset options (e.g. ``{"distance": 0.8}``, ``{"swing": (0.05, 0.0)}``).
    frequency_error : float
        Intended relative error of the plant's natural frequency against the
        nominal model's (fraction; descriptive).
    initial_swing : float
        Initial swing angle set by ``options["swing"]`` (rad; descriptive).
    sensor : mapping, optional
        Keyword arguments of a :class:`~crane_envs.sensors.SensorNoise`
        wrapper the plant env is seen through (empty: exact sensors).
    """

    env_id: str
    scenario_set: str
    name: str
    seed: int
    env_kwargs: Any = ()
    plant: Any = ()
    options: Any = ()
    frequency_error: float = 0.0
    initial_swing: float = 0.0
    sensor: Any = ()

    def __post_init__(self) -> None:
        """Freeze the mappings into sorted tuples."""
        for name in ("env_kwargs", "plant", "options", "sensor"):
            object.__setattr__(self, name, frozen_items(getattr(self, name)))
        object.__setattr__(self, "seed", int(self.seed))

    def sensor_kwargs(self) -> dict[str, Any]:
        """Arguments of the :class:`~crane_envs.sensors.SensorNoise` on the plant (none: exact)."""
        return dict(self.sensor)

    def nominal_env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of the nominal (design) env, without a policy's own."""
        return dict(self.env_kwargs)

    def plant_env_kwargs(self) -> dict[str, Any]:
        """Keyword arguments of the plant env: the nominal ones overridden by ``plant``."""
        return {**dict(self.env_kwargs), **dict(self.plant)}

    def reset_options(self) -> dict[str, Any] | None:
        """Reset options (None when there are none)."""
        return dict(self.options) if self.options else None

    @property
    def drive(self) -> str:
        """``"ideal"`` if the configuration sets ``ideal_drive``, else ``"realistic"``."""
        return "ideal" if dict(self.env_kwargs).get("ideal_drive", False) else "realistic"


def _seeds(seeds: int | Sequence[int]) -> tuple[int, ...]:
    if isinstance(seeds, (int, np.integer)):
        if seeds < 1:
            raise ValueError(f"seeds must be >= 1 (or a sequence of seeds), got {seeds!r}")
        return tuple(range(int(seeds)))
    out = tuple(int(s) for s in seeds)
    if not out:
        raise ValueError("seeds must not be empty")
    return out


def _percent(x: float) -> str:
    return f"{100.0 * x:+g}%"


def _check_each(values: Sequence[float], ok: Callable[[float], bool], requirement: str) -> None:
    """Raise ``ValueError`` listing the values that fail ``ok``, after ``requirement``."""
    bad = [v for v in values if not ok(v)]
    if bad:
        raise ValueError(f"{requirement}, got {bad}")


def _plant_scenarios(
    env_id: str,
    seeds: int | Sequence[int],
    scenario_set: str,
    plants: Sequence[tuple[str, Mapping[str, Any], float]],
    env_kwargs: Mapping[str, Any] | None,
    options: Mapping[str, Any] | None,
) -> list[Scenario]:
    """One scenario per plant and seed; ``plants`` holds ``(name, plant, frequency_error)``."""
    return [
        Scenario(
            env_id,
            scenario_set,
            name,
            s,
            env_kwargs or {},
            plant,
            options or {},
            frequency_error=frequency_error,
        )
        for name, plant, frequency_error in plants
        for s in _seeds(seeds)
    ]


def nominal_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """Return the nominal plant, one scenario per seed.

    The plant is the nominal configuration itself (no deviation).

    Parameters
    ----------
    env_id : str
        Env id.
    seeds : int or sequence of int
        Number of seeds (0, 1, ...) or the seeds.
    env_kwargs : mapping, optional
        Nominal configuration.
    options : mapping, optional
        Reset options (default: the move drawn from the seed).
    """
    return _plant_scenarios(env_id, seeds, "nominal", [("nominal", {}, 0.0)], env_kwargs, options)


def frequency_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    errors: Sequence[float] = (-0.2, -0.1, 0.1, 0.2),
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    r"""Natural-frequency errors made by the cable length, :math:`l = l_0 / (1 + e)^2`.

    Parameters
    ----------
    env_id : str
        Env id.
    seeds : int or sequence of int
        Number of seeds or the seeds.
    errors : sequence of float
        Relative frequency errors :math:`e` (fractions, > -1): the plant
        swings at :math:`(1 + e)` times the nominal frequency.
    env_kwargs : mapping, optional
        Nominal configuration (its ``cable_length`` is :math:`l_0`; default
        the env's).
    options : mapping, optional
        Reset options.
    """
    plants = _frequency_plants(env_id, errors, env_kwargs, widen=False)
    return _plant_scenarios(env_id, seeds, "frequency", plants, env_kwargs, options)


def mass_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    ratios: Sequence[float] = (0.5, 2.0),
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """Payload mass errors: the plant's payload is ``ratio`` times the nominal one.

    A single pendulum's frequency does not depend on the mass (the intended
    frequency error is 0); the drives are kinematic, so the move is the same.

    Parameters
    ----------
    env_id : str
        Env id.
    seeds : int or sequence of int
        Number of seeds or the seeds.
    ratios : sequence of float
        Plant mass over nominal mass, > 0.
    env_kwargs : mapping, optional
        Nominal configuration.
    options : mapping, optional
        Reset options.
    """
    in_range = "mass ratios must be finite and > 0"
    _check_each(ratios, lambda r: math.isfinite(r) and r > 0.0, in_range)
    m0 = nominal_plant(env_id, env_kwargs)["payload_mass"]
    plants = [(f"mass x{r:g}", {"payload_mass": m0 * r}, 0.0) for r in ratios]
    return _plant_scenarios(env_id, seeds, "mass", plants, env_kwargs, options)


def damping_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    damping_ratios: Sequence[float] = (0.0, 0.02, 0.05),
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """Unmodelled swing damping: the plant has ``damping_ratio``, the design the nominal one.

    The move and the cable are the nominal ones: only the decay of the swing differs.

    Parameters
    ----------
    env_id : str
        Env id.
    seeds : int or sequence of int
        Number of seeds or the seeds.
    damping_ratios : sequence of float
        Plant damping ratios, in [0, 1).
    env_kwargs : mapping, optional
        Nominal configuration.
    options : mapping, optional
        Reset options.
    """
    in_range = "damping ratios must be in [0, 1)"
    _check_each(damping_ratios, lambda z: math.isfinite(z) and 0.0 <= z < 1.0, in_range)
    plants = [(f"damping {z:g}", {"damping_ratio": float(z)}, 0.0) for z in damping_ratios]
    return _plant_scenarios(env_id, seeds, "damping", plants, env_kwargs, options)


def _planar_swing(env_id: str, env_kwargs: Mapping[str, Any], angle: float) -> tuple[float, ...]:
    if env_kwargs.get("double_pendulum", False):
        return (angle, angle, 0.0, 0.0)  # both links tilted by the angle, at rest
    return (angle, 0.0)


def _tower_swing(env_id: str, env_kwargs: Mapping[str, Any], angle: float) -> tuple[float, ...]:
    # payload offset (m) from the suspension point, tangential to the jib
    length = nominal_plant(env_id, env_kwargs)["cable_length"]
    psi = float(env_kwargs.get("slew_angle", 0.0))
    offset = length * math.sin(angle)
    return (-offset * math.sin(psi), offset * math.cos(psi), 0.0, 0.0)


_SWING_OPTIONS: dict[str, Callable[[str, Mapping[str, Any], float], tuple[float, ...]]] = {
    "PlanarCrane": _planar_swing,
    "TowerCrane": _tower_swing,
}
"""The reset option ``swing`` of each env family (env name up to its version)."""


def _swing_option(env_id: str, env_kwargs: Mapping[str, Any], angle: float) -> tuple[float, ...]:
    family = env_name(env_id).rsplit("-v", 1)[0]
    if family not in _SWING_OPTIONS:
        raise ValueError(
            f"disturbance scenarios know the swing option of the "
            f"{' and '.join(_SWING_OPTIONS)} envs, not of {env_id}"
        )
    return _SWING_OPTIONS[family](env_id, env_kwargs, angle)


def disturbance_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    angles: Sequence[float] = (math.radians(2.0), math.radians(5.0)),
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    r"""Return scenarios with an initial payload swing (reset option ``swing``).

    Planar crane: the cable (both links with the double pendulum) starts at
    the angle, at rest. Tower crane: the payload starts displaced tangentially
    to the jib by :math:`l \sin` (angle), at rest relative to the suspension point.

    Parameters
    ----------
    env_id : str
        A planar or tower crane (``crane_envs/PlanarCrane-v0``, ``crane_envs/TowerCrane-v0``).
    seeds : int or sequence of int
        Number of seeds or the seeds.
    angles : sequence of float
        Initial swing angles (rad), in (-pi/2, pi/2).
    env_kwargs : mapping, optional
        Nominal configuration.
    options : mapping, optional
        Other reset options.
    """
    in_range = "initial swing angles must be in (-pi/2, pi/2) rad"
    _check_each(angles, lambda a: math.isfinite(a) and abs(a) < 0.5 * math.pi, in_range)
    kwargs = dict(env_kwargs or {})
    return [
        Scenario(
            env_id,
            "disturbance",
            f"swing {math.degrees(a):g} deg",
            s,
            kwargs,
            {},
            {**dict(options or {}), "swing": _swing_option(env_id, kwargs, float(a))},
            initial_swing=float(a),
        )
        for a in angles
        for s in _seeds(seeds)
    ]


FULL_SIZE_SCALE = 25.0
"""Length scale between a full-size crane and the laboratory ones (25 m of cable to 1 m)."""

WIND_SPEEDS: Mapping[str, float] = {
    "calm": 0.0,
    "light": 3.3 / math.sqrt(FULL_SIZE_SCALE),
    "moderate": 7.9 / math.sqrt(FULL_SIZE_SCALE),
    "strong": 13.8 / math.sqrt(FULL_SIZE_SCALE),
}
r"""Mean winds of the ``wind`` set (m/s): the tops of Beaufort 2 (light breeze, 3.3 m/s), 4
(moderate breeze, 7.9 m/s) and 6 (strong breeze, 13.8 m/s, about where crane work stops)
at a full-size crane, Froude-scaled to the laboratory cranes (speeds by :math:`1/\sqrt{25}`):
0.66, 1.58 and 2.76 m/s."""

WIND_PLANT: Mapping[str, Any] = {
    "turbulence": "kaimal",
    "turbulence_intensity": 0.2,
    "turbulence_length_scale": 8.1 * 0.7 * 30.0 / FULL_SIZE_SCALE,
    "payload_area": 0.5 * 1.225 * 1.2 * 4.0 / 5000.0 * FULL_SIZE_SCALE / (0.5 * 1.225 * 1.05),
}
r"""The wind's other arguments in every windy scenario: Kaimal turbulence of intensity 0.2
(IEC 61400-1's class A reference is 0.16 at hub height; near the ground it is higher), its
length scale :math:`8.1 \times 0.7 z` at a full-size payload height z = 30 m (IEC 61400-1),
scaled by 1/25 (6.8 m); and a payload drag per unit mass 25 times a full-size load's
(a 2 m x 2 m face, Cd 1.2, 5 t: Froude similarity keeps the drag-to-weight ratio), on the
laboratory payload of 1 kg with Cd 1.05: an area of 0.0229 m^2 (a 0.15 m cube)."""

WIND_DIRECTION: Mapping[str, float] = {"PlanarCrane-v0": 0.0, "TowerCrane-v0": 0.5 * math.pi}
"""Wind direction (rad) per crane: along the rail; across the jib, along the base's travel."""


def _wind_plant(env_id: str, speed: float) -> dict[str, Any]:
    """Plant arguments of a wind of mean ``speed`` (m/s) on ``env_id`` (none in calm air)."""
    if speed == 0.0:
        return {}
    direction = WIND_DIRECTION.get(env_name(env_id), 0.0)
    return {"wind_speed": float(speed), "wind_direction": direction, **WIND_PLANT}


def wind_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    speeds: Mapping[str, float] = WIND_SPEEDS,
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """Mean winds with Kaimal turbulence (:data:`WIND_SPEEDS`, :data:`WIND_PLANT`).

    The policies are designed in calm air; the plant has the wind.

    Parameters
    ----------
    env_id : str
        A crane env id.
    seeds : int or sequence of int
        Number of seeds or the seeds (each draws the move and the turbulence).
    speeds : mapping of str to float
        Label and mean wind speed (m/s, in [0, 60]).
    env_kwargs : mapping, optional
        Nominal configuration.
    options : mapping, optional
        Reset options.
    """
    _check_each(
        list(speeds.values()), lambda v: math.isfinite(v) and 0.0 <= v <= 60.0,
        "wind speeds must be in [0, 60] m/s",
    )  # fmt: skip
    plants = [
        (f"{label} {v:.2f} m/s" if v else label, _wind_plant(env_id, v), 0.0)
        for label, v in speeds.items()
    ]
    return _plant_scenarios(env_id, seeds, "wind", plants, env_kwargs, options)


def _hoist_range(env_id: str, env_kwargs: Mapping[str, Any] | None) -> tuple[float, float]:
    """Return the nominal env's hoist range ``cable_length_limits`` (m)."""
    env = make_env(env_id, **dict(env_kwargs or {}))
    try:
        lo, hi = env.unwrapped.config.cable_length_limits
    finally:
        env.close()
    return float(lo), float(hi)


def _cable_plant(length: float, hoist_range: tuple[float, float]) -> dict[str, Any]:
    """Plant arguments of a cable of ``length`` (m), ``hoist_range`` widened to hold it."""
    plant: dict[str, Any] = {"cable_length": length}
    lo, hi = hoist_range
    if not lo <= length <= hi:
        plant["cable_length_limits"] = (min(lo, 0.9 * length), max(hi, 1.1 * length))
    return plant


def _frequency_plants(
    env_id: str,
    errors: Sequence[float],
    env_kwargs: Mapping[str, Any] | None,
    widen: bool,
) -> list[tuple[str, dict[str, Any], float]]:
    """``(label, plant, error)`` per frequency error, by the cable length ``l0 / (1 + e)^2``.

    With ``widen`` the hoist's range is widened to hold cables outside it.
    """
    in_range = "frequency errors must be finite and > -1"
    _check_each(errors, lambda e: math.isfinite(e) and e > -1.0, in_range)
    l0 = nominal_plant(env_id, env_kwargs)["cable_length"]
    limits = _hoist_range(env_id, env_kwargs) if widen else (0.0, math.inf)
    return [
        (f"frequency {_percent(e)}", _cable_plant(l0 / (1.0 + e) ** 2, limits), float(e))
        for e in errors
    ]


def wide_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    errors: Sequence[float] = (-0.4, -0.3, 0.3, 0.4),
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    r"""Wide natural-frequency errors by the cable length, :math:`l = l_0 / (1 + e)^2`.

    As :func:`frequency_scenarios`; a cable outside the env's hoist range
    (the tower's 2.5 m, reached at -30 %) widens the range to hold it.
    """
    plants = _frequency_plants(env_id, errors, env_kwargs, widen=True)
    return _plant_scenarios(env_id, seeds, "wide", plants, env_kwargs, options)


SENSORS: Mapping[str, Mapping[str, Any]] = {
    "exact": {},
    "noise": {"angle_noise": math.radians(0.1), "rate_noise": math.radians(0.5)},
    "encoder": {"quantization": 2.0 * math.pi / 4096},
    "latency": {"latency": 2},
    "dropout": {"dropout": 0.1},
    "all": {
        "angle_noise": math.radians(0.1),
        "rate_noise": math.radians(0.5),
        "quantization": 2.0 * math.pi / 4096,
        "latency": 2,
        "dropout": 0.1,
    },
}
"""The ``sensor`` set's swing sensors (:class:`~crane_envs.sensors.SensorNoise` arguments):
Gaussian noise of 0.1 deg and 0.5 deg/s (an inclinometer or a camera's marker fit), a
12-bit encoder (0.088 deg), a latency of 2 control steps (40 ms: a 25 Hz camera frame), 10 %
dropped samples, and all of them."""


def sensor_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    sensors: Mapping[str, Mapping[str, Any]] = SENSORS,
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """Return the nominal plant seen through imperfect swing sensors (:data:`SENSORS`).

    Only the policies that read the swing (feedback, agents) see a difference.
    """
    return [
        Scenario(env_id, "sensor", label, s, env_kwargs or {}, {}, options or {}, sensor=kw)
        for label, kw in sensors.items()
        for s in _seeds(seeds)
    ]


CAMPAIGN_DRAWS = 200
"""Draws of the ``campaign`` set."""

CAMPAIGN_RANGES: Mapping[str, tuple[float, float]] = {
    "frequency_error": (-0.4, 0.4),
    "mass_ratio": (0.5, 2.0),
    "damping_ratio": (0.0, 0.05),
    "wind_speed": (0.0, WIND_SPEEDS["strong"]),
    "angle_noise": (0.0, math.radians(0.2)),
}
"""The campaign's factors and ranges: frequency error (fraction, by the cable length),
payload mass ratio (log-uniform), damping ratio, mean wind (m/s, with :data:`WIND_PLANT`'s
turbulence) and swing-angle noise (rad; rate noise 5/s times it)."""


def campaign_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    draws: int = CAMPAIGN_DRAWS,
    design_seed: int = 0,
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """One Latin-hypercube design over :data:`CAMPAIGN_RANGES`, the same for every policy.

    ``draws`` points of :class:`scipy.stats.qmc.LatinHypercube` (seeded by
    ``design_seed``), scaled to the ranges (the mass ratio in log); draw
    ``i`` runs with seed ``i`` (its move and turbulence). ``seeds`` is not
    used: the draws are the campaign's sample.
    """
    from scipy.stats import qmc

    if int(draws) < 1:
        raise ValueError(f"draws must be >= 1, got {draws!r}")
    unit = qmc.LatinHypercube(d=len(CAMPAIGN_RANGES), seed=design_seed).random(int(draws))
    nominal = nominal_plant(env_id, env_kwargs)
    hoist_range = _hoist_range(env_id, env_kwargs)
    (e_lo, e_hi), (m_lo, m_hi), (z_lo, z_hi), (w_lo, w_hi), (n_lo, n_hi) = CAMPAIGN_RANGES.values()
    out = []
    for i, u in enumerate(unit):
        e = e_lo + (e_hi - e_lo) * u[0]
        mass = m_lo * (m_hi / m_lo) ** u[1]
        zeta = z_lo + (z_hi - z_lo) * u[2]
        wind = w_lo + (w_hi - w_lo) * u[3]
        noise = n_lo + (n_hi - n_lo) * u[4]
        plant = {
            **_cable_plant(nominal["cable_length"] / (1.0 + e) ** 2, hoist_range),
            "payload_mass": nominal["payload_mass"] * mass,
            "damping_ratio": zeta,
            **_wind_plant(env_id, wind),
        }
        sensor = {"angle_noise": noise, "rate_noise": 5.0 * noise} if noise > 0.0 else {}
        scenario = Scenario(
            env_id, "campaign", f"draw {i}", i, env_kwargs or {}, plant, options or {},
            frequency_error=float(e), sensor=sensor,
        )  # fmt: skip
        out.append(scenario)
    return out


@dataclass(frozen=True)
class ScenarioSet:
    """A named scenario set: its builder and how the reports and the command describe it.

    Parameters
    ----------
    name : str
        Key in :data:`SCENARIO_SETS` and the ``scenario_set`` column.
    build : callable
        ``build(env_id, seeds, *, env_kwargs=None, options=None) -> list[Scenario]``.
    title : str
        Heading of the set in the summary.
    description : str
        What the set varies, for ``--help`` (with its default values and units).
    """

    name: str
    build: Callable[..., list[Scenario]] = field(compare=False)
    title: str
    description: str

    def __call__(
        self,
        env_id: str,
        seeds: int | Sequence[int] = 3,
        *,
        env_kwargs: Mapping[str, Any] | None = None,
        options: Mapping[str, Any] | None = None,
    ) -> list[Scenario]:
        """Return the set's scenarios for one env, with the builder's default values.

        Call :attr:`build` for its own options (``errors=`` of
        :func:`frequency_scenarios`, ``ratios=`` of :func:`mass_scenarios`, ...).
        """
        return self.build(env_id, seeds, env_kwargs=env_kwargs, options=options)


SCENARIO_SETS: dict[str, ScenarioSet] = {
    s.name: s
    for s in (
        ScenarioSet("nominal", nominal_scenarios, "nominal plant", "the nominal plant"),
        ScenarioSet(
            "frequency",
            frequency_scenarios,
            "natural-frequency error (cable length)",
            "natural-frequency errors -20, -10, +10, +20 % (by cable length)",
        ),
        ScenarioSet("mass", mass_scenarios, "payload mass error", "payload mass x0.5, x2"),
        ScenarioSet("damping", damping_scenarios, "unmodelled damping", "damping 0, 0.02, 0.05"),
        ScenarioSet(
            "disturbance",
            disturbance_scenarios,
            "initial swing",
            "an initial swing of 2 and 5 deg",
        ),
        ScenarioSet(
            "wind",
            wind_scenarios,
            "wind (Kaimal turbulence)",
            "calm, light 0.66, moderate 1.58, strong 2.76 m/s mean wind with Kaimal "
            "turbulence (full-size Beaufort 2, 4, 6, Froude-scaled)",
        ),
        ScenarioSet(
            "wide",
            wide_scenarios,
            "wide natural-frequency error (cable length)",
            "natural-frequency errors -40, -30, +30, +40 %",
        ),
        ScenarioSet(
            "sensor",
            sensor_scenarios,
            "swing sensors",
            "exact, noisy (0.1 deg), 12-bit encoder, 40 ms latency, 10 % dropout, all",
        ),
        ScenarioSet(
            "campaign",
            campaign_scenarios,
            "campaign (Latin hypercube)",
            f"{CAMPAIGN_DRAWS} Latin-hypercube draws over frequency error +-40 %, mass "
            "x0.5-2, damping 0-0.05, wind 0-2.76 m/s, angle noise 0-0.2 deg (--seeds unused)",
        ),
    )
}
"""Scenario sets by name, each called as ``SCENARIO_SETS[name](env_id, seeds, env_kwargs=...)``."""

DEFAULT_SCENARIO_SETS = ("nominal", "frequency")
"""Scenario sets of the default comparison."""

DRIVES: dict[str, dict[str, Any]] = {"ideal": {"ideal_drive": True}, "realistic": {}}
"""Nominal env keyword arguments of each drive: ``ideal`` (velocity follows the command at
once) and ``realistic`` (the env's default acceleration-limited drive)."""


def build_scenarios(
    names: Sequence[str],
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    env_kwargs: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """Concatenate the scenario sets ``names`` (keys of :data:`SCENARIO_SETS`) for one env.

    Raises
    ------
    ValueError
        For an unknown set name (the message lists the known ones).
    """
    unknown = [n for n in names if n not in SCENARIO_SETS]
    if unknown:
        raise ValueError(f"unknown scenario sets {unknown}; known: {list(SCENARIO_SETS)}")
    out: list[Scenario] = []
    for n in names:
        out += SCENARIO_SETS[n](env_id, seeds, env_kwargs=env_kwargs)
    return out
