"""agents.sweep: sweep files, and tiny sweeps on a local Ray (2 CPUs) end to end."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import yaml

from agents import sweep as S

try:  # the Tune callbacks of the fault and resume tests (module level: pickled by reference)
    from ray import tune

    _Callback: type = tune.Callback
except ImportError:  # pragma: no cover - without the ray extra the Ray tests skip
    _Callback = object

PLANAR = "crane_envs/PlanarCrane-v0"
TINY_PPO = {"n_envs": 2, "n_steps": 64, "batch_size": 64, "n_epochs": 1}


def _tiny(name, timesteps=512, report_every=256, **extra):
    doc = {
        "name": name,
        "algorithms": ["ppo"],
        "envs": [PLANAR],
        "seeds": [0, 1],
        "timesteps": timesteps,
        "report_every": report_every,
        "env_kwargs": {"ideal_drive": True},
        "randomize": {"frequency_error": [-0.1, 0.1]},
        "hyperparams": {"ppo": {**TINY_PPO, "learning_rate": {"loguniform": [1e-4, 1e-3]}}},
        "evaluation": {"frequency_errors": [-0.2, 0.2], "seeds": 1},
        "max_failures": 1,
    }
    doc.update(extra)
    return doc


def _write(tmp_path, doc):
    path = tmp_path / f"{doc['name']}.yml"
    path.write_text(yaml.safe_dump(doc))
    return path


# ------------------------------------------------------------------ sweep files
@pytest.mark.parametrize(
    "change, match",
    [
        ({"algorithm": ["ppo"]}, "unknown sweep keys"),
        ({"algorithms": ["a2c"]}, "unknown algorithms"),
        ({"envs": ["crane_envs/Nope-v0"]}, "unknown envs"),
        ({"timesteps": 0}, "timesteps"),
        ({"seeds": []}, "seeds"),
        ({"hyperparams": {"sac": {}}}, "keyed by algorithm"),
        ({"hyperparams": {"ppo": {"gamma": {"uniform": [0.999, 0.99]}}}}, "low < high"),
        ({"hyperparams": {"ppo": {"gamma": {"choice": []}}}}, "non-empty list"),
        ({"randomize": {"loguniform": [0.0, 1.0]}}, "low > 0"),
        ({"evaluation": {"frequency_errors": [0.0, 0.1]}}, "nonzero"),
        ({"evaluation": {"episodes": 3}}, "unknown evaluation keys"),
        ({"resources": {"gpu": 1}}, "resources"),
        ({"name": "../x"}, "plain folder name"),
    ],
)
def test_bad_sweep_files_are_refused_naming_the_key(change, match):
    with pytest.raises(ValueError, match=match):
        S.SweepSpec.from_mapping({**_tiny("t"), **change})


def test_the_example_sweep_file_is_package_data_and_loads():
    path = Path(S.__file__).parent / "sweeps" / "planar_ppo.yml"
    spec = S.load_sweep(path)
    assert spec.name == "planar_ppo" and spec.n_trials == 4
    assert spec.searched() == [
        "randomize",
        "hyperparams.ppo.learning_rate",
        "hyperparams.ppo.gamma",
    ]


def test_the_ray_extra_and_the_sweep_files_are_declared():
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    pyproject = tomllib.loads((Path(S.__file__).parents[1] / "pyproject.toml").read_text())
    assert "sweeps/*.yml" in pyproject["tool"]["setuptools"]["package-data"]["agents"]
    assert any("ray[tune]" in r for r in pyproject["project"]["optional-dependencies"]["ray"])
    assert "ray" in pyproject["project"]["optional-dependencies"]["dev"][0]


def test_grid_samplers_multiply_the_trials():
    doc = _tiny("g", hyperparams={"ppo": {"gamma": {"grid": [0.99, 0.995, 0.999]}}})
    assert S.SweepSpec.from_mapping(doc).n_trials == 2 * 3


def test_train_command_reads_back_as_the_trial_configuration():
    import shlex

    from agents.train import parse_pairs

    hyper = {"learning_rate": 1e-05, "gamma": 0.999, "normalize": True, "n_steps": 64,
             "randomize": {"frequency_error": [-0.2, 0.2]}, "policy": "MlpPolicy",
             "policy_kwargs": {"net_arch": [64, 64]}}  # fmt: skip
    env_kwargs = {"actuated": ["slew"], "ideal_drive": False}
    words = shlex.split(S.train_command("ppo", "crane_envs/TowerCrane-v0", 3, 5000, env_kwargs,
                                        hyper))  # fmt: skip
    assert words[:4] == ["python", "-m", "agents.train", "--algo"]
    env_at, hyper_at = words.index("--env-kwargs"), words.index("--hyperparams")
    assert parse_pairs(words[env_at + 1 : hyper_at], "--env-kwargs") == env_kwargs
    assert parse_pairs(words[hyper_at + 1 :], "--hyperparams") == hyper
    assert words[words.index("--seed") + 1] == "3"


def test_importing_the_sweep_module_imports_neither_ray_nor_torch():
    code = "import sys, agents.sweep; print(sorted({'ray', 'torch'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_without_ray_the_command_names_the_extra(tmp_path, monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray now raises ImportError
    path = _write(tmp_path, _tiny("noray"))
    assert S.main([str(path), "--out", str(tmp_path / "out")]) == 2
    assert 'pip install "crane-shaping[ray]"' in capsys.readouterr().err


def test_ray_session_connects_to_an_existing_cluster_and_leaves_it_running(monkeypatch):
    from baselines.evaluation import ray_backend as distributed

    calls = []

    class FakeRay:
        initialized = False

        def is_initialized(self):
            return self.initialized

        def init(self, **kwargs):
            calls.append(("init", kwargs))
            self.initialized = True

        def shutdown(self):
            calls.append(("shutdown", {}))
            self.initialized = False

    fake = FakeRay()
    monkeypatch.setitem(sys.modules, "ray", fake)
    with distributed.ray_session("ray://head:10001"):
        pass
    assert calls == [("init", {"address": "ray://head:10001"}), ("shutdown", {})]
    calls.clear()
    with distributed.ray_session(num_cpus=2):
        pass
    (_, kwargs), _ = calls
    assert kwargs["num_cpus"] == 2 and kwargs["address"] == "local"  # a new Ray, always
    # local workers import the packages the driver imported
    assert str(distributed.package_root()) in kwargs["runtime_env"]["env_vars"]["PYTHONPATH"]
    fake.initialized = True  # a session this process runs already: used, not shut down
    calls.clear()
    with distributed.ray_session("auto"):
        pass
    assert calls == []


# ------------------------------------------------------------------ on Ray
def _ray():
    ray = pytest.importorskip("ray")
    pytest.importorskip("stable_baselines3")
    return ray


def _ray_processes():
    out = subprocess.run(["ps", "-eo", "pid,ppid,args"], capture_output=True, text=True).stdout
    mine = str(os.getpid())
    return [line for line in out.splitlines() if ("raylet" in line or "gcs_server" in line)
            and mine in line.split()[:2]]  # fmt: skip


def test_two_trial_sweep_end_to_end_on_a_local_ray(tmp_path):
    ray = _ray()
    assert not ray.is_initialized(), "this test starts (and must stop) its own Ray"
    from agents.train import load_agent

    path = _write(tmp_path, _tiny("e2e"))
    out = tmp_path / "out"
    code = S.main([str(path), "--out", str(out), "--num-cpus", "2", "--quiet"])
    assert code == 0
    assert not ray.is_initialized()
    # the sweep's Ray is gone: no raylet or GCS server left behind (they exit
    # after ray.shutdown; a process that never does is caught by the per-test
    # timeout of pyproject.toml, with a stack dump, rather than by a clock here)
    while _ray_processes():
        time.sleep(0.2)

    import csv

    with (out / "results.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["rank"] for r in rows] == ["1", "2"]
    assert {r["seed"] for r in rows} == {"0", "1"}
    assert all(r["status"] == "finished" and r["timesteps"] == "512" for r in rows)
    swings = [float(r["robust_residual_swing_deg"]) for r in rows]
    assert swings == sorted(swings) and all(math.isfinite(s) and s > 0 for s in swings)
    assert len({r["learning_rate"] for r in rows}) == 2  # sampled per trial
    md = (out / "results.md").read_text()
    assert md.count(rows[0]["trial_id"]) == 1 and "robust residual swing" in md
    assert (out / "sweep.yml").read_text() == path.read_text()

    best = out / "best"
    assert sorted(p.name for p in best.iterdir()) == sorted(S.EXPORT_FILES)
    config = yaml.safe_load((best / "config.yml").read_text())
    assert config["seed"] == int(rows[0]["seed"]) and config["env_kwargs"] == {"ideal_drive": True}
    assert config["n_steps"] == 64 and config["randomize"] == {"frequency_error": [-0.1, 0.1]}
    assert "python -m agents.train --algo ppo" in (best / "command.txt").read_text()
    doc = json.loads((best / "eval.json").read_text())
    assert doc["frequency_sweep"]["robust_residual_swing_deg"] == swings[0]
    assert [r["timesteps"] for r in doc["reports"]] == [256]  # reported as it went
    # the exported agent, evaluated again, gives the table's figure
    again = S.robust_evaluation(
        lambda env: load_agent(best), PLANAR, {"ideal_drive": True}, [-0.2, 0.2], 1
    )
    assert again["robust_residual_swing_deg"] == pytest.approx(swings[0], rel=1e-12)


@pytest.fixture(scope="module")
def sweep_cluster(ray_cluster):
    """Return the shared local Ray (``tests/conftest.py``), with the train extra sweeps need."""
    _ray()
    return ray_cluster


class KillFirstReporter(_Callback):  # type: ignore[misc, valid-type]
    """SIGKILL the worker of the first trial that checkpoints before its end (once per process).

    Called as Tune takes the checkpoint of a report: the worker dies while it
    trains on, as a node lost between two reports.
    """

    killed: dict = {}  # noqa: RUF012  (shared on purpose)

    def on_checkpoint(self, iteration, trials, trial, checkpoint, **info):
        """Kill the trial's worker if this is its first checkpoint before the end."""
        result = trial.last_result
        if not self.killed and result.get("final") == 0:
            self.killed.update(trial_id=trial.trial_id, pid=result["pid"],
                               timesteps=result["timesteps"])  # fmt: skip
            os.kill(result["pid"], signal.SIGKILL)


def _states(trial_dir):
    return [json.loads(p.read_text()) for p in sorted(trial_dir.glob("checkpoint_*/" +
                                                                     S.STATE_FILE))]  # fmt: skip


def test_a_killed_worker_is_retried_from_its_checkpoint(sweep_cluster, tmp_path):
    spec = S.SweepSpec.from_mapping(_tiny("fault", timesteps=1024, report_every=512))
    result = S.sweep(spec, out=tmp_path / "out", verbose=0, callbacks=[KillFirstReporter()])
    killed = KillFirstReporter.killed
    assert killed, "no worker was killed"
    assert result.complete and len(result.rows) == 2
    assert all(r["status"] == "finished" and r["timesteps"] == 1024 for r in result.rows)
    (row,) = [r for r in result.rows if r["trial_id"] == killed["trial_id"]]
    # the retry started from the checkpoint of the report before the kill, not from 0
    assert killed["timesteps"] == 512 and row["start_timesteps"] == 512
    (other,) = [r for r in result.rows if r["trial_id"] != killed["trial_id"]]
    assert other["start_timesteps"] == 0
    final = _states(Path(result.experiment_path) / killed["trial_id"])[-1]
    assert final["final"] and final["worker_pid"] != killed["pid"]
    # the report before the kill is kept in the trial's history
    assert [(r["timesteps"], r["start_timesteps"]) for r in final["reports"]] == [(512, 0)]
    assert (result.out / "best" / "model.zip").is_file()


class InterruptAfterFirstTrial(_Callback):  # type: ignore[misc, valid-type]
    """Press Ctrl+C (SIGINT to this process) when the first trial of a sweep ends.

    With one trial at a time the search generator creates the next trial only
    after this one has ended, so the trial list cannot tell whether others remain:
    the sweep of the test has two, and the first to end is interrupted.
    """

    def __init__(self) -> None:
        self.interrupted = False

    def on_trial_complete(self, iteration, trials, trial, **info):
        """Interrupt the sweep once, at the first finished trial."""
        if not self.interrupted:
            self.interrupted = True
            assert threading.current_thread() is threading.main_thread()
            os.kill(os.getpid(), signal.SIGINT)  # Tune's handler stops the sweep


def test_an_interrupted_sweep_resumes_without_retraining_finished_trials(
    sweep_cluster, tmp_path, capsys
):
    path = _write(tmp_path, _tiny("resume", 256, 128, max_concurrent_trials=1))
    out = tmp_path / "out"
    first = S.sweep(path, out=out, verbose=0, callbacks=[InterruptAfterFirstTrial()])
    assert not first.complete
    done = [r for r in first.rows if r["status"] == "finished"]
    # the second trial is listed if the generator had created it before the interrupt
    assert len(done) == 1 and len(first.rows) in (1, 2)
    trial_dir = Path(first.experiment_path) / done[0]["trial_id"]
    before = _states(trial_dir)
    # a new sweep may not overwrite it, nor may another sweep file resume it
    assert S.main([str(path), "--out", str(out), "--quiet"]) == 2
    assert "--resume" in capsys.readouterr().err
    (tmp_path / "changed").mkdir()
    changed = _write(tmp_path / "changed", {**yaml.safe_load(path.read_text()), "seeds": [0, 1, 2]})
    assert S.main([str(changed), "--out", str(out), "--resume", "--quiet"]) == 2
    assert "differs from the one this sweep started with" in capsys.readouterr().err
    assert S.main([str(path), "--out", str(out), "--resume", "--quiet"]) == 0
    with (out / "results.csv").open() as f:
        import csv

        rows = {r["trial_id"]: r for r in csv.DictReader(f)}
    assert len(rows) == 2 and all(r["status"] == "finished" for r in rows.values())
    # the finished trial was not trained again: same checkpoints, same figures
    assert _states(trial_dir) == before
    kept = rows[done[0]["trial_id"]]
    assert float(kept["robust_residual_swing_deg"]) == done[0]["robust_residual_swing_deg"]
    assert (out / "best" / "model.zip").is_file()
