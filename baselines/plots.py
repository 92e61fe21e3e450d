"""Every plot of the project: shapers, the comparison's figures and the paper's figures.

- Axes-level plots: sensitivity curves, single- and multi-input vector
  diagrams, impulse sequences, payload swing traces, robustness curves
  (residual swing against frequency error) and time responses.
- The comparison's PNG files (:func:`write_comparison_plots`, for
  ``crane-shaping compare``): swing traces, robustness and sensitivity curves
  per crane, legends labelled from :data:`baselines.shapers.SHAPER_TABLE`.
- The figures of the paper reproduction (``figure_*``, for
  :mod:`baselines.reproduction`), one function per figure of the seed paper,
  drawn from recorded episodes; :func:`save_figure` writes one.

Matplotlib is an optional dependency (the ``plot`` extra); it is imported only
when a plotting function is called (the file writers select the Agg backend).
Negative impulses are drawn dashed and pointing toward the origin, as in the
seed paper (Sec. II).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from baselines.evaluation import (
    DRIVES,
    ENVS,
    EvaluationResult,
    PolicySpec,
    env_name,
    make_env,
    mode_columns,
    nominal_scenarios,
    record_traces,
)
from baselines.multi_input import ModalModelLike, MultiInputShaper, multi_input_vector_diagram
from baselines.reference_commands import shape_samples, step_command
from baselines.shapers import SHAPER_TABLE, Shaper, sensitivity_curve, vector_diagram, zv

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = [
    "EpisodeRecord",
    "Lines",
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
    "policy_label",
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
    """Lay out ``fig``, write it as a PNG at 100 dpi to ``path`` and close it; return the path."""
    out = Path(path)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    _agg_pyplot().close(fig)
    return out


def policy_label(name: str) -> str:
    """Return the legend label of a policy: its shaper's label in the table, else its name."""
    info = SHAPER_TABLE.get(name)
    return info.label if info is not None else name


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
def _curve(result: EvaluationResult, column: str = "residual_swing") -> tuple[Any, Any]:
    """Mean of ``column`` against the frequency error (nominal set at 0), sorted by error."""
    freq = result.select(scenario_set=("frequency", "nominal"))
    errors = sorted({float(e) for e in freq.column("frequency_error")})
    means = [float(np.mean(freq.select(frequency_error=e).values(column))) for e in errors]
    return np.array(errors), np.array(means)


def _short_name(env_id: str) -> str:
    info = ENVS.get(env_id)
    return info.short_name if info is not None else env_name(env_id)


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
    ``traces_<env>.png``, the payload swing of each policy on one move
    (nominal plant, seed 0; per mode where there are several);
    ``robustness_<env>.png``, the residual swing against the
    natural-frequency error (if the table has the frequency set);
    ``sensitivity_<env>.png``, the single-input shapers' sensitivity curves
    at the nominal model's lowest mode, with the measured ratios to the
    unshaped residual (ideal drive) on top.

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
    plt = _agg_pyplot()
    written: list[Path] = []
    for env_id in result.unique("env_id"):
        short = _short_name(env_id)
        env_rows = result.select(env_id=env_id)
        names = env_rows.unique("policy")
        env_specs = [s for s in specs if s.applies_to(env_id) and s.name in names]

        # swing traces of each policy on one move
        modes = [c.removeprefix("residual_swing_") for c in mode_columns(env_rows)]
        n_rows = max(1, len(modes))
        fig, axes = plt.subplots(
            n_rows, len(drives), figsize=(6 * len(drives), 3.6 * n_rows), squeeze=False
        )
        for j, d in enumerate(drives):
            scenario = nominal_scenarios(env_id, (0,), env_kwargs=DRIVES[d])[0]
            traces = record_traces(env_specs, scenario)
            for i in range(n_rows):
                ax = axes[i][j]
                data: dict[str, tuple[Any, Any]] = {}
                for n, r in traces.items():
                    amp = r.mode_swings[modes[i]] if modes else r.swing_amplitude
                    data[policy_label(n)] = (r.time, amp)
                what = f"{modes[i]} swing" if modes else "swing"
                plot_swing_traces(data, log=True, ax=ax)
                ax.set_title(f"{env_name(env_id)}, {d} drive: {what} (nominal, seed 0)")
        written.append(save_figure(fig, out / f"traces_{short}.png"))

        # robustness curves
        if "frequency" in env_rows.unique("scenario_set"):
            fig, axes = plt.subplots(1, len(drives), figsize=(6 * len(drives), 4), squeeze=False)
            for j, d in enumerate(drives):
                ax = axes[0][j]
                curves = {
                    policy_label(p): _curve(env_rows.select(drive=d, policy=p)) for p in names
                }
                plot_robustness_curves(curves, ax=ax)
                ax.set_title(f"{env_name(env_id)}, {d} drive: residual swing")
            written.append(save_figure(fig, out / f"robustness_{short}.png"))

        # sensitivity curves of the single-input shapers, with measured ratios
        infos = [
            SHAPER_TABLE[n]
            for n in names
            if n in SHAPER_TABLE and SHAPER_TABLE[n].inputs == "single"
        ]
        if infos:
            env = make_env(env_id, **dict(env_specs[0].env_kwargs))
            try:
                model = env.unwrapped.modal_model()
            finally:
                env.close()
            k = int(np.argmin(model.frequencies))
            omega, zeta = float(model.frequencies[k]), float(model.damping_ratios[k])
            overrides = {"vtol": ei_vtol}
            shapers = {
                i.label: i.design_function(omega, zeta, **i.parameters_for(overrides))
                for i in infos
            }
            has_vtol = any("vtol" in i.parameters for i in infos)
            fig, ax = plt.subplots(figsize=(7, 4.5))
            plot_sensitivity_curves(
                shapers,
                omega,
                zeta,
                ratio_range=(0.5, 1.5),
                vtol=ei_vtol if has_vtol else None,
                ax=ax,
            )
            colors = {ln.get_label(): ln.get_color() for ln in ax.get_lines()}
            ideal = env_rows.select(drive="ideal")
            if "unshaped" in names and "frequency" in ideal.unique("scenario_set"):
                _, base = _curve(ideal.select(policy="unshaped"))
                for info in infos:
                    e_n, res = _curve(ideal.select(policy=info.name))
                    with np.errstate(divide="ignore", invalid="ignore"):
                        ratio = np.where(base > 0.0, res / base, np.nan)
                    ax.plot(
                        1.0 + e_n, 100.0 * ratio, "o", color=colors.get(info.label), markersize=5
                    )
                ax.plot([], [], "o", color="0.3", label="simulated, ideal drive")
                ax.legend()
            ax.axvspan(0.8, 1.2, color="0.9", zorder=0)
            ax.set_title(
                f"{env_name(env_id)}: sensitivity curves at "
                f"{omega / (2 * math.pi):.3f} Hz (shaded: the ±20 % tested)"
            )
            written.append(save_figure(fig, out / f"sensitivity_{short}.png"))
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
    return fig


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
    return fig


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
    return fig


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


_MI_ZV_DASHED = {"MI-ZV": _DASHED}
"""Line styles of the unshaped-against-MI-ZV panels."""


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
    return fig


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
    styles = {labels["unscaled"]: {"linestyle": "-."}, labels["scaled"]: _DASHED}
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
    return fig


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
    return fig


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
    return fig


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
    return fig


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
    sty = {names["zv"]: {"linestyle": "-."}, names["mi_zvd"]: _DASHED}
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    episodes = {names[k]: traces[k] for k in names}
    _plot_episodes(axes[0], episodes, "x2", "x2 (m)", styles=sty)
    vibration = "x2 about its rigid-body motion (mm)"
    _plot_episodes(axes[1], episodes, "vibration", vibration, scale=1000.0, styles=sty)
    axes[0].set_title(f"{title}: response of x2")
    return fig
