"""Wind, wide-error, sensor and campaign scenario sets, checked against hand arithmetic."""

from __future__ import annotations

import math

import numpy as np
import pytest

from baselines import evaluation as ev
from baselines.evaluation.rollout import plant_env
from crane_envs.sensors import SensorNoise

G = 9.81
PLANAR, TOWER = ev.PLANAR_ID, ev.TOWER_ID
ENVS = (PLANAR, TOWER)
L0 = {PLANAR: 1.0, TOWER: 1.245}  # the env cards' default cables (m)
HOIST_MAX = {PLANAR: 3.0, TOWER: 2.5}  # the env cards' longest cables (m)

# Beaufort 2, 4, 6 tops at a full-size crane, Froude-scaled by 1 / sqrt(25) = 1 / 5 (by hand)
MEAN_WIND = {"light": 0.66, "moderate": 1.58, "strong": 2.76}
# 8.1 * 0.7 * 30 m / 25 = 170.1 / 25
LENGTH_SCALE = 6.804
# full-size Cd A / m = 1.2 * 4 / 5000 = 9.6e-4 m^2/kg, 25 times at the laboratory scale,
# over the laboratory Cd 1.05 and 1 kg: 0.024 / 1.05
PAYLOAD_AREA = 0.024 / 1.05
DIRECTION = {PLANAR: 0.0, TOWER: math.pi / 2}
WIND_KEYS = {
    "wind_speed",
    "wind_direction",
    "turbulence",
    "turbulence_intensity",
    "turbulence_length_scale",
    "payload_area",
}
WIDE_ERRORS = (-0.4, -0.3, 0.3, 0.4)
SENSOR_LABELS = ["exact", "noise", "encoder", "latency", "dropout", "all"]
DEG = math.pi / 180


def _zero(env):
    return np.zeros(env.action_space.shape, dtype=env.action_space.dtype)


def _speed(sc):
    return sc.plant_env_kwargs().get("wind_speed", 0.0)


# ---------------------------------------------------------------------- wind
def test_wind_constants_are_the_scaled_full_size_values():
    assert ev.scenarios.FULL_SIZE_SCALE == 25.0
    speeds = ev.scenarios.WIND_SPEEDS
    assert list(speeds) == ["calm", "light", "moderate", "strong"]
    assert speeds["calm"] == 0.0
    for label, v in MEAN_WIND.items():
        assert speeds[label] == pytest.approx(v, rel=1e-12)
    plant = ev.scenarios.WIND_PLANT
    assert plant["turbulence"] == "kaimal"
    assert plant["turbulence_intensity"] == 0.2
    assert plant["turbulence_length_scale"] == pytest.approx(LENGTH_SCALE, rel=1e-12)
    assert plant["payload_area"] == pytest.approx(PAYLOAD_AREA, rel=1e-12)
    assert ev.scenarios.WIND_DIRECTION == {
        "PlanarCrane-v0": 0.0,
        "TowerCrane-v0": pytest.approx(math.pi / 2, rel=1e-15),
    }


@pytest.mark.parametrize("env_id", ENVS)
def test_wind_scenarios_carry_the_wind_on_the_plant_only(env_id):
    scenarios = ev.wind_scenarios(env_id, 2, env_kwargs={"ideal_drive": True})
    assert len(scenarios) == 4 * 2
    assert [sc.seed for sc in scenarios] == [0, 1] * 4
    assert {sc.scenario_set for sc in scenarios} == {"wind"}
    assert [sc.name.split()[0] for sc in scenarios[::2]] == ["calm", "light", "moderate", "strong"]
    for sc in scenarios:
        assert sc.frequency_error == 0.0
        assert sc.sensor_kwargs() == {}
        # the policies are designed in calm air
        assert sc.nominal_env_kwargs() == {"ideal_drive": True}
        kwargs = sc.plant_env_kwargs()
        assert kwargs["ideal_drive"] is True
        label = sc.name.split()[0]
        if label == "calm":
            assert sc.name == "calm"
            assert kwargs == {"ideal_drive": True}  # no wind argument at all
            continue
        assert sc.name == f"{label} {MEAN_WIND[label]:.2f} m/s"
        assert set(kwargs) == WIND_KEYS | {"ideal_drive"}
        assert kwargs["wind_speed"] == pytest.approx(MEAN_WIND[label], rel=1e-12)
        assert kwargs["wind_direction"] == pytest.approx(DIRECTION[env_id], abs=1e-15)
        assert kwargs["turbulence"] == "kaimal"
        assert kwargs["turbulence_intensity"] == 0.2
        assert kwargs["turbulence_length_scale"] == pytest.approx(LENGTH_SCALE, rel=1e-12)
        assert kwargs["payload_area"] == pytest.approx(PAYLOAD_AREA, rel=1e-12)


@pytest.mark.parametrize("env_id", ENVS)
def test_plant_env_blows_the_mean_wind_in_its_direction(env_id):
    # 8 seeds of 20 s of zero action per speed: the ensemble mean of the turbulent wind is the
    # mean speed (its episode means scatter by about 0.1-0.2 U: integral time L/U = 2.5-10 s)
    seeds = 8
    scenarios = ev.wind_scenarios(env_id, seeds)
    for label in ("calm", *MEAN_WIND):
        group = [sc for sc in scenarios if sc.name.split()[0] == label]
        assert len(group) == seeds
        samples = []
        for sc in group:
            env = ev.make_env(env_id, **sc.plant_env_kwargs())
            env.reset(seed=sc.seed)
            while True:
                _, _, terminated, truncated, info = env.step(_zero(env))
                w = info["wind_velocity"]
                if env_id == PLANAR:
                    assert isinstance(w, float)  # along the rail
                else:
                    assert np.shape(w) == (2,)  # (x, y)
                samples.append(np.array(w, dtype=float, ndmin=1))
                if terminated or truncated:
                    break
            assert not terminated, info.get("termination_reason")
            env.close()
        w = np.array(samples)
        assert len(w) >= seeds * 900  # whole 20 s episodes of 20 ms steps
        if label == "calm":
            assert np.all(w == 0.0)
            continue
        u = MEAN_WIND[label]
        along = w[:, 0] if env_id == PLANAR else w[:, 1]
        if env_id == TOWER:  # direction pi/2: along y, nothing along x
            assert np.max(np.abs(w[:, 0])) < 1e-12 * u
        assert along.mean() == pytest.approx(u, rel=0.15), label
        # turbulent, with the intensity 0.2 (the sample misses part of the slowest gusts)
        assert 0.1 * u < along.std() < 0.3 * u, label
        assert along.min() > 0.0


def test_wind_scenarios_draw_a_new_turbulence_per_seed():
    (a, b) = [sc for sc in ev.wind_scenarios(PLANAR, 2) if sc.name.startswith("strong")]
    series = []
    for sc in (a, b):
        env = ev.make_env(PLANAR, **sc.plant_env_kwargs())
        env.reset(seed=sc.seed)
        series.append(np.array([env.step(_zero(env))[4]["wind_velocity"] for _ in range(50)]))
        env.close()
    assert not np.allclose(series[0], series[1])


@pytest.mark.parametrize("bad", [-0.1, 60.5, math.nan, math.inf, -math.inf])
def test_wind_speeds_outside_0_60_are_refused(bad):
    with pytest.raises(ValueError, match="wind speed"):
        ev.wind_scenarios(PLANAR, 1, speeds={"calm": 0.0, "bad": bad})


def test_wind_speeds_at_the_range_ends_are_accepted():
    calm, gale = ev.wind_scenarios(PLANAR, 1, speeds={"still": 0.0, "gale": 60.0})
    assert calm.plant_env_kwargs() == {}
    assert gale.plant_env_kwargs()["wind_speed"] == 60.0


# ---------------------------------------------------------------------- wide
@pytest.mark.parametrize("env_id", ENVS)
def test_wide_scenarios_set_the_cable_for_the_frequency_error(env_id):
    l0 = ev.nominal_plant(env_id)["cable_length"]
    assert l0 == L0[env_id]
    w0 = math.sqrt(G / l0)
    scenarios = ev.wide_scenarios(env_id, 1)
    assert [sc.frequency_error for sc in scenarios] == list(WIDE_ERRORS)
    assert [sc.name for sc in scenarios] == [
        "frequency -40%",
        "frequency -30%",
        "frequency +30%",
        "frequency +40%",
    ]
    assert {sc.scenario_set for sc in scenarios} == {"wide"}
    for sc in scenarios:
        e = sc.frequency_error
        length = l0 / (1 + e) ** 2
        kwargs = sc.plant_env_kwargs()
        assert kwargs["cable_length"] == pytest.approx(length, rel=1e-12)
        # the tower's hoist holds 2.5 m: -30 % (1.245 / 0.49 = 2.54 m) and -40 % need more
        widened = length > HOIST_MAX[env_id]
        assert ("cable_length_limits" in kwargs) == widened
        env = ev.make_env(env_id, **kwargs)
        env.reset(seed=sc.seed)
        for _ in range(5):
            _, _, terminated, _, _ = env.step(_zero(env))
            assert not terminated
        config = env.unwrapped.config
        assert config.gravity == G
        assert config.cable_length == pytest.approx(length, rel=1e-12)
        lo, hi = config.cable_length_limits
        assert lo <= length <= hi
        if widened:
            assert hi > HOIST_MAX[env_id]
        freqs = env.unwrapped.modal_model().frequencies
        assert min(freqs) == pytest.approx((1 + e) * w0, rel=1e-9)
        for w in freqs:  # a simple pendulum, the tower's two modes alike
            assert w == pytest.approx(math.sqrt(G / length), rel=1e-9)
        env.close()


@pytest.mark.parametrize("bad", [-1.0, -1.5, math.nan])
def test_wide_errors_at_or_below_minus_one_are_refused(bad):
    with pytest.raises(ValueError, match="frequency errors"):
        ev.wide_scenarios(PLANAR, 1, errors=(0.1, bad))


# -------------------------------------------------------------------- sensor
def test_sensor_set_has_the_documented_sensors():
    sensors = ev.scenarios.SENSORS
    assert list(sensors) == SENSOR_LABELS
    assert dict(sensors["exact"]) == {}
    noise = {"angle_noise": 0.1 * DEG, "rate_noise": 0.5 * DEG}
    encoder = {"quantization": 2 * math.pi / 2**12}
    assert dict(sensors["noise"]) == pytest.approx(noise, rel=1e-12)
    assert dict(sensors["encoder"]) == pytest.approx(encoder, rel=1e-12)
    assert dict(sensors["latency"]) == {"latency": 2}
    assert dict(sensors["dropout"]) == {"dropout": 0.1}
    every = {**noise, **encoder, "latency": 2, "dropout": 0.1}
    assert dict(sensors["all"]) == pytest.approx(every, rel=1e-12)
    scenarios = ev.sensor_scenarios(TOWER, 2)
    assert [sc.name for sc in scenarios] == [s for s in SENSOR_LABELS for _ in range(2)]
    assert [sc.seed for sc in scenarios] == [0, 1] * len(SENSOR_LABELS)
    for sc in scenarios:
        assert sc.scenario_set == "sensor"
        assert sc.plant_env_kwargs() == {}  # the nominal plant
        assert sc.sensor_kwargs() == dict(sensors[sc.name])


def test_plant_env_is_seen_through_the_scenario_sensors():
    for sc in ev.sensor_scenarios(PLANAR, 1):
        env = plant_env(sc, sc.plant_env_kwargs())
        assert isinstance(env, SensorNoise) == (sc.name != "exact"), sc.name
        env.close()


def test_open_loop_shaper_ignores_the_sensors_feedback_does_not():
    specs = ev.planar_policy_specs()
    traces = {sc.name: ev.record_traces([specs["zvd"], specs["pd"]], sc) for sc in
              ev.sensor_scenarios(PLANAR, [4])}  # fmt: skip
    exact = traces["exact"]
    for name, runs in traces.items():
        # the ZVD command is open loop: the same seed gives the same episode, bit for bit
        assert runs["zvd"].metrics == exact["zvd"].metrics, name
        np.testing.assert_array_equal(runs["zvd"].actions, exact["zvd"].actions)
    # PD feeds the measured swing back: noise in the angle changes its residual (not by an ulp)
    pd_exact = exact["pd"].metrics["residual_swing"]
    for name in ("noise", "all"):
        pd_noisy = traces[name]["pd"].metrics["residual_swing"]
        assert abs(pd_noisy - pd_exact) > 0.01 * pd_exact, name
    assert not np.array_equal(traces["latency"]["pd"].actions, exact["pd"].actions)


# ------------------------------------------------------------------ campaign
def _unit(sc, nominal):
    """Return the campaign draw's point in the unit cube, read back from the scenario."""
    kwargs = sc.plant_env_kwargs()
    return [
        (sc.frequency_error + 0.4) / 0.8,
        math.log(kwargs["payload_mass"] / nominal["payload_mass"] / 0.5) / math.log(4.0),
        kwargs["damping_ratio"] / 0.05,
        kwargs.get("wind_speed", 0.0) / MEAN_WIND["strong"],
        sc.sensor_kwargs().get("angle_noise", 0.0) / (0.2 * DEG),
    ]


def test_campaign_ranges_and_default_size():
    assert ev.scenarios.CAMPAIGN_DRAWS >= 200
    ranges = ev.scenarios.CAMPAIGN_RANGES
    assert list(ranges) == [
        "frequency_error",
        "mass_ratio",
        "damping_ratio",
        "wind_speed",
        "angle_noise",
    ]
    assert ranges["frequency_error"] == (-0.4, 0.4)
    assert ranges["mass_ratio"] == (0.5, 2.0)
    assert ranges["damping_ratio"] == (0.0, 0.05)
    assert ranges["wind_speed"] == pytest.approx((0.0, 2.76), rel=1e-12)
    assert ranges["angle_noise"] == pytest.approx((0.0, 0.2 * DEG), rel=1e-12)
    # --seeds is not used: the draws are the sample
    for seeds in (1, 3):
        scenarios = ev.build_scenarios(["campaign"], PLANAR, seeds)
        assert len(scenarios) == ev.scenarios.CAMPAIGN_DRAWS
    assert len(ev.campaign_scenarios(PLANAR)) == ev.scenarios.CAMPAIGN_DRAWS


@pytest.mark.parametrize(("env_id", "draws"), [(PLANAR, 200), (TOWER, 200), (PLANAR, 37)])
def test_campaign_is_a_latin_hypercube(env_id, draws):
    nominal = ev.nominal_plant(env_id)
    scenarios = ev.campaign_scenarios(env_id, draws=draws)
    assert len(scenarios) == draws
    unit = np.array([_unit(sc, nominal) for sc in scenarios])
    assert unit.shape == (draws, 5)
    assert np.all((unit >= 0.0) & (unit < 1.0))
    for j in range(5):
        # one value in each of the n strata, per factor
        strata = np.floor(unit[:, j] * draws).astype(int)
        assert sorted(strata.tolist()) == list(range(draws)), j
    # the factors are not drawn in lockstep
    assert abs(np.corrcoef(unit.T)[0, 1]) < 0.9


def test_campaign_is_the_same_for_every_call_and_changes_with_the_design_seed():
    first = ev.campaign_scenarios(TOWER, draws=50)
    again = ev.campaign_scenarios(TOWER, 7, draws=50)  # seeds unused
    assert first == again
    assert [hash(sc) for sc in first] == [hash(sc) for sc in again]
    other = ev.campaign_scenarios(TOWER, draws=50, design_seed=1)
    assert [sc.plant for sc in other] != [sc.plant for sc in first]
    assert {round(sc.frequency_error, 12) for sc in other}.isdisjoint(
        round(sc.frequency_error, 12) for sc in first
    )
    for i, sc in enumerate(first):
        assert sc.seed == i
        assert sc.name == f"draw {i}"
        assert sc.scenario_set == "campaign"


@pytest.mark.parametrize("env_id", ENVS)
def test_campaign_plants_are_consistent(env_id):
    nominal = ev.nominal_plant(env_id)
    l0 = nominal["cable_length"]
    scenarios = ev.campaign_scenarios(env_id, env_kwargs={"ideal_drive": True})
    for sc in scenarios:
        kwargs = sc.plant_env_kwargs()
        assert sc.nominal_env_kwargs() == {"ideal_drive": True}
        assert kwargs["ideal_drive"] is True
        e = sc.frequency_error
        assert -0.4 <= e <= 0.4
        length = l0 / (1 + e) ** 2
        assert kwargs["cable_length"] == pytest.approx(length, rel=1e-12)
        lo, hi = kwargs.get("cable_length_limits", (0.3, HOIST_MAX[env_id]))
        assert lo <= length <= hi
        assert 0.5 <= kwargs["payload_mass"] / nominal["payload_mass"] <= 2.0
        assert 0.0 <= kwargs["damping_ratio"] <= 0.05
        if "wind_speed" in kwargs:
            assert 0.0 < kwargs["wind_speed"] <= MEAN_WIND["strong"] * (1 + 1e-12)
            assert kwargs["wind_direction"] == pytest.approx(DIRECTION[env_id], abs=1e-15)
            assert kwargs["turbulence"] == "kaimal"
            assert kwargs["turbulence_intensity"] == 0.2
            assert kwargs["turbulence_length_scale"] == pytest.approx(LENGTH_SCALE, rel=1e-12)
        else:
            assert not WIND_KEYS & set(kwargs)
        sensor = sc.sensor_kwargs()
        if sensor:
            assert set(sensor) == {"angle_noise", "rate_noise"}
            assert 0.0 < sensor["angle_noise"] <= 0.2 * DEG * (1 + 1e-12)
            assert sensor["rate_noise"] == pytest.approx(5.0 * sensor["angle_noise"], rel=1e-15)
    # the extreme cables make working envs (the tower's -40 % holds 3.46 m)
    by_error = sorted(scenarios, key=lambda sc: sc.frequency_error)
    for sc in (by_error[0], by_error[-1]):
        env = plant_env(sc, sc.plant_env_kwargs())
        env.reset(seed=sc.seed)
        for _ in range(5):
            assert not env.step(_zero(env))[2]
        assert env.unwrapped.config.cable_length == pytest.approx(
            l0 / (1 + sc.frequency_error) ** 2, rel=1e-12
        )
        env.close()


def test_campaign_rows_report_the_drawn_plant():
    scenarios = ev.campaign_scenarios(PLANAR, draws=4)
    result = ev.evaluate([ev.planar_policy_specs()["unshaped"]], scenarios, progress=False)
    assert len(result) == 4
    for sc, row in zip(scenarios, result.rows, strict=True):
        kwargs = sc.plant_env_kwargs()
        assert row["scenario"] == sc.name and row["seed"] == sc.seed
        assert row["cable_length"] == pytest.approx(1.0 / (1 + sc.frequency_error) ** 2)
        assert row["payload_mass"] == pytest.approx(kwargs["payload_mass"])
        assert row["damping_ratio"] == pytest.approx(kwargs["damping_ratio"])
        assert row["wind_speed"] == pytest.approx(kwargs.get("wind_speed", 0.0))
        assert row["angle_noise"] == pytest.approx(sc.sensor_kwargs().get("angle_noise", 0.0))
        assert row["model_frequency"] == pytest.approx(math.sqrt(G), rel=1e-9)
        assert row["plant_frequency"] == pytest.approx(
            (1 + sc.frequency_error) * math.sqrt(G), rel=1e-9
        )


@pytest.mark.parametrize("bad", [0, -3])
def test_campaign_needs_at_least_one_draw(bad):
    with pytest.raises(ValueError, match="draws"):
        ev.campaign_scenarios(PLANAR, draws=bad)


# --------------------------------------------------------------- the sets
def test_outdoor_sets_are_offered_and_built():
    for name in ("wind", "wide", "sensor", "campaign"):
        assert name in ev.SCENARIO_SETS
    names = ["wind", "wide", "sensor", "campaign"]
    scenarios = ev.build_scenarios(names, PLANAR, 2)
    counts = {n: sum(sc.scenario_set == n for sc in scenarios) for n in names}
    assert counts == {"wind": 4 * 2, "wide": 4 * 2, "sensor": 6 * 2, "campaign": 200}
    assert list(dict.fromkeys(sc.scenario_set for sc in scenarios)) == names
