"""The suite's timing tools, and the machine caption every one of them prints.

One command per layer, each printing its tables and then
:func:`~crane_envs.bench.machine.machine_caption`:

* ``python -m crane_envs.bench`` (:mod:`crane_envs.bench.envs`): every env's
  throughput against ``CartPole-v1`` (single and native vector envs), its
  physics accuracy at the default step and its memory;
* ``python -m crane_envs.bench.soak`` (:mod:`crane_envs.bench.soak`): a
  million steps of every env with random, extreme and non-finite actions
  (rates, memory growth, refused actions);
* ``python -m baselines.bench [--under-load]`` (:mod:`baselines.bench`): the
  shaper designs from scratch, idle and beside a busy process;
* ``python -m agents.bench`` (:mod:`agents.bench`): PPO training on the native
  vector envs against ``DummyVecEnv`` (the ``train`` extra).

No test asserts a speed: speed and memory targets are read off these
commands' output.
"""

from __future__ import annotations

from crane_envs.bench.machine import machine_caption

__all__ = ["machine_caption"]
