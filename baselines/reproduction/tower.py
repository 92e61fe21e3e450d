"""Sec. IV-C: the rotating tower crane, base travel across the jib, MI-ZV slewing (Figs. 10-12).

``TowerCrane-v0`` with the paper's configuration (l = 1.245 m, r = 0.8 m, the
jib along +x) moves its base 1 m along +y, perpendicular to the jib: the
unshaped move excites tangential swing only; MI-ZV slews the jib to cancel
it, and the slewing's centripetal effects leave a small radial swing. Run
with the ideal drive (the required claims) and the realistic one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from baselines import plots
from baselines import policies as P
from baselines.evaluation import TOWER_ID, make_env
from baselines.reproduction.claims import Claim, pct
from baselines.reproduction.episodes import (
    PAPER_TOWER_HZ,
    TOWER_DISTANCE,
    EpisodeTrace,
    Recorder,
    Runs,
)

__all__ = ["TowerRuns", "claims", "figures", "run_tower"]

FloatArray = NDArray[np.float64]


def _sample(u: Any) -> dict[str, float]:
    m = u.model
    radial, tangential, _, _ = m.jib_frame_swing()
    a_radial, a_tangential = u.swing_amplitudes()
    bx, by = m.base_position
    return {
        "radial": radial,
        "tangential": tangential,
        "radial_amplitude": a_radial,
        "tangential_amplitude": a_tangential,
        "base_x": bx,
        "base_y": by,
        "slew": m.slew_angle,
    }


def _command(u: Any) -> dict[str, float]:
    d = u.model.drives
    return {"base_x": d["base_x"].command, "base_y": d["base_y"].command, "slew": d["slew"].command}


def _oscillation_frequency(t: FloatArray, y: FloatArray, after: float) -> float:
    """Frequency (Hz) of an oscillation from its zero crossings after ``after`` s."""
    keep = t > after
    tt, yy = t[keep], y[keep]
    idx = np.flatnonzero(np.sign(yy[:-1]) * np.sign(yy[1:]) < 0)
    if idx.size < 3:
        return math.nan
    crossings = tt[idx] - yy[idx] * (tt[idx + 1] - tt[idx]) / (yy[idx + 1] - yy[idx])
    return float((crossings.size - 1) / (2.0 * (crossings[-1] - crossings[0])))


@dataclass(frozen=True)
class TowerRuns(Runs):
    """The tower episodes, per drive.

    Attributes
    ----------
    traces : dict of str to EpisodeTrace
        ``"<drive>.unshaped"`` and ``"<drive>.mi_zv"`` per drive.
    models : dict of str to ModalModel
        The nominal modal model of each drive's env.
    drives : tuple of str
        ``"ideal"`` first, then ``"realistic"`` if run.
    """

    models: dict[str, Any]
    drives: tuple[str, ...]


def run_tower(drives: Sequence[str]) -> TowerRuns:
    """Run the tower crane unshaped and with MI-ZV for each drive (``"ideal"``, ``"realistic"``)."""
    move = {"base_distance": TOWER_DISTANCE, "base_direction": 0.5 * math.pi}
    record = Recorder(move, _sample, _command)

    traces: dict[str, EpisodeTrace] = {}
    models: dict[str, Any] = {}
    for drive in drives:
        env = make_env(
            TOWER_ID,
            cable_length=1.245,
            trolley_radius=0.8,
            slew_angle=0.0,
            actuated=("slew",),
            ideal_drive=drive == "ideal",
        )
        models[drive] = env.unwrapped.modal_model()
        unshaped = record(env, P.unshaped_policy(env))
        mizv = record(env, P.mi_zv_policy(env, ("base_x", "base_y"), "slew"))
        traces[f"{drive}.unshaped"], traces[f"{drive}.mi_zv"] = unshaped, mizv
    return TowerRuns(traces, models, tuple(drives))


def claims(runs: TowerRuns) -> list[Claim]:
    """Sec. IV-C's frequency, and per drive Fig. 12's tangential, radial and total swing."""
    drives = runs.drives
    found: list[Claim] = []
    for drive in drives:
        model = runs.models[drive]
        unshaped, mizv = runs.traces[f"{drive}.unshaped"], runs.traces[f"{drive}.mi_zv"]
        mu, mm = unshaped.metrics, mizv.metrics
        tang_u, rad_u = float(mu["residual_swing_tangential"]), float(mu["residual_swing_radial"])
        tang_m, rad_m = float(mm["residual_swing_tangential"]), float(mm["residual_swing_radial"])
        tot_u, tot_m = float(mu["residual_swing"]), float(mm["residual_swing"])
        peak_rad_u = float(mu["peak_swing_radial"])
        label = f"{drive} drive"
        acc = drive == "ideal"
        deg = math.degrees
        if drive == drives[0]:
            f_sim = _oscillation_frequency(
                unshaped.time, unshaped.signals["tangential"], float(mu["move_time"])
            )
            f_model = float(model.frequencies_hz[1])
            found.append(
                Claim(
                    "tower.frequency",
                    "Sec. IV-C",
                    f"The natural frequency is approximately {PAPER_TOWER_HZ} Hz with "
                    "l = 1.245 m, r = 0.8 m.",
                    f"{f_sim:.3f} Hz ({f_sim:.4f} Hz from the zero crossings of the free "
                    f"tangential swing; modal model sqrt(g/l)/2 pi = {f_model:.4f} Hz): the "
                    "paper's figure does not follow from l = 1.245 m",
                    f"within 10 % of {PAPER_TOWER_HZ} Hz",
                    abs(f_sim - PAPER_TOWER_HZ) < 0.1 * PAPER_TOWER_HZ,
                    f_sim,
                )
            )
        found.append(
            Claim(
                f"fig12.{drive}.tangential_only",
                "Fig. 12, Sec. IV-C",
                "Base motion exactly perpendicular to the jib excites tangential (beta) "
                "vibration and no radial vibration.",
                f"{label}, unshaped: residual tangential {deg(tang_u):.3g} deg, radial "
                f"{deg(rad_u):.2g} deg (peak {deg(peak_rad_u):.2g} deg)",
                "radial peak < 0.1 % of the tangential residual",
                tang_u > 0.0 and peak_rad_u < 1e-3 * tang_u,
                peak_rad_u,
                required=acc,
            )
        )
        removed = 1.0 - tang_m / tang_u
        found.append(
            Claim(
                f"fig12.{drive}.tangential_removed",
                "Fig. 12, Sec. IV-C",
                "MI-ZV, slewing the jib, eliminates the tangential vibration the base excites.",
                f"{label}: tangential residual {deg(tang_u):.3g} -> {deg(tang_m):.2g} deg, "
                f"{pct(removed)} removed",
                ">= 95 % removed",
                removed >= 0.95,
                removed,
                required=acc,
            )
        )
        found.append(
            Claim(
                f"fig12.{drive}.radial_small",
                "Fig. 12, Sec. IV-C",
                "The centripetal effects of rotating the jib excite a small radial vibration.",
                f"{label}: radial residual {deg(rad_m):.3g} deg ({pct(rad_m / tang_u)} of the "
                "unshaped tangential residual)",
                "> 0 and < 10 % of the unshaped residual",
                0.0 < rad_m < 0.1 * tang_u,
                rad_m,
                required=acc,
            )
        )
        reduced = 1.0 - tot_m / tot_u
        found.append(
            Claim(
                f"fig12.{drive}.total",
                "Fig. 12, Sec. IV-C",
                "Despite the radial vibration, the total vibration is dramatically reduced.",
                f"{label}: total residual {deg(tot_u):.3g} -> {deg(tot_m):.3g} deg, "
                f"{pct(reduced)} less",
                ">= 90 % less",
                reduced >= 0.9,
                reduced,
                required=acc,
            )
        )
    return found


def figures(runs: TowerRuns, out: Path) -> list[Path]:
    """Write Figs. 11 and 12 (the first drive's episodes) into ``out``; return their paths."""
    drive = runs.drives[0]
    tu, tm = runs.traces[f"{drive}.unshaped"], runs.traces[f"{drive}.mi_zv"]
    return [
        plots.save_figure(
            plots.figure_tower_commands(tu, tm, drive), out / "fig11_tower_commands.png"
        ),
        plots.save_figure(plots.figure_tower_responses(tu, tm), out / "fig12_tower_responses.png"),
    ]
