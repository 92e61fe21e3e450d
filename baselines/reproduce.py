r"""Reproduce the seed paper's figures and check its claims on the envs.

``crane-shaping-reproduce`` (also ``python -m baselines.reproduce``) runs,
in the registered envs, every time response of Vaughan & Singhose's
multi-input shaping paper (``shared/seeds/000_cc7eb0b4d60da1f4.txt``) and
writes into its output folder (default ``reproduction/``):

``claims.md``
    Each claim of the paper, the figure measured in our simulations, the
    criterion and *holds* / *does not hold* (also printed).
``fig01_shaping_process.png``
    A step convolved with a ZV shaper (seed Fig. 1).
``fig02_03_vector_diagrams.png``
    Single-input vector diagrams: two impulses and their resultant, then a
    third vector opposite it (Figs. 2-3).
``fig04_mi_zv_vector_diagram.png``, ``fig05_um_mi_zv_vector_diagram.png``
    Multi-input vector diagrams of MI-ZV and of a unity-magnitude MI-ZV
    (Figs. 4-5), negative impulses dashed.
``fig07_two_mass_mi_zv.png``
    Two-mass-spring-damper: a bang-coast-bang ``u1`` unshaped against MI-ZV
    with ``u2`` compensating; commands and ``x2`` (Fig. 7).
``fig09_beam_scaling.png``
    Beam-spring-mass: unshaped, unscaled MI-ZV (eqs. 4-5) and scaled MI-ZV
    (eq. 9) (Fig. 9).
``fig11_tower_commands.png``, ``fig12_tower_responses.png``
    Tower crane, l = 1.245 m, r = 0.8 m, base travel perpendicular to the
    jib: base and slew commands; tangential and radial swing, unshaped
    against MI-ZV (Figs. 11-12).
``fig13_mi_zvd_commands.png``, ``fig14_mi_zvd_design.png``, ``fig15_mi_zvd_error.png``
    MI-ZVD on the two-mass model: the commands, ``x2`` at the design
    frequency and at a -20 % frequency error (Figs. 13-15).

Every time response comes from an env (``gymnasium.make`` of a registered
id) driven by the policies of :mod:`baselines.policies` or by
:class:`~baselines.policies.ShapedCommandPolicy` with the paper's impulse
sequences; every shaper is designed from ``env.unwrapped.modal_model()`` of
the nominal plant. Only the illustrations of Figs. 1-5 and the step panel of
Fig. 13 are drawn from the shaper library alone (they are not time
responses of a system).

The plots need matplotlib (the ``plot`` extra); without it they are skipped
with a message and the claims are still checked and written. The command
prints its run time; it exits with status 1 if a claim of the issue's
acceptance list does not hold.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from baselines import multi_input as mi
from baselines import policies as P
from baselines.commands import shape_samples, step_command
from baselines.shapers import Shaper, residual_vibration, zv, zvd
from crane_envs.extras import entry_point

__all__ = [
    "BEAM_ID",
    "TOWER_ID",
    "TWO_MASS_ID",
    "Claim",
    "EpisodeTrace",
    "Reproduction",
    "claims_markdown",
    "claims_table",
    "main",
    "reproduce",
    "run_episode",
]

TWO_MASS_ID = "crane_envs/TwoMassSpringDamper-v0"
BEAM_ID = "crane_envs/BeamSpringMass-v0"
TOWER_ID = "crane_envs/TowerCrane-v0"

TWO_MASS_DISTANCE = 0.75
"""Move of the two-mass model (m): +2 N for 0.5 s, a 1 s coast, -2 N for 0.5 s.

Each bang lasts half the 1 s period and the bangs start 1.5 periods apart,
so the unshaped command excites the mode as much as a bang-coast-bang of
that force can."""

BEAM_DISTANCE = 0.25
"""Move of the beam's base (m): a 0.5 s velocity pulse at 0.5 m/s, half a period."""

TOWER_DISTANCE = 1.0
"""Base travel of the tower crane (m), along +y with the jib along +x."""

FREQUENCY_ERROR = -0.2
"""Frequency error of Fig. 15: the plant's stiffness is (1 - 0.2)^2 of the nominal."""

SEED_TOWER_HZ = 0.22
"""The seed's "approximately 0.22 Hz" for l = 1.245 m, r = 0.8 m (Sec. IV-C)."""

FloatArray = NDArray[np.float64]


def _make(env_id: str, **kwargs: Any) -> Any:
    import gymnasium as gym

    import crane_envs  # noqa: F401  (registers the ids)

    return gym.make(env_id, **kwargs)


# --------------------------------------------------------------------------- results


@dataclass(frozen=True)
class Claim:
    """One claim of the paper and what the envs say about it.

    Attributes
    ----------
    key : str
        Stable identifier (``"fig7.mi_zv"``).
    figure : str
        Where the paper makes the claim (``"Fig. 7"``, ``"Sec. IV-C"``).
    statement : str
        The claim, in the paper's words or close to them.
    measured : str
        What the envs give, with units.
    criterion : str
        The test applied to the measured value.
    holds : bool
        Whether the criterion is met.
    value : float
        The main measured number (the one the criterion tests).
    acceptance : bool
        Whether the claim is on the acceptance list of the issue.
    """

    key: str
    figure: str
    statement: str
    measured: str
    criterion: str
    holds: bool
    value: float
    acceptance: bool = False

    @property
    def verdict(self) -> str:
        """``"holds"`` or ``"does not hold"``."""
        return "holds" if self.holds else "does not hold"


@dataclass(frozen=True)
class EpisodeTrace:
    """One episode of an env: sampled states, held commands and the metrics.

    Attributes
    ----------
    time : ndarray, shape (n + 1,)
        Sample times (s): the reset, then the end of each control step.
    signals : dict of str to ndarray, shape (n + 1,)
        States sampled at ``time`` (SI units: m, rad).
    commands : dict of str to ndarray, shape (n,)
        Commands applied over ``[time[k], time[k + 1])`` (N, m/s, rad/s).
    references : ndarray, shape (n, k)
        The env's raw reference of every input over each step.
    metrics : dict
        The env's ``info["episode_metrics"]`` (m or rad, s).
    dt : float
        Control step (s).
    """

    time: FloatArray
    signals: dict[str, FloatArray]
    commands: dict[str, FloatArray]
    references: FloatArray
    metrics: dict[str, Any]
    dt: float

    @property
    def step_times(self) -> FloatArray:
        """Start time of each control step (s), for the held commands."""
        return self.time[:-1]


def run_episode(
    env: Any,
    policy: Any,
    *,
    options: Mapping[str, Any],
    sample: Callable[[Any], Mapping[str, float]],
    command: Callable[[Any], Mapping[str, float]],
    seed: int = 0,
) -> EpisodeTrace:
    """Run one episode of ``policy`` (SB3 ``predict`` API) and record it.

    Parameters
    ----------
    env : gymnasium.Env
        The env; ``sample`` and ``command`` read its unwrapped env.
    policy : object with ``predict``
        Called once per step, in order; its ``reset()`` is called first.
    options : mapping
        Reset options (the move).
    sample : callable
        ``sample(unwrapped_env) -> {name: value}``, read after the reset and
        after every step.
    command : callable
        ``command(unwrapped_env) -> {name: value}``, read after every step:
        the commands applied over that step.
    seed : int
        Reset seed.

    Returns
    -------
    EpisodeTrace
    """
    u = env.unwrapped
    policy.reset()
    obs, _ = env.reset(seed=seed, options=dict(options))
    times = [0.0]
    states = [dict(sample(u))]
    held: list[dict[str, float]] = []
    refs: list[FloatArray] = []
    start = np.ones(1, dtype=bool)
    while True:
        refs.append(np.asarray(u.raw_reference(), dtype=float))
        action, _ = policy.predict(obs, None, start, deterministic=True)
        start = np.zeros(1, dtype=bool)
        obs, _, terminated, truncated, info = env.step(action)
        times.append(float(u.time))
        states.append(dict(sample(u)))
        held.append(dict(command(u)))
        if terminated or truncated:
            break
    if info.get("termination_reason") is not None:
        raise RuntimeError(
            f"episode ended early ({info['termination_reason']}) at {u.time:.2f} s; "
            "the reproduction's moves must stay within the model's limits"
        )
    return EpisodeTrace(
        np.asarray(times),
        {k: np.array([s[k] for s in states]) for k in states[0]},
        {k: np.array([c[k] for c in held]) for k in held[0]},
        np.asarray(refs),
        dict(info["episode_metrics"]),
        float(u.control_dt),
    )


# --------------------------------------------------------------------------- probes


def _two_mass_sample(u: Any) -> dict[str, float]:
    m, cfg = u.model, u.config
    x1, x2 = m.positions
    offset = cfg.mass1 / cfg.total_mass * cfg.rest_length
    return {
        "x1": x1,
        "x2": x2,
        "vibration": x2 - m.center_of_mass - offset,  # x2 about its rigid-body motion
        "amplitude": m.vibration_amplitude(),
    }


def _two_mass_command(u: Any) -> dict[str, float]:
    f = u.model.forces
    return {"u1": f[0], "u2": f[1]}


def _beam_sample(u: Any) -> dict[str, float]:
    m = u.model
    return {
        "x1": m.drives["x1"].position,
        "theta": m.drives["theta"].position,
        "end": m.beam_end,
        "x3": m.mass_position,
        "deflection": m.deflection[0],
        "amplitude": m.vibration_amplitude(),
    }


def _beam_command(u: Any) -> dict[str, float]:
    d = u.model.drives
    return {"x1": d["x1"].command, "theta": d["theta"].command}


def _tower_sample(u: Any) -> dict[str, float]:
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


def _tower_command(u: Any) -> dict[str, float]:
    d = u.model.drives
    return {"base_x": d["base_x"].command, "base_y": d["base_y"].command, "slew": d["slew"].command}


# --------------------------------------------------------------------------- formatting


def _pct(x: float) -> str:
    return f"{100.0 * x:.3g} %"


def _num(x: float, digits: int = 4) -> str:
    return f"{x:.{digits}g}"


def _ratio(a: float, b: float) -> float:
    return a / b if b > 0.0 else math.inf


# --------------------------------------------------------------------------- sections


@dataclass
class _Section:
    claims: list[Claim]
    traces: dict[str, EpisodeTrace]
    data: dict[str, Any]


def _period(model: Any) -> float:
    return 2.0 * math.pi / float(model.damped_frequencies[0])


def _two_mass_section() -> _Section:
    """Figs. 1-5, 7 and 13-15: everything on the two-mass-spring-damper."""
    opts = {"distance": TWO_MASS_DISTANCE}
    claims: list[Claim] = []
    traces: dict[str, EpisodeTrace] = {}

    def run(env: Any, policy: Any) -> EpisodeTrace:
        return run_episode(
            env, policy, options=opts, sample=_two_mass_sample, command=_two_mass_command
        )

    # Fig. 7: u1 cannot be shaped (it follows the raw reference), u2 compensates
    env7 = _make(TWO_MASS_ID)  # actuated=("u2",)
    model = env7.unwrapped.modal_model()
    w, z = float(model.frequencies[0]), float(model.damping_ratios[0])
    period = _period(model)
    traces["fig7.unshaped"] = run(env7, P.unshaped_policy(env7))
    traces["fig7.mi_zv"] = run(env7, P.mi_zv_policy(env7, "u1", "u2"))

    # the other two-mass runs: both inputs driven by the policy
    env = _make(TWO_MASS_ID, actuated=("u1", "u2"))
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
        traces[f"design.{name}"] = run(env, pol)
    # Fig. 15: the same policies, designed on the nominal model, on a plant 20 % softer in w
    plant = _make(
        TWO_MASS_ID,
        actuated=("u1", "u2"),
        stiffness=env.unwrapped.config.stiffness * (1.0 + FREQUENCY_ERROR) ** 2,
    )
    for name in ("unshaped", "zv", "mi_zvd"):
        traces[f"error.{name}"] = run(plant, policies[name])

    def residual(key: str) -> float:
        return float(traces[key].metrics["residual_swing"])

    base = residual("design.unshaped")

    # ---- Fig. 1: a ZV-shaped command does not excite the mode
    r_zv = residual("design.zv") / base
    claims.append(
        Claim(
            "fig1.zv",
            "Fig. 1, Sec. I",
            "A command convolved with a ZV shaper excites no vibration at the design frequency.",
            f"ZV-shaped u1 (two-mass, 1 Hz): {_pct(r_zv)} of the unshaped residual vibration of x2",
            "< 1 %",
            r_zv < 0.01,
            r_zv,
        )
    )
    # ---- Figs. 2-3: the resultant's length is the residual vibration
    r_a = residual("design.sequence_a") / base
    err_a = abs(r_a - abs(res)) / abs(res)
    claims.append(
        Claim(
            "fig3.resultant",
            "Figs. 2-3, Sec. II",
            "The length of the vectors' resultant, A_R, is the residual vibration of the "
            "impulse sequence.",
            f"impulses 0.6, 0.4 at 0, T/4: |A_R| = {_num(abs(res))}; the env leaves "
            f"{_num(r_a)} of the unshaped residual ({_pct(err_a)} apart)",
            "within 1 % of |A_R|",
            err_a < 0.01,
            err_a,
        )
    )
    r_b = residual("design.sequence_b") / base
    claims.append(
        Claim(
            "fig3.opposite",
            "Fig. 3, Sec. II",
            "A third vector placed opposite A_R makes the sequence excite zero vibration.",
            f"third impulse {_num(abs(res))} at {_num(t3)} s (angle of A_R + 180 deg), "
            f"sequence normalized to sum 1: {_pct(r_b)} of the unshaped residual",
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
    claims.append(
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
    um_shaper = mi.MultiInputShaper({"u1": Shaper([1.0], [0.0]), "u2": um})
    d5 = mi.multi_input_vector_diagram(um_shaper, drawn)
    r_um = residual("design.um_mi_zv") / base
    unity = all(abs(abs(v.amplitude) - 1.0) < 1e-12 for v in d5.vectors)
    claims.append(
        Claim(
            "fig5.um",
            "Fig. 5, Sec. III",
            "Unity-magnitude vectors can sum to zero too (a UM-ZV made of both inputs).",
            f"1A1 = 1 at 0, 2A1 = -1 at T/6, 2A2 = 1 at T/3: |A_R| = "
            f"{abs(d5.resultant):.2g}; on the env {_pct(r_um)} of the unshaped residual",
            "|A_R| < 1e-9 and < 1 % on the env",
            unity and abs(d5.resultant) < 1e-9 and r_um < 0.01,
            r_um,
        )
    )
    # ---- Fig. 7
    t7u, t7 = traces["fig7.unshaped"], traces["fig7.mi_zv"]
    base7 = float(t7u.metrics["residual_swing"])
    claims.append(
        Claim(
            "fig7.excites",
            "Fig. 7(b), Sec. IV-A",
            "A bang-coast-bang input from u1 excites significant vibration of x2.",
            f"residual vibration of x2 {1000 * base7:.3g} mm "
            f"({_pct(base7 / TWO_MASS_DISTANCE)} of the {TWO_MASS_DISTANCE} m move)",
            "> 1 % of the move",
            base7 > 0.01 * TWO_MASS_DISTANCE,
            base7,
        )
    )
    fmax = float(env7.unwrapped.config.max_force)
    r1 = t7.references[:, 0]
    n = r1.size
    zv_cmd = shape_samples(r1, t7.dt, zv(w, z), extend="zero")[:n]
    total = t7.commands["u1"] + t7.commands["u2"]
    gap7 = float(np.max(np.abs(total - zv_cmd)))
    claims.append(
        Claim(
            "fig7.sum",
            "Fig. 7(a), Sec. IV-A",
            "u1 is unchanged and u1 + u2 is a properly shaped (ZV) command.",
            f"u1 follows the raw reference; largest |u1 + u2 - ZV * u1| = {gap7:.2g} N "
            f"(F = {fmax:g} N)",
            "< 1e-6 F",
            gap7 < 1e-6 * fmax and bool(np.array_equal(t7.commands["u1"], t7u.commands["u1"])),
            gap7,
            acceptance=True,
        )
    )
    r7 = float(t7.metrics["residual_swing"]) / base7
    claims.append(
        Claim(
            "fig7.mi_zv",
            "Fig. 7(b), Sec. IV-A",
            "The MI-ZV command (u2 compensating) eliminates the residual vibration of x2.",
            f"{_pct(r7)} of the unshaped residual vibration",
            "< 1 %",
            r7 < 0.01,
            r7,
            acceptance=True,
        )
    )
    # ---- Fig. 13: MI-ZVD commands
    td = traces["design.mi_zvd"]
    r1d = td.references[:, 0]
    zvd_cmd = shape_samples(r1d, td.dt, zvd(w, z), extend="zero")[: r1d.size]
    gap13 = float(np.max(np.abs(td.commands["u1"] + td.commands["u2"] - zvd_cmd)))
    pulse = Shaper([-0.25, 0.25], [0.0, period])
    pulse_cmd = shape_samples(r1d, td.dt, pulse, extend="zero")[: r1d.size]
    gap_pulse = float(np.max(np.abs(td.commands["u2"] - pulse_cmd)))
    claims.append(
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
    claims.append(
        Claim(
            "fig14.mi_zvd",
            "Fig. 14, Sec. V",
            "At the design frequency the MI-ZVD command leaves zero vibration.",
            f"{_pct(r14)} of the unshaped residual vibration of x2 (ZV on u1: {_pct(r_zv)})",
            "< 1 %",
            r14 < 0.01,
            r14,
            acceptance=True,
        )
    )
    zv_err, zvd_err = residual("error.zv"), residual("error.mi_zvd")
    r15 = zvd_err / zv_err
    w_err = w * (1.0 + FREQUENCY_ERROR)
    theory = float(residual_vibration(zvd(w, z), w_err) / residual_vibration(zv(w, z), w_err))
    base_err = residual("error.unshaped")
    claims.append(
        Claim(
            "fig15.robust",
            "Fig. 15, Sec. V",
            "With a -20 % error in the natural frequency the MI-ZVD vibration stays well "
            "below the ZV-shaped case's.",
            f"MI-ZVD leaves {_num(r15, 3)} of the ZV-shaped residual (linear theory "
            f"{_num(theory, 3)}); of the unshaped: ZV {_pct(zv_err / base_err)}, MI-ZVD "
            f"{_pct(zvd_err / base_err)}",
            "<= 0.4",
            r15 <= 0.4,
            r15,
            acceptance=True,
        )
    )
    data = {
        "model": model,
        "drawn_model": drawn,
        "mi_zv": mizv,
        "um": um_shaper,
        "sequence_a": seq_a,
        "sequence_b": seq_b,
        "period": period,
        "omega": w,
        "zeta": z,
        "mi_zvd": mi.mi_zvd(model, "u1", "u2"),
    }
    return _Section(claims, traces, data)


def _sign_normalized(model: Any) -> Any:
    """Return the model with the modal coordinate's sign flipped if the first gain is negative.

    The sign of a modal coordinate is a convention; drawing the vector
    diagram with the first input's vector pointing outward, as the seed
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


def _beam_section() -> _Section:
    """Fig. 9 and eqs. 4-10 on the beam-spring-mass model."""
    opts = {"distance": BEAM_DISTANCE}
    env = _make(BEAM_ID, ideal_drive=True)
    u = env.unwrapped
    model = u.modal_model()
    length = float(u.config.beam_length)
    period = _period(model)
    unscaled = Shaper([-0.5, 0.5], [0.0, period / 2])  # eq. 5, as drawn on Fig. 4
    policies = {
        "unshaped": P.unshaped_policy(env),
        "unscaled": P.ShapedCommandPolicy(env, {"theta": {"x1": unscaled}}, "unscaled MI-ZV"),
        "scaled": P.mi_zv_policy(env, "x1", "theta"),
    }
    traces = {
        f"fig9.{k}": run_episode(env, p, options=opts, sample=_beam_sample, command=_beam_command)
        for k, p in policies.items()
    }
    base = float(traces["fig9.unshaped"].metrics["residual_swing"])
    r_un = float(traces["fig9.unscaled"].metrics["residual_swing"]) / base
    r_sc = float(traces["fig9.scaled"].metrics["residual_swing"]) / base
    claims = [
        Claim(
            "fig9.unscaled",
            "Fig. 9, Sec. IV-B",
            "Used without scaling (eqs. 4-5), the multi-input sequences excite more vibration "
            "than the unshaped command.",
            f"unscaled MI-ZV leaves {_num(r_un)} times the unshaped residual vibration "
            f"(linear theory 1 + L/(1 m) = {_num(1 + length)}, L = {length:g} m)",
            "> 1",
            r_un > 1.0,
            r_un,
            acceptance=True,
        ),
        Claim(
            "fig9.scaled",
            "Fig. 9, Sec. IV-B",
            "Scaled by the inverse B-matrix entries with the DC-gain correction (eq. 9), MI-ZV "
            "exhibits no residual oscillation.",
            f"{_pct(r_sc)} of the unshaped residual vibration",
            "< 1 %",
            r_sc < 0.01,
            r_sc,
            acceptance=True,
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
    claims.append(
        Claim(
            "eq9.dc_gain",
            "Eqs. 8-9, Sec. IV-B",
            "After the correction the impulses sum to one: the shaping has a DC gain of one.",
            f"x1: {_num(s_x1.dc_gain)}; theta: {', '.join(_num(a) for a in s_th.amplitudes)} "
            f"rad/m (eq. 9: 0.5/L, -0.5/L), sum {_num(s_th.dc_gain)}; total {_num(sums)}; on "
            f"the env the beam end, where the mass comes to rest, moves {moved:.9f} of the "
            f"x1 move and theta returns to {theta_end:.2g} rad",
            "|sum - 1| < 1e-9, |move - 1| < 1e-6",
            abs(sums - 1.0) < 1e-9 and abs(moved - 1.0) < 1e-6 and eq9,
            sums,
            acceptance=True,
        )
    )
    ratio = float(model.input_gains[0, 0] / model.input_gains[0, 1])
    scale = float(s_th.amplitudes[0] / unscaled.amplitudes[0])
    claims.append(
        Claim(
            "eq10.ratio",
            "Eq. 10, Sec. IV-B",
            "For two inputs the theta sequence is scaled by B(2,1)/B(2,2) = -1/L.",
            f"gains of the env's modal model: x1 {_num(model.input_gains[0, 0])}, theta "
            f"{_num(model.input_gains[0, 1])} m/rad; ratio {_num(ratio)}; the designed theta "
            f"sequence is {_num(scale)} times eq. 5's (-1/L = {_num(-1 / length)})",
            "both equal -1/L",
            abs(ratio + 1 / length) < 1e-12 and abs(scale + 1 / length) < 1e-12,
            ratio,
        )
    )
    return _Section(claims, traces, {"model": model, "length": length})


def _oscillation_frequency(t: FloatArray, y: FloatArray, after: float) -> float:
    """Frequency (Hz) of an oscillation from its zero crossings after ``after`` s."""
    keep = t > after
    tt, yy = t[keep], y[keep]
    idx = np.flatnonzero(np.sign(yy[:-1]) * np.sign(yy[1:]) < 0)
    if idx.size < 3:
        return math.nan
    crossings = tt[idx] - yy[idx] * (tt[idx + 1] - tt[idx]) / (yy[idx + 1] - yy[idx])
    return float((crossings.size - 1) / (2.0 * (crossings[-1] - crossings[0])))


def _tower_section(drives: Sequence[str]) -> _Section:
    """Figs. 10-12 on TowerCrane-v0: l = 1.245 m, r = 0.8 m, base travel perpendicular."""
    opts = {"base_distance": TOWER_DISTANCE, "base_direction": 0.5 * math.pi}

    def run(env: Any, policy: Any) -> EpisodeTrace:
        return run_episode(env, policy, options=opts, sample=_tower_sample, command=_tower_command)

    claims: list[Claim] = []
    traces: dict[str, EpisodeTrace] = {}
    model = None
    for drive in drives:
        env = _make(
            TOWER_ID,
            cable_length=1.245,
            trolley_radius=0.8,
            slew_angle=0.0,
            actuated=("slew",),
            ideal_drive=drive == "ideal",
        )
        model = env.unwrapped.modal_model()
        unshaped = run(env, P.unshaped_policy(env))
        mizv = run(env, P.mi_zv_policy(env, ("base_x", "base_y"), "slew"))
        traces[f"{drive}.unshaped"], traces[f"{drive}.mi_zv"] = unshaped, mizv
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
            claims.append(
                Claim(
                    "tower.frequency",
                    "Sec. IV-C",
                    f"The natural frequency is approximately {SEED_TOWER_HZ} Hz with "
                    "l = 1.245 m, r = 0.8 m.",
                    f"{f_sim:.3f} Hz ({f_sim:.4f} Hz from the zero crossings of the free "
                    f"tangential swing; modal model sqrt(g/l)/2 pi = {f_model:.4f} Hz): the "
                    "paper's figure does not follow from l = 1.245 m",
                    f"within 10 % of {SEED_TOWER_HZ} Hz",
                    abs(f_sim - SEED_TOWER_HZ) < 0.1 * SEED_TOWER_HZ,
                    f_sim,
                )
            )
        claims.append(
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
                acceptance=acc,
            )
        )
        removed = 1.0 - tang_m / tang_u
        claims.append(
            Claim(
                f"fig12.{drive}.tangential_removed",
                "Fig. 12, Sec. IV-C",
                "MI-ZV, slewing the jib, eliminates the tangential vibration the base excites.",
                f"{label}: tangential residual {deg(tang_u):.3g} -> {deg(tang_m):.2g} deg, "
                f"{_pct(removed)} removed",
                ">= 95 % removed",
                removed >= 0.95,
                removed,
                acceptance=acc,
            )
        )
        claims.append(
            Claim(
                f"fig12.{drive}.radial_small",
                "Fig. 12, Sec. IV-C",
                "The centripetal effects of rotating the jib excite a small radial vibration.",
                f"{label}: radial residual {deg(rad_m):.3g} deg ({_pct(rad_m / tang_u)} of the "
                "unshaped tangential residual)",
                "> 0 and < 10 % of the unshaped residual",
                0.0 < rad_m < 0.1 * tang_u,
                rad_m,
                acceptance=acc,
            )
        )
        reduced = 1.0 - tot_m / tot_u
        claims.append(
            Claim(
                f"fig12.{drive}.total",
                "Fig. 12, Sec. IV-C",
                "Despite the radial vibration, the total vibration is dramatically reduced.",
                f"{label}: total residual {deg(tot_u):.3g} -> {deg(tot_m):.3g} deg, "
                f"{_pct(reduced)} less",
                ">= 90 % less",
                reduced >= 0.9,
                reduced,
                acceptance=acc,
            )
        )
    return _Section(claims, traces, {"model": model, "drives": tuple(drives)})


# --------------------------------------------------------------------------- figures


def _pyplot() -> Any:
    try:
        import matplotlib
    except ImportError:
        return None
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(plt: Any, fig: Any, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _figures(out: Path, two: _Section, beam: _Section, tower: _Section, plt: Any) -> list[Path]:
    from baselines import plots

    written: list[Path] = []
    d = two.data
    omega = float(d["omega"])
    dt = two.traces["fig7.mi_zv"].dt
    dashed = {"linestyle": "--"}
    dotted = {"linestyle": ":", "linewidth": 2.0}

    # Fig. 1: the input shaping process
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    ref = step_command(2.0, dt, t_step=0.25)
    shaper = zv(omega, float(d["zeta"]))
    shaped = shape_samples(ref.values, dt, shaper)
    t = np.arange(shaped.size) * dt
    plots.plot_time_responses(
        {"step": (t, np.concatenate((ref.values, np.full(shaped.size - ref.n_samples, 1.0))))},
        ylabel="command",
        steps=True,
        ax=axes[0],
    )
    plots.plot_impulses(shaper, label=f"ZV at {omega / (2 * math.pi):.3g} Hz", ax=axes[1])
    axes[1].set_xlim(-0.1, 2.0)
    plots.plot_time_responses(
        {"shaped command": (t, shaped)}, ylabel="command", steps=True, ax=axes[2]
    )
    axes[0].set_title("reference command")
    axes[1].set_title("* input shaper")
    axes[2].set_title("= shaped command")
    written.append(_save(plt, fig, out / "fig01_shaping_process.png"))

    # Figs. 2-3: single-input vector diagrams
    fig, axes = plt.subplots(1, 2, figsize=(10, 5))
    plots.plot_vector_diagram(d["sequence_a"], omega, ax=axes[0])
    axes[0].set_title("Figs. 2-3: 0.6 at 0, 0.4 at T/4; resultant")
    plots.plot_vector_diagram(d["sequence_b"], omega, ax=axes[1])
    axes[1].set_title("Sec. II: a third vector opposite A_R")
    written.append(_save(plt, fig, out / "fig02_03_vector_diagrams.png"))

    # Figs. 4-5: multi-input vector diagrams
    for name, key, title in (
        ("fig04_mi_zv_vector_diagram.png", "mi_zv", "Fig. 4: MI-ZV (two-mass model)"),
        ("fig05_um_mi_zv_vector_diagram.png", "um", "Fig. 5: unity-magnitude MI-ZV"),
    ):
        fig, ax = plt.subplots(figsize=(5.5, 5.5))
        plots.plot_multi_input_vector_diagram(d[key], d["drawn_model"], ax=ax)
        ax.set_title(title)
        written.append(_save(plt, fig, out / name))

    # Fig. 7
    tu, tm = two.traces["fig7.unshaped"], two.traces["fig7.mi_zv"]
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    plots.plot_time_responses(
        {
            "u1 (unshaped bang-coast-bang)": (tm.step_times, tm.commands["u1"]),
            "u2 (MI-ZV)": (tm.step_times, tm.commands["u2"]),
            "u1 + u2": (tm.step_times, tm.commands["u1"] + tm.commands["u2"]),
        },
        ylabel="force (N)",
        steps=True,
        styles={"u2 (MI-ZV)": dashed, "u1 + u2": dotted},
        ax=axes[0],
    )
    axes[0].set_title("Fig. 7(a): commands")
    plots.plot_time_responses(
        {"unshaped": (tu.time, tu.signals["x2"]), "MI-ZV": (tm.time, tm.signals["x2"])},
        ylabel="x2 (m)",
        styles={"MI-ZV": dashed},
        ax=axes[1],
    )
    axes[1].set_title("Fig. 7(b): response of x2")
    plots.plot_time_responses(
        {
            "unshaped": (tu.time, tu.signals["vibration"]),
            "MI-ZV": (tm.time, tm.signals["vibration"]),
        },
        ylabel="x2 about its rigid-body motion (mm)",
        scale=1000.0,
        styles={"MI-ZV": dashed},
        ax=axes[2],
    )
    written.append(_save(plt, fig, out / "fig07_two_mass_mi_zv.png"))

    # Fig. 9
    b = beam.traces
    labels = {
        "unshaped": "unshaped",
        "unscaled": "MI-ZV, unscaled (eqs. 4-5)",
        "scaled": "MI-ZV, scaled (eq. 9)",
    }
    styles = {labels["unscaled"]: {"linestyle": "-."}, labels["scaled"]: dashed}
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    tr = b["fig9.unshaped"]
    plots.plot_time_responses(
        {
            "x1 (all three)": (tr.step_times, tr.commands["x1"]),
            **{
                f"theta, {labels[k]}": (b[f"fig9.{k}"].step_times, b[f"fig9.{k}"].commands["theta"])
                for k in ("unscaled", "scaled")
            },
        },
        ylabel="velocity command (m/s, rad/s)",
        steps=True,
        ax=axes[0],
    )
    axes[0].set_title(f"Fig. 9: beam-spring-mass, L = {beam.data['length']:g} m; commands")
    plots.plot_time_responses(
        {labels[k]: (b[f"fig9.{k}"].time, b[f"fig9.{k}"].signals["x3"]) for k in labels},
        ylabel="x3 (m)",
        styles=styles,
        ax=axes[1],
    )
    plots.plot_time_responses(
        {labels[k]: (b[f"fig9.{k}"].time, b[f"fig9.{k}"].signals["deflection"]) for k in labels},
        ylabel="spring deflection x3 - e - L0 (mm)",
        scale=1000.0,
        styles=styles,
        ax=axes[2],
    )
    written.append(_save(plt, fig, out / "fig09_beam_scaling.png"))

    # Figs. 11-12 (ideal drive)
    drive = tower.data["drives"][0]
    tu, tm = tower.traces[f"{drive}.unshaped"], tower.traces[f"{drive}.mi_zv"]
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    plots.plot_time_responses(
        {
            "unshaped": (tu.step_times, tu.commands["base_y"]),
            "MI-ZV": (tm.step_times, tm.commands["base_y"]),
        },
        ylabel="base velocity command (m/s)",
        steps=True,
        styles={"MI-ZV": dashed},
        ax=axes[0][0],
    )
    plots.plot_time_responses(
        {
            "unshaped": (tu.step_times, tu.commands["slew"]),
            "MI-ZV": (tm.step_times, tm.commands["slew"]),
        },
        ylabel="slew rate command (rad/s)",
        steps=True,
        styles={"MI-ZV": dashed},
        ax=axes[0][1],
    )
    plots.plot_time_responses(
        {"unshaped": (tu.time, tu.signals["base_y"]), "MI-ZV": (tm.time, tm.signals["base_y"])},
        ylabel="base position (m)",
        styles={"MI-ZV": dashed},
        ax=axes[1][0],
    )
    plots.plot_time_responses(
        {"unshaped": (tu.time, tu.signals["slew"]), "MI-ZV": (tm.time, tm.signals["slew"])},
        ylabel="slew angle (deg)",
        scale=180.0 / math.pi,
        styles={"MI-ZV": dashed},
        ax=axes[1][1],
    )
    axes[0][0].set_title(f"Fig. 11: base (perpendicular to the jib), {drive} drive")
    axes[0][1].set_title("Fig. 11: slewing")
    written.append(_save(plt, fig, out / "fig11_tower_commands.png"))

    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for ax, key, title in (
        (axes[0], "tangential", "tangential (beta)"),
        (axes[1], "radial", "radial"),
    ):
        plots.plot_time_responses(
            {"unshaped": (tu.time, tu.signals[key]), "MI-ZV": (tm.time, tm.signals[key])},
            ylabel=f"{title} swing (deg)",
            scale=180.0 / math.pi,
            styles={"MI-ZV": dashed},
            ax=ax,
        )
    axes[0].set_title("Fig. 12: payload responses, l = 1.245 m, r = 0.8 m")
    written.append(_save(plt, fig, out / "fig12_tower_responses.png"))

    # Fig. 13: MI-ZVD commands, for a unit step (library) and in the env's move
    seqs = d["mi_zvd"]
    step = step_command(3.0, dt)
    u1s = shape_samples(step.values, dt, seqs["u1"])
    u2s = shape_samples(step.values, dt, seqs["u2"])
    n13 = min(u1s.size, u2s.size)
    ts = np.arange(n13) * dt
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5))
    plots.plot_time_responses(
        {
            "u1 (ZV)": (ts, u1s[:n13]),
            "u2": (ts, u2s[:n13]),
            "u_s = u1 + u2 (ZVD)": (ts, u1s[:n13] + u2s[:n13]),
        },
        ylabel="command (per unit step)",
        steps=True,
        styles={"u2": dashed, "u_s = u1 + u2 (ZVD)": dotted},
        ax=axes[0],
    )
    axes[0].set_title("Fig. 13: MI-ZVD for a step reference")
    td = two.traces["design.mi_zvd"]
    plots.plot_time_responses(
        {
            "u1 (ZV)": (td.step_times, td.commands["u1"]),
            "u2": (td.step_times, td.commands["u2"]),
            "u_s = u1 + u2 (ZVD)": (td.step_times, td.commands["u1"] + td.commands["u2"]),
        },
        ylabel="force (N)",
        steps=True,
        styles={"u2": dashed, "u_s = u1 + u2 (ZVD)": dotted},
        ax=axes[1],
    )
    axes[1].set_title("MI-ZVD forces in the two-mass move")
    written.append(_save(plt, fig, out / "fig13_mi_zvd_commands.png"))

    names = {"unshaped": "unshaped", "zv": "ZV on u1", "mi_zvd": "MI-ZVD"}
    for prefix, fname, title in (
        ("design", "fig14_mi_zvd_design.png", "Fig. 14: design frequency"),
        ("error", "fig15_mi_zvd_error.png", "Fig. 15: -20 % frequency error"),
    ):
        fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
        sty = {names["zv"]: {"linestyle": "-."}, names["mi_zvd"]: dashed}
        plots.plot_time_responses(
            {
                names[k]: (
                    two.traces[f"{prefix}.{k}"].time,
                    two.traces[f"{prefix}.{k}"].signals["x2"],
                )
                for k in names
            },
            ylabel="x2 (m)",
            styles=sty,
            ax=axes[0],
        )
        plots.plot_time_responses(
            {
                names[k]: (
                    two.traces[f"{prefix}.{k}"].time,
                    two.traces[f"{prefix}.{k}"].signals["vibration"],
                )
                for k in names
            },
            ylabel="x2 about its rigid-body motion (mm)",
            scale=1000.0,
            styles=sty,
            ax=axes[1],
        )
        axes[0].set_title(f"{title}: response of x2")
        written.append(_save(plt, fig, out / fname))
    return written


# --------------------------------------------------------------------------- driver


@dataclass
class Reproduction:
    """What :func:`reproduce` measured and wrote.

    Attributes
    ----------
    claims : list of Claim
        In the order of the paper.
    traces : dict of str to EpisodeTrace
        Every episode run, keyed ``"<section>.<run>"`` (``"fig7.mi_zv"``,
        ``"tower.ideal.unshaped"``, ...).
    files : list of Path
        Files written (``claims.md`` and the figures).
    timings : dict of str to float
        Wall-clock time of each part (s) and ``"total"``.
    """

    claims: list[Claim]
    traces: dict[str, EpisodeTrace]
    files: list[Path]
    timings: dict[str, float]

    def claim(self, key: str) -> Claim:
        """Return the claim with ``key`` (``KeyError`` naming the known keys if absent)."""
        for c in self.claims:
            if c.key == key:
                return c
        raise KeyError(f"unknown claim {key!r}; known: {[c.key for c in self.claims]}")

    @property
    def acceptance_holds(self) -> bool:
        """Whether every claim of the acceptance list holds."""
        return all(c.holds for c in self.claims if c.acceptance)


def claims_table(claims: Sequence[Claim]) -> str:
    """Return the claims as a markdown table (the table of ``claims.md`` and the README).

    Pipes inside the cells (``|A_R|``) are escaped.
    """
    lines = [
        "| # | where | the paper says | measured on the envs | criterion | verdict |",
        "|---|---|---|---|---|---|",
    ]
    for i, c in enumerate(claims, 1):
        verdict = f"**{c.verdict}**" if not c.holds else c.verdict
        cells = [str(i), c.figure, c.statement, c.measured, c.criterion, verdict]
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |")
    return "\n".join(lines)


def claims_markdown(claims: Sequence[Claim]) -> str:
    """Return the contents of ``claims.md``: the table and notes on the setup."""
    notes = [
        "Two-mass-spring-damper (`crane_envs/TwoMassSpringDamper-v0`): M1 = M2 = 1 kg, "
        "k = 2 pi^2 N/m (1 Hz), no damping, forces of up to 2 N on M1; the raw u1 is a "
        f"bang-coast-bang force for a {TWO_MASS_DISTANCE} m move (2 N for 0.5 s, 1 s coast, "
        "-2 N for 0.5 s). Vibration of x2 is its oscillation about the rigid-body motion "
        "(m), residual once the forces have ended.",
        "Beam-spring-mass (`crane_envs/BeamSpringMass-v0`): L = 2 m, m = 1 kg, "
        f"k = 4 pi^2 N/m (1 Hz), ideal drives, x1 moved {BEAM_DISTANCE} m by a 0.5 s velocity "
        "pulse.",
        "Tower crane (`crane_envs/TowerCrane-v0`): l = 1.245 m, r = 0.8 m, jib along +x, the "
        f"base travels {TOWER_DISTANCE} m along +y at 0.2 m/s (perpendicular to the jib), the "
        "jib slews to compensate (MI-ZV); claims for the ideal drive are on the acceptance "
        "list, those for the realistic (acceleration-limited) drive are reported alongside.",
        "Frequency: the paper quotes about 0.22 Hz for its tower crane, but a pendulum of "
        "l = 1.245 m swings at sqrt(g/l)/2 pi = 0.447 Hz; the env follows the physics.",
        "Every shaper is designed from the nominal env's `modal_model()`; Fig. 15's plant has "
        "the stiffness (1 - 0.2)^2 k (frequency -20 %), the policies are the nominal ones.",
    ]
    return "\n".join(
        [
            "# Claims of the multi-input shaping paper, checked on the envs",
            "",
            "Generated by `crane-shaping-reproduce`; every measured figure comes from an "
            "episode of a registered env.",
            "",
            claims_table(claims),
            "",
            "Notes:",
            "",
            *(f"- {n}" for n in notes),
            "",
        ]
    )


def reproduce(
    out: str | Path = "reproduction",
    *,
    plots: bool = True,
    realistic: bool = True,
    verbose: bool = False,
) -> Reproduction:
    """Run every experiment, check the claims and write ``claims.md`` and the figures.

    Parameters
    ----------
    out : str or Path
        Output folder (created if needed).
    plots : bool
        Write the PNG figures (needs matplotlib; skipped with a message
        without it).
    realistic : bool
        Also run the tower crane with its realistic (acceleration-limited)
        drives and report those claims.
    verbose : bool
        Print each part's run time as it ends.

    Returns
    -------
    Reproduction
    """
    t_start = time.perf_counter()
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    timings: dict[str, float] = {}

    def timed(name: str, fn: Callable[[], _Section]) -> _Section:
        t0 = time.perf_counter()
        section = fn()
        timings[name] = time.perf_counter() - t0
        if verbose:
            print(f"{name}: {timings[name]:.1f} s", file=sys.stderr)
        return section

    two = timed("two-mass (Figs. 1-7, 13-15)", _two_mass_section)
    beam = timed("beam (Fig. 9)", _beam_section)
    drives = ("ideal", "realistic") if realistic else ("ideal",)
    tower = timed("tower (Figs. 11-12)", lambda: _tower_section(drives))

    by_key = {c.key: c for c in (*two.claims, *beam.claims, *tower.claims)}
    order = ["fig1.zv", "fig3.resultant", "fig3.opposite", "fig4.diagram", "fig5.um"]
    order += ["fig7.excites", "fig7.sum", "fig7.mi_zv"]
    order += [c.key for c in beam.claims]
    order += [c.key for c in tower.claims]
    order += ["fig13.sum", "fig14.mi_zvd", "fig15.robust"]
    claims = [by_key[k] for k in order]
    traces = {f"two_mass.{k}": v for k, v in two.traces.items()}
    traces.update({f"beam.{k}": v for k, v in beam.traces.items()})
    traces.update({f"tower.{k}": v for k, v in tower.traces.items()})

    files = [folder / "claims.md"]
    files[0].write_text(claims_markdown(claims), encoding="utf-8")
    if plots:
        plt = _pyplot()
        if plt is None:
            print(
                'matplotlib is not installed (pip install "crane-shaping[plot]"); '
                "skipping the figures",
                file=sys.stderr,
            )
        else:
            t0 = time.perf_counter()
            files += _figures(folder, two, beam, tower, plt)
            timings["figures"] = time.perf_counter() - t0
    timings["total"] = time.perf_counter() - t_start
    return Reproduction(claims, traces, files, timings)


@entry_point("crane-shaping-reproduce")
def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``crane-shaping-reproduce``.

    Returns
    -------
    int
        0 if every claim of the acceptance list holds, else 1; bad options
        raise ``SystemExit(2)`` after a message on stderr.
    """
    parser = argparse.ArgumentParser(
        prog="crane-shaping-reproduce",
        description="Reproduce the figures of the multi-input shaping paper on the envs and "
        "check its claims (writes claims.md and PNG figures).",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("reproduction"),
        metavar="DIR",
        help="output folder (default: reproduction)",
    )
    parser.add_argument("--no-plots", action="store_true", help="do not write the figures")
    parser.add_argument(
        "--ideal-only",
        action="store_true",
        help="run the tower crane with the ideal drive only (skip the realistic drive)",
    )
    args = parser.parse_args(argv)
    result = reproduce(args.out, plots=not args.no_plots, realistic=not args.ideal_only)
    print(claims_table(result.claims))
    print()
    print(
        f"wrote {len(result.files)} files into {args.out}/: "
        + ", ".join(p.name for p in result.files)
    )
    parts = ", ".join(f"{k} {v:.1f} s" for k, v in result.timings.items() if k != "total")
    print(f"total run time: {result.timings['total']:.1f} s ({parts})")
    failed = [c.key for c in result.claims if c.acceptance and not c.holds]
    if failed:
        print(f"acceptance claims that do not hold: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
