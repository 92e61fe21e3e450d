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
    "DEFAULT_SCENARIO_SETS",
    "DRIVES",
    "SCENARIO_SETS",
    "Scenario",
    "ScenarioSet",
    "build_scenarios",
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

    def __post_init__(self) -> None:
        """Freeze the mappings into sorted tuples."""
        for name in ("env_kwargs", "plant", "options"):
            object.__setattr__(self, name, frozen_items(getattr(self, name)))
        object.__setattr__(self, "seed", int(self.seed))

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
    in_range = "frequency errors must be finite and > -1"
    _check_each(errors, lambda e: math.isfinite(e) and e > -1.0, in_range)
    l0 = nominal_plant(env_id, env_kwargs)["cable_length"]
    plants = [
        (f"frequency {_percent(e)}", {"cable_length": l0 / (1.0 + e) ** 2}, float(e))
        for e in errors
    ]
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
