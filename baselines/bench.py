"""Timing of the shaper designs, idle and beside a busy process: the load benchmark.

``python -m baselines.bench [--under-load]`` times every expensive
design from scratch (caches cleared), as the comparison builds it: the
robust slew compensation of the tower crane
(:func:`baselines.slew.slew_compensation`, realistic and ideal drives), the
general multi-input solver on the tower (the comparison's ``solver``
policy) and on a two-input, two-mode problem with amplitude bounds and
unequal impulse counts, the solved single-input shapers (EI, three-hump EI,
UM-ZVD, SI), and a short comparison (a few episodes of
:func:`baselines.evaluation.evaluate`). Each figure is the median of
``--repeat`` runs.

``--under-load`` times everything twice in one run: on the machine as it is,
then with a busy-loop process (``python -c "while True: pass"``) that the
command starts itself, pinned to one CPU, and stops by its PID at the end;
it prints both medians and their ratio. On a machine with two or more CPUs
a design that runs on one core and does not fight for threads gives a ratio
near 1 (the target is at most 1.5); BLAS or OpenMP threads that spin
against the busy process make it several times slower.

The output ends with the machine caption (:func:`crane_envs.bench.machine.machine_caption`).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from types import SimpleNamespace
from typing import Any

import numpy as np

__all__ = ["benchmark_model", "busy_process", "cases", "main"]


def benchmark_model() -> Any:
    """Two-input, two-mode model of the benchmark (a ModalModel-like namespace).

    Modes at 1.0 and 2.7 rad/s (damping 0 and 0.05); gains
    ``[[1.0, 0.6], [-0.4, 1.2]]`` for the inputs ``trolley`` and ``bridge``.
    """
    names = ("trolley", "bridge")
    return SimpleNamespace(
        frequencies=np.array([1.0, 2.7]),
        damping_ratios=np.array([0.0, 0.05]),
        input_gains=np.array([[1.0, 0.6], [-0.4, 1.2]]),
        input_names=names,
        mode_names=("mode0", "mode1"),
        input_index=lambda n: n if isinstance(n, int) else names.index(n),
    )


def cases() -> list[tuple[str, Callable[[], object]]]:
    """Return the timed cases as (label, function); each function designs from scratch."""
    import gymnasium as gym

    import crane_envs  # noqa: F401  (registers the ids)
    from baselines import evaluation, shapers, slew
    from baselines.multi_input import solve_multi_input
    from baselines.policies import robust_slew_policy

    tower_specs = evaluation.tower_policy_specs()
    solver = tower_specs["solver"]

    def robust_slew(ideal: bool) -> Callable[[], object]:
        def run() -> object:
            slew.slew_compensation.cache_clear()
            env = gym.make(evaluation.TOWER_ID, actuated=("slew",), ideal_drive=ideal)
            try:
                return robust_slew_policy(env)
            finally:
                env.close()

        return run

    def tower_solver() -> object:
        shapers.cache_clear()
        env = gym.make(evaluation.TOWER_ID, **dict(solver.env_kwargs))
        try:
            return solver.build(env)
        finally:
            env.close()

    model = benchmark_model()

    def two_mode_solver() -> object:
        return solve_multi_input(
            model, [3, 2], rigid_body=[1.0, 0.0], amplitude_bounds=[(0.0, 1.0), (-1.0, 1.0)]
        )

    def solved(fn: Callable[[], object]) -> Callable[[], object]:
        def run() -> object:
            shapers.cache_clear()
            return fn()

        return run

    def short_comparison() -> object:
        specs, scenarios = evaluation.default_suite(
            policies=["unshaped", "zvd", "ei", "mi_zv", "robust_slew"],
            scenario_sets=["nominal"],
            seeds=1,
            drives=["realistic"],
        )
        slew.slew_compensation.cache_clear()
        shapers.cache_clear()
        return evaluation.evaluate(specs, scenarios, progress=False)

    return [
        ("robust_slew design (tower, realistic drives)", robust_slew(False)),
        ("robust_slew design (tower, ideal drives)", robust_slew(True)),
        ("general solver (tower: base_y compensated by the slew)", tower_solver),
        ("general solver (2 inputs, 2 modes, counts (3, 2), bounds)", two_mode_solver),
        ("EI (zeta 0.1)", solved(lambda: shapers.ei(1.0, 0.1))),
        ("EI 3-hump (zeta 0.1)", solved(lambda: shapers.ei3hump(1.0, 0.1))),
        ("UM-ZVD (zeta 0.1)", solved(lambda: shapers.um_zvd(1.0, 0.1))),
        ("SI (I = 0.3)", solved(lambda: shapers.si(1.0, 0.0, 0.05, 0.3))),
        ("short comparison (7 episodes, designs included)", short_comparison),
    ]


def _median_seconds(fn: Callable[[], object], repeat: int) -> float:
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)


@contextlib.contextmanager
def busy_process() -> Iterator[int]:
    """Run a busy-loop Python process, pinned to one CPU, for the block; yield its PID.

    The process is pinned to the first CPU of this process's affinity mask
    (Linux; elsewhere it runs unpinned) and killed by its PID at the end.
    """
    proc = subprocess.Popen(
        [sys.executable, "-c", "while True: pass"],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        with contextlib.suppress(AttributeError, OSError):
            os.sched_setaffinity(proc.pid, {min(os.sched_getaffinity(0))})
        time.sleep(0.5)  # let it take its CPU
        yield proc.pid
    finally:
        proc.kill()
        proc.wait()


def _table(rows: list[tuple[str, float, float | None]]) -> str:
    loaded = any(r[2] is not None for r in rows)
    head = "| design | idle (ms) |" + (" one busy process (ms) | ratio |" if loaded else "")
    sep = "|---|---|" + ("---|---|" if loaded else "")
    lines = [head, sep]
    for label, idle, busy in rows:
        line = f"| {label} | {1e3 * idle:.1f} |"
        if busy is not None:
            line += f" {1e3 * busy:.1f} | {busy / idle:.2f} |"
        lines.append(line)
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark and print the table (ms) and the machine caption.

    Returns 0, or 1 with ``--under-load`` when a ratio exceeds ``--max-ratio``.
    """
    doc = __doc__ or ""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per timing (default 3)")
    parser.add_argument(
        "--under-load",
        action="store_true",
        help="time everything again beside a busy-loop process pinned to one CPU",
    )
    parser.add_argument(
        "--max-ratio",
        type=float,
        default=1.5,
        help="with --under-load: exit with status 1 if a ratio exceeds this (default 1.5)",
    )
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error(f"--repeat must be >= 1, got {args.repeat}")

    t_start = time.perf_counter()
    timed = cases()
    for _, fn in timed:  # warm-up: imports, first calls
        fn()
    idle = [_median_seconds(fn, args.repeat) for _, fn in timed]
    busy: list[float | None] = [None] * len(timed)
    if args.under_load:
        with busy_process():
            busy = [_median_seconds(fn, args.repeat) for _, fn in timed]
    rows = [(label, i, b) for (label, _), i, b in zip(timed, idle, busy, strict=True)]
    print(f"Shaper designs from scratch, median of {args.repeat} runs each:")
    print()
    print(_table(rows))
    print()
    from crane_envs.bench.machine import machine_caption

    print(machine_caption())
    print(f"Run time {time.perf_counter() - t_start:.0f} s.")
    if args.under_load:
        worst = max(b / i for _, i, b in rows if b is not None)
        verdict = "within" if worst <= args.max_ratio else "over"
        print(f"Largest ratio {worst:.2f}: {verdict} the target of {args.max_ratio:g}.")
        return 0 if worst <= args.max_ratio else 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
