"""
Design a shaper for your own crane
==================================

You have timed your crane's payload swinging freely: one full swing takes
6.2 s, and from one swing to the next the amplitude drops from 10.0° to
8.82°. Those two measurements are all an input shaper needs. This tutorial
turns them into the three classic shapers, ZV, ZVD and EI, and then asks the
question that decides between them: **how wrong can the measured frequency
be before the shaper stops working?** The answer is on the shaper's
*sensitivity curve*, the residual vibration plotted against the error in the
natural frequency, and the number to read is the width of the band in which
the residual vibration stays under a tolerance (5 % here).

Everything here is linear theory from :mod:`baselines.shapers`; no simulation
is run (the next tutorials run the shapers on the simulated cranes).
"""

# %%
# From the measurements to a frequency and a damping ratio
# --------------------------------------------------------
#
# The shaper functions take the *undamped* natural frequency
# :math:`\omega` in rad/s and the damping ratio :math:`\zeta`. A stopwatch
# measures the *damped* period :math:`T_d = 2\pi/\omega_d`, with
# :math:`\omega_d = \omega\sqrt{1-\zeta^2}`. The damping ratio comes from the
# logarithmic decrement of two successive peaks :math:`A_1, A_2`:
#
# .. math::
#
#     \delta = \ln\frac{A_1}{A_2}, \qquad
#     \zeta = \frac{\delta}{\sqrt{4\pi^2 + \delta^2}}.
#
# At 2 % damping the two frequencies differ by 0.02 %, but there is no reason
# to be sloppy about it.

import math

import matplotlib.pyplot as plt
import numpy as np

from baselines import plots, shapers

# sphinx_gallery_thumbnail_number = 2

period_measured = 6.2  # s, one full swing (damped period)
peak_1, peak_2 = 10.0, 8.82  # deg, two successive swing peaks

delta = math.log(peak_1 / peak_2)
zeta = delta / math.sqrt(4.0 * math.pi**2 + delta**2)
omega_d = 2.0 * math.pi / period_measured
omega = omega_d / math.sqrt(1.0 - zeta**2)
g = 9.81
print(f"damping ratio            zeta  = {zeta:.4f}")
print(f"damped frequency         w_d   = {omega_d:.4f} rad/s")
print(f"natural frequency        w     = {omega:.4f} rad/s ({omega / (2 * math.pi):.4f} Hz)")
print(f"equivalent pendulum      l     = g / w^2 = {g / omega**2:.2f} m")

# %%
# A 6.2 s period is that of a pendulum about 9.5 m long: a large crane, or a
# long hoist rope. (If your crane has a hook and rigging that swing as a
# double pendulum, measure the slow swing; see the double-pendulum option of
# ``PlanarCrane-v0``.)
#
# Three shapers for that mode
# ---------------------------
#
# ``zv`` cancels the vibration at exactly the design frequency with two
# impulses half a damped period apart. ``zvd`` adds a third impulse so that
# the derivative of the vibration with respect to frequency is zero as well,
# which flattens the curve around the design point. ``ei`` (extra
# insensitive) lets a small vibration ``vtol`` remain at the design frequency
# in exchange for a wider band below it. A shaper's *duration*, the time of
# its last impulse, is the delay it adds to every move.

designs = {
    "ZV": shapers.zv(omega, zeta),
    "ZVD": shapers.zvd(omega, zeta),
    "EI (5 %)": shapers.ei(omega, zeta, vtol=0.05),
}
print(f"{'shaper':9s} {'amplitudes':28s} {'times (s)':28s} {'duration':>14s}")
for name, s in designs.items():
    amps = ", ".join(f"{a:.4f}" for a in s.amplitudes)
    times = ", ".join(f"{t:.3f}" for t in s.times)
    periods = s.duration / period_measured
    print(f"{name:9s} {amps:28s} {times:28s} {s.duration:6.3f} s ({periods:.2f} T)")

# %%
# With damping the impulses are no longer symmetric: the first is the
# largest, because the vibration it starts has decayed a little by the time
# the later ones arrive. Every set sums to one, so the shaped command ends
# where the operator's command does. ZV costs half a period (3.1 s), ZVD and
# EI a full period (6.2 s).

fig, ax = plt.subplots(figsize=(6.4, 3.2))
for i, (name, s) in enumerate(designs.items()):
    plots.plot_impulses(s, label=name, color=f"C{i}", offset=0.08 * (i - 1), ax=ax)
ax.set_title("impulse sequences (offset slightly in time to keep them apart)")
fig.tight_layout()

# %%
# Sensitivity curves: what a frequency error costs
# ------------------------------------------------
#
# A shaper is designed on the frequency you measured, but the crane swings
# at whatever frequency its rope length and load give it that day. The
# sensitivity curve is the residual vibration, as a percentage of what the
# unshaped command would leave, against the ratio of the actual frequency
# to the design frequency (1 is a perfect measurement; 0.9 means the crane
# really swings 10 % slower, e.g. a 23 % longer rope). The dotted line is the
# 5 % tolerance.

vtol = 0.05
fig, ax = plt.subplots(figsize=(6.4, 4.0))
plots.plot_sensitivity_curves(designs, omega, zeta, ratio_range=(0.5, 1.5), vtol=vtol, ax=ax)
ax.set_xlabel(r"actual / design natural frequency $\omega / \omega_m$ (1)")
ax.set_ylim(0.0, 40.0)
ax.set_title(f"sensitivity curves, design: T = {period_measured} s, zeta = {zeta:.3f}")
fig.tight_layout()

# %%
# The tolerable band
# ------------------
#
# :func:`~baselines.shapers.insensitivity_band` finds the edges of the band
# around the design frequency where the residual vibration stays under the
# tolerance; its normalized width is the shaper's *insensitivity*
# :math:`I(5\,\%)`. Translated back into what you measure, the band says
# which swing periods the shaper still handles.

print(f"{'shaper':9s} {'band (ratio)':16s} {'I(5 %)':>7s}  {'periods handled (s)':20s}")
for name, s in designs.items():
    band = shapers.insensitivity_band(s, omega, zeta, vtol=vtol)
    lo, hi = band.omega_low / omega, band.omega_high / omega
    # a higher frequency is a shorter period
    t_short, t_long = period_measured / hi, period_measured / lo
    print(
        f"{name:9s} {lo:.3f} - {hi:.3f}    {band.normalized_width:7.3f}  "
        f"{t_short:.2f} - {t_long:.2f}"
    )

# %%
# The number to look at is :math:`I(5\,\%)`: ZV tolerates a frequency error
# of about ±3 % (periods 6.0-6.4 s), ZVD about ±15 % and EI about ±20 %
# (slightly lopsided, because a damped mode's curve is not symmetric).
# Doubling the duration buys more than four times the band.
#
# The same curves as numbers, at a few frequency errors:

errors = np.array([-0.2, -0.1, -0.05, 0.0, 0.05, 0.1, 0.2])
print("frequency error   " + "  ".join(f"{100 * e:+6.0f} %" for e in errors))
for name, s in designs.items():
    v = shapers.residual_vibration(s, omega * (1.0 + errors), zeta)
    print(f"{name:9s} V (%)   " + "  ".join(f"{100 * x:8.2f}" for x in v))

# %%
# And the damping estimate?
# -------------------------
#
# The damping ratio enters the design too. Evaluating the shapers designed
# for :math:`\zeta = 0.02` on a crane that, at the design frequency, has no
# damping at all or twice as much shows how little it matters for a lightly
# damped crane; the frequency is the measurement to get right.

for name, s in designs.items():
    v = [shapers.residual_vibration(s, omega, z) for z in (0.0, zeta, 2 * zeta)]
    print(
        f"{name:9s} V at zeta = 0: {100 * v[0]:.2f} %, "
        f"at {zeta:.3f}: {100 * v[1]:.2f} %, at {2 * zeta:.3f}: {100 * v[2]:.2f} %"
    )

# %%
# Take-aways
# ----------
#
# * ZV if you trust the measured frequency to a few per cent (a fixed rope
#   length and load); it adds half a period to each move.
# * ZVD or EI when the rope length or the load varies; EI gives the wider
#   band for the same duration, at the price of the 5 % it leaves at the
#   design frequency.
# * Longer shapers (``zvdd``, ``ei2hump``, ``ei3hump``, ``si`` for a given
#   band) trade more duration for more band; they are all in
#   :data:`baselines.shapers.SHAPER_TABLE`.
#
# The next tutorial applies one of these shapers to a recorded operator
# command and runs it on the simulated crane.
