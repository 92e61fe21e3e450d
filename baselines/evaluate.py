r"""Evaluation harness: rollouts of ``predict`` policies over scenario sets, and their tables.

A *scenario* is one episode to run: an env id, the nominal configuration
(the env keyword arguments the policies are designed on), the plant
deviation (keyword arguments that override the nominal on the plant the
episode runs on: a cable length, a payload mass, a damping ratio), the reset
options and the seed. A *policy spec* names a policy, says how to build it
from an env and which env keyword arguments it needs (e.g. which inputs it
drives). :func:`evaluate` builds every policy **once, on the nominal env**
(a shaper is always designed from the nominal model) and runs it unchanged
on each scenario's plant:

.. code-block:: text

    nominal env = make(env_id, **scenario.env_kwargs, **spec.env_kwargs)
    plant env   = make(env_id, **scenario.env_kwargs, **spec.env_kwargs, **scenario.plant)

The result is a tidy table (one row per policy, scenario and seed) with the
identifiers, the plant parameters and every entry of the env's
``info["episode_metrics"]`` (:mod:`crane_envs.metrics`; angles in rad, SI
units). :func:`paired_comparison` compares two policies on the same
scenarios and seeds with a seeded bootstrap confidence interval;
:func:`summary_markdown` reports in degrees.

Natural-frequency errors are made by the cable length: for a frequency error
:math:`e` the plant's cable is

.. math::

    l = \frac{l_0}{(1 + e)^2}, \qquad \omega = \sqrt{g / l} = (1 + e)\, \omega_0 ,

exact for a simple pendulum (the planar crane and the tower crane's two
modes).

``python -m baselines.evaluate`` runs the comparison command
(:mod:`baselines.cli`, also ``crane-shaping compare``). Gymnasium and
``crane_envs`` are imported only inside the functions that make envs.
"""

from __future__ import annotations

import csv
import functools
import json
import math
import sys
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from numpy.typing import NDArray

from baselines.policies import (
    general_solver_policy,
    make_policy,
    mi_zv_policy,
    mi_zvd_policy,
    robust_slew_policy,
)
from baselines.shapers import SHAPERS

__all__ = [
    "BACKENDS",
    "DEFAULT_EI_VTOL",
    "DEFAULT_POLICIES",
    "DRIVES",
    "IDENTIFIER_COLUMNS",
    "PLANAR_ID",
    "POLICY_PLUGINS",
    "SCENARIO_SETS",
    "TOWER_ID",
    "UNITS",
    "EvaluationResult",
    "PairedComparison",
    "PolicySpec",
    "PredictPolicy",
    "Rollout",
    "Scenario",
    "build_scenarios",
    "damping_scenarios",
    "default_suite",
    "disturbance_scenarios",
    "evaluate",
    "frequency_scenarios",
    "make_env",
    "mass_scenarios",
    "nominal_plant",
    "nominal_scenarios",
    "paired_comparison",
    "planar_policy_specs",
    "plugin_policy_specs",
    "policy_specs",
    "read_json",
    "record_traces",
    "rollout",
    "summary_markdown",
    "tower_policy_specs",
    "write_csv",
    "write_json",
    "write_summary",
]

PLANAR_ID = "crane_envs/PlanarCrane-v0"
TOWER_ID = "crane_envs/TowerCrane-v0"

DEFAULT_EI_VTOL = 0.005
"""EI tolerance of the default suite (fraction): 0.5 %, so the EI shaper leaves
well under 1 % of the vibration at its design frequency (EI leaves exactly
``vtol`` there)."""

IDENTIFIER_COLUMNS = ("env_id", "policy", "drive", "scenario_set", "scenario", "seed")
"""Columns that identify a row; all but ``policy`` pair rows in :func:`paired_comparison`."""

_PAIR_KEY = ("env_id", "drive", "scenario_set", "scenario", "seed")

UNITS: dict[str, str] = {
    "seed": "",
    "actuated": "inputs the policy drives",
    "frequency_error": "fraction (intended)",
    "cable_length": "m",
    "payload_mass": "kg",
    "damping_ratio": "1",
    "initial_swing": "rad",
    "model_frequency": "rad/s (lowest mode of the nominal model)",
    "plant_frequency": "rad/s (lowest mode of the plant)",
    "reference_duration": "s",
    "steps": "control steps",
    "residual_swing": "rad",
    "peak_swing": "rad",
    "move_time": "s",
    "settling_time": "s",
    "final_position_error": "m",
    "effort": "m/s (rad/s for slewing)",
    "clipped_steps": "control steps",
}
"""Unit of each numeric column of the tidy table (per-mode swings are in rad too)."""


class PredictPolicy(Protocol):
    """Anything with stable-baselines3's ``predict`` (shaped-command policies, SB3 models)."""

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[Any, Any]:
        """Return ``(action, state)`` for an observation."""
        ...


# ------------------------------------------------------------------ helpers
def _freeze(value: Any) -> Any:
    if isinstance(value, Mapping):
        return tuple(sorted((str(k), _freeze(v)) for k, v in value.items()))
    if isinstance(value, (list, tuple)):
        return tuple(_freeze(v) for v in value)
    if isinstance(value, np.ndarray):
        return tuple(_freeze(v) for v in value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    return value


def _items(value: Mapping[str, Any] | Iterable[tuple[str, Any]] | None) -> tuple[Any, ...]:
    if value is None:
        return ()
    mapping = value if isinstance(value, Mapping) else dict(value)
    frozen: tuple[Any, ...] = _freeze(mapping)
    return frozen


def _env_name(env_id: str) -> str:
    return env_id.rsplit("/", 1)[-1]


def make_env(env_id: str, **kwargs: Any) -> Any:
    """Return ``gymnasium.make(env_id, **kwargs)`` with the crane ids registered.

    Parameters
    ----------
    env_id : str
        A registered id, e.g. :data:`PLANAR_ID`.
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


# ---------------------------------------------------------------- scenarios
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
        Env id, e.g. :data:`PLANAR_ID`.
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
            object.__setattr__(self, name, _items(getattr(self, name)))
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


def nominal_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """Return the nominal plant, one scenario per seed.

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
    return [
        Scenario(env_id, "nominal", "nominal", s, env_kwargs or {}, {}, options or {})
        for s in _seeds(seeds)
    ]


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
    bad = [e for e in errors if not (math.isfinite(e) and e > -1.0)]
    if bad:
        raise ValueError(f"frequency errors must be finite and > -1, got {bad}")
    l0 = nominal_plant(env_id, env_kwargs)["cable_length"]
    return [
        Scenario(
            env_id,
            "frequency",
            f"frequency {_percent(e)}",
            s,
            env_kwargs or {},
            {"cable_length": l0 / (1.0 + e) ** 2},
            options or {},
            frequency_error=float(e),
        )
        for e in errors
        for s in _seeds(seeds)
    ]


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
    bad = [r for r in ratios if not (math.isfinite(r) and r > 0.0)]
    if bad:
        raise ValueError(f"mass ratios must be finite and > 0, got {bad}")
    m0 = nominal_plant(env_id, env_kwargs)["payload_mass"]
    return [
        Scenario(
            env_id,
            "mass",
            f"mass x{r:g}",
            s,
            env_kwargs or {},
            {"payload_mass": m0 * r},
            options or {},
        )
        for r in ratios
        for s in _seeds(seeds)
    ]


def damping_scenarios(
    env_id: str,
    seeds: int | Sequence[int] = 3,
    *,
    damping_ratios: Sequence[float] = (0.0, 0.02, 0.05),
    env_kwargs: Mapping[str, Any] | None = None,
    options: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """Unmodelled swing damping: the plant has ``damping_ratio``, the design the nominal one.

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
    bad = [z for z in damping_ratios if not (math.isfinite(z) and 0.0 <= z < 1.0)]
    if bad:
        raise ValueError(f"damping ratios must be in [0, 1), got {bad}")
    return [
        Scenario(
            env_id,
            "damping",
            f"damping {z:g}",
            s,
            env_kwargs or {},
            {"damping_ratio": float(z)},
            options or {},
        )
        for z in damping_ratios
        for s in _seeds(seeds)
    ]


def _swing_option(env_id: str, env_kwargs: Mapping[str, Any], angle: float) -> tuple[float, ...]:
    name = _env_name(env_id)
    if name.startswith("PlanarCrane"):
        if env_kwargs.get("double_pendulum", False):
            return (angle, angle, 0.0, 0.0)  # both links tilted by the angle, at rest
        return (angle, 0.0)
    if name.startswith("TowerCrane"):
        # payload offset (m) from the suspension point, tangential to the jib
        length = nominal_plant(env_id, env_kwargs)["cable_length"]
        psi = float(env_kwargs.get("slew_angle", 0.0))
        offset = length * math.sin(angle)
        return (-offset * math.sin(psi), offset * math.cos(psi), 0.0, 0.0)
    raise ValueError(
        f"disturbance scenarios know the swing option of {PLANAR_ID} and {TOWER_ID}, "
        f"not of {env_id}"
    )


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
        :data:`PLANAR_ID` or :data:`TOWER_ID`.
    seeds : int or sequence of int
        Number of seeds or the seeds.
    angles : sequence of float
        Initial swing angles (rad), in (-pi/2, pi/2).
    env_kwargs : mapping, optional
        Nominal configuration.
    options : mapping, optional
        Other reset options.
    """
    bad = [a for a in angles if not (math.isfinite(a) and abs(a) < 0.5 * math.pi)]
    if bad:
        raise ValueError(f"initial swing angles must be in (-pi/2, pi/2) rad, got {bad}")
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


SCENARIO_SETS: dict[str, Callable[..., list[Scenario]]] = {
    "nominal": nominal_scenarios,
    "frequency": frequency_scenarios,
    "mass": mass_scenarios,
    "damping": damping_scenarios,
    "disturbance": disturbance_scenarios,
}
"""Scenario-set builders by name, each called as ``f(env_id, seeds, env_kwargs=...)``."""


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


# ------------------------------------------------------------------ policies
@dataclass(frozen=True)
class PolicySpec:
    """How to build a policy and which env it needs.

    Parameters
    ----------
    name : str
        Label in the tables (unique per env).
    build : callable
        ``build(env) -> policy``; called once on the nominal env. The policy
        has SB3's ``predict`` (and optionally ``reset()``, called before each
        episode).
    env_kwargs : mapping, optional
        Env keyword arguments the policy needs (e.g. ``{"actuated":
        ("slew",)}``), applied to the nominal and the plant env alike.
    env_id : str, optional
        The only env the spec applies to (default: every env).
    description : str
        One line for the reports.
    drives : sequence of str, optional
        The only drives (``"ideal"``, ``"realistic"``) the spec is evaluated
        on, e.g. those a learned agent was trained for (default: every drive).
    """

    name: str
    build: Callable[[Any], Any] = field(compare=False)
    env_kwargs: Any = ()
    env_id: str | None = None
    description: str = ""
    drives: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        """Freeze ``env_kwargs`` and ``drives``."""
        object.__setattr__(self, "env_kwargs", _items(self.env_kwargs))
        object.__setattr__(self, "drives", tuple(self.drives))

    def applies_to(self, env_id: str, drive: str | None = None) -> bool:
        """Whether the spec is evaluated on ``env_id`` (with ``drive``, if given)."""
        if self.env_id is not None and self.env_id != env_id:
            return False
        return drive is None or not self.drives or drive in self.drives


_SINGLE_INPUT = tuple(n for n in SHAPERS if n not in ("zvdn", "si"))  # zvdn(n=1) is zvd


def _shaper_kwargs(name: str, ei_vtol: float) -> dict[str, float]:
    return {"vtol": ei_vtol} if name in ("ei", "ei2hump", "ei3hump") else {}


def planar_policy_specs(ei_vtol: float = DEFAULT_EI_VTOL) -> dict[str, PolicySpec]:
    """Policies available on the planar crane (the trolley driven), by name.

    ``unshaped`` and every single-input shaper of :data:`baselines.shapers.SHAPERS`
    with its default parameters (``zvdn`` and ``si`` aside), the EI family
    with ``vtol = ei_vtol``.

    Parameters
    ----------
    ei_vtol : float
        Vibration tolerance of the EI shapers (fraction).
    """
    specs = {
        "unshaped": PolicySpec(
            "unshaped",
            functools.partial(make_policy, "unshaped"),
            {},
            PLANAR_ID,
            "the raw reference (a rectangular velocity pulse), unshaped",
        )
    }
    for name in _SINGLE_INPUT:
        kw = _shaper_kwargs(name, ei_vtol)
        extra = f" (vtol = {ei_vtol:g})" if kw else ""
        specs[name] = PolicySpec(
            name,
            functools.partial(make_policy, name, **kw),
            {},
            PLANAR_ID,
            f"{name.upper().replace('_', '-')}{extra} shaping of the trolley's motion",
        )
    return specs


def tower_policy_specs(ei_vtol: float = DEFAULT_EI_VTOL) -> dict[str, PolicySpec]:
    """Policies available on the tower crane (base travels perpendicular to the jib), by name.

    ``unshaped`` is the base alone (the policy drives the slew, which holds
    still; the base follows its raw reference); the single-input shapers
    shape the base (``actuated=("base_x", "base_y")``); ``mi_zv`` and
    ``solver`` leave the base unshaped and slew the jib to cancel its swing;
    ``mi_zvd`` drives the base with the ZV-limited primary sequence and the
    jib with the secondary one.

    Parameters
    ----------
    ei_vtol : float
        Vibration tolerance of the EI shapers (fraction).
    """
    base = ("base_x", "base_y")
    specs = {
        "unshaped": PolicySpec(
            "unshaped",
            functools.partial(make_policy, "unshaped"),
            {"actuated": ("slew",)},
            TOWER_ID,
            "base alone: the base follows its raw reference, the jib holds still",
        )
    }
    for name in _SINGLE_INPUT:
        kw = _shaper_kwargs(name, ei_vtol)
        extra = f" (vtol = {ei_vtol:g})" if kw else ""
        specs[name] = PolicySpec(
            name,
            functools.partial(make_policy, name, **kw),
            {"actuated": base},
            TOWER_ID,
            f"{name.upper().replace('_', '-')}{extra} shaping of the base's motion; "
            "the jib holds still",
        )
    specs["mi_zv"] = PolicySpec(
        "mi_zv",
        functools.partial(mi_zv_policy, primary=base, secondary="slew"),
        {"actuated": ("slew",)},
        TOWER_ID,
        "MI-ZV: the base unshaped, the jib slews to cancel the swing",
    )
    specs["mi_zvd"] = PolicySpec(
        "mi_zvd",
        functools.partial(mi_zvd_policy, primary=("base_y",), secondary="slew"),
        {"actuated": (*base, "slew")},
        TOWER_ID,
        "MI-ZVD: the base limited to a ZV command, the jib makes the sum ZVD",
    )
    specs["solver"] = PolicySpec(
        "solver",
        functools.partial(general_solver_policy, primary="base_y", secondary="slew"),
        {"actuated": ("slew",)},
        TOWER_ID,
        "general multi-input solver: the base unshaped, the shortest jib compensation",
    )
    specs["robust_slew"] = PolicySpec(
        "robust_slew",
        robust_slew_policy,
        {"actuated": ("slew",)},
        TOWER_ID,
        "robust slew: the base unshaped, the jib's sequence designed over ±20 % on the "
        "jib's exact kinematics (centripetal included)",
    )
    return specs


DEFAULT_POLICIES: dict[str, tuple[str, ...]] = {
    PLANAR_ID: ("unshaped", *_SINGLE_INPUT),
    TOWER_ID: ("unshaped", "zv", "mi_zv", "mi_zvd", "solver", "robust_slew"),
}
"""Policies of the default comparison, per env."""

_POLICY_TABLES: dict[str, Callable[[float], dict[str, PolicySpec]]] = {
    PLANAR_ID: planar_policy_specs,
    TOWER_ID: tower_policy_specs,
}


POLICY_PLUGINS = "crane_shaping.policies"
"""Entry point group of packages that add policies to the comparison (``agents`` does).

Each entry point is a callable ``f(paths or None) -> list[PolicySpec]``.
"""


def plugin_policy_specs(
    paths: Sequence[str | Path] | None = None,
) -> tuple[list[PolicySpec], list[str]]:
    """Policy specs from the :data:`POLICY_PLUGINS` entry points (the learned agents).

    Parameters
    ----------
    paths : sequence of path, optional
        Passed to each plugin (for ``agents``: run folders; default its
        shipped agents).

    Returns
    -------
    specs : list of PolicySpec
    notes : list of str
        One line per plugin skipped because its optional dependencies are
        missing (only when ``paths`` is None; with ``paths`` the ImportError
        is raised).
    """
    from importlib.metadata import entry_points

    specs: list[PolicySpec] = []
    notes: list[str] = []
    for ep in sorted(entry_points(group=POLICY_PLUGINS), key=lambda e: e.name):
        try:
            specs += list(ep.load()(paths))
        except ImportError as exc:
            if paths is not None:
                raise
            notes.append(f"policies of {ep.name!r} skipped: {exc}")
    return specs, notes


def policy_specs(env_id: str, ei_vtol: float = DEFAULT_EI_VTOL) -> dict[str, PolicySpec]:
    """Baseline policies available on ``env_id``, by name (the planar or the tower table).

    Raises
    ------
    ValueError
        For an env without a policy table (the message lists those with one).
    """
    if env_id not in _POLICY_TABLES:
        raise ValueError(f"no baseline policies for {env_id!r}; envs: {list(_POLICY_TABLES)}")
    return _POLICY_TABLES[env_id](ei_vtol)


DRIVES: dict[str, dict[str, Any]] = {"ideal": {"ideal_drive": True}, "realistic": {}}
"""Nominal env keyword arguments of each drive: ``ideal`` (velocity follows the command at
once) and ``realistic`` (the env's default acceleration-limited drive)."""


def default_suite(
    envs: Sequence[str] = (PLANAR_ID, TOWER_ID),
    *,
    policies: Sequence[str] | None = None,
    scenario_sets: Sequence[str] = ("nominal", "frequency"),
    seeds: int | Sequence[int] = 3,
    drives: Sequence[str] = ("ideal", "realistic"),
    ei_vtol: float = DEFAULT_EI_VTOL,
) -> tuple[list[PolicySpec], list[Scenario]]:
    """Policy specs and scenarios of the comparison command.

    Parameters
    ----------
    envs : sequence of str
        :data:`PLANAR_ID` and/or :data:`TOWER_ID` (default configurations:
        planar cable 1 m, the trolley driven; tower l = 1.245 m, r = 0.8 m,
        jib along +x, base travel along y).
    policies : sequence of str, optional
        Policy names to keep (default :data:`DEFAULT_POLICIES` per env); a
        name is used on each env that offers it.
    scenario_sets : sequence of str
        Keys of :data:`SCENARIO_SETS`.
    seeds : int or sequence of int
        Number of seeds or the seeds.
    drives : sequence of str
        ``"ideal"`` (``ideal_drive=True``: velocity follows the command at
        once) and/or ``"realistic"`` (the env's default drive, acceleration
        limited).
    ei_vtol : float
        EI tolerance (fraction).

    Returns
    -------
    specs : list of PolicySpec
    scenarios : list of Scenario

    Raises
    ------
    ValueError
        For an unknown env, policy, scenario set or drive (the message lists
        the allowed values).
    """
    unknown_env = [e for e in envs if e not in _POLICY_TABLES]
    if unknown_env:
        raise ValueError(f"unknown envs {unknown_env}; allowed: {list(_POLICY_TABLES)}")
    unknown_drive = [d for d in drives if d not in DRIVES]
    if unknown_drive:
        raise ValueError(f"unknown drives {unknown_drive}; allowed: {list(DRIVES)}")
    tables = {e: _POLICY_TABLES[e](ei_vtol) for e in envs}
    if policies is not None:
        offered = sorted({n for t in tables.values() for n in t})
        unknown = [p for p in policies if p not in offered]
        if unknown:
            raise ValueError(f"unknown policies {unknown}; allowed: {offered}")
    specs: list[PolicySpec] = []
    for env_id in envs:
        names = DEFAULT_POLICIES[env_id] if policies is None else policies
        specs += [tables[env_id][n] for n in names if n in tables[env_id]]
    out: list[Scenario] = []
    for env_id in envs:
        for d in drives:
            out += build_scenarios(scenario_sets, env_id, seeds, env_kwargs=DRIVES[d])
    return specs, out


# ------------------------------------------------------------------ rollouts
@dataclass(frozen=True)
class Rollout:
    """One episode: its metrics and, if recorded, its trace.

    Attributes
    ----------
    metrics : dict
        The env's ``info["episode_metrics"]`` (rad, s, m; see
        :mod:`crane_envs.metrics`).
    steps : int
        Control steps taken.
    episode_return : float
        Sum of the rewards (depends on the env's reward weights; not a metric).
    initial_swing_amplitude : float
        Swing amplitude at reset (rad).
    time : ndarray, shape (n,) or None
        Time after each control step (s).
    swing_amplitude : ndarray, shape (n,) or None
        ``info["swing_amplitude"]`` after each step (rad).
    mode_swings : dict of str to ndarray
        Per-mode amplitudes ``info["swing_<mode>"]`` for the env's
        ``mode_names`` where the info has them (the tower's ``radial`` and
        ``tangential``), rad.
    actions : ndarray, shape (n, n_act) or None
        The actions taken.
    """

    metrics: dict[str, Any]
    steps: int
    episode_return: float
    initial_swing_amplitude: float
    time: NDArray[np.float64] | None = None
    swing_amplitude: NDArray[np.float64] | None = None
    mode_swings: dict[str, NDArray[np.float64]] = field(default_factory=dict)
    actions: NDArray[np.float64] | None = None


def rollout(
    env: Any,
    policy: PredictPolicy,
    seed: int,
    options: Mapping[str, Any] | None = None,
    record_trace: bool = False,
) -> Rollout:
    """Run one episode of ``policy`` in ``env`` to its end.

    Parameters
    ----------
    env : gymnasium.Env
        A crane env (its last step's info must hold ``episode_metrics``).
    policy : PredictPolicy
        Called as ``policy.predict(obs, None, episode_start, deterministic=True)``;
        its ``reset()``, if it has one, is called first.
    seed : int
        Reset seed.
    options : mapping, optional
        Reset options.
    record_trace : bool
        Keep the time, swing amplitudes and actions of every step.

    Returns
    -------
    Rollout
    """
    reset = getattr(policy, "reset", None)
    if callable(reset):
        reset()
    obs, info = env.reset(seed=int(seed), options=None if options is None else dict(options))
    initial = float(info.get("swing_amplitude", math.nan))
    modes = tuple(getattr(env.unwrapped, "mode_names", ()))
    times: list[float] = []
    amps: list[float] = []
    per_mode: dict[str, list[float]] = {m: [] for m in modes}
    actions: list[Any] = []
    control_dt = float(getattr(env.unwrapped, "control_dt", 1.0))
    start = np.ones(1, dtype=bool)
    total = 0.0
    steps = 0
    while True:
        action, _ = policy.predict(obs, None, start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, reward, terminated, truncated, info = env.step(action)
        steps += 1
        total += float(reward)
        if record_trace:
            times.append(steps * control_dt)
            amps.append(float(info["swing_amplitude"]))
            for m in modes:
                key = f"swing_{m}"
                if key in info:
                    per_mode[m].append(float(info[key]))
            actions.append(np.asarray(action, dtype=float).ravel())
        if terminated or truncated:
            break
    if "episode_metrics" not in info:
        raise RuntimeError("the episode ended without info['episode_metrics']")
    metrics = dict(info["episode_metrics"])
    if not record_trace:
        return Rollout(metrics, steps, total, initial)
    return Rollout(
        metrics,
        steps,
        total,
        initial,
        np.asarray(times),
        np.asarray(amps),
        {m: np.asarray(v) for m, v in per_mode.items() if len(v) == steps},
        np.asarray(actions),
    )


class _Progress:
    """A tqdm bar on stderr if tqdm is importable, else a plain counter; or nothing."""

    def __init__(self, total: int, enabled: bool, desc: str = "evaluating") -> None:
        self.total, self.count, self.enabled = total, 0, enabled
        self._bar: Any = None
        self._last = -1
        if enabled:
            try:
                from tqdm import tqdm
            except ImportError:
                self._bar = None
            else:
                self._bar = tqdm(total=total, desc=desc, unit="episode", file=sys.stderr)

    def update(self, n: int = 1) -> None:
        self.count += n
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.update(n)
            return
        percent = 100 * self.count // max(self.total, 1)
        if percent != self._last:
            self._last = percent
            print(f"\r{self.count}/{self.total} episodes", end="", file=sys.stderr, flush=True)

    def close(self) -> None:
        if not self.enabled:
            return
        if self._bar is not None:
            self._bar.close()
        else:
            print(file=sys.stderr)


def _lowest_frequency(env: Any) -> float:
    model = env.unwrapped.modal_model()
    return float(np.min(model.frequencies))


def _jobs(
    policies: Sequence[PolicySpec], scenarios: Sequence[Scenario]
) -> Iterator[tuple[PolicySpec, Scenario]]:
    for spec in policies:
        for sc in scenarios:
            if spec.applies_to(sc.env_id, sc.drive):
                yield spec, sc


# ------------------------------------------------------------------ results
class EvaluationResult:
    """A tidy table: one row (a dict) per policy, scenario and seed.

    Parameters
    ----------
    rows : sequence of dict
        The rows, all with the keys ``columns`` (missing values None).
    columns : sequence of str, optional
        Column order (default: keys in order of first appearance).
    descriptions : mapping, optional
        ``descriptions[env_id][policy]``: one line per policy, for reports.

    Notes
    -----
    Columns: the identifiers :data:`IDENTIFIER_COLUMNS`; ``actuated``, the
    plant parameters (``frequency_error``, ``cable_length``,
    ``payload_mass``, ``damping_ratio``, ``initial_swing``,
    ``model_frequency``, ``plant_frequency``, ``reference_duration``,
    ``steps``); then every key of ``episode_metrics``. Units: :data:`UNITS`.
    """

    def __init__(
        self,
        rows: Sequence[Mapping[str, Any]],
        columns: Sequence[str] | None = None,
        descriptions: Mapping[str, Mapping[str, str]] | None = None,
    ) -> None:
        if columns is None:
            seen: dict[str, None] = {}
            for r in rows:
                for k in r:
                    seen.setdefault(k, None)
            columns = list(seen)
        self.columns: tuple[str, ...] = tuple(columns)
        self.rows: list[dict[str, Any]] = [{c: r.get(c) for c in self.columns} for r in rows]
        self.descriptions: dict[str, dict[str, str]] = {
            e: dict(d) for e, d in (descriptions or {}).items()
        }

    def __len__(self) -> int:
        """Return the number of rows."""
        return len(self.rows)

    def __eq__(self, other: object) -> bool:
        """Compare columns, rows and descriptions."""
        if not isinstance(other, EvaluationResult):
            return NotImplemented
        return (self.columns, self.rows, self.descriptions) == (
            other.columns,
            other.rows,
            other.descriptions,
        )

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        """Size of the table."""
        return f"EvaluationResult({len(self.rows)} rows, {len(self.columns)} columns)"

    def select(self, **criteria: Any) -> EvaluationResult:
        """Return the rows whose columns equal the given values (a tuple or list: any of them).

        Examples
        --------
        ``result.select(env_id=PLANAR_ID, drive="ideal", scenario_set="nominal")``
        """
        unknown = [k for k in criteria if k not in self.columns]
        if unknown:
            raise ValueError(f"unknown columns {unknown}; columns: {list(self.columns)}")

        def keep(row: Mapping[str, Any]) -> bool:
            for k, v in criteria.items():
                if isinstance(v, (tuple, list, set, frozenset)):
                    if row[k] not in v:
                        return False
                elif row[k] != v:
                    return False
            return True

        return EvaluationResult([r for r in self.rows if keep(r)], self.columns, self.descriptions)

    def column(self, name: str) -> list[Any]:
        """Return the values of one column, in row order."""
        if name not in self.columns:
            raise ValueError(f"unknown column {name!r}; columns: {list(self.columns)}")
        return [r[name] for r in self.rows]

    def unique(self, name: str) -> list[Any]:
        """Return the distinct values of a column, in order of first appearance."""
        return list(dict.fromkeys(self.column(name)))

    def values(self, name: str) -> NDArray[np.float64]:
        """Return a numeric column as floats (None becomes NaN)."""
        return np.array([math.nan if v is None else float(v) for v in self.column(name)])


def _run_jobs(
    jobs: Sequence[tuple[PolicySpec, Scenario]], bar: _Progress | None = None
) -> list[dict[str, Any]]:
    """Rows of the jobs, in order: each policy built once per nominal env, envs reused."""
    built: dict[tuple[Any, ...], tuple[Any, float]] = {}
    envs: dict[tuple[Any, ...], Any] = {}
    rows: list[dict[str, Any]] = []
    try:
        for spec, sc in jobs:
            spec_kwargs = dict(spec.env_kwargs)
            nominal_kwargs = {**sc.nominal_env_kwargs(), **spec_kwargs}
            key = (id(spec), sc.env_id, _freeze(nominal_kwargs))
            if key not in built:
                nominal_env = make_env(sc.env_id, **nominal_kwargs)
                try:
                    built[key] = (spec.build(nominal_env), _lowest_frequency(nominal_env))
                finally:
                    nominal_env.close()
            policy, model_frequency = built[key]
            plant_kwargs = {**nominal_kwargs, **dict(sc.plant)}
            env_key = (sc.env_id, _freeze(plant_kwargs))
            if env_key not in envs:
                envs[env_key] = make_env(sc.env_id, **plant_kwargs)
            env = envs[env_key]
            result = rollout(env, policy, sc.seed, sc.reset_options())
            u = env.unwrapped
            config = getattr(u, "config", None)
            row: dict[str, Any] = {
                "env_id": sc.env_id,
                "policy": spec.name,
                "drive": sc.drive,
                "scenario_set": sc.scenario_set,
                "scenario": sc.name,
                "seed": sc.seed,
                "actuated": " ".join(getattr(u, "actuated", ())),
                "frequency_error": sc.frequency_error,
                "cable_length": getattr(config, "cable_length", None),
                "payload_mass": getattr(config, "payload_mass", None),
                "damping_ratio": getattr(config, "damping_ratio", None),
                "initial_swing": sc.initial_swing,
                "model_frequency": model_frequency,
                "plant_frequency": _lowest_frequency(env),
                "reference_duration": float(getattr(u, "reference_duration", math.nan)),
                "steps": result.steps,
            }
            row.update(result.metrics)
            rows.append(row)
            if bar is not None:
                bar.update()
    finally:
        for env in envs.values():
            env.close()
    return rows


BACKENDS = ("local", "ray")
"""Backends of :func:`evaluate`: this process, or Ray tasks (the ``ray`` extra)."""


def evaluate(
    policies: Sequence[PolicySpec],
    scenarios: Sequence[Scenario],
    *,
    progress: bool = True,
    backend: str = "local",
) -> EvaluationResult:
    """Run every policy on every scenario of its env; return the tidy table.

    Each policy is built once per (env id, nominal configuration) on the
    nominal env and evaluated unchanged on each scenario's plant env. The
    same call gives identical rows (the envs and the policies are
    deterministic, and each episode's move depends on its seed alone).

    Parameters
    ----------
    policies : sequence of PolicySpec
        Names must be unique per env.
    scenarios : sequence of Scenario
        Episodes to run.
    progress : bool
        Show a progress bar on stderr (tqdm if importable, else a counter).
    backend : {"local", "ray"}
        ``"local"`` runs the episodes one after the other in this process;
        ``"ray"`` runs them as Ray tasks (:func:`baselines.distributed.ray_rows`:
        the running Ray session, else a local Ray started for the call; the
        ``ray`` extra), with the same table, rows in the same order. The
        specs' ``build`` callables must pickle for ``"ray"``.

    Returns
    -------
    EvaluationResult
        Rows in the order policies x scenarios (scenarios of other envs skipped).
    """
    if backend not in BACKENDS:
        raise ValueError(f"unknown backend {backend!r}; allowed: {list(BACKENDS)}")
    envs_ids = list(dict.fromkeys(sc.env_id for sc in scenarios))
    descriptions: dict[str, dict[str, str]] = {}
    for env_id in envs_ids:
        names = [p.name for p in policies if p.applies_to(env_id)]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"policy names must be unique per env; {env_id} has {dup} twice")
        descriptions[env_id] = {p.name: p.description for p in policies if p.applies_to(env_id)}
    jobs = list(_jobs(policies, scenarios))
    bar = _Progress(len(jobs), progress)
    try:
        if backend == "ray":
            from baselines.distributed import ray_rows

            rows = ray_rows(jobs, on_done=bar.update)
        else:
            rows = _run_jobs(jobs, bar)
    finally:
        bar.close()
    return EvaluationResult(rows, descriptions=descriptions)


def record_traces(policies: Sequence[PolicySpec], scenario: Scenario) -> dict[str, Rollout]:
    """Run every policy that applies to ``scenario``'s env once, recording its trace.

    Each policy is built on the scenario's nominal env and run on its plant.
    """
    out: dict[str, Rollout] = {}
    for spec in policies:
        if not spec.applies_to(scenario.env_id, scenario.drive):
            continue
        nominal_kwargs = {**scenario.nominal_env_kwargs(), **dict(spec.env_kwargs)}
        nominal_env = make_env(scenario.env_id, **nominal_kwargs)
        try:
            policy = spec.build(nominal_env)
        finally:
            nominal_env.close()
        env = make_env(scenario.env_id, **{**nominal_kwargs, **dict(scenario.plant)})
        try:
            out[spec.name] = rollout(
                env, policy, scenario.seed, scenario.reset_options(), record_trace=True
            )
        finally:
            env.close()
    return out


# ---------------------------------------------------------- paired comparison
@dataclass(frozen=True)
class PairedComparison:
    """Two policies on the same scenarios and seeds: mean difference, ratio and bootstrap CIs.

    Attributes
    ----------
    policy_a, policy_b : str
        The policies; differences are ``a - b``, ratios ``mean(a) / mean(b)``.
    metric : str
        The compared column (its units, e.g. rad).
    n_pairs : int
        Matched episodes.
    mean_a, mean_b : float
        Means of the metric.
    mean_difference : float
        Mean of the paired differences ``a - b``.
    ratio : float
        ``mean_a / mean_b`` (inf or NaN when ``mean_b`` is 0).
    ci_low, ci_high : float
        Percentile bootstrap interval of the mean difference.
    ratio_ci_low, ratio_ci_high : float
        Percentile bootstrap interval of the ratio of means (NaN if undefined).
    confidence : float
        Level of the intervals.
    n_boot : int
        Bootstrap resamples (of the pairs, with replacement).
    seed : int
        Seed of the numpy Generator drawing them.
    """

    policy_a: str
    policy_b: str
    metric: str
    n_pairs: int
    mean_a: float
    mean_b: float
    mean_difference: float
    ratio: float
    ci_low: float
    ci_high: float
    ratio_ci_low: float
    ratio_ci_high: float
    confidence: float
    n_boot: int
    seed: int


def _ratio(a: float, b: float) -> float:
    if b == 0.0:
        return math.inf if a > 0.0 else math.nan
    return a / b


def paired_comparison(
    result: EvaluationResult,
    policy_a: str,
    policy_b: str,
    metric: str = "residual_swing",
    n_boot: int = 2000,
    seed: int = 0,
    *,
    confidence: float = 0.95,
) -> PairedComparison:
    """Compare two policies episode by episode on the scenarios and seeds they share.

    Rows are paired on ``env_id``, ``drive``, ``scenario_set``, ``scenario``
    and ``seed`` (:func:`EvaluationResult.select` first to compare within a
    subset). The interval is the percentile bootstrap of the mean paired
    difference over ``n_boot`` resamples of the pairs drawn by
    ``numpy.random.default_rng(seed)``: the same call gives the same interval.

    Parameters
    ----------
    result : EvaluationResult
        The table.
    policy_a, policy_b : str
        Policy names.
    metric : str
        A numeric column (default the residual swing, rad).
    n_boot : int
        Bootstrap resamples, >= 1.
    seed : int
        Bootstrap seed.
    confidence : float
        Interval level, in (0, 1).

    Returns
    -------
    PairedComparison

    Raises
    ------
    ValueError
        If no episode is shared, a pairing key appears twice for a policy,
        or the metric is missing for a shared episode.
    """
    if metric not in result.columns:
        raise ValueError(f"unknown metric {metric!r}; columns: {list(result.columns)}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    if int(n_boot) < 1:
        raise ValueError(f"n_boot must be >= 1, got {n_boot!r}")

    def table(policy: str) -> dict[tuple[Any, ...], Any]:
        out: dict[tuple[Any, ...], Any] = {}
        for row in result.rows:
            if row["policy"] != policy:
                continue
            key = tuple(row[k] for k in _PAIR_KEY)
            if key in out:
                raise ValueError(
                    f"policy {policy!r} has two rows for {dict(zip(_PAIR_KEY, key, strict=True))}"
                    "; select a subset first"
                )
            out[key] = row[metric]
        return out

    ta, tb = table(policy_a), table(policy_b)
    keys = [k for k in ta if k in tb]
    if not keys:
        raise ValueError(
            f"policies {policy_a!r} and {policy_b!r} share no scenario and seed "
            f"(policies in the table: {result.unique('policy')})"
        )
    missing = [k for k in keys if ta[k] is None or tb[k] is None]
    if missing:
        raise ValueError(f"{metric!r} is missing for {len(missing)} shared episodes")
    a = np.array([float(ta[k]) for k in keys])
    b = np.array([float(tb[k]) for k in keys])
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, a.size, size=(int(n_boot), a.size))
    boot_a = a[idx].mean(axis=1)
    boot_b = b[idx].mean(axis=1)
    q = [0.5 * (1.0 - confidence), 0.5 * (1.0 + confidence)]
    lo, hi = np.quantile(boot_a - boot_b, q)
    with np.errstate(divide="ignore", invalid="ignore"):
        boot_ratio = np.where(boot_b > 0.0, boot_a / np.where(boot_b > 0.0, boot_b, 1.0), np.nan)
    if np.all(np.isnan(boot_ratio)):
        rlo = rhi = math.nan
    else:
        rlo, rhi = np.nanquantile(boot_ratio, q)
    mean_a, mean_b = float(a.mean()), float(b.mean())
    return PairedComparison(
        policy_a,
        policy_b,
        metric,
        int(a.size),
        mean_a,
        mean_b,
        float(np.mean(a - b)),
        _ratio(mean_a, mean_b),
        float(lo),
        float(hi),
        float(rlo),
        float(rhi),
        float(confidence),
        int(n_boot),
        int(seed),
    )


# ------------------------------------------------------------------ writers
def _csv_value(v: Any) -> Any:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    return v


def write_csv(result: EvaluationResult, path: str | Path) -> Path:
    """Write the tidy table as CSV (floats at full precision, missing values empty)."""
    out = Path(path)
    with out.open("w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f, lineterminator="\n")
        writer.writerow(result.columns)
        for row in result.rows:
            writer.writerow([_csv_value(row[c]) for c in result.columns])
    return out


def _json_value(v: Any) -> Any:
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, np.generic):
        return _json_value(v.item())
    return v


def write_json(result: EvaluationResult, path: str | Path) -> Path:
    """Write the tidy table as JSON: ``{"columns", "units", "policies", "rows"}``.

    ``rows`` is a list of records; non-finite floats become null.
    """
    out = Path(path)
    doc = {
        "columns": list(result.columns),
        "units": {c: UNITS.get(c, "rad" if "swing" in c else "") for c in result.columns},
        "policies": result.descriptions,
        "rows": [{c: _json_value(r[c]) for c in result.columns} for r in result.rows],
    }
    out.write_text(json.dumps(doc, indent=1) + "\n", encoding="utf-8")
    return out


def read_json(path: str | Path) -> EvaluationResult:
    """Read a table written by :func:`write_json`."""
    doc = json.loads(Path(path).read_text(encoding="utf-8"))
    return EvaluationResult(doc["rows"], doc["columns"], doc.get("policies"))


# ------------------------------------------------------------------ summary
def _deg(x: float) -> float:
    return math.degrees(x)


def _fmt(x: float | None, digits: int = 3) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    if math.isinf(x):
        return "inf"
    if x == 0.0:
        return "0"
    return f"{x:.{digits}g}"


def _mean(result: EvaluationResult, column: str) -> float:
    v = result.values(column)
    return float(np.mean(v)) if v.size else math.nan


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return lines


def _mode_columns(result: EvaluationResult) -> list[str]:
    return [
        c
        for c in result.columns
        if c.startswith("residual_swing_") and any(v is not None for v in result.column(c))
    ]


_SET_TITLES = {
    "nominal": "nominal plant",
    "frequency": "natural-frequency error (cable length)",
    "mass": "payload mass error",
    "damping": "unmodelled damping",
    "disturbance": "initial swing",
}


def summary_markdown(
    result: EvaluationResult,
    *,
    baseline: str = "unshaped",
    n_boot: int = 2000,
    seed: int = 0,
    notes: Sequence[str] = (),
    title: str = "Input-shaping comparison",
) -> str:
    """Markdown report of a table: per env and scenario set, in degrees.

    For each env: the policies, then per scenario set a table of the mean
    residual swing (deg) per policy and drive, its ratio to ``baseline``'s on
    the same episodes, the per-mode residuals where the env has several modes
    (the tower's radial and tangential), the peak swing (deg) and the move
    time (s); the residual swing against the frequency error (the robustness
    curve, with the nominal plant at 0 %); and the paired comparisons of
    each policy against ``baseline`` (mean difference with its bootstrap
    95 % interval, ratio of means).

    Parameters
    ----------
    result : EvaluationResult
        The table.
    baseline : str
        Policy the others are compared with (skipped where absent).
    n_boot, seed : int
        Bootstrap resamples and seed of :func:`paired_comparison`.
    notes : sequence of str
        Bullet points under the title.
    title : str
        Top heading.
    """
    lines = [f"# {title}", ""]
    if notes:
        lines += [f"- {n}" for n in notes] + [""]
    for env_id in result.unique("env_id"):
        env_rows = result.select(env_id=env_id)
        lines += [f"## {_env_name(env_id)}", ""]
        desc = result.descriptions.get(env_id, {})
        for p in env_rows.unique("policy"):
            lines.append(f"- `{p}`: {desc.get(p, '')}".rstrip(": "))
        lines.append("")
        modes = _mode_columns(env_rows)
        drives = env_rows.unique("drive")
        policies = env_rows.unique("policy")
        for sset in env_rows.unique("scenario_set"):
            set_rows = env_rows.select(scenario_set=sset)
            names = ", ".join(set_rows.unique("scenario"))
            n_seeds = len(set_rows.unique("seed"))
            lines += [
                f"### {_SET_TITLES.get(sset, sset)}",
                "",
                f"Scenarios: {names}; {n_seeds} seed(s) each. Means over them.",
                "",
            ]
            header = ["policy", "drive", "residual swing (deg)", f"ratio to {baseline}"]
            header += [c.replace("residual_swing_", "") + " residual (deg)" for c in modes]
            header += ["peak swing (deg)", "move time (s)"]
            body = []
            for d in drives:
                base = set_rows.select(drive=d, policy=baseline)
                base_mean = _mean(base, "residual_swing") if len(base) else math.nan
                for p in policies:
                    sub = set_rows.select(drive=d, policy=p)
                    if not len(sub):
                        continue
                    res = _mean(sub, "residual_swing")
                    row = [
                        f"`{p}`",
                        d,
                        _fmt(_deg(res)),
                        _fmt(_ratio(res, base_mean)) if len(base) else "n/a",
                    ]
                    row += [_fmt(_deg(_mean(sub, c))) for c in modes]
                    row += [_fmt(_deg(_mean(sub, "peak_swing"))), f"{_mean(sub, 'move_time'):.2f}"]
                    body.append(row)
            lines += [*_table(header, body), ""]
        if "frequency" in env_rows.unique("scenario_set"):
            lines += _robustness_table(env_rows, drives, policies)
        if baseline in policies:
            lines += _comparison_table(env_rows, drives, policies, baseline, n_boot, seed)
    return "\n".join(lines).rstrip() + "\n"


def _robustness_table(
    env_rows: EvaluationResult, drives: Sequence[str], policies: Sequence[str]
) -> list[str]:
    freq = env_rows.select(scenario_set=("frequency", "nominal"))
    errors = sorted({float(e) for e in freq.column("frequency_error")})
    header = ["policy", "drive", *[f"{100 * e:+g} %" for e in errors]]
    body = []
    for d in drives:
        for p in policies:
            sub = freq.select(drive=d, policy=p)
            if not len(sub):
                continue
            cells = []
            for e in errors:
                at = sub.select(frequency_error=e)
                cells.append(_fmt(_deg(_mean(at, "residual_swing"))) if len(at) else "n/a")
            body.append([f"`{p}`", d, *cells])
    return [
        "### residual swing (deg) against natural-frequency error",
        "",
        "Plant frequency = (1 + error) x the nominal model's, by the cable length;"
        " 0 % is the nominal set.",
        "",
        *_table(header, body),
        "",
    ]


def _comparison_table(
    env_rows: EvaluationResult,
    drives: Sequence[str],
    policies: Sequence[str],
    baseline: str,
    n_boot: int,
    seed: int,
) -> list[str]:
    header = [
        "policy",
        "drive",
        "scenario set",
        "pairs",
        "mean difference (deg)",
        "95 % CI (deg)",
        "ratio of means",
    ]
    body = []
    for d in drives:
        for sset in env_rows.unique("scenario_set"):
            sub = env_rows.select(drive=d, scenario_set=sset)
            for p in policies:
                if p == baseline or not len(sub.select(policy=p)):
                    continue
                try:
                    c = paired_comparison(sub, p, baseline, n_boot=n_boot, seed=seed)
                except ValueError:
                    continue
                body.append(
                    [
                        f"`{p}`",
                        d,
                        sset,
                        str(c.n_pairs),
                        _fmt(_deg(c.mean_difference)),
                        f"[{_fmt(_deg(c.ci_low))}, {_fmt(_deg(c.ci_high))}]",
                        _fmt(c.ratio),
                    ]
                )
    return [
        f"### paired comparison against `{baseline}` (residual swing)",
        "",
        f"Same scenarios and seeds; difference = policy - {baseline}; percentile bootstrap"
        f" over the pairs ({n_boot} resamples, seed {seed}).",
        "",
        *_table(header, body),
        "",
    ]


def write_summary(result: EvaluationResult, path: str | Path, **kwargs: Any) -> Path:
    """Write :func:`summary_markdown` (keyword arguments passed on) to ``path``."""
    out = Path(path)
    out.write_text(summary_markdown(result, **kwargs), encoding="utf-8")
    return out


if __name__ == "__main__":  # pragma: no cover - the command is tested through baselines.cli
    from baselines.cli import compare_main

    raise SystemExit(compare_main(prog="python -m baselines.evaluate"))
