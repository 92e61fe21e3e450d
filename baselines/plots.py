"""Every plot of the project: shapers, the comparison's figures and the paper's figures.

- Axes-level plots: sensitivity curves, single- and multi-input vector
  diagrams, impulse sequences, payload swing traces, robustness curves
  (residual swing against frequency error) and time responses.
- The comparison's PNG files (:func:`write_comparison_plots`, for
  ``crane-shaping compare``): swing traces, robustness and sensitivity curves
  and the Pareto view per crane, legends labelled from
  :data:`baselines.shapers.SHAPER_TABLE`.
- One style per policy (:func:`policy_style`: colour, marker, family), the
  same in every figure, the paper's included; :func:`family_panels` splits
  a figure's policies into panels by family (shapers, multi-input,
  feedback, learned), at most six lines each.
- The figures of the paper reproduction (``figure_*``, for
  :mod:`baselines.reproduction`), one function per figure of the seed paper,
  drawn from recorded episodes; :func:`save_figure` writes one.

Matplotlib is an optional dependency (the ``plot`` extra); it is imported only
when a plotting function is called (the file writers select the Agg backend).
Negative impulses are drawn dashed and pointing toward the origin, as in the
seed paper (Sec. II).
"""

from __future__ import annotations

import itertools
import math
import zlib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from baselines.evaluation import (
    DRIVES,
    ENVS,
    FEEDBACK,
    SCENARIO_SETS,
    EvaluationResult,
    ParetoPoint,
    PolicySpec,
    env_name,
    make_env,
    mode_columns,
    nominal_scenarios,
    pareto_points,
    record_traces,
)
from baselines.multi_input import ModalModelLike, MultiInputShaper, multi_input_vector_diagram
from baselines.reference_commands import shape_samples, step_command
from baselines.shapers import SHAPER_TABLE, Shaper, sensitivity_curve, vector_diagram, zv

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "FAMILIES",
    "LOWEST_FLOOR_DEG",
    "REFERENCE_POLICY",
    "ROBUSTNESS_SETS",
    "TRACE_FLOOR_DEG",
    "EpisodeRecord",
    "Lines",
    "PolicyStyle",
    "family_panels",
    "figure_beam_scaling",
    "figure_mi_zvd_commands",
    "figure_mi_zvd_responses",
    "figure_multi_input_vector_diagram",
    "figure_shaping_process",
    "figure_tower_commands",
    "figure_tower_responses",
    "figure_two_mass_mi_zv",
    "figure_vector_diagrams",
    "has_matplotlib",
    "plot_impulses",
    "plot_multi_input_vector_diagram",
    "plot_robustness_curves",
    "plot_sensitivity_curves",
    "plot_swing_traces",
    "plot_time_responses",
    "plot_vector_diagram",
    "policy_family",
    "policy_label",
    "policy_style",
    "save_figure",
    "write_comparison_plots",
]


def _pyplot() -> Any:
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError('plotting needs matplotlib: pip install "crane-shaping[plot]"') from exc
    return plt


def has_matplotlib() -> bool:
    """Whether matplotlib (the ``plot`` extra) is importable."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return False
    return True


def _agg_pyplot() -> Any:
    """Return ``matplotlib.pyplot`` on the Agg backend (for the file writers)."""
    try:
        import matplotlib
    except ImportError as exc:
        raise ImportError('plotting needs matplotlib: pip install "crane-shaping[plot]"') from exc
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Figure, path: str | Path) -> Path:
    """Lay out ``fig``, write it as a PNG at 100 dpi to ``path`` and close it; return the path.

    A figure without a layout engine is laid out by ``tight_layout``; one made
    with ``layout="constrained"`` keeps its engine.
    """
    out = Path(path)
    if fig.get_layout_engine() is None:
        fig.tight_layout()
    fig.savefig(out, dpi=100)
    _agg_pyplot().close(fig)
    return out


def policy_label(name: str) -> str:
    """Return the legend label of a policy: its shaper's label in the table, else its name."""
    info = SHAPER_TABLE.get(name)
    return info.label if info is not None else name


# ------------------------------------------------------------------ policy styles
FAMILIES: tuple[str, ...] = (
    "reference",
    "single-input shapers",
    "multi-input shapers",
    "feedback",
    "learned",
)
"""The families of policies, in the order of the panels: the unshaped reference,
single-input shapers and multi-input designs of :data:`baselines.shapers.SHAPER_TABLE`,
the feedback baselines (:data:`baselines.evaluation.FEEDBACK`) and the learned agents
(every other name: the ``crane_shaping.policies`` plugins)."""

REFERENCE_POLICY = "unshaped"
"""The policy every family panel shows beside its own, as the reference."""


class PolicyStyle(NamedTuple):
    """How a policy is drawn in every figure (:func:`policy_style`).

    Attributes
    ----------
    colour : str
        Line and marker colour (``#rrggbb``).
    marker : str
        Matplotlib marker (a filled one, so that it can be drawn open).
    family : str
        One of :data:`FAMILIES`.
    """

    colour: str
    marker: str
    family: str

    @property
    def linestyle(self) -> str:
        """Line style of the family: solid, dash-dot for feedback, dashed for learned."""
        return {"feedback": "-.", "learned": "--"}.get(self.family, "-")


_NAMED_STYLES: dict[str, tuple[str, str]] = {
    # the reference
    "unshaped": ("#000000", "o"),
    # single-input shapers (matplotlib's tab10 without its grey)
    "zv": ("#1f77b4", "s"),
    "zvd": ("#ff7f0e", "^"),
    "zvdd": ("#2ca02c", "v"),
    "zvdn": ("#98df8a", ">"),
    "mzv": ("#d62728", "D"),
    "ei": ("#9467bd", "P"),
    "ei2hump": ("#17becf", "X"),
    "ei3hump": ("#bcbd22", "*"),
    "um_zv": ("#e377c2", "h"),
    "um_zvd": ("#8c564b", "p"),
    "si": ("#c49c94", "<"),
    "si_20": ("#0804f9", "d"),
    "si_40": ("#3c4d03", ">"),
    # multi-input designs
    "mi_zv": ("#e6550d", "^"),
    "mi_zvd": ("#31a354", "v"),
    "solver": ("#756bb1", "D"),
    "robust_slew": ("#d6616b", "P"),
    # feedback baselines
    "lqr": ("#000075", "H"),
    "lqr_base": ("#ce6dbd", "X"),
    "pd": ("#7f7f7f", "<"),
    "zvd_lqr": ("#469990", "8"),
}
"""Colour and marker of each policy the suite names (CIE76 colour difference at least
20 between any two policies of a crane's default comparison, and no marker twice among
them; matplotlib has 15 filled markers, so a learned agent's may repeat a shaper's,
told apart by its colour and dashed line)."""

_LEARNED_STYLES: tuple[tuple[str, str], ...] = (
    ("#a6761d", ">"),
    ("#66a61e", "*"),
    ("#e6ab02", "d"),
    ("#f032e6", "h"),
    ("#800000", "p"),
    ("#4b0082", "<"),
)
"""Styles of learned agents (and of other names the suite does not know), picked
by the CRC-32 of the name: the same name gets the same style in every figure."""

_SPARE_STYLES: tuple[tuple[str, str], ...] = (
    ("#393b79", "d"),
    ("#8c6d31", "h"),
    ("#843c39", "8"),
    ("#637939", "p"),
)
"""Styles of shapers and feedback baselines added to the tables after this one was
written, picked by the CRC-32 of the name."""


def policy_family(name: str) -> str:
    """Return the family (:data:`FAMILIES`) of the policy called ``name``.

    ``unshaped`` is the reference; a name of :data:`baselines.shapers.SHAPER_TABLE`
    is a single-input or multi-input shaper by its ``inputs``; a name of
    :data:`baselines.evaluation.FEEDBACK` (on any env) a feedback baseline;
    every other name a learned agent.
    """
    if name == REFERENCE_POLICY:
        return "reference"
    info = SHAPER_TABLE.get(name)
    if info is not None:
        return "single-input shapers" if info.inputs == "single" else "multi-input shapers"
    if any(name in table for table in FEEDBACK.values()):
        return "feedback"
    return "learned"


def policy_style(name: str) -> PolicyStyle:
    """Return the colour, marker and family of a policy, the same in every figure.

    The suite's own policies have a fixed style (one colour per policy; no two
    policies of a crane's default comparison share one); other names get one
    of a small set by a hash of the name (deterministic, not guaranteed
    distinct).

    Parameters
    ----------
    name : str
        The policy's name in the comparison (``"zvd"``, ``"planar-ppo-residual"``).

    Returns
    -------
    PolicyStyle
        ``(colour, marker, family)``; ``.linestyle`` the family's line style.
    """
    family = policy_family(name)
    if name in _NAMED_STYLES:
        colour, marker = _NAMED_STYLES[name]
    else:
        pool = _LEARNED_STYLES if family == "learned" else _SPARE_STYLES
        colour, marker = pool[zlib.crc32(name.encode("utf-8")) % len(pool)]
    return PolicyStyle(colour, marker, family)


def family_panels(names: Sequence[str], max_lines: int = 6) -> list[tuple[str, list[str]]]:
    """Group policies into panels by family, at most ``max_lines`` policies per panel.

    Each panel holds the reference (``unshaped``, if among ``names``) and
    policies of one family, in the order of ``names``; a family too large for
    one panel is split into panels of nearly equal size, titled
    ``"<family> (1 of 2)"``.

    Parameters
    ----------
    names : sequence of str
        Policy names.
    max_lines : int
        Most policies in a panel, the reference included (>= 2).

    Returns
    -------
    list of (str, list of str)
        ``(title, names)`` per panel, families in the order of :data:`FAMILIES`.

    Raises
    ------
    ValueError
        If ``max_lines`` < 2.
    """
    if max_lines < 2:
        raise ValueError(f"max_lines must be >= 2, got {max_lines}")
    reference = [n for n in names if n == REFERENCE_POLICY]
    room = max_lines - len(reference)
    panels: list[tuple[str, list[str]]] = []
    for family in FAMILIES[1:]:
        members = [n for n in names if n != REFERENCE_POLICY and policy_family(n) == family]
        if not members:
            continue
        k = math.ceil(len(members) / room)
        sizes = [len(members) // k + (i < len(members) % k) for i in range(k)]
        starts = np.cumsum([0, *sizes]).tolist()
        chunks = [members[a:b] for a, b in itertools.pairwise(starts)]
        for i, chunk in enumerate(chunks):
            title = family if k == 1 else f"{family} ({i + 1} of {k})"
            panels.append((title, [*reference, *chunk]))
    if not panels and reference:
        panels.append(("reference", reference))
    return panels


Lines = Mapping[str, tuple[ArrayLike, ArrayLike]]
"""Lines to draw by legend label: ``label -> (x values, y values)``."""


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
        The axis, one curve per shaper (residual vibration in percent).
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
        The axis, with one vector per impulse and their resultant.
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
        The axis, with every input's impulse vectors and their resultant.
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
    traces: Lines, *, log: bool = False, floor_deg: float = 1e-3, ax: Axes | None = None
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
        The axis, one line per policy.
    """
    lines = {label: (np.asarray(t, dtype=float), amp) for label, (t, amp) in traces.items()}
    return _plot_degrees(lines, log, floor_deg, ax, None, ("time (s)", "swing amplitude (deg)"))


def plot_robustness_curves(
    curves: Lines, *, log: bool = True, floor_deg: float = 1e-3, ax: Axes | None = None
) -> Axes:
    """Residual swing against the plant's natural-frequency error, one line per policy.

    Each policy's points are joined in order of increasing error.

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
        The axis, one line of points per policy.
    """
    lines = {}
    for label, (err, res) in curves.items():
        e = np.asarray(err, dtype=float)
        order = np.argsort(e)
        lines[label] = (100.0 * e[order], np.asarray(res, dtype=float)[order])
    labels = ("natural-frequency error (%)", "residual swing (deg)")
    return _plot_degrees(lines, log, floor_deg, ax, "o", labels)


def _plot_degrees(
    lines: Mapping[str, tuple[NDArray[np.float64], ArrayLike]],
    log: bool,
    floor_deg: float,
    ax: Axes | None,
    marker: str | None,
    labels: tuple[str, str],
) -> Axes:
    """Draw ``label -> (x, angle in rad)`` lines in degrees, optionally on a floored log axis.

    ``labels`` are the x and y axis labels; returns the axis (``ax`` or a new one).
    """
    axis = _axes(ax)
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
    axis.set_xlabel(labels[0])
    axis.set_ylabel(labels[1])
    return axis


def plot_time_responses(
    traces: Lines,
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
        The axis, one line per label.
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
        The axis, one stem per non-zero impulse.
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


# ------------------------------------------------------------------ the comparison's files
TRACE_FLOOR_DEG = 1e-3
"""Floor of the swing traces' logarithmic axis (deg): smaller amplitudes are drawn on it."""

LOWEST_FLOOR_DEG = 1e-6
"""Lowest floor of the residual-swing axes (deg): smaller means are drawn on it, open."""

ROBUSTNESS_SETS = ("nominal", "frequency", "wide")
"""Scenario sets of the robustness curves (their plants differ by the frequency error only)."""

_FLOOR_STYLE: dict[str, Any] = {"color": "0.55", "linestyle": ":", "linewidth": 1.0, "zorder": 0}


def _curve(result: EvaluationResult, column: str = "residual_swing") -> tuple[Any, Any]:
    """Mean of ``column`` against the frequency error (:data:`ROBUSTNESS_SETS`), sorted by error."""
    freq = result.select(scenario_set=ROBUSTNESS_SETS)
    errors = sorted({float(e) for e in freq.column("frequency_error")})
    means = [float(np.mean(freq.select(frequency_error=e).values(column))) for e in errors]
    return np.array(errors), np.array(means)


def _short_name(env_id: str) -> str:
    info = ENVS.get(env_id)
    return info.short_name if info is not None else env_name(env_id)


def _log_floor(values_deg: Sequence[ArrayLike], lowest: float = LOWEST_FLOOR_DEG) -> float:
    """Return the decade at or below the smallest positive value (degrees), at least ``lowest``."""
    parts = [np.ravel(np.asarray(v, dtype=float)) for v in values_deg]
    flat = np.concatenate(parts) if parts else np.zeros(0)
    positive = flat[np.isfinite(flat) & (flat > 0.0)]
    if not positive.size:
        return lowest
    return max(lowest, 10.0 ** math.floor(math.log10(float(positive.min()))))


def _floor_axis(ax: Axes, floor: float, top: float, *, line: bool = True) -> None:
    """Logarithmic y axis from just under ``floor`` (so lines on it show) to over ``top``.

    With ``line``, the floor is drawn as a dotted line (where values were put on it).
    """
    ax.set_yscale("log")
    if line:
        ax.axhline(floor, gid="log-floor", **_FLOOR_STYLE)
    ax.set_ylim(floor / 2.5, max(top, floor) * 2.5)


def _policy_line(
    ax: Axes,
    name: str,
    x: ArrayLike,
    y_deg: ArrayLike,
    *,
    floor: float | None,
    dense: bool,
    slot: tuple[int, int] = (0, 1),
    label: str | None = None,
) -> bool:
    """Draw one policy's line in its style; return whether a value was under ``floor``.

    With ``floor`` (a logarithmic axis) values at or under it (zeros included)
    are drawn on it; ``dense`` lines (time series) carry their marker every
    eighth of the line, shifted by ``slot = (index, count)`` so that the
    markers of lines on top of each other stay apart; other lines have a
    marker at every point, open where the value was floored. Each later slot
    is drawn a little thinner and smaller, so that a line on top of an
    earlier one (ZVD and EI at a small vtol nearly coincide) leaves it visible.
    """
    style = policy_style(name)
    xs = np.asarray(x, dtype=float)
    ys = np.asarray(y_deg, dtype=float)
    below = np.zeros(ys.shape, dtype=bool)
    if floor is not None:
        below = ~np.isnan(ys) & ~(ys > floor)  # NaN: a break in the line
        ys = np.where(below, floor, ys)
    kwargs: dict[str, Any] = {
        "color": style.colour,
        "marker": style.marker,
        "linestyle": style.linestyle,
        "label": policy_label(name) if label is None else label,
        "gid": f"policy:{name}",
    }
    k = 2 if style.family == "reference" else min(slot[0], 5)  # the reference: medium
    size = 9.0 - 0.8 * k
    kwargs["markersize"] = size
    if dense:
        step = max(1, ys.size // 8)
        kwargs["markevery"] = (slot[0] * step // max(1, slot[1]), step)
        kwargs["linewidth"] = 2.2 - 0.2 * k
    else:
        kwargs["linewidth"] = 2.6 - 0.3 * k
    ax.plot(xs, ys, **kwargs)
    if not dense and below.any():
        ax.plot(
            xs[below],
            ys[below],
            linestyle="none",
            marker=style.marker,
            markersize=size,
            color=style.colour,
            markerfacecolor="white",
            markeredgecolor=style.colour,
            gid=f"floored:{name}",
        )
    return bool(below.any())


def _row_legend(axes_row: Sequence[Axes], title: str, extra: Sequence[Any] = ()) -> None:
    """One legend for a row of panels, outside to the right of its last panel."""
    handles: dict[str, Any] = {}
    for ax in axes_row:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(lab, h)
    for h in extra:
        handles.setdefault(h.get_label(), h)
    axes_row[-1].legend(
        list(handles.values()),
        list(handles),
        title=title,
        loc="upper left",
        bbox_to_anchor=(1.03, 1.0),
        borderaxespad=0.0,
        fontsize="small",
        title_fontsize="small",
        alignment="left",
    )


def _floor_handle(floor: float) -> Any:
    from matplotlib.lines import Line2D

    return Line2D([], [], label=f"under {floor:g}°: drawn on this line", **_FLOOR_STYLE)


def _drive_only(name: str, present: Sequence[str], columns: Sequence[str]) -> str:
    """Legend label of a policy, naming the drives it ran on if not on every column's."""
    label = policy_label(name)
    if set(present) >= set(columns):
        return label
    return f"{label} ({', '.join(present)} drive only)"


def _traces_figure(
    env_id: str,
    names: Sequence[str],
    env_specs: Sequence[PolicySpec],
    drives: Sequence[str],
    modes: Sequence[str],
) -> Figure:
    """Swing traces on the nominal plant (seed 0): family panels by row, drives by column."""
    plt = _agg_pyplot()
    traces = {
        d: record_traces(env_specs, nominal_scenarios(env_id, (0,), env_kwargs=DRIVES[d])[0])
        for d in drives
    }
    per_drive: list[str | None] = list(modes) if modes else [None]
    columns = [(d, m) for d in drives for m in per_drive]
    panels = family_panels(names)
    fig, axes = plt.subplots(
        len(panels),
        len(columns),
        figsize=(3.9 * len(columns) + 3.2, 2.6 * len(panels) + 0.9),
        sharex=True,
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    top = 1.0
    for d in drives:
        for r in traces[d].values():
            for amp in [r.swing_amplitude, *r.mode_swings.values()]:
                if amp is not None and amp.size:
                    top = max(top, float(np.degrees(np.max(amp))))
    floored = False
    for i, (title, members) in enumerate(panels):
        for j, (d, mode) in enumerate(columns):
            ax = axes[i][j]
            here = [n for n in members if n in traces[d]]
            for n in here:
                r = traces[d][n]
                amp = r.mode_swings[mode] if mode is not None else r.swing_amplitude
                ran = [dd for dd in drives if n in traces[dd]]
                floored |= _policy_line(
                    ax,
                    n,
                    np.asarray(r.time, dtype=float),
                    np.degrees(np.asarray(amp, dtype=float)),
                    floor=TRACE_FLOOR_DEG,
                    dense=True,
                    slot=(members.index(n), len(members)),
                    label=_drive_only(n, ran, drives),
                )
            _floor_axis(ax, TRACE_FLOOR_DEG, top)
            if i == 0:
                ax.set_title(f"{d} drive" + (f", {mode} swing" if mode else ""))
            if i == len(panels) - 1:
                ax.set_xlabel("time (s)")
            if j == 0:
                ax.set_ylabel("swing (deg, log scale)")
        _row_legend(axes[i], title, [_floor_handle(TRACE_FLOOR_DEG)] if floored else ())
    fig.suptitle(
        f"{env_name(env_id)}: payload swing amplitude during one move (nominal plant, seed 0)"
    )
    return fig


def _with_gaps(x: NDArray[np.float64], y: NDArray[np.float64]) -> tuple[Any, Any]:
    """Break a curve (NaN) where its x spacing is over 1.5 times its smallest (untested errors)."""
    if x.size < 3:
        return x, y
    gaps = np.diff(x)
    cut = np.nonzero(gaps > 1.5 * gaps.min())[0]
    mid = 0.5 * (x[cut] + x[cut + 1])
    return np.insert(x, cut + 1, mid), np.insert(y.astype(float), cut + 1, np.nan)


def _robustness_figure(env_id: str, env_rows: EvaluationResult, drives: Sequence[str]) -> Figure:
    """Residual swing against the frequency error: family panels by row, drives by column."""
    plt = _agg_pyplot()
    names = env_rows.unique("policy")
    curves = {
        (d, p): _curve(env_rows.select(drive=d, policy=p))
        for d in drives
        for p in names
        if len(env_rows.select(drive=d, policy=p, scenario_set=ROBUSTNESS_SETS))
    }
    floor = _log_floor([np.degrees(c[1]) for c in curves.values()])
    any_below = any(np.any(~(np.degrees(c[1]) > floor)) for c in curves.values())
    top = max([float(np.degrees(np.nanmax(c[1]))) for c in curves.values() if c[1].size] + [1.0])
    panels = family_panels(names)
    fig, axes = plt.subplots(
        len(panels),
        len(drives),
        figsize=(max(4.6 * len(drives), 6.4) + 3.2, 2.7 * len(panels) + 0.9),
        sharex=True,
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    for i, (title, members) in enumerate(panels):
        floored = False
        for j, d in enumerate(drives):
            ax = axes[i][j]
            for n in members:
                if (d, n) not in curves:
                    continue
                err, res = _with_gaps(*curves[(d, n)])
                ran = [dd for dd in drives if (dd, n) in curves]
                floored |= _policy_line(
                    ax,
                    n,
                    100.0 * err,
                    np.degrees(res),
                    floor=floor,
                    dense=False,
                    slot=(members.index(n), len(members)),
                    label=_drive_only(n, ran, drives),
                )
            _floor_axis(ax, floor, top, line=any_below)
            ax.grid(True, which="major", color="0.92", linewidth=0.8)
            if i == 0:
                ax.set_title(f"{d} drive")
            if i == len(panels) - 1:
                ax.set_xlabel("natural-frequency error (%)")
            if j == 0:
                ax.set_ylabel("residual swing (deg, log scale)")
        extra = [_floor_handle(floor)] if floored else []
        _row_legend(axes[i], title, extra)
    fig.suptitle(
        f"{env_name(env_id)}: mean residual swing against the plant's natural-frequency error"
    )
    return fig


def _sensitivity_figure(
    env_id: str,
    env_rows: EvaluationResult,
    env_specs: Sequence[PolicySpec],
    singles: Sequence[str],
    ei_vtol: float,
) -> Figure:
    """Sensitivity curves of the single-input shapers, with the measured ratios (ideal drive)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    plt = _agg_pyplot()
    env = make_env(env_id, **dict(env_specs[0].env_kwargs))
    try:
        model = env.unwrapped.modal_model()
    finally:
        env.close()
    k = int(np.argmin(model.frequencies))
    omega, zeta = float(model.frequencies[k]), float(model.damping_ratios[k])
    panels = [members for _, members in family_panels(singles, max_lines=5)]
    fig, axes = plt.subplots(
        1,
        len(panels),
        figsize=(max(5.2 * len(panels), 7.0), 5.3),
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    ideal = env_rows.select(drive="ideal")
    measured = "unshaped" in env_rows.unique("policy") and bool(
        len(ideal.select(scenario_set=ROBUSTNESS_SETS))
    )
    base = _curve(ideal.select(policy="unshaped"))[1] if measured else None
    robust = env_rows.select(scenario_set=ROBUSTNESS_SETS)
    tested = sorted({float(e) for e in robust.column("frequency_error")} - {0.0})
    top = 0.0
    for ax, members in zip(axes[0], panels, strict=True):
        infos = [SHAPER_TABLE[n] for n in members]
        has_vtol = False
        for k, info in enumerate(infos):
            style = policy_style(info.name)
            shaper = info.design_function(omega, zeta, **info.parameters_for({"vtol": ei_vtol}))
            has_vtol |= "vtol" in info.parameters
            c = sensitivity_curve(shaper, omega, zeta, ratio_range=(0.5, 1.5), n_points=401)
            top = max(top, float(np.max(c.vibration)))
            # curves that coincide (EI at a small vtol and ZVD) stay apart: each later
            # one narrower and dashed over the earlier, wider ones
            ax.plot(
                c.frequency_ratio,
                100.0 * c.vibration,
                color=style.colour,
                linestyle=_SENSITIVITY_DASHES[k % len(_SENSITIVITY_DASHES)],
                linewidth=3.2 - 0.45 * k,
                label=info.label,
                gid=f"policy:{info.name}",
            )
            if base is not None:
                e_n, res = _curve(ideal.select(policy=info.name))
                if e_n.size == base.size:
                    with np.errstate(divide="ignore", invalid="ignore"):
                        ratio = np.where(base > 0.0, res / base, np.nan)
                    ax.plot(
                        1.0 + e_n,
                        100.0 * ratio,
                        linestyle="none",
                        marker=style.marker,
                        color=style.colour,
                        markersize=9.0 - 0.8 * k,
                        markeredgecolor="black",
                        markeredgewidth=0.6,
                        gid=f"measured:{info.name}",
                    )
        handles, _ = ax.get_legend_handles_labels()
        if has_vtol:
            ax.axhline(100.0 * ei_vtol, color="0.3", linestyle=":", linewidth=1.0)
            handles.append(
                Line2D(
                    [], [], color="0.3", linestyle=":", label=f"EI tolerance {100 * ei_vtol:g} %"
                )
            )
        if tested:  # the plants of the robustness sets: shaded, a dotted line at each
            ax.axvspan(1.0 + tested[0], 1.0 + tested[-1], color="0.94", zorder=0)
            for e in tested:
                ax.axvline(1.0 + e, color="0.75", linestyle=":", linewidth=0.9, zorder=0)
            errors = ", ".join(f"{100 * e:+g}" for e in tested)
            handles.append(Patch(color="0.9", label=f"plants tested: {errors} %"))
        if base is not None:
            handles.append(
                Line2D(
                    [],
                    [],
                    linestyle="none",
                    marker="o",
                    color="0.5",
                    markeredgecolor="black",
                    markeredgewidth=0.6,
                    label="simulated, ideal drive (shaper's marker)",
                )
            )
        ax.set_xlabel(r"frequency ratio $\omega / \omega_m$ (plant / design)")
        ax.set_xlim(0.5, 1.5)
        ax.legend(
            handles=handles,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.14),
            ncol=2,
            fontsize="small",
        )
    axes[0][0].set_ylabel("residual vibration (% of unshaped)")
    axes[0][0].set_ylim(0.0, 105.0 * max(top, 0.01))
    fig.suptitle(
        f"{env_name(env_id)}: sensitivity curves of the single-input shapers\n"
        f"designed at {omega / (2 * math.pi):.3f} Hz, the nominal model's lowest mode"
    )
    return fig


_SENSITIVITY_DASHES: tuple[Any, ...] = (
    "-",
    (0, (6, 2)),
    (0, (3, 1.5)),
    (0, (1, 1.2)),
    (0, (6, 1.5, 1, 1.5)),
)
"""Dash patterns of the sensitivity curves of a panel, in order (solid first)."""


def _pareto_figure(env_id: str, points: Sequence[ParetoPoint], names: Sequence[str]) -> Figure:
    """Residual swing against move time, a panel per drive (rows) and scenario set (columns).

    ``names``: the policies in the order of the legend (within it, grouped by family).
    """
    from matplotlib.lines import Line2D

    plt = _agg_pyplot()
    points = [p for p in points if math.isfinite(p.residual) and math.isfinite(p.move_time)]
    drives = list(dict.fromkeys(p.drive for p in points))
    sets = list(dict.fromkeys(p.scenario_set for p in points))
    shown = {p.policy for p in points}
    names = sorted(
        (n for n in names if n in shown),
        key=lambda n: (FAMILIES.index(policy_family(n)), list(names).index(n)),
    )
    order = {n: i for i, n in enumerate(names)}
    floor = _log_floor([[math.degrees(p.residual) for p in points]])
    floored = any(not math.degrees(p.residual) > floor for p in points)
    top = max([math.degrees(p.residual) for p in points if math.isfinite(p.residual)] + [1.0])
    cells = [(d, s) for d in drives for s in sets]
    if len(drives) > 1:  # a row per drive
        n_rows, n_cols = len(drives), len(sets)
    else:  # one drive: the sets on a near-square grid
        n_cols = math.ceil(math.sqrt(len(sets)))
        n_rows = math.ceil(len(sets) / n_cols)
    fig, grid = plt.subplots(
        n_rows,
        n_cols,
        figsize=(5.0 * n_cols + 3.4, 3.8 * n_rows + 0.8),
        sharey=True,
        squeeze=False,
        layout="constrained",
    )
    flat = [ax for row in grid for ax in row]
    for ax in flat[len(cells) :]:
        fig.delaxes(ax)
    for k, (d, s) in enumerate(cells):
        j = k % n_cols
        ax = flat[k]
        here = [p for p in points if p.drive == d and p.scenario_set == s]
        front = sorted((p for p in here if p.on_front), key=lambda p: p.move_time)
        if front:
            t = [p.move_time for p in front]
            r = [max(math.degrees(p.residual), floor) for p in front]
            ax.plot(
                t, r, drawstyle="steps-post", color="0.35", linewidth=1.2, zorder=1, gid="front"
            )
        # the front first, the dominated (open, see-through) over it: coincident points show
        for p in sorted(here, key=lambda p: (not p.on_front, order[p.policy])):
            style = policy_style(p.policy)
            y = math.degrees(p.residual)
            ax.plot(
                [p.move_time],
                [max(y, floor)],
                linestyle="none",
                marker=style.marker,
                markersize=9 if p.on_front else 7,
                color=style.colour,
                markerfacecolor=style.colour if p.on_front else "none",
                markeredgecolor="black" if p.on_front else style.colour,
                markeredgewidth=0.8 if p.on_front else 1.5,
                zorder=3,
                label=policy_label(p.policy),
                gid=f"policy:{p.policy}",
            )
        _floor_axis(ax, floor, top, line=floored)
        ax.grid(True, which="major", color="0.92", linewidth=0.8)
        title = SCENARIO_SETS[s].title if s in SCENARIO_SETS else s
        ax.set_title(
            f"{title}\n{d} drive: {len(front)} of {len(here)} on the front", fontsize="medium"
        )
        ax.set_xlabel("mean move time (s)")
        if j == 0:
            ax.set_ylabel("mean residual swing (deg, log scale)")
    handles = [
        Line2D(
            [],
            [],
            linestyle="none",
            marker=policy_style(n).marker,
            color=policy_style(n).colour,
            markersize=8,
            label=policy_label(n),
        )
        for n in names
    ]
    handles += [
        Line2D(
            [],
            [],
            linestyle="none",
            marker="o",
            markersize=8,
            color="0.6",
            markeredgecolor="black",
            label="filled, black edge: on the front",
        ),
        Line2D(
            [],
            [],
            linestyle="none",
            marker="o",
            markersize=7,
            color="0.6",
            markerfacecolor="none",
            markeredgewidth=1.5,
            label="open: dominated",
        ),
        Line2D([], [], color="0.35", linewidth=1.2, label="the front (step line)"),
    ]
    if floored:
        handles.append(_floor_handle(floor))
    fig.legend(handles=handles, loc="outside right upper", fontsize="small")
    fig.suptitle(
        f"{env_name(env_id)}: Pareto view, mean residual swing against mean move time "
        "(lower left is better)",
        x=0.01,
        ha="left",
    )
    return fig


def write_comparison_plots(
    result: EvaluationResult,
    specs: Sequence[PolicySpec],
    out: Path,
    *,
    drives: Sequence[str],
    ei_vtol: float,
) -> list[Path]:
    """Write the PNG plots of a comparison into ``out``; return their paths.

    Per env (``<env>`` its short name in :data:`baselines.evaluation.ENVS`):

    ``traces_<env>.png``
        The payload swing of each policy on one move (nominal plant, seed 0;
        per mode where there are several), by drive.
    ``robustness_<env>.png``
        The mean residual swing against the natural-frequency error (if the
        table has the ``frequency`` or ``wide`` set; the nominal set at 0 %).
    ``sensitivity_<env>.png``
        The single-input shapers' sensitivity curves at the nominal model's
        lowest mode, with the measured ratios to the unshaped residual
        (ideal drive) on top.
    ``pareto_<env>.png``
        Mean residual swing against mean move time per drive and scenario
        set, the front (:mod:`baselines.evaluation.pareto`) joined by a step
        line.

    Every policy has its colour and marker (:func:`policy_style`) in every
    figure; the traces and robustness curves are split into panels by family
    (:func:`family_panels`: at most six lines each, the unshaped reference in
    each), with one legend per row outside the panels. Logarithmic axes
    start just under a floor drawn as a dotted line: values under it (zeros
    included) are drawn on it (open markers on the robustness curves), and
    the legend says so.

    Parameters
    ----------
    result : EvaluationResult
        The comparison's table.
    specs : sequence of PolicySpec
        Its policies (rebuilt for the traces).
    out : Path
        Output folder.
    drives : sequence of str
        Drives of the comparison (``"ideal"``, ``"realistic"``).
    ei_vtol : float
        EI tolerance (fraction), for the sensitivity curves.

    Raises
    ------
    ImportError
        Without matplotlib.
    """
    written: list[Path] = []
    all_points = pareto_points(result)
    for env_id in result.unique("env_id"):
        short = _short_name(env_id)
        env_rows = result.select(env_id=env_id)
        names = env_rows.unique("policy")
        env_specs = [s for s in specs if s.applies_to(env_id) and s.name in names]
        modes = [c.removeprefix("residual_swing_") for c in mode_columns(env_rows)]
        fig = _traces_figure(env_id, names, env_specs, drives, modes)
        written.append(save_figure(fig, out / f"traces_{short}.png"))
        sets = env_rows.unique("scenario_set")
        if {"frequency", "wide"} & set(sets):
            fig = _robustness_figure(env_id, env_rows, drives)
            written.append(save_figure(fig, out / f"robustness_{short}.png"))
        singles = [n for n in names if n in SHAPER_TABLE and SHAPER_TABLE[n].inputs == "single"]
        if singles and env_specs:
            fig = _sensitivity_figure(env_id, env_rows, env_specs, singles, ei_vtol)
            written.append(save_figure(fig, out / f"sensitivity_{short}.png"))
        points = [p for p in all_points if p.env_id == env_id]
        if points:
            fig = _pareto_figure(env_id, points, names)
            written.append(save_figure(fig, out / f"pareto_{short}.png"))
    return written


# ------------------------------------------------------------------ the paper's figures
class EpisodeRecord(Protocol):
    """A recorded episode, as the reproduction's figures read it.

    :class:`baselines.reproduction.episodes.EpisodeTrace` is one.
    """

    @property
    def time(self) -> NDArray[np.float64]:
        """Sample times (s): the reset, then the end of each control step."""
        ...

    @property
    def signals(self) -> Mapping[str, NDArray[np.float64]]:
        """States sampled at :attr:`time` (m, rad)."""
        ...

    @property
    def commands(self) -> Mapping[str, NDArray[np.float64]]:
        """Commands held over each control step (N, m/s, rad/s)."""
        ...

    @property
    def step_times(self) -> NDArray[np.float64]:
        """Start time of each control step (s)."""
        ...


_DASHED = {"linestyle": "--"}
_DOTTED = {"linestyle": ":", "linewidth": 2.0}


def _legends_outside(fig: Figure) -> Figure:
    """Move every axes' legend to the right of its panel, where it covers no data; return ``fig``.

    The paper's figures are stacked panels of time responses whose curves fill
    the panel: matplotlib's "best" place still covers some of them.
    """
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is None:
            continue
        title = legend.get_title().get_text() or None
        ax.legend(
            handles=list(legend.legend_handles),
            labels=[t.get_text() for t in legend.get_texts()],
            title=title,
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
            borderaxespad=0.0,
            fontsize="small",
        )
    return fig


def figure_shaping_process(omega: float, zeta: float, dt: float) -> Figure:
    """Seed Fig. 1: a step reference, a ZV shaper and the shaped command.

    Parameters
    ----------
    omega : float
        Design frequency of the ZV shaper (rad/s).
    zeta : float
        Its damping ratio.
    dt : float
        Sample period of the commands (s).
    """
    plt = _agg_pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.4))
    ref = step_command(2.0, dt, t_step=0.25)
    shaper = zv(omega, zeta)
    shaped = shape_samples(ref.values, dt, shaper)
    t = np.arange(shaped.size) * dt
    plot_time_responses(
        {"step": (t, np.concatenate((ref.values, np.full(shaped.size - ref.n_samples, 1.0))))},
        ylabel="command",
        steps=True,
        ax=axes[0],
    )
    plot_impulses(shaper, label=f"ZV at {omega / (2 * math.pi):.3g} Hz", ax=axes[1])
    axes[1].set_xlim(-0.1, 2.0)
    plot_time_responses({"shaped command": (t, shaped)}, ylabel="command", steps=True, ax=axes[2])
    axes[0].set_title("reference command")
    axes[1].set_title("* input shaper")
    axes[2].set_title("= shaped command")
    return _legends_outside(fig)


def figure_vector_diagrams(sequence_a: Shaper, sequence_b: Shaper, omega: float) -> Figure:
    """Seed Figs. 2-3: two impulses and their resultant; a third vector opposite it.

    Parameters
    ----------
    sequence_a, sequence_b : Shaper
        The two-impulse sequence and the three-impulse one.
    omega : float
        Frequency of the diagrams (rad/s).
    """
    plt = _agg_pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 5))
    plot_vector_diagram(sequence_a, omega, ax=axes[0])
    axes[0].set_title("Figs. 2-3: 0.6 at 0, 0.4 at T/4; resultant")
    plot_vector_diagram(sequence_b, omega, ax=axes[1])
    axes[1].set_title("Sec. II: a third vector opposite A_R")
    return _legends_outside(fig)


def figure_multi_input_vector_diagram(
    shaper: MultiInputShaper, modal_model: ModalModelLike, title: str
) -> Figure:
    """Seed Figs. 4-5: the multi-input vector diagram of a shaper's first mode.

    Parameters
    ----------
    shaper : MultiInputShaper
        The sequences.
    modal_model : ModalModelLike
        Gains, frequency and damping of the mode.
    title : str
        Figure title.
    """
    plt = _agg_pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    plot_multi_input_vector_diagram(shaper, modal_model, ax=ax)
    ax.set_title(title)
    return _legends_outside(fig)


def _plot_episodes(
    ax: Axes,
    episodes: Mapping[str, EpisodeRecord],
    key: str,
    ylabel: str,
    *,
    commands: bool = False,
    scale: float = 1.0,
    styles: Mapping[str, Mapping[str, Any]] | None = None,
) -> None:
    """Draw the signal ``key`` of each episode (its held command with ``commands``), by label."""
    if commands:
        lines = {label: (e.step_times, e.commands[key]) for label, e in episodes.items()}
    else:
        lines = {label: (e.time, e.signals[key]) for label, e in episodes.items()}
    plot_time_responses(lines, ylabel=ylabel, scale=scale, steps=commands, styles=styles, ax=ax)


def _plot_input_sum(
    ax: Axes,
    t: ArrayLike,
    u1: NDArray[np.float64],
    u2: NDArray[np.float64],
    labels: tuple[str, str, str],
    ylabel: str,
) -> None:
    """Draw two inputs' held commands and their sum (labels in that order; dashed, dotted)."""
    first, second, total = labels
    plot_time_responses(
        {first: (t, u1), second: (t, u2), total: (t, u1 + u2)},
        ylabel=ylabel,
        steps=True,
        styles={second: _DASHED, total: _DOTTED},
        ax=ax,
    )


def _colour(name: str) -> dict[str, Any]:
    """Line keyword arguments of the policy ``name``'s colour (:func:`policy_style`)."""
    return {"color": policy_style(name).colour}


_MI_ZV_DASHED = {"unshaped": _colour("unshaped"), "MI-ZV": {**_DASHED, **_colour("mi_zv")}}
"""Line styles of the unshaped-against-MI-ZV panels (the policies' colours)."""

_UNSCALED_COLOUR = "#b15928"
"""Colour of the unscaled MI-ZV of Fig. 9, a variant that is no policy of the comparison."""


def figure_two_mass_mi_zv(unshaped: EpisodeRecord, mi_zv: EpisodeRecord) -> Figure:
    """Seed Fig. 7: the two-mass model's forces and ``x2``, unshaped and MI-ZV.

    Parameters
    ----------
    unshaped, mi_zv : EpisodeRecord
        The two episodes (signals ``x2``, ``vibration`` in m; commands ``u1``,
        ``u2`` in N).
    """
    plt = _agg_pyplot()
    pair = {"unshaped": unshaped, "MI-ZV": mi_zv}
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    labels = ("u1 (unshaped bang-coast-bang)", "u2 (MI-ZV)", "u1 + u2")
    forces = mi_zv.commands
    _plot_input_sum(axes[0], mi_zv.step_times, forces["u1"], forces["u2"], labels, "force (N)")
    axes[0].set_title("Fig. 7(a): commands")
    _plot_episodes(axes[1], pair, "x2", "x2 (m)", styles=_MI_ZV_DASHED)
    axes[1].set_title("Fig. 7(b): response of x2")
    _plot_episodes(
        axes[2],
        pair,
        "vibration",
        "x2 about its rigid-body motion (mm)",
        scale=1000.0,
        styles=_MI_ZV_DASHED,
    )
    return _legends_outside(fig)


def figure_beam_scaling(traces: Mapping[str, EpisodeRecord], length: float) -> Figure:
    """Seed Fig. 9: the beam-spring-mass model, unshaped, unscaled and scaled MI-ZV.

    Parameters
    ----------
    traces : mapping of str to EpisodeRecord
        ``"unshaped"``, ``"unscaled"`` and ``"scaled"`` (signals ``x3``,
        ``deflection`` in m; commands ``x1`` in m/s, ``theta`` in rad/s).
    length : float
        Beam length L (m).
    """
    plt = _agg_pyplot()
    labels = {
        "unshaped": "unshaped",
        "unscaled": "MI-ZV, unscaled (eqs. 4-5)",
        "scaled": "MI-ZV, scaled (eq. 9)",
    }
    styles = {
        labels["unshaped"]: _colour("unshaped"),
        labels["unscaled"]: {"linestyle": "-.", "color": _UNSCALED_COLOUR},
        labels["scaled"]: {**_DASHED, **_colour("mi_zv")},
    }
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    tr = traces["unshaped"]
    plot_time_responses(
        {
            "x1 (all three)": (tr.step_times, tr.commands["x1"]),
            **{
                f"theta, {labels[k]}": (traces[k].step_times, traces[k].commands["theta"])
                for k in ("unscaled", "scaled")
            },
        },
        ylabel="velocity command (m/s, rad/s)",
        steps=True,
        ax=axes[0],
    )
    axes[0].set_title(f"Fig. 9: beam-spring-mass, L = {length:g} m; commands")
    episodes = {labels[k]: traces[k] for k in labels}
    _plot_episodes(axes[1], episodes, "x3", "x3 (m)", styles=styles)
    deflection = "spring deflection x3 - e - L0 (mm)"
    _plot_episodes(axes[2], episodes, "deflection", deflection, scale=1000.0, styles=styles)
    return _legends_outside(fig)


def figure_tower_commands(unshaped: EpisodeRecord, mi_zv: EpisodeRecord, drive: str) -> Figure:
    """Seed Fig. 11: the tower crane's base and slew commands and motions, unshaped and MI-ZV.

    Parameters
    ----------
    unshaped, mi_zv : EpisodeRecord
        The two episodes (signals ``base_y`` in m, ``slew`` in rad; commands
        in m/s and rad/s).
    drive : str
        Drive of the episodes, for the title.
    """
    plt = _agg_pyplot()
    pair = {"unshaped": unshaped, "MI-ZV": mi_zv}
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for ax, key, commands, ylabel, scale in (
        (axes[0][0], "base_y", True, "base velocity command (m/s)", 1.0),
        (axes[0][1], "slew", True, "slew rate command (rad/s)", 1.0),
        (axes[1][0], "base_y", False, "base position (m)", 1.0),
        (axes[1][1], "slew", False, "slew angle (deg)", 180.0 / math.pi),
    ):
        _plot_episodes(ax, pair, key, ylabel, commands=commands, scale=scale, styles=_MI_ZV_DASHED)
    axes[0][0].set_title(f"Fig. 11: base (perpendicular to the jib), {drive} drive")
    axes[0][1].set_title("Fig. 11: slewing")
    return _legends_outside(fig)


def figure_tower_responses(unshaped: EpisodeRecord, mi_zv: EpisodeRecord) -> Figure:
    """Seed Fig. 12: the tower crane's tangential and radial swing, unshaped and MI-ZV.

    Parameters
    ----------
    unshaped, mi_zv : EpisodeRecord
        The two episodes (signals ``tangential``, ``radial`` in rad).
    """
    plt = _agg_pyplot()
    pair = {"unshaped": unshaped, "MI-ZV": mi_zv}
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    for ax, key, title in (
        (axes[0], "tangential", "tangential (beta)"),
        (axes[1], "radial", "radial"),
    ):
        ylabel = f"{title} swing (deg)"
        _plot_episodes(ax, pair, key, ylabel, scale=180.0 / math.pi, styles=_MI_ZV_DASHED)
    axes[0].set_title("Fig. 12: payload responses, l = 1.245 m, r = 0.8 m")
    return _legends_outside(fig)


def figure_mi_zvd_commands(shaper: MultiInputShaper, dt: float, move: EpisodeRecord) -> Figure:
    """Seed Fig. 13: MI-ZVD commands for a unit step (library) and in the two-mass move.

    Parameters
    ----------
    shaper : MultiInputShaper
        The MI-ZVD sequences of the inputs ``u1`` and ``u2``.
    dt : float
        Sample period of the step's commands (s).
    move : EpisodeRecord
        The two-mass episode with MI-ZVD (commands ``u1``, ``u2`` in N).
    """
    plt = _agg_pyplot()
    step = step_command(3.0, dt)
    u1s = shape_samples(step.values, dt, shaper["u1"])
    u2s = shape_samples(step.values, dt, shaper["u2"])
    n13 = min(u1s.size, u2s.size)
    ts = np.arange(n13) * dt
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5))
    labels = ("u1 (ZV)", "u2", "u_s = u1 + u2 (ZVD)")
    _plot_input_sum(axes[0], ts, u1s[:n13], u2s[:n13], labels, "command (per unit step)")
    axes[0].set_title("Fig. 13: MI-ZVD for a step reference")
    forces = move.commands
    _plot_input_sum(axes[1], move.step_times, forces["u1"], forces["u2"], labels, "force (N)")
    axes[1].set_title("MI-ZVD forces in the two-mass move")
    return _legends_outside(fig)


def figure_mi_zvd_responses(traces: Mapping[str, EpisodeRecord], title: str) -> Figure:
    """Seed Figs. 14-15: ``x2`` of the two-mass model, unshaped, ZV on u1 and MI-ZVD.

    Fig. 14 on the nominal plant, Fig. 15 on the plant with the frequency error.

    Parameters
    ----------
    traces : mapping of str to EpisodeRecord
        ``"unshaped"``, ``"zv"`` and ``"mi_zvd"`` (signals ``x2``,
        ``vibration`` in m).
    title : str
        Title of the upper panel.
    """
    plt = _agg_pyplot()
    names = {"unshaped": "unshaped", "zv": "ZV on u1", "mi_zvd": "MI-ZVD"}
    sty = {
        names["unshaped"]: _colour("unshaped"),
        names["zv"]: {"linestyle": "-.", **_colour("zv")},
        names["mi_zvd"]: {**_DASHED, **_colour("mi_zvd")},
    }
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    episodes = {names[k]: traces[k] for k in names}
    _plot_episodes(axes[0], episodes, "x2", "x2 (m)", styles=sty)
    vibration = "x2 about its rigid-body motion (mm)"
    _plot_episodes(axes[1], episodes, "vibration", vibration, scale=1000.0, styles=sty)
    axes[0].set_title(f"{title}: response of x2")
    return _legends_outside(fig)
