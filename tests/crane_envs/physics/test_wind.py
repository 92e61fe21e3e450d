"""Wind: the turbulence spectra and the synthesized series, against the analytic spectra.

Run with ``-s`` to see the measured figures. The PSD is Welch's estimate
(scipy.signal.welch) of many synthesized episodes, compared per octave band
from 0.05 to 2 Hz with the analytic spectrum's mean over the band.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, signal

from crane_envs.physics.wind import (
    FULL_SIZE,
    LABORATORY,
    SPECTRA,
    WindSpec,
    dryden_spectrum,
    kaimal_spectrum,
    wind_series,
)

BANDS = [(0.05 * 2**k, 0.05 * 2 ** (k + 1)) for k in range(6)]
"""Octave bands from 0.05 Hz; the last, 1.6 to 3.2 Hz, covers 2 Hz."""


@pytest.mark.parametrize("spectrum", [kaimal_spectrum, dryden_spectrum])
@pytest.mark.parametrize(("mean", "length"), [(3.0, 8.5), (8.0, 57.0)])
def test_each_spectrum_integrates_to_the_variance(spectrum, mean, length):
    sigma = 0.15 * mean
    total, _ = integrate.quad(lambda f: spectrum(f, sigma, length, mean), 0.0, np.inf, limit=200)
    assert total == pytest.approx(sigma**2, rel=1e-6)


def test_the_spectra_have_their_textbook_forms():
    # Kaimal: S f / sigma^2 = 4 n / (1 + 6 n)^(5/3), n = f L / U (IEC 61400-1, Annex B)
    f, sigma, length, mean = 0.3, 1.2, 57.0, 8.0
    n = f * length / mean
    assert kaimal_spectrum(f, sigma, length, mean) * f / sigma**2 == pytest.approx(
        4.0 * n / (1.0 + 6.0 * n) ** (5.0 / 3.0)
    )
    # Dryden: one-sided in Hz, 4 sigma^2 L/U / (1 + (2 pi f L / U)^2)
    assert dryden_spectrum(f, sigma, length, mean) == pytest.approx(
        4.0 * sigma**2 * (length / mean) / (1.0 + (2.0 * math.pi * f * length / mean) ** 2)
    )


@pytest.mark.parametrize("turbulence", sorted(SPECTRA))
@pytest.mark.parametrize(("mean", "length"), [(3.0, 8.5), (8.0, 57.0)])
def test_synthesized_turbulence_has_the_spectrum_and_the_variance(turbulence, mean, length):
    spec = WindSpec(mean, 0.0, turbulence, 0.15, length)
    rng = np.random.default_rng(2026)
    dt, duration = 0.02, 200.0
    episodes = np.array([wind_series(spec, duration, dt, rng) for _ in range(100)]) - mean
    sigma2 = (0.15 * mean) ** 2
    variance = float(episodes.var())
    f, psd = signal.welch(episodes, fs=1.0 / dt, nperseg=episodes.shape[1], axis=1)
    psd = psd.mean(axis=0)
    errors = []
    for lo, hi in BANDS:
        inside = (f >= lo) & (f < hi)
        measured = np.trapezoid(psd[inside], f[inside]) / (f[inside][-1] - f[inside][0])
        fine = np.linspace(lo, hi, 2001)
        analytic = np.trapezoid(SPECTRA[turbulence](fine, math.sqrt(sigma2), length, mean), fine)
        errors.append(measured / (analytic / (hi - lo)) - 1.0)
    print(
        f"{turbulence} U={mean} L={length}: variance {variance / sigma2:.3f} of the target; "
        "octave bands from 0.05 Hz: " + " ".join(f"{100 * e:+.1f} %" for e in errors)
    )
    assert abs(variance / sigma2 - 1.0) < 0.05
    assert max(abs(e) for e in errors) < 0.10


def test_a_series_is_reproducible_from_its_seed_and_differs_between_seeds():
    spec = WindSpec(5.0, 0.0, "kaimal", 0.2, 20.0)
    a = wind_series(spec, 20.0, 0.02, np.random.default_rng(1))
    b = wind_series(spec, 20.0, 0.02, np.random.default_rng(1))
    c = wind_series(spec, 20.0, 0.02, np.random.default_rng(2))
    assert a.tobytes() == b.tobytes() and a.tobytes() != c.tobytes()
    assert a.size == 1002 and np.all(np.isfinite(a))


def test_calm_and_steady_winds_are_constant():
    assert not wind_series(WindSpec(), 1.0, 0.02, np.random.default_rng(0)).any()
    steady = wind_series(WindSpec(4.0), 1.0, 0.02, np.random.default_rng(0))
    assert np.all(steady == 4.0)


def test_the_drag_scales():
    assert LABORATORY.payload_area == 0.01 and FULL_SIZE.payload_area == 4.0
    spec = WindSpec(10.0)
    assert spec.drag_factor == pytest.approx(0.5 * 1.225 * 1.05 * 0.01)
    assert WindSpec(0.0).calm and WindSpec(5.0, payload_area=0.0).calm and not spec.calm


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"mean_speed": -1.0}, "wind_speed"),
        ({"mean_speed": math.nan}, "wind_speed"),
        ({"mean_speed": 61.0}, "wind_speed"),
        ({"intensity": 1.5}, "turbulence_intensity"),
        ({"length_scale": 0.0}, "turbulence_length_scale"),
        ({"payload_area": -0.1}, "payload_area"),
        ({"drag_coefficient": math.inf}, "drag_coefficient"),
        ({"air_density": 0.0}, "air_density"),
        ({"direction": "north"}, "wind_direction"),
        ({"turbulence": "von_karman"}, "turbulence"),
    ],
)
def test_bad_wind_arguments_name_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=name):
        WindSpec(**kwargs)
