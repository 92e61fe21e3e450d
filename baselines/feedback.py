r"""Feedback anti-sway baselines: LQR, PD swing damping, and a shaped reference tracked by the LQR.

Closed-loop policies, built like the shapers from the **nominal** plant only
(its :class:`~crane_envs.modal.ModalModel`, drives and control step), with
stable-baselines3's ``predict``, so that the comparison scores them the same
way as every other policy. They read the observation's ``<input>.error``,
``<input>.velocity`` and swing entries (angle and rate of each mode; a
:class:`~crane_envs.sensors.SensorNoise` wrapper corrupts exactly those),
and command the velocity of the inputs the env lets them drive, clipped to
the drive's top speed and to the velocity change its acceleration limit
allows in one control step (the drive would clip there anyway; the clip
keeps the command where the linear design holds: saturation-aware).

Linear model
------------
Per actuated input :math:`j` (position :math:`p_j`, velocity :math:`v_j`)
and per mode :math:`l` an input excites (the block-diagonal form of Vaughan &
Singhose, :math:`\ddot q_l + 2\zeta_l\omega_l\dot q_l + \omega_l^2 q_l =
\sum_j b^l_j a_j`), discretized exactly at the control step :math:`T` for a
drive that reaches the command :math:`u_j` within the step at constant
acceleration :math:`a_j = (u_j - v_j)/T`: :math:`v_j^+ = u_j`,
:math:`p_j^+ = p_j + T (v_j + u_j)/2`, and the modes by the zero-order hold
of the acceleration (:func:`scipy.linalg.expm` of the augmented matrix); an
ideal drive jumps to the command at the step's start (:math:`p_j^+ = p_j +
T u_j`, the velocity change an impulse into the modes). The
inputs the policy does not drive follow their raw reference; their
accelerations enter the modes as a known excitation :math:`w_k`.

The controllers
---------------
* :func:`lqr_policy`, **LQR**: the discrete finite-horizon linear-quadratic
  regulator to the move's target, over a horizon of the raw reference's
  duration plus one period of the slowest swing mode (the time a ZVD shaper
  takes), with the excitation by the other inputs known in advance (the
  affine LQ solution, backward Riccati recursion), then the
  infinite-horizon LQR (:func:`scipy.linalg.solve_discrete_are`) holding the
  target. The Riccati equations are solved with scipy, a dependency already
  (python-control's ``dlqr`` solves the same equation; the finite horizon
  is a few lines of recursion either way).
* :func:`pd_policy`, **PD** swing damping: the classic angle-feedback
  anti-sway controller around the raw reference's motion,
  :math:`u = u^{ref} - (2\zeta_d\omega/b)\,q - k_p (p - p^{ref})`: a
  velocity command proportional to the swing makes the drive's
  acceleration proportional to the swing rate and so adds the damping ratio
  :math:`\zeta_d` = :data:`PD_DAMPING` to the mode; :math:`k_p = \omega/4`
  (1/s) pulls back to the reference position, slowly enough not to fight the
  damping.
* :func:`shaped_lqr_policy`, **shaped reference + LQR**: a ZV/ZVD-shaped
  reference motion and the swing it gives on the nominal model (model
  following), tracked by the infinite-horizon LQR: on the nominal plant the
  shaper alone does the work, and the feedback corrects what the model
  missed, the combination industrial sway controls use.

After the move
--------------
Once the move's plan (LQR) or reference motion (PD, shaped LQR) has ended,
a controller **holds**: it stops its drives while the crane is where it
should be, and wakes up when the swing amplitude (each mode's
:math:`\sqrt{q^2 + (\dot q/\omega)^2}` on the nominal frequency) exceeds
:data:`SWING_LIMIT` or the position is off by more than
:data:`HOLD_POSITION`; then it damps and repositions with its gain until the
amplitude is under :data:`HOLD_RELEASE` (0.1 deg) and the position within
half the move-end tolerance, and stops again. Without that hysteresis a
controller would chase swings of hundredths of a degree and sensor noise at
speeds of 0.1 mm/s forever, and no move would end (:mod:`crane_envs.metrics`);
with it, wind or a badly wrong model keeps it working as long as it must.

Weights (Bryson's rule)
-----------------------
:math:`Q = \mathrm{diag}(1/x_{max}^2)`, :math:`R = \mathrm{diag}(1/\Delta
v_{max}^2)` on the velocity change per step :math:`u - v` (the
acceleration), :math:`\Delta v_{max}` the acceleration limit times
:math:`T` (the top speed for an ideal drive). The largest acceptable
deviations are the suite's own figures: during the move a swing of
:data:`SWING_LIMIT` (0.5 deg, the envs' default settling tolerance) and its
rate at the mode's frequency, the position free; at the horizon's end the
end of a move (:mod:`crane_envs.metrics`: 1 cm, the speed tolerance) and a
swing of :data:`TERMINAL_SWING`; while holding, 2 cm (:data:`HOLD_POSITION`),
the top speed and 0.5 deg.

References
----------
- [B] A. E. Bryson and Y.-C. Ho, *Applied Optimal Control*, 1975 (the
  weighting rule; the finite-horizon LQ regulator).
- [MN] Z. N. Masoud and A. H. Nayfeh, "Sway reduction on container cranes
  using delayed feedback controller", Nonlinear Dynamics 34, 2003 (angle
  and delayed-position feedback on cranes).
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray
from threadpoolctl import threadpool_limits

from baselines.policies import ShapedCommandPolicy, shaper_policy
from crane_envs.envs.base import PulseReference
from crane_envs.metrics import MOVE_POSITION_TOLERANCE, MOVE_SPEED_TOLERANCE

__all__ = [
    "HOLD_POSITION",
    "HOLD_RELEASE",
    "MODE_ENTRIES",
    "PD_DAMPING",
    "SWING_LIMIT",
    "TERMINAL_SWING",
    "TERMINAL_WEIGHT",
    "CraneModel",
    "FeedbackPolicy",
    "crane_model",
    "finite_horizon_gains",
    "lqr_gain",
    "lqr_policy",
    "pd_policy",
    "shaped_lqr_policy",
]

FloatArray = NDArray[np.float64]

SWING_LIMIT = math.radians(0.5)
"""Bryson's largest acceptable swing during a move and while holding (rad)."""
TERMINAL_SWING = math.radians(0.01)
"""... and at the end of the finite horizon (rad)."""
TERMINAL_WEIGHT = 1e6
"""The largest factor on Bryson's terminal weights (the horizon's end all but a constraint);
a move whose plan would ask the drive for more than its limits gets the largest factor of ten
below it that it can follow."""
HOLD_POSITION = 0.02
"""Bryson's largest acceptable position deviation while holding the target (m or rad); also
the deviation that wakes a stopped drive up (see the module notes)."""
HOLD_RELEASE = math.radians(0.1)
"""Swing amplitude (rad) under which a holding controller stops its drives again."""
PD_DAMPING = 0.5
"""Damping ratio the PD policy adds to each swing mode."""

MODE_ENTRIES: Mapping[str, tuple[str, str]] = {
    "swing": ("cable.angle", "cable.rate"),
    "radial": ("swing.radial", "swing.radial_rate"),
    "tangential": ("swing.tangential", "swing.tangential_rate"),
}
"""Observation entries (angle, rate) of each mode name the crane envs' modal models use."""


@dataclass(frozen=True)
class CraneModel:
    """The discrete linear model a feedback policy is designed on (see the module notes).

    Attributes
    ----------
    states : tuple of str
        ``<input>.position``, ``<input>.velocity`` per actuated input, then
        ``<mode>.angle``, ``<mode>.rate`` per mode in the state.
    A, B : ndarray
        ``x+ = A x + B u + E d`` at the control step, ``u`` the velocity commands (m/s, rad/s).
    E : ndarray, shape (n_states, n_other)
        Per input the policy does not drive: its velocity change over the step (``d``).
    modes : tuple of int
        The modal model's modes in the state.
    others : tuple of str
        The inputs the policy does not drive that excite a mode in the state.
    """

    states: tuple[str, ...]
    A: FloatArray
    B: FloatArray
    E: FloatArray
    modes: tuple[int, ...]
    others: tuple[str, ...]


def crane_model(
    model: Any,
    inputs: Sequence[str],
    control_dt: float,
    ideal: Mapping[str, bool] | None = None,
) -> CraneModel:
    """Return the discrete linear model of the actuated ``inputs`` and the modes the inputs excite.

    Parameters
    ----------
    model : ModalModel
        The nominal modal model (frequencies rad/s, gains per unit acceleration).
    inputs : sequence of str
        The actuated inputs (a subset of ``model.input_names``).
    control_dt : float
        Control step (s), > 0.
    ideal : mapping of str to bool, optional
        Per input, whether its drive is ideal: its velocity jumps to the
        command at the step's start (an impulse of acceleration) instead of
        reaching it at constant acceleration within the step. Default: none is.
    """
    gains = np.asarray(model.input_gains, dtype=float)
    cols = [model.input_index(n) for n in inputs]
    others = [n for n in model.input_names if n not in inputs]
    other_cols = [model.input_index(n) for n in others]
    modes = [m for m in range(model.n_modes) if np.any(gains[m, cols] != 0.0)]
    others = [n for n, c in zip(others, other_cols, strict=True) if np.any(gains[modes, c] != 0.0)]
    other_cols = [model.input_index(n) for n in others]
    k, p, t = len(inputs), len(modes), float(control_dt)
    n = 2 * k + 2 * p
    a, b, e = np.zeros((n, n)), np.zeros((n, k)), np.zeros((n, len(others)))
    jumps = dict(ideal or {})
    for j, name in enumerate(inputs):
        a[2 * j, 2 * j] = 1.0
        if jumps.get(name, False):
            b[2 * j, j] = t  # p+ = p + T u
        else:
            a[2 * j, 2 * j + 1] = 0.5 * t
            b[2 * j, j] = 0.5 * t
        b[2 * j + 1, j] = 1.0  # v+ = u
    for i, m in enumerate(modes):
        w, z = float(model.frequencies[m]), float(model.damping_ratios[m])
        cont = np.array([[0.0, 1.0, 0.0], [-w * w, -2.0 * z * w, 1.0], [0.0, 0.0, 0.0]])
        hold = scipy.linalg.expm(cont * t)  # zero-order hold of a unit modal force
        r = 2 * k + 2 * i
        a[r : r + 2, r : r + 2] = hold[:2, :2]
        ramp = hold[:2, 2] / t  # per unit velocity change at constant acceleration
        jump = hold[:2, 1]  # per unit velocity change at the step's start
        for j, (name, col) in enumerate(zip(inputs, cols, strict=True)):
            gamma = jump if jumps.get(name, False) else ramp
            a[r : r + 2, 2 * j + 1] -= gains[m, col] * gamma  # a_j = (u_j - v_j) / T
            b[r : r + 2, j] += gains[m, col] * gamma
        for j, (name, col) in enumerate(zip(others, other_cols, strict=True)):
            e[r : r + 2, j] = gains[m, col] * (jump if jumps.get(name, False) else ramp)
    names = [f"{n}.{q}" for n in inputs for q in ("position", "velocity")]
    names += [f"{model.mode_names[m]}.{q}" for m in modes for q in ("angle", "rate")]
    return CraneModel(tuple(names), a, b, e, tuple(modes), tuple(others))


def _acceleration_cost(r: FloatArray, k: int, n: int) -> tuple[FloatArray, FloatArray]:
    """Return the state and cross weights of ``(u - v)' R (u - v)``: ``(E' R E, -E' R)``."""
    sel = np.zeros((k, n))
    for j in range(k):
        sel[j, 2 * j + 1] = 1.0
    return sel.T @ r @ sel, -sel.T @ r


def lqr_gain(
    a: FloatArray, b: FloatArray, q: FloatArray, r: FloatArray, s: FloatArray | None = None
) -> FloatArray:
    r"""Return the infinite-horizon discrete LQR gain :math:`K` (``u = -K x``).

    Minimizes :math:`\sum x^T Q x + 2 x^T S u + u^T R u`; :math:`P` solves the
    discrete algebraic Riccati equation (:func:`scipy.linalg.solve_discrete_are`,
    on one BLAS thread) and :math:`K = (R + B^T P B)^{-1} (B^T P A + S^T)`.
    """
    with threadpool_limits(limits=1, user_api="blas"):
        p = scipy.linalg.solve_discrete_are(a, b, q, r, s=s)
        cross = 0.0 if s is None else s.T
        return np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a + cross)


def finite_horizon_gains(
    a: FloatArray,
    b: FloatArray,
    q: FloatArray,
    r: FloatArray,
    s: FloatArray,
    q_final: FloatArray,
    excitation: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    r"""Time-varying gains of the affine finite-horizon LQ regulator, ``u_k = -K_k x_k - c_k``.

    Minimizes :math:`\sum_{k<N} (x_k^T Q x_k + 2 x_k^T S u_k + u_k^T R u_k) +
    x_N^T Q_f x_N` subject to :math:`x_{k+1} = A x_k + B u_k + w_k` with the
    known excitation :math:`w_k` (``excitation``, shape ``(N, n)``), by the
    backward recursion :math:`G = R + B^T P B`, :math:`K_k = G^{-1}(B^T P A +
    S^T)`, :math:`c_k = G^{-1} B^T (P w_k + p)`, :math:`P \leftarrow Q + A^T P
    A - (A^T P B + S) K_k`, :math:`p \leftarrow A^T (P w_k + p) - (B^T P A +
    S^T)^T c_k`, from :math:`P = Q_f`, :math:`p = 0`.

    Returns
    -------
    gains : ndarray, shape (N, n_inputs, n_states)
    offsets : ndarray, shape (N, n_inputs)
    """
    n_steps = excitation.shape[0]
    gains = np.empty((n_steps, b.shape[1], a.shape[0]))
    offsets = np.empty((n_steps, b.shape[1]))
    with threadpool_limits(limits=1, user_api="blas"):
        p_mat, p_vec = q_final.copy(), np.zeros(a.shape[0])
        for k in range(n_steps - 1, -1, -1):
            w = excitation[k]
            g = r + b.T @ p_mat @ b
            h = b.T @ p_mat @ a + s.T
            pw = p_mat @ w + p_vec
            gain = np.linalg.solve(g, h)
            offset = np.linalg.solve(g, b.T @ pw)
            p_mat = q + a.T @ p_mat @ a - h.T @ gain
            p_mat = 0.5 * (p_mat + p_mat.T)
            p_vec = a.T @ pw - h.T @ offset
            gains[k], offsets[k] = gain, offset
    return gains, offsets


def _bryson(limits: Sequence[float]) -> FloatArray:
    """``diag(1 / limit^2)``; an infinite limit weighs nothing."""
    return np.diag([0.0 if math.isinf(x) else 1.0 / (x * x) for x in limits])


class FeedbackPolicy:
    """State feedback of a crane's actuated inputs, with SB3's ``predict`` (module notes).

    Use :func:`lqr_policy`, :func:`pd_policy` or :func:`shaped_lqr_policy`.

    Parameters
    ----------
    env : gymnasium.Env
        The nominal plant (its unwrapped env gives the inputs, observation
        layout, drives and control step).
    name : str
        Label used in reports.
    kind : str
        ``"lqr"`` (finite-horizon regulator to the target, then holding),
        ``"track"`` (a gain around a reference motion: ``pd`` and the shaped LQR).
    gain : ndarray, optional
        The tracking or holding gain (``n_inputs x n_states``); default the
        infinite-horizon LQR's.
    reference : ShapedCommandPolicy, optional
        For ``"track"``: gives each actuated input's reference command (a
        shaper); default the raw reference.
    follow_swing : bool
        For ``"track"``: whether the reference includes the swing the
        reference motion gives on the nominal model (model following) or
        is zero swing.
    """

    def __init__(
        self,
        env: Any,
        name: str,
        kind: str = "lqr",
        gain: FloatArray | None = None,
        reference: ShapedCommandPolicy | None = None,
        follow_swing: bool = False,
    ) -> None:
        if kind not in ("lqr", "track"):
            raise ValueError(f"kind must be 'lqr' or 'track', got {kind!r}")
        u = getattr(env, "unwrapped", env)
        self.name = name
        self.kind = kind
        self.actuated = tuple(u.actuated)
        modal = u.modal_model()
        ideal = {n: bool(spec.ideal) for n, spec in u.drive_specs.items()}
        self.model = crane_model(modal, self.actuated, float(u.control_dt), ideal)
        for m in self.model.modes:
            if modal.mode_names[m] not in MODE_ENTRIES:
                raise ValueError(
                    f"feedback baselines observe the modes {sorted(MODE_ENTRIES)}; this env's "
                    f"model has {list(modal.mode_names)} (the double pendulum is not supported)"
                )
        names = list(u.observation_names)
        self._error = [names.index(f"{a}.error") for a in self.actuated]
        self._velocity = [names.index(f"{a}.velocity") for a in self.actuated]
        self._raw = [names.index(f"{a}.reference") for a in self.actuated]
        self._other_error = [names.index(f"{o}.error") for o in self.model.others]
        self._time = names.index("time")
        self._time_left = names.index("reference_time_left")
        self._modes = [
            tuple(names.index(e) for e in MODE_ENTRIES[modal.mode_names[m]])
            for m in self.model.modes
        ]
        speeds = u.max_speeds
        self._speeds = np.array([speeds[a] for a in self.actuated])
        specs = u.drive_specs
        dt = float(u.control_dt)
        self._dt = dt
        self._dv = np.array(
            [math.inf if specs[a].ideal else specs[a].max_acceleration * dt for a in self.actuated]
        )
        self._other_speeds = [speeds[o] for o in self.model.others]
        self._n_substeps, self._physics_dt = int(u.n_substeps), float(u.physics_dt)
        self._replica_protos = [u.drive_replica(a) for a in self.actuated]
        self._other_protos = [u.drive_replica(o) for o in self.model.others]
        self._omegas = [float(modal.frequencies[m]) for m in self.model.modes]
        self._slowest = min(
            (float(modal.damped_frequencies[m]) for m in self.model.modes), default=math.inf
        )
        k, n = len(self.actuated), len(self.model.states)
        dv = np.where(np.isinf(self._dv), self._speeds, self._dv)
        self._r = _bryson(dv.tolist())
        self._q_acc, self._s = _acceleration_cost(self._r, k, n)
        swing = []
        for m in self.model.modes:
            w = float(modal.frequencies[m])
            swing += [SWING_LIMIT, SWING_LIMIT * w]
        hold = [x for v in self._speeds for x in (HOLD_POSITION, v)]
        self._q_move = self._q_acc  # during the move: the drives' acceleration only
        terminal = [
            x for v in self._speeds for x in (MOVE_POSITION_TOLERANCE, MOVE_SPEED_TOLERANCE * v)
        ]
        terminal_swing = []
        for m in self.model.modes:
            w = float(modal.frequencies[m])
            terminal_swing += [TERMINAL_SWING, TERMINAL_SWING * w]
        self._q_final = _bryson(terminal + terminal_swing)
        q_hold = _bryson(hold + swing) + self._q_acc
        self.gain = (
            lqr_gain(self.model.A, self.model.B, q_hold, self._r, self._s)
            if gain is None
            else np.asarray(gain, dtype=float)
        )
        """The holding (``"lqr"``) or tracking (``"track"``) gain, inputs x states."""
        self._reference = reference
        self._follow = bool(follow_swing)
        self._plan_cache: dict[tuple[float, ...], tuple[FloatArray, FloatArray]] = {}
        self.reset()

    # ------------------------------------------------------------- episode
    def reset(self) -> None:
        """Start a new episode (the reference motion and the plan restart)."""
        self._replicas = [copy.copy(d) for d in self._replica_protos]
        self._ref_error: FloatArray | None = None
        self._ref_swing = np.zeros(len(self.model.states) - 2 * len(self.actuated))
        self._plan: tuple[FloatArray, FloatArray] | None = None
        self._step = 0
        self._hold: str | None = None  # None during the move, then "idle" or "active"
        if self._reference is not None:
            self._reference.reset()

    def _excitation(self, obs: FloatArray, n_steps: int) -> FloatArray:
        """Return the known excitation ``E d_k`` by the inputs the policy does not drive."""
        w = np.zeros((n_steps, len(self.model.states)))
        for j, (proto, col) in enumerate(zip(self._other_protos, self._other_error, strict=True)):
            drive = copy.copy(proto)
            pulse = PulseReference(float(obs[col]), self._other_speeds[j], self._dt)
            v_prev = drive.velocity
            for k in range(n_steps):
                drive.set_command(pulse.mean_velocity(k * self._dt, (k + 1) * self._dt))
                drive.profile(self._n_substeps, self._physics_dt)
                w[k] += self.model.E[:, j] * (drive.velocity - v_prev)
                v_prev = drive.velocity
        return w

    def _make_plan(self, obs: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Return the finite-horizon gains of this episode's move (cached by its start)."""
        duration = float(obs[self._time_left])
        period = 2.0 * math.pi / self._slowest if math.isfinite(self._slowest) else 0.0
        n_steps = max(1, math.ceil((duration + period) / self._dt - 1e-9))
        x0 = self._state(obs)
        key = (n_steps, *np.round(x0, 12), *(round(float(obs[c]), 12) for c in self._other_error))
        if key not in self._plan_cache:
            if len(self._plan_cache) > 64:
                self._plan_cache.clear()
            self._plan_cache[key] = self._plan_within_limits(x0, self._excitation(obs, n_steps))
        return self._plan_cache[key]

    def _plan_within_limits(self, x0: FloatArray, w: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Return the finite-horizon plan with the largest terminal weight the drives follow.

        From :data:`TERMINAL_WEIGHT` down by factors of 10: the first plan
        whose nominal motion from ``x0`` keeps every step's velocity change
        within the drive's acceleration limit (and its speed within the top
        speed); the last (weight 1) if none does.
        """
        m = self.model
        k = len(self.actuated)
        weight = TERMINAL_WEIGHT
        while True:
            gains, offsets = finite_horizon_gains(
                m.A, m.B, self._q_move, self._r, self._s, weight * self._q_final, w
            )
            x, ok = x0.copy(), True
            for step in range(w.shape[0]):
                u = -gains[step] @ x - offsets[step]
                v = x[1 : 2 * k : 2]
                if np.any(np.abs(u - v) > self._dv * (1.0 + 1e-9)) or np.any(
                    np.abs(u) > self._speeds * (1.0 + 1e-9)
                ):
                    ok = False
                    break
                x = m.A @ x + m.B @ u + w[step]
            if ok or weight <= 1.0:
                return gains, offsets
            weight /= 10.0

    def _state(self, obs: FloatArray) -> FloatArray:
        """Deviation of the state from the target (``"lqr"``): position error negated."""
        k = len(self.actuated)
        x = np.empty(len(self.model.states))
        for j in range(k):
            x[2 * j] = -float(obs[self._error[j]])
            x[2 * j + 1] = float(obs[self._velocity[j]])
        for i, (angle, rate) in enumerate(self._modes):
            x[2 * k + 2 * i] = obs[angle]
            x[2 * k + 2 * i + 1] = obs[rate]
        return x

    def _reference_commands(self, obs: FloatArray, start: bool) -> FloatArray:
        if self._reference is None:
            return np.array([float(obs[i]) for i in self._raw])
        action, _ = self._reference.predict(obs, None, np.array([start]), True)
        return np.asarray(action, dtype=float).reshape(-1) * self._speeds

    def _tracking(self, obs: FloatArray, start: bool) -> tuple[FloatArray, FloatArray]:
        """Feedforward command and state deviation from the reference motion (``"track"``)."""
        error = np.array([obs[i] for i in self._error])  # target - position
        if self._ref_error is None:
            self._ref_error = error.copy()  # the reference motion starts where the crane is
        k = len(self.actuated)
        x = self._state(obs)
        u_ref = self._reference_commands(obs, start)
        feedforward = np.empty(k)
        v_before = np.empty(k)
        for j, drive in enumerate(self._replicas):
            # deviations from the reference motion now: p - p_ref = E_ref - e
            x[2 * j] = self._ref_error[j] - error[j]
            x[2 * j + 1] -= drive.velocity
            v_before[j] = drive.velocity
            x0 = drive.position
            drive.set_command(float(u_ref[j]))
            drive.profile(self._n_substeps, self._physics_dt)
            self._ref_error[j] -= drive.position - x0
            feedforward[j] = drive.velocity  # the velocity it reaches by the step's end
        if self._follow:
            x[2 * k :] -= self._ref_swing
            # the nominal swing over the coming step under the reference motion
            m = self.model
            rows = slice(2 * k, None)
            ref_state = np.concatenate([np.zeros(2 * k), self._ref_swing])
            for j in range(k):
                ref_state[2 * j + 1] = v_before[j]
            self._ref_swing = m.A[rows] @ ref_state + m.B[rows] @ feedforward
        return feedforward, x

    def predict(
        self,
        observation: Any,
        state: Any = None,
        episode_start: Any = None,
        deterministic: bool = True,
    ) -> tuple[NDArray[np.float32], None]:
        """Return the action for one observation (SB3's ``predict`` signature)."""
        obs = np.asarray(observation, dtype=float)
        if obs.ndim != 1:
            raise ValueError(f"policy {self.name!r} acts on one env: observation must be 1-D")
        start = obs[self._time] == 0.0 or (
            episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[0])
        )
        if start:
            self.reset()
        if self.kind == "lqr":
            if self._plan is None:
                self._plan = self._make_plan(obs)
            gains, offsets = self._plan
            x = self._state(obs)
            if self._step < gains.shape[0]:
                command = -gains[self._step] @ x - offsets[self._step]
            else:
                command = self._holding(x, -self.gain @ x)
        else:
            feedforward, x = self._tracking(obs, start)
            command = feedforward - self.gain @ x
            if (
                obs[self._time_left] <= 0.0
                and not np.any(feedforward)
                and all(d.velocity == 0.0 for d in self._replicas)
            ):
                command = self._holding(x, command)
        self._step += 1
        velocity = np.array([obs[i] for i in self._velocity])
        command = np.clip(command, velocity - self._dv, velocity + self._dv)
        return np.clip(command / self._speeds, -1.0, 1.0).astype(np.float32), None

    def _holding(self, x: FloatArray, command: FloatArray) -> FloatArray:
        """Return the command after the move: ``command`` while woken up, else a stop."""
        k = len(self.actuated)
        position = float(np.max(np.abs(x[0 : 2 * k : 2]))) if k else 0.0
        amplitude = 0.0
        for i, w in enumerate(self._omegas):
            q, rate = x[2 * k + 2 * i], x[2 * k + 2 * i + 1]
            amplitude = max(amplitude, math.hypot(q, rate / w))
        if self._hold == "active":
            if amplitude < HOLD_RELEASE and position < 0.5 * MOVE_POSITION_TOLERANCE:
                self._hold = "idle"
        elif self._hold == "idle":
            if amplitude > SWING_LIMIT or position > HOLD_POSITION:
                self._hold = "active"
        else:  # the move just ended
            calm = amplitude < HOLD_RELEASE and position < 0.5 * MOVE_POSITION_TOLERANCE
            self._hold = "idle" if calm else "active"
        return command if self._hold == "active" else np.zeros(k)

    def __repr__(self) -> str:
        """Name and the inputs it drives."""
        return f"FeedbackPolicy({self.name!r}, drives={list(self.actuated)})"


def _pd_gain(env: Any) -> FloatArray:
    """Return the PD policy's gain (module notes) on the nominal model of ``env``."""
    u = getattr(env, "unwrapped", env)
    modal = u.modal_model()
    inputs = tuple(u.actuated)
    ideal = {n: bool(spec.ideal) for n, spec in u.drive_specs.items()}
    m = crane_model(modal, inputs, float(u.control_dt), ideal)
    k, p = len(inputs), len(m.modes)
    gain = np.zeros((k, 2 * k + 2 * p))
    gains = np.asarray(modal.input_gains)
    slowest = min((float(modal.frequencies[i]) for i in m.modes), default=1.0)
    for j, name in enumerate(inputs):
        col = modal.input_index(name)
        gain[j, 2 * j] = slowest / 4.0  # back to the reference position
        for i, mode in enumerate(m.modes):
            g = gains[mode, col]
            if g != 0.0:
                # u = u_ref - (2 zeta_d w / b) q: the acceleration adds 2 zeta_d w to the damping
                gain[j, 2 * k + 2 * i] = 2.0 * PD_DAMPING * float(modal.frequencies[mode]) / g
    return gain


def lqr_policy(env: Any) -> FeedbackPolicy:
    """LQR anti-sway: the finite-horizon LQ regulator of the move, then holding (module notes)."""
    return FeedbackPolicy(env, "lqr", "lqr")


def pd_policy(env: Any) -> FeedbackPolicy:
    """Classic angle-feedback (PD) swing damping around the raw reference's motion."""
    return FeedbackPolicy(env, "pd", "track", gain=_pd_gain(env))


def shaped_lqr_policy(env: Any, shaper: str = "zvd") -> FeedbackPolicy:
    """Track a ZV/ZVD-shaped reference and its nominal swing with the LQR (module notes).

    Parameters
    ----------
    env : gymnasium.Env
        The nominal plant.
    shaper : str
        The single-input shaper of the reference (a name of the shaper table).
    """
    reference = shaper_policy(env, shaper)
    return FeedbackPolicy(env, f"{shaper}+lqr", "track", reference=reference, follow_swing=True)
