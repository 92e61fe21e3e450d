"""Fuzzing of every registered env and the domain-randomization wrapper.

Constructor arguments, reset options and actions are drawn with hypothesis
(profiles in ``conftest.py``). The suite's bad-input contract: an invalid
argument or option raises ``ValueError``/``TypeError`` whose message names it;
a valid configuration builds and steps; a non-finite or malformed action raises
``ValueError`` and leaves the state exactly as it was (the pickled env is byte-
identical and its next steps match a twin that never saw the bad action); a
finite action is clipped to the box and never yields a non-finite observation,
reward or info value.

Bugs the fuzzers found are kept as regression tests at the end, each with
the input and what used to happen.
"""

from __future__ import annotations

import importlib
import math
import pickle
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import crane_envs  # noqa: F401
from crane_envs.wrappers import DomainRandomization
from tests._fuzz import ENV_IDS, fuzz_each_env, fuzz_settings, non_finite

PLANAR, TOWER, TWO_MASS, BEAM = ENV_IDS
NAN, INF = math.nan, math.inf


def env_class(env_id: str) -> type:
    """Return the env class behind a registered id (constructed directly, without wrappers).

    ``gym.make`` appends the kwargs to any ``TypeError`` it re-raises, so a
    message would "name" every argument; the class is called directly.
    """
    module, name = str(gym.spec(env_id).entry_point).split(":")
    return getattr(importlib.import_module(module), name)


# --------------------------------------------------------------------------- argument kinds

POSITIVE = "positive"  # finite and > 0
ACCELERATION = "acceleration"  # > 0, inf allowed (an ideal drive)
NONNEGATIVE = "nonnegative"  # finite and >= 0
ZETA = "zeta"  # in [0, 1)
FINITE = "finite"  # any finite number
INTERVAL = "interval"  # (low, high)

ARGUMENTS: dict[str, dict[str, str]] = {
    PLANAR: {
        "cable_length": POSITIVE,
        "payload_mass": POSITIVE,
        "damping_ratio": ZETA,
        "hook_mass": POSITIVE,
        "rigging_length": POSITIVE,
        "physics_dt": POSITIVE,
        "control_dt": POSITIVE,
        "episode_duration": POSITIVE,
        "settle_tolerance": POSITIVE,
        "cable_length_limits": INTERVAL,
        "move_distance": INTERVAL,
        "hoist_distance": INTERVAL,
        "rail_limits": INTERVAL,
        "max_speed": POSITIVE,
        "max_acceleration": ACCELERATION,
        "hoist_max_speed": POSITIVE,
        "hoist_max_acceleration": ACCELERATION,
        "drive_time_constant": NONNEGATIVE,
    },
    TOWER: {
        "cable_length": POSITIVE,
        "payload_mass": POSITIVE,
        "damping_ratio": ZETA,
        "trolley_radius": POSITIVE,
        "slew_angle": FINITE,
        "base_direction": FINITE,
        "physics_dt": POSITIVE,
        "control_dt": POSITIVE,
        "episode_duration": POSITIVE,
        "settle_tolerance": POSITIVE,
        "base_distance": INTERVAL,
        "slew_distance": INTERVAL,
        "trolley_distance": INTERVAL,
        "hoist_distance": INTERVAL,
        "radius_limits": INTERVAL,
        "cable_length_limits": INTERVAL,
        "workspace": INTERVAL,
        "base_max_speed": POSITIVE,
        "slew_max_acceleration": ACCELERATION,
        "trolley_max_speed": POSITIVE,
        "hoist_max_acceleration": ACCELERATION,
        "drive_time_constant": NONNEGATIVE,
    },
    TWO_MASS: {
        "mass1": POSITIVE,
        "mass2": POSITIVE,
        "stiffness": POSITIVE,
        "damping": NONNEGATIVE,
        "rest_length": POSITIVE,
        "max_force": POSITIVE,
        "max_speed": POSITIVE,
        "physics_dt": POSITIVE,
        "control_dt": POSITIVE,
        "episode_duration": POSITIVE,
        "settle_tolerance": POSITIVE,
        "move_distance": INTERVAL,
        "track_limits": INTERVAL,
    },
    BEAM: {
        "beam_length": POSITIVE,
        "mass": POSITIVE,
        "stiffness": POSITIVE,
        "damping": NONNEGATIVE,
        "rest_length": POSITIVE,
        "physics_dt": POSITIVE,
        "control_dt": POSITIVE,
        "episode_duration": POSITIVE,
        "settle_tolerance": POSITIVE,
        "theta_limits": INTERVAL,
        "move_distance": INTERVAL,
        "rail_limits": INTERVAL,
        "max_speed": POSITIVE,
        "theta_max_acceleration": ACCELERATION,
        "drive_time_constant": NONNEGATIVE,
    },
}
"""Numeric arguments of each env and what their valid values are."""

NON_FINITE = st.sampled_from([NAN, INF, -INF])


def invalid_value(kind: str) -> st.SearchStrategy[Any]:
    """Values of the right type that break an argument's rule."""
    if kind == POSITIVE:
        return NON_FINITE | st.floats(max_value=0.0, allow_nan=False, allow_infinity=False)
    if kind == ACCELERATION:
        return st.sampled_from([NAN, -INF]) | st.floats(max_value=0.0, allow_nan=False)
    if kind == NONNEGATIVE:
        return NON_FINITE | st.floats(max_value=-1e-12, allow_nan=False, allow_infinity=False)
    if kind == ZETA:
        return (
            NON_FINITE
            | st.floats(max_value=-1e-12, allow_nan=False, allow_infinity=False)
            | st.floats(min_value=1.0, allow_nan=False, allow_infinity=False)
        )
    if kind == FINITE:
        return NON_FINITE
    assert kind == INTERVAL
    finite = st.floats(-10.0, 10.0)
    return st.one_of(
        st.tuples(finite, finite).filter(lambda p: p[0] > p[1]),  # reversed
        st.tuples(NON_FINITE, finite),
        st.tuples(finite, NON_FINITE),
    )


def names_the_argument(message: str, name: str) -> bool:
    """Whether an error message names argument ``name`` (drive limits included)."""
    return name in message


@st.composite
def invalid_argument(draw: st.DrawFn) -> tuple[str, str, Any]:
    env_id = draw(st.sampled_from(ENV_IDS))
    name, kind = draw(st.sampled_from(sorted(ARGUMENTS[env_id].items())))
    return env_id, name, draw(invalid_value(kind))


@fuzz_settings(4)
@given(case=invalid_argument())
def test_an_invalid_argument_is_an_error_naming_it(case):
    env_id, name, value = case
    with pytest.raises((ValueError, TypeError)) as err:
        env_class(env_id)(**{name: value})
    assert names_the_argument(str(err.value), name), (name, value, str(err.value))


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_an_unknown_keyword_is_a_type_error_naming_it(env_id):
    with pytest.raises(TypeError, match="paylod_mass"):
        env_class(env_id)(paylod_mass=1.0)


@pytest.mark.parametrize("env_id", ENV_IDS)
@pytest.mark.parametrize(
    "name, value",
    [
        ("actuated", ()),
        ("actuated", ("nope",)),
        ("reward_weights", {"swing": -1.0}),
        ("reward_weights", {"swing": NAN}),
        ("reward_weights", {"unknown": 1.0}),
        ("render_mode", "window"),
    ],
)
def test_invalid_shared_arguments_name_them(env_id, name, value):
    with pytest.raises(ValueError, match=name):
        env_class(env_id)(**{name: value})


# --------------------------------------------------------------------------- valid configurations


def unit(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


def timing(physics_dts: tuple[float, ...], max_substeps: int) -> st.SearchStrategy[dict]:
    """``physics_dt`` and a ``control_dt`` that is a whole multiple of it."""
    return st.tuples(st.sampled_from(physics_dts), st.integers(1, max_substeps)).map(
        lambda p: {"physics_dt": p[0], "control_dt": p[0] * p[1]}
    )


def actuated_subset(inputs: tuple[str, ...]) -> st.SearchStrategy[tuple[str, ...]]:
    return st.lists(st.sampled_from(inputs), min_size=1, max_size=len(inputs), unique=True).map(
        tuple
    )


def span(high: float) -> st.SearchStrategy[tuple[float, float]]:
    """Draw a ``(low, high)`` range within ``[0, high]`` (move distances, m or rad)."""
    return st.tuples(unit(0.0, high), unit(0.0, high)).map(lambda p: tuple(sorted(p)))


def crane_plant(max_length: float) -> st.SearchStrategy[dict]:
    """Draw the nominal plant every crane env takes (cable up to ``max_length`` m)."""
    return st.fixed_dictionaries(
        {
            "cable_length": unit(0.3, max_length),
            "payload_mass": unit(0.05, 50.0),
            "damping_ratio": unit(0.0, 0.95),
        }
    )


DRIVES = st.fixed_dictionaries(
    {"drive_time_constant": unit(0.0, 2.0), "ideal_drive": st.booleans()}
)
"""The arguments every drive of an env takes (``DrivenEnvArgs``)."""

WIND = st.one_of(
    st.just({}),
    st.fixed_dictionaries(
        {
            "wind_speed": unit(0.0, 60.0),
            "wind_direction": unit(-10.0, 10.0),
            "turbulence": st.sampled_from(["none", "kaimal", "dryden"]),
            "turbulence_intensity": unit(0.0, 1.0),
            "turbulence_length_scale": unit(0.5, 1000.0),
            "payload_area": unit(0.0, 100.0),
            "drag_coefficient": unit(0.0, 5.0),
            "air_density": unit(0.1, 2.0),
        }
    ),
)
"""The wind arguments of the cranes (``OutdoorEnvArgs``), up to a 60 m/s gale on a 100 m^2 load."""

WIND_RANGES: dict[str, tuple[float, float, bool]] = {
    "wind_speed": (0.0, 60.0, False),
    "wind_direction": (-1e3, 1e3, False),
    "turbulence_intensity": (0.0, 1.0, False),
    "turbulence_length_scale": (0.0, 1e3, True),
    "payload_area": (0.0, 100.0, False),
    "drag_coefficient": (0.0, 5.0, False),
    "air_density": (0.0, 2.0, True),
}
"""Each numeric wind argument's range ``(low, high, low_open)``."""


@st.composite
def invalid_wind(draw: st.DrawFn) -> tuple[str, str, Any]:
    env_id = draw(st.sampled_from(["crane_envs/PlanarCrane-v0", "crane_envs/TowerCrane-v0"]))
    name = draw(st.sampled_from(sorted(WIND_RANGES)))
    lo, hi, low_open = WIND_RANGES[name]
    below = st.floats(max_value=lo, exclude_max=not low_open, allow_nan=False)
    above = st.floats(min_value=hi, exclude_min=True, allow_nan=False)
    return env_id, name, draw(NON_FINITE | below | above)


@fuzz_settings(4)
@given(case=invalid_wind())
def test_a_wind_argument_out_of_range_is_an_error_naming_it(case):
    env_id, name, value = case
    with pytest.raises(ValueError, match=name):
        env_class(env_id)(**{name: value})


@pytest.mark.parametrize("env_id", ["crane_envs/PlanarCrane-v0", "crane_envs/TowerCrane-v0"])
@pytest.mark.parametrize("value", ["Kaimal", "von_karman", 1.0, None])
def test_an_unknown_turbulence_is_an_error_naming_it(env_id, value):
    with pytest.raises(ValueError, match="turbulence"):
        env_class(env_id)(turbulence=value)


@pytest.mark.parametrize("env_id", ["crane_envs/PlanarCrane-v0", "crane_envs/TowerCrane-v0"])
def test_a_nan_wind_never_reaches_the_physics(env_id):
    env = env_class(env_id)(wind_speed=5.0)
    env.reset(seed=0)
    batch = env.model.batch
    before = (batch.wind_samples.copy(), batch.wind_index.copy(), batch.drag_per_mass.copy())
    bad = np.full((10, batch.WIND_AXES), 3.0)
    bad[4, 0] = NAN
    with pytest.raises(ValueError, match="finite"):
        batch.set_wind(0, bad)
    after = (batch.wind_samples, batch.wind_index, batch.drag_per_mass)
    assert all(np.array_equal(x, y) for x, y in zip(before, after, strict=True))


def episode(
    max_duration: float, physics_dts: tuple[float, ...], max_substeps: int
) -> st.SearchStrategy[dict]:
    """``episode_duration`` (s, up to ``max_duration``) and the :func:`timing`."""
    return st.tuples(unit(0.05, max_duration), timing(physics_dts, max_substeps)).map(
        lambda p: {"episode_duration": p[0], **p[1]}
    )


@st.composite
def planar_config(draw: st.DrawFn) -> dict[str, Any]:
    hoist, double, two = draw(st.booleans()), draw(st.booleans()), draw(st.booleans())
    inputs = (*(("bridge", "trolley") if two else ("trolley",)), *(("hoist",) if hoist else ()))
    return {
        "hoist": hoist,
        "double_pendulum": double,
        "two_drives": two,
        "actuated": draw(actuated_subset(inputs)),
        **draw(crane_plant(3.0)),
        "hook_mass": draw(unit(0.05, 5.0)),
        "rigging_length": draw(unit(0.05, 2.0)),
        "max_speed": draw(unit(0.05, 3.0)),
        "max_acceleration": draw(unit(0.05, 20.0) | st.just(INF)),
        **draw(DRIVES),
        "hoist_max_speed": draw(unit(0.05, 1.0)),
        "hoist_max_acceleration": draw(unit(0.05, 5.0)),
        "move_distance": draw(span(5.5)),
        "hoist_distance": draw(span(1.0)),
        "settle_tolerance": draw(unit(1e-4, 0.2)),
        "reward_weights": {"swing": draw(unit(0.0, 10.0)), "effort": draw(unit(0.0, 10.0))},
        **draw(WIND),
        **draw(episode(40.0, (0.001, 0.002, 0.004), 20)),
    }


@st.composite
def tower_config(draw: st.DrawFn) -> dict[str, Any]:
    inputs = ("base_x", "base_y", "slew", "trolley", "hoist")
    return {
        "actuated": draw(actuated_subset(inputs)),
        **draw(crane_plant(2.5)),
        "trolley_radius": draw(unit(0.2, 1.5)),
        "slew_angle": draw(unit(-10.0, 10.0)),
        "base_direction": draw(st.sampled_from(["perpendicular", "random"]) | unit(-4.0, 4.0)),
        "base_distance": draw(span(5.5)),
        "slew_distance": draw(span(3.0)),
        "trolley_distance": draw(span(1.0)),
        "hoist_distance": draw(span(1.0)),
        "base_max_speed": draw(unit(0.05, 1.0)),
        "base_max_acceleration": draw(unit(0.05, 3.0)),
        "slew_max_speed": draw(unit(0.05, 1.0)),
        "slew_max_acceleration": draw(unit(0.05, 3.0)),
        "trolley_max_speed": draw(unit(0.05, 1.0)),
        "hoist_max_speed": draw(unit(0.05, 1.0)),
        **draw(DRIVES),
        **draw(WIND),
        **draw(episode(40.0, (0.005, 0.01, 0.02), 4)),
    }


@st.composite
def two_mass_config(draw: st.DrawFn) -> dict[str, Any]:
    m1, m2, k = draw(unit(0.1, 10.0)), draw(unit(0.1, 10.0)), draw(unit(1.0, 1e4))
    mu = m1 * m2 / (m1 + m2)
    critical = 2.0 * mu * math.sqrt(k / mu)
    return {
        "mass1": m1,
        "mass2": m2,
        "stiffness": k,
        "damping": draw(unit(0.0, 0.95)) * critical,
        "rest_length": draw(unit(0.1, 2.0)),
        "u2_on": draw(st.sampled_from(["M1", "M2"])),
        "actuated": draw(actuated_subset(("u1", "u2"))),
        "max_force": draw(unit(0.1, 50.0)),
        "max_speed": draw(unit(0.05, 5.0)),
        "move_distance": draw(span(2.0)),
        **draw(episode(20.0, (0.0005, 0.001, 0.002), 20)),
    }


@st.composite
def beam_config(draw: st.DrawFn) -> dict[str, Any]:
    m, k = draw(unit(0.1, 10.0)), draw(unit(1.0, 1e4))
    lo, hi = draw(unit(-0.5 * math.pi, 0.0)), draw(unit(0.0, 0.5 * math.pi))
    assume(lo < hi)
    return {
        "beam_length": draw(unit(0.1, 5.0)),
        "mass": m,
        "stiffness": k,
        "damping": draw(unit(0.0, 0.95)) * 2.0 * math.sqrt(k * m),
        "rest_length": draw(unit(0.1, 2.0)),
        "actuated": draw(actuated_subset(("x1", "theta"))),
        "max_speed": draw(unit(0.05, 3.0)),
        "max_acceleration": draw(unit(0.05, 20.0)),
        "theta_max_speed": draw(unit(0.05, 3.0)),
        "theta_max_acceleration": draw(unit(0.05, 20.0)),
        **draw(DRIVES),
        "theta_limits": (lo, hi),
        "move_distance": draw(span(5.0)),
        **draw(episode(20.0, (0.0005, 0.001, 0.002), 20)),
    }


CONFIGS = {PLANAR: planar_config(), TOWER: tower_config(), TWO_MASS: two_mass_config()}
CONFIGS[BEAM] = beam_config()

EXTREME = [-3.0e38, -1e9, -1.0, 0.0, 1.0, 1e9, 3.0e38]


def check_step(result: tuple) -> None:
    obs, reward, terminated, truncated, info = result
    assert obs.dtype == np.float32 and np.all(np.isfinite(obs)), obs
    assert math.isfinite(reward), reward
    assert isinstance(terminated, bool) and isinstance(truncated, bool)
    assert not non_finite(info), (non_finite(info), info)


@fuzz_each_env(1.5)
def test_a_valid_configuration_builds_resets_and_steps(env_id, data):
    kwargs = data.draw(CONFIGS[env_id], label="kwargs")
    env = gym.make(env_id, **kwargs)
    obs, info = env.reset(seed=data.draw(st.integers(0, 2**32 - 1), label="seed"))
    assert np.all(np.isfinite(obs)) and not non_finite(info)
    assert env.unwrapped.modal_model() is not None
    rng = np.random.default_rng(0)
    n = env.action_space.shape[0]
    for _ in range(40):
        if rng.random() < 0.5:
            action = env.action_space.sample()
        else:
            action = rng.choice(EXTREME, size=n).astype(np.float32)
        result = env.step(action)
        check_step(result)
        if result[2] or result[3]:
            assert "episode_metrics" in result[4]
            env.reset()


# --------------------------------------------------------------------------- reset options


def some_of(strategies: dict[str, st.SearchStrategy]) -> st.SearchStrategy:
    """Return dictionaries holding any subset of the keys, each drawn from its strategy."""
    return st.fixed_dictionaries({}, optional=strategies)


def spring_options(reach: float) -> tuple[dict[str, Any], st.SearchStrategy]:
    """Return a spring env's kwargs (none) and options: ``distance`` within ``±reach`` m, ..."""
    deflection = st.tuples(unit(-0.99, 0.99), unit(-5.0, 5.0))
    return {}, some_of({"distance": unit(-reach, reach), "deflection": deflection})


VALID_OPTIONS = {
    PLANAR: (
        {"hoist": True, "double_pendulum": True},
        some_of(
            {
                "distance": unit(-5.9, 5.9),
                "hoist_distance": unit(-0.7, 2.0),
                "swing": st.lists(unit(-1.5, 1.5), min_size=4, max_size=4),
            }
        ),
    ),
    TOWER: (
        {},
        some_of(
            {
                "base_distance": unit(-5.9, 5.9),
                "base_direction": unit(-10.0, 10.0),
                "slew_distance": unit(-10.0, 10.0),
                "trolley_distance": unit(-0.6, 0.7),
                "hoist_distance": unit(-0.9, 1.2),
                "swing": st.lists(unit(-0.5, 0.5), min_size=4, max_size=4),
            }
        ),
    ),
    TWO_MASS: spring_options(2.3),
    BEAM: spring_options(9.9),
}
"""Env kwargs and valid ``reset`` options of each env."""

INVALID_OPTIONS = {
    PLANAR: {
        "distance": NON_FINITE | st.floats(6.0, 1e308) | st.floats(-1e308, -6.0),
        "hoist_distance": NON_FINITE | st.floats(2.01, 1e308) | st.floats(-1e308, -0.71),
        "swing": NON_FINITE.map(lambda v: [v, 0.0, 0.0, 0.0])
        | st.lists(unit(-1.0, 1.0), max_size=3)
        | st.floats(math.pi / 2, 1e3).map(lambda v: [v, 0.0, 0.0, 0.0]),
    },
    TOWER: {
        "base_distance": NON_FINITE | st.floats(6.0, 1e308),
        "base_direction": NON_FINITE,
        "slew_distance": NON_FINITE,
        "trolley_distance": NON_FINITE | st.floats(0.71, 1e308),
        "hoist_distance": NON_FINITE | st.floats(1.26, 1e308),
        "swing": NON_FINITE.map(lambda v: [v, 0.0, 0.0, 0.0]) | st.lists(unit(-1, 1), max_size=3),
    },
    TWO_MASS: {
        "distance": NON_FINITE | st.floats(6.3, 1e308),  # the masses reach 0.5 d + 1.9 L0
        "deflection": NON_FINITE.map(lambda v: [0.0, v])
        | st.lists(unit(-0.5, 0.5), max_size=1)
        | st.floats(1.0, 1e3).map(lambda v: [v, 0.0]),
    },
    BEAM: {
        "distance": NON_FINITE | st.floats(10.0, 1e308),
        "deflection": NON_FINITE.map(lambda v: [v, 0.0])
        | st.floats(1.0, 1e3).map(lambda v: [v, 0.0]),
    },
}
"""Option values of the right type that break the option's rule."""


@fuzz_each_env(1.5)
def test_valid_reset_options_start_a_finite_episode(env_id, data):
    kwargs, options = VALID_OPTIONS[env_id]
    opts = data.draw(options, label="options")
    env = env_class(env_id)(**kwargs)
    obs, info = env.reset(seed=0, options=opts)
    assert np.all(np.isfinite(obs)) and not non_finite(info)
    for _ in range(20):
        result = env.step(env.action_space.sample())
        check_step(result)
        if result[2] or result[3]:
            break


@fuzz_each_env(1.5)
def test_an_invalid_reset_option_is_an_error_naming_it_and_a_later_reset_is_clean(env_id, data):
    kwargs, _ = VALID_OPTIONS[env_id]
    key = data.draw(st.sampled_from(sorted(INVALID_OPTIONS[env_id])), label="key")
    value = data.draw(INVALID_OPTIONS[env_id][key], label="value")
    env = env_class(env_id)(**kwargs)
    env.reset(seed=5)
    env.step(env.action_space.sample())
    with pytest.raises((ValueError, TypeError)) as err:
        env.reset(seed=1, options={key: value})
    assert key in str(err.value), (key, value, str(err.value))
    # the failed reset leaves nothing behind: a good reset replays a fresh env's
    fresh = env_class(env_id)(**kwargs)
    a, b = env.reset(seed=3), fresh.reset(seed=3)
    assert a[0].tobytes() == b[0].tobytes() and a[1] == b[1]
    action = env.action_space.sample()
    assert env.step(action)[0].tobytes() == fresh.step(action)[0].tobytes()


# --------------------------------------------------------------------------- actions

MULTI_INPUT = {
    PLANAR: {"hoist": True, "two_drives": True, "actuated": ("bridge", "trolley", "hoist")},
    TOWER: {"actuated": ("base_x", "base_y", "slew", "trolley", "hoist")},
    TWO_MASS: {"actuated": ("u1", "u2")},
    BEAM: {"actuated": ("x1", "theta")},
}
"""Each env with every input driven by the policy (the widest action)."""

FLOAT_DTYPES = st.sampled_from([np.float16, np.float32, np.float64])


def finite_actions(n: int) -> st.SearchStrategy[Any]:
    """Finite actions of the right shape as arrays of several dtypes, lists and tuples."""
    half = st.floats(allow_nan=False, allow_infinity=False, width=16)  # fits every dtype
    floats = half | st.sampled_from(EXTREME)
    arrays = FLOAT_DTYPES.flatmap(lambda dt: hnp.arrays(dt, (n,), elements=half))
    ints = hnp.arrays(np.int64, (n,), elements=st.integers(-(10**12), 10**12))
    lists = st.lists(floats | st.integers(-5, 5), min_size=n, max_size=n)
    return arrays | ints | lists | lists.map(tuple) | hnp.arrays(np.float64, (n,), elements=floats)


def bad_actions(n: int) -> st.SearchStrategy[Any]:
    """Actions that must be refused: a non-finite entry, a wrong length, non-numbers."""

    def poison(args: tuple[np.ndarray, int, float]) -> np.ndarray:
        a, i, v = args
        a = a.copy()
        a[i % n] = v
        return a

    small = st.floats(-2, 2, width=16)
    base = FLOAT_DTYPES.flatmap(lambda dt: hnp.arrays(dt, (n,), elements=small))
    poisoned = st.tuples(base, st.integers(0, n - 1), NON_FINITE).map(poison)
    lengths = st.integers(0, n + 3).filter(lambda k: k != n)
    wrong_length = lengths.flatmap(lambda k: hnp.arrays(np.float32, (k,), elements=small))
    nonsense = st.sampled_from(
        [None, "abc", ["x"] * n, object(), {"a": 1.0}, [[0.0, 1.0], [2.0]], [None] * n]
    )
    return poisoned | wrong_length | poisoned.map(list) | nonsense


def twin_envs(env_id: str, seed: int, warmup: list[np.ndarray]) -> tuple[Any, Any]:
    """Two identical envs after the same reset and the same warm-up actions."""
    pair = []
    for _ in range(2):
        env = env_class(env_id)(**MULTI_INPUT[env_id])
        env.reset(seed=seed)
        for a in warmup:
            env.step(a)
        pair.append(env)
    return pair[0], pair[1]


def same_step(a: tuple, b: tuple, ignore_clipping: bool = False) -> None:
    assert a[0].tobytes() == b[0].tobytes()
    assert a[1:4] == b[1:4]
    info_a, info_b = dict(a[4]), dict(b[4])
    if ignore_clipping and "episode_metrics" in info_a:  # only one env's actions were clipped
        info_a["episode_metrics"] = {**info_a["episode_metrics"], "clipped_steps": 0}
        info_b["episode_metrics"] = {**info_b["episode_metrics"], "clipped_steps": 0}
    wind_a, wind_b = info_a.pop("wind_velocity", None), info_b.pop("wind_velocity", None)
    assert np.array_equal(wind_a, wind_b)
    assert info_a == info_b


@fuzz_each_env(2)
def test_finite_actions_are_clipped_and_never_give_non_finite_values(env_id, data):
    n = len(MULTI_INPUT[env_id]["actuated"])
    env, twin = twin_envs(env_id, data.draw(st.integers(0, 1000), label="seed"), [])
    actions = data.draw(st.lists(finite_actions(n), min_size=1, max_size=12), label="actions")
    for action in actions:
        clipped = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        a, b = env.step(action), twin.step(clipped)
        check_step(a)
        same_step(a, b, ignore_clipping=True)
        if a[2] or a[3]:
            break


@fuzz_each_env(2)
def test_a_bad_action_raises_and_leaves_the_state_exactly_as_it_was(env_id, data):
    n = len(MULTI_INPUT[env_id]["actuated"])
    warmup = [np.full(n, v, np.float32) for v in data.draw(st.lists(unit(-1, 1), max_size=5))]
    env, twin = twin_envs(env_id, data.draw(st.integers(0, 1000), label="seed"), warmup)
    before = pickle.dumps(env)
    with pytest.raises(ValueError, match="action"):
        env.step(data.draw(bad_actions(n), label="bad action"))
    assert pickle.dumps(env) == before
    for v in (0.4, -1.0, 0.9):
        same_step(env.step(np.full(n, v, np.float32)), twin.step(np.full(n, v, np.float32)))


# --------------------------------------------------------------------------- domain randomization

DR_VALID = {
    "frequency_error": st.tuples(unit(-0.5, 0.0), unit(0.0, 1.0)),
    "cable_length": st.tuples(unit(0.3, 1.0), unit(1.0, 3.0)),
    "payload_mass": st.tuples(unit(0.05, 1.0), unit(1.0, 50.0)),
    "damping_ratio": st.tuples(unit(0.0, 0.3), unit(0.3, 0.95)),
}


@fuzz_settings(1)
@given(
    env_id=st.sampled_from([PLANAR, TOWER]),
    ranges=st.dictionaries(st.sampled_from(sorted(DR_VALID)), st.just(None), max_size=3),
    data=st.data(),
)
def test_domain_randomization_with_valid_ranges_draws_plants_that_step(env_id, ranges, data):
    if "frequency_error" in ranges:
        ranges.pop("cable_length", None)
    drawn = {k: data.draw(DR_VALID[k], label=k) for k in ranges}
    if env_id == TOWER and "cable_length" in drawn:
        drawn["cable_length"] = (drawn["cable_length"][0], min(drawn["cable_length"][1], 2.5))
    if env_id == TOWER and "frequency_error" in drawn:  # l0 / (1 + e)^2 within (0.3, 2.5)
        lo, hi = drawn["frequency_error"]
        drawn["frequency_error"] = (max(lo, -0.29), hi)
    env = DomainRandomization(env_id, drawn)
    for seed in range(3):
        obs, info = env.reset(seed=seed)
        assert np.all(np.isfinite(obs)) and set(info["plant"]) >= set(drawn)
        for _ in range(10):
            check_step(env.step(env.action_space.sample()))


DR_INVALID = st.one_of(
    st.tuples(st.just("ranges"), st.sampled_from([None, 5, "payload_mass", [("payload_mass", 1)]])),
    st.tuples(
        st.sampled_from(["payload_mass", "cable_length", "damping_ratio", "frequency_error"]),
        invalid_value(INTERVAL),
    ),
    st.tuples(st.just("payload_mass"), st.tuples(st.floats(-1e3, 0.0), unit(0.1, 10.0))),
    st.tuples(st.just("cable_length"), st.tuples(st.floats(-1e3, 0.0), unit(0.1, 10.0))),
    st.tuples(st.just("damping_ratio"), st.tuples(unit(0.0, 0.5), st.floats(1.0, 1e3))),
    st.tuples(st.just("damping_ratio"), st.tuples(st.floats(-1e3, -1e-9), unit(0.0, 0.5))),
    st.tuples(st.just("frequency_error"), st.tuples(st.floats(-1e3, -1.0), unit(0.0, 0.5))),
    st.tuples(st.sampled_from(["mass", "length", ""]), st.just((0.5, 1.0))),
)


@fuzz_settings(2)
@given(case=DR_INVALID)
def test_domain_randomization_rejects_invalid_ranges_at_construction_naming_them(case):
    name, bounds = case
    ranges = bounds if name == "ranges" else {name: bounds}
    with pytest.raises((ValueError, TypeError)) as err:
        DomainRandomization(PLANAR, ranges)
    message = str(err.value)
    assert ("ranges" in message) and (name in message or name == ""), message


@pytest.mark.parametrize(
    "env_id, ranges",
    [
        ("crane_envs/Nope-v0", {}),
        (TWO_MASS, {"payload_mass": (0.5, 1.0)}),
        ("CartPole-v1", {}),
        (5, {}),
        (PLANAR, {"frequency_error": (0.0, 0.1), "cable_length": (0.5, 1.0)}),
    ],
)
def test_domain_randomization_rejects_an_unusable_env_id(env_id, ranges):
    with pytest.raises((ValueError, TypeError), match=r"env_id|frequency_error"):
        DomainRandomization(env_id, ranges)


# --------------------------------------------------------------------------- regressions


@pytest.mark.parametrize(
    "env_id, name, value",
    [
        (PLANAR, "cable_length", "abc"),  # was: ValueError: could not convert string to float
        (PLANAR, "payload_mass", None),  # was: TypeError: float() argument must be ...
        (TOWER, "trolley_radius", [1.0]),  # was: TypeError: float() argument must be ...
        (TWO_MASS, "mass1", "1.0"),  # was: accepted, then TypeError: can't multiply sequence
        (BEAM, "max_acceleration", None),  # was: TypeError: '>' not supported ...
        (PLANAR, "move_distance", "ab"),  # was: ValueError: could not convert string to float
        (PLANAR, "cable_length_limits", ()),  # was: ValueError: not enough values to unpack
        (TOWER, "workspace", (-3.0, 0.0, 3.0)),  # was: ValueError: too many values to unpack
        (BEAM, "move_distance", (0.5,)),  # was: ValueError: not enough values to unpack
        (BEAM, "rail_limits", {"low": -1.0, "high": 1.0}),
        (PLANAR, "damping_ratio", 0.1 + 0j),
        (PLANAR, "payload_mass", True),
        (TOWER, "base_direction", None),
        (TOWER, "slew_angle", "0"),
        (TWO_MASS, "u2_on", None),
        (TWO_MASS, "damping", "0.1"),
        (PLANAR, "actuated", 5),
        (TOWER, "actuated", [["slew"]]),
        (PLANAR, "reward_weights", {"swing": "1"}),
        (BEAM, "reward_weights", [("swing", 1.0)]),
        (PLANAR, "render_mode", 5),
        (TOWER, "control_dt", "0.02"),
        (TWO_MASS, "episode_duration", None),
    ],
)
def test_a_wrong_type_argument_is_a_value_error_naming_it(env_id, name, value):
    with pytest.raises(ValueError) as err:
        env_class(env_id)(**{name: value})
    assert name in str(err.value), str(err.value)


@pytest.mark.parametrize(
    "env_id, name",
    [
        (PLANAR, "hoist"),
        (PLANAR, "double_pendulum"),
        (PLANAR, "two_drives"),
        (PLANAR, "ideal_drive"),
        (TOWER, "ideal_drive"),
        (BEAM, "ideal_drive"),
    ],
)
@pytest.mark.parametrize("value", ["False", 0, 1, None, "yes"])
def test_a_flag_must_be_a_bool(env_id, name, value):
    # bool("False") is True: a string once switched the hoist on
    with pytest.raises(ValueError, match=name):
        env_class(env_id)(**{name: value})


def test_numpy_bools_are_flags():
    env = env_class(PLANAR)(hoist=np.bool_(True), double_pendulum=np.False_)
    assert env.config.hoist is True and env.config.double_pendulum is False


@pytest.mark.parametrize(
    "env_id, name, value",
    [
        (TOWER, "hoist_max_acceleration", 0.0),  # was: "max_acceleration must be > 0"
        (TOWER, "slew_max_speed", -1.0),
        (TOWER, "base_max_acceleration", NAN),
        (TOWER, "trolley_max_speed", INF),
        (TOWER, "drive_time_constant", -0.1),
        (PLANAR, "hoist_max_speed", 0.0),
        (PLANAR, "hoist_max_acceleration", -INF),
        (PLANAR, "max_acceleration", 0.0),
        (PLANAR, "drive_time_constant", NAN),
        (BEAM, "theta_max_acceleration", 0.0),
        (BEAM, "theta_max_speed", 1e308),
        (TWO_MASS, "max_force", 0.0),
    ],
)
def test_a_drive_limit_error_names_the_env_argument(env_id, name, value):
    with pytest.raises(ValueError, match=name):
        env_class(env_id)(**{name: value})


@pytest.mark.parametrize(
    "env_id, kwargs",
    [
        (PLANAR, {"cable_length": 1e308}),  # was: RuntimeError: non-finite observation
        (PLANAR, {"max_speed": 1e308}),  # was: OverflowError in the drive profile
        (PLANAR, {"control_dt": 1e308}),  # was: OverflowError: round(inf) in CraneEnv
        (TWO_MASS, {"stiffness": 1e308}),  # was: RuntimeError: non-finite observation
        (BEAM, {"theta_max_speed": 1e308}),  # was: OverflowError in the drive profile
        (TWO_MASS, {"max_force": 1e300}),  # was: inf in the float32 observation
        (PLANAR, {"payload_mass": 1e-308}),  # was: RuntimeError: non-finite observation
        (PLANAR, {"rail_limits": (-1e308, 1e308), "move_distance": (1e307, 1e308)}),
        (PLANAR, {"physics_dt": 1e-300, "control_dt": 1e-299}),
        (TOWER, {"reward_weights": {"swing": 1e308}}),
    ],
)
def test_an_extreme_argument_is_refused_naming_it(env_id, kwargs):
    with pytest.raises(ValueError) as err:
        env_class(env_id)(**kwargs)
    assert next(iter(kwargs)) in str(err.value), str(err.value)


EXTREME_ARGUMENTS = {
    PLANAR: {**ARGUMENTS[PLANAR], "hoist_max_speed": POSITIVE},
    TOWER: {
        **ARGUMENTS[TOWER],
        "slew_max_speed": POSITIVE,
        "base_max_acceleration": ACCELERATION,
        "hoist_max_speed": POSITIVE,
        "trolley_max_acceleration": ACCELERATION,
    },
    TWO_MASS: ARGUMENTS[TWO_MASS],
    BEAM: {**ARGUMENTS[BEAM], "max_acceleration": ACCELERATION, "theta_max_speed": POSITIVE},
}
"""The numeric arguments of each env, drive limits included."""

WIDE = {
    PLANAR: {"hoist": True, "double_pendulum": True, "actuated": ("trolley", "hoist")},
    TOWER: {"actuated": ("base_x", "base_y", "slew", "trolley", "hoist")},
    TWO_MASS: {"actuated": ("u1", "u2")},
    BEAM: {"actuated": ("x1", "theta")},
}


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_a_tiny_or_huge_argument_is_refused_or_gives_a_finite_episode(env_id):
    """Every numeric argument at 1e-300 ... 1.7e308: a ValueError naming it, or finite steps."""
    for name, kind in sorted(EXTREME_ARGUMENTS[env_id].items()):
        if kind == INTERVAL:
            values: list[Any] = [(0.0, 1e308), (-1e308, 1e308), (1e300, 1e301), (1e-300, 2e-300)]
        elif kind == ZETA:
            values = [1e-300, 1.0 - 1e-15]
        else:
            values = [1e-300, 1e-9, 1e9, 1e300, 1.7e308]
            values += [-v for v in values] if kind == FINITE else []
        for value in values:
            try:
                env = env_class(env_id)(**{**WIDE[env_id], name: value})
            except ValueError as err:
                assert name in str(err), (name, value, str(err))
                continue
            env.reset(seed=0)
            n = env.action_space.shape[0]
            for v in (1.0, -1.0, 3e38, 0.0):
                result = env.step(np.full(n, v, np.float32))
                check_step(result)
                if result[2] or result[3]:
                    break


def test_tower_observation_stays_finite_on_the_swing_limit_step():
    env = env_class(TOWER)(slew_max_speed=3.0, slew_max_acceleration=10.0)
    env.reset(seed=0)
    for _ in range(1000):
        result = env.step(np.array([1.0], np.float32))  # full slew: the payload flies out
        if result[2] or result[3]:
            break
    assert result[4].get("termination_reason") == "swing_limit"
    check_step(result)  # was: swing rates of 1e151, inf in the float32 observation
    for _ in range(3):  # stepping on after the end stays finite too
        check_step(env.step(np.array([1.0], np.float32)))


@pytest.mark.parametrize(
    "env_id, key, value",
    [
        (PLANAR, "distance", "abc"),  # was: ValueError: could not convert string to float
        (PLANAR, "distance", None),  # was: TypeError: float() argument must be ...
        (PLANAR, "swing", 0.1),  # was: TypeError: 'float' object is not iterable
        (PLANAR, "swing", "abcd"),
        (PLANAR, "swing", [0.1, 1e308]),
        (PLANAR, "hoist_distance", [0.1]),
        (TOWER, "slew_distance", 1e308),  # was: OverflowError in PulseReference
        (TOWER, "base_direction", "north"),
        (TOWER, "swing", [0.0, 0.0, 1e308, 0.0]),
        (TWO_MASS, "deflection", 0.1),  # was: TypeError: 'float' object is not iterable
        (TWO_MASS, "distance", True),
        (BEAM, "deflection", {"q": 0.1}),
        (BEAM, "distance", 0.5j),
    ],
)
def test_a_wrong_type_reset_option_is_a_value_error_naming_it(env_id, key, value):
    env = env_class(env_id)(hoist=True) if env_id == PLANAR else env_class(env_id)()
    with pytest.raises(ValueError) as err:
        env.reset(seed=0, options={key: value})
    assert key in str(err.value), str(err.value)


@pytest.mark.parametrize(
    "action",
    [
        np.array(["0.5"]),  # TypeError from sum() on the fast path
        np.array([0.5 + 1j]),  # TypeError: must be real number, not complex
        "0.5",  # converted and stepped
        np.datetime64("2020"),  # converted to 50.0, clipped and stepped
        np.zeros((1, 1), np.float32),  # wrong shape, ravelled and stepped
        np.array([True]),
        np.array(["2020-01-01"], dtype="datetime64[D]"),
        np.array([1], dtype="timedelta64[s]"),
        0.5,
        [[0.5]],
        [True],
        np.array([0.5], dtype=object).reshape(1, 1),
        [10**400],  # a real number, but beyond float
    ],
    ids=[
        "str-array",
        "complex",
        "str",
        "datetime",
        "shape-1x1",
        "bool-array",
        "datetime-array",
        "timedelta-array",
        "scalar",
        "nested-list",
        "bool-list",
        "object-1x1",
        "int-beyond-float",
    ],
)
def test_a_non_numeric_or_mis_shaped_action_raises_value_error(action):
    env = env_class(PLANAR)()
    env.reset(seed=0)
    before = pickle.dumps(env)
    with pytest.raises(ValueError, match=r"action.*\(1,\)"):
        env.step(action)
    assert pickle.dumps(env) == before


@pytest.mark.parametrize(
    "action",
    [[0.5], (0.5,), [1], np.array([1], np.int32), np.array([0.5], object), [10**30], [1e308]],
    ids=["list", "tuple", "int-list", "int-array", "object-array", "huge-int", "huge-float"],
)
def test_real_number_actions_of_the_right_shape_step_like_the_float_array(action):
    env, twin = env_class(PLANAR)(), env_class(PLANAR)()
    env.reset(seed=0)
    twin.reset(seed=0)
    expected = np.clip(np.array([float(np.asarray(action, dtype=object)[0])]), -1.0, 1.0)
    same_step(env.step(action), twin.step(expected), ignore_clipping=True)


@pytest.mark.parametrize("env_id", ["crane_envs/PlanarCrane-v0", "crane_envs/TowerCrane-v0"])
def test_the_strongest_drag_allowed_stays_finite(env_id):
    """A 60 m/s gale at full turbulence on a 100 m^2, Cd 5 load of 1 g: the capped drag holds."""
    env = env_class(env_id)(
        wind_speed=60.0,
        turbulence="kaimal",
        turbulence_intensity=1.0,
        turbulence_length_scale=1.0,
        payload_area=100.0,
        drag_coefficient=5.0,
        air_density=2.0,
        payload_mass=0.001,
        episode_duration=5.0,
    )
    obs, _ = env.reset(seed=3)
    rng = np.random.default_rng(0)
    done = False
    while not done:
        obs, reward, terminated, truncated, _info = env.step(
            rng.uniform(-1, 1, env.action_space.shape)
        )
        assert np.all(np.isfinite(obs)) and math.isfinite(reward)
        done = terminated or truncated
