"""Argument checks for every layer: each error names the argument and what is allowed.

This is the one implementation of argument checking in the project; the
models and envs of :mod:`crane_envs`, the reference ODE models of
:mod:`crane_envs.physics.reference` and the shaper library (through
``baselines._validation``) all use it. It holds

* the physical ranges of the models' arguments (``LENGTH_RANGE`` ...
  ``MAX_WEIGHT``, ``MAX_OMEGA_DT``);
* strict checks for model and env configuration: :func:`real`,
  :func:`real_sequence`, :func:`interval`, :func:`flag`,
  :func:`distance_range`, :func:`reset_option`, :func:`integer`,
  :func:`viscous_damping_ratio` and :func:`check_resolution`. They take the
  argument's name first and refuse values of the wrong type (strings,
  ``None``, booleans where a number is meant, sequences of the wrong length);
* lenient checks for function arguments (anything ``float()`` accepts):
  :func:`check_positive`, :func:`check_finite`, :func:`check_zeta`,
  :func:`check_fraction`, :func:`check_frequencies`,
  :func:`check_time_span` and :func:`check_output_times`. They take the
  value first.

Every check raises a ``ValueError`` that names the argument (as the user
wrote it: ``hoist_max_speed``, not a field of an internal object) and says
what is allowed, and returns the value as a Python ``float`` (or a tuple or
array of them, an ``int`` or a ``bool``).

The ranges are physical: wide enough for any crane or laboratory model, and
narrow enough that no quantity the models derive from them (frequencies,
pulse durations, forces, positions) can overflow or lose every digit.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = [
    "ACCELERATION_RANGE",
    "FORCE_RANGE",
    "LENGTH_RANGE",
    "MASS_RANGE",
    "MAX_CONTROL_DT",
    "MAX_OMEGA_DT",
    "MAX_POSITION",
    "MAX_RATE",
    "MAX_SUBSTEPS",
    "MAX_WEIGHT",
    "PHYSICS_DT_RANGE",
    "SPEED_RANGE",
    "STIFFNESS_RANGE",
    "check_finite",
    "check_fraction",
    "check_frequencies",
    "check_output_times",
    "check_positive",
    "check_resolution",
    "check_time_span",
    "check_zeta",
    "distance_range",
    "flag",
    "integer",
    "interval",
    "real",
    "real_sequence",
    "reset_option",
    "set_checked",
    "viscous_damping_ratio",
]

LENGTH_RANGE = (1e-3, 1e3)
"""Cable, rigging, beam and spring lengths and trolley radii (m)."""
MASS_RANGE = (1e-3, 1e6)
"""Payload, hook, two-mass and beam-model masses (kg)."""
SPEED_RANGE = (1e-3, 100.0)
"""Drive top speeds (m/s or rad/s)."""
ACCELERATION_RANGE = (1e-3, 1e4)
"""Drive acceleration limits (m/s^2 or rad/s^2); ``inf`` is allowed too (an ideal drive)."""
FORCE_RANGE = (1e-3, 1e9)
"""Force limits of the two-mass model's force inputs (N)."""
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
MAX_OMEGA_DT = 1.0
"""Largest ``natural_frequency * physics_dt``: at least 2 pi substeps per period.

The leapfrog scheme is unstable beyond 2; at 1 its frequency error is about 4 %.
"""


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


def distance_range(
    name: str, value: Sequence[float], lower: float = 0.0, upper: float = MAX_POSITION
) -> tuple[float, float]:
    """Return a ``(low, high)`` range of move distances, ``lower <= low <= high <= upper``.

    Parameters
    ----------
    name : str
        The argument's name, for the error message (``move_distance``).
    value : sequence of 2 float
        The range (m, or rad for a slew).
    lower, upper : float
        The allowed bounds (m or rad); by default ``[0, MAX_POSITION]``.

    Returns
    -------
    tuple of float
        ``(low, high)``.

    Raises
    ------
    ValueError
        Naming ``name`` and the rule.
    """
    return interval(name, value, lower, upper)


def reset_option(name: str, value: Any, unit: str) -> float:
    """Return a scalar reset option: a finite real number within ``±MAX_POSITION``.

    Parameters
    ----------
    name : str
        The option's key; the message names it as ``options['name']``.
    value : object
        The option's value.
    unit : str
        Its unit, for the message.

    Returns
    -------
    float
        The value.

    Raises
    ------
    ValueError
        Naming ``options['name']`` and the allowed range.
    """
    return real(f"options[{name!r}]", value, -MAX_POSITION, MAX_POSITION, unit=unit)


def integer(name: str, value: Any, low: int) -> int:
    """Return ``value`` as an ``int`` if it is an integer (not a ``bool``) ``>= low``.

    Parameters
    ----------
    name : str
        The argument's name, for the error message.
    value : object
        A Python or numpy integer.
    low : int
        The smallest allowed value.

    Returns
    -------
    int
        The value.

    Raises
    ------
    ValueError
        Naming ``name`` and the lower bound.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    if value < low:
        raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
    return int(value)


def viscous_damping_ratio(name: str, c: Any, reduced_mass: float, omega: float) -> float:
    r"""Return the damping ratio a damper ``c`` (N s/m) gives a mode; refuse one of 1 or more.

    .. math:: \zeta = \frac{c}{2 \mu \omega}

    Parameters
    ----------
    name : str
        The damper's argument name, for the error message.
    c : object
        The damping coefficient (N s/m), a real number >= 0.
    reduced_mass : float
        The mode's (reduced) mass :math:`\mu` (kg).
    omega : float
        The mode's undamped natural frequency (rad/s).

    Returns
    -------
    float
        The damping ratio, in [0, 1).

    Raises
    ------
    ValueError
        Naming ``name`` when ``c`` is not a real number >= 0 or gives a damping
        ratio of 1 or more (the message gives the largest allowed ``c``).
    """
    c = real(name, c, 0.0, unit="N s/m")
    zeta = c / (2.0 * reduced_mass * omega)
    if zeta >= 1.0:
        raise ValueError(
            f"{name} = {c!r} N s/m gives a damping ratio of {zeta:.3g}; it must stay below 1 "
            f"(c < {2.0 * reduced_mass * omega:.6g} N s/m)"
        )
    return zeta


def check_resolution(omega: float, physics_dt: float, names: str) -> None:
    """Refuse a substep too long for a mode (``omega * physics_dt > MAX_OMEGA_DT``).

    Parameters
    ----------
    omega : float
        The mode's natural frequency (rad/s).
    physics_dt : float
        The physics substep (s).
    names : str
        The arguments that set ``omega``, for the message.

    Raises
    ------
    ValueError
        Naming ``physics_dt``, the frequency and the arguments that set it.
    """
    if omega * physics_dt > MAX_OMEGA_DT:
        raise ValueError(
            f"physics_dt = {physics_dt!r} s does not resolve the mode at {omega:.6g} rad/s set by "
            f"{names}: natural_frequency * physics_dt must be <= {MAX_OMEGA_DT:g}"
        )


def set_checked(config: object, values: Mapping[str, object]) -> None:
    """Set the checked ``values`` on a frozen dataclass (in its ``__post_init__``).

    Parameters
    ----------
    config : object
        The frozen dataclass.
    values : mapping of str to object
        Field name to checked value.
    """
    for name, value in values.items():
        object.__setattr__(config, name, value)


def _converted(value: Any, name: str, allowed: str, ok: Callable[[float], bool]) -> float:
    """Return ``float(value)`` for a finite real number where ``ok`` holds, else raise naming it.

    Strings and bools are refused, as the envs refuse them (``"3"`` is not a number).
    """
    if not _is_real(value):
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be {allowed}, got {value!r}") from None
    if not (math.isfinite(v) and ok(v)):
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    return v


def check_positive(value: Any, name: str) -> float:
    """Return ``float(value)`` if finite and > 0, else raise ``ValueError`` naming ``name``."""
    return _converted(value, name, "a finite number > 0", lambda v: v > 0.0)


def check_finite(value: Any, name: str) -> float:
    """Return ``float(value)`` if it is finite, else raise ``ValueError`` naming ``name``."""
    return _converted(value, name, "a finite number", lambda v: True)


def check_zeta(value: Any, name: str = "zeta") -> float:
    """Return a damping ratio ``float(value)`` if it lies in [0, 1), else raise naming ``name``."""
    return _converted(value, name, "a damping ratio in [0, 1)", lambda v: 0.0 <= v < 1.0)


def check_fraction(value: Any, name: str) -> float:
    """Return ``float(value)`` if it lies in (0, 1), else raise ``ValueError`` naming ``name``."""
    return _converted(value, name, "a number in (0, 1)", lambda v: 0.0 < v < 1.0)


def check_frequencies(omega: npt.ArrayLike, name: str = "omega") -> npt.NDArray[np.float64]:
    """Return an array of frequencies (rad/s) if every entry is finite and >= 0.

    Parameters
    ----------
    omega : array_like
        Frequencies (rad/s), any shape.
    name : str
        The argument's name, for the error message.

    Returns
    -------
    numpy.ndarray
        The frequencies as floats, same shape.

    Raises
    ------
    ValueError
        Naming ``name`` and the rule (finite and >= 0 rad/s).
    """
    w = np.asarray(omega, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w < 0.0):
        raise ValueError(f"{name} must be finite and >= 0 rad/s")
    return w


def check_time_span(t_span: Sequence[float]) -> tuple[float, float]:
    """Return ``t_span = (t0, t1)`` (s) as floats if finite with ``t1 > t0``.

    Parameters
    ----------
    t_span : sequence of 2 float
        Start and end time (s).

    Returns
    -------
    tuple of float
        ``(t0, t1)``.

    Raises
    ------
    ValueError
        Naming ``t_span`` and the rule.
    """
    try:
        t0, t1 = (float(v) for v in t_span)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"t_span must be a pair (t0, t1), got {t_span!r}") from exc
    if not (math.isfinite(t0) and math.isfinite(t1)) or t1 <= t0:
        raise ValueError(f"t_span must be finite with t1 > t0, got {t_span!r}")
    return t0, t1


def check_output_times(
    t_eval: npt.ArrayLike | None, t0: float, t1: float
) -> npt.NDArray[np.float64] | None:
    """Return output times ``t_eval`` (s): 1-D, finite, strictly increasing, inside ``[t0, t1]``.

    Parameters
    ----------
    t_eval : array_like or None
        The times (s); ``None`` passes through.
    t0, t1 : float
        The time span (s) they must lie in.

    Returns
    -------
    numpy.ndarray or None
        The times as floats, or ``None``.

    Raises
    ------
    ValueError
        Naming ``t_eval`` and the rule it breaks.
    """
    if t_eval is None:
        return None
    te = np.asarray(t_eval, dtype=float)
    if te.ndim != 1 or te.size == 0:
        raise ValueError("t_eval must be a non-empty 1-D array of times (s)")
    if not np.all(np.isfinite(te)):
        raise ValueError("t_eval must be finite")
    if np.any(np.diff(te) <= 0.0):
        raise ValueError("t_eval must be strictly increasing")
    if te[0] < t0 or te[-1] > t1:
        raise ValueError("t_eval must lie inside t_span")
    return te
