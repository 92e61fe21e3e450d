"""
Run a training sweep on a Ray cluster
=====================================

A single training run says little about an algorithm: seeds differ, and
the hyperparameters and the band of plants the agent trains on matter.
:mod:`agents.sweep` runs a grid of training runs (algorithms, envs, seeds)
times random draws from a search space on `Ray Tune
<https://docs.ray.io/en/latest/tune/index.html>`_, on this machine or on a
cluster, and ranks the trials by their *robust residual swing*: the mean
residual swing (deg) of the trained agent over the nominal plant and
natural-frequency errors of -20, -10, +10 and +20 %.

**This example is shown, not run, when the documentation is built**: the
shipped sweep trains four agents for 100 000 steps each. It needs the
``train`` and ``ray`` extras (``pip install -e ".[train,ray]"``); run it as
a script to start the sweep.
"""

# %%
# The sweep file
# --------------
#
# A sweep is a YAML file; the suite ships ``agents/sweeps/planar_ppo.yml``
# (two seeds, two draws of the search space each: the learning rate, the
# discount and the training band of frequency errors).
# :func:`agents.sweep.load_sweep` reads and checks it: an unknown key, env,
# algorithm or sampler is an error naming it, before any Ray worker starts.

from pathlib import Path

import agents
from agents.sweep import SweepSpec, load_sweep, sweep
from agents.train import load_agent

shipped = load_sweep(Path(agents.__file__).parent / "sweeps" / "planar_ppo.yml")
print(f"{shipped.name}: {shipped.n_trials} trials of {shipped.timesteps} steps")
print(f"searched: {shipped.searched()}")

# %%
# A sweep of your own
# -------------------
#
# The same keys as a mapping: a value is fixed unless it is a one-key
# mapping naming one of Ray Tune's samplers (``choice``, ``grid``,
# ``uniform``, ``loguniform``, ``randint``, ``qrandint``, ``quniform``).
# Here: PPO on the planar crane with a 1.5 m cable, three seeds, the
# learning rate on a log scale, and two training bands. ``resources`` is the
# CPUs each trial reserves; ``max_failures`` the retries of a trial whose
# worker died, from its last checkpoint.

spec = SweepSpec.from_mapping(
    {
        "name": "planar_ppo_long_cable",
        "algorithms": ["ppo"],
        "envs": ["crane_envs/PlanarCrane-v0"],
        "seeds": [0, 1, 2],
        "num_samples": 2,
        "timesteps": 50_000,
        "report_every": 10_000,
        "env_kwargs": {"cable_length": 1.5},
        "randomize": {
            "choice": [{"frequency_error": [-0.1, 0.1]}, {"frequency_error": [-0.2, 0.2]}]
        },
        "hyperparams": {"ppo": {"learning_rate": {"loguniform": [1.0e-4, 1.0e-3]}}},
        "evaluation": {"frequency_errors": [-0.2, -0.1, 0.1, 0.2], "seeds": 3},
        "resources": {"cpu": 1},
        "max_failures": 2,
        "search_seed": 0,
    }
)
print(f"{spec.name}: {spec.n_trials} trials, searched {spec.searched()}")

# %%
# Run it
# ------
#
# ``address=None`` starts a local Ray for the sweep (all CPUs, or
# ``num_cpus``) and shuts it down at the end. On a cluster, pass
# ``address="auto"`` on a node that has joined it, or the head node's
# ``"ray://HEAD:10001"``. Every node needs the packages, and with more than
# one node ``storage`` must be a folder or URI (``s3://...``) that every
# node reaches. Interrupted (Ctrl+C, a lost driver)? Call it again with
# ``resume=True``: finished trials are kept, the others continue from their
# last checkpoints.

ADDRESS = None  # or "auto", or "ray://HEAD:10001"
result = sweep(spec, out=Path("sweeps") / spec.name, address=ADDRESS, num_cpus=None)
print((result.out / "results.md").read_text(encoding="utf-8"))
if not result.complete:
    print("not every trial finished: run again with resume=True")

# %%
# The ranking and the best agent
# ------------------------------
#
# ``result.rows`` is the ranking, best first (also ``results.csv`` and
# ``results.md`` in the output folder), and ``best/`` the best trial's run
# folder as ``python -m agents.train`` writes one, with the equivalent
# training command in ``command.txt``; :func:`agents.train.load_agent`
# loads it as a policy for the evaluation harness (the fifth tutorial shows
# how to compare it with ZVD).

for row in result.rows[:3]:
    print(
        f"rank {row['rank']}: seed {row['seed']}, robust residual swing "
        f"{row['robust_residual_swing_deg']:.3f} deg "
        f"(worst {row['worst_residual_swing_deg']:.3f}, nominal "
        f"{row['nominal_residual_swing_deg']:.3f}), {row['timesteps']} steps"
    )
if result.best_dir is not None:
    print((result.best_dir / "command.txt").read_text(encoding="utf-8"))
    best = load_agent(result.best_dir)

# %%
# From the command line
# ---------------------
#
# The same, with a sweep file:
#
# .. code-block:: bash
#
#     python -m agents.sweep agents/sweeps/planar_ppo.yml                  # local Ray
#     python -m agents.sweep agents/sweeps/planar_ppo.yml --address auto   # this node's cluster
#     python -m agents.sweep agents/sweeps/planar_ppo.yml --address ray://HEAD:10001 \
#         --storage s3://bucket/sweeps
#     python -m agents.sweep agents/sweeps/planar_ppo.yml --resume         # continue
#
# It exits with status 0 when every trial finished, 1 if some did not (and
# prints the ``--resume`` command), 2 on a bad sweep file or a missing extra.
