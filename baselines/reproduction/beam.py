"""Sec. IV-B: the beam-spring-mass model, unscaled against scaled MI-ZV (Fig. 9, eqs. 4-10).

A massless beam of length L carries a spring and a mass; its base
translates (``x1``) and the beam rotates (``theta``). Used as they are
(eqs. 4-5) the MI-ZV sequences excite more vibration than the unshaped
command; scaled by the inverse B-matrix entries with the DC-gain correction
(eq. 9) they cancel it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from baselines import multi_input as mi
from baselines import plots
from baselines import policies as P
from baselines.evaluation import make_env
from baselines.reproduction.claims import Claim, num, pct
from baselines.reproduction.episodes import BEAM_DISTANCE, BEAM_ID, Recorder, Runs, damped_period
from baselines.shapers import Shaper

__all__ = ["BeamRuns", "claims", "figures", "run_beam"]


def _sample(u: Any) -> dict[str, float]:
    m = u.model
    return {
        "x1": m.drives["x1"].position,
        "theta": m.drives["theta"].position,
        "end": m.beam_end,
        "x3": m.mass_position,
        "deflection": m.deflection[0],
        "amplitude": m.vibration_amplitude(),
    }


def _command(u: Any) -> dict[str, float]:
    d = u.model.drives
    return {"x1": d["x1"].command, "theta": d["theta"].command}


@dataclass(frozen=True)
class BeamRuns(Runs):
    """The beam episodes (ideal drives) and the design they ran.

    Attributes
    ----------
    traces : dict of str to EpisodeTrace
        ``"fig9.unshaped"``, ``"fig9.unscaled"`` (eq. 5's sequence on theta)
        and ``"fig9.scaled"`` (MI-ZV of the modal model, eq. 9).
    model : ModalModel
        The nominal modal model.
    length : float
        Beam length L (m).
    unscaled : Shaper
        Eq. 5's theta sequence, -0.5 and 0.5 half a period apart.
    """

    model: Any
    length: float
    unscaled: Shaper


def run_beam() -> BeamRuns:
    """Run the beam episodes of Fig. 9: unshaped, unscaled and scaled MI-ZV."""
    record = Recorder({"distance": BEAM_DISTANCE}, _sample, _command)
    env = make_env(BEAM_ID, ideal_drive=True)
    u = env.unwrapped
    model = u.modal_model()
    length = float(u.config.beam_length)
    period = damped_period(model)
    unscaled = Shaper([-0.5, 0.5], [0.0, period / 2])  # eq. 5, as drawn on Fig. 4
    policies = {
        "unshaped": P.unshaped_policy(env),
        "unscaled": P.ShapedCommandPolicy(env, {"theta": {"x1": unscaled}}, "unscaled MI-ZV"),
        "scaled": P.mi_zv_policy(env, "x1", "theta"),
    }
    traces = {f"fig9.{k}": record(env, p) for k, p in policies.items()}
    return BeamRuns(traces, model, length, unscaled)


def claims(runs: BeamRuns) -> list[Claim]:
    """Fig. 9 and eqs. 8-10: unscaled excites more, scaled cancels; DC gain one; -1/L."""
    traces, model, length, unscaled = runs.traces, runs.model, runs.length, runs.unscaled
    base = runs.residual("fig9.unshaped")
    r_un = runs.residual("fig9.unscaled") / base
    r_sc = runs.residual("fig9.scaled") / base
    found = [
        Claim(
            "fig9.unscaled",
            "Fig. 9, Sec. IV-B",
            "Used without scaling (eqs. 4-5), the multi-input sequences excite more vibration "
            "than the unshaped command.",
            f"unscaled MI-ZV leaves {num(r_un)} times the unshaped residual vibration "
            f"(linear theory 1 + L/(1 m) = {num(1 + length)}, L = {length:g} m)",
            "> 1",
            r_un > 1.0,
            r_un,
            required=True,
        ),
        Claim(
            "fig9.scaled",
            "Fig. 9, Sec. IV-B",
            "Scaled by the inverse B-matrix entries with the DC-gain correction (eq. 9), MI-ZV "
            "exhibits no residual oscillation.",
            f"{pct(r_sc)} of the unshaped residual vibration",
            "< 1 %",
            r_sc < 0.01,
            r_sc,
            required=True,
        ),
    ]
    design = mi.mi_zv(model, "x1", "theta")
    s_x1, s_th = design["x1"], design["theta"]
    sums = s_x1.dc_gain + s_th.dc_gain
    tr = traces["fig9.scaled"]
    moved = (tr.signals["end"][-1] - tr.signals["end"][0]) / BEAM_DISTANCE
    theta_end = float(tr.signals["theta"][-1])
    expect = np.array([0.5, -0.5]) / length
    eq9 = bool(np.allclose(s_th.amplitudes, expect, rtol=0, atol=1e-12))
    found.append(
        Claim(
            "eq9.dc_gain",
            "Eqs. 8-9, Sec. IV-B",
            "After the correction the impulses sum to one: the shaping has a DC gain of one.",
            f"x1: {num(s_x1.dc_gain)}; theta: {', '.join(num(a) for a in s_th.amplitudes)} "
            f"rad/m (eq. 9: 0.5/L, -0.5/L), sum {num(s_th.dc_gain)}; total {num(sums)}; on "
            f"the env the beam end, where the mass comes to rest, moves {moved:.9f} of the "
            f"x1 move and theta returns to {theta_end:.2g} rad",
            "|sum - 1| < 1e-9, |move - 1| < 1e-6",
            abs(sums - 1.0) < 1e-9 and abs(moved - 1.0) < 1e-6 and eq9,
            sums,
            required=True,
        )
    )
    ratio = float(model.input_gains[0, 0] / model.input_gains[0, 1])
    scale = float(s_th.amplitudes[0] / unscaled.amplitudes[0])
    found.append(
        Claim(
            "eq10.ratio",
            "Eq. 10, Sec. IV-B",
            "For two inputs the theta sequence is scaled by B(2,1)/B(2,2) = -1/L.",
            f"gains of the env's modal model: x1 {num(model.input_gains[0, 0])}, theta "
            f"{num(model.input_gains[0, 1])} m/rad; ratio {num(ratio)}; the designed theta "
            f"sequence is {num(scale)} times eq. 5's (-1/L = {num(-1 / length)})",
            "both equal -1/L",
            abs(ratio + 1 / length) < 1e-12 and abs(scale + 1 / length) < 1e-12,
            ratio,
        )
    )
    return found


def figures(runs: BeamRuns, out: Path) -> list[Path]:
    """Write Fig. 9 (commands, x3 and the spring deflection) into ``out``."""
    traces = {k: runs.traces[f"fig9.{k}"] for k in ("unshaped", "unscaled", "scaled")}
    fig = plots.figure_beam_scaling(traces, runs.length)
    return [plots.save_figure(fig, out / "fig09_beam_scaling.png")]
