"""numpy's C functions for the native vector envs' per-step paths, without Python dispatch.

A vector env's step is a few hundred numpy operations on arrays of some
dozens of elements, where numpy's fixed cost per call is most of the time;
:func:`count_nonzero` is numpy's own C function (``numpy.count_nonzero``
without its Python-level dispatch, about a quarter of a microsecond less
per call), and the checks below are written on it (no reductions, which
cost about a microsecond each on small arrays).
"""

from __future__ import annotations

from typing import Any

try:
    from numpy._core.multiarray import count_nonzero
except ImportError:  # pragma: no cover - numpy < 2
    from numpy.core.multiarray import count_nonzero  # type: ignore[no-redef]

__all__ = ["all_true", "count_nonzero"]


def all_true(mask: Any) -> bool:
    """Whether every element of the array ``mask`` is true (nonzero)."""
    return bool(count_nonzero(mask) == mask.size)
