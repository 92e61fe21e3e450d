"""How the physics kernels are compiled: numba, IEEE arithmetic, cached on disk.

Every model's step is one compiled kernel over its cranes (the single env's
model is a batch of one), so there is one implementation of each model's
step. :func:`jit` compiles with numba's ``njit`` without fast-math, so the
arithmetic is IEEE as written (no fused multiply-add, no reassociation), and
``math``'s functions are the C library's (those CPython's ``math`` calls);
with numpy's error model, so that a division by zero gives inf or NaN; and
with the compiled code cached on disk (``__pycache__`` beside the source, or
numba's user cache where that is not writable), so that a process after the
first loads the kernels instead of compiling them again.

Nothing is compiled at import time: numba compiles a kernel at its first
call (and ``NUMBA_DISABLE_JIT=1`` runs the same kernels as plain Python).
"""

from __future__ import annotations

from typing import Any, TypeVar

import numba

__all__ = ["jit"]

_F = TypeVar("_F")


def jit(function: _F) -> _F:
    """Return ``function`` compiled as every physics kernel is (see the module notes)."""
    compiled: Any = numba.njit(cache=True, error_model="numpy")(function)
    return compiled
