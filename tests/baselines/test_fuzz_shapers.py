"""Fuzzing of the shaper library and the multi-input solvers.

Contract: every function either returns a shaper whose amplitudes and times
are finite (times ascending from 0, single-input shapers summing to one) or
raises ``ValueError``/``TypeError`` (``InfeasibleShaperError`` is a
``ValueError``; an unknown input or mode *name* is a ``KeyError``, as
documented), never another exception, a warning, a hang (pytest-timeout) or
a NaN. Arguments that set the amount of work (``n_starts``, impulse counts,
``max_impulses``) are drawn small or beyond their documented upper bounds, so
that no example runs an optimizer for seconds.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from baselines import multi_input, shapers
from baselines.shapers import Shaper
from crane_envs.modal import ModalModel
from tests._fuzz import fuzz_settings

ERRORS = (ValueError, TypeError)
ANYTHING = st.one_of(
    st.floats(),  # NaN, inf, subnormal, huge, negative, zero
    st.integers(-(10**6), 10**6),
    st.booleans(),
    st.none(),
    st.text(max_size=3),
    st.sampled_from(["1.0", "0.1", [1.0], (0.5, 0.5), {"a": 1}, 1 + 1j, np.float32(2.0)]),
)
"""Any argument value a caller might pass, valid or not."""

NOT_AN_INTEGER = ANYTHING.filter(lambda v: not isinstance(v, int) or isinstance(v, bool))
"""Any argument value but a Python int (for arguments whose valid integers cost work)."""

CLOSED_FORM = ("zv", "zvd", "zvdd", "mzv")
SOLVED = ("ei", "ei2hump", "ei3hump", "um_zv", "um_zvd")


def check_shaper(s: Shaper, dc_gain: float | None = 1.0) -> None:
    assert isinstance(s, Shaper)
    assert np.all(np.isfinite(s.amplitudes)) and np.all(np.isfinite(s.times)), s
    assert s.times[0] == 0.0 and np.all(np.diff(s.times) > 0.0), s
    if dc_gain is not None:
        assert s.dc_gain == pytest.approx(dc_gain, abs=1e-9), s


def check_design(design: Callable[[], Shaper], dc_gain: float | None = 1.0) -> Shaper | None:
    """Run ``design``: a clear error gives None, a shaper must pass :func:`check_shaper`."""
    try:
        s = design()
    except ERRORS:
        return None
    check_shaper(s, dc_gain)
    return s


@fuzz_settings(5)
@given(name=st.sampled_from(CLOSED_FORM), omega=ANYTHING, zeta=ANYTHING)
def test_closed_form_shapers_return_a_finite_shaper_or_a_clear_error(name, omega, zeta):
    check_design(lambda: shapers.get_shaper(name)(omega, zeta))


@fuzz_settings(1.5)
@given(
    name=st.sampled_from(SOLVED),
    omega=ANYTHING | st.floats(1e-3, 1e3),
    zeta=st.floats(0.0, 0.3) | st.floats(0.9, 1.0) | ANYTHING,
)
def test_solved_shapers_return_a_finite_shaper_or_a_clear_error(name, omega, zeta):
    s = check_design(lambda: shapers.get_shaper(name)(omega, zeta))
    if s is None:
        return
    w = float(omega)
    if 1e-3 <= w <= 1e3:  # a returned shaper does what it says at its design point
        assert shapers.residual_vibration(s, w, float(zeta)) < 0.06


@fuzz_settings(2)
@given(omega=st.floats(0.01, 100.0) | ANYTHING, vtol=ANYTHING | st.floats(0.0, 1.0))
def test_ei_tolerance_is_checked(omega, vtol):
    check_design(lambda: shapers.ei(omega, 0.0, vtol))


@fuzz_settings(2)
@given(n=st.integers(-3, 1100) | ANYTHING, omega=st.floats(0.1, 10.0) | st.floats(1e-310, 1e-300))
def test_zvdn_takes_a_bounded_integer_number_of_derivatives(n, omega):
    check_design(lambda: shapers.zvdn(omega, 0.0, n))


@fuzz_settings(0.25)
@given(
    omega=st.floats(0.5, 5.0),
    insensitivity=ANYTHING | st.floats(0.05, 0.6),
    max_impulses=st.integers(-1, 4) | st.integers(shapers.MAX_SI_IMPULSES + 1) | NOT_AN_INTEGER,
)
def test_si_returns_a_finite_shaper_or_a_clear_error(omega, insensitivity, max_impulses):
    check_design(lambda: shapers.si(omega, 0.0, 0.05, insensitivity, max_impulses=max_impulses))


def shaper_values() -> st.SearchStrategy[Shaper]:
    return st.lists(
        st.tuples(st.floats(-10.0, 10.0), st.floats(1e-3, 1e3)), min_size=1, max_size=5
    ).map(
        lambda imp: Shaper(
            [a for a, _ in imp], np.concatenate(([0.0], np.cumsum([t for _, t in imp[1:]])))
        )
    )


@fuzz_settings(4)
@given(
    shaper=shaper_values() | ANYTHING,
    omega=ANYTHING | st.floats(0.0, 1e3) | st.lists(st.floats(), max_size=3),
    zeta=ANYTHING | st.floats(0.0, 0.99),
)
def test_residual_vibration_is_finite_or_a_clear_error(shaper, omega, zeta):
    try:
        v = shapers.residual_vibration(shaper, omega, zeta)
    except ERRORS:
        return
    assert np.all(np.isfinite(v)) and np.all(np.asarray(v) >= 0.0)


@fuzz_settings(2)
@given(shaper=shaper_values() | ANYTHING, omega=ANYTHING, zeta=ANYTHING)
def test_vector_diagram_and_sensitivity_are_finite_or_a_clear_error(shaper, omega, zeta):
    for analyse in (
        lambda: shapers.vector_diagram(shaper, omega, zeta).vectors,
        lambda: shapers.sensitivity_curve(shaper, omega, zeta, n_points=9).vibration,
    ):
        try:
            values = analyse()
        except ERRORS:
            continue
        assert np.all(np.isfinite(values))


@fuzz_settings(1)
@given(shaper=shaper_values(), omega=st.floats(1e-3, 1e3) | ANYTHING, vtol=ANYTHING)
def test_insensitivity_is_finite_or_a_clear_error(shaper, omega, vtol):
    try:
        band = shapers.insensitivity_band(shaper, omega, 0.0, vtol)
    except ERRORS:
        return
    assert band.omega_low <= band.omega <= band.omega_high
    assert not math.isnan(band.width)


@fuzz_settings(4)
@given(amplitudes=ANYTHING | st.lists(ANYTHING, max_size=3), times=ANYTHING | st.lists(ANYTHING))
def test_shaper_construction_is_valid_or_a_clear_error(amplitudes, times):
    check_design(lambda: Shaper(amplitudes, times), dc_gain=None)


@fuzz_settings(2)
@given(shaper=shaper_values(), factor=ANYTHING | st.floats(-1e308, 1e308))
def test_scaling_is_finite_or_a_clear_error(shaper, factor):
    check_design(lambda: shaper.scaled(factor), dc_gain=None)


# --------------------------------------------------------------------------- multi-input


@st.composite
def modal_models(draw: st.DrawFn) -> ModalModel:
    p, k = draw(st.integers(1, 2)), draw(st.integers(2, 3))
    gains = st.floats(0.05, 20.0).flatmap(lambda g: st.sampled_from([g, -g])) | st.just(0.0)
    row = st.lists(gains, min_size=k, max_size=k)
    return ModalModel(
        draw(st.lists(st.floats(0.3, 30.0), min_size=p, max_size=p, unique=True)),
        draw(st.lists(st.floats(0.0, 0.5), min_size=p, max_size=p)),
        draw(st.lists(row, min_size=p, max_size=p)),
        [f"u{i}" for i in range(k)],
    )


INPUT = st.integers(-1, 3) | st.sampled_from(["u0", "u1", "u2", "nope"]) | ANYTHING


@fuzz_settings(4)
@given(
    model=modal_models() | ANYTHING,
    primary=INPUT,
    secondary=INPUT,
    mode=st.integers(-1, 2) | ANYTHING,
    robust=st.booleans(),
)
def test_mi_zv_and_mi_zvd_cancel_the_mode_or_give_a_clear_error(
    model, primary, secondary, mode, robust
):
    design = multi_input.mi_zvd if robust else multi_input.mi_zv
    try:
        mis = design(model, primary, secondary, mode)
    except (*ERRORS, KeyError):
        return
    for _, s in mis.items():
        check_shaper(s, dc_gain=None) if s.n_impulses > 1 else None
        assert np.all(np.isfinite(s.amplitudes))
    assert multi_input.multi_input_residual_vibration(mis, model, mode) < 1e-9


@fuzz_settings(1.5)
@given(
    model=modal_models(),
    counts=st.lists(st.integers(0, 3), min_size=3, max_size=3),
    derivatives=st.integers(0, 1) | ANYTHING,
    bounds=st.none() | st.tuples(st.floats(-3.0, 0.0), st.floats(0.5, 3.0)) | ANYTHING,
    tol=st.just(1e-9) | ANYTHING,
    n_starts=st.integers(1, 2) | st.integers(multi_input.MAX_STARTS + 1) | NOT_AN_INTEGER,
    seed=st.integers(0, 5) | ANYTHING,
)
def test_the_general_solver_meets_its_constraints_or_gives_a_clear_error(
    model, counts, derivatives, bounds, tol, n_starts, seed
):
    counts = counts[: model.n_inputs]
    try:
        sol = multi_input.solve_multi_input(
            model,
            counts,
            derivatives=derivatives,
            amplitude_bounds=bounds,
            tol=tol,
            n_starts=n_starts,
            seed=seed,
        )
    except ERRORS:
        return
    check_general_solution(sol, model, tol)


def check_general_solution(sol: multi_input.MultiInputSolution, model: ModalModel, tol: float):
    """Check what a returned solution promises, independently of the solver's own figures."""
    assert 0.0 < tol < 1.0
    assert sol.max_residual <= tol
    mis = sol.shaper
    for _, s in mis.items():
        assert np.all(np.isfinite(s.amplitudes)) and np.all(np.isfinite(s.times))
    for m in range(model.n_modes):
        combined = mis.combined(model, m)
        if combined.dc_gain == 0.0:
            continue
        # the mode's vibration, from the shaper alone (its cos and sin residuals are <= tol)
        assert multi_input.multi_input_residual_vibration(mis, model, m) <= math.sqrt(2) * tol
        # not a degenerate sequence: no modal impulse is orders of magnitude over the net
        modal = np.abs(combined.amplitudes).max()
        assert modal <= 2 * multi_input.DEGENERATE_AMPLITUDE * np.abs(model.input_gains[m]).sum()


@pytest.mark.parametrize(
    ("frequency", "gains", "counts", "seed"),
    [
        # One mode and three inputs, two of them acting identically, no amplitude bounds, one
        # start: the optimizer's answer was impulses of 1.7e11 at 1e-7 s spacing, reported with
        # a residual of 3.6e-17 while the sequences left 3.2e-5 of the vibration.
        (
            10.997160511997258,
            [3.773741223951993, 3.773741223951993, 10.861221666103416],
            [2, 3, 0],
            1,
        ),
        # The same degeneracy on other gains: 2e10 impulses, residual 3e-17 reported, 2.6e-6 left.
        (
            10.625434751677616,
            [11.652544020404232, 11.652544020404232, -16.271806212891015],
            [3, 0, 2],
            3,
        ),
        # Every impulse merged away: the returned shaper was one unit impulse (all the vibration
        # left, residual 1.0 reported) although the optimizer's vector met its constraints.
        (
            6.217313308381195,
            [-11.584207290915721, -11.584207290915721, -5.44714314340202],
            [1, 1, 3],
            1,
        ),
    ],
)
def test_the_general_solver_never_returns_a_degenerate_sequence(frequency, gains, counts, seed):
    model = ModalModel([frequency], [0.0], [gains], ["u0", "u1", "u2"])
    try:
        sol = multi_input.solve_multi_input(model, counts, n_starts=1, seed=seed)
    except shapers.InfeasibleShaperError as exc:
        assert "give amplitude_bounds" in str(exc)
    else:
        check_general_solution(sol, model, 1e-9)
    # bounded, the same problem has a proper answer
    sol = multi_input.solve_multi_input(
        model, counts, n_starts=1, seed=seed, amplitude_bounds=(-3.0, 3.0)
    )
    check_general_solution(sol, model, 1e-9)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"tol": "x"},
        {"seed": -1},
        {"seed": "x"},
        {"n_starts": "x"},
        {"n_starts": multi_input.MAX_STARTS + 1},
        {"n_impulses": [multi_input.MAX_IMPULSES + 1, 2]},
        {"derivatives": multi_input.MAX_DERIVATIVES + 1},
        {"tol": 1.0},
        {"tol": True},
        {"derivatives": [1.5]},
        {"derivatives": "a"},
        {"amplitude_bounds": "ab"},
        {"amplitude_bounds": [(0.0, 1.0, 2.0), (0.0, 1.0)]},
        {"fixed_start": 5},
        {"max_duration": "x"},
        {"rigid_body": [1e308, 0.0]},
    ],
)
def test_solver_argument_errors_name_the_argument(kwargs):
    model = ModalModel([2.0], [0.0], [[4.0, -8.0]], ["x1", "theta"])
    name = next(iter(kwargs))
    kwargs = {"n_impulses": [1, 2], **kwargs}
    with pytest.raises(ERRORS, match=name):
        multi_input.solve_multi_input(model, **kwargs)


MODEL = ModalModel([2.0], [0.0], [[4.0, -8.0]], ["x1", "theta"])
MI_ZV = multi_input.mi_zv(MODEL, 0, 1)


@pytest.mark.parametrize(
    "call",
    [
        lambda: multi_input.mi_zv("model", 0, 1),
        lambda: multi_input.scale_by_input_gains({"x1": "abc"}, MODEL),
        lambda: multi_input.scale_by_input_gains([Shaper([1.0], [0.0])], MODEL),
        lambda: multi_input.MultiInputShaper(5),
        lambda: multi_input.multi_input_vector_diagram(MI_ZV, MODEL, omega="x"),
    ],
    ids=["model", "sequence", "sequences", "shapers", "omega"],
)
def test_multi_input_type_errors_are_clear(call):
    with pytest.raises(ERRORS, match=r"model|sequences|shapers|omega"):
        call()


# --------------------------------------------------------------------------- regressions


@pytest.mark.parametrize("name", [*CLOSED_FORM, *SOLVED])
def test_a_subnormal_frequency_is_a_value_error_naming_omega(name):
    # was: ZeroDivisionError, or NaN times and "times must be finite" with a RuntimeWarning
    with pytest.raises(ValueError, match="omega"):
        shapers.get_shaper(name)(5e-324)


@pytest.mark.parametrize("name", ["ei", "ei2hump", "ei3hump", "um_zv", "um_zvd"])
def test_damping_next_to_one_is_infeasible_not_a_scipy_error(name):
    # was: scipy's "Residuals are not finite in the initial point", or a RuntimeWarning
    with pytest.raises(shapers.InfeasibleShaperError):
        shapers.get_shaper(name)(1.0, 0.9999999999999999)


def test_residual_vibration_that_overflows_is_a_value_error_not_nan():
    with pytest.raises(ValueError, match="overflows"):
        shapers.residual_vibration(Shaper([0.5, 0.5], [0.0, 10.0]), 1e308)  # was NaN


def test_analysing_something_that_is_not_a_shaper_is_a_type_error():
    with pytest.raises(TypeError, match="Shaper"):
        shapers.residual_vibration("zv", 1.0)  # was AttributeError


def test_zvdn_rejects_a_derivative_count_whose_amplitudes_overflow():
    with pytest.raises(ValueError, match="n must be an integer"):
        shapers.zvdn(1.0, 0.0, 5000)  # was OverflowError after seconds


def test_sensitivity_curve_takes_an_integer_number_of_points():
    with pytest.raises(ValueError, match="n_points"):
        shapers.sensitivity_curve(shapers.zv(1.0), 1.0, n_points=2.5)  # was truncated to 2
