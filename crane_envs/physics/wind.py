r"""Wind on the payload: drag from the air velocity relative to it, and turbulent wind series.

Drag
----
The air pulls the payload with the quadratic drag

.. math::

    F = \tfrac12 \rho\, C_d A\, |v_{rel}|\, v_{rel}, \qquad v_{rel} = w - v_p ,

with :math:`w` the air's velocity, :math:`v_p` the payload's (absolute),
:math:`\rho` the air density, :math:`C_d` the drag coefficient and :math:`A`
the payload's frontal area. Two reference scales (:data:`LABORATORY`,
:data:`FULL_SIZE`) give the defaults; the envs take ``payload_area`` and
``drag_coefficient`` as arguments. The cable's own drag is neglected.

Turbulence
----------
A wind series is a mean speed :math:`U` plus a turbulent part :math:`u(t)`
with standard deviation :math:`\sigma_u = I\,U` (turbulence intensity
:math:`I`) and one of two one-sided power spectral densities (Hz), each with
:math:`\int_0^\infty S(f)\,df = \sigma_u^2`:

.. math::

    S_{Kaimal}(f) = \sigma_u^2\,\frac{4 L_u / U}{(1 + 6 f L_u / U)^{5/3}},
    \qquad
    S_{Dryden}(f) = \sigma_u^2\,\frac{4 L_u / U}{1 + (2\pi f L_u / U)^2},

the Kaimal spectrum of IEC 61400-1 (ed. 3, Annex B) and the Dryden spectrum
of MIL-F-8785C (longitudinal gusts), with integral length scale :math:`L_u`
(m). A series is synthesized by the spectral representation method
(Shinozuka & Deodatis 1991): :math:`u(t) = \sum_k \sqrt{2 S(f_k)\,\Delta f_k}\,
\cos(2\pi f_k t + \varphi_k)` over :data:`N_COMPONENTS` frequencies spaced
logarithmically from :math:`f_0 = 0.002\,U/L_u` (below it either spectrum
holds under 1 % of the variance) to the Nyquist frequency of the sampling,
with phases :math:`\varphi_k` drawn uniformly from the env's random
generator: the ensemble over episodes has the target spectrum, and the
target variance but for the tail above the Nyquist frequency (under 2 % for
the envs' wind at their control step); ``tests/crane_envs/physics/test_wind.py`` measures both.
The series is sampled at the control step and interpolated linearly within
it; the cosines are advanced by rotation (one complex product per component
and sample), compiled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import NDArray

from crane_envs.checks import real
from crane_envs.physics.jit import jit

__all__ = [
    "CALM",
    "DRAG_RELAXATION_LIMIT",
    "FULL_SIZE",
    "LABORATORY",
    "N_COMPONENTS",
    "SPECTRA",
    "DragScale",
    "WindSpec",
    "dryden_spectrum",
    "kaimal_spectrum",
    "wind_series",
]

FloatArray = NDArray[np.float64]

AIR_DENSITY = 1.225
"""Air density at sea level, 15 degC (kg/m^3)."""


@dataclass(frozen=True)
class DragScale:
    """The payload's frontal area (m^2) and drag coefficient at one scale."""

    payload_area: float
    drag_coefficient: float


LABORATORY = DragScale(payload_area=0.01, drag_coefficient=1.05)
"""A laboratory payload: a 0.1 m cube (frontal area 0.01 m^2, :math:`C_d` 1.05)."""

FULL_SIZE = DragScale(payload_area=4.0, drag_coefficient=1.2)
"""A full-size load: a 2 m x 2 m face (4 m^2, :math:`C_d` 1.2, a flat-faced box)."""

DRAG_RELAXATION_LIMIT = 0.5
r"""Largest drag coefficient per unit mass times the substep, :math:`k|v_{rel}|\,dt/m`.

The models integrate the drag explicitly, which is stable while the air
would take the payload's relative velocity away over more than a substep;
the coefficient is capped at this value over the substep, so that in a drag
that strong (a drag per unit mass times the relative speed above 250/s at 2
ms, far beyond real loads: a laboratory payload in a 60 m/s gale has 0.4/s)
the payload follows the air within a few substeps instead of diverging.
"""

N_COMPONENTS = 300
"""Number of frequency components of a synthesized series."""

F_MIN_SCALE = 0.002
"""The synthesis's lowest frequency, in units of :math:`U/L_u` (Hz)."""


def kaimal_spectrum(f: FloatArray, sigma: float, length_scale: float, mean: float) -> FloatArray:
    """Kaimal one-sided spectrum (m^2/s^2 per Hz) at frequencies ``f`` (Hz), module notes."""
    t = length_scale / mean
    return sigma * sigma * 4.0 * t / (1.0 + 6.0 * f * t) ** (5.0 / 3.0)


def dryden_spectrum(f: FloatArray, sigma: float, length_scale: float, mean: float) -> FloatArray:
    """Dryden one-sided spectrum (m^2/s^2 per Hz) at frequencies ``f`` (Hz), module notes."""
    t = length_scale / mean
    return sigma * sigma * 4.0 * t / (1.0 + (2.0 * math.pi * f * t) ** 2)


SPECTRA = MappingProxyType({"kaimal": kaimal_spectrum, "dryden": dryden_spectrum})
"""The turbulence spectra by name."""


@dataclass(frozen=True)
class WindSpec:
    r"""A wind: mean speed, direction, turbulence and the payload's drag.

    Parameters
    ----------
    mean_speed : float
        Mean wind speed (m/s), in [0, 60].
    direction : float
        Direction the wind blows toward (rad, from +x; the planar crane
        takes only its x component, along the rail).
    turbulence : str
        ``"kaimal"``, ``"dryden"`` or ``"none"``.
    intensity : float
        Turbulence intensity :math:`I = \sigma_u / U`, in [0, 1].
    length_scale : float
        Integral length scale :math:`L_u` (m), in (0, 1000].
    payload_area : float
        Frontal area (m^2), in [0, 100].
    drag_coefficient : float
        Drag coefficient, in [0, 5].
    air_density : float
        kg/m^3, in (0, 2].
    """

    mean_speed: float = 0.0
    direction: float = 0.0
    turbulence: str = "none"
    intensity: float = 0.0
    length_scale: float = 10.0
    payload_area: float = LABORATORY.payload_area
    drag_coefficient: float = LABORATORY.drag_coefficient
    air_density: float = AIR_DENSITY

    def __post_init__(self) -> None:
        """Check every field (errors name the argument) and store floats."""
        checks = {
            "mean_speed": real("wind_speed", self.mean_speed, 0.0, 60.0, unit="m/s"),
            "direction": real("wind_direction", self.direction, -1e3, 1e3, unit="rad"),
            "intensity": real("turbulence_intensity", self.intensity, 0.0, 1.0),
            "length_scale": real(
                "turbulence_length_scale", self.length_scale, 0.0, 1e3, low_open=True, unit="m"
            ),
            "payload_area": real("payload_area", self.payload_area, 0.0, 100.0, unit="m^2"),
            "drag_coefficient": real("drag_coefficient", self.drag_coefficient, 0.0, 5.0),
            "air_density": real(
                "air_density", self.air_density, 0.0, 2.0, low_open=True, unit="kg/m^3"
            ),
        }
        for name, value in checks.items():
            object.__setattr__(self, name, value)
        if self.turbulence not in (*SPECTRA, "none"):
            raise ValueError(
                f"turbulence must be one of {[*SPECTRA, 'none']}, got {self.turbulence!r}"
            )

    @property
    def drag_factor(self) -> float:
        r"""The drag's :math:`\tfrac12 \rho C_d A` (kg/m)."""
        return 0.5 * self.air_density * self.drag_coefficient * self.payload_area

    @property
    def calm(self) -> bool:
        """Whether there is no wind at all (no mean speed, or no drag)."""
        return self.mean_speed == 0.0 or self.drag_factor == 0.0


CALM = WindSpec()
"""Calm air: no wind (and so no drag), a laboratory payload."""


@jit
def _synthesize(
    amplitude: FloatArray, omega_dt: FloatArray, phase: FloatArray, out: FloatArray
) -> None:
    r"""Add :math:`\sum_k a_k \cos(\omega_k t_j + \varphi_k)` to ``out[j]``, by rotation.

    Sample by sample: each sample's terms summed in four interleaved partial
    sums (components ``k = 0, 4, 8, ...``, ``1, 5, ...``, ...), so that the
    additions do not wait for each other; the components' rotations are
    independent, so the compiler runs them side by side (vector instructions).
    """
    n = amplitude.size
    c, s = np.cos(phase), np.sin(phase)
    rc, rs = np.cos(omega_dt), np.sin(omega_dt)
    head = n - n % 4
    for j in range(out.size):
        p0 = p1 = p2 = p3 = 0.0
        for k in range(0, head, 4):
            p0 += amplitude[k] * c[k]
            p1 += amplitude[k + 1] * c[k + 1]
            p2 += amplitude[k + 2] * c[k + 2]
            p3 += amplitude[k + 3] * c[k + 3]
        for k in range(head, n):
            p0 += amplitude[k] * c[k]
        out[j] += (p0 + p1) + (p2 + p3)
        for k in range(n):
            ck, sk = c[k], s[k]
            c[k] = ck * rc[k] - sk * rs[k]
            s[k] = ck * rs[k] + sk * rc[k]


def wind_series(spec: WindSpec, duration: float, dt: float, rng: np.random.Generator) -> FloatArray:
    """Wind speed along the spec's direction at ``t = 0, dt, 2 dt, ...`` up to ``duration`` (m/s).

    The mean speed plus, for a turbulent spec, a turbulent series
    synthesized from ``rng`` (see the module notes); ``duration / dt + 2``
    samples, so that a step can interpolate to its end.

    Parameters
    ----------
    spec : WindSpec
        The wind.
    duration : float
        Time span (s), > 0.
    dt : float
        Sampling step (s), > 0.
    rng : numpy.random.Generator
        Source of the random phases (one draw of :data:`N_COMPONENTS` values).
    """
    n = math.ceil(duration / dt) + 2
    speed = np.full(n, spec.mean_speed)
    if spec.turbulence == "none" or spec.intensity == 0.0 or spec.mean_speed == 0.0:
        return speed
    f_max = 0.5 / dt
    f_min = min(F_MIN_SCALE * spec.mean_speed / spec.length_scale, 0.1 * f_max)
    edges = np.geomspace(f_min, f_max, N_COMPONENTS + 1)
    f = np.sqrt(edges[:-1] * edges[1:])
    sigma = spec.intensity * spec.mean_speed
    with np.errstate(over="ignore", under="ignore"):  # a vanishing mean speed: S -> 0
        s = SPECTRA[spec.turbulence](f, sigma, spec.length_scale, spec.mean_speed)
    amplitude = np.sqrt(2.0 * s * np.diff(edges))
    phase = rng.uniform(0.0, 2.0 * math.pi, N_COMPONENTS)
    _synthesize(amplitude, 2.0 * math.pi * f * dt, phase, speed)
    return speed
