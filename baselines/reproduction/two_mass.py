"""Sec. IV-A: the two-mass-spring-damper, and every episode run on it.

:func:`run_two_mass` runs the two-mass episodes of the reproduction once:
Fig. 7's (``u1`` follows its bang-coast-bang raw reference, ``u2``
compensates by MI-ZV), those of the impulse sequences of Secs. I-III (ZV and
the vector-diagram sequences on ``u1``, a unity-magnitude MI-ZV), MI-ZVD at
the design frequency and, on a plant 20 % lower in frequency, the nominal
policies of Sec. V. :func:`claims` checks Fig. 7's claims, :func:`figures`
draws it; :mod:`~baselines.reproduction.vector_diagrams` and
:mod:`~baselines.reproduction.mi_zvd` read the other runs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from baselines import plots
from baselines import policies as P
from baselines.evaluation import make_env
from baselines.reference_commands import shape_samples
from baselines.reproduction.claims import Claim, pct
from baselines.reproduction.episodes import (
    FREQUENCY_ERROR,
    TWO_MASS_DISTANCE,
    TWO_MASS_ID,
    EpisodeTrace,
    Recorder,
    Runs,
    damped_period,
)
from baselines.shapers import Shaper, zv

__all__ = ["TwoMassRuns", "claims", "figures", "run_two_mass"]


def _sample(u: Any) -> dict[str, float]:
    m, cfg = u.model, u.config
    x1, x2 = m.positions
    offset = cfg.mass1 / cfg.total_mass * cfg.rest_length
    return {
        "x1": x1,
        "x2": x2,
        "vibration": x2 - m.center_of_mass - offset,  # x2 about its rigid-body motion
        "amplitude": m.vibration_amplitude(),
    }


def _command(u: Any) -> dict[str, float]:
    f = u.model.forces
    return {"u1": f[0], "u2": f[1]}


@dataclass(frozen=True)
class TwoMassRuns(Runs):
    """The two-mass episodes and the designs they ran.

    Attributes
    ----------
    traces : dict of str to EpisodeTrace
        ``"fig7.unshaped"``, ``"fig7.mi_zv"`` (``u2`` driven); ``"design.<name>"``
        for ``unshaped``, ``zv``, ``mi_zvd``, ``sequence_a``, ``sequence_b``,
        ``um_mi_zv`` (both inputs driven); ``"error.<name>"`` for
        ``unshaped``, ``zv``, ``mi_zvd`` on the plant of Fig. 15.
    model : ModalModel
        The nominal modal model.
    omega, zeta : float
        Its mode (rad/s) and damping ratio.
    period : float
        Its damped period (s).
    sequence_a : Shaper
        Impulses 0.6 and 0.4 at 0 and T/4 (Figs. 2-3).
    resultant : complex
        Their resultant at ``omega``.
    t3 : float
        Time (s) of the third impulse, opposite the resultant.
    sequence_b : Shaper
        The three impulses, normalized to sum one (Sec. II).
    um : Shaper
        The ``u2`` sequence of the unity-magnitude MI-ZV (Fig. 5).
    max_force : float
        Largest force of each input (N).
    """

    model: Any
    omega: float
    zeta: float
    period: float
    sequence_a: Shaper
    resultant: complex
    t3: float
    sequence_b: Shaper
    um: Shaper
    max_force: float


def run_two_mass() -> TwoMassRuns:
    """Run every two-mass episode of the reproduction (see :class:`TwoMassRuns`)."""
    record = Recorder({"distance": TWO_MASS_DISTANCE}, _sample, _command)
    traces: dict[str, EpisodeTrace] = {}

    # Fig. 7: u1 cannot be shaped (it follows the raw reference), u2 compensates
    env7 = make_env(TWO_MASS_ID)  # actuated=("u2",)
    model = env7.unwrapped.modal_model()
    w, z = float(model.frequencies[0]), float(model.damping_ratios[0])
    period = damped_period(model)
    traces["fig7.unshaped"] = record(env7, P.unshaped_policy(env7))
    traces["fig7.mi_zv"] = record(env7, P.mi_zv_policy(env7, "u1", "u2"))

    # the other two-mass runs: both inputs driven by the policy
    env = make_env(TWO_MASS_ID, actuated=("u1", "u2"))
    seq_a = Shaper([0.6, 0.4], [0.0, period / 4])
    res = complex(0.6 + 0.4 * np.exp(1j * w * period / 4))
    t3 = (math.atan2(res.imag, res.real) + math.pi) % (2 * math.pi) / w
    seq_b = Shaper(np.array([0.6, 0.4, abs(res)]) / (1.0 + abs(res)), [0.0, period / 4, t3])
    um = Shaper([0.0, -1.0, 1.0], [0.0, period / 6, period / 3])
    policies = {
        "unshaped": P.unshaped_policy(env),
        "zv": P.shaper_policy(env, "zv", inputs=("u1",)),
        "mi_zvd": P.mi_zvd_policy(env, "u1", "u2"),
        "sequence_a": P.ShapedCommandPolicy(env, {"u1": {"u1": seq_a}}, "two impulses"),
        "sequence_b": P.ShapedCommandPolicy(env, {"u1": {"u1": seq_b}}, "three impulses"),
        "um_mi_zv": P.ShapedCommandPolicy(env, {"u2": {"u1": um}}, "UM MI-ZV"),
    }
    for name, pol in policies.items():
        traces[f"design.{name}"] = record(env, pol)
    # Fig. 15: the same policies, designed on the nominal model, on a plant 20 % softer in w
    plant = make_env(
        TWO_MASS_ID,
        actuated=("u1", "u2"),
        stiffness=env.unwrapped.config.stiffness * (1.0 + FREQUENCY_ERROR) ** 2,
    )
    for name in ("unshaped", "zv", "mi_zvd"):
        traces[f"error.{name}"] = record(plant, policies[name])
    return TwoMassRuns(
        traces,
        model,
        w,
        z,
        period,
        seq_a,
        res,
        t3,
        seq_b,
        um,
        float(env7.unwrapped.config.max_force),
    )


def claims(runs: TwoMassRuns) -> list[Claim]:
    """Fig. 7: u1 excites x2; with MI-ZV, u1 + u2 is ZV-shaped and the vibration is gone."""
    traces, w, z = runs.traces, runs.omega, runs.zeta
    found: list[Claim] = []
    t7u, t7 = traces["fig7.unshaped"], traces["fig7.mi_zv"]
    base7 = runs.residual("fig7.unshaped")
    found.append(
        Claim(
            "fig7.excites",
            "Fig. 7(b), Sec. IV-A",
            "A bang-coast-bang input from u1 excites significant vibration of x2.",
            f"residual vibration of x2 {1000 * base7:.3g} mm "
            f"({pct(base7 / TWO_MASS_DISTANCE)} of the {TWO_MASS_DISTANCE} m move)",
            "> 1 % of the move",
            base7 > 0.01 * TWO_MASS_DISTANCE,
            base7,
        )
    )
    fmax = runs.max_force
    r1 = t7.references[:, 0]
    n = r1.size
    zv_cmd = shape_samples(r1, t7.dt, zv(w, z), extend="zero")[:n]
    total = t7.commands["u1"] + t7.commands["u2"]
    gap7 = float(np.max(np.abs(total - zv_cmd)))
    found.append(
        Claim(
            "fig7.sum",
            "Fig. 7(a), Sec. IV-A",
            "u1 is unchanged and u1 + u2 is a properly shaped (ZV) command.",
            f"u1 follows the raw reference; largest |u1 + u2 - ZV * u1| = {gap7:.2g} N "
            f"(F = {fmax:g} N)",
            "< 1e-6 F",
            gap7 < 1e-6 * fmax and bool(np.array_equal(t7.commands["u1"], t7u.commands["u1"])),
            gap7,
            required=True,
        )
    )
    r7 = runs.residual("fig7.mi_zv") / base7
    found.append(
        Claim(
            "fig7.mi_zv",
            "Fig. 7(b), Sec. IV-A",
            "The MI-ZV command (u2 compensating) eliminates the residual vibration of x2.",
            f"{pct(r7)} of the unshaped residual vibration",
            "< 1 %",
            r7 < 0.01,
            r7,
            required=True,
        )
    )
    return found


def figures(runs: TwoMassRuns, out: Path) -> list[Path]:
    """Write Fig. 7 (commands and ``x2``, unshaped against MI-ZV) into ``out``."""
    fig = plots.figure_two_mass_mi_zv(runs.traces["fig7.unshaped"], runs.traces["fig7.mi_zv"])
    return [plots.save_figure(fig, out / "fig07_two_mass_mi_zv.png")]
