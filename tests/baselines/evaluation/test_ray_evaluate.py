"""The ray backend of the evaluation harness gives the local backend's table."""

from __future__ import annotations

import functools
import subprocess
import sys

import pytest

from baselines import evaluation as ev
from baselines.cli import main
from baselines.evaluation import ray_backend
from baselines.evaluation.rollout import jobs, run_jobs
from baselines.policies import make_policy


def test_without_ray_the_error_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray now raises ImportError
    with pytest.raises(ImportError, match=r'pip install "crane-shaping\[ray\]"'):
        ray_backend.require_ray()
    specs = [ev.planar_policy_specs()["unshaped"]]
    scenarios = ev.nominal_scenarios(ev.PLANAR_ID, 1)
    with pytest.raises(ImportError, match=r"crane-shaping\[ray\]"):
        ev.evaluate(specs, scenarios, progress=False, backend="ray")


def test_unknown_backend_is_refused():
    with pytest.raises(ValueError, match="unknown backend 'dask'"):
        ev.evaluate([], [], backend="dask")


def test_importing_the_harness_does_not_import_ray():
    code = (
        "import sys, baselines.evaluation, baselines.evaluation.ray_backend, baselines.cli;"
        "print('ray' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_ray_workers_get_the_folder_the_packages_are_imported_from():
    root = ray_backend.package_root()
    assert (root / "baselines" / "evaluation" / "ray_backend.py").is_file()
    assert (root / "crane_envs").is_dir()


def _grid():
    planar = ev.planar_policy_specs()
    tower = ev.tower_policy_specs()
    specs = [planar["unshaped"], planar["zvd"], tower["unshaped"], tower["mi_zv"]]
    # a spec whose build is a partial of a module-level function, as the docs ask
    specs.append(
        ev.PolicySpec("ei_partial", functools.partial(make_policy, "ei", vtol=0.05), {},
                      ev.PLANAR_ID)
    )  # fmt: skip
    scenarios = []
    for env_id in (ev.PLANAR_ID, ev.TOWER_ID):
        scenarios += ev.build_scenarios(["nominal", "frequency", "mass"], env_id, 1)
        scenarios += ev.nominal_scenarios(env_id, (0, 1), env_kwargs={"ideal_drive": True})
    return specs, scenarios


def test_ray_and_local_backends_give_identical_tables(ray_cluster, tmp_path):
    specs, scenarios = _grid()
    local = ev.evaluate(specs, scenarios, progress=False)
    remote = ev.evaluate(specs, scenarios, progress=False, backend="ray")
    assert len(local) == 3 * 9 + 2 * 9  # planar: 3 policies, tower: 2; 9 episodes each
    assert remote == local
    assert remote.rows == local.rows  # same order too
    ev.write_csv(local, tmp_path / "local.csv")
    ev.write_csv(remote, tmp_path / "ray.csv")
    assert (tmp_path / "ray.csv").read_bytes() == (tmp_path / "local.csv").read_bytes()
    # the shaped policies do something: not every row is the same episode
    swings = {round(r["residual_swing"], 12) for r in local.rows}
    assert len(swings) > len(local) // 2


def test_ray_rows_do_not_depend_on_the_chunking(ray_cluster):
    specs, scenarios = _grid()
    grid = list(jobs(specs[:2], scenarios[:6]))
    expected = run_jobs(grid)
    done = []
    assert ray_backend.ray_rows(grid, chunk_size=1, on_done=done.append) == expected
    assert done == [1] * len(grid)
    assert ray_backend.ray_rows(grid, chunk_size=len(grid)) == expected
    with pytest.raises(ValueError, match="chunk_size"):
        ray_backend.ray_rows(grid, chunk_size=0)
    # the one public way in: evaluate(..., backend="ray", chunk_size=...)
    table = ev.evaluate(specs[:2], scenarios[:6], progress=False, backend="ray", chunk_size=1)
    assert table.rows == ev.EvaluationResult(expected).rows


def test_compare_command_with_the_ray_backend_writes_the_same_files(ray_cluster, tmp_path):
    args = ["compare", "--env", "planar", "--policies", "unshaped,zv", "--seeds", "1",
            "--drive", "ideal", "--no-plots", "--no-progress"]  # fmt: skip
    assert main([*args, "--out", str(tmp_path / "local")]) == 0
    assert main([*args, "--out", str(tmp_path / "ray"), "--backend", "ray"]) == 0
    for name in ("results.csv", "results.json", "summary.md"):
        assert (tmp_path / "ray" / name).read_bytes() == (tmp_path / "local" / name).read_bytes()


def test_address_needs_the_ray_backend(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["compare", "--address", "auto", "--no-plots"])
    assert exc.value.code == 2
    assert "--address needs --backend ray" in capsys.readouterr().err
