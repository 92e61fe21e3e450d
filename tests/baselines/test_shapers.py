"""Single-input shapers against closed forms, the literature and an independent simulation."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import optimize, signal

from baselines import shapers
from baselines.shapers import (
    SHAPERS,
    InfeasibleShaperError,
    Shaper,
    convolve,
    ei,
    ei2hump,
    ei3hump,
    get_shaper,
    insensitivity,
    insensitivity_band,
    mzv,
    residual_vibration,
    sensitivity_curve,
    si,
    si_band,
    um_zv,
    um_zvd,
    vector_diagram,
    zv,
    zvd,
    zvdd,
    zvdn,
)

ZETAS = (0.0, 0.1)


# --------------------------------------------------------------------------- references


def percent_vibration(amps, times, omega, zeta):
    """Singer & Seering's V = exp(-zeta w t_n) sqrt(C^2 + S^2), written out independently."""
    amps = np.asarray(amps, dtype=float)
    times = np.asarray(times, dtype=float)
    wd = omega * math.sqrt(1.0 - zeta**2)
    c = sum(
        a * math.exp(zeta * omega * t) * math.cos(wd * t) for a, t in zip(amps, times, strict=True)
    )
    s = sum(
        a * math.exp(zeta * omega * t) * math.sin(wd * t) for a, t in zip(amps, times, strict=True)
    )
    return math.exp(-zeta * omega * times[-1]) * math.hypot(c, s)


def dv_domega(shaper, omega, zeta, h=1e-5):
    """Central difference of the reference V with respect to the plant frequency."""
    a, t = shaper.amplitudes, shaper.times
    return (
        percent_vibration(a, t, omega * (1 + h), zeta)
        - percent_vibration(a, t, omega * (1 - h), zeta)
    ) / (2 * h * omega)


def k_factor(zeta):
    return math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta**2))


def damped_period(omega, zeta):
    return 2.0 * math.pi / (omega * math.sqrt(1.0 - zeta**2))


def refined_extrema(shaper, omega, zeta, lo, hi):
    """Local minima and maxima of the reference V over [lo, hi] * omega, refined with Brent."""
    r = np.linspace(lo, hi, 4001)
    v = np.array([percent_vibration(shaper.amplitudes, shaper.times, x * omega, zeta) for x in r])
    h = r[1] - r[0]
    mins, maxs = [], []
    for i in range(1, r.size - 1):
        for sign, out in ((1.0, mins), (-1.0, maxs)):
            if sign * v[i] < sign * v[i - 1] and sign * v[i] <= sign * v[i + 1]:
                res = optimize.minimize_scalar(
                    lambda x, sign=sign: (
                        sign * percent_vibration(shaper.amplitudes, shaper.times, x * omega, zeta)
                    ),
                    bounds=(r[i] - h, r[i] + h),
                    method="bounded",
                    options={"xatol": 1e-13},
                )
                out.append((float(res.x), sign * float(res.fun)))
    return mins, maxs


# --------------------------------------------------------------------------- Shaper


def test_shaper_properties_and_convolution():
    s = Shaper([0.5, 0.5], [0.0, 1.0])
    assert s.duration == 1.0
    assert s.n_impulses == len(s) == 2
    assert s.dc_gain == 1.0
    both = s * s
    np.testing.assert_array_equal(both.amplitudes, [0.25, 0.5, 0.25])
    np.testing.assert_array_equal(both.times, [0.0, 1.0, 2.0])
    assert s.convolve(s).n_impulses == 3
    assert not s.amplitudes.flags.writeable


def test_zv_convolved_with_itself_is_zvd():
    w = 1.7
    np.testing.assert_allclose((zv(w) * zv(w)).amplitudes, zvd(w).amplitudes, atol=1e-15)
    np.testing.assert_allclose((zv(w) * zv(w)).times, zvd(w).times, rtol=1e-15)


def test_multi_mode_convolution_cancels_both_modes():
    s = convolve(zv(1.0, 0.05), zvd(3.3, 0.1))
    assert s.duration == pytest.approx(zv(1.0, 0.05).duration + zvd(3.3, 0.1).duration)
    assert percent_vibration(s.amplitudes, s.times, 1.0, 0.05) < 1e-12
    assert percent_vibration(s.amplitudes, s.times, 3.3, 0.1) < 1e-12
    w = np.linspace(0.5, 4.0, 9)
    np.testing.assert_allclose(
        residual_vibration(s, w, 0.0),
        residual_vibration(zv(1.0, 0.05), w) * residual_vibration(zvd(3.3, 0.1), w),
        atol=1e-13,
    )


def test_scaled_and_normalized():
    s = Shaper([1.0, 3.0], [0.0, 2.0])
    np.testing.assert_allclose(s.normalized().amplitudes, [0.25, 0.75])
    np.testing.assert_allclose(s.scaled(-2.0).amplitudes, [-2.0, -6.0])
    with pytest.raises(ValueError, match="sum to zero"):
        Shaper([1.0, -1.0], [0.0, 1.0]).normalized()


@pytest.mark.parametrize(
    ("amps", "times", "match"),
    [
        ([0.5, 0.5], [0.0], "same length"),
        ([0.5, 0.5], [0.0, 1.0, 2.0], "same length"),
        ([], [], "at least one"),
        ([0.5, 0.5], [0.0, 0.0], "ascending"),
        ([0.3, 0.3, 0.4], [0.0, 2.0, 1.0], "ascending"),
        ([0.5, 0.5], [0.1, 1.0], "start at 0"),
        ([0.5, np.nan], [0.0, 1.0], "amplitudes"),
        ([0.5, 0.5], [0.0, np.inf], "times"),
        ([[0.5, 0.5]], [[0.0, 1.0]], "one-dimensional"),
    ],
)
def test_shaper_rejects_bad_arrays(amps, times, match):
    with pytest.raises(ValueError, match=match):
        Shaper(amps, times)


# --------------------------------------------------------------------------- closed forms


@pytest.mark.parametrize("zeta", [0.0, 0.1, 0.3])
def test_zv_zvd_zvdd_match_damped_closed_forms(zeta):
    w = 2.3
    k = k_factor(zeta)
    td = damped_period(w, zeta)
    expected = {
        zv: ([1 / (1 + k), k / (1 + k)], [0.0, td / 2]),
        zvd: ([1 / (1 + k) ** 2, 2 * k / (1 + k) ** 2, k**2 / (1 + k) ** 2], [0.0, td / 2, td]),
        zvdd: (
            [1 / (1 + k) ** 3, 3 * k / (1 + k) ** 3, 3 * k**2 / (1 + k) ** 3, k**3 / (1 + k) ** 3],
            [0.0, td / 2, td, 3 * td / 2],
        ),
    }
    for fn, (amps, times) in expected.items():
        s = fn(w, zeta)
        np.testing.assert_allclose(s.amplitudes, amps, rtol=0, atol=1e-12)
        np.testing.assert_allclose(s.times, times, rtol=1e-12, atol=0)
        assert s.dc_gain == pytest.approx(1.0, abs=1e-12)


def test_zvdn_generalizes_and_has_n_zero_derivatives():
    w, zeta = 1.3, 0.07
    assert zvdn(w, zeta, 0).n_impulses == 2
    s = zvdn(w, zeta, 4)
    assert s.n_impulses == 6
    assert s.duration == pytest.approx(5 * damped_period(w, zeta) / 2)
    # V ~ |cos|^(n+1) near the design frequency: the sensitivity curve is flat there.
    for h in (1e-3, 2e-3):
        assert percent_vibration(s.amplitudes, s.times, w * (1 + h), zeta) < 1e-12


@pytest.mark.parametrize("zeta", ZETAS)
@pytest.mark.parametrize("fn", [zv, zvd, zvdd, mzv, um_zv, um_zvd])
def test_zero_vibration_at_design_frequency(fn, zeta):
    w = 3.1
    s = fn(w, zeta)
    assert percent_vibration(s.amplitudes, s.times, w, zeta) < 1e-10
    assert residual_vibration(s, w, zeta) < 1e-10
    assert s.dc_gain == pytest.approx(1.0, abs=1e-12)


def test_mzv_undamped_closed_form():
    w = 2.0
    t = 2 * math.pi / w
    s = mzv(w)
    a = 1 - 1 / math.sqrt(2)
    np.testing.assert_allclose(s.amplitudes, [a, math.sqrt(2) - 1, a], atol=1e-15)
    np.testing.assert_allclose(s.times, [0.0, 3 * t / 8, 3 * t / 4], rtol=1e-15)


# --------------------------------------------------------------------------- EI family


@pytest.mark.parametrize("vtol", [0.05, 0.1])
def test_undamped_ei_closed_forms(vtol):
    w = 1.0
    t = 2 * math.pi / w
    s = ei(w, 0.0, vtol)
    np.testing.assert_allclose(
        s.amplitudes, [(1 + vtol) / 4, (1 - vtol) / 2, (1 + vtol) / 4], atol=1e-15
    )
    np.testing.assert_allclose(s.times, [0.0, t / 2, t], rtol=1e-15)
    # Two-hump (Singhose, Derezinski & Singer 1996).
    x = (vtol**2 * (math.sqrt(1 - vtol**2) + 1)) ** (1 / 3)
    a1 = (3 * x**2 + 2 * x + 3 * vtol**2) / (16 * x)
    np.testing.assert_allclose(ei2hump(w, 0.0, vtol).amplitudes, [a1, 0.5 - a1, 0.5 - a1, a1])
    # Three-hump.
    b1 = (1 + 3 * vtol + 2 * math.sqrt(2 * (vtol + 1) * vtol)) / 16
    b2 = (1 - vtol) / 4
    np.testing.assert_allclose(
        ei3hump(w, 0.0, vtol).amplitudes, [b1, b2, 0.5 * (1 + vtol) - 2 * b1, b2, b1]
    )


@pytest.mark.parametrize("zeta", ZETAS)
def test_ei_defining_constraints(zeta):
    w, vtol = 1.5, 0.05
    s = ei(w, zeta, vtol)
    assert s.n_impulses == 3
    assert np.all(s.amplitudes > 0)
    assert s.dc_gain == pytest.approx(1.0, abs=1e-12)
    assert abs(percent_vibration(s.amplitudes, s.times, w, zeta) - vtol) < 1e-8
    assert abs(dv_domega(s, w, zeta)) < 1e-8
    mins, _ = refined_extrema(s, w, zeta, 0.3, 1.7)
    zeros = [r for r, v in mins if v < 1e-8]
    assert len(zeros) == 2
    assert zeros[0] < 1.0 < zeros[1]


@pytest.mark.parametrize("zeta", ZETAS)
def test_ei2hump_defining_constraints(zeta):
    w, vtol = 1.5, 0.05
    s = ei2hump(w, zeta, vtol)
    assert s.n_impulses == 4 and np.all(s.amplitudes > 0)
    assert percent_vibration(s.amplitudes, s.times, w, zeta) < 1e-8
    mins, maxs = refined_extrema(s, w, zeta, 0.2, 1.8)
    zeros = [r for r, v in mins if v < 1e-8]
    humps = [v for r, v in maxs if v < 2 * vtol]
    assert len(zeros) == 3 and zeros[0] < 1.0 < zeros[2]
    assert len(humps) == 2
    np.testing.assert_allclose(humps, vtol, atol=1e-8)


@pytest.mark.parametrize("zeta", ZETAS)
def test_ei3hump_defining_constraints(zeta):
    w, vtol = 1.5, 0.05
    s = ei3hump(w, zeta, vtol)
    assert s.n_impulses == 5 and np.all(s.amplitudes > 0)
    assert abs(percent_vibration(s.amplitudes, s.times, w, zeta) - vtol) < 1e-8
    assert abs(dv_domega(s, w, zeta)) < 1e-8
    mins, maxs = refined_extrema(s, w, zeta, 0.15, 1.85)
    zeros = [r for r, v in mins if v < 1e-8]
    humps = [v for r, v in maxs if v < 2 * vtol]
    assert len(zeros) == 4
    assert len(humps) == 3
    np.testing.assert_allclose(humps, vtol, atol=1e-8)


@pytest.mark.parametrize("fn", [ei, ei2hump, ei3hump])
def test_damped_solution_tends_to_the_closed_form(fn):
    # The solver path (zeta > 0) is continuous with the undamped closed form.
    np.testing.assert_allclose(fn(1.0, 1e-7).amplitudes, fn(1.0, 0.0).amplitudes, atol=1e-5)
    np.testing.assert_allclose(fn(1.0, 1e-7).times, fn(1.0, 0.0).times, atol=1e-5)


@pytest.mark.parametrize(("fn", "zeta"), [(ei, 0.7), (ei2hump, 0.5), (ei3hump, 0.35)])
def test_ei_family_beyond_its_damping_range_raises_cleanly(fn, zeta):
    # The outer zero ceases to exist; the error is raised without numerical warnings.
    with pytest.raises(InfeasibleShaperError, match="constraints"):
        fn(1.0, zeta)


def test_ei_is_more_insensitive_with_larger_tolerance():
    assert insensitivity(ei(1.0, 0.0, 0.1), 1.0, vtol=0.1) > insensitivity(ei(1.0), 1.0)


# --------------------------------------------------------------------------- UM shapers


def test_um_zv_undamped_lasts_a_third_of_the_period():
    w = 2.0
    t = 2 * math.pi / w
    s = um_zv(w)
    np.testing.assert_array_equal(s.amplitudes, [1.0, -1.0, 1.0])
    np.testing.assert_allclose(s.times, [0.0, t / 6, t / 3], rtol=1e-15)
    assert s.duration == pytest.approx(t / 3, rel=1e-15)


@pytest.mark.parametrize("zeta", ZETAS)
def test_um_zvd_constraints_and_literature_duration(zeta):
    w = 1.2
    s = um_zvd(w, zeta)
    np.testing.assert_array_equal(s.amplitudes, [1.0, -1.0, 1.0, -1.0, 1.0])
    assert percent_vibration(s.amplitudes, s.times, w, zeta) < 1e-10
    assert abs(dv_domega(s, w, zeta)) < 1e-8
    if zeta == 0.0:
        # Singhose, Singer & Seering (1997): t = [0, 0.08945, 0.36613, 0.64277, 0.73228] T.
        t = 2 * math.pi / w
        lit = np.array([0.0, 0.08945, 0.36613, 0.64277, 0.73228]) * t
        np.testing.assert_allclose(s.times, lit, atol=5e-4 * t)


def test_um_zv_damped_is_shorter_than_zv():
    for zeta in (0.0, 0.1, 0.2):
        assert um_zv(1.0, zeta).duration < zv(1.0, zeta).duration


# --------------------------------------------------------------------------- analysis


@pytest.mark.parametrize(
    ("fn", "expected"), [(zv, 0.0637), (zvd, 0.2871), (ei, 0.3994), (zvdd, 0.4804)]
)
def test_undamped_insensitivity_at_5_percent(fn, expected):
    assert insensitivity(fn(1.0), 1.0, 0.0, 0.05) == pytest.approx(expected, abs=1e-3)


def test_insensitivity_matches_zvdn_closed_form():
    # V = |cos(pi r / 2)|^(n+1) undamped, so I = (4 / pi) arcsin(vtol^(1 / (n + 1))).
    for n in range(4):
        for vtol in (0.02, 0.05, 0.2):
            expected = 4 / math.pi * math.asin(vtol ** (1 / (n + 1)))
            got = insensitivity(zvdn(2.5, 0.0, n), 2.5, 0.0, vtol)
            assert got == pytest.approx(expected, abs=1e-8)


def test_insensitivity_band_edges_and_empty_band():
    b = insensitivity_band(zvd(1.0), 1.0)
    assert b.omega_low < 1.0 < b.omega_high
    assert residual_vibration(zvd(1.0), b.omega_low) == pytest.approx(0.05, abs=1e-9)
    assert residual_vibration(zvd(1.0), b.omega_high) == pytest.approx(0.05, abs=1e-9)
    # Designed for the wrong frequency: the design frequency is outside the band.
    assert insensitivity(zv(2.0), 1.0) == 0.0


def test_residual_vibration_is_vectorized_and_matches_reference():
    s = ei(1.0, 0.1)
    w = np.linspace(0.1, 3.0, 37)
    v = residual_vibration(s, w, 0.1)
    assert v.shape == w.shape
    ref = [percent_vibration(s.amplitudes, s.times, x, 0.1) for x in w]
    np.testing.assert_allclose(v, ref, rtol=1e-12, atol=1e-15)
    assert isinstance(residual_vibration(s, 1.0, 0.1), float)
    assert residual_vibration(s, np.ones((2, 3)), 0.1).shape == (2, 3)
    assert residual_vibration(s, 0.0) == pytest.approx(1.0)


def oscillator_residual_amplitude(shaper, omega, zeta, dt):
    """Residual amplitude after a shaped unit step, simulated with scipy.signal.lsim (ZOH)."""
    n = round(shaper.duration / dt) + 200
    u = np.zeros(n)
    for a, t in zip(shaper.amplitudes, shaper.times, strict=True):
        m = round(t / dt)
        assert abs(m * dt - t) < 1e-9  # on the grid: ZOH input is then exact
        u[m:] += a
    sys = signal.lti([[0, 1], [-(omega**2), -2 * zeta * omega]], [[0], [omega**2]], [[1, 0]], [[0]])
    _, _, x = signal.lsim(sys, u, np.arange(n) * dt, interp=False)
    e, de = x[-1, 0] - 1.0, x[-1, 1]
    wd = omega * math.sqrt(1 - zeta**2)
    return math.hypot(e, (de + zeta * omega * e) / wd)


@pytest.mark.parametrize("zeta", [0.0, 0.1])
def test_residual_vibration_means_what_a_simulation_shows(zeta):
    # Design at a frequency whose half damped period is 50 samples of 0.01 s.
    dt = 0.01
    wd = 2 * math.pi
    w = wd / math.sqrt(1 - zeta**2)
    s = zvd(w, zeta)
    unit = Shaper([1.0], [0.0])
    for ratio in (0.8, 1.0, 1.15):
        plant = ratio * w
        measured = oscillator_residual_amplitude(
            s, plant, zeta, dt
        ) / oscillator_residual_amplitude(unit, plant, zeta, dt)
        assert measured == pytest.approx(residual_vibration(s, plant, zeta), abs=1e-8)


def test_sensitivity_curve():
    c = sensitivity_curve(zv(2.0), 2.0, ratio_range=(0.0, 2.0), n_points=5)
    np.testing.assert_allclose(c.frequency_ratio, [0.0, 0.5, 1.0, 1.5, 2.0])
    np.testing.assert_allclose(c.omega, 2.0 * c.frequency_ratio)
    np.testing.assert_allclose(
        c.vibration, np.abs(np.cos(np.pi * c.frequency_ratio / 2)), atol=1e-15
    )
    with pytest.raises(ValueError, match="ratio_range"):
        sensitivity_curve(zv(2.0), 2.0, ratio_range=(1.0, 0.5))


def test_vector_diagram():
    w, zeta = 1.3, 0.1
    s = um_zvd(w, zeta)
    d = vector_diagram(s, w, zeta)
    np.testing.assert_allclose(d.angles, w * math.sqrt(1 - zeta**2) * s.times)
    np.testing.assert_array_equal(d.negative, [False, True, False, True, False])
    assert d.magnitude < 1e-10
    for ratio in (0.7, 1.2):
        e = vector_diagram(s, ratio * w, zeta)
        assert e.magnitude == pytest.approx(residual_vibration(s, ratio * w, zeta), rel=1e-12)
    # Seed Fig. 3: two impulses, resultant angle is the residual phase.
    f = vector_diagram(Shaper([0.5, 0.5], [0.0, math.pi / 2]), 1.0)
    assert f.resultant == pytest.approx(complex(0.5, 0.5))
    assert f.resultant_angle == pytest.approx(math.pi / 4)


# --------------------------------------------------------------------------- SI


def test_si_meets_the_band_and_is_no_longer_than_ei():
    w, vtol = 1.0, 0.05
    s = si(w, 0.0, vtol, 0.3)
    assert np.all(s.amplitudes > 0) and s.dc_gain == pytest.approx(1.0, abs=1e-10)
    r = np.linspace(0.85, 1.15, 3001)
    v = [percent_vibration(s.amplitudes, s.times, x * w, 0.0) for x in r]
    assert max(v) <= vtol * (1 + 1e-8)
    # EI covers 0.3994 in one period, so a 0.3 band needs less.
    assert s.duration < ei(w).duration
    assert insensitivity(s, w, 0.0, vtol) >= 0.3 - 1e-9


def test_si_band_damped_wide_band():
    vtol = 0.05
    s = si_band(0.7, 1.3, 0.1, vtol)
    r = np.linspace(0.7, 1.3, 2001)
    v = [percent_vibration(s.amplitudes, s.times, x, 0.1) for x in r]
    assert max(v) <= vtol * (1 + 1e-8)
    assert s.n_impulses >= 4  # wider than one EI hump can cover


#: (vtol, zeta) -> insensitivities at which the SI shaper is checked; together the rows
#: span vtol in {0.01, 0.05, 0.1} and zeta in {0, 0.05, 0.1} (EI's and EI2hump's own
#: bands are checked below).
SI_ROWS = {
    (0.05, 0.0): (0.2, 0.4, 0.55, 0.8),
    (0.01, 0.1): (0.1, 0.5, 1.0),
    (0.1, 0.05): (0.3, 0.9),
}
SI_CASES = [(i, v, z) for (v, z), row in SI_ROWS.items() for i in row]
SI_OMEGA = 3.1321


@functools.cache
def si_case(insens, vtol, zeta):
    return si(SI_OMEGA, zeta, vtol, insens)


@functools.cache
def si_band_case(lo, hi, zeta, vtol):
    return si_band(lo, hi, zeta, vtol)


def direct_vibration(amps, times, omega, zeta):
    """Vectorized V = exp(-zeta w t_n) sqrt(C^2 + S^2) over an array of frequencies."""
    w = np.asarray(omega, dtype=float)[:, None]
    t = np.asarray(times, dtype=float)[None, :]
    a = np.asarray(amps, dtype=float)[None, :]
    grow = a * np.exp(zeta * w * t)
    wd = w * math.sqrt(1.0 - zeta**2)
    c = np.sum(grow * np.cos(wd * t), axis=1)
    s = np.sum(grow * np.sin(wd * t), axis=1)
    return np.exp(-zeta * w[:, 0] * times[-1]) * np.hypot(c, s)


def band_max_vibration(shaper, omega_low, omega_high, zeta):
    """Largest V over the band: a fine grid, each grid maximum refined with Brent on the sum."""
    w = np.linspace(omega_low, omega_high, 20001)
    v = direct_vibration(shaper.amplitudes, shaper.times, w, zeta)
    np.testing.assert_allclose(residual_vibration(shaper, w, zeta), v, rtol=1e-9, atol=1e-13)
    worst = float(v.max())
    h = w[1] - w[0]
    for i in np.flatnonzero((v[1:-1] > v[:-2]) & (v[1:-1] >= v[2:])) + 1:
        res = optimize.minimize_scalar(
            lambda x: -percent_vibration(shaper.amplitudes, shaper.times, x, zeta),
            bounds=(w[i] - h, w[i] + h),
            method="bounded",
            options={"xatol": 1e-13},
        )
        worst = max(worst, -float(res.fun))
    return worst


def assert_valid_shaper(s):
    assert np.all(s.amplitudes > 0)
    assert s.amplitudes.sum() == pytest.approx(1.0, abs=1e-12)
    assert s.times[0] == 0.0 and np.all(np.diff(s.times) > 0)


@pytest.mark.parametrize(("insens", "vtol", "zeta"), SI_CASES)
def test_si_keeps_vibration_under_tolerance_over_the_band(insens, vtol, zeta):
    s = si_case(insens, vtol, zeta)
    assert_valid_shaper(s)
    lo, hi = SI_OMEGA * (1 - insens / 2), SI_OMEGA * (1 + insens / 2)
    assert band_max_vibration(s, lo, hi, zeta) <= vtol * (1 + 1e-9)
    assert s.n_impulses <= 9


@pytest.mark.parametrize(("vtol", "zeta"), list(SI_ROWS))
def test_si_duration_grows_with_insensitivity(vtol, zeta):
    # Centred bands are nested, so a wider one can never be covered faster.
    durations = [si_case(i, vtol, zeta).duration for i in SI_ROWS[vtol, zeta]]
    assert np.all(np.diff(durations) >= -1e-9 * max(durations))
    assert durations[-1] > durations[0]


def test_si_just_wider_than_ei_is_between_ei_and_ei2hump():
    # The band where the former solver gave up: a 4-impulse shaper just over one period.
    w, vtol = SI_OMEGA, 0.05
    s = si_case(0.4, vtol, 0.0)
    assert s.n_impulses == 4
    assert ei(w).duration < s.duration < ei2hump(w).duration
    assert insensitivity(s, w, 0.0, vtol) >= 0.4 - 1e-9


def ei_family_bands(w, zeta, vtol):
    e1 = insensitivity_band(ei(w, zeta, vtol), w, zeta, vtol)
    e2 = insensitivity_band(ei2hump(w, zeta, vtol), w, zeta, vtol)
    return (e1.omega_low, e1.omega_high), (e2.omega_low, e2.omega_high)


@pytest.mark.parametrize("zeta", [0.0, 0.1])
def test_si_over_ei_band_is_no_longer_than_ei(zeta):
    w, vtol = SI_OMEGA, 0.05
    (lo, hi), _ = ei_family_bands(w, zeta, vtol)
    s = si_band_case(lo, hi, zeta, vtol)
    assert_valid_shaper(s)
    assert band_max_vibration(s, lo, hi, zeta) <= vtol * (1 + 1e-9)
    assert s.duration <= ei(w, zeta, vtol).duration * (1 + 1e-6)
    if zeta == 0.0:
        # Undamped, EI's band is centred on w: this is si(w, 0, vtol, I) at EI's I = 0.3994.
        assert lo + hi == pytest.approx(2 * w, rel=1e-12)
        assert (hi - lo) / w == pytest.approx(0.3994, abs=1e-4)


@pytest.mark.parametrize("zeta", [0.0, 0.1])
def test_si_between_ei_and_ei2hump_bands_is_no_longer_than_ei2hump(zeta):
    w, vtol = SI_OMEGA, 0.05
    (lo1, hi1), (lo2, hi2) = ei_family_bands(w, zeta, vtol)
    assert lo2 < lo1 and hi1 < hi2
    long_ = ei2hump(w, zeta, vtol).duration
    durations = []
    for f in (0.05, 1.0):
        lo, hi = lo1 + f * (lo2 - lo1), hi1 + f * (hi2 - hi1)
        s = si_band_case(lo, hi, zeta, vtol)
        assert band_max_vibration(s, lo, hi, zeta) <= vtol * (1 + 1e-9)
        assert s.duration <= long_ * (1 + 1e-6)
        durations.append(s.duration)
    # The bands are nested, so the durations cannot decrease; all exceed EI's band's.
    assert np.all(np.diff(durations) >= -1e-9 * long_)
    assert durations[0] >= si_band_case(lo1, hi1, zeta, vtol).duration * (1 - 1e-9)


def test_si_rejects_bad_band():
    with pytest.raises(ValueError, match="omega_high"):
        si_band(1.2, 1.0)
    with pytest.raises(ValueError, match="insensitivity"):
        si(1.0, 0.0, 0.05, 2.5)
    with pytest.raises(InfeasibleShaperError):
        si_band(0.1, 10.0, 0.0, 0.01, max_impulses=3)
    with pytest.raises(InfeasibleShaperError, match="up to 2 impulses"):
        si(1.0, 0.0, 0.05, 1.0, max_impulses=2)


# --------------------------------------------------------------------------- registry and input


def test_registry_holds_every_shaper():
    assert set(SHAPERS) >= {
        "zv",
        "zvd",
        "zvdd",
        "zvdn",
        "mzv",
        "ei",
        "ei2hump",
        "ei3hump",
        "um_zv",
        "um_zvd",
        "si",
    }
    for name in sorted(set(SHAPERS) - {"si"}):
        s = get_shaper(name)(1.0, 0.05)
        assert s.dc_gain == pytest.approx(1.0, abs=1e-10)
    assert get_shaper("UM-ZV") is um_zv
    assert get_shaper(" ZVD ") is zvd


def test_unknown_shaper_name_lists_known_names():
    with pytest.raises(KeyError, match="known shapers") as err:
        get_shaper("zz-top")
    assert "zvd" in str(err.value) and "um_zv" in str(err.value)


ALL_FUNCTIONS = [zv, zvd, zvdd, mzv, ei, ei2hump, ei3hump, um_zv, um_zvd, si]


@pytest.mark.parametrize("fn", ALL_FUNCTIONS)
@pytest.mark.parametrize("omega", [0.0, -1.0, np.nan, np.inf])
def test_bad_omega_is_rejected(fn, omega):
    with pytest.raises(ValueError, match="omega"):
        fn(omega)


@pytest.mark.parametrize("fn", ALL_FUNCTIONS)
@pytest.mark.parametrize("zeta", [-0.1, 1.0, 1.5, np.nan])
def test_bad_zeta_is_rejected(fn, zeta):
    with pytest.raises(ValueError, match=r"zeta.*\[0, 1\)"):
        fn(1.0, zeta)


@pytest.mark.parametrize("fn", [ei, ei2hump, ei3hump, si])
@pytest.mark.parametrize("vtol", [0.0, 1.0, -0.05, 2.0])
def test_bad_vtol_is_rejected(fn, vtol):
    with pytest.raises(ValueError, match=r"vtol.*\(0, 1\)"):
        fn(1.0, 0.0, vtol)


def test_analysis_rejects_bad_input():
    with pytest.raises(ValueError, match="omega"):
        residual_vibration(zv(1.0), -1.0)
    with pytest.raises(ValueError, match="zeta"):
        residual_vibration(zv(1.0), 1.0, 1.0)
    with pytest.raises(ValueError, match="vtol"):
        insensitivity(zv(1.0), 1.0, 0.0, 1.5)
    with pytest.raises(ValueError, match="n must"):
        zvdn(1.0, 0.0, -1)
    with pytest.raises(TypeError):
        zv(1.0, zeta=0.0, damping=0.1)  # type: ignore[call-arg]


def test_ei_family_error_type_is_a_value_error():
    assert issubclass(InfeasibleShaperError, ValueError)
    assert shapers.InfeasibleShaperError is InfeasibleShaperError


# --------------------------------------------------------------------------- properties


@settings(max_examples=40, deadline=None)
@given(
    omega=st.floats(0.05, 200.0),
    zeta=st.floats(0.0, 0.9),
    n=st.integers(0, 3),
)
def test_zvdn_property(omega, zeta, n):
    s = zvdn(omega, zeta, n)
    assert s.dc_gain == pytest.approx(1.0, abs=1e-12)
    assert np.all(np.diff(s.times) > 0) and s.times[0] == 0.0
    assert residual_vibration(s, omega, zeta) < 1e-10


@settings(max_examples=25, deadline=None)
@given(
    w1=st.floats(0.2, 20.0),
    w2=st.floats(0.2, 20.0),
    probe=st.floats(0.1, 30.0),
    zeta=st.floats(0.0, 0.5),
)
def test_convolution_multiplies_residuals(w1, w2, probe, zeta):
    a, b = zv(w1, zeta), mzv(w2, zeta)
    assert residual_vibration(a * b, probe, zeta) == pytest.approx(
        residual_vibration(a, probe, zeta) * residual_vibration(b, probe, zeta), abs=1e-12
    )
    assert (a * b).dc_gain == pytest.approx(1.0, abs=1e-12)


def test_docstring_examples_run():
    import doctest

    from baselines import multi_input, reference_commands

    for module in (shapers, multi_input, reference_commands):
        result = doctest.testmod(module)
        assert result.attempted > 0 and result.failed == 0, module.__name__


@pytest.mark.parametrize("omega", ["3", b"3", True, np.bool_(True), None, [3.0]])
def test_a_frequency_must_be_a_real_number_not_a_string_or_a_bool(omega):
    with pytest.raises(ValueError, match="omega must be a finite number > 0"):
        shapers.zv(omega, 0.0)
    assert shapers.zv(np.float32(3.0), 0.0).times[-1] == pytest.approx(math.pi / 3.0)
