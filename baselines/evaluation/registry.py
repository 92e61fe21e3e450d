"""The policy registry and the env table: which policies the comparison runs on which crane.

A :class:`PolicySpec` names a policy, says how to build it from an env and
which env keyword arguments it needs (e.g. which inputs it drives). Each env
of the comparison has an entry in :data:`ENVS` (its id, its short name, its
policy table and the notes of the reports); the policy tables derive their
shaper policies from :data:`baselines.shapers.SHAPER_TABLE`:

- planar crane (the trolley driven): ``unshaped`` and every compared
  single-input shaper;
- tower crane (the base travels perpendicular to the jib): ``unshaped`` (the
  base alone), every compared single-input shaper shaping the base, and the
  multi-input designs with their wiring on the tower (which input is the
  primary, which compensates);
- on both, the feedback baselines of :mod:`baselines.feedback` (:data:`FEEDBACK`).

:data:`DEFAULT_POLICIES` (per env) are ``unshaped`` and the shapers on offer;
where multi-input designs are on offer, the single-input shapers are
represented by the benchmark ones (ZV). Packages add policies through the
:data:`POLICY_PLUGINS` entry points (the learned agents of ``agents``).
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NamedTuple

from baselines.evaluation.scenarios import (
    DEFAULT_SCENARIO_SETS,
    DRIVES,
    Scenario,
    build_scenarios,
    env_name,
    frozen_items,
)
from baselines.feedback import lqr_policy, pd_policy, shaped_lqr_policy
from baselines.policies import (
    general_solver_policy,
    make_policy,
    mi_zv_policy,
    mi_zvd_policy,
    robust_slew_policy,
)
from baselines.shapers import DEFAULT_EI_VTOL, SHAPER_TABLE, shaper_infos

__all__ = [
    "DEFAULT_POLICIES",
    "ENVS",
    "ENV_ALIASES",
    "FEEDBACK",
    "PLANAR_ID",
    "POLICY_PLUGINS",
    "TOWER_ID",
    "EnvInfo",
    "PolicySpec",
    "default_policies",
    "default_suite",
    "planar_policy_specs",
    "plugin_policy_specs",
    "policy_specs",
    "tower_policy_specs",
]

PLANAR_ID = "crane_envs/PlanarCrane-v0"
"""The planar crane's env id (an entry of :data:`ENVS`)."""

TOWER_ID = "crane_envs/TowerCrane-v0"
"""The tower crane's env id (an entry of :data:`ENVS`)."""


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
        object.__setattr__(self, "env_kwargs", frozen_items(self.env_kwargs))
        object.__setattr__(self, "drives", tuple(self.drives))

    def applies_to(self, env_id: str, drive: str | None = None) -> bool:
        """Whether the spec is evaluated on ``env_id`` (with ``drive``, if given)."""
        if self.env_id is not None and self.env_id != env_id:
            return False
        return drive is None or not self.drives or drive in self.drives


# ------------------------------------------------------------------ policy tables
def _parameter_text(parameters: Mapping[str, float]) -> str:
    if not parameters:
        return ""
    return " (" + ", ".join(f"{k} = {v:g}" for k, v in parameters.items()) + ")"


def _single_input_specs(
    env_id: str, ei_vtol: float, env_kwargs: Mapping[str, Any], what: str
) -> dict[str, PolicySpec]:
    """One spec per compared single-input shaper of the table, described by its label."""
    specs = {}
    for info in shaper_infos(inputs="single", compared=True):
        kw = info.parameters_for({"vtol": ei_vtol})
        specs[info.name] = PolicySpec(
            info.name,
            functools.partial(make_policy, info.name, **kw),
            env_kwargs,
            env_id,
            f"{info.label}{_parameter_text(kw)} {what}",
        )
    return specs


FEEDBACK: Mapping[str, Mapping[str, tuple[Callable[[Any], Any], dict[str, Any], str]]] = {
    PLANAR_ID: {
        "lqr": (lqr_policy, {}, "LQR: the finite-horizon LQ regulator of the move, then holding"),
        "pd": (pd_policy, {}, "PD swing damping (angle feedback) around the raw reference"),
        "zvd_lqr": (
            functools.partial(shaped_lqr_policy, shaper="zvd"),
            {},
            "a ZVD-shaped reference and its nominal swing tracked by the LQR",
        ),
    },
    TOWER_ID: {
        "lqr": (
            lqr_policy,
            {"actuated": ("slew",)},
            "LQR through the slew: the base unshaped, the jib regulates the swing",
        ),
        "lqr_base": (
            lqr_policy,
            {"actuated": ("base_x", "base_y", "slew")},
            "LQR of the base and the slew (the regulator drives both)",
        ),
        "pd": (
            pd_policy,
            {"actuated": ("slew",)},
            "PD swing damping through the slew; the base unshaped",
        ),
        "zvd_lqr": (
            functools.partial(shaped_lqr_policy, shaper="zvd"),
            {"actuated": ("base_x", "base_y", "slew")},
            "the base's ZVD-shaped reference tracked by the LQR of the base and the slew",
        ),
    },
}
"""The feedback baselines on each env: ``name -> (builder, env arguments, description)``."""


def _feedback_specs(env_id: str) -> dict[str, PolicySpec]:
    return {
        name: PolicySpec(name, build, kwargs, env_id, text)
        for name, (build, kwargs, text) in FEEDBACK[env_id].items()
    }


def planar_policy_specs(ei_vtol: float = DEFAULT_EI_VTOL) -> dict[str, PolicySpec]:
    """Policies available on the planar crane (the trolley driven), by name.

    ``unshaped`` and every compared single-input shaper of
    :data:`baselines.shapers.SHAPER_TABLE` with its table parameters, those
    with a ``vtol`` (the EI family) designed with ``vtol = ei_vtol``.

    Parameters
    ----------
    ei_vtol : float
        Vibration tolerance of the EI shapers (fraction).
    """
    return {
        "unshaped": PolicySpec(
            "unshaped",
            functools.partial(make_policy, "unshaped"),
            {},
            PLANAR_ID,
            "the raw reference (a rectangular velocity pulse), unshaped",
        ),
        **_single_input_specs(PLANAR_ID, ei_vtol, {}, "shaping of the trolley's motion"),
        **_feedback_specs(PLANAR_ID),
    }


class _Wiring(NamedTuple):
    """How a multi-input design is applied on an env: builder, env arguments, what it does."""

    build: Callable[[Any], Any]
    env_kwargs: dict[str, Any]
    how: str


_TOWER_BASE = ("base_x", "base_y")

_TOWER_MULTI_INPUT: dict[str, _Wiring] = {
    "mi_zv": _Wiring(
        functools.partial(mi_zv_policy, primary=_TOWER_BASE, secondary="slew"),
        {"actuated": ("slew",)},
        "the base unshaped, the jib slews to cancel the swing",
    ),
    "mi_zvd": _Wiring(
        functools.partial(mi_zvd_policy, primary=("base_y",), secondary="slew"),
        {"actuated": (*_TOWER_BASE, "slew")},
        "the base limited to a ZV command, the jib makes the sum ZVD",
    ),
    "solver": _Wiring(
        functools.partial(general_solver_policy, primary="base_y", secondary="slew"),
        {"actuated": ("slew",)},
        "the base unshaped, the shortest jib compensation",
    ),
    "robust_slew": _Wiring(
        robust_slew_policy,
        {"actuated": ("slew",)},
        "the base unshaped, the jib's sequence designed over ±20 % on the jib's exact "
        "kinematics (centripetal included)",
    ),
}
"""The tower crane's wiring of the multi-input designs of the shaper table, by name."""


def tower_policy_specs(ei_vtol: float = DEFAULT_EI_VTOL) -> dict[str, PolicySpec]:
    """Policies available on the tower crane (base travels perpendicular to the jib), by name.

    ``unshaped`` is the base alone (the policy drives the slew, which holds
    still; the base follows its raw reference); the single-input shapers
    shape the base (``actuated=("base_x", "base_y")``); ``mi_zv`` and
    ``solver`` leave the base unshaped and slew the jib to cancel its swing;
    ``mi_zvd`` drives the base with the ZV-limited primary sequence and the
    jib with the secondary one; ``robust_slew`` slews the jib by the robust
    compensation of :mod:`baselines.slew`.

    Parameters
    ----------
    ei_vtol : float
        Vibration tolerance of the EI shapers (fraction).
    """
    specs = {
        "unshaped": PolicySpec(
            "unshaped",
            functools.partial(make_policy, "unshaped"),
            {"actuated": ("slew",)},
            TOWER_ID,
            "base alone: the base follows its raw reference, the jib holds still",
        ),
        **_single_input_specs(
            TOWER_ID,
            ei_vtol,
            {"actuated": _TOWER_BASE},
            "shaping of the base's motion; the jib holds still",
        ),
    }
    for info in shaper_infos(inputs="multi", compared=True):
        wiring = _TOWER_MULTI_INPUT.get(info.name)
        if wiring is not None:
            specs[info.name] = PolicySpec(
                info.name, wiring.build, wiring.env_kwargs, TOWER_ID, f"{info.label}: {wiring.how}"
            )
    specs.update(_feedback_specs(TOWER_ID))
    return specs


# ------------------------------------------------------------------ the env table
@dataclass(frozen=True)
class EnvInfo:
    """An env of the comparison: its id, short name, policy table and report notes.

    Parameters
    ----------
    env_id : str
        The registered id (``"crane_envs/PlanarCrane-v0"``).
    short_name : str
        Name on the command line and in file names (``"planar"``).
    policy_table : callable
        ``policy_table(ei_vtol) -> {name: PolicySpec}``: the policies offered
        on the env.
    note : str
        One line on the default configuration, for the summary.
    policy_note : str
        What the policies drive on the env, for ``--help``.
    """

    env_id: str
    short_name: str
    policy_table: Callable[[float], dict[str, PolicySpec]] = field(compare=False)
    note: str = ""
    policy_note: str = ""

    @property
    def name(self) -> str:
        """The env's name without its namespace (``"PlanarCrane-v0"``)."""
        return env_name(self.env_id)


ENVS: dict[str, EnvInfo] = {
    e.env_id: e
    for e in (
        EnvInfo(
            PLANAR_ID,
            "planar",
            planar_policy_specs,
            "PlanarCrane-v0: cable 1 m, payload 1 kg, no damping; the policy drives the trolley.",
            "the shapers shape the trolley's motion",
        ),
        EnvInfo(
            TOWER_ID,
            "tower",
            tower_policy_specs,
            "TowerCrane-v0: cable 1.245 m, trolley radius 0.8 m, jib along +x, the base "
            "travels perpendicular to it (along y) at up to 0.2 m/s.",
            "unshaped is the base alone, the single-input shapers shape the base, the "
            "multi-input designs slew the jib to compensate",
        ),
    )
}
"""The envs of the comparison by id, in the order of the reports."""

ENV_ALIASES: dict[str, str] = {
    **{e.short_name: e.env_id for e in ENVS.values()},
    **{e.name: e.env_id for e in ENVS.values()},
    **{e.env_id: e.env_id for e in ENVS.values()},
}
"""Names the comparison accepts for an env (short name, name, id), and the id each stands for."""


def policy_specs(env_id: str, ei_vtol: float = DEFAULT_EI_VTOL) -> dict[str, PolicySpec]:
    """Baseline policies available on ``env_id``, by name (its table in :data:`ENVS`).

    Parameters
    ----------
    env_id : str
        An id of :data:`ENVS`.
    ei_vtol : float
        Vibration tolerance of the EI shapers (fraction).

    Raises
    ------
    ValueError
        For an env without a policy table (the message lists those with one).
    """
    if env_id not in ENVS:
        raise ValueError(f"no baseline policies for {env_id!r}; envs: {list(ENVS)}")
    return ENVS[env_id].policy_table(ei_vtol)


def default_policies(env_id: str) -> tuple[str, ...]:
    """Policies of the default comparison on ``env_id``, derived from the shaper table.

    ``unshaped``, then the env's shaper policies in the order of
    :data:`baselines.shapers.SHAPER_TABLE`: every one if the env offers only
    single-input shapers; else the multi-input designs and the benchmark
    single-input shapers (:attr:`baselines.shapers.ShaperInfo.benchmark`);
    then the env's feedback baselines (:data:`FEEDBACK`).

    Raises
    ------
    ValueError
        For an env without a policy table.
    """
    table = policy_specs(env_id)
    shapers = {n: SHAPER_TABLE[n] for n in table if n in SHAPER_TABLE}
    multi = any(i.inputs == "multi" for i in shapers.values())
    keep = [n for n, i in shapers.items() if i.inputs == "multi" or i.benchmark or not multi]
    keep += [n for n in FEEDBACK.get(env_id, {}) if n in table]
    return ("unshaped", *keep) if "unshaped" in table else tuple(keep)


class _DefaultPolicies(Mapping[str, tuple[str, ...]]):
    """:func:`default_policies` of every env of :data:`ENVS`, read when looked up."""

    def __getitem__(self, env_id: str) -> tuple[str, ...]:
        """Return the default policies of ``env_id``."""
        if env_id not in ENVS:
            raise KeyError(env_id)
        return default_policies(env_id)

    def __iter__(self) -> Iterator[str]:
        """Iterate over the env ids."""
        return iter(ENVS)

    def __len__(self) -> int:
        """Return the number of envs."""
        return len(ENVS)

    def __repr__(self) -> str:
        """Show the table."""
        return f"DEFAULT_POLICIES({dict(self)})"


DEFAULT_POLICIES: Mapping[str, tuple[str, ...]] = _DefaultPolicies()
"""Policies of the default comparison, per env id (:func:`default_policies`)."""


# ------------------------------------------------------------------ plugins and the suite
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


def default_suite(
    envs: Sequence[str] = tuple(ENVS),
    *,
    policies: Sequence[str] | None = None,
    scenario_sets: Sequence[str] = DEFAULT_SCENARIO_SETS,
    seeds: int | Sequence[int] = 5,
    drives: Sequence[str] = tuple(DRIVES),
    ei_vtol: float = DEFAULT_EI_VTOL,
) -> tuple[list[PolicySpec], list[Scenario]]:
    """Policy specs and scenarios of the comparison command.

    Parameters
    ----------
    envs : sequence of str
        Ids of :data:`ENVS` (default configurations: planar cable 1 m, the
        trolley driven; tower l = 1.245 m, r = 0.8 m, jib along +x, base
        travel along y).
    policies : sequence of str, optional
        Policy names to keep (default :data:`DEFAULT_POLICIES` per env); a
        name is used on each env that offers it.
    scenario_sets : sequence of str
        Keys of :data:`baselines.evaluation.scenarios.SCENARIO_SETS`.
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
    unknown_env = [e for e in envs if e not in ENVS]
    if unknown_env:
        raise ValueError(f"unknown envs {unknown_env}; allowed: {list(ENVS)}")
    unknown_drive = [d for d in drives if d not in DRIVES]
    if unknown_drive:
        raise ValueError(f"unknown drives {unknown_drive}; allowed: {list(DRIVES)}")
    tables = {e: policy_specs(e, ei_vtol) for e in envs}
    if policies is not None:
        offered = sorted({n for t in tables.values() for n in t})
        unknown = [p for p in policies if p not in offered]
        if unknown:
            raise ValueError(f"unknown policies {unknown}; allowed: {offered}")
    specs: list[PolicySpec] = []
    for env_id in envs:
        names = default_policies(env_id) if policies is None else policies
        specs += [tables[env_id][n] for n in names if n in tables[env_id]]
    out: list[Scenario] = []
    for env_id in envs:
        for d in drives:
            out += build_scenarios(scenario_sets, env_id, seeds, env_kwargs=DRIVES[d])
    return specs, out
