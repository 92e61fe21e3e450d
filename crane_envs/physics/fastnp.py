"""numpy's C functions for the native vector envs' per-step paths, without Python dispatch.

A vector env's step is a few hundred numpy operations on arrays of some
dozens of elements, where numpy's fixed cost per call is most of the time;
:func:`count_nonzero` is numpy's own C function (``numpy.count_nonzero``
without its Python-level dispatch), and the checks below are written on it
instead of reductions (``min``, ``any``, ``all``), which cost several times
more on small arrays. :func:`scalar` makes the 0-d array that numpy
multiplies an array by faster than by a Python float (the same float64
operation, the same result).
"""

from __future__ import annotations

from typing import Any

import numpy as np

try:
    from numpy._core.multiarray import count_nonzero
except ImportError:  # pragma: no cover - numpy < 2
    from numpy.core.multiarray import count_nonzero  # type: ignore[no-redef]

__all__ = ["all_true", "count_nonzero", "scalar"]


def all_true(mask: Any) -> bool:
    """Whether every element of the array ``mask`` is true (nonzero)."""
    return bool(count_nonzero(mask) == mask.size)


def scalar(value: float) -> np.ndarray:
    """Return ``value`` as a 0-d float64 array (a per-step constant of the vector envs).

    Keep it for arithmetic with arrays: an operation of two 0-d arrays, or of
    one with a Python number, gives a numpy scalar (the slower kind again).
    """
    return np.array(float(value))
