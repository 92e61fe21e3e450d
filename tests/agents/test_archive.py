"""Loading agents without unpickling (agents.archive): a hostile archive runs nothing."""

from __future__ import annotations

import base64
import io
import json
import os
import pickle
import shutil
import zipfile
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401
from agents.archive import NORMALIZATION, NormalizationStats, UnsafeArchiveError, convert_run

MODELS = Path(__file__).resolve().parents[2] / "agents" / "models"
SHIPPED = sorted(p.name for p in MODELS.iterdir() if (p / "config.yml").is_file())


class _Plant:
    """Unpickling this object creates the file ``path`` (what a hostile pickle could do)."""

    def __init__(self, path: Path) -> None:
        self.path = str(path)

    def __reduce__(self):
        return (Path.touch, (Path(self.path),))


def _hostile_data(data: bytes, marker: Path) -> bytes:
    """Return an SB3 ``data`` entry whose policy class unpickles into ``touch marker``."""
    doc = json.loads(data)
    payload = base64.b64encode(pickle.dumps(_Plant(marker))).decode()
    doc["policy_class"] = {":type:": "<class 'type'>", ":serialized:": payload}
    return json.dumps(doc).encode()


def _rewrite(archive: Path, replace: dict[str, bytes]) -> None:
    entries = {}
    with zipfile.ZipFile(archive) as z:
        for name in z.namelist():
            entries[name] = replace.get(name, z.read(name))
    with zipfile.ZipFile(archive, "w") as z:
        for name, content in entries.items():
            z.writestr(name, content)


@pytest.fixture
def hostile_run(tmp_path):
    """Return a copy of the shipped planar agent whose every pickle would create a marker."""
    pytest.importorskip("stable_baselines3")
    run = tmp_path / "hostile"
    shutil.copytree(MODELS / "planar-ppo-residual", run)
    markers = {k: tmp_path / f"ran-{k}" for k in ("data", "pkl")}
    with zipfile.ZipFile(run / "model.zip") as z:
        data = z.read("data")
    _rewrite(run / "model.zip", {"data": _hostile_data(data, markers["data"])})
    (run / "vecnormalize.pkl").write_bytes(pickle.dumps(_Plant(markers["pkl"])))
    return run, markers


def test_the_default_load_of_a_hostile_archive_runs_nothing(hostile_run):
    from agents import train as T

    run, markers = hostile_run
    agent = T.load_agent(run)  # weights from the .pth entries, statistics from the npz
    assert not any(m.exists() for m in markers.values())
    obs, _ = gym.make("crane_envs/PlanarCrane-v0").reset(seed=0)
    action, _ = agent.predict(obs)
    assert np.all(np.isfinite(action))


def test_without_the_numpy_statistics_the_default_load_refuses_the_pickle(hostile_run):
    from agents import train as T

    run, markers = hostile_run
    (run / NORMALIZATION).unlink()
    with pytest.raises(UnsafeArchiveError, match=r"trusted=True.*convert_run"):
        T.load_agent(run)
    assert not any(m.exists() for m in markers.values())


def test_the_hostile_archive_is_live_the_trusted_load_runs_its_code(hostile_run):
    # the test above could not fail if the plant did nothing: trusted=True unpickles the
    # archive's data entry (SB3's own load), which creates the marker
    from agents import train as T

    run, markers = hostile_run
    with pytest.raises(Exception):  # noqa: B017  (the planted class is not a policy class)
        T.load_agent(run, trusted=True)
    assert markers["data"].exists()


def test_a_pth_entry_that_pickles_code_is_refused(tmp_path):
    pytest.importorskip("stable_baselines3")
    import torch

    from agents import train as T

    run = tmp_path / "pth"
    shutil.copytree(MODELS / "planar-ppo-residual", run)
    marker = tmp_path / "ran-pth"
    buf = io.BytesIO()
    torch.save({"policy": _Plant(marker)}, buf)
    _rewrite(run / "model.zip", {"policy.pth": buf.getvalue()})
    with pytest.raises(pickle.UnpicklingError):  # torch.load(..., weights_only=True)
        T.load_agent(run)
    assert not marker.exists()


@pytest.mark.parametrize("name", SHIPPED)
def test_the_shipped_agents_load_safely_and_act_as_sb3s_own_load(name):
    """Same actions as SB3's Model.load of the same archive, on a real episode's observations."""
    pytest.importorskip("stable_baselines3")
    import yaml

    from agents import train as T

    run = MODELS / name
    assert not (run / "vecnormalize.pkl").exists()
    config = yaml.safe_load((run / "config.yml").read_text())
    safe = T.load_agent(run)
    reference = T._algorithms()[config["algo"]].load(str(run / "model.zip"), device="cpu")
    env = gym.make(config["env_id"], **T.env_kwargs_from_config(config.get("env_kwargs") or {}))
    obs, _ = env.reset(seed=3)
    stats = NormalizationStats.load(run / NORMALIZATION) if config.get("normalize") else None
    for _ in range(20):
        action, _ = safe.predict(obs)
        if safe.command is None:  # plain agents: the model on the normalized observation
            x = obs if stats is None else stats.normalize_obs(obs)
            expected, _ = reference.predict(x, deterministic=True)
            np.testing.assert_array_equal(action, expected)
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
    for key, tensor in reference.policy.state_dict().items():
        np.testing.assert_array_equal(safe.model.policy.state_dict()[key].numpy(), tensor.numpy())


def test_the_statistics_normalize_as_sb3s_vecnormalize(tmp_path):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    venv = VecNormalize(DummyVecEnv([lambda: gym.make("crane_envs/PlanarCrane-v0")]), clip_obs=3.0)
    venv.reset()
    for _ in range(50):
        venv.step(np.array([venv.action_space.sample()]))
    stats = NormalizationStats.from_vecnormalize(venv)
    loaded = NormalizationStats.load(stats.save(tmp_path / NORMALIZATION))
    rng = np.random.default_rng(0)
    for obs in rng.normal(0.0, 5.0, (20, *venv.observation_space.shape)):
        np.testing.assert_array_equal(loaded.normalize_obs(obs), venv.normalize_obs(obs))
    fresh = VecNormalize(DummyVecEnv([lambda: gym.make("crane_envs/PlanarCrane-v0")]))
    restored = loaded.apply_to(fresh)
    np.testing.assert_array_equal(restored.obs_rms.mean, venv.obs_rms.mean)
    assert restored.clip_obs == 3.0 and restored.ret_rms.count == venv.ret_rms.count


def test_a_file_that_is_not_a_statistics_archive_is_refused(tmp_path):
    path = tmp_path / "x.npz"
    np.savez(path, obs_mean=np.zeros(2))
    with pytest.raises(ValueError, match="not a normalization archive"):
        NormalizationStats.load(path)
    np.save(tmp_path / "obj.npy", np.array([{"a": 1}], dtype=object), allow_pickle=True)
    shutil.move(tmp_path / "obj.npy", tmp_path / "obj.npz")
    with pytest.raises(ValueError):  # not a zip archive, and object arrays are never unpickled
        NormalizationStats.load(tmp_path / "obj.npz")


def test_convert_run_writes_the_numpy_statistics_of_a_trusted_pickle(tmp_path):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    venv = VecNormalize(DummyVecEnv([lambda: gym.make("crane_envs/PlanarCrane-v0")]))
    venv.reset()
    venv.step(np.array([venv.action_space.sample()]))
    venv.save(str(tmp_path / "vecnormalize.pkl"))
    written = convert_run(tmp_path)
    assert written == tmp_path / NORMALIZATION
    np.testing.assert_array_equal(NormalizationStats.load(written).obs_var, venv.obs_rms.var)
    assert convert_run(tmp_path / "missing") is None
    assert os.path.exists(tmp_path / "vecnormalize.pkl")  # left in place


def test_a_normalized_run_without_its_statistics_is_refused(tmp_path):
    pytest.importorskip("stable_baselines3")
    from agents import train as T

    run = tmp_path / "bare"
    shutil.copytree(MODELS / "planar-ppo-residual", run)
    (run / NORMALIZATION).unlink()
    with pytest.raises(FileNotFoundError, match="normalize: true"):
        T.load_agent(run)
    with pytest.raises(FileNotFoundError, match=r"has no config\.yml"):
        T.load_agent(tmp_path)
