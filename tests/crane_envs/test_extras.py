"""Entry points without their extra: one line naming the extra, exit status 2, no traceback.

The extras' modules are blocked in a subprocess (``sys.modules[name] = None``
makes their import fail as if they were not installed), so the test runs on a
full development install.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from crane_envs.extras import EXTRAS, MissingExtraError, entry_point, install_command, require

COMMANDS = [
    ("train", "agents.train", ["--algo", "ppo", "--env", "crane_envs/PlanarCrane-v0"]),
    ("train", "agents.shaper_design", []),
    ("train", "agents.bench", ["--envs", "crane_envs/PlanarCrane-v0"]),
    ("train", "agents.compare", ["agents/models/planar-ppo-residual"]),
    ("train", "agents.sweep", ["agents/sweeps/planar-residual.yml"]),
    ("ray", "baselines.cli", ["compare", "--backend", "ray", "--no-agents", "--out", "OUT"]),
]


def run_without(extra: str, module: str, argv: list[str]) -> subprocess.CompletedProcess[str]:
    blocked = list(EXTRAS[extra])
    code = (
        "import runpy, sys\n"
        f"sys.modules.update(dict.fromkeys({blocked!r}))\n"
        f"sys.argv = [{module!r}, *{argv!r}]\n"
        f"runpy.run_module({module!r}, run_name='__main__')\n"
    )
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=240
    )


@pytest.mark.parametrize(("extra", "module", "argv"), COMMANDS)
def test_an_entry_point_without_its_extra_prints_one_line_and_exits_2(
    extra, module, argv, tmp_path
):
    argv = [str(tmp_path) if a == "OUT" else a for a in argv]
    result = run_without(extra, module, argv)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert f"needs the {extra} extra" in lines[0] and install_command(extra) in lines[0]
    assert "Traceback" not in result.stderr


def test_require_names_the_extra_and_the_missing_module(monkeypatch):
    monkeypatch.setitem(sys.modules, "yaml", None)
    with pytest.raises(MissingExtraError, match=r"training needs the train extra.*'yaml'"):
        require("train", "training")
    with pytest.raises(ValueError, match="unknown extra"):
        require("nope", "x")


def test_entry_point_passes_other_errors_through():
    @entry_point("prog")
    def main() -> int:
        raise ModuleNotFoundError("No module named 'not_an_extra'", name="not_an_extra")

    with pytest.raises(ModuleNotFoundError):
        main()

    @entry_point("prog")
    def needs_plot() -> int:
        raise ModuleNotFoundError("No module named 'matplotlib.pyplot'", name="matplotlib.pyplot")

    assert needs_plot() == 2


def test_the_machine_caption_names_the_cpu_the_blas_and_the_versions():
    from crane_envs.bench.machine import machine_caption, usable_cpus

    caption = machine_caption()
    assert caption.startswith("Machine: ") and "logical CPUs" in caption
    assert f"({usable_cpus()} usable)" in caption
    assert "BLAS: " in caption and "threads" in caption and "load average" in caption
    import numpy as np

    assert f"numpy {np.__version__}" in caption
