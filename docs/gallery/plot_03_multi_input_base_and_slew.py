"""
Multi-input shaping: a base move compensated by the jib
=======================================================

On a mobile tower crane the base often has to travel on the operator's
command as it is: the travel drive is another machine, or the operator will
not accept a delayed base. Multi-input shaping (Vaughan & Singhose,
multi-input shaping with vector diagrams) leaves that *primary* input
unshaped and lets a *secondary* input, here the jib's slew, cancel the swing
it excites. This tutorial designs the MI-ZV shaper from the crane's modal
model, runs it on ``crane_envs/TowerCrane-v0`` against the base alone, and
shows what the linear design misses: the small radial swing that the
slewing jib's centripetal acceleration excites. The numbers to look at are
the residual swing, split into its tangential and radial parts.
"""

# %%
# The crane and its modal model
# -----------------------------
#
# The default configuration is the paper's: cable 1.245 m, trolley at
# 0.8 m on a jib along +x, a base move perpendicular to the jib (along y) on
# the operator's unshaped command, and the policy driving the slew
# (``actuated=("slew",)``). Seen from the jib, the payload swings radially
# (along the jib) and tangentially (across it), two modes of the same
# frequency. The modal model's input gains :math:`b^l_k` say which input
# drives which mode: the modal acceleration per unit acceleration of input
# :math:`k` (m/s² for the base, rad/s² for the slew).

import math

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

import crane_envs  # noqa: F401  (registers the env ids)
from baselines import multi_input, plots, policies
from baselines.evaluation import rollout

# sphinx_gallery_thumbnail_number = 2

env = gym.make("crane_envs/TowerCrane-v0")
env.reset(seed=0)
model = env.unwrapped.modal_model()
print(f"frequencies: {np.round(model.frequencies, 4)} rad/s; damping {model.damping_ratios}")
print(f"{'mode':11s}" + "".join(f"{n:>9s}" for n in model.input_names))
for name, row in zip(model.mode_names, model.input_gains, strict=True):
    print(f"{name:11s}" + "".join(f"{b + 0.0:9.4f}" for b in row))

# %%
# The base's y travel and the slew both drive the tangential mode (a slew
# rate moves the trolley sideways at :math:`r\dot\psi`, hence the gain ratio
# 0.8 m); base_x drives only the radial mode. So the slew can cancel the
# tangential swing of a y move. The frequency is 2.807 rad/s (0.447 Hz,
# a 2.24 s period); the paper's "approximately 0.22 Hz" does not follow from
# a 1.245 m cable.
#
# The MI-ZV design
# ----------------
#
# :func:`~baselines.multi_input.mi_zv` takes the model, the primary, the
# secondary and the mode to cancel. The tangential mode is not mode 0, so it
# is named: ``mode="tangential"``. The primary keeps a single unit impulse
# (unshaped); the secondary gets two opposite impulses half a period apart,
# scaled by the ratio of the gains, so that what the mode sees adds up to a
# ZV shaper.

mi_zv = multi_input.mi_zv(model, "base_y", "slew", mode="tangential")
for name in mi_zv.used_inputs:
    s = mi_zv[name]
    unit = "m/s per m/s" if name == "base_y" else "rad/s per m/s of base speed"
    amps, times = np.round(s.amplitudes, 4), np.round(s.times, 4)
    print(f"{name:7s} amplitudes {amps} ({unit}), times {times} s")
print("net travel per input:", {k: round(v, 12) for k, v in mi_zv.rigid_body.items()})
combined = mi_zv.combined(model, "tangential")
print(f"the tangential mode sees: {combined}")
v = multi_input.multi_input_residual_vibration(mi_zv, model, "tangential")
print(f"linear residual vibration of the tangential mode: {v:.1e} (fraction of unshaped)")

# %%
# The slew's command is the base's velocity times -0.625 rad/m, plus the same
# delayed by half a period (1.12 s) with the opposite sign. So the jib turns
# away over the first half period of the move, holds an angle of 0.625 rad/m
# times the base speed times 1.12 s while the base travels (8° at 0.2 m/s),
# and turns back over the half period after the base starts braking: its
# sequence sums to zero and the jib ends where it started. The tangential
# mode sees -0.803 (the base's gain) times a ZV shaper, two equal impulses
# half a period apart. The multi-input vector
# diagram draws the three impulses as that mode sees them, each at the angle
# :math:`\omega_d t_i` and as a fraction of the net modal impulse, labelled
# :math:`{}_kA_i` (input :math:`k`: 2 is base_y, 3 the slew); negative
# impulses are dashed. Their resultant, the residual vibration, is zero.

fig, ax = plt.subplots(figsize=(5.0, 5.0))
plots.plot_multi_input_vector_diagram(mi_zv, model, "tangential", ax=ax)
ax.set_title("MI-ZV on the tangential mode")
ax.set_xlabel(r"$\cos\omega_d t_i$ component (fraction of the net modal impulse)")
ax.set_ylabel(r"$\sin\omega_d t_i$ component (fraction)")
fig.tight_layout()

# %%
# Run it on the crane
# -------------------
#
# :func:`~baselines.policies.mi_zv_policy` turns the design into a policy
# with stable-baselines3's ``predict``: at every control step it reads the
# base's raw reference from the observation and commands the slew. We run a
# 1 m base move (``reset`` option ``base_distance``), recording the trace,
# for three policies: the base alone (the slew holds still), MI-ZV, and, for
# reference, a plain ZV shaper on the base (which needs the base to accept a
# shaped command, so it runs in an env where the policy drives the base).

move = {"base_distance": 1.0}
mi_zv_policy = policies.mi_zv_policy(env, "base_y", "slew", mode="tangential")
base_env = gym.make("crane_envs/TowerCrane-v0", actuated=("base_x", "base_y"))
runs = {
    "base alone": rollout(env, policies.make_policy("unshaped", env), 0, move, record_trace=True),
    "MI-ZV (jib compensates)": rollout(env, mi_zv_policy, 0, move, record_trace=True),
    "ZV on the base": rollout(
        base_env, policies.make_policy("zv", base_env), 0, move, record_trace=True
    ),
}
print(f"{'policy':24s} {'residual (deg)':>15s} {'tangential':>11s} {'radial':>8s} {'move (s)':>9s}")
for name, r in runs.items():
    m = r.metrics
    print(
        f"{name:24s} {math.degrees(m['residual_swing']):15.3f} "
        f"{math.degrees(m['residual_swing_tangential']):11.3f} "
        f"{math.degrees(m['residual_swing_radial']):8.3f} {m['move_time']:9.2f}"
    )
left = runs["MI-ZV (jib compensates)"].metrics["residual_swing_tangential"]
alone = runs["base alone"].metrics["residual_swing_tangential"]
print(f"MI-ZV removes {100 * (1 - left / alone):.1f} % of the tangential residual swing")

# %%
# The base alone leaves 4.2° of tangential swing and no radial swing (the
# move is exactly across the jib). MI-ZV removes 97 % of it without touching
# the base's command and ends the move 1.1 s (half a period) later. What it
# leaves, about 0.1° tangential and radial, is what the linear design does
# not see: the drives reach their speeds at a finite acceleration, and the
# jib slews while the trolley is 0.8 m out, so the slew's centripetal
# acceleration pushes the payload along the jib (radial swing). ZV on the
# base leaves almost nothing, but only because the base accepts a shaped
# command. In the figure each policy has the colour every figure of the
# documentation gives it (:func:`baselines.plots.policy_style`).

policy_names = {
    "base alone": "unshaped",
    "MI-ZV (jib compensates)": "mi_zv",
    "ZV on the base": "zv",
}
styles = {}
for label, policy_name in policy_names.items():
    style = plots.policy_style(policy_name)
    styles[label] = {"color": style.colour, "linestyle": style.linestyle}
fig, (ax_t, ax_r, ax_c) = plt.subplots(3, 1, figsize=(7.0, 8.0), sharex=True)
for ax, mode in ((ax_t, "tangential"), (ax_r, "radial")):
    plots.plot_time_responses(
        {name: (r.time, r.mode_swings[mode]) for name, r in runs.items()},
        ylabel=f"{mode} swing (deg)",
        scale=180.0 / math.pi,
        styles=styles,
        ax=ax,
    )
slew_speed = env.unwrapped.max_speeds["slew"]
mi_run = runs["MI-ZV (jib compensates)"]
plots.plot_time_responses(
    {"MI-ZV slew command": (mi_run.time - env.unwrapped.control_dt, mi_run.actions[:, 0])},
    ylabel="slew rate command (deg/s)",
    scale=slew_speed * 180.0 / math.pi,
    steps=True,
    styles={"MI-ZV slew command": styles["MI-ZV (jib compensates)"]},
    ax=ax_c,
)
for ax in (ax_t, ax_r):
    ax.set_xlabel("")
fig.tight_layout()

# %%
# The radial swing grows with the base's speed
# --------------------------------------------
#
# The centripetal acceleration of the compensating slew scales with the
# square of the slew rate, which is proportional to the base speed. The
# radial swing it leaves comes from two pulses, as the jib turns out and as
# it turns back, which add or partly cancel depending on how long the move
# lasts; so we design MI-ZV at three base top speeds and run six move
# distances from 1 m to 2 m at each (the base's acceleration limit,
# 0.5 m/s², is kept):

distances = np.linspace(1.0, 2.0, 6)
print("base speed   radial residual: mean, largest (deg)   tangential: mean (deg)")
for speed in (0.1, 0.2, 0.4):
    fast = gym.make("crane_envs/TowerCrane-v0", base_max_speed=speed)
    policy = policies.mi_zv_policy(fast, "base_y", "slew", mode="tangential")
    metrics = [rollout(fast, policy, 0, {"base_distance": float(d)}).metrics for d in distances]
    radial = np.degrees([m["residual_swing_radial"] for m in metrics])
    tangential = np.degrees([m["residual_swing_tangential"] for m in metrics])
    print(f"{speed:6.1f} m/s {radial.mean():19.3f} {radial.max():14.3f} {tangential.mean():17.3f}")
    fast.close()

# %%
# Each doubling of the speed multiplies the mean radial residual by three to
# five, close to the square law, with a wide spread between move distances.
# Where that matters, :func:`~baselines.policies.robust_slew_policy` designs
# the slew on the jib's exact kinematics (centripetal terms included), and
# :func:`~baselines.policies.mi_zvd_policy` (MI-ZVD, the base limited to a ZV
# command) trades a little base delay for robustness to frequency errors.
# The next tutorial compares policies on a plant of your own, and
# ``crane-shaping compare`` runs all of them on both cranes.

env.close()
base_env.close()
