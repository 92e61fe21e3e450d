"""Plots of shapers and of their evaluation.

Sensitivity curves, single- and multi-input vector diagrams, payload swing
traces and robustness curves (residual swing against frequency error).

Matplotlib is an optional dependency (the ``plot`` extra); it is imported only
when a plotting function is called. Negative impulses are drawn dashed and
pointing toward the origin, as in the seed paper (Sec. II).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from baselines.multi_input import ModalModelLike, MultiInputShaper, multi_input_vector_diagram
from baselines.shapers import Shaper, sensitivity_curve, vector_diagram

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = [
    "plot_impulses",
    "plot_multi_input_vector_diagram",
    "plot_robustness_curves",
    "plot_sensitivity_curves",
    "plot_swing_traces",
    "plot_time_responses",
    "plot_vector_diagram",
]


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError('plotting needs matplotlib: pip install "crane-shaping[plot]"') from exc
    return plt


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    _, new_ax = _pyplot().subplots()
    out: Axes = new_ax
    return out


def plot_sensitivity_curves(
    shapers: Mapping[str, Shaper] | Sequence[Shaper],
    omega: float,
    zeta: float = 0.0,
    *,
    ratio_range: tuple[float, float] = (0.0, 2.0),
    n_points: int = 401,
    vtol: float | None = None,
    ax: Axes | None = None,
) -> Axes:
    """Sensitivity curves of several shapers on one axis.

    Parameters
    ----------
    shapers : mapping of str to Shaper, or sequence of Shaper
        Shapers to compare, keyed by legend label.
    omega : float
        Design natural frequency in rad/s, > 0 (the x axis is the ratio to it).
    zeta : float, optional
        Damping ratio of the plant, in [0, 1).
    ratio_range : tuple of float, optional
        Range of the frequency ratio.
    n_points : int, optional
        Points per curve.
    vtol : float, optional
        Draw a horizontal line at this tolerance (in percent on the plot).
    ax : matplotlib.axes.Axes, optional
        Axis to draw on (default a new figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    items = (
        list(shapers.items())
        if isinstance(shapers, Mapping)
        else [(f"shaper {i}", s) for i, s in enumerate(shapers)]
    )
    axis = _axes(ax)
    for label, s in items:
        c = sensitivity_curve(s, omega, zeta, ratio_range=ratio_range, n_points=n_points)
        axis.plot(c.frequency_ratio, 100.0 * c.vibration, label=label)
    if vtol is not None:
        axis.axhline(100.0 * vtol, color="0.5", linestyle=":", linewidth=1.0, label="tolerance")
    axis.set_xlabel(r"frequency ratio $\omega / \omega_m$")
    axis.set_ylabel("residual vibration (%)")
    axis.set_ylim(bottom=0.0)
    axis.legend()
    return axis


def _draw_vectors(
    axis: Axes,
    lengths: Sequence[float],
    angles: Sequence[float],
    labels: Sequence[str | None],
    resultant: complex,
) -> None:
    reach = max([abs(v) for v in lengths] + [abs(resultant), 1e-12])
    for length, ang, label in zip(lengths, angles, labels, strict=True):
        tip = abs(length) * complex(math.cos(ang), math.sin(ang))
        negative = length < 0.0
        start, end = (tip, 0j) if negative else (0j, tip)
        axis.annotate(
            "",
            xy=(end.real, end.imag),
            xytext=(start.real, start.imag),
            arrowprops={
                "arrowstyle": "-|>",
                "linestyle": "--" if negative else "-",
                "color": "C0",
                "shrinkA": 0.0,
                "shrinkB": 0.0,
            },
        )
        axis.plot(
            [start.real, end.real],
            [start.imag, end.imag],
            linestyle="--" if negative else "-",
            color="C0",
            gid="impulse-negative" if negative else "impulse",
        )
        if label:
            # Just past the tip, nudged off the line so collinear vectors stay readable.
            direction = complex(math.cos(ang), math.sin(ang))
            spot = tip + 0.08 * reach * direction + 0.06 * reach * 1j * direction
            axis.text(spot.real, spot.imag, label, ha="center", va="center")
    axis.plot(
        [0.0, resultant.real],
        [0.0, resultant.imag],
        color="C3",
        linewidth=2.0,
        gid="resultant",
        label=f"resultant |A_R| = {abs(resultant):.3g}",
    )
    lim = 1.25 * reach
    axis.set_xlim(-lim, lim)
    axis.set_ylim(-lim, lim)
    axis.set_aspect("equal")
    axis.axhline(0.0, color="0.8", linewidth=0.8)
    axis.axvline(0.0, color="0.8", linewidth=0.8)
    axis.legend(loc="upper left", bbox_to_anchor=(0.0, -0.08), frameon=False)


def plot_vector_diagram(
    shaper: Shaper, omega: float, zeta: float = 0.0, *, ax: Axes | None = None
) -> Axes:
    """Vector diagram of a shaper at one frequency (seed Figs. 2-3).

    Parameters
    ----------
    shaper : Shaper
        The impulse sequence.
    omega : float
        Frequency in rad/s, > 0.
    zeta : float, optional
        Damping ratio, in [0, 1).
    ax : matplotlib.axes.Axes, optional
        Axis to draw on (default a new figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    d = vector_diagram(shaper, omega, zeta)
    axis = _axes(ax)
    labels = [f"$A_{{{i + 1}}}$" for i in range(d.amplitudes.size)]
    _draw_vectors(axis, d.amplitudes.tolist(), d.angles.tolist(), labels, d.resultant)
    axis.set_title(rf"vector diagram at $\omega$ = {omega:.4g} rad/s")
    return axis


def plot_multi_input_vector_diagram(
    shaper: MultiInputShaper,
    modal_model: ModalModelLike,
    mode: int | str = 0,
    *,
    ax: Axes | None = None,
) -> Axes:
    """Multi-input vector diagram of one mode, vectors labelled :math:`{}_kA_i` (seed Fig. 4).

    Parameters
    ----------
    shaper : MultiInputShaper
        The sequences.
    modal_model : ModalModelLike
        Gains, frequency and damping of the mode.
    mode : int or str, optional
        Mode index or name.
    ax : matplotlib.axes.Axes, optional
        Axis to draw on (default a new figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    d = multi_input_vector_diagram(shaper, modal_model, mode)
    axis = _axes(ax)
    lengths = [v.amplitude for v in d.vectors]
    angles = [v.angle for v in d.vectors]
    labels = [f"${{}}_{{{v.input_number}}}A_{{{v.place}}}$" for v in d.vectors]
    _draw_vectors(axis, lengths, angles, labels, d.resultant)
    names = ", ".join(f"{k + 1}: {n}" for k, n in enumerate(shaper.input_names))
    axis.set_title(f"multi-input vector diagram (inputs {names})")
    return axis


def plot_swing_traces(
    traces: Mapping[str, tuple[ArrayLike, ArrayLike]],
    *,
    log: bool = False,
    floor_deg: float = 1e-3,
    ax: Axes | None = None,
) -> Axes:
    """Payload swing amplitude against time, one line per policy.

    Parameters
    ----------
    traces : mapping of str to (array_like, array_like)
        ``label -> (time, amplitude)``: times in s, amplitudes in rad
        (drawn in degrees).
    log : bool, optional
        Logarithmic amplitude axis (values under ``floor_deg`` are drawn at it).
    floor_deg : float, optional
        Lower limit of the logarithmic axis, degrees.
    ax : matplotlib.axes.Axes, optional
        Axis to draw on (default a new figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    axis = _axes(ax)
    lines = {label: (np.asarray(t, dtype=float), amp) for label, (t, amp) in traces.items()}
    _plot_degrees(axis, lines, log, floor_deg, marker=None)
    axis.set_xlabel("time (s)")
    axis.set_ylabel("swing amplitude (deg)")
    return axis


def plot_robustness_curves(
    curves: Mapping[str, tuple[ArrayLike, ArrayLike]],
    *,
    log: bool = True,
    floor_deg: float = 1e-3,
    ax: Axes | None = None,
) -> Axes:
    """Residual swing against the plant's natural-frequency error, one line per policy.

    Parameters
    ----------
    curves : mapping of str to (array_like, array_like)
        ``label -> (frequency_error, residual)``: relative errors as
        fractions (drawn in percent), residual swings in rad (drawn in
        degrees), sorted by error or not (they are sorted here).
    log : bool, optional
        Logarithmic residual axis (values under ``floor_deg`` drawn at it).
    floor_deg : float, optional
        Lower limit of the logarithmic axis, degrees.
    ax : matplotlib.axes.Axes, optional
        Axis to draw on (default a new figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    axis = _axes(ax)
    lines = {}
    for label, (err, res) in curves.items():
        e = np.asarray(err, dtype=float)
        order = np.argsort(e)
        lines[label] = (100.0 * e[order], np.asarray(res, dtype=float)[order])
    _plot_degrees(axis, lines, log, floor_deg, marker="o")
    axis.set_xlabel("natural-frequency error (%)")
    axis.set_ylabel("residual swing (deg)")
    return axis


def _plot_degrees(
    axis: Axes,
    lines: Mapping[str, tuple[NDArray[np.float64], ArrayLike]],
    log: bool,
    floor_deg: float,
    marker: str | None,
) -> None:
    """Draw ``label -> (x, angle in rad)`` lines in degrees, optionally on a floored log axis."""
    for i, (label, (x, rad)) in enumerate(lines.items()):
        deg = np.degrees(np.asarray(rad, dtype=float))
        if log:
            deg = np.maximum(deg, floor_deg)
        # the colour cycle has 10 colours: later lines are told apart by their style
        style = ("-", "--", ":")[(i // 10) % 3]
        axis.plot(x, deg, marker=marker, linestyle=style, label=label)
    if log:
        axis.set_yscale("log")
        axis.set_ylim(bottom=floor_deg)
    else:
        axis.set_ylim(bottom=0.0)
    many = len(lines) > 8
    axis.legend(fontsize="small" if many else None, ncol=2 if many else 1)


def plot_time_responses(
    traces: Mapping[str, tuple[ArrayLike, ArrayLike]],
    *,
    ylabel: str,
    scale: float = 1.0,
    steps: bool = False,
    styles: Mapping[str, Mapping[str, Any]] | None = None,
    ax: Axes | None = None,
) -> Axes:
    """Signals against time, one line per label (commands or responses).

    Parameters
    ----------
    traces : mapping of str to (array_like, array_like)
        ``label -> (time, value)``: times in s, values in the signal's SI
        unit (multiplied by ``scale`` on the plot).
    ylabel : str
        Axis label, with the unit as drawn.
    scale : float, optional
        Factor applied to the values (e.g. 1000 to draw metres in mm,
        ``180 / pi`` for radians in degrees).
    steps : bool, optional
        Draw held samples (a command held over each control step): each
        value from its time to the next (``drawstyle="steps-post"``).
    styles : mapping of str to mapping, optional
        Extra matplotlib line keyword arguments per label (``linestyle``,
        ``color``, ...).
    ax : matplotlib.axes.Axes, optional
        Axis to draw on (default a new figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    axis = _axes(ax)
    for label, (t, y) in traces.items():
        kwargs: dict[str, Any] = {"label": label}
        if steps:
            kwargs["drawstyle"] = "steps-post"
        kwargs.update((styles or {}).get(label, {}))
        axis.plot(np.asarray(t, dtype=float), scale * np.asarray(y, dtype=float), **kwargs)
    axis.set_xlabel("time (s)")
    axis.set_ylabel(ylabel)
    axis.axhline(0.0, color="0.85", linewidth=0.8, zorder=0)
    axis.legend()
    return axis


def plot_impulses(
    shaper: Shaper,
    *,
    label: str | None = None,
    color: str | None = None,
    offset: float = 0.0,
    ax: Axes | None = None,
) -> Axes:
    """Impulse sequence as a stem plot: amplitude against time, negative impulses dashed.

    Parameters
    ----------
    shaper : Shaper
        The impulses (times in s; zero impulses are not drawn).
    label : str, optional
        Legend label.
    color : str, optional
        Line colour (default ``"C0"``).
    offset : float, optional
        Shift of every impulse along the time axis, s (to keep coincident
        impulses of several sequences apart).
    ax : matplotlib.axes.Axes, optional
        Axis to draw on (default a new figure).

    Returns
    -------
    matplotlib.axes.Axes
    """
    axis = _axes(ax)
    c = "C0" if color is None else color
    first = True
    for a, t in zip(shaper.amplitudes, shaper.times, strict=True):
        if a == 0.0:
            continue
        x = float(t) + offset
        axis.plot(
            [x, x],
            [0.0, float(a)],
            color=c,
            linestyle="--" if a < 0 else "-",
            gid="impulse-negative" if a < 0 else "impulse",
            label=label if first else None,
        )
        axis.plot([x], [float(a)], marker="^" if a > 0 else "v", color=c)
        first = False
    axis.axhline(0.0, color="0.6", linewidth=0.8)
    axis.set_xlabel("time (s)")
    axis.set_ylabel("impulse amplitude")
    if label is not None:
        axis.legend()
    return axis
