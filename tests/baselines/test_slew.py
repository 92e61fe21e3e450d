"""Robust slew compensation (baselines.slew): the design's constraints, and its swing on pymunk.

The design model is the jib's kinematics driving a linear pendulum; the
reference here is the nonlinear pymunk tower crane (crane_envs), run through
the same shaped-command policy as every baseline.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401  (registers the envs)
from baselines import evaluation as ev
from baselines.policies import mi_zv_policy, robust_slew_policy
from baselines.slew import slew_compensation
from tests._episodes import run

TOWER = "crane_envs/TowerCrane-v0"
W0 = math.sqrt(9.81 / 1.245)  # the default tower crane's swing frequency (rad/s)
DEFAULT = (W0, 0.8, 0.2, 0.5, 0.5, 1.0)


@pytest.fixture(scope="module")
def design():
    return slew_compensation(*DEFAULT)


def test_the_slew_stops_and_comes_back_to_its_angle(design):
    a, t = design.shaper.amplitudes, design.shaper.times
    assert abs(a.sum()) < 1e-12 * np.abs(a).sum()
    assert abs((a * t).sum()) < 1e-12 * np.abs(a * t).sum()
    # a 1.6 m move (8 s at 0.2 m/s, 0.5 m/s^2 ramps) sampled finely: the jib's angle returns to 0
    dt = 0.001
    tt = np.arange(0.0, 14.0, dt)
    vb = np.clip(tt * 0.5, 0, 0.2) - np.clip((tt - 8.0) * 0.5, 0, 0.2)
    rate = sum(ai * np.interp(tt - ti, tt, vb, left=0.0) for ai, ti in zip(a, t, strict=True))
    psi = np.cumsum(rate) * dt
    assert abs(psi[-1]) < 1e-9
    assert np.abs(psi).max() > 0.01  # it does slew


def test_the_slew_stays_within_its_drive_limits(design):
    assert design.peak_rate <= 0.9 * 0.5 + 1e-3
    assert design.peak_acceleration <= 0.9 * 1.0 + 0.02


def _episode(policy_builder, seed, frequency_error=0.0):
    nominal = gym.make(TOWER, actuated=("slew",))
    policy = policy_builder(nominal)
    length = 1.245 / (1.0 + frequency_error) ** 2
    env = gym.make(TOWER, actuated=("slew",), cable_length=length)
    return run(env, policy, seed)


@pytest.fixture(scope="module")
def sweep():
    """Residual swing (deg) of each policy over seeds 0..2 x frequency errors -20..+20 %."""
    builders = {
        "robust_slew": robust_slew_policy,
        "mi_zv": lambda env: mi_zv_policy(env, primary=("base_x", "base_y"), secondary="slew"),
    }
    out = {}
    for name, build in builders.items():
        metrics = [
            _episode(build, seed, error)
            for seed in (0, 1, 2)
            for error in (-0.2, -0.1, 0.0, 0.1, 0.2)
        ]
        assert all(m["move_completed"] and m["final_position_error"] < 1e-6 for m in metrics)
        out[name] = np.degrees([m["residual_swing"] for m in metrics])
    return out


def test_on_the_pymunk_crane_it_leaves_a_fraction_of_mi_zvs_swing_across_the_band(sweep):
    assert sweep["robust_slew"].max() < 0.4
    assert sweep["robust_slew"].mean() < 0.4 * sweep["mi_zv"].mean()


def test_on_the_pymunk_crane_it_leaves_no_more_swing_than_mi_zvd_shaping_the_base_too(sweep):
    scenarios = ev.nominal_scenarios(TOWER, 3) + ev.frequency_scenarios(
        TOWER, 3, errors=(-0.2, -0.1, 0.1, 0.2)
    )
    result = ev.evaluate([ev.tower_policy_specs()["mi_zvd"]], scenarios, progress=False)
    assert len(result.rows) == 15
    assert sweep["robust_slew"].mean() <= math.degrees(result.values("residual_swing").mean())


def test_the_predicted_swing_matches_the_pymunk_crane_at_the_design_point(design):
    # a move longer than the sequence: start and stop separate; at most their sum
    predicted = math.degrees(design.start_swing[4] + design.stop_swing[4])
    measured = [
        math.degrees(_episode(robust_slew_policy, seed)["residual_swing"]) for seed in (0, 1)
    ]
    assert design.frequencies[4] == pytest.approx(W0)
    assert max(measured) < predicted + 0.05


def test_the_comparison_lists_it_for_the_tower_crane():
    assert "robust_slew" in ev.DEFAULT_POLICIES[ev.TOWER_ID]
    assert ev.tower_policy_specs()["robust_slew"].env_kwargs == (("actuated", ("slew",)),)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"band": 0.95}, "band"),
        ({"band": 0.0}, "band"),
        ({"periods": 0.0}, "periods"),
        ({"grid_steps": 0}, "grid_steps"),
        ({"n_frequencies": 1}, "n_frequencies"),
        ({"limit_fraction": 1.5}, "limit_fraction"),
        ({"regularization": -1.0}, "regularization"),
        ({"lag": -0.01}, "lag"),
        ({"control_dt": math.nan}, "control_dt"),
    ],
)
def test_bad_design_arguments_name_themselves(kwargs, name):
    with pytest.raises(ValueError, match=name):
        slew_compensation(*DEFAULT, **kwargs)


@pytest.mark.parametrize("index", range(6))
def test_bad_physical_arguments_name_themselves(index):
    names = ("frequency", "trolley_radius", "base_speed", "base_acceleration")
    names += ("slew_max_speed", "slew_max_acceleration")
    args = list(DEFAULT)
    args[index] = -1.0
    with pytest.raises(ValueError, match=names[index]):
        slew_compensation(*args)


def test_the_policy_refuses_a_base_move_along_the_jib_and_an_undriven_slew():
    env = gym.make(TOWER, actuated=("slew",), base_direction=0.0)
    with pytest.raises(ValueError, match="base_direction"):
        robust_slew_policy(env)
    env = gym.make(TOWER, actuated=("base_x", "base_y"))
    with pytest.raises(ValueError, match="slew"):
        robust_slew_policy(env)
