r"""Multi-input shapers (Vaughan & Singhose): MI-ZV, MI-ZVD, B-matrix scaling and a general solver.

A system with :math:`k` actuators and :math:`p` modes in the block-diagonal
form of the paper (eq. 12, :class:`crane_envs.modal.ModalModel`),

.. math::

    \ddot q_l + 2\zeta_l\omega_l\dot q_l + \omega_l^2 q_l = \sum_k b^l_k\, a_k,

is shaped with one impulse sequence per input: input :math:`k` receives
:math:`\sum_i A_{k,i}\, u(t - t_{k,i})` for a common reference command
:math:`u`. Mode :math:`l` then sees the single combined sequence
:math:`\sum_k b^l_k \sum_i A_{k,i}\delta(t - t_{k,i})`, and it is left without
residual vibration when

.. math::

    \sum_k \sum_i b^l_k A_{k,i}\, e^{\zeta_l\omega_l t_{k,i}}
    \begin{bmatrix}\cos(\omega_{d,l} t_{k,i}) \\ \sin(\omega_{d,l} t_{k,i})\end{bmatrix}
    = 0 .

Units: the amplitudes of input :math:`k` are in (unit of input :math:`k`) per
(unit of the reference), e.g. rad/m for a slewing input that compensates a
travel reference; the primary input's amplitudes are dimensionless.

**DC gain one.** Throughout this module it means that the *primary* input's
sequence sums to one, so the reference's rigid-body motion on the primary
axis is unchanged, while each secondary sequence sums to the rigid-body
displacement asked of it (zero for MI-ZV and MI-ZVD: the secondary returns to
where it started). On the paper's rotational model this is exactly its
eqs. 8-9 ("multiply by the inverse of the sum of all impulses"), because the
secondary sums to zero there; unlike a sum over inputs of different units it
stays meaningful when the units differ. :func:`scale_by_input_gains` also
offers the *modal* reading (the combined sequence's DC effect on the mode
equals that of a unit primary impulse), which coincides with the paper's rule
for inputs that act identically (Fig. 5).

The package imports no gymnasium: the functions accept any object with the
attributes of :class:`crane_envs.modal.ModalModel` (see :class:`ModalModelLike`).

References
----------
- [VS] J. Vaughan and W. Singhose (Georgia Institute of Technology),
  multi-input shaping with multi-input vector diagrams: compensating inputs
  (MI-ZV), B-matrix scaling (eqs. 4-12) and robustness from secondary
  actuation (MI-ZVD), simulated on a nonlinear mobile tower crane; Secs. II-V.
- [SS90] N. C. Singer and W. P. Seering, "Preshaping command inputs to reduce
  system vibration," ASME J. Dyn. Syst. Meas. Control, 112:76-82, 1990.
- [P99] L. Y. Pao, "Multi-input shaping design for vibration reduction,"
  Automatica, 35:81-89, 1999.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray
from threadpoolctl import threadpool_limits

from baselines._validation import check_frequencies, check_zeta
from baselines.shapers import (
    InfeasibleShaperError,
    ResultantDiagram,
    Shaper,
    merge_impulses,
    minimize_slsqp,
    residual_vibration,
    zv,
    zvd,
)

__all__ = [
    "DEGENERATE_AMPLITUDE",
    "MAX_DERIVATIVES",
    "MAX_IMPULSES",
    "MAX_STARTS",
    "InfeasibleShaperError",
    "ModalModelLike",
    "MultiInputShaper",
    "MultiInputSolution",
    "MultiInputVector",
    "MultiInputVectorDiagram",
    "mi_zv",
    "mi_zvd",
    "mode_index",
    "multi_input_residual_vibration",
    "multi_input_vector_diagram",
    "scale_by_input_gains",
    "solve_multi_input",
]

FloatArray = NDArray[np.float64]

MAX_STARTS = 1000
"""Largest ``n_starts`` of :func:`solve_multi_input` (each start is one SLSQP run,
milliseconds to tens of milliseconds)."""

MAX_IMPULSES = 50
"""Largest number of impulses per input :func:`solve_multi_input` accepts."""

MAX_DERIVATIVES = 10
"""Largest number of derivative constraints per mode :func:`solve_multi_input` accepts."""

DEGENERATE_AMPLITUDE = 1e3
"""A solution whose impulses exceed this many times their input's scale (its
amplitude bound, its rigid-body displacement, or the amplitude that forces the
modes as much as the move does) is degenerate and never returned: the
minimum-duration problem with more impulses than constraints and no amplitude
bounds has no minimum, its infimum being impulses of unbounded size at
vanishing spacing."""


class ModalModelLike(Protocol):
    """What the multi-input functions read from a modal model.

    :class:`crane_envs.modal.ModalModel` satisfies it: frequencies (p,) in
    rad/s, damping ratios (p,), input gains :math:`b^l_k` (p, k), names.
    """

    @property
    def frequencies(self) -> NDArray[np.float64]:
        """Undamped natural frequencies in rad/s, shape (p,)."""
        ...

    @property
    def damping_ratios(self) -> NDArray[np.float64]:
        """Damping ratios, shape (p,)."""
        ...

    @property
    def input_gains(self) -> NDArray[np.float64]:
        """Input gains b^l_k, shape (p, k)."""
        ...

    @property
    def input_names(self) -> tuple[str, ...]:
        """Actuator names, length k."""
        ...

    @property
    def mode_names(self) -> tuple[str, ...]:
        """Mode names, length p."""
        ...

    def input_index(self, name_or_index: str | int) -> int:
        """Column of ``input_gains`` for an actuator name or index."""
        ...


_MODEL_ATTRIBUTES = ("frequencies", "damping_ratios", "input_gains", "input_names", "input_index")


def _check_model(model: Any) -> None:
    """Raise :class:`TypeError` unless ``model`` has the attributes of a modal model."""
    missing = [a for a in _MODEL_ATTRIBUTES if not hasattr(model, a)]
    if missing:
        raise TypeError(
            f"modal_model must be a ModalModel (or have its attributes); "
            f"{type(model).__name__} lacks {missing}"
        )


def mode_index(model: ModalModelLike, mode: int | str) -> int:
    """Return the row of ``mode`` in the modal model's arrays.

    Parameters
    ----------
    model : ModalModelLike
        The modal model.
    mode : int or str
        A mode index in ``[0, p)`` or one of ``model.mode_names``.

    Raises
    ------
    TypeError
        If ``model`` lacks a modal model's attributes.
    KeyError
        For an unknown mode name (the message lists the known ones).
    ValueError
        For an index out of range or a value that is neither.
    """
    _check_model(model)
    p = len(model.frequencies)
    if isinstance(mode, str):
        names = tuple(model.mode_names)
        if mode not in names:
            raise KeyError(f"unknown mode {mode!r}; known modes: {list(names)}")
        return names.index(mode)
    if isinstance(mode, bool) or not isinstance(mode, (int, np.integer)) or not 0 <= mode < p:
        raise ValueError(f"mode must be a mode name or an index in [0, {p}), got {mode!r}")
    return int(mode)


def _zero_shaper() -> Shaper:
    return Shaper([0.0], [0.0])


def _shaper_from(amplitudes: FloatArray, times: FloatArray) -> Shaper:
    """Shaper of a sequence that may start after t = 0 (a zero impulse is put at 0)."""
    if amplitudes.size == 0:
        return _zero_shaper()
    if times[0] > 0.0:
        amplitudes = np.concatenate(([0.0], amplitudes))
        times = np.concatenate(([0.0], times))
    return Shaper(amplitudes, times)


# --------------------------------------------------------------------------- container


@dataclass(frozen=True, eq=False, repr=False)
class MultiInputShaper:
    """One impulse sequence per input, possibly of different lengths and timings.

    Parameters
    ----------
    shapers : mapping of str to Shaper, or sequence of Shaper
        The sequence of each input. An unused input holds the all-zero
        sequence ``Shaper([0.0], [0.0])``; a sequence that starts late holds a
        zero impulse at t = 0.
    input_names : sequence of str, optional
        Names of the inputs when ``shapers`` is a sequence (default
        ``"input0"``, ``"input1"``, ...); not allowed with a mapping.

    Raises
    ------
    ValueError
        If there is no sequence, a name is repeated, or the names do not
        match the sequences.
    """

    shapers: tuple[Shaper, ...]
    input_names: tuple[str, ...]

    def __init__(
        self,
        shapers: Mapping[str, Shaper] | Sequence[Shaper],
        input_names: Sequence[str] | None = None,
    ) -> None:
        if isinstance(shapers, Mapping):
            if input_names is not None:
                raise ValueError("input_names must be omitted when shapers is a mapping")
            names = tuple(str(k) for k in shapers)
            seqs = tuple(shapers.values())
        else:
            try:
                seqs = tuple(shapers)
            except TypeError:
                raise TypeError(
                    f"shapers must be a mapping or a sequence of Shaper, got {shapers!r}"
                ) from None
            names = (
                tuple(f"input{i}" for i in range(len(seqs)))
                if input_names is None
                else tuple(str(n) for n in input_names)
            )
        if not seqs:
            raise ValueError("shapers must hold at least one sequence")
        if len(names) != len(seqs):
            raise ValueError(
                f"input_names must have {len(seqs)} entries (one per sequence), got {len(names)}"
            )
        if len(set(names)) != len(names):
            raise ValueError(f"input_names must be unique, got {names}")
        for n, s in zip(names, seqs, strict=True):
            if not isinstance(s, Shaper):
                raise TypeError(f"the sequence of input {n!r} must be a Shaper")
        object.__setattr__(self, "shapers", seqs)
        object.__setattr__(self, "input_names", names)

    @property
    def n_inputs(self) -> int:
        """Number of inputs."""
        return len(self.shapers)

    @property
    def duration(self) -> float:
        """Time of the last impulse over all inputs, in seconds."""
        return max(s.duration for s in self.shapers)

    @property
    def rigid_body(self) -> dict[str, float]:
        """Sum of each input's amplitudes: its displacement per unit reference displacement."""
        return {n: s.dc_gain for n, s in zip(self.input_names, self.shapers, strict=True)}

    @property
    def used_inputs(self) -> tuple[str, ...]:
        """Names of the inputs whose sequence has a nonzero impulse."""
        return tuple(
            n
            for n, s in zip(self.input_names, self.shapers, strict=True)
            if np.any(s.amplitudes != 0.0)
        )

    def __len__(self) -> int:
        """Return the number of inputs."""
        return self.n_inputs

    def __getitem__(self, key: str | int) -> Shaper:
        """Sequence of an input given by name or position."""
        if isinstance(key, str):
            if key not in self.input_names:
                raise KeyError(f"unknown input {key!r}; inputs: {list(self.input_names)}")
            return self.shapers[self.input_names.index(key)]
        return self.shapers[key]

    def items(self) -> list[tuple[str, Shaper]]:
        """(name, sequence) pairs in input order."""
        return list(zip(self.input_names, self.shapers, strict=True))

    def gains(self, modal_model: ModalModelLike, mode: int | str = 0) -> FloatArray:
        """Gains :math:`b^l_k` of this shaper's inputs (looked up by name) for one mode."""
        m = mode_index(modal_model, mode)
        row = np.asarray(modal_model.input_gains, dtype=float)[m]
        return np.array([row[modal_model.input_index(n)] for n in self.input_names])

    def combined(self, modal_model: ModalModelLike, mode: int | str = 0) -> Shaper:
        r"""Return the single sequence that mode ``mode`` sees, :math:`\sum_k b^l_k s_k`.

        Amplitudes are modal accelerations per unit reference acceleration;
        impulses of different inputs at coincident times are added.

        Parameters
        ----------
        modal_model : ModalModelLike
            Model whose ``input_names`` include every input of this shaper.
        mode : int or str, optional
            Mode index or name.

        Returns
        -------
        Shaper
        """
        b = self.gains(modal_model, mode)
        amps = np.concatenate([g * s.amplitudes for g, s in zip(b, self.shapers, strict=True)])
        times = np.concatenate([s.times for s in self.shapers])
        atol = 1e-12 * max(float(times.max()), 1e-300)
        a, t = merge_impulses(amps, times, atol)
        return Shaper(a, t)

    def __repr__(self) -> str:
        """Sequences by input name."""
        body = ", ".join(f"{n!r}: {s!r}" for n, s in self.items())
        return f"MultiInputShaper({{{body}}})"


def multi_input_residual_vibration(
    shaper: MultiInputShaper,
    modal_model: ModalModelLike,
    mode: int | str = 0,
    omega: ArrayLike | None = None,
    zeta: float | None = None,
) -> float | FloatArray:
    r"""Residual vibration of one mode under a multi-input shaper, as a fraction.

    The vibration of the combined sequence (see
    :meth:`MultiInputShaper.combined`) divided by the vibration that the same
    total modal forcing would leave as one impulse at :math:`t = 0`, the
    unshaped command:

    .. math::

        V = \frac{\left|\sum_{k,i} b^l_k A_{k,i}\,
            e^{(\zeta\omega + i\omega_d)(t_{k,i} - t_n)}\right|}
            {\left|\sum_{k,i} b^l_k A_{k,i}\right|}.

    Parameters
    ----------
    shaper : MultiInputShaper
        The sequences.
    modal_model : ModalModelLike
        Gains, and the default frequency and damping of the mode.
    mode : int or str, optional
        Mode index or name.
    omega : float or array_like, optional
        Actual natural frequency (or frequencies) in rad/s, default the model's.
    zeta : float, optional
        Actual damping ratio, default the model's.

    Returns
    -------
    float or ndarray

    Raises
    ------
    ValueError
        If the combined sequence's amplitudes sum to zero (nothing to compare to).
    """
    m = mode_index(modal_model, mode)
    w = float(modal_model.frequencies[m]) if omega is None else check_frequencies(omega, "omega")
    z = float(modal_model.damping_ratios[m]) if zeta is None else check_zeta(zeta)
    comb = shaper.combined(modal_model, m)
    dc = comb.dc_gain
    if dc == 0.0:
        raise ValueError(
            "the combined sequence has zero net modal forcing; its vibration cannot be "
            "expressed as a fraction of the unshaped command's"
        )
    return residual_vibration(comb, w, z) / abs(dc)


# --------------------------------------------------------------------------- vector diagram


@dataclass(frozen=True)
class MultiInputVector:
    r"""One impulse of a multi-input vector diagram, labelled :math:`{}_kA_i`.

    Attributes
    ----------
    input_name : str
        The input the impulse shapes.
    input_number : int
        :math:`k`, the 1-based position of the input.
    place : int
        :math:`i`, the 1-based place of the impulse in its input's sequence
        (zero impulses are not counted).
    time : float
        Impulse time in s.
    amplitude : float
        Signed length: the impulse's effect on the mode,
        :math:`b^l_k A_{k,i} e^{-\zeta\omega(t_n - t_{k,i})}`, divided by the
        net modal forcing when the diagram is normalized.
    angle : float
        :math:`\omega_d t_{k,i}` in rad.
    """

    input_name: str
    input_number: int
    place: int
    time: float
    amplitude: float
    angle: float

    @property
    def vector(self) -> complex:
        """The vector as a complex number."""
        return self.amplitude * complex(math.cos(self.angle), math.sin(self.angle))

    @property
    def label(self) -> str:
        """Label ``"kAi"`` as in the paper (e.g. ``"2A1"``)."""
        return f"{self.input_number}A{self.place}"

    @property
    def negative(self) -> bool:
        """Whether the impulse is negative (drawn dashed, pointing inward)."""
        return self.amplitude < 0.0


@dataclass(frozen=True)
class MultiInputVectorDiagram(ResultantDiagram):
    """Vectors of every input's impulses for one mode, and their resultant (the paper's Sec. III).

    Attributes
    ----------
    vectors : tuple of MultiInputVector
        In input order, then place in sequence.
    resultant : complex
        Sum of all vectors; its length is the residual vibration (as a
        fraction when normalized).
    omega : float
        Frequency in rad/s.
    zeta : float
        Damping ratio.
    normalized : bool
        Whether lengths are divided by the net modal forcing.
    """

    vectors: tuple[MultiInputVector, ...]
    resultant: complex
    omega: float
    zeta: float
    normalized: bool


def multi_input_vector_diagram(
    shaper: MultiInputShaper,
    modal_model: ModalModelLike,
    mode: int | str = 0,
    *,
    omega: float | None = None,
    normalize: bool = True,
) -> MultiInputVectorDiagram:
    r"""Multi-input vector diagram of one mode (the paper's Sec. III, Fig. 4).

    Each nonzero impulse :math:`A_{k,i}` becomes a vector of signed length
    :math:`b^l_k A_{k,i} e^{-\zeta\omega(t_n - t_{k,i})}` at angle
    :math:`\omega_d t_{k,i}`, labelled by input :math:`k` and place :math:`i`.
    With ``normalize`` the lengths are divided by the net modal forcing
    :math:`|\sum_{k,i} b^l_k A_{k,i}|`, so that the paper's MI-ZV reads
    :math:`{}_1A_1 = 1, {}_2A_1 = -0.5, {}_2A_2 = 0.5`.

    Parameters
    ----------
    shaper : MultiInputShaper
        The sequences.
    modal_model : ModalModelLike
        Gains and damping of the mode.
    mode : int or str, optional
        Mode index or name.
    omega : float, optional
        Frequency in rad/s (default the model's).
    normalize : bool, optional
        Divide by the net modal forcing (when it is nonzero).

    Returns
    -------
    MultiInputVectorDiagram
    """
    m = mode_index(modal_model, mode)
    try:
        w = float(modal_model.frequencies[m]) if omega is None else float(omega)
    except (TypeError, ValueError):
        raise ValueError(f"omega must be finite and > 0 rad/s, got {omega!r}") from None
    if not (math.isfinite(w) and w > 0.0):
        raise ValueError(f"omega must be finite and > 0 rad/s, got {omega!r}")
    z = float(modal_model.damping_ratios[m])
    b = shaper.gains(modal_model, m)
    tn = shaper.duration
    net = sum(g * s.dc_gain for g, s in zip(b, shaper.shapers, strict=True))
    scale = 1.0 / abs(net) if normalize and net != 0.0 else 1.0
    wd = w * math.sqrt(1.0 - z * z)
    vectors: list[MultiInputVector] = []
    for k, (name, s) in enumerate(shaper.items()):
        place = 0
        for a, t in zip(s.amplitudes, s.times, strict=True):
            if a == 0.0:
                continue
            place += 1
            length = float(b[k] * a * math.exp(-z * w * (tn - t)) * scale)
            vectors.append(MultiInputVector(name, k + 1, place, float(t), length, wd * float(t)))
    resultant = complex(sum((v.vector for v in vectors), 0j))
    return MultiInputVectorDiagram(tuple(vectors), resultant, w, z, bool(normalize and net != 0.0))


# --------------------------------------------------------------------------- B-matrix scaling


def scale_by_input_gains(
    sequences: Mapping[str, Shaper],
    modal_model: ModalModelLike,
    mode: int | str = 0,
    *,
    primary: str | None = None,
    dc_gain: Literal["primary", "modal"] = "primary",
) -> MultiInputShaper:
    r"""Scale vector-diagram sequences by the inverse input gains, then fix the DC gain (eqs. 6-10).

    A multi-input vector diagram is drawn as if every input excited the mode
    equally. Each sequence :math:`s_k` is therefore divided by its input's
    gain :math:`b^l_k` (the paper's eqs. 6-7), and all are multiplied by one common
    factor :math:`c` that restores a DC gain of one (eqs. 8-9):

    .. math::

        \tilde s_k = \frac{c}{b^l_k}\, s_k, \qquad
        c = \begin{cases}
        b^l_p \big/ \sum_i A_{p,i} & \text{dc\_gain = "primary"} \\
        b^l_p \big/ \sum_k\sum_i A_{k,i} & \text{dc\_gain = "modal"}
        \end{cases}

    With ``"primary"`` the primary sequence sums to one; with ``"modal"`` the
    combined sequence :math:`\sum_k b^l_k\tilde s_k` has the DC effect of a
    unit primary impulse. For two inputs this is the paper's eq. 10: the
    secondary sequence is multiplied by :math:`b^l_p / b^l_s` relative to the
    primary. Gains of opposite sign and different units are handled alike.

    Parameters
    ----------
    sequences : mapping of str to Shaper
        Vector-diagram sequence of each shaped input, keyed by input name.
        Model inputs not listed are left unused (all-zero).
    modal_model : ModalModelLike
        Model holding the gains.
    mode : int or str, optional
        Mode whose gains scale the sequences.
    primary : str, optional
        Input whose reference is kept (default the first key).
    dc_gain : {"primary", "modal"}, optional
        Which sum is made one; see above and the module docstring.

    Returns
    -------
    MultiInputShaper
        One sequence per input of the model, in the model's input order.

    Raises
    ------
    ValueError
        If a listed input has zero gain for the mode but a nonzero sequence,
        or the sum that sets :math:`c` is zero, or ``dc_gain`` is unknown.

    Examples
    --------
    The paper's rotational model (eqs. 4-9) with k/m = 4, L = 2:

    >>> from types import SimpleNamespace
    >>> import numpy as np
    >>> model = SimpleNamespace(frequencies=np.array([2.0]), damping_ratios=np.array([0.0]),
    ...     input_gains=np.array([[4.0, -8.0]]), input_names=("x1", "theta"),
    ...     mode_names=("mode0",), input_index=("x1", "theta").index)
    >>> mi = scale_by_input_gains({"x1": Shaper([1.0], [0.0]),
    ...     "theta": Shaper([-0.5, 0.5], [0.0, np.pi / 2])}, model)
    >>> mi["theta"].amplitudes.tolist()
    [0.25, -0.25]
    """
    if dc_gain not in ("primary", "modal"):
        raise ValueError(f"dc_gain must be 'primary' or 'modal', got {dc_gain!r}")
    if not isinstance(sequences, Mapping):
        raise TypeError(f"sequences must be a mapping of input name to Shaper, got {sequences!r}")
    if not sequences:
        raise ValueError("sequences must hold at least one input")
    m = mode_index(modal_model, mode)
    row = np.asarray(modal_model.input_gains, dtype=float)[m]
    names = tuple(modal_model.input_names)
    prim = next(iter(sequences)) if primary is None else primary
    if prim not in sequences:
        raise ValueError(f"primary must be one of the sequences' inputs, got {prim!r}")
    scaled: dict[str, Shaper] = {}
    for name, seq in sequences.items():
        if not isinstance(seq, Shaper):
            raise TypeError(f"sequences[{name!r}] must be a Shaper, got {type(seq).__name__}")
        g = float(row[modal_model.input_index(name)])
        if g == 0.0:
            if np.any(seq.amplitudes != 0.0):
                raise ValueError(
                    f"input {name!r} has zero gain on mode {m}; its sequence cannot be scaled"
                )
            scaled[name] = seq
            continue
        scaled[name] = seq.scaled(1.0 / g)
    b_p = float(row[modal_model.input_index(prim)])
    if dc_gain == "primary":
        total = sequences[prim].dc_gain
        what = f"the primary sequence ({prim!r})"
    else:
        total = sum(s.dc_gain for s in sequences.values())
        what = "the sequences"
    if total == 0.0 or b_p == 0.0:
        raise ValueError(f"{what} sum to zero or the primary gain is zero: no DC correction")
    c = b_p / total
    out = {n: (scaled[n].scaled(c) if n in scaled else _zero_shaper()) for n in names}
    return MultiInputShaper(out)


def _mode_argument(modal_model: ModalModelLike, m: int) -> str | int:
    """Return mode ``m`` as a ``mode=`` argument: its name if the model names it."""
    names = tuple(getattr(modal_model, "mode_names", ()) or ())  # optional in ModalModelLike
    return names[m] if m < len(names) else m


def _mode_label(modal_model: ModalModelLike, m: int) -> str:
    name = _mode_argument(modal_model, m)
    return f"{m} ({name!r})" if isinstance(name, str) else str(m)


def _modes_both_excite(modal_model: ModalModelLike, p: int, s: int) -> str:
    """Return the hint of a zero-gain error: the modes both inputs drive, as ``mode=``."""
    gains = np.asarray(modal_model.input_gains, dtype=float)
    both = [m for m in range(gains.shape[0]) if gains[m, p] != 0.0 and gains[m, s] != 0.0]
    if not both:
        return "; no mode is driven by both inputs"
    choices = ", ".join(f"mode={_mode_argument(modal_model, m)!r}" for m in both)
    return f"; both inputs drive {choices}: pass it"


def _primary_secondary(
    modal_model: ModalModelLike, primary: str | int, secondary: str | int, mode: int | str
) -> tuple[int, int, int, float, float]:
    _check_model(modal_model)
    p = modal_model.input_index(primary)
    s = modal_model.input_index(secondary)
    if p == s:
        raise ValueError("primary and secondary must be different inputs")
    m = mode_index(modal_model, mode)
    row = np.asarray(modal_model.input_gains, dtype=float)[m]
    b_p, b_s = float(row[p]), float(row[s])
    if b_p == 0.0 or b_s == 0.0:
        which, why = ("primary", "nothing to compensate") if b_p == 0.0 else (
            "secondary", "it cannot compensate")  # fmt: skip
        raise ValueError(
            f"the {which} input has zero gain on mode {_mode_label(modal_model, m)}: {why}"
            + _modes_both_excite(modal_model, p, s)
        )
    return p, s, m, b_p, b_s


def mi_zv(
    modal_model: ModalModelLike,
    primary: str | int,
    secondary: str | int,
    mode: int | str = 0,
) -> MultiInputShaper:
    r"""MI-ZV shaper: the primary input unshaped, the secondary compensates (the paper's Sec. IV-A).

    The vector diagram of Fig. 4 (a unit primary impulse at 0; secondary
    impulses :math:`\mp\frac{K}{1+K}` at :math:`0` and :math:`T_d/2`, whose
    sum with the primary is the ZV shaper), scaled by the input gains
    (eqs. 6-10):

    .. math::

        x_p:\ \begin{bmatrix} 1 \\ 0 \end{bmatrix},\qquad
        x_s:\ \frac{b^l_p}{b^l_s}\frac{K}{1+K}
        \begin{bmatrix} -1 & 1 \\ 0 & \frac{T_d}{2}\end{bmatrix},

    so that :math:`b^l_p x_p + b^l_s x_s = b^l_p\,\mathrm{ZV}(\omega_l,
    \zeta_l)`. Undamped on the paper's model (:math:`b = [k/m, -kL/m]`) this is
    eq. 9: :math:`\theta: [0.5/L, -0.5/L]` at :math:`[0, \pi/\sqrt{k/m}]`.

    Parameters
    ----------
    modal_model : ModalModelLike
        The model (frequency, damping and gains of ``mode``).
    primary, secondary : str or int
        Input names or indices.
    mode : int or str, optional
        The mode to cancel; other modes are not considered.

    Returns
    -------
    MultiInputShaper
        Sequences for every model input (unused ones all-zero). The primary
        sums to one, the secondary to zero.

    Raises
    ------
    ValueError
        If the inputs coincide or either has zero gain on the mode.
    """
    p, s, m, _, _ = _primary_secondary(modal_model, primary, secondary, mode)
    shaper = zv(float(modal_model.frequencies[m]), float(modal_model.damping_ratios[m]))
    names = tuple(modal_model.input_names)
    k_frac = float(shaper.amplitudes[1])  # K / (1 + K)
    seqs = {
        names[p]: Shaper([1.0], [0.0]),
        names[s]: Shaper([-k_frac, k_frac], shaper.times),
    }
    return scale_by_input_gains(seqs, modal_model, m, primary=names[p])


def mi_zvd(
    modal_model: ModalModelLike,
    primary: str | int,
    secondary: str | int,
    mode: int | str = 0,
) -> MultiInputShaper:
    r"""MI-ZVD shaper: a ZV-limited primary made robust by the secondary (Sec. V, Fig. 13).

    The primary input is limited to the ZV command; the secondary adds what
    turns the combined effect on the mode into the ZVD command:

    .. math::

        x_p = \mathrm{ZV}(\omega_l, \zeta_l), \qquad
        x_s = \frac{b^l_p}{b^l_s}\left(\mathrm{ZVD} - \mathrm{ZV}\right),
        \qquad b^l_p x_p + b^l_s x_s = b^l_p\,\mathrm{ZVD}(\omega_l, \zeta_l).

    Undamped, :math:`\mathrm{ZVD} - \mathrm{ZV} = [-\frac14, 0, \frac14]` at
    :math:`[0, T/2, T]`: a negative pulse of the secondary for a step
    reference (the zero middle impulse is dropped). The vibration and its
    derivative vanish at the design frequency; at a -20 % frequency error the
    undamped combined command leaves 9.55 % against the ZV primary's 30.9 %.

    Parameters
    ----------
    modal_model : ModalModelLike
        The model (frequency, damping and gains of ``mode``).
    primary, secondary : str or int
        Input names or indices.
    mode : int or str, optional
        The mode to shape.

    Returns
    -------
    MultiInputShaper
        Sequences for every model input; the primary sums to one, the
        secondary to zero.

    Raises
    ------
    ValueError
        If the inputs coincide or either has zero gain on the mode.
    """
    p, s, m, _, _ = _primary_secondary(modal_model, primary, secondary, mode)
    w = float(modal_model.frequencies[m])
    z = float(modal_model.damping_ratios[m])
    base = zv(w, z)
    robust = zvd(w, z)
    diff = robust.amplitudes.copy()
    diff[:2] -= base.amplitudes
    keep = np.abs(diff) > 1e-14 * np.max(np.abs(diff))
    keep[0] = True
    names = tuple(modal_model.input_names)
    seqs = {names[p]: base, names[s]: Shaper(diff[keep], robust.times[keep])}
    return scale_by_input_gains(seqs, modal_model, m, primary=names[p])


# --------------------------------------------------------------------------- general solver


@dataclass(frozen=True)
class MultiInputSolution:
    r"""Result of :func:`solve_multi_input`.

    Attributes
    ----------
    shaper : MultiInputShaper
        The sequences, one per model input (unused inputs all-zero).
    residuals : mapping of str to float
        Every constraint's residual on the returned sequences:
        ``"<mode>/d<j>/cos"`` and ``".../sin"`` (vibration, j = 0, and
        derivative constraints, as fractions of the net modal forcing
        :math:`|\sum_{k,i} b^l_k A_{k,i}|`, so that the two vibration
        entries of a mode are the components of
        :func:`multi_input_residual_vibration`; a mode the net move does not
        force is measured against :math:`\sum_{k,i} |b^l_k A_{k,i}|`),
        ``"rigid/<input>"`` (sum minus the requested value, in
        input units per reference unit), ``"bounds"`` (largest amplitude bound
        violation, >= 0 means violated by that much) and ``"order"`` (largest
        negative gap between successive times, s).
    status : str
        The optimizer's message for the chosen start.
    n_starts : int
        Number of starts tried.
    n_feasible : int
        Number of starts that met every constraint.
    """

    shaper: MultiInputShaper
    residuals: Mapping[str, float]
    status: str
    n_starts: int
    n_feasible: int

    @property
    def duration(self) -> float:
        """Duration of the solution in seconds."""
        return self.shaper.duration

    @property
    def max_residual(self) -> float:
        """Largest absolute residual over all constraints."""
        return max(abs(v) for v in self.residuals.values())


def _per_input(
    value: Any, model: ModalModelLike, name: str, default: Callable[[int], Any], missing: Any
) -> list[Any]:
    """Expand a per-input argument given as None, a sequence (k) or a mapping by input name."""
    k = len(model.input_names)
    if value is None:
        return [default(i) for i in range(k)]
    if isinstance(value, Mapping):
        out = [missing] * k
        for key, v in value.items():
            out[model.input_index(key)] = v
        return out
    seq = list(value)
    if len(seq) != k:
        raise ValueError(f"{name} must have {k} entries (one per input), got {len(seq)}")
    return seq


class _Problem:
    """Scaled SLSQP formulation of the multi-input minimum-duration problem."""

    def __init__(
        self,
        gains: FloatArray,
        omegas: FloatArray,
        zetas: FloatArray,
        derivs: list[int],
        counts: list[int],
        rigid: FloatArray,
        bounds: list[tuple[float, float]],
        alphas: FloatArray,
        fixed: list[int],
        theta_max: float,
    ) -> None:
        self.counts = counts
        self.used = [k for k, n in enumerate(counts) if n > 0]
        self.owner = np.concatenate([np.full(counts[k], k) for k in self.used]).astype(int)
        self.n = int(self.owner.size)
        self.nx = 2 * self.n + 1
        self.alphas = alphas
        self.omega_ref = float(np.min(omegas))
        # Per (mode, derivative) rows.
        rows_l: list[int] = []
        rows_d: list[int] = []
        for l_, d_max in enumerate(derivs):
            for d in range(d_max + 1):
                rows_l.append(l_)
                rows_d.append(d)
        self.rows_l = np.asarray(rows_l, dtype=int)
        self.rows_d = np.asarray(rows_d, dtype=float)
        self.any_deriv = bool(np.any(self.rows_d > 0))
        self.d_col = self.rows_d[:, None]
        self.dm1_col = np.maximum(self.rows_d - 1.0, 0.0)[:, None]
        ba = gains[:, self.owner] * alphas[self.owner][None, :]
        norm = np.sum(np.abs(gains[:, self.used]) * alphas[self.used][None, :], axis=1)
        norm[norm == 0.0] = 1.0
        self.ba = ba[self.rows_l] / norm[self.rows_l][:, None]
        self.w_row = omegas[self.rows_l] / self.omega_ref  # omega_l in units of omega_ref
        wd = omegas * np.sqrt(1.0 - zetas**2)
        self.lam_row = ((zetas * omegas + 1j * wd)[self.rows_l]) / self.omega_ref
        # rigid-body rows
        self.starts = np.cumsum([0] + [counts[k] for k in self.used])
        self.rigid_target = np.array([rigid[k] / alphas[k] for k in self.used])
        self.fixed_slots = [int(self.starts[self.used.index(k)]) for k in fixed]
        # linear inequalities G x >= 0: ordering and tau >= last time of each input
        g_rows: list[FloatArray] = []
        for j in range(len(self.used)):
            a0, a1 = int(self.starts[j]), int(self.starts[j + 1])
            for i in range(a0, a1 - 1):
                r = np.zeros(self.nx)
                r[self.n + i + 1] = 1.0
                r[self.n + i] = -1.0
                g_rows.append(r)
            r = np.zeros(self.nx)
            r[-1] = 1.0
            r[self.n + a1 - 1] = -1.0
            g_rows.append(r)
        self.g_ineq = np.asarray(g_rows)
        lo = [bounds[k][0] / alphas[k] for k in self.owner]
        hi = [bounds[k][1] / alphas[k] for k in self.owner]
        self.a_lo = np.asarray(lo)
        self.a_hi = np.asarray(hi)
        self.theta_max = theta_max
        self.bounds = [
            (None if not np.isfinite(a) else a, None if not np.isfinite(b) else b)
            for a, b in zip(lo, hi, strict=True)
        ] + [(0.0, theta_max)] * (self.n + 1)
        self._cache_x: FloatArray | None = None
        self._cache: tuple[FloatArray, FloatArray] | None = None

    def _eval(self, x: FloatArray) -> tuple[FloatArray, FloatArray]:
        if self._cache_x is not None and np.array_equal(x, self._cache_x):
            assert self._cache is not None
            return self._cache
        n = self.n
        a = x[:n]
        th = x[n : 2 * n]
        e = np.exp(np.outer(self.lam_row, th))  # (R, n)
        base = self.ba * e
        if self.any_deriv:
            wt = np.outer(self.w_row, th)  # omega_l t in rad
            pw = wt**self.d_col
            dpw = self.d_col * wt**self.dm1_col * self.w_row[:, None]
            da = base * pw
            dth = base * a[None, :] * (dpw + pw * self.lam_row[:, None])
        else:
            da = base
            dth = base * a[None, :] * self.lam_row[:, None]
        val = da @ a
        r_vib = len(self.rows_l)
        n_rig = len(self.used)
        n_fix = len(self.fixed_slots)
        f = np.empty(2 * r_vib + n_rig + n_fix)
        jac = np.zeros((f.size, self.nx))
        f[0 : 2 * r_vib : 2] = val.real
        f[1 : 2 * r_vib : 2] = val.imag
        jac[0 : 2 * r_vib : 2, :n] = da.real
        jac[1 : 2 * r_vib : 2, :n] = da.imag
        jac[0 : 2 * r_vib : 2, n : 2 * n] = dth.real
        jac[1 : 2 * r_vib : 2, n : 2 * n] = dth.imag
        for j in range(n_rig):
            a0, a1 = int(self.starts[j]), int(self.starts[j + 1])
            f[2 * r_vib + j] = np.sum(a[a0:a1]) - self.rigid_target[j]
            jac[2 * r_vib + j, a0:a1] = 1.0
        for j, slot in enumerate(self.fixed_slots):
            f[2 * r_vib + n_rig + j] = th[slot]
            jac[2 * r_vib + n_rig + j, n + slot] = 1.0
        self._cache_x = x.copy()
        self._cache = (f, jac)
        return f, jac

    def eq(self, x: FloatArray) -> FloatArray:
        return self._eval(x)[0]

    def eq_jac(self, x: FloatArray) -> FloatArray:
        return self._eval(x)[1]

    def infeasibility(self, x: FloatArray) -> float:
        f = self.eq(x)
        g = self.g_ineq @ x
        bnd = np.concatenate(
            (
                np.maximum(self.a_lo - x[: self.n], 0.0),
                np.maximum(x[: self.n] - self.a_hi, 0.0),
                np.maximum(-x[self.n :], 0.0),
            )
        )
        return float(max(np.max(np.abs(f)), np.max(np.maximum(-g, 0.0), initial=0.0), bnd.max()))

    def degenerate(self, x: FloatArray) -> bool:
        """Whether ``x`` has an impulse over :data:`DEGENERATE_AMPLITUDE` times its scale."""
        return bool(np.max(np.abs(x[: self.n])) > DEGENERATE_AMPLITUDE)

    def solve(self, x0: FloatArray) -> Any:
        cons = [
            {"type": "eq", "fun": self.eq, "jac": self.eq_jac},
            {"type": "ineq", "fun": lambda x: self.g_ineq @ x, "jac": lambda x: self.g_ineq},
        ]
        obj_grad = np.zeros(self.nx)
        obj_grad[-1] = 1.0
        return minimize_slsqp(
            lambda x: (x[-1], obj_grad),
            x0,
            jac=True,
            bounds=self.bounds,
            constraints=cons,
            options={"maxiter": 100, "ftol": 1e-12},
        )

    def polish(self, x: FloatArray) -> FloatArray:
        """Newton steps (minimum norm) on the equality constraints, inactive variables only."""
        x = x.copy()
        n = self.n
        for _ in range(5):
            f, jac = self._eval(x)
            if np.max(np.abs(f)) < 1e-14:
                break
            free = np.ones(self.nx, dtype=bool)
            free[:n] &= (x[:n] > self.a_lo + 1e-12) & (x[:n] < self.a_hi - 1e-12)
            free[n : 2 * n] &= x[n : 2 * n] > 1e-12
            free[-1] = False
            step = np.linalg.lstsq(jac[:, free], -f, rcond=None)[0]
            x[free] += step
        return x

    def start(self, rng: np.random.Generator | None, theta0: float) -> FloatArray:
        x = np.zeros(self.nx)
        n = self.n
        for j, _k in enumerate(self.used):
            a0, a1 = int(self.starts[j]), int(self.starts[j + 1])
            cnt = a1 - a0
            lo, hi = self.a_lo[a0], self.a_hi[a0]
            target = self.rigid_target[j]
            if rng is None:
                th = np.linspace(0.0, theta0, cnt) if cnt > 1 else np.zeros(1)
                a = np.full(cnt, target / cnt)
                if cnt > 1:
                    a += 0.5 * (-1.0) ** np.arange(cnt) * (1.0 if cnt % 2 == 0 else 0.0)
            else:
                span = theta0 * rng.uniform(0.5, 1.5)
                th = np.sort(rng.uniform(0.0, span, cnt))
                if rng.uniform() < 0.5:
                    th -= th[0]
                lo_s = lo if np.isfinite(lo) else -1.0
                hi_s = hi if np.isfinite(hi) else 1.0
                a = rng.uniform(lo_s, hi_s, cnt)
                a += (target - a.sum()) / cnt
            x[a0:a1] = np.clip(a, lo, hi)
            x[n + a0 : n + a1] = np.clip(th, 0.0, self.theta_max)
        for slot in self.fixed_slots:
            x[n + slot] = 0.0
        x[-1] = min(float(np.max(x[n : 2 * n])), self.theta_max)
        return x


def solve_multi_input(
    modal_model: ModalModelLike,
    n_impulses: Mapping[str, int] | Sequence[int],
    *,
    rigid_body: Mapping[str, float] | Sequence[float] | None = None,
    derivatives: int | Sequence[int] = 0,
    amplitude_bounds: tuple[float, float]
    | Mapping[str, tuple[float, float]]
    | Sequence[tuple[float, float]]
    | None = None,
    modes: Sequence[int | str] | None = None,
    fixed_start: Collection[str | int] = (),
    n_starts: int = 8,
    seed: int = 0,
    max_duration: float | None = None,
    tol: float = 1e-9,
) -> MultiInputSolution:
    r"""Minimum-duration multi-input shaper for k inputs and p modes (the paper's Sec. IV-B, V).

    The paper's generalized algorithm (solve the vibration constraints of every
    mode at once, scale by the B matrix, meet the rigid-body constraints) as
    one constrained optimization, free of the restrictions it criticises in
    earlier methods: each input has its own number of impulses at free,
    non-uniform times, inputs may be left unused, and actuator limits enter as
    amplitude bounds. With :math:`\lambda_l = \zeta_l\omega_l + i\omega_{d,l}`:

    .. math::

        \min_{A, t}\ \max_{k,i} t_{k,i} \quad \text{s.t.}\quad
        \sum_k\sum_i b^l_k A_{k,i}\, t_{k,i}^{\,d}\, e^{\lambda_l t_{k,i}} = 0
        \ \ (l \in \text{modes},\ d = 0..D_l),

        \sum_i A_{k,i} = r_k,\quad
        A^{lo}_k \le A_{k,i} \le A^{hi}_k,\quad
        0 \le t_{k,1} \le t_{k,2} \le \dots

    (real and imaginary parts of the first line; :math:`d \ge 1` are the
    derivative, i.e. robustness, constraints of ZVD-type shapers). It is
    solved with SLSQP (:func:`scipy.optimize.minimize`) with analytic
    Jacobians from ``n_starts`` starting points (one deterministic, the rest
    drawn from ``seed``); the shortest start whose returned sequences meet
    every constraint to ``tol`` (evaluated on those sequences, after the
    conversion to physical units) and are not degenerate is returned.

    Parameters
    ----------
    modal_model : ModalModelLike
        The system (frequencies in rad/s, damping ratios, gains :math:`b^l_k`).
    n_impulses : mapping of str to int, or sequence of int
        Number of impulses per input, in [0, :data:`MAX_IMPULSES`]; 0 (or an
        input missing from the mapping) leaves that input unused.
    rigid_body : mapping or sequence of float, optional
        Requested sum :math:`r_k` of each input's amplitudes, its displacement
        per unit reference displacement. Default: 1 for the first input with
        impulses, 0 for the others.
    derivatives : int or sequence of int, optional
        Number of derivative constraints :math:`D_l` per constrained mode,
        in [0, :data:`MAX_DERIVATIVES`] (0: zero vibration only; 1: ZVD-like
        robustness).
    amplitude_bounds : (float, float), or mapping/sequence of them, optional
        Bounds :math:`(A^{lo}_k, A^{hi}_k)` on every impulse of an input (one
        pair for all inputs, or one per input; ``-inf``/``inf`` allowed).
        Default unbounded. Without bounds the minimum may not exist when
        there are more impulses than constraints (the duration shrinks as
        the amplitudes grow): a start that reaches impulses over
        :data:`DEGENERATE_AMPLITUDE` times the input's scale is rejected.
    modes : sequence of int or str, optional
        Modes to constrain (default all).
    fixed_start : collection of str or int, optional
        Inputs whose first impulse is fixed at t = 0 (e.g. an unshaped
        primary). Otherwise all times are free and the earliest is shifted
        to 0.
    n_starts : int, optional
        Number of starting points, in [1, :data:`MAX_STARTS`]; the run time
        grows with it (one SLSQP run each).
    seed : int, optional
        Seed of the random starts (the result is deterministic).
    max_duration : float, optional
        Upper bound on the duration in s (default four times the duration
        of the convolved single-input ZV-D\ :sup:`D` shapers).
    tol : float, optional
        Largest constraint residual accepted, in (0, 1): both the
        optimizer's scaled residual and every entry of the returned
        :attr:`MultiInputSolution.residuals`, which are evaluated anew on the
        returned sequences.

    Returns
    -------
    MultiInputSolution

    Raises
    ------
    InfeasibleShaperError
        If no start meets the constraints (or they are inconsistent on their
        face, e.g. a rigid-body value outside what the bounds allow).
    ValueError
        For malformed arguments.
    """
    _check_model(modal_model)
    k = len(modal_model.input_names)
    gains_all = np.asarray(modal_model.input_gains, dtype=float)
    mode_idx = (
        list(range(len(modal_model.frequencies)))
        if modes is None
        else [mode_index(modal_model, m) for m in modes]
    )
    if not mode_idx or len(set(mode_idx)) != len(mode_idx):
        raise ValueError(f"modes must list distinct modes, got {modes!r}")
    counts_raw = _per_input(n_impulses, modal_model, "n_impulses", lambda i: 0, 0)
    counts: list[int] = []
    for name, c in zip(modal_model.input_names, counts_raw, strict=True):
        if (
            isinstance(c, bool)
            or not isinstance(c, (int, np.integer))
            or not 0 <= c <= MAX_IMPULSES
        ):
            raise ValueError(
                f"n_impulses[{name!r}] must be an integer in [0, {MAX_IMPULSES}], got {c!r}"
            )
        counts.append(int(c))
    if sum(counts) == 0:
        raise ValueError("n_impulses must request at least one impulse")
    first_used = next(i for i, c in enumerate(counts) if c > 0)
    rigid = np.asarray(
        _per_input(
            rigid_body,
            modal_model,
            "rigid_body",
            lambda i: 1.0 if i == first_used else 0.0,
            0.0,
        ),
        dtype=float,
    )
    if not np.all(np.isfinite(rigid)):
        raise ValueError("rigid_body values must be finite")
    if isinstance(derivatives, (int, np.integer)) and not isinstance(derivatives, bool):
        derivs = [int(derivatives)] * len(mode_idx)
    else:
        try:
            given = list(derivatives)  # type: ignore[arg-type]
        except TypeError:
            raise ValueError(
                f"derivatives must be an integer or one integer per mode, got {derivatives!r}"
            ) from None
        if any(isinstance(d, bool) or not isinstance(d, (int, np.integer)) for d in given):
            raise ValueError(f"derivatives must be integers, got {derivatives!r}")
        derivs = [int(d) for d in given]
        if len(derivs) != len(mode_idx):
            raise ValueError(
                f"derivatives must have {len(mode_idx)} entries (one per mode), got {len(derivs)}"
            )
    if any(not 0 <= d <= MAX_DERIVATIVES for d in derivs):
        raise ValueError(f"derivatives must lie in [0, {MAX_DERIVATIVES}], got {derivatives!r}")
    bnd_arr = None if amplitude_bounds is None else amplitude_bounds
    if bnd_arr is not None and not isinstance(bnd_arr, Mapping):
        try:
            shape = np.shape(np.asarray(bnd_arr, dtype=float))
        except (TypeError, ValueError):
            raise ValueError(
                f"amplitude_bounds must be a (lo, hi) pair or one pair per input, got {bnd_arr!r}"
            ) from None
        if shape == (2,):
            pair = np.asarray(bnd_arr, dtype=float)
            bnd_arr = [(float(pair[0]), float(pair[1]))] * k
        elif shape != (k, 2):
            raise ValueError(
                f"amplitude_bounds must be a (lo, hi) pair or one pair per input, got shape {shape}"
            )
    unbounded = (-math.inf, math.inf)
    bounds_list = _per_input(
        bnd_arr, modal_model, "amplitude_bounds", lambda i: unbounded, unbounded
    )
    bounds: list[tuple[float, float]] = []
    for name, b in zip(modal_model.input_names, bounds_list, strict=True):
        try:
            lo, hi = (float(v) for v in b)
        except (TypeError, ValueError):
            raise ValueError(
                f"amplitude_bounds[{name!r}] must be a (lo, hi) pair, got {b!r}"
            ) from None
        if math.isnan(lo) or math.isnan(hi) or lo > hi:
            raise ValueError(f"amplitude_bounds[{name!r}] must satisfy lo <= hi, got {b!r}")
        bounds.append((lo, hi))
    if isinstance(fixed_start, (str, bytes)) or not isinstance(fixed_start, Collection):
        raise TypeError(
            f"fixed_start must be a collection of input names or indices, got {fixed_start!r}"
        )
    fixed = sorted({modal_model.input_index(f) for f in fixed_start})
    for f in fixed:
        if counts[f] == 0:
            raise ValueError(f"fixed_start input {modal_model.input_names[f]!r} has no impulses")
    if (
        isinstance(n_starts, bool)
        or not isinstance(n_starts, (int, np.integer))
        or not 1 <= n_starts <= MAX_STARTS
    ):
        raise ValueError(f"n_starts must be an integer in [1, {MAX_STARTS}], got {n_starts!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed must be an integer >= 0, got {seed!r}")
    try:
        tol_ok = 0.0 < tol < 1.0
    except TypeError:
        tol_ok = False
    if isinstance(tol, bool) or not tol_ok:
        raise ValueError(f"tol must lie in (0, 1), got {tol!r}")
    for i, name in enumerate(modal_model.input_names):
        if counts[i] == 0 and rigid[i] != 0.0:
            raise InfeasibleShaperError(
                f"input {name!r} has no impulses but rigid_body asks it to move {rigid[i]}"
            )
        lo, hi = bounds[i]
        if counts[i] > 0 and not (counts[i] * lo - 1e-12 <= rigid[i] <= counts[i] * hi + 1e-12):
            raise InfeasibleShaperError(
                f"input {name!r}: {counts[i]} impulses within {bounds[i]} cannot sum to {rigid[i]}"
            )

    # A mode that no used input excites needs no constraint.
    used_cols = [i for i, c in enumerate(counts) if c > 0]
    active = [m for m in mode_idx if np.any(gains_all[m, used_cols] != 0.0)]
    derivs_all = dict(zip(mode_idx, derivs, strict=True))
    if not active:
        active = mode_idx[:1]
    mode_idx_all = mode_idx
    mode_idx = active
    derivs = [derivs_all[m] for m in mode_idx]
    omegas = np.asarray(modal_model.frequencies, dtype=float)[mode_idx]
    zetas = np.asarray(modal_model.damping_ratios, dtype=float)[mode_idx]
    gains = gains_all[mode_idx]
    # Amplitude scale of each input, for conditioning.
    alphas = np.ones(k)
    with np.errstate(over="ignore", invalid="ignore"):
        net = np.abs(gains @ rigid)
    if not np.all(np.isfinite(net)):
        raise ValueError(f"rigid_body {rigid.tolist()} times the input gains overflows")
    for i in range(k):
        lo, hi = bounds[i]
        finite = [abs(v) for v in (lo, hi) if math.isfinite(v) and v != 0.0]
        if finite:
            alphas[i] = max(finite)
        elif rigid[i] != 0.0:
            alphas[i] = abs(rigid[i])
        else:
            cand = [net[l_] / abs(gains[l_, i]) for l_ in range(len(mode_idx)) if gains[l_, i]]
            cand = [c for c in cand if c > 0.0]
            alphas[i] = max(cand) if cand else 1.0
    t_conv = float(np.sum((np.asarray(derivs) + 1) * np.pi / (omegas * np.sqrt(1 - zetas**2))))
    if max_duration is None:
        t_max = 4.0 * t_conv
    else:
        try:
            t_max = float(max_duration)
        except (TypeError, ValueError):
            t_max = math.nan
        if not (math.isfinite(t_max) and t_max > 0.0):
            raise ValueError(f"max_duration must be finite and > 0 s, got {max_duration!r}")
    theta_max = t_max * float(np.min(omegas))
    prob = _Problem(gains, omegas, zetas, derivs, counts, rigid, bounds, alphas, fixed, theta_max)
    theta0 = min(t_conv * prob.omega_ref, theta_max)

    # Small dense products, thousands of them: single-threaded BLAS (threads
    # cost more than they give, and spin against other processes).
    with threadpool_limits(limits=1, user_api="blas"):
        return _solve(
            prob,
            theta0,
            modal_model,
            counts,
            alphas,
            fixed,
            mode_idx_all,
            derivs_all,
            rigid,
            bounds,
            n_starts,
            seed,
            tol,
        )


def _solve(
    prob: _Problem,
    theta0: float,
    modal_model: ModalModelLike,
    counts: list[int],
    alphas: FloatArray,
    fixed: list[int],
    mode_idx_all: list[int],
    derivs_all: dict[int, int],
    rigid: FloatArray,
    bounds: list[tuple[float, float]],
    n_starts: int,
    seed: int,
    tol: float,
) -> MultiInputSolution:
    """Run the starts of :func:`solve_multi_input` and return the shortest good one."""
    rng = np.random.default_rng(seed)
    best: tuple[float, MultiInputShaper, dict[str, float], str] | None = None
    best_inf = math.inf
    n_feasible = n_degenerate = 0
    for s in range(int(n_starts)):
        x0 = prob.start(None if s == 0 else rng, theta0)
        res = prob.solve(x0)
        x = np.asarray(res.x, dtype=float)
        inf = prob.infeasibility(x)
        if tol < inf < 1e-4:
            x = prob.polish(x)
            inf = prob.infeasibility(x)
        if inf > tol:
            best_inf = min(best_inf, inf)
            continue
        if prob.degenerate(x):
            n_degenerate += 1
            continue
        # What is reported and accepted is the returned shaper's own evaluation.
        mis = _shapers_of(prob, x, modal_model, counts, alphas, fixed)
        residuals = _residuals(
            mis, modal_model, mode_idx_all, [derivs_all[m] for m in mode_idx_all], rigid, bounds
        )
        worst = max(abs(v) for v in residuals.values())
        if not worst <= tol:
            best_inf = min(best_inf, worst)
            continue
        n_feasible += 1
        if best is None or x[-1] < best[0] - 1e-12:
            best = (float(x[-1]), mis, residuals, str(res.message))
    if best is None:
        if n_degenerate:
            others = (
                f" (best residual of the others {best_inf:.3g} > tol = {tol:g})"
                if n_degenerate < n_starts
                else ""
            )
            raise InfeasibleShaperError(
                f"{n_degenerate} of {n_starts} starts met the constraints only with impulses over "
                f"{DEGENERATE_AMPLITUDE:g} times their input's scale, a degenerate sequence"
                f"{others}: without amplitude bounds the duration shrinks as the amplitudes "
                "grow; give amplitude_bounds"
            )
        unbounded = [
            modal_model.input_names[i]
            for i in prob.used
            if not (math.isfinite(bounds[i][0]) and math.isfinite(bounds[i][1]))
        ]
        hint = (
            f"; inputs {unbounded} have no amplitude bounds, where the problem may have no "
            "minimum: give amplitude_bounds"
            if unbounded
            else ""
        )
        raise InfeasibleShaperError(
            f"no start met the constraints (best scaled residual {best_inf:.3g} > tol = {tol:g} "
            f"after {n_starts} starts): the requested impulses cannot cancel the modes within "
            f"the bounds{hint}"
        )
    _, mis, residuals, message = best
    return MultiInputSolution(mis, residuals, message, int(n_starts), n_feasible)


def _shapers_of(
    prob: _Problem,
    x: FloatArray,
    modal_model: ModalModelLike,
    counts: list[int],
    alphas: FloatArray,
    fixed: list[int],
) -> MultiInputShaper:
    """Return the sequences of a solution vector in physical units (times in s from 0)."""
    n = prob.n
    amps = x[:n] * alphas[prob.owner]
    times = x[n : 2 * n] / prob.omega_ref
    times = np.maximum(times - times.min(), 0.0) if not fixed else np.maximum(times, 0.0)
    out: dict[str, Shaper] = {}
    t_scale = max(float(times.max()), 1e-300)
    for i, name in enumerate(modal_model.input_names):
        if counts[i] == 0:
            out[name] = _zero_shaper()
            continue
        j = prob.used.index(i)
        a0, a1 = int(prob.starts[j]), int(prob.starts[j + 1])
        a, t = merge_impulses(amps[a0:a1], times[a0:a1], 1e-12 * t_scale)
        keep = np.abs(a) > 1e-14 * alphas[i]
        if not np.any(keep):
            out[name] = _zero_shaper()
            continue
        a, t = a[keep], t[keep]
        if t[0] < 1e-12 * t_scale:
            t[0] = 0.0
        out[name] = _shaper_from(a, t)
    return MultiInputShaper(out)


def _residuals(
    mis: MultiInputShaper,
    model: ModalModelLike,
    mode_idx: list[int],
    derivs: list[int],
    rigid: FloatArray,
    bounds: list[tuple[float, float]],
) -> dict[str, float]:
    out: dict[str, float] = {}
    tn = mis.duration
    for l_, d_max in zip(mode_idx, derivs, strict=True):
        w = float(model.frequencies[l_])
        z = float(model.damping_ratios[l_])
        wd = w * math.sqrt(1.0 - z * z)
        b = mis.gains(model, l_)
        a = np.concatenate([g * s.amplitudes for g, s in zip(b, mis.shapers, strict=True)])
        t = np.concatenate([s.times for s in mis.shapers])
        name = model.mode_names[l_]
        # Relative to the net modal forcing, the unshaped command's (as
        # multi_input_residual_vibration); a mode the net move does not force
        # is measured against the sequence's total modal impulse instead.
        net = abs(float(np.sum(a)))
        size = net if net > 0.0 else float(np.sum(np.abs(a)))
        for d in range(d_max + 1):
            weight = (w * t) ** d * np.exp(z * w * t)
            scale = size * max(1.0, w * tn) ** d * math.exp(z * w * tn)
            scale = scale if scale > 0.0 else 1.0
            out[f"{name}/d{d}/cos"] = float(np.sum(a * weight * np.cos(wd * t))) / scale
            out[f"{name}/d{d}/sin"] = float(np.sum(a * weight * np.sin(wd * t))) / scale
    worst_bound = 0.0
    worst_order = 0.0
    for i, (name, s) in enumerate(mis.items()):
        out[f"rigid/{name}"] = s.dc_gain - float(rigid[i])
        nz = s.amplitudes[s.amplitudes != 0.0]
        lo, hi = bounds[i]
        if nz.size:
            worst_bound = max(worst_bound, float(np.max(lo - nz)), float(np.max(nz - hi)))
        if s.times.size > 1:
            worst_order = max(worst_order, float(np.max(-np.diff(s.times))))
    out["bounds"] = max(worst_bound, 0.0)
    out["order"] = max(worst_order, 0.0)
    return out
