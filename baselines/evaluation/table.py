"""The tidy table of an evaluation: one row per policy, scenario and seed.

:class:`EvaluationResult` holds the rows (dicts) with the identifiers
(:data:`IDENTIFIER_COLUMNS`), the plant parameters and every entry of the
env's ``info["episode_metrics"]`` (:mod:`crane_envs.metrics`); :data:`UNITS`
gives the unit of each numeric column (angles in rad, SI units).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["IDENTIFIER_COLUMNS", "UNITS", "EvaluationResult", "mode_columns"]

IDENTIFIER_COLUMNS = ("env_id", "policy", "drive", "scenario_set", "scenario", "seed")
"""Columns that identify a row; all but ``policy`` pair the rows of two policies
(:func:`baselines.evaluation.statistics.paired_comparison`)."""

UNITS: dict[str, str] = {
    "seed": "",
    "actuated": "inputs the policy drives",
    "frequency_error": "fraction (intended)",
    "cable_length": "m",
    "payload_mass": "kg",
    "damping_ratio": "1",
    "initial_swing": "rad",
    "wind_speed": "m/s (mean, at the plant)",
    "angle_noise": "rad (std of the swing sensor's noise)",
    "model_frequency": "rad/s (lowest mode of the nominal model)",
    "plant_frequency": "rad/s (lowest mode of the plant)",
    "reference_duration": "s",
    "steps": "control steps",
    "residual_swing": "rad (largest over the 5 s after the move)",
    "residual_swing_rms": "rad (over the same window)",
    "residual_swing_p95": "rad (95th percentile over the same window)",
    "peak_swing": "rad",
    "move_time": "s",
    "settling_time": "s",
    "final_position_error": "m",
    "effort": "m/s (rad/s for slewing)",
    "clipped_steps": "control steps",
}
"""Unit of each numeric column of the tidy table (per-mode swings are in rad too)."""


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
        ``result.select(env_id="crane_envs/PlanarCrane-v0", drive="ideal")``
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


def mode_columns(result: EvaluationResult) -> list[str]:
    """Return the per-mode residual-swing columns with a value in some row.

    ``residual_swing_<mode>`` (rad) for the modes of multi-mode envs (the
    tower's ``radial`` and ``tangential``), in column order.
    """
    statistics = ("residual_swing_rms", "residual_swing_p95")  # of the swing, not of a mode
    return [
        c
        for c in result.columns
        if c.startswith("residual_swing_")
        and c not in statistics
        and any(v is not None for v in result.column(c))
    ]
