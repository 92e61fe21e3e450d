"""
Compare policies on your own plant
==================================

Which shaper suits *your* crane depends on how well you know it. This
tutorial sets up a planar crane with your own rope length, payload and
damping, designs every policy on that nominal plant, and runs each of them,
unchanged, on plants whose natural frequency is off by up to ±20 % (the rope
longer or shorter than the design assumed). It uses the evaluation harness
of :mod:`baselines.evaluation`, the same one behind ``crane-shaping
compare``. The numbers to look at are the residual swing at each frequency
error and the move time each policy pays for it.
"""

# %%
# One plant, by hand
# ------------------
#
# The rule of the suite is that a policy is *designed on the nominal plant*
# and then meets the real one. With the env's keyword arguments that is two
# ``gymnasium.make`` calls: the design env (your model of the crane) and the
# plant env (the crane as it is today). Here the model says 2.0 m of rope,
# but the hook hangs 0.4 m lower.

import math

import gymnasium as gym
import matplotlib.pyplot as plt
import numpy as np

import crane_envs  # noqa: F401  (registers the env ids)
from baselines import plots, policies
from baselines.evaluation import (
    PLANAR_ID,
    evaluate,
    frequency_scenarios,
    nominal_scenarios,
    planar_policy_specs,
    rollout,
)

my_crane = {"cable_length": 2.0, "payload_mass": 250.0, "damping_ratio": 0.01}
design_env = gym.make(PLANAR_ID, **my_crane)
plant_env = gym.make(PLANAR_ID, **{**my_crane, "cable_length": 2.4})
zvd = policies.make_policy("zvd", design_env)  # designed from design_env's modal model
w_model = design_env.unwrapped.modal_model().frequencies[0]
w_plant = plant_env.unwrapped.modal_model().frequencies[0]
print(f"model {w_model:.4f} rad/s, plant {w_plant:.4f} rad/s: error {w_plant / w_model - 1:+.1%}")
for name, env in (("on the model", design_env), ("on the plant", plant_env)):
    m = rollout(env, zvd, seed=0).metrics
    print(f"ZVD {name}: residual swing {math.degrees(m['residual_swing']):.3f} deg")

# %%
# A 20 % longer rope is a 9 % lower frequency, and ZVD, designed for
# 2.0 m, leaves ten times the residual swing it leaves on its own model
# (still only a few hundredths of a degree). The payload mass does not change
# a pendulum's frequency, so it does not enter the design.
#
# A small grid with the evaluation harness
# ----------------------------------------
#
# :func:`~baselines.evaluation.scenarios.frequency_scenarios` builds
# plants whose frequency is :math:`(1 + e)` times the nominal one, by
# setting the cable length to :math:`l_0/(1+e)^2`, for each error :math:`e`
# and each seed (a seed draws the move: its distance and direction, the same
# for every policy).
# :func:`~baselines.evaluation.registry.planar_policy_specs` is the table of
# policies the comparison knows; we pick the unshaped command, four shapers
# (EI with the 5 % tolerance of the first tutorial) and the LQR feedback
# baseline, which needs a swing sensor the shapers do without.

specs = planar_policy_specs(ei_vtol=0.05)
names = ["unshaped", "zv", "zvd", "ei", "ei2hump", "lqr"]
errors = (-0.2, -0.15, -0.1, -0.05, 0.05, 0.1, 0.15, 0.2)
scenarios = nominal_scenarios(PLANAR_ID, seeds=3, env_kwargs=my_crane) + frequency_scenarios(
    PLANAR_ID, seeds=3, errors=errors, env_kwargs=my_crane
)
result = evaluate([specs[n] for n in names], scenarios, progress=False)
print(f"{len(result)} episodes: {len(names)} policies x {len(scenarios)} scenarios")
plant_columns = (result.column("frequency_error"), result.column("cable_length"))
plants = sorted(set(zip(*plant_columns, strict=True)))
print("plants (frequency error: cable length):")
print("  " + ", ".join(f"{100 * e:+.0f} %: {length:.2f} m" for e, length in plants))

# %%
# The table: mean residual swing (degrees) over the three moves at each
# frequency error, the worst of them all, and the mean move time. Every
# policy was designed once, on the 2.0 m model.

grid = sorted({e for e, _ in plants})
print(f"{'policy':9s}" + "".join(f"{100 * e:+7.0f}%" for e in grid) + "   worst  move (s)")
curves = {}
for name in names:
    rows = result.select(policy=name)
    means = [rows.select(frequency_error=e).values("residual_swing").mean() for e in grid]
    curves[name] = np.array(means)
    worst = math.degrees(rows.values("residual_swing").max())
    print(
        f"{name:9s}"
        + "".join(f"{math.degrees(v):8.3f}" for v in means)
        + f"{worst:8.3f}{rows.values('move_time').mean():9.2f}"
    )

# %%
# Reading it: ZV is nearly perfect at 0 % but leaves about a degree at
# ±10 % and two at ±20 %. ZVD stays under 0.15° within ±10 % and reaches
# 0.7° at ±20 %. EI with a 5 % tolerance is flat: it gives up a little at
# 0 % (0.26°) to stay under 0.36° over the whole band, in the same 5.8 s as
# ZVD. EI 2-hump has about the same worst case with a far better middle, for
# a 1.4 s longer move. The LQR regulator, with a perfect swing sensor, is the
# most robust of all (0.12° at most on average), but its moves take 9 s. A
# plot of the same numbers, in the colours every figure of the documentation
# uses for these policies (:func:`baselines.plots.policy_style`):

fig, ax = plt.subplots(figsize=(7.0, 4.5))
for name in names:
    style = plots.policy_style(name)
    ax.plot(
        100.0 * np.array(grid),
        np.degrees(curves[name]),
        color=style.colour,
        marker=style.marker,
        linestyle=style.linestyle,
        label=plots.policy_label(name),
    )
ax.set_yscale("log")
ax.set_xlabel("natural-frequency error of the plant (%)")
ax.set_ylabel("mean residual swing (deg)")
ax.set_title("designed on a 2.0 m rope, run on 1.4-3.1 m")
ax.legend(ncol=2)
fig.tight_layout()

# %%
# The price of robustness
# -----------------------
#
# Every shaper delays the move by its duration; feedback by the time it
# takes to regulate. The trade-off in one picture: the worst residual swing
# over the ±20 % band against the mean move time.

fig, ax = plt.subplots(figsize=(6.0, 4.0))
for name in names:
    rows = result.select(policy=name)
    style = plots.policy_style(name)
    ax.plot(
        rows.values("move_time").mean(),
        math.degrees(rows.values("residual_swing").max()),
        color=style.colour,
        marker=style.marker,
        markersize=9,
        linestyle="none",
        label=plots.policy_label(name),
    )
ax.set_yscale("log")
ax.set_xlabel("mean move time (s)")
ax.set_ylabel("worst residual swing over ±20 % (deg)")
ax.legend(ncol=2)
fig.tight_layout()

# %%
# To run this on your crane, change ``my_crane`` (any env argument works:
# ``max_speed``, ``max_acceleration``, ``ideal_drive``, ``double_pendulum``
# for a hook and rigging, ...), the error grid and the seeds. Other plant
# deviations have their own builders (``mass_scenarios``,
# ``damping_scenarios``, ``wind_scenarios``, ``sensor_scenarios``), and
# ``crane-shaping compare`` runs the full comparison with paired statistics
# (5 seeds per scenario, bootstrap intervals and Wilcoxon tests).

design_env.close()
plant_env.close()
