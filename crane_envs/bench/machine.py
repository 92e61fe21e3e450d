"""The machine a figure was measured on: the caption every benchmark command prints.

Timings mean little without the machine behind them, so each command that
prints one (``python -m crane_envs.bench``, ``python -m crane_envs.bench.soak``,
``python -m baselines.bench``, ``python -m agents.bench``,
``crane-shaping compare``) ends with :func:`machine_caption`: the CPU model,
the logical CPUs this process may use, the load average when it ran (other
work on the machine), the operating system, Python, numpy's BLAS library and
its thread setting, and the versions of the packages the figures depend on.

Nothing here is read at import time.
"""

from __future__ import annotations

import os
import platform
import sys
from importlib import metadata
from pathlib import Path

__all__ = ["cpu_model", "machine_caption", "usable_cpus"]

PACKAGES = ("numpy", "scipy", "pymunk", "gymnasium", "numba", "torch", "stable-baselines3")
"""Packages whose versions the caption names (those installed)."""


def cpu_model() -> str:
    """Return the CPU's model name (``/proc/cpuinfo`` on Linux, else ``platform``)."""
    cpuinfo = Path("/proc/cpuinfo")
    try:
        for line in cpuinfo.read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or "unknown CPU"


def usable_cpus() -> int:
    """Return the number of logical CPUs this process may run on (its affinity mask)."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # not Linux
        return os.cpu_count() or 1


def _blas() -> str:
    """Describe numpy's BLAS and its thread setting (threadpoolctl), with thread variables."""
    import numpy  # noqa: F401  (loads the BLAS library threadpoolctl inspects)
    from threadpoolctl import threadpool_info

    parts = []
    for lib in threadpool_info():
        if lib.get("user_api") != "blas":
            continue
        name = {"openblas": "OpenBLAS", "mkl": "MKL", "blis": "BLIS"}.get(
            str(lib.get("internal_api")), str(lib.get("internal_api"))
        )
        arch = f" {lib['architecture']}" if lib.get("architecture") else ""
        parts.append(f"{name} {lib.get('version')}{arch}, {lib.get('num_threads')} threads")
    env = [
        f"{k}={os.environ[k]}"
        for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")
        if k in os.environ
    ]
    text = "; ".join(parts) or "no BLAS found"
    torch = sys.modules.get("torch")
    if torch is not None:  # only if this process uses it (importing it costs a second)
        text += f"; torch {torch.get_num_threads()} threads"
    return f"{text} ({', '.join(env)})" if env else text


def _versions() -> str:
    out = []
    for name in PACKAGES:
        try:
            out.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            continue
    return ", ".join(out)


def machine_caption() -> str:
    """Return a one-paragraph description of this machine for a benchmark's caption.

    Returns
    -------
    str
        E.g. ``"Machine: AMD EPYC, 2 logical CPUs (2 usable), load average
        1.02 / 0.51 / 0.20; Linux 6.1 x86_64; Python 3.11.7; BLAS: OpenBLAS
        0.3.31 Haswell, 2 threads; numpy 2.4.6, scipy 1.17.1, ..."``. The
        load average (1, 5 and 15 minutes) counts the processes wanting a CPU,
        this one included: about 1 on an otherwise idle machine.
    """
    try:
        load = " / ".join(f"{v:.2f}" for v in os.getloadavg())
    except (AttributeError, OSError):
        load = "unknown"
    return (
        f"Machine: {cpu_model()}, {os.cpu_count()} logical CPUs ({usable_cpus()} usable), "
        f"load average {load}; {platform.system()} {platform.release()} {platform.machine()}; "
        f"Python {sys.version.split()[0]}; BLAS: {_blas()}; {_versions()}."
    )
