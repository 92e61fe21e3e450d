r"""Reproduce the paper's figures and check its claims on the envs.

``crane-shaping-reproduce`` (also ``python -m baselines.reproduction``)
runs, in the registered envs, every time response of Vaughan & Singhose's
multi-input shaping paper (multi-input vector diagrams, MI-ZV and MI-ZVD, a
nonlinear mobile tower crane) and
writes into its output folder (default ``reproduction/``):

``claims.md``
    Each claim of the paper, the figure measured in our simulations, the
    criterion and *holds* / *does not hold* (also printed).
``fig01_shaping_process.png``
    A step convolved with a ZV shaper (the paper's Fig. 1).
``fig02_03_vector_diagrams.png``
    Single-input vector diagrams: two impulses and their resultant, then a
    third vector opposite it (Figs. 2-3).
``fig04_mi_zv_vector_diagram.png``, ``fig05_um_mi_zv_vector_diagram.png``
    Multi-input vector diagrams of MI-ZV and of a unity-magnitude MI-ZV
    (Figs. 4-5), negative impulses dashed.
``fig07_two_mass_mi_zv.png``
    Two-mass-spring-damper: a bang-coast-bang ``u1`` unshaped against MI-ZV
    with ``u2`` compensating; commands and ``x2`` (Fig. 7).
``fig09_beam_scaling.png``
    Beam-spring-mass: unshaped, unscaled MI-ZV (eqs. 4-5) and scaled MI-ZV
    (eq. 9) (Fig. 9).
``fig11_tower_commands.png``, ``fig12_tower_responses.png``
    Tower crane, l = 1.245 m, r = 0.8 m, base travel perpendicular to the
    jib: base and slew commands; tangential and radial swing, unshaped
    against MI-ZV (Figs. 11-12).
``fig13_mi_zvd_commands.png``, ``fig14_mi_zvd_design.png``, ``fig15_mi_zvd_error.png``
    MI-ZVD on the two-mass model: the commands, ``x2`` at the design
    frequency and at a -20 % frequency error (Figs. 13-15).

One module per section group of the paper:
:mod:`~baselines.reproduction.vector_diagrams` (Secs. I-III, Figs. 1-5),
:mod:`~baselines.reproduction.two_mass` (Sec. IV-A, Fig. 7, and every
two-mass episode), :mod:`~baselines.reproduction.beam` (Sec. IV-B, Fig. 9),
:mod:`~baselines.reproduction.tower` (Sec. IV-C, Figs. 11-12),
:mod:`~baselines.reproduction.mi_zvd` (Sec. V, Figs. 13-15); the claim
record and the table in :mod:`~baselines.reproduction.claims`, recorded
episodes in :mod:`~baselines.reproduction.episodes`, the command in
:mod:`~baselines.reproduction.command`. The figures are drawn by
:mod:`baselines.plots`.

Every time response comes from an env (``gymnasium.make`` of a registered
id) driven by the policies of :mod:`baselines.policies` or by
:class:`~baselines.policies.ShapedCommandPolicy` with the paper's impulse
sequences; every shaper is designed from ``env.unwrapped.modal_model()`` of
the nominal plant. Only the illustrations of Figs. 1-5 and the step panel of
Fig. 13 are drawn from the shaper library alone (they are not time
responses of a system).

The plots need matplotlib (the ``plot`` extra); without it they are skipped
with a message and the claims are still checked and written. The command
prints its run time. Its table marks each row's kind: a *required* row is a
result the suite must reproduce (the command exits with status 1 if one
does not hold); a *tested* row is a statement of the paper checked on the
envs and reported either way (the tower's quoted 0.22 Hz, the realistic
drive's figures).
"""

from __future__ import annotations

from baselines.evaluation import TOWER_ID
from baselines.reproduction import episodes
from baselines.reproduction.claims import Claim, claims_markdown, claims_table
from baselines.reproduction.command import Reproduction, main, reproduce
from baselines.reproduction.episodes import *  # noqa: F403  (the names of its __all__)

__all__ = [
    "TOWER_ID",
    "Claim",
    "Reproduction",
    "claims_markdown",
    "claims_table",
    "main",
    "reproduce",
    *episodes.__all__,  # the envs, the moves and the recorded episodes
]
