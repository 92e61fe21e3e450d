"""Argument checks of the shaper modules (private): a re-export of :mod:`crane_envs.checks`.

The checks are written once, in :mod:`crane_envs.checks`; this module names
the ones the shaper library uses so that its modules import them from one
place. Every check raises :class:`ValueError` naming the argument and its
allowed range.
"""

from __future__ import annotations

from crane_envs.checks import check_fraction, check_frequencies, check_positive, check_zeta

__all__ = [
    "check_fraction",
    "check_frequencies",
    "check_positive",
    "check_zeta",
]
