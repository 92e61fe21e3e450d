"""Shaped-command policies in the crane envs: residual swing against theory and each other."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401
from baselines import policies as P
from baselines import shapers as S
from tests._episodes import run

PLANAR = "crane_envs/PlanarCrane-v0"
TOWER = "crane_envs/TowerCrane-v0"


def residuals(env_kwargs, names, plant=None, options=None, **policy_kwargs):
    """Residual swing of each named policy, designed on the nominal env, run on ``plant``."""
    nominal = gym.make(PLANAR, **env_kwargs)
    actual = gym.make(PLANAR, **{**env_kwargs, **(plant or {})})
    out = {}
    for name in names:
        policy = P.make_policy(name, nominal, **policy_kwargs.get(name, {}))
        out[name] = run(actual, policy, options=options or {"distance": 1.5})
    return out


def test_classic_shapers_cancel_the_swing_of_an_ideal_drive_move():
    res = residuals({"ideal_drive": True}, ["unshaped", "zv", "zvd", "ei"], ei={"vtol": 0.005})
    base = res["unshaped"]["residual_swing"]
    assert base > math.radians(10)
    for name in ("zv", "zvd", "ei"):
        ratio = res[name]["residual_swing"] / base
        print(f"{name}: {100 * ratio:.3f} % of the unshaped residual swing")
        assert ratio < 0.01, name
        assert res[name]["final_position_error"] < 1e-6  # shaping keeps the move's length


def test_ei_leaves_its_tolerance_at_the_design_frequency():
    """EI is designed to leave vtol of the vibration at the design frequency, no less."""
    res = residuals({"ideal_drive": True, "max_speed": 0.1}, ["unshaped", "ei"])
    ratio = res["ei"]["residual_swing"] / res["unshaped"]["residual_swing"]
    assert ratio == pytest.approx(0.05, rel=0.05)


@pytest.mark.parametrize("error", [-0.2, 0.2])
def test_robust_shapers_beat_zv_under_frequency_error_as_their_sensitivity_curves_say(error):
    """Plant cable length set so the frequency is (1 + error) times the design one."""
    names = ["unshaped", "zv", "zvd", "ei"]
    plant = {"cable_length": 1.0 / (1.0 + error) ** 2}
    # small moves (3.5 deg unshaped swing) keep the swing linear
    env_kwargs = {"ideal_drive": True, "max_speed": 0.1}
    res = residuals(env_kwargs, names, plant=plant, options={"distance": 0.3})
    w0 = math.sqrt(9.81)
    w = w0 * (1.0 + error)
    analytic = {n: float(S.residual_vibration(S.get_shaper(n)(w0), w)) for n in ("zv", "zvd", "ei")}
    for name in ("zvd", "ei"):
        assert res[name]["residual_swing"] < res["zv"]["residual_swing"]
        measured = res[name]["residual_swing"] / res["zv"]["residual_swing"]
        expected = analytic[name] / analytic["zv"]
        print(f"{error:+.0%} {name}/zv: measured {measured:.4f}, analytic {expected:.4f}")
        assert measured == pytest.approx(expected, rel=0.2)
    # and each shaper leaves the fraction of unshaped its curve predicts
    for name in ("zv", "zvd"):
        fraction = res[name]["residual_swing"] / res["unshaped"]["residual_swing"]
        assert fraction == pytest.approx(analytic[name], rel=0.2)


def test_multi_mode_shaping_cancels_both_double_pendulum_modes():
    res = residuals({"ideal_drive": True, "double_pendulum": True}, ["unshaped", "zv", "zvd"])
    for name in ("zv", "zvd"):
        for mode in ("low", "high"):
            key = f"residual_swing_{mode}"
            ratio = res[name][key] / res["unshaped"][key]
            print(f"double pendulum {name}, {mode} mode: {100 * ratio:.3f} % of unshaped")
            assert ratio < 0.02


def test_policies_run_on_the_hoisting_crane():
    env = gym.make(PLANAR, hoist=True, actuated=("trolley", "hoist"))
    for name in ("unshaped", "zv", "zvd"):
        m = run(env, P.make_policy(name, env), options={"distance": 1.0, "hoist_distance": 0.4})
        assert m["move_completed"] and m["final_position_error"] < 1e-3


def tower_residuals(policy_builder, actuated, seeds, **env_kwargs):
    nominal = gym.make(TOWER, actuated=actuated, ideal_drive=True, **env_kwargs)
    policy = policy_builder(nominal)
    return [run(nominal, policy, seed=s) for s in seeds]


def test_mi_zv_slewing_cancels_the_swing_of_perpendicular_base_travel():
    seeds = range(6)
    alone = tower_residuals(P.unshaped_policy, ("slew",), seeds)
    mizv = tower_residuals(
        lambda e: P.mi_zv_policy(e, ("base_x", "base_y"), "slew"), ("slew",), seeds
    )
    total_alone = np.mean([m["residual_swing"] for m in alone])
    total_mizv = np.mean([m["residual_swing"] for m in mizv])
    tangential_alone = np.mean([m["residual_swing_tangential"] for m in alone])
    tangential_mizv = np.mean([m["residual_swing_tangential"] for m in mizv])
    radial_alone = np.mean([m["residual_swing_radial"] for m in alone])
    radial_mizv = np.mean([m["residual_swing_radial"] for m in mizv])
    print(
        f"base alone: tangential {math.degrees(tangential_alone):.3f} deg, radial "
        f"{math.degrees(radial_alone):.4f} deg; MI-ZV: tangential "
        f"{math.degrees(tangential_mizv):.4f} deg, radial {math.degrees(radial_mizv):.4f} deg"
    )
    assert radial_alone < 0.01 * tangential_alone  # perpendicular travel: tangential only
    assert 1 - total_mizv / total_alone >= 0.90
    assert 1 - tangential_mizv / tangential_alone >= 0.95
    assert radial_mizv > 10 * radial_alone  # centripetal effects of slewing, reported
    for m in mizv:
        assert m["final_position_error"] < 1e-6  # the jib returns: the slew sums to zero


def test_mi_zvd_is_more_robust_than_mi_zv_to_a_frequency_error():
    seeds = range(4)
    plant = {"cable_length": 1.245 / 0.8**2}  # -20 % frequency error
    out = {}
    for name, builder, act in (
        ("mi_zv", lambda e: P.mi_zv_policy(e, ("base_y",), "slew"), ("slew",)),
        ("mi_zvd", lambda e: P.mi_zvd_policy(e, ("base_y",), "slew"), ("base_y", "slew")),
    ):
        nominal = gym.make(TOWER, actuated=act, ideal_drive=True)
        actual = gym.make(TOWER, actuated=act, ideal_drive=True, **plant)
        policy = builder(nominal)
        out[name] = np.mean(
            [run(actual, policy, seed=s)["residual_swing_tangential"] for s in seeds]
        )
    assert out["mi_zvd"] < 0.5 * out["mi_zv"]


def test_shapers_are_designed_from_the_nominal_model_only():
    nominal = gym.make(PLANAR, ideal_drive=True)
    policy = P.make_policy("zv", nominal)
    shaper = policy.shapers["trolley"]["trolley"]
    assert shaper.times[-1] == pytest.approx(math.pi / math.sqrt(9.81), rel=1e-12)


def test_batched_predict_matches_single_env_predict():
    env = gym.make(PLANAR)
    single, batched = P.make_policy("zvd", env), P.make_policy("zvd", env)
    obs, _ = env.reset(seed=3)
    for _ in range(150):
        a, _ = single.predict(obs)
        b, _ = batched.predict(np.stack([obs, obs]), episode_start=None)
        np.testing.assert_array_equal(b[0], a)
        np.testing.assert_array_equal(b[1], a)
        obs, *_ = env.step(a)


def test_sb3_evaluate_policy_scores_a_shaper_like_an_agent():
    evaluation = pytest.importorskip("stable_baselines3.common.evaluation")
    from stable_baselines3.common.monitor import Monitor

    env = Monitor(gym.make(PLANAR, ideal_drive=True))
    for name in ("unshaped", "zv"):
        mean, _ = evaluation.evaluate_policy(P.make_policy(name, env), env, n_eval_episodes=2)
        assert math.isfinite(mean)
    zv_mean, _ = evaluation.evaluate_policy(P.make_policy("zv", env), env, n_eval_episodes=2)
    raw_mean, _ = evaluation.evaluate_policy(P.make_policy("unshaped", env), env, 2)
    assert zv_mean > raw_mean  # less swing, higher reward


def test_policies_must_see_episodes_from_the_start_in_order():
    env = gym.make(PLANAR)
    policy = P.make_policy("zv", env)
    obs, _ = env.reset(seed=0)
    obs2, *_ = env.step(policy.predict(obs)[0])
    obs3, *_ = env.step(policy.predict(obs2)[0])
    with pytest.raises(ValueError, match="step"):
        policy.predict(obs2)  # a step out of order
    fresh = P.make_policy("zv", env)
    with pytest.raises(ValueError, match="start"):
        fresh.predict(obs3)


@pytest.mark.parametrize(
    "build, match",
    [
        (lambda e: P.make_policy("zw", e), "unknown policy"),
        (lambda e: P.mi_zv_policy(e, "base_y", "trolley"), "no mode"),
        (lambda e: P.mi_zvd_policy(e, "base_y", "slew"), "actuated"),
        (lambda e: P.shaper_policy(e, "zv", inputs=["jib"]), "unknown inputs"),
    ],
)
def test_bad_policy_requests_are_clear_errors(build, match):
    env = gym.make(TOWER)
    with pytest.raises(ValueError, match=match):
        build(env)


def test_shaping_the_drive_motion_keeps_shapers_working_with_a_rate_limited_drive():
    """A rate-limited drive ramps each velocity step for a time that grows with the step.

    Shaping the raw command (unequal steps) then shifts the impulses' phases;
    shaping the drive's own motion does not (the reference below is the
    unshaped move on the same drive).
    """
    env = gym.make(PLANAR)  # 0.5 m/s, 1 m/s^2
    base = run(env, P.unshaped_policy(env), options={"distance": 1.5})["residual_swing"]
    for name, kwargs in (("zv", {}), ("zvd", {}), ("ei", {"vtol": 0.005}), ("um_zv", {})):
        motion = run(env, P.make_policy(name, env, **kwargs), options={"distance": 1.5})
        command = run(
            env, P.make_policy(name, env, shape="command", **kwargs), options={"distance": 1.5}
        )
        print(
            f"{name}: motion {100 * motion['residual_swing'] / base:.3f} %, command "
            f"{100 * command['residual_swing'] / base:.3f} % of unshaped"
        )
        assert motion["residual_swing"] < 0.01 * base
        assert motion["final_position_error"] < 1e-4
        if name != "zv":  # equal steps ramp alike: ZV alone survives command shaping
            assert command["residual_swing"] > 5 * motion["residual_swing"]


def test_mi_zv_with_rate_limited_drives_shapes_the_base_motion():
    seeds = range(4)
    env = gym.make(TOWER)  # realistic drives: base 0.5 m/s^2, slew 1 rad/s^2
    alone = np.mean([run(env, P.unshaped_policy(env), seed=s)["residual_swing"] for s in seeds])
    out = {}
    for shape in ("motion", "command"):
        policy = P.mi_zv_policy(env, ("base_x", "base_y"), "slew", shape=shape)
        out[shape] = np.mean([run(env, policy, seed=s)["residual_swing"] for s in seeds])
    assert 1 - out["motion"] / alone >= 0.90
    assert out["command"] > 2 * out["motion"]


def test_unknown_shape_is_a_clear_error():
    with pytest.raises(ValueError, match="shape"):
        P.make_policy("zv", gym.make(PLANAR), shape="smooth")


def _harness(env_kwargs):
    from baselines import evaluation as ev

    specs = [
        ev.PolicySpec(name, lambda env, name=name: P.make_policy(name, env), env_id=PLANAR)
        for name in ("unshaped", "zv", "zvd")
    ]
    scenarios = ev.nominal_scenarios(PLANAR, 2, env_kwargs=env_kwargs)
    return ev.evaluate(specs, scenarios, progress=False)


def test_the_harness_reports_both_double_pendulum_modes():
    result = _harness({"ideal_drive": True, "double_pendulum": True})
    for mode in ("low", "high"):
        key = f"residual_swing_{mode}"
        base = np.mean(result.select(policy="unshaped").values(key))
        for name in ("zv", "zvd"):
            assert np.mean(result.select(policy=name).values(key)) < 0.02 * base, (name, key)


def test_the_harness_runs_on_the_hoisting_crane():
    """The hoist follows its raw reference: shapers designed at the start length mismatch."""
    result = _harness({"ideal_drive": True, "hoist": True, "hoist_distance": (0.2, 0.4)})
    base = np.mean(result.select(policy="unshaped").values("residual_swing"))
    for name in ("zv", "zvd"):
        ratio = np.mean(result.select(policy=name).values("residual_swing")) / base
        print(f"hoisting 0.2-0.4 m during the move: {name} leaves {100 * ratio:.1f} % of unshaped")
        assert ratio < 0.5
    assert np.all(result.select(policy="zv").values("final_position_error") < 1e-3)


@pytest.mark.parametrize("ideal", [False, True])
def test_robust_slew_scales_a_short_move_to_the_slew_drive_and_the_jib_returns(ideal):
    env = gym.make(TOWER, actuated=("slew",), ideal_drive=ideal)
    policy = P.robust_slew_policy(env)
    u = env.unwrapped
    names = list(u.observation_names)
    top = u.max_speeds["slew"]
    dv = math.inf if ideal else u.drive_specs["slew"].max_acceleration * u.control_dt
    for seed, short in ((3, True), (0, False)):  # a 0.59 m and a 1.14 m base move
        obs, _ = env.reset(seed=seed)
        (scale,) = policy.move_scales(obs)
        assert (scale < 1.0) == short
        commands = []
        while True:
            action, _ = policy.predict(obs)
            commands.append(float(action[0]) * top)
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                break
        c = np.array(commands)
        assert np.max(np.abs(c)) <= top * (1.0 + 1e-6)  # never at the clip
        assert np.max(np.abs(np.diff(c, prepend=0.0))) <= dv * (1.0 + 1e-6) + 1e-9
        assert abs(obs[names.index("slew.error")]) < 1e-9  # the jib is back at its angle
        assert info["episode_metrics"]["move_completed"]
    # where the command stays within the drive, the scaled policy is the unscaled one
    plain = P.ShapedCommandPolicy(
        env, {"slew": {"base_y": policy.shapers.shaper}}, "plain", shape="motion"
    )
    obs, _ = env.reset(seed=0)
    for _ in range(400):
        a, _ = policy.predict(obs)
        b, _ = plain.predict(obs)
        np.testing.assert_array_equal(a, b)
        obs, *_ = env.step(a)


def test_make_policy_names_the_arguments_a_policy_needs():
    env = gym.make(TOWER, actuated=("slew",))
    with pytest.raises(ValueError, match=r"needs primary, secondary: make_policy\('mi_zv', env"):
        P.make_policy("mi_zv", env)
    policy = P.make_policy("mi_zv", env, primary=("base_x", "base_y"), secondary="slew")
    assert policy.actuated == ("slew",)
