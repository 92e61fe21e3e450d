"""
Reproduce the multi-input shaping paper
=======================================

The suite reproduces Vaughan & Singhose, multi-input shaping with vector
diagrams: every time response of the paper is run on a registered env
(the paper's two-mass-spring-damper, its beam-spring-mass model and the
tower crane), every shaper is designed from the env's modal model, and each
claim of the paper is checked against a stated criterion. The command
``crane-shaping-reproduce`` does it all in a few seconds and writes
``claims.md`` and the figures; this tutorial calls the same function,
prints the claims table and draws four of the figures. The number to look
at is the count of required claims that hold, and the one tested statement
of the paper that does not.
"""

# %%
# Run everything
# --------------
#
# :func:`baselines.reproduction.reproduce
# <baselines.reproduction.command.reproduce>` runs the sections in the
# paper's order and returns the claims, every recorded episode and the time
# each part took. With ``plots=False`` it writes only ``claims.md`` (into a
# temporary folder here); the figures below are drawn from the returned
# episodes.

import tempfile
import textwrap
from pathlib import Path

import gymnasium as gym

import crane_envs  # noqa: F401  (registers the env ids)
from baselines import plots
from baselines.reproduction import BEAM_ID, reproduce

# sphinx_gallery_thumbnail_number = 3

with tempfile.TemporaryDirectory() as folder:
    result = reproduce(folder, plots=False)
    claims_md = (Path(folder) / "claims.md").read_text(encoding="utf-8")
timings = ", ".join(f"{k} {v:.2f} s" for k, v in result.timings.items())
print(f"run time: {timings}")
print(f"claims.md: {len(claims_md.splitlines())} lines; {len(result.traces)} episodes recorded")

# %%
# The claims
# ----------
#
# Each row is a claim of the paper: where it is made, whether the suite
# must reproduce it (*required*) or tests it and reports the answer either
# way (*tested*), and the verdict. ``claims.md`` adds the paper's words, the
# measured figures with units and the criterion for each row; the rows that
# do not hold are printed in full below the table.

print(f"{'#':>2s}  {'where':21s} {'kind':9s} {'verdict':14s} key")
for i, c in enumerate(result.claims, 1):
    print(f"{i:2d}  {c.figure:21s} {c.kind:9s} {c.verdict:14s} {c.key}")
required = [c for c in result.claims if c.required]
held = sum(c.holds for c in required)
print(f"\nrequired claims that hold: {held} of {len(required)}")
for i, c in enumerate(result.claims, 1):
    if not c.holds:
        print(f"\nrow {i} ({c.kind}) does not hold:")
        for label, text in (
            ("the paper", c.statement),
            ("measured", c.measured),
            ("criterion", c.criterion),
        ):
            print(
                textwrap.fill(
                    text, 92, initial_indent=f"  {label:10s} ", subsequent_indent=" " * 13
                )
            )

# %%
# Every required claim holds. The statement that does not is the paper's
# figure for the tower crane's frequency: about 0.22 Hz for a 1.245 m cable,
# where a pendulum of that length swings at
# :math:`\sqrt{g/l}/2\pi \approx 0.447` Hz, and the simulated crane does
# too. The tower crane's results are otherwise those of the paper.
#
# Fig. 7: MI-ZV on the two-mass model
# -----------------------------------
#
# A bang-coast-bang force on the first mass (u1) leaves the second mass
# vibrating; with MI-ZV, u1 is left as it is and the second input (u2)
# adds the compensating impulses, so that the sum is a ZV-shaped command.

fig = plots.figure_two_mass_mi_zv(
    result.traces["two_mass.fig7.unshaped"], result.traces["two_mass.fig7.mi_zv"]
)

# %%
# Fig. 9: why the multi-input sequences must be scaled
# ----------------------------------------------------
#
# On the beam-spring-mass model the translation and the rotation of the beam
# act on the spring with different gains. Used as drawn on the vector
# diagram (eqs. 4-5), the sequences *add* vibration; scaled by the input
# gains with the DC-gain correction (eq. 9), they cancel it.

beam_length = gym.make(BEAM_ID).unwrapped.config.beam_length
fig = plots.figure_beam_scaling(
    {k: result.traces[f"beam.fig9.{k}"] for k in ("unshaped", "unscaled", "scaled")},
    beam_length,
)
for i, c in enumerate(result.claims, 1):
    if c.key in ("fig9.unscaled", "fig9.scaled"):
        print(f"row {i}: {c.measured}")

# %%
# Fig. 12: the tower crane
# ------------------------
#
# The base travels 1 m across the jib; MI-ZV slews the jib to cancel the
# tangential swing and leaves a small radial swing from the slew's
# centripetal acceleration (the third tutorial explores it).

fig = plots.figure_tower_responses(
    result.traces["tower.ideal.unshaped"], result.traces["tower.ideal.mi_zv"]
)
for i, c in enumerate(result.claims, 1):
    if c.key.startswith("fig12.ideal."):
        print(f"row {i}: {c.measured}")

# %%
# Fig. 15: MI-ZVD under a frequency error
# ---------------------------------------
#
# MI-ZVD limits the first input to a ZV command and lets the second make
# the sum a ZVD command, which is robust to frequency errors. On a plant
# whose frequency is 20 % lower than the design's, MI-ZVD leaves about a
# third of what ZV on u1 leaves, as linear theory predicts.

fig = plots.figure_mi_zvd_responses(
    {k: result.traces[f"two_mass.error.{k}"] for k in ("unshaped", "zv", "mi_zvd")},
    "Fig. 15: -20 % frequency error",
)
row = next(i for i, c in enumerate(result.claims, 1) if c.key == "fig15.robust")
print(f"row {row}: {result.claims[row - 1].measured}")

# %%
# From the command line, ``crane-shaping-reproduce --out DIR`` writes the
# same claims table and all the figures (Figs. 1-5, 7, 9, 11-15) as PNG
# files, and exits with status 1 if a required claim does not hold, so it
# can run in CI.
