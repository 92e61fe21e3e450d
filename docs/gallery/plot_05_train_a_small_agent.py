"""
Train and evaluate a small learned shaper
=========================================

This tutorial trains a reinforcement-learning agent on the planar crane and
evaluates it against ZVD on the same moves and plants. **It is a
demonstration of the workflow, not a training run**: it trains for 12 288
env steps (10-20 s on two busy cores), where the agent shipped with the
suite trained for 300 000. The command for a real run is at the end, and the
shipped agent is evaluated beside the small one to show what a real run
gives. The number to look at is the mean residual swing over the band of
frequency errors, against ZVD's.

It needs the ``train`` extra (``pip install "crane-shaping[train]"``:
stable-baselines3 and PyTorch).
"""

# %%
# What is trained
# ---------------
#
# The planar crane's training configuration, in ``agents/hyperparams/ppo.yml``,
# makes a *residual* learned shaper: the trolley is driven by ZVD, designed
# on the nominal model as always, and once ZVD's command has ended the agent
# sees the swing it left on the actual plant and has a 0.4 s window to cancel
# it with a small bounded correction (at most 30 % of top speed). Each
# training episode is one such window, on a plant whose natural frequency is
# drawn within ±20 % of the nominal one (domain randomization), so the agent
# learns to correct the frequency errors ZVD is sensitive to. The episodes
# run on the native vector env: 32 cranes in one physics batch, each with its
# own drawn plant, all starting the same move so that their windows coincide.
# :func:`~agents.train.load_config` resolves the configuration, the env's
# block over the ``default`` one:

import functools
import json
import math
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import agents
from agents.train import load_agent, load_config, train
from baselines import plots
from baselines.evaluation import (
    PLANAR_ID,
    PolicySpec,
    evaluate,
    frequency_scenarios,
    nominal_scenarios,
    planar_policy_specs,
)

config = load_config("ppo", PLANAR_ID)
for key in ("n_timesteps", "n_envs", "n_steps", "batch_size", "randomize", "residual"):
    print(f"{key:12s} {config[key]}")
print(f"{'network':12s} {config['policy_kwargs']['net_arch']}")

# %%
# Train
# -----
#
# :func:`agents.train.train` is what ``python -m agents.train`` runs. We pass
# a small ``timesteps`` (three PPO updates of 32 cranes x 128 steps) and a temporary
# run folder, evaluate every 4096 steps on three full episodes of the
# training band and keep one checkpoint, at the end. The seed makes the run
# repeatable on the same machine (another CPU's arithmetic may move the last
# digits, and with them the numbers below).

run_folder = tempfile.TemporaryDirectory()
run = Path(run_folder.name) / "tiny-ppo"
result = train(
    "ppo",
    PLANAR_ID,
    seed=0,
    timesteps=12_288,
    out=run,
    progress=False,
    eval_freq=4096,
    eval_episodes=3,
    checkpoint_freq=12_288,
)
print(f"trained {result.timesteps} steps in {result.seconds:.1f} s")
print(f"run folder: {sorted(p.name for p in run.iterdir())}")
history = json.loads((run / "eval.json").read_text())["history"]
for h in history:
    print(
        f"  after {h['timesteps']:6.0f} steps: residual swing {h['residual_swing_deg']:.3f} deg, "
        f"move time {h['move_time']:.2f} s"
    )

# %%
# The run folder holds what a real run writes: the model, the resolved
# configuration, the command, the evaluation and the observation
# normalization. Three evaluation episodes are a noisy measure; the
# evaluation harness gives a fairer one.
#
# Evaluate against ZVD
# --------------------
#
# :func:`agents.train.load_agent` returns the trained agent as a policy with
# stable-baselines3's ``predict`` on the env's raw observations, so the
# evaluation harness runs it like any shaper. A
# :class:`~baselines.evaluation.registry.PolicySpec` says how to build it on the
# nominal env. The shipped agent (``planar-ppo-residual``, 300 000 steps)
# is loaded the same way. (As with any model file, load only run folders
# you trust.)

shipped = Path(agents.__file__).parent / "models" / "planar-ppo-residual"
specs = planar_policy_specs()
candidates = [
    specs["unshaped"],
    specs["zvd"],
    PolicySpec("tiny-ppo", functools.partial(load_agent, run), env_id=PLANAR_ID),
    PolicySpec("planar-ppo-residual", functools.partial(load_agent, shipped), env_id=PLANAR_ID),
]
errors = (-0.2, -0.1, 0.1, 0.2)
scenarios = nominal_scenarios(PLANAR_ID, seeds=3) + frequency_scenarios(
    PLANAR_ID, seeds=3, errors=errors
)
table = evaluate(candidates, scenarios, progress=False)
grid = sorted(set(table.column("frequency_error")))
header = "".join(f"{100 * e:+7.0f}%" for e in grid) + "    mean  move (s)  completed"
print(f"{'policy':20s}{header}")
curves = {}
for spec in candidates:
    rows = table.select(policy=spec.name)
    means = np.array([rows.select(frequency_error=e).values("residual_swing").mean() for e in grid])
    curves[spec.name] = means
    print(
        f"{spec.name:20s}"
        + "".join(f"{math.degrees(v):8.3f}" for v in means)
        + f"{math.degrees(rows.values('residual_swing').mean()):8.3f}"
        + f"{rows.values('move_time').mean():9.2f}"
        + f"{sum(rows.column('move_completed')):6d} of {len(rows)}"
    )
zvd_mean = table.select(policy="zvd").values("residual_swing").mean()
for name in ("tiny-ppo", "planar-ppo-residual"):
    mean = table.select(policy=name).values("residual_swing").mean()
    print(f"{name} leaves {100 * mean / zvd_mean:.0f} % of ZVD's mean residual swing")

# %%
# After 12 288 steps the small agent has learned little: its mean residual
# swing is within some per cent of ZVD's (a little less at the edges of the
# band, a little more at the nominal plant), and its correction window costs
# about 0.4 s per move. The shipped agent, trained for 300 000 steps, leaves
# about a quarter of ZVD's mean residual swing. Its mean move time is longer
# than its window explains because of the moves the table counts as not
# completed: there its correction ended the trolley more than 1 cm from the
# target, so the move does not count as finished and its move time is the
# whole 20 s episode (see :mod:`crane_envs.metrics`).

fig, ax = plt.subplots(figsize=(7.0, 4.2))
for name, means in curves.items():
    style = plots.policy_style(name)
    ax.plot(
        100.0 * np.array(grid),
        np.degrees(means),
        color=style.colour,
        marker=style.marker,
        linestyle=style.linestyle,
        label=plots.policy_label(name),
    )
ax.set_yscale("log")
ax.set_xlabel("natural-frequency error of the plant (%)")
ax.set_ylabel("mean residual swing (deg)")
ax.set_title("PlanarCrane-v0, realistic drive, 3 moves per plant")
ax.legend()
fig.tight_layout()

run_folder.cleanup()

# %%
# A real training run
# -------------------
#
# The shipped agent came from this command (300 000 steps; 315 s on a
# 2-core machine; ``--out`` chooses the run folder, ``runs/...`` by
# default):
#
# .. code-block:: bash
#
#     pip install -e ".[train]"
#     python -m agents.train --algo ppo --env crane_envs/PlanarCrane-v0 --seed 0
#
# ``--hyperparams k=v`` and ``--env-kwargs k=v`` override the configuration
# (for instance ``--hyperparams residual=null`` for an agent that drives the
# crane from the start), ``--algo sac`` or ``td3`` change the algorithm, and
# ``python -m agents.compare RUN ...`` runs the robustness sweep on trained
# runs. Sweeps over seeds and hyperparameters run on Ray Tune (see the
# "Run a training sweep on a Ray cluster" example).
