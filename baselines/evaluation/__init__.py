"""Evaluation harness: rollouts of ``predict`` policies over scenario sets, and their tables.

One module per concern; this package re-exports their public names
(``from baselines.evaluation import evaluate, PolicySpec``):

:mod:`~baselines.evaluation.scenarios`
    :class:`Scenario` (one episode: env, nominal configuration, plant
    deviation, move, seed), the scenario-set builders and
    :data:`SCENARIO_SETS` (plant error, wind, wide error, sensors, the
    Latin-hypercube campaign), :func:`nominal_plant`, :func:`make_env`.
:mod:`~baselines.evaluation.registry`
    :class:`PolicySpec`, the env table :data:`ENVS` with the planar and tower
    policy tables (derived from :data:`baselines.shapers.SHAPER_TABLE`),
    plugin policies (the ``crane_shaping.policies`` entry points),
    the feedback baselines (:data:`FEEDBACK`), :data:`DEFAULT_POLICIES`,
    :func:`default_suite`.
:mod:`~baselines.evaluation.rollout`
    :class:`Rollout`, :func:`rollout`, :func:`record_traces`.
:mod:`~baselines.evaluation.runner`
    :func:`evaluate`, with the local and the Ray backend
    (:mod:`~baselines.evaluation.ray_backend`, the ``ray`` extra).
:mod:`~baselines.evaluation.table`
    :class:`EvaluationResult`, the tidy table (SI units, rad).
:mod:`~baselines.evaluation.statistics`
    :func:`paired_comparison`, :class:`PairedComparison` (seeded bootstrap),
    :func:`signed_rank_tests` (Wilcoxon, Holm-corrected).
:mod:`~baselines.evaluation.reports`
    CSV and JSON writers and reader, :func:`summary_markdown` (degrees),
    :func:`headline_lines` (the short summary).
:mod:`~baselines.evaluation.pareto`
    The Pareto view (residual swing against move time): :func:`pareto_front`,
    :func:`pareto_points`, :func:`write_pareto_csv`.

Every policy is built **once, on the nominal env** (a shaper is always
designed from the nominal model) and run unchanged on each scenario's plant.
Importing the package loads neither gymnasium's envs nor pymunk, torch or
matplotlib: envs are made inside the functions that run them.
"""

from __future__ import annotations

from baselines.evaluation.pareto import (
    ParetoPoint,
    dominates,
    pareto_front,
    pareto_markdown,
    pareto_points,
    write_pareto_csv,
)
from baselines.evaluation.registry import (
    DEFAULT_POLICIES,
    ENV_ALIASES,
    ENVS,
    FEEDBACK,
    PLANAR_ID,
    POLICY_PLUGINS,
    TOWER_ID,
    EnvInfo,
    PolicySpec,
    default_policies,
    default_suite,
    planar_policy_specs,
    plugin_policy_specs,
    policy_specs,
    tower_policy_specs,
)
from baselines.evaluation.reports import (
    best_policy_table,
    headline_lines,
    read_json,
    summary_markdown,
    write_csv,
    write_json,
)
from baselines.evaluation.rollout import PredictPolicy, Rollout, record_traces, rollout
from baselines.evaluation.runner import BACKENDS, evaluate
from baselines.evaluation.scenarios import (
    DEFAULT_SCENARIO_SETS,
    DRIVES,
    SCENARIO_SETS,
    Scenario,
    ScenarioSet,
    build_scenarios,
    campaign_scenarios,
    damping_scenarios,
    disturbance_scenarios,
    env_name,
    frequency_scenarios,
    make_env,
    mass_scenarios,
    nominal_plant,
    nominal_scenarios,
    sensor_scenarios,
    wide_scenarios,
    wind_scenarios,
)
from baselines.evaluation.statistics import (
    MIN_PAIRS,
    PairedComparison,
    SignedRankTest,
    holm,
    paired_comparison,
    signed_rank_tests,
)
from baselines.evaluation.table import IDENTIFIER_COLUMNS, UNITS, EvaluationResult, mode_columns
from baselines.shapers import DEFAULT_EI_VTOL

__all__ = [
    "BACKENDS",
    "DEFAULT_EI_VTOL",
    "DEFAULT_POLICIES",
    "DEFAULT_SCENARIO_SETS",
    "DRIVES",
    "ENVS",
    "ENV_ALIASES",
    "FEEDBACK",
    "IDENTIFIER_COLUMNS",
    "MIN_PAIRS",
    "PLANAR_ID",
    "POLICY_PLUGINS",
    "SCENARIO_SETS",
    "TOWER_ID",
    "UNITS",
    "EnvInfo",
    "EvaluationResult",
    "PairedComparison",
    "ParetoPoint",
    "PolicySpec",
    "PredictPolicy",
    "Rollout",
    "Scenario",
    "ScenarioSet",
    "SignedRankTest",
    "best_policy_table",
    "build_scenarios",
    "campaign_scenarios",
    "damping_scenarios",
    "default_policies",
    "default_suite",
    "disturbance_scenarios",
    "dominates",
    "env_name",
    "evaluate",
    "frequency_scenarios",
    "headline_lines",
    "holm",
    "make_env",
    "mass_scenarios",
    "mode_columns",
    "nominal_plant",
    "nominal_scenarios",
    "paired_comparison",
    "pareto_front",
    "pareto_markdown",
    "pareto_points",
    "planar_policy_specs",
    "plugin_policy_specs",
    "policy_specs",
    "read_json",
    "record_traces",
    "rollout",
    "sensor_scenarios",
    "signed_rank_tests",
    "summary_markdown",
    "tower_policy_specs",
    "wide_scenarios",
    "wind_scenarios",
    "write_csv",
    "write_json",
    "write_pareto_csv",
]
