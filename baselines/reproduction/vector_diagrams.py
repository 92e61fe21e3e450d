"""Secs. I-III: a ZV-shaped command, single- and multi-input vector diagrams (Figs. 1-5).

The claims are measured on the two-mass episodes of
:func:`baselines.reproduction.two_mass.run_two_mass` (ZV on ``u1``, the
sequences of Figs. 2-3, the unity-magnitude MI-ZV of Fig. 5) and on the
vector diagrams of :mod:`baselines.shapers` and :mod:`baselines.multi_input`
designed from the env's modal model; the figures are drawn from the shaper
library (they are not time responses).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from baselines import multi_input as mi
from baselines import plots
from baselines.reproduction.claims import Claim, num, pct
from baselines.reproduction.two_mass import TwoMassRuns
from baselines.shapers import Shaper, zv

__all__ = ["claims", "figures"]


def _sign_normalized(model: Any) -> Any:
    """Return the model with the modal coordinate's sign flipped if the first gain is negative.

    The sign of a modal coordinate is a convention; drawing the vector
    diagram with the first input's vector pointing outward, as the paper
    does, needs a positive first gain (the two-mass model's deflection
    x2 - x1 - L0 has gain -1/M1 for u1).
    """
    from crane_envs.modal import ModalModel

    g = np.asarray(model.input_gains, dtype=float)
    if g[0, 0] >= 0:
        return model
    return ModalModel(
        model.frequencies, model.damping_ratios, -g, model.input_names, model.mode_names
    )


def _unity_magnitude(runs: TwoMassRuns) -> mi.MultiInputShaper:
    """Return the unity-magnitude MI-ZV of Fig. 5: 1 at 0 on u1, -1 and 1 at T/6, T/3 on u2."""
    return mi.MultiInputShaper({"u1": Shaper([1.0], [0.0]), "u2": runs.um})


def claims(runs: TwoMassRuns) -> list[Claim]:
    """Figs. 1-5: ZV, the resultant as residual vibration, MI-ZV and UM MI-ZV vector diagrams."""
    residual, model, w, z = runs.residual, runs.model, runs.omega, runs.zeta
    res, t3 = runs.resultant, runs.t3
    base = residual("design.unshaped")
    found: list[Claim] = []
    # ---- Fig. 1: a ZV-shaped command does not excite the mode
    r_zv = residual("design.zv") / base
    found.append(
        Claim(
            "fig1.zv",
            "Fig. 1, Sec. I",
            "A command convolved with a ZV shaper excites no vibration at the design frequency.",
            f"ZV-shaped u1 (two-mass, 1 Hz): {pct(r_zv)} of the unshaped residual vibration of x2",
            "< 1 %",
            r_zv < 0.01,
            r_zv,
        )
    )
    # ---- Figs. 2-3: the resultant's length is the residual vibration
    r_a = residual("design.sequence_a") / base
    err_a = abs(r_a - abs(res)) / abs(res)
    found.append(
        Claim(
            "fig3.resultant",
            "Figs. 2-3, Sec. II",
            "The length of the vectors' resultant, A_R, is the residual vibration of the "
            "impulse sequence.",
            f"impulses 0.6, 0.4 at 0, T/4: |A_R| = {num(abs(res))}; the env leaves "
            f"{num(r_a)} of the unshaped residual ({pct(err_a)} apart)",
            "within 1 % of |A_R|",
            err_a < 0.01,
            err_a,
        )
    )
    r_b = residual("design.sequence_b") / base
    found.append(
        Claim(
            "fig3.opposite",
            "Fig. 3, Sec. II",
            "A third vector placed opposite A_R makes the sequence excite zero vibration.",
            f"third impulse {num(abs(res))} at {num(t3)} s (angle of A_R + 180 deg), "
            f"sequence normalized to sum 1: {pct(r_b)} of the unshaped residual",
            "< 1 %",
            r_b < 0.01,
            r_b,
        )
    )
    # ---- Fig. 4: MI-ZV vector diagram, designed on the env's modal model
    mizv = mi.mi_zv(model, "u1", "u2")
    drawn = _sign_normalized(model)
    d4 = mi.multi_input_vector_diagram(mizv, drawn)
    lengths = ", ".join(
        f"{v.label} = {v.amplitude:.3g} at {math.degrees(v.angle):.0f} deg" for v in d4.vectors
    )
    combined = mizv.combined(model)
    zv_ref = zv(w, z).scaled(float(model.input_gains[0, 0]))
    same = combined.n_impulses == zv_ref.n_impulses and bool(
        np.allclose(combined.amplitudes, zv_ref.amplitudes, rtol=0, atol=1e-12)
        and np.allclose(combined.times, zv_ref.times, rtol=0, atol=1e-12)
    )
    found.append(
        Claim(
            "fig4.diagram",
            "Fig. 4, Sec. III",
            "1A1 = 1 at 0, 2A1 = -0.5 at 0 and 2A2 = 0.5 at wt = pi sum to zero; together "
            "they mimic a ZV shaper (MI-ZV).",
            f"MI-ZV from the two-mass modal model: {lengths}; |A_R| = {abs(d4.resultant):.2g}; "
            f"combined sequence {'equals' if same else 'differs from'} ZV",
            "|A_R| < 1e-9 and combined = ZV",
            abs(d4.resultant) < 1e-9 and same,
            abs(d4.resultant),
        )
    )
    # ---- Fig. 5: unity-magnitude multi-input shaper
    um_shaper = _unity_magnitude(runs)
    d5 = mi.multi_input_vector_diagram(um_shaper, drawn)
    r_um = residual("design.um_mi_zv") / base
    unity = all(abs(abs(v.amplitude) - 1.0) < 1e-12 for v in d5.vectors)
    found.append(
        Claim(
            "fig5.um",
            "Fig. 5, Sec. III",
            "Unity-magnitude vectors can sum to zero too (a UM-ZV made of both inputs).",
            f"1A1 = 1 at 0, 2A1 = -1 at T/6, 2A2 = 1 at T/3: |A_R| = "
            f"{abs(d5.resultant):.2g}; on the env {pct(r_um)} of the unshaped residual",
            "|A_R| < 1e-9 and < 1 % on the env",
            unity and abs(d5.resultant) < 1e-9 and r_um < 0.01,
            r_um,
        )
    )
    return found


def figures(runs: TwoMassRuns, out: Path) -> list[Path]:
    """Write Figs. 1, 2-3, 4 and 5 into ``out``; return their paths."""
    dt = runs.traces["fig7.mi_zv"].dt
    drawn = _sign_normalized(runs.model)
    return [
        plots.save_figure(
            plots.figure_shaping_process(runs.omega, runs.zeta, dt),
            out / "fig01_shaping_process.png",
        ),
        plots.save_figure(
            plots.figure_vector_diagrams(runs.sequence_a, runs.sequence_b, runs.omega),
            out / "fig02_03_vector_diagrams.png",
        ),
        plots.save_figure(
            plots.figure_multi_input_vector_diagram(
                mi.mi_zv(runs.model, "u1", "u2"), drawn, "Fig. 4: MI-ZV (two-mass model)"
            ),
            out / "fig04_mi_zv_vector_diagram.png",
        ),
        plots.save_figure(
            plots.figure_multi_input_vector_diagram(
                _unity_magnitude(runs), drawn, "Fig. 5: unity-magnitude MI-ZV"
            ),
            out / "fig05_um_mi_zv_vector_diagram.png",
        ),
    ]
