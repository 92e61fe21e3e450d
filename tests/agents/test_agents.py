"""agents.train: a short real training run, reload, resume; domain randomization."""

from __future__ import annotations

import math
import pickle

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401
from crane_envs.wrappers import DomainRandomization

PLANAR = "crane_envs/PlanarCrane-v0"
SMALL = {"n_envs": 4, "n_steps": 128, "batch_size": 128, "n_epochs": 2}


def test_a_short_training_run_saves_reloads_and_evaluates(tmp_path):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    from agents import train as T

    out = tmp_path / "run"
    code = T.main(
        ["--algo", "ppo", "--env", PLANAR, "--seed", "1", "--timesteps", "2048", "--out",
         str(out), "--hyperparams", "n_envs=4", "n_steps=128", "batch_size=128", "n_epochs=2",
         "--eval-freq", "1024", "--eval-episodes", "1", "--checkpoint-freq", "1024",
         "--no-progress", "--env-kwargs", "ideal_drive=true"]
    )  # fmt: skip
    assert code == 0
    for name in ("model.zip", "config.yml", "command.txt", "eval.json"):
        assert (out / name).is_file(), name
    assert "--algo ppo" in (out / "command.txt").read_text()
    import yaml

    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["n_steps"] == 128 and config["env_kwargs"] == {"ideal_drive": True}
    assert config["randomize"] == {"frequency_error": [-0.2, 0.2]}
    model = PPO.load(str(out / "model.zip"))
    assert model.num_timesteps == 2048
    env = gym.make(PLANAR, ideal_drive=True)
    result = T.evaluate_model(T.load_agent(out), env, 1, seed=0)
    assert math.isfinite(result["residual_swing_deg"])
    assert sorted(p.name for p in (out / "checkpoints").iterdir()) == [
        "model_1024_steps.zip",
        "model_2048_steps.zip",
        "model_vecnormalize_1024_steps.pkl",  # PPO's config normalizes observations
        "model_vecnormalize_2048_steps.pkl",
    ]


def test_resume_continues_the_step_count(tmp_path):
    pytest.importorskip("stable_baselines3")
    from agents import train as T

    quiet = {"eval_freq": 10**6, "eval_episodes": 1, "progress": False}
    first = T.train(
        "ppo", PLANAR, 0, timesteps=1024, hyperparams=SMALL, out=tmp_path / "a",
        checkpoint_freq=512, **quiet,
    )  # fmt: skip
    assert first.timesteps == 1024
    ckpt = tmp_path / "a" / "checkpoints" / "model_512_steps.zip"
    resumed = T.train(
        "ppo", PLANAR, 0, timesteps=2048, hyperparams=SMALL, out=tmp_path / "b", resume=ckpt,
        **quiet,
    )  # fmt: skip
    assert resumed.timesteps == 2048


def test_bad_training_options_exit_with_a_message(capsys):
    pytest.importorskip("stable_baselines3")
    from agents import train as T

    assert T.main(["--algo", "ppo", "--env", "crane_envs/Nope-v0"]) == 2
    assert "unknown env" in capsys.readouterr().err
    assert T.main(["--algo", "ppo", "--env", PLANAR, "--env-kwargs", "ideal_drive"]) == 2
    assert "key=value" in capsys.readouterr().err


def test_domain_randomization_draws_the_plant_it_reports():
    env = DomainRandomization(PLANAR, {"frequency_error": (-0.2, 0.2), "payload_mass": (0.5, 2)})
    seen = []
    for seed in range(6):
        _, info = env.reset(seed=seed)
        plant = info["plant"]
        e = plant["frequency_error"]
        assert -0.2 <= e <= 0.2 and 0.5 <= plant["payload_mass"] <= 2
        omega = env.modal_model().frequencies[0]
        assert omega == pytest.approx((1 + e) * math.sqrt(9.81 / 1.0), rel=1e-9)
        assert env.unwrapped.env.config.payload_mass == plant["payload_mass"]
        seen.append(e)
    assert len(set(seen)) == 6
    # same seed, same plant and the same move
    a, info_a = env.reset(seed=3)
    b, info_b = env.reset(seed=3)
    assert info_a["plant"] == info_b["plant"] and a.tobytes() == b.tobytes()
    obs, *_ = env.step(env.action_space.sample())
    assert np.all(np.isfinite(obs))
    assert env.observation_names[0] == "trolley.error"


@pytest.mark.parametrize(
    "ranges, match",
    [
        ({"mass": (1, 2)}, "unknown parameters"),
        ({"frequency_error": (0.2, -0.2)}, "low <= high"),
        ({"frequency_error": (-1.5, 0.0)}, "above -1"),
        ({"frequency_error": (0, 0.1), "cable_length": (1, 2)}, "not both"),
    ],
)
def test_domain_randomization_rejects_bad_ranges(ranges, match):
    with pytest.raises(ValueError, match=match):
        DomainRandomization(PLANAR, ranges)


def test_normalized_observations_are_saved_and_applied_when_loading(tmp_path):
    pytest.importorskip("stable_baselines3")
    from stable_baselines3.common.vec_env import VecNormalize

    from agents import train as T

    hyper = {**SMALL, "normalize": True, "residual": None}  # the plain (non-residual) agent
    quiet = {"eval_freq": 10**6, "eval_episodes": 1, "progress": False}
    result = T.train("ppo", PLANAR, 0, timesteps=1024, hyperparams=hyper, out=tmp_path / "n",
                     checkpoint_freq=512, **quiet)  # fmt: skip
    run = tmp_path / "n"
    assert (run / "normalization.npz").is_file() and not (run / "vecnormalize.pkl").exists()
    assert (run / "checkpoints" / "model_vecnormalize_512_steps.pkl").is_file()
    agent = T.load_agent(run)
    env = gym.make(PLANAR)
    obs, _ = env.reset(seed=0)
    action, _ = agent.predict(obs)
    # the agent's action is the model's on the observation normalized as SB3's VecNormalize
    # does it: SB3's own (pickling) load of the model, with the statistics SB3 pickled at
    # the last step (the checkpoint callback's; no step follows it)
    from stable_baselines3 import PPO

    with (run / "checkpoints" / "model_vecnormalize_1024_steps.pkl").open("rb") as f:
        stats = pickle.load(f)  # written by the run above
    assert isinstance(stats, VecNormalize)
    reference = PPO.load(str(run / "model.zip"), device="cpu")
    expected, _ = reference.predict(stats.normalize_obs(obs), deterministic=True)
    np.testing.assert_array_equal(action, expected)
    assert not np.allclose(stats.normalize_obs(obs), obs)
    assert math.isfinite(result.evaluation["residual_swing_deg"])
    resumed = T.train(
        "ppo", PLANAR, 0, timesteps=2048, hyperparams=hyper, out=tmp_path / "r",
        resume=run / "checkpoints" / "model_512_steps.zip", **quiet,
    )  # fmt: skip
    assert resumed.timesteps == 2048


def test_learned_agents_join_the_comparison_labelled_by_loop(tmp_path, capsys):
    pytest.importorskip("stable_baselines3")
    from agents import train as T
    from baselines import cli

    quiet = {"eval_freq": 10**6, "eval_episodes": 1, "progress": False}
    residual = T.train("ppo", PLANAR, 0, timesteps=512, hyperparams=SMALL, out=tmp_path / "res",
                       **quiet)  # fmt: skip
    assert residual.config["residual"]["base"] == "zvd"
    design = T.train("ppo", "crane_envs/ShaperDesign-v0", 0, timesteps=512,
                     hyperparams={"n_steps": 64, "batch_size": 64, "n_epochs": 1},
                     out=tmp_path / "design", **quiet)  # fmt: skip
    code = cli.compare_main(
        ["--env", "planar", "--seeds", "1", "--scenarios", "nominal", "--drive", "realistic",
         "--policies", "zvd", "--agents", str(residual.run_dir), "--agents",
         str(design.run_dir), "--no-plots", "--no-progress", "--out", str(tmp_path / "cmp")]
    )  # fmt: skip
    assert code == 0
    summary = (tmp_path / "cmp" / "summary.md").read_text()
    assert "`res`: [closed loop, learned] PPO agent driving trolley" in summary
    assert "`design`: [open loop, learned]" in summary
    rows = [r for r in (tmp_path / "cmp" / "results.csv").read_text().splitlines()[1:]]
    assert len(rows) == 3 and all("realistic" in r for r in rows)


def test_a_shaper_design_agent_is_a_shaper_generator(tmp_path):
    pytest.importorskip("stable_baselines3")
    from agents import train as T
    from agents.shaper_design import analysis_markdown, analysis_rows, design_shaper
    from baselines.shapers import residual_vibration

    quiet = {"eval_freq": 10**6, "eval_episodes": 2, "progress": False}
    run = T.train("ppo", "crane_envs/ShaperDesign-v0", 0, timesteps=256,
                  hyperparams={"n_steps": 32, "batch_size": 64, "n_epochs": 1},
                  out=tmp_path / "d", **quiet)  # fmt: skip
    agent = T.load_agent(run.run_dir)
    shaper = design_shaper(agent, 3.1321)
    assert sum(shaper.amplitudes) == pytest.approx(1.0)
    assert shaper.times[0] == 0.0 and shaper.duration <= 5.0
    # the env scored exactly this shaper: its worst vibration over the band
    env = gym.make("crane_envs/ShaperDesign-v0", **run.config["env_kwargs"]).unwrapped
    obs, _ = env.reset(options={"frequency": 3.1321})
    _, _, _, _, info = env.step(agent.predict(obs)[0])
    band = np.linspace(0.8 * 3.1321, 1.2 * 3.1321, 41)
    assert info["worst_vibration"] == pytest.approx(
        float(np.max(residual_vibration(shaper, band))), rel=1e-9
    )
    rows = analysis_rows(shaper, 3.1321)
    assert [r["shaper"].split()[0] for r in rows] == ["learned", "zvd", "ei", "si"]
    zvd = rows[1]
    assert zvd["insensitivity"] == pytest.approx(0.2871, abs=1e-3)
    assert zvd["duration_periods"] == pytest.approx(1.0)
    assert "| zvd | 3 |" in analysis_markdown(rows, 3.1321)


def test_retraining_with_the_same_command_and_seed_is_exact(tmp_path):
    # what makes a shipped agent reproducible from its command.txt: same seed,
    # same config -> the same network, bit for bit (CPU, one torch thread)
    pytest.importorskip("stable_baselines3")
    from agents import train as T

    quiet = {"eval_freq": 10**6, "eval_episodes": 1, "progress": False}
    runs = [
        T.train("ppo", PLANAR, 3, timesteps=512, hyperparams=SMALL, out=tmp_path / name, **quiet)
        for name in ("a", "b")
    ]
    params = [T.load_agent(r.run_dir).model.policy.state_dict() for r in runs]
    assert params[0].keys() == params[1].keys()
    for key in params[0]:
        assert params[0][key].equal(params[1][key]), key
    assert runs[0].evaluation == {
        **runs[1].evaluation,
        "train_seconds": runs[0].evaluation["train_seconds"],
    }
    other = T.train("ppo", PLANAR, 4, timesteps=512, hyperparams=SMALL, out=tmp_path / "c", **quiet)
    changed = T.load_agent(other.run_dir).model.policy.state_dict()
    assert any(not changed[k].equal(params[0][k]) for k in changed)


def test_the_training_command_documents_every_option_and_its_default(capsys):
    from agents.train import main

    with pytest.raises(SystemExit) as done:
        main(["--help"])
    assert done.value.code == 0
    out = " ".join(capsys.readouterr().out.split())
    for text in (
        "agents/hyperparams/<algo>.yml",
        "seed of the agent and the envs (default 0)",
        "(default: the config's n_timesteps)",
        "episodes per evaluation (default 3)",
        "run folder (default runs/<algo>-<env>-s<seed>)",
    ):
        assert text in out
