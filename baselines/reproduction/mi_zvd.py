"""Sec. V: MI-ZVD on the two-mass model, at the design frequency and at -20 % (Figs. 13-15).

With ``u1`` limited to the ZV command, ``u2`` adds a negative pulse so that
``u1 + u2`` is the robust ZVD command; the claims are measured on the
two-mass episodes of :func:`baselines.reproduction.two_mass.run_two_mass`
(``design.*`` at the design frequency, ``error.*`` on the plant 20 % lower in
frequency, with the nominal policies).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from baselines import multi_input as mi
from baselines import plots
from baselines.reference_commands import shape_samples
from baselines.reproduction.claims import Claim, num, pct
from baselines.reproduction.episodes import FREQUENCY_ERROR
from baselines.reproduction.two_mass import TwoMassRuns
from baselines.shapers import Shaper, residual_vibration, zv, zvd

__all__ = ["claims", "figures"]


def claims(runs: TwoMassRuns) -> list[Claim]:
    """Figs. 13-15: u1 + u2 is ZVD; no vibration at the design frequency; robust at -20 %."""
    traces, residual, w, z = runs.traces, runs.residual, runs.omega, runs.zeta
    period, fmax = runs.period, runs.max_force
    base = residual("design.unshaped")
    r_zv = residual("design.zv") / base
    found: list[Claim] = []
    # ---- Fig. 13: MI-ZVD commands
    td = traces["design.mi_zvd"]
    r1d = td.references[:, 0]
    zvd_cmd = shape_samples(r1d, td.dt, zvd(w, z), extend="zero")[: r1d.size]
    gap13 = float(np.max(np.abs(td.commands["u1"] + td.commands["u2"] - zvd_cmd)))
    pulse = Shaper([-0.25, 0.25], [0.0, period])
    pulse_cmd = shape_samples(r1d, td.dt, pulse, extend="zero")[: r1d.size]
    gap_pulse = float(np.max(np.abs(td.commands["u2"] - pulse_cmd)))
    found.append(
        Claim(
            "fig13.sum",
            "Fig. 13, Sec. V",
            "With u1 limited to the ZV command, a negative pulse in u2 makes u_s = u1 + u2 "
            "the robust ZVD command.",
            f"largest |u1 + u2 - ZVD * r| = {gap13:.2g} N; u2 is the reference convolved "
            f"with the pulse -1/4 from 0 to T (largest gap {gap_pulse:.2g} N)",
            "both < 1e-6 F",
            gap13 < 1e-6 * fmax and gap_pulse < 1e-6 * fmax,
            gap13,
        )
    )
    # ---- Figs. 14-15
    r14 = residual("design.mi_zvd") / base
    found.append(
        Claim(
            "fig14.mi_zvd",
            "Fig. 14, Sec. V",
            "At the design frequency the MI-ZVD command leaves zero vibration.",
            f"{pct(r14)} of the unshaped residual vibration of x2 (ZV on u1: {pct(r_zv)})",
            "< 1 %",
            r14 < 0.01,
            r14,
            required=True,
        )
    )
    zv_err, zvd_err = residual("error.zv"), residual("error.mi_zvd")
    r15 = zvd_err / zv_err
    w_err = w * (1.0 + FREQUENCY_ERROR)
    theory = float(residual_vibration(zvd(w, z), w_err) / residual_vibration(zv(w, z), w_err))
    base_err = residual("error.unshaped")
    found.append(
        Claim(
            "fig15.robust",
            "Fig. 15, Sec. V",
            "With a -20 % error in the natural frequency the MI-ZVD vibration stays well "
            "below the ZV-shaped case's.",
            f"MI-ZVD leaves {num(r15, 3)} of the ZV-shaped residual (linear theory "
            f"{num(theory, 3)}); of the unshaped: ZV {pct(zv_err / base_err)}, MI-ZVD "
            f"{pct(zvd_err / base_err)}",
            "<= 0.4",
            r15 <= 0.4,
            r15,
            required=True,
        )
    )
    return found


def figures(runs: TwoMassRuns, out: Path) -> list[Path]:
    """Write Figs. 13, 14 and 15 into ``out``; return their paths."""
    dt = runs.traces["fig7.mi_zv"].dt
    shaper = mi.mi_zvd(runs.model, "u1", "u2")
    written = [
        plots.save_figure(
            plots.figure_mi_zvd_commands(shaper, dt, runs.traces["design.mi_zvd"]),
            out / "fig13_mi_zvd_commands.png",
        )
    ]
    for prefix, name, title in (
        ("design", "fig14_mi_zvd_design.png", "Fig. 14: design frequency"),
        ("error", "fig15_mi_zvd_error.png", "Fig. 15: -20 % frequency error"),
    ):
        traces = {k: runs.traces[f"{prefix}.{k}"] for k in ("unshaped", "zv", "mi_zvd")}
        written.append(plots.save_figure(plots.figure_mi_zvd_responses(traces, title), out / name))
    return written
