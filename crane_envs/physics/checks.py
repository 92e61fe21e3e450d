"""Argument checks shared by the models and the envs: every error names the argument.

Each check takes the argument's name as the user wrote it (``hoist_max_speed``,
not a field of an internal object), refuses values of the wrong type (strings,
``None``, booleans where a number is meant, sequences of the wrong length) and
values outside the documented range with a ``ValueError`` that names the
argument and says what is allowed, and returns the value as a Python
``float`` (or a tuple of them, or a ``bool``).

The ranges are physical: wide enough for any crane or laboratory model, and
narrow enough that no quantity the models derive from them (frequencies,
pulse durations, forces, positions) can overflow or lose every digit.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = [
    "ACCELERATION_RANGE",
    "FORCE_RANGE",
    "LENGTH_RANGE",
    "MASS_RANGE",
    "MAX_CONTROL_DT",
    "MAX_POSITION",
    "MAX_RATE",
    "MAX_SUBSTEPS",
    "MAX_WEIGHT",
    "PHYSICS_DT_RANGE",
    "SPEED_RANGE",
    "STIFFNESS_RANGE",
    "flag",
    "interval",
    "real",
    "real_sequence",
]

LENGTH_RANGE = (1e-3, 1e3)
"""Cable, rigging, beam and spring lengths and trolley radii (m)."""
MASS_RANGE = (1e-3, 1e6)
"""Payload, hook and benchmark masses (kg)."""
SPEED_RANGE = (1e-3, 100.0)
"""Drive top speeds (m/s or rad/s)."""
ACCELERATION_RANGE = (1e-3, 1e4)
"""Drive acceleration limits (m/s^2 or rad/s^2); ``inf`` is allowed too (an ideal drive)."""
FORCE_RANGE = (1e-3, 1e9)
"""Force limits of the benchmark's force inputs (N)."""
STIFFNESS_RANGE = (1e-3, 1e9)
"""Spring stiffnesses (N/m)."""
PHYSICS_DT_RANGE = (1e-6, 0.1)
"""Physics substep (s)."""
MAX_CONTROL_DT = 10.0
"""Longest control step (s)."""
MAX_SUBSTEPS = 10_000
"""Most physics substeps in one control step."""
MAX_POSITION = 1e4
"""Largest magnitude of a rail, track or workspace limit and of a move distance (m or rad)."""
MAX_RATE = 1e3
"""Largest magnitude of an initial swing or deflection rate (rad/s or m/s)."""
MAX_WEIGHT = 1e6
"""Largest reward weight."""


def _is_real(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def _bracket(low: float, high: float, low_open: bool, high_open: bool) -> str:
    lo = "(" if low_open or math.isinf(low) else "["
    hi = ")" if high_open or math.isinf(high) else "]"
    return f"{lo}{low:g}, {high:g}{hi}"


def real(
    name: str,
    value: Any,
    low: float = -math.inf,
    high: float = math.inf,
    *,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
    allow_inf: bool = False,
) -> float:
    """Return ``value`` as a float after checking its type and range.

    Parameters
    ----------
    name : str
        The argument's name, for the error message.
    value : object
        A real number (``int``, ``float`` or a numpy integer or float; not a
        ``bool``).
    low, high : float
        The allowed range; ``low_open`` / ``high_open`` exclude the bound.
    unit : str
        The unit, for the message.
    allow_inf : bool
        Accept ``+inf`` as well (beyond ``high``).

    Raises
    ------
    ValueError
        Naming ``name`` and the allowed range.
    """
    unit_text = f" {unit}" if unit else ""
    if math.isinf(low) and math.isinf(high):
        allowed = "a finite real number"
    else:
        allowed = f"a real number in {_bracket(low, high, low_open, high_open)}{unit_text}"
    if allow_inf:
        allowed += " or inf"
    if not _is_real(value):
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    v = float(value)
    if allow_inf and v == math.inf:
        return v
    ok = math.isfinite(v) and (low < v if low_open else low <= v)
    ok = ok and (v < high if high_open else v <= high)
    if not ok:
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    return v


def real_sequence(name: str, value: Any, length: int | None = None) -> list[float]:
    """Return ``value`` as a list of finite floats (a sequence or 1-D array of real numbers).

    Raises
    ------
    ValueError
        Naming ``name`` when ``value`` is not such a sequence (or not of ``length``).
    """
    size = "" if length is None else f"{length} "
    what = f"{name} must be a sequence of {size}finite real numbers, got {value!r}"
    if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__"):
        raise ValueError(what)
    if isinstance(value, np.ndarray) and value.ndim != 1:
        raise ValueError(what)
    items = list(value)
    if length is not None and len(items) != length:
        raise ValueError(what)
    if not all(_is_real(v) and math.isfinite(float(v)) for v in items):
        raise ValueError(what)
    return [float(v) for v in items]


def interval(
    name: str,
    value: Any,
    low: float = -math.inf,
    high: float = math.inf,
    *,
    strict: bool = False,
    unit: str = "",
) -> tuple[float, float]:
    """Return ``value`` as a ``(lo, hi)`` float pair with ``low <= lo <= hi <= high``.

    ``strict`` requires ``lo < hi``.

    Raises
    ------
    ValueError
        Naming ``name`` and the rule.
    """
    order = "<" if strict else "<="
    bounds = [f"{low:g} <= low" if math.isfinite(low) else "low"]
    bounds.append(f"high <= {high:g}" if math.isfinite(high) else "high")
    unit_text = f" ({unit})" if unit else ""
    rule = f"(low, high){unit_text}, finite, with {bounds[0]} {order} {bounds[1]}"
    try:
        lo, hi = real_sequence(name, value, 2)
    except ValueError:
        raise ValueError(f"{name} must be {rule}, got {value!r}") from None
    if not (low <= lo and hi <= high and (lo < hi if strict else lo <= hi)):
        raise ValueError(f"{name} must be {rule}, got {value!r}")
    return lo, hi


def flag(name: str, value: Any) -> bool:
    """Return ``value`` as a ``bool`` if it is one (``True``/``False`` or a numpy bool).

    Raises
    ------
    ValueError
        Naming ``name`` for anything else (``"False"`` or ``0`` are not flags).
    """
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)
