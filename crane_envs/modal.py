r"""Modal (block-diagonal) models of the linearized crane dynamics.

A crane linearized about its hanging equilibrium is written, mode by mode, in
the block-diagonal form of Vaughan & Singhose's multi-input shaping paper
(eq. 12):

.. math::

    \ddot q_l + 2 \zeta_l \omega_l \dot q_l + \omega_l^2 q_l
        = \sum_k b^l_k \, a_k, \qquad l = 1, \dots, p,

where :math:`a_k` is the acceleration of actuator :math:`k` in its own units
(m/s^2 for travel and hoist drives, rad/s^2 for slewing), i.e. the time
derivative of its velocity command.

:meth:`ModalModel.to_statespace` exports that form as a linear state-space
model :math:`\dot x = A x + B u`, :math:`y = C x + D u`: the state
:math:`x = [q_1, \dot q_1, \dots, q_p, \dot q_p]` (modal units and their
rates), the input :math:`u = [a_1, \dots, a_k]` and the output the modal
coordinates, their rates or the whole state (:class:`StateSpaceArrays`, or a
python-control ``StateSpace`` with its signals named when python-control is
installed; it is not a dependency of this package).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from crane_envs.checks import flag

__all__ = ["STATESPACE_OUTPUTS", "ModalModel", "StateSpaceArrays"]

STATESPACE_OUTPUTS = ("position", "rate", "state")
"""Outputs :meth:`ModalModel.to_statespace` offers: the modal coordinates, their rates, both."""

CONTROL_INSTALL = "pip install control"
"""Command that installs python-control (not a dependency of crane-shaping)."""


def _read_only(name: str, value: ArrayLike, ndim: int) -> NDArray[np.float64]:
    arr = np.array(value, dtype=float)
    if arr.ndim != ndim:
        raise ValueError(f"{name} must be {ndim}-dimensional, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class StateSpaceArrays:
    r"""A continuous-time linear state-space model with named signals.

    .. math::

        \dot x = A x + B u, \qquad y = C x + D u

    Returned by :meth:`ModalModel.to_statespace`; the arrays are read-only
    copies.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix (1/s and 1/s^2 blocks for a modal model).
    B : array_like, shape (n, m)
        Input matrix (modal unit per actuator unit, e.g. rad per m).
    C : array_like, shape (r, n)
        Output matrix.
    D : array_like, shape (r, m)
        Feedthrough matrix.
    state_names, input_names, output_names : sequence of str
        Names of the ``n`` states, ``m`` inputs and ``r`` outputs, each unique.

    Raises
    ------
    ValueError
        If a shape is inconsistent, an entry is not finite or the names are
        not unique or not one per signal.
    """

    A: NDArray[np.float64]
    B: NDArray[np.float64]
    C: NDArray[np.float64]
    D: NDArray[np.float64]
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]

    def __post_init__(self) -> None:
        """Check the shapes and names; keep read-only float copies of the arrays."""
        a = _read_only("A", self.A, 2)
        b = _read_only("B", self.B, 2)
        c = _read_only("C", self.C, 2)
        d = _read_only("D", self.D, 2)
        n, m, r = a.shape[0], b.shape[1], c.shape[0]
        expected = {"A": (n, n), "B": (n, m), "C": (r, n), "D": (r, m)}
        for key, arr in zip("ABCD", (a, b, c, d), strict=True):
            if arr.shape != expected[key]:
                raise ValueError(
                    f"{key} must have shape {expected[key]} (A: (n, n), B: (n, m), C: (r, n), "
                    f"D: (r, m)), got {arr.shape}"
                )
        names: dict[str, tuple[str, ...]] = {}
        for key, value, size in (
            ("state_names", self.state_names, n),
            ("input_names", self.input_names, m),
            ("output_names", self.output_names, r),
        ):
            t = tuple(str(v) for v in value)
            if len(t) != size or len(set(t)) != size:
                raise ValueError(f"{key} must be {size} unique names, got {t}")
            names[key] = t
        for key, arr in zip("ABCD", (a, b, c, d), strict=True):
            object.__setattr__(self, key, arr)
        for key, t in names.items():
            object.__setattr__(self, key, t)

    @property
    def n_states(self) -> int:
        """Number of states n."""
        return int(self.A.shape[0])

    @property
    def n_inputs(self) -> int:
        """Number of inputs m."""
        return int(self.B.shape[1])

    @property
    def n_outputs(self) -> int:
        """Number of outputs r."""
        return int(self.C.shape[0])

    def poles(self) -> NDArray[np.complex128]:
        """Eigenvalues of ``A`` (rad/s; for a mode, ``-zeta w ± i w sqrt(1 - zeta^2)``)."""
        return np.linalg.eigvals(self.A).astype(complex)

    def to_control(self, name: str | None = None) -> Any:
        """Return the model as a python-control ``StateSpace`` with its signals named.

        Parameters
        ----------
        name : str, optional
            The system's name (python-control's default if None).

        Returns
        -------
        control.StateSpace
            Continuous time (``dt = 0``), with ``states``, ``inputs`` and
            ``outputs`` labelled by :attr:`state_names`, :attr:`input_names`
            and :attr:`output_names`.

        Raises
        ------
        ModuleNotFoundError
            If python-control is not installed (the message says ``pip install control``).
        """
        try:
            import control
        except ImportError as exc:
            raise ModuleNotFoundError(
                "a python-control StateSpace needs python-control, which crane-shaping does not "
                f"depend on: {CONTROL_INSTALL}",
                name="control",
            ) from exc
        kwargs: dict[str, Any] = {} if name is None else {"name": str(name)}
        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            0,
            states=list(self.state_names),
            inputs=list(self.input_names),
            outputs=list(self.output_names),
            **kwargs,
        )


@dataclass(frozen=True)
class ModalModel:
    r"""Frequencies, damping and input gains of a linear multi-input vibratory system.

    Parameters
    ----------
    frequencies : array_like, shape (p,)
        Undamped natural frequencies :math:`\omega_l` in rad/s, all > 0.
    damping_ratios : array_like, shape (p,)
        Damping ratios :math:`\zeta_l`, each in [0, 1).
    input_gains : array_like, shape (p, k)
        Entries :math:`b^l_k` of the block-diagonal input matrix: the modal
        acceleration of mode ``l`` per unit acceleration of actuator ``k``.
        Units are (modal unit) / (actuator unit); for a pendulum whose modal
        coordinate is the swing angle and a travel drive, rad/m.
    input_names : sequence of str, length k
        Names of the actuators, in the column order of ``input_gains``.
    mode_names : sequence of str, length p, optional
        Names of the modes (default ``"mode0"``, ``"mode1"``, ...).

    Raises
    ------
    ValueError
        If a shape is inconsistent, a frequency is not positive and finite, a
        damping ratio is outside [0, 1), a gain is not finite, or the names are
        not unique.

    Examples
    --------
    The simple pendulum of length 1 m under trolley acceleration:

    >>> import numpy as np
    >>> m = ModalModel([np.sqrt(9.81)], [0.0], [[-1.0]], ["trolley"])
    >>> m.n_modes, m.n_inputs
    (1, 1)
    """

    frequencies: NDArray[np.float64]
    damping_ratios: NDArray[np.float64]
    input_gains: NDArray[np.float64]
    input_names: tuple[str, ...]
    mode_names: tuple[str, ...] = field(default=())

    def __init__(
        self,
        frequencies: ArrayLike,
        damping_ratios: ArrayLike,
        input_gains: ArrayLike,
        input_names: Sequence[str],
        mode_names: Sequence[str] | None = None,
    ) -> None:
        w = np.atleast_1d(np.asarray(frequencies, dtype=float)).copy()
        z = np.atleast_1d(np.asarray(damping_ratios, dtype=float)).copy()
        b = np.atleast_2d(np.asarray(input_gains, dtype=float)).copy()
        names = tuple(str(n) for n in input_names)
        if w.ndim != 1:
            raise ValueError(f"frequencies must be one-dimensional, got shape {w.shape}")
        p = w.shape[0]
        if p == 0:
            raise ValueError("frequencies must hold at least one mode")
        if not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"frequencies must be finite and > 0 rad/s, got {w.tolist()}")
        if z.shape != (p,):
            raise ValueError(f"damping_ratios must have shape ({p},), got {z.shape}")
        if not np.all(np.isfinite(z)) or np.any(z < 0) or np.any(z >= 1):
            raise ValueError(f"damping_ratios must each lie in [0, 1), got {z.tolist()}")
        if b.ndim != 2 or b.shape[0] != p:
            raise ValueError(f"input_gains must have shape ({p}, k), got {b.shape}")
        if not np.all(np.isfinite(b)):
            raise ValueError("input_gains must be finite")
        if len(names) != b.shape[1]:
            raise ValueError(
                f"input_names must have {b.shape[1]} entries (one per column of "
                f"input_gains), got {len(names)}"
            )
        if len(set(names)) != len(names):
            raise ValueError(f"input_names must be unique, got {names}")
        modes = tuple(f"mode{i}" for i in range(p)) if mode_names is None else tuple(mode_names)
        if len(modes) != p:
            raise ValueError(f"mode_names must have {p} entries, got {len(modes)}")
        for arr in (w, z, b):
            arr.setflags(write=False)
        object.__setattr__(self, "frequencies", w)
        object.__setattr__(self, "damping_ratios", z)
        object.__setattr__(self, "input_gains", b)
        object.__setattr__(self, "input_names", names)
        object.__setattr__(self, "mode_names", modes)

    @property
    def n_modes(self) -> int:
        """Number of vibratory modes p."""
        return int(self.frequencies.shape[0])

    @property
    def n_inputs(self) -> int:
        """Number of actuators k."""
        return int(self.input_gains.shape[1])

    @property
    def frequencies_hz(self) -> NDArray[np.float64]:
        r"""Undamped natural frequencies in Hz, :math:`\omega_l / 2\pi`."""
        return self.frequencies / (2.0 * np.pi)

    @property
    def damped_frequencies(self) -> NDArray[np.float64]:
        r"""Damped natural frequencies :math:`\omega_l \sqrt{1-\zeta_l^2}` in rad/s."""
        return self.frequencies * np.sqrt(1.0 - self.damping_ratios**2)

    def input_index(self, name_or_index: str | int) -> int:
        """Column of ``input_gains`` for an actuator given by name or index.

        Raises
        ------
        KeyError
            If the name is not one of ``input_names`` or the index is out of range.
        """
        if isinstance(name_or_index, (int, np.integer)):
            i = int(name_or_index)
            if not 0 <= i < self.n_inputs:
                raise KeyError(f"input index {i} out of range [0, {self.n_inputs})")
            return i
        try:
            return self.input_names.index(name_or_index)
        except ValueError:
            raise KeyError(
                f"unknown input {name_or_index!r}; known inputs: {list(self.input_names)}"
            ) from None

    def state_space(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Block-diagonal state-space matrices of the paper's eq. 12.

        Returns
        -------
        A : ndarray, shape (2p, 2p)
            ``blockdiag([[0, 1], [-omega_l**2, -2 zeta_l omega_l]])``.
        B : ndarray, shape (2p, k)
            Rows ``2l`` are zero, rows ``2l + 1`` hold ``b^l_k``; the state is
            ``[q_1, q_1', q_2, q_2', ...]`` and the input the actuator
            accelerations.
        """
        p, k = self.n_modes, self.n_inputs
        a = np.zeros((2 * p, 2 * p))
        b = np.zeros((2 * p, k))
        for l_, (w, z) in enumerate(zip(self.frequencies, self.damping_ratios, strict=True)):
            a[2 * l_, 2 * l_ + 1] = 1.0
            a[2 * l_ + 1, 2 * l_] = -(w**2)
            a[2 * l_ + 1, 2 * l_ + 1] = -2.0 * z * w
            b[2 * l_ + 1, :] = self.input_gains[l_]
        return a, b

    @overload
    def to_statespace(
        self, output: str = ..., *, as_control: Literal[False] = ...
    ) -> StateSpaceArrays: ...

    @overload
    def to_statespace(self, output: str = ..., *, as_control: Literal[True]) -> Any: ...

    @overload
    def to_statespace(self, output: str = ..., *, as_control: bool) -> Any: ...

    def to_statespace(self, output: str = "position", *, as_control: bool = False) -> Any:
        r"""Return the block-diagonal form of the paper's eq. 12 as a state-space model.

        .. math::

            \dot x = A x + B u, \quad y = C x + D u, \qquad
            x = [q_1, \dot q_1, \dots, q_p, \dot q_p], \quad u = [a_1, \dots, a_k]

        with ``A`` and ``B`` those of :meth:`state_space`, and ``D = 0``.

        Parameters
        ----------
        output : {"position", "rate", "state"}
            What ``y`` holds: the modal coordinates :math:`q_l` (modal units,
            e.g. rad; ``C`` picks rows ``2l`` of the state), their rates
            :math:`\dot q_l` (modal units per second), or the whole state.
        as_control : bool
            Return a python-control ``StateSpace`` (:meth:`StateSpaceArrays.to_control`)
            instead of the arrays. python-control is not a dependency of this
            package (``pip install control``).

        Returns
        -------
        StateSpaceArrays or control.StateSpace
            Signals named ``q_<mode>`` and ``qdot_<mode>`` (states and outputs,
            by :attr:`mode_names`; ``mode<l>`` if those are not unique) and
            ``a_<input>`` (inputs, the actuator accelerations in m/s^2 or
            rad/s^2, by :attr:`input_names`).

        Raises
        ------
        ValueError
            Naming ``output`` or ``as_control`` when it is not one of the allowed values.
        ModuleNotFoundError
            If ``as_control`` is True and python-control is not installed.

        Examples
        --------
        >>> m = ModalModel([2.0], [0.0], [[-0.5]], ["trolley"])
        >>> ss = m.to_statespace()
        >>> ss.state_names, ss.input_names, ss.output_names
        (('q_mode0', 'qdot_mode0'), ('a_trolley',), ('q_mode0',))
        """
        if not isinstance(output, str) or output not in STATESPACE_OUTPUTS:
            raise ValueError(f"output must be one of {STATESPACE_OUTPUTS}, got {output!r}")
        control = flag("as_control", as_control)
        a, b = self.state_space()
        p = self.n_modes
        modes = (
            self.mode_names
            if len(set(self.mode_names)) == p
            else tuple(f"mode{i}" for i in range(p))
        )
        states = tuple(f"{kind}_{mode}" for mode in modes for kind in ("q", "qdot"))
        rows = {
            "position": list(range(0, 2 * p, 2)),
            "rate": list(range(1, 2 * p, 2)),
            "state": list(range(2 * p)),
        }[output]
        arrays = StateSpaceArrays(
            a,
            b,
            np.eye(2 * p)[rows],
            np.zeros((len(rows), self.n_inputs)),
            states,
            tuple(f"a_{name}" for name in self.input_names),
            tuple(states[i] for i in rows),
        )
        return arrays.to_control() if control else arrays

    def select_inputs(self, names: Sequence[str | int]) -> ModalModel:
        """Model restricted to some actuators (columns), in the order given."""
        idx = [self.input_index(n) for n in names]
        return ModalModel(
            self.frequencies,
            self.damping_ratios,
            self.input_gains[:, idx],
            [self.input_names[i] for i in idx],
            self.mode_names,
        )

    def __repr__(self) -> str:
        """Readable summary with frequencies in rad/s and Hz."""
        return (
            f"ModalModel(frequencies={np.round(self.frequencies, 6).tolist()} rad/s "
            f"({np.round(self.frequencies_hz, 6).tolist()} Hz), "
            f"damping_ratios={self.damping_ratios.tolist()}, "
            f"input_gains={self.input_gains.tolist()}, input_names={list(self.input_names)}, "
            f"mode_names={list(self.mode_names)})"
        )
