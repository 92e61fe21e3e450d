"""Optional numba compilation of the batch models' per-crane loops (the ``fast`` extra).

With numba installed (``pip install "crane-shaping[fast]"``), a batch model
runs its common substep as one compiled loop over the cranes, written in
plain Python over floats with the model's shared formulas (the functions
the single model calls), instead of some hundred numpy calls on arrays of
a few dozen elements. Without numba the batch models take their numpy path;
both give the single model's result bit for bit (``tests/test_vector_envs.py``
runs both, and the loops interpreted by Python): numba compiles IEEE
arithmetic as written (no fast-math, so no fused multiply-add), and its
``cos``, ``sin``, ``atan2``, ``acos`` and ``sqrt`` give ``math``'s values
(the C library's; a test compares them on 20 000 inputs). The tower's
vector env uses it (:class:`~crane_envs.physics.tower.TowerCraneBatch`'s
substep, :class:`~crane_envs.envs.tower.TowerCraneVectorEnv`'s swing
figures).

Nothing is imported or compiled at import time: :func:`compiled` imports
numba at its first call and returns the same compiled function every time;
numba compiles a loop when it is first run (the tower's two took 2.5 s here,
once per process).
"""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Callable, Iterator
from typing import Any

__all__ = ["available", "compiled", "math_function", "numpy_only"]

_NUMPY_ONLY = [False]
"""Whether :func:`numpy_only` is in force (a one-item list: set in place)."""


@contextlib.contextmanager
def numpy_only() -> Iterator[None]:
    """Within the block, :func:`compiled` returns None: the batch models take their numpy path.

    To time that path (``python -m crane_envs.bench --numpy-only``) and test
    it on a machine with numba.
    """
    before = _NUMPY_ONLY[0]
    _NUMPY_ONLY[0] = True
    try:
        yield
    finally:
        _NUMPY_ONLY[0] = before


@functools.cache
def _numba() -> Any:
    try:
        import numba
    except ImportError:
        return None
    return numba


def available() -> bool:
    """Whether numba is installed and :func:`numpy_only` is not in force."""
    return not _NUMPY_ONLY[0] and _numba() is not None


@functools.cache
def _compile(loop: Callable[..., Any], formulas: tuple[Callable[..., Any], ...]) -> Any:
    from numba.extending import register_jitable

    for f in formulas:  # callable from compiled code, unchanged for Python callers
        register_jitable(f)
    # error_model="numpy": a float division by zero gives inf or nan, as in numpy
    return _numba().njit(error_model="numpy")(loop)


def compiled(
    loop: Callable[..., Any], formulas: tuple[Callable[..., Any], ...] = ()
) -> Callable[..., Any] | None:
    """Return ``loop`` compiled by numba, or None without numba or within :func:`numpy_only`.

    ``formulas`` are the plain-Python functions ``loop`` calls (registered
    with numba's ``register_jitable``: Python callers still get the Python
    function). Where a shared formula takes a maths function (``sqrt``,
    ``atan2``), the loop takes :func:`math_function`'s as an argument.
    """
    if not available():
        return None
    return _compile(loop, tuple(formulas))


def _sqrt(x: float) -> float:
    return math.sqrt(x)


def _atan2(y: float, x: float) -> float:
    return math.atan2(y, x)


_MATHS = {"sqrt": _sqrt, "atan2": _atan2}


@functools.cache
def math_function(name: str) -> Callable[..., float]:
    """numba-compiled ``math.<name>`` (``"sqrt"`` or ``"atan2"``), to pass to a compiled loop."""
    if name not in _MATHS:
        raise ValueError(f"name must be one of {sorted(_MATHS)}, got {name!r}")
    return _numba().njit(_MATHS[name])
