"""Multi-input shapers against the paper's equations and independent simulations."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from scipy import signal

from baselines.multi_input import (
    InfeasibleShaperError,
    MultiInputShaper,
    mi_zv,
    mi_zvd,
    multi_input_residual_vibration,
    multi_input_vector_diagram,
    scale_by_input_gains,
    solve_multi_input,
)
from baselines.shapers import Shaper, convolve, residual_vibration, zv, zvd
from crane_envs.modal import ModalModel

# The paper's simple rotational model (Fig. 8, eqs. 2-3); k/m chosen so that half a
# period is exactly 50 samples of 0.01 s, which makes ZOH simulation of the shaped
# commands exact.
K_SPRING = (2 * math.pi) ** 2
MASS = 1.0
LENGTH = 0.5
DT = 0.01


def rotational_model(length=LENGTH, k=K_SPRING, m=MASS, zeta=0.0):
    return ModalModel([math.sqrt(k / m)], [zeta], [[k / m, -k * length / m]], ["x1", "theta"])


def combined_reference(mis, gains, omega, zeta):
    """sum_k b_k sum_i A_ki exp(zeta w t)[cos, sin](w_d t), written out independently."""
    wd = omega * math.sqrt(1 - zeta**2)
    c = s = 0.0
    for g, (_, seq) in zip(gains, mis.items(), strict=True):
        for a, t in zip(seq.amplitudes, seq.times, strict=True):
            c += g * a * math.exp(zeta * omega * t) * math.cos(wd * t)
            s += g * a * math.exp(zeta * omega * t) * math.sin(wd * t)
    return c, s


def simulate_rotational(x1_seq, theta_seq, length=LENGTH, k=K_SPRING, m=MASS):
    """Eq. 3 of the paper with position inputs x1 and theta, shaped position steps, ZOH."""
    n = 400
    u = np.zeros((n, 2))
    for col, seq in enumerate((x1_seq, theta_seq)):
        for a, t in zip(seq.amplitudes, seq.times, strict=True):
            j = round(t / DT)
            assert abs(j * DT - t) < 1e-9
            u[j:, col] += a
    a_mat = [[0.0, 1.0], [-k / m, 0.0]]
    b_mat = [[0.0, 0.0], [k / m, -k * length / m]]
    sys_ = signal.lti(a_mat, b_mat, [[1.0, 0.0]], [[0.0, 0.0]])
    _, _, x = signal.lsim(sys_, u, np.arange(n) * DT, interp=False)
    rest = u[-1, 0] - length * u[-1, 1]  # static position of the mass
    w = math.sqrt(k / m)
    return math.hypot(x[-1, 0] - rest, x[-1, 1] / w)


# --------------------------------------------------------------------------- the paper's eqs. 4-10


@pytest.mark.parametrize(("length", "k", "m"), [(LENGTH, K_SPRING, MASS), (2.0, 4.0, 1.0)])
def test_mi_zv_reproduces_eq_9(length, k, m):
    model = rotational_model(length, k, m)
    mi = mi_zv(model, "x1", "theta")
    np.testing.assert_array_equal(mi["x1"].amplitudes, [1.0])
    np.testing.assert_array_equal(mi["x1"].times, [0.0])
    np.testing.assert_allclose(mi["theta"].amplitudes, [0.5 / length, -0.5 / length], rtol=1e-15)
    np.testing.assert_allclose(mi["theta"].times, [0.0, math.pi / math.sqrt(k / m)], rtol=1e-15)
    assert mi.rigid_body == pytest.approx({"x1": 1.0, "theta": 0.0})


def test_scaling_eqs_4_to_9():
    model = rotational_model(2.0, 4.0, 1.0)
    t2 = math.pi / 2.0
    unscaled = {"x1": Shaper([1.0], [0.0]), "theta": Shaper([-0.5, 0.5], [0.0, t2])}
    mi = scale_by_input_gains(unscaled, model)
    np.testing.assert_allclose(mi["x1"].amplitudes, [1.0])
    np.testing.assert_allclose(mi["theta"].amplitudes, [0.25, -0.25])
    # Eq. 10: for two inputs, theta relative to x1 scales by B(2,1) / B(2,2) = -1 / L.
    ratio = mi["theta"].amplitudes / unscaled["theta"].amplitudes
    np.testing.assert_allclose(ratio, -1.0 / 2.0)


def test_unscaled_sequences_excite_more_than_unshaped_and_scaled_cancel():
    model = rotational_model()
    t2 = math.pi / math.sqrt(K_SPRING / MASS)
    unit = Shaper([1.0], [0.0])
    zero = Shaper([0.0], [0.0])
    unscaled_theta = Shaper([-0.5, 0.5], [0.0, t2])
    scaled = mi_zv(model, "x1", "theta")
    unshaped = simulate_rotational(unit, zero)
    unscaled = simulate_rotational(unit, unscaled_theta)
    shaped = simulate_rotational(scaled["x1"], scaled["theta"])
    assert unscaled > unshaped  # the paper's Fig. 9
    assert unscaled / unshaped == pytest.approx(1.0 + LENGTH, rel=1e-6)
    assert shaped / unshaped < 1e-8
    # The library's measure agrees with the simulation.
    mi_unscaled = MultiInputShaper({"x1": unit, "theta": unscaled_theta})
    assert multi_input_residual_vibration(mi_unscaled, model) == pytest.approx(1.0 + LENGTH)
    assert multi_input_residual_vibration(scaled, model) < 1e-12


def test_multi_input_vector_diagram_of_mi_zv_is_fig_4():
    model = rotational_model()
    d = multi_input_vector_diagram(mi_zv(model, "x1", "theta"), model)
    assert [v.label for v in d.vectors] == ["1A1", "2A1", "2A2"]
    assert [v.input_name for v in d.vectors] == ["x1", "theta", "theta"]
    np.testing.assert_allclose([v.amplitude for v in d.vectors], [1.0, -0.5, 0.5], atol=1e-15)
    np.testing.assert_allclose([v.angle for v in d.vectors], [0.0, 0.0, math.pi], atol=1e-15)
    assert [v.negative for v in d.vectors] == [False, True, False]
    assert d.magnitude < 1e-12
    # Unscaled (eqs. 4-5) the diagram does not close: the resultant is 1 + L.
    t2 = math.pi / math.sqrt(K_SPRING / MASS)
    raw = MultiInputShaper({"x1": Shaper([1.0], [0.0]), "theta": Shaper([-0.5, 0.5], [0.0, t2])})
    assert multi_input_vector_diagram(raw, model).magnitude == pytest.approx(1.0 + LENGTH)


# --------------------------------------------------------------------------- damped MI-ZV


def test_damped_mi_zv_sums_to_damped_zv():
    zeta = 0.1
    model = ModalModel([2.0], [zeta], [[3.0, -1.5]], ["base", "slew"])
    mi = mi_zv(model, "base", "slew")
    k = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    td = 2 * math.pi / (2.0 * math.sqrt(1 - zeta**2))
    comb = mi.combined(model)
    np.testing.assert_allclose(comb.amplitudes / 3.0, [1 / (1 + k), k / (1 + k)], atol=1e-14)
    np.testing.assert_allclose(comb.times, [0.0, td / 2], rtol=1e-14)
    c, s = combined_reference(mi, [3.0, -1.5], 2.0, zeta)
    assert math.hypot(c, s) < 1e-12
    assert mi["slew"].dc_gain == pytest.approx(0.0, abs=1e-15)


def test_mi_zv_with_extra_inputs_leaves_them_unused():
    model = ModalModel([1.0], [0.0], [[1.0, 2.0, -0.5]], ["a", "b", "c"])
    mi = mi_zv(model, "c", "a")
    assert mi.input_names == ("a", "b", "c")
    assert mi.used_inputs == ("a", "c")
    np.testing.assert_array_equal(mi["b"].amplitudes, [0.0])
    np.testing.assert_allclose(mi["a"].amplitudes, [0.25, -0.25])  # (b_c / b_a) * 0.5 * [-1, 1]


def test_mi_zv_rejects_bad_inputs():
    model = ModalModel([1.0], [0.0], [[1.0, 0.0]], ["a", "b"])
    with pytest.raises(ValueError, match="secondary"):
        mi_zv(model, "a", "b")
    with pytest.raises(ValueError, match="different"):
        mi_zv(model, "a", "a")
    with pytest.raises(KeyError, match="unknown input"):
        mi_zv(model, "a", "nope")


# --------------------------------------------------------------------------- MI-ZVD


def two_mass_model(zeta=0.0):
    # Seed Fig. 6: both inputs act identically on the vibratory mode; half period 0.5 s.
    w = 2 * math.pi / math.sqrt(1 - zeta**2)
    return ModalModel([w], [zeta], [[1.0, 1.0]], ["u1", "u2"])


@pytest.mark.parametrize("zeta", [0.0, 0.1])
def test_mi_zvd_combined_is_zvd(zeta):
    model = ModalModel([1.7], [zeta], [[2.0, -0.5]], ["u1", "u2"])
    mi = mi_zvd(model, "u1", "u2")
    k = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    td = 2 * math.pi / (1.7 * math.sqrt(1 - zeta**2))
    comb = mi.combined(model).scaled(1 / 2.0)
    np.testing.assert_allclose(
        comb.amplitudes, [1 / (1 + k) ** 2, 2 * k / (1 + k) ** 2, k**2 / (1 + k) ** 2], atol=1e-12
    )
    np.testing.assert_allclose(comb.times, [0.0, td / 2, td], rtol=1e-12)
    # The primary is the (damped) ZV command and sums to one; the secondary sums to zero.
    np.testing.assert_allclose(mi["u1"].amplitudes, [1 / (1 + k), k / (1 + k)], atol=1e-14)
    assert mi["u2"].dc_gain == pytest.approx(0.0, abs=1e-14)
    # Zero vibration and zero derivative at the design frequency.
    assert multi_input_residual_vibration(mi, model) < 1e-12
    h = 1e-5
    dv = (
        multi_input_residual_vibration(mi, model, omega=1.7 * (1 + h))
        - multi_input_residual_vibration(mi, model, omega=1.7 * (1 - h))
    ) / (2 * h * 1.7)
    assert abs(dv) < 1e-8


def test_mi_zvd_undamped_secondary_is_a_negative_pulse():
    model = two_mass_model()
    mi = mi_zvd(model, "u1", "u2")
    np.testing.assert_allclose(mi["u2"].amplitudes, [-0.25, 0.25], atol=1e-15)
    np.testing.assert_allclose(mi["u2"].times, [0.0, 1.0], rtol=1e-15)


def simulate_mode(commands, omega, dt=DT, n=600):
    """Residual amplitude of q'' + w^2 q = w^2 sum(u) after shaped unit steps (lsim, ZOH)."""
    u = np.zeros(n)
    for seq in commands:
        for a, t in zip(seq.amplitudes, seq.times, strict=True):
            j = round(t / dt)
            assert abs(j * dt - t) < 1e-9
            u[j:] += a
    sys_ = signal.lti([[0, 1], [-(omega**2), 0]], [[0], [omega**2]], [[1, 0]], [[0]])
    _, _, x = signal.lsim(sys_, u, np.arange(n) * dt, interp=False)
    return math.hypot(x[-1, 0] - u[-1], x[-1, 1] / omega)


def test_mi_zvd_robustness_at_minus_20_percent():
    model = two_mass_model()
    w = float(model.frequencies[0])
    mi = mi_zvd(model, "u1", "u2")
    plant = 0.8 * w
    v_mi = multi_input_residual_vibration(mi, model, omega=plant)
    v_zv = residual_vibration(mi["u1"], plant)
    assert v_mi == pytest.approx(math.cos(0.4 * math.pi) ** 2, abs=1e-12)  # 0.0955
    assert v_zv == pytest.approx(math.cos(0.4 * math.pi), abs=1e-12)  # 0.309
    assert v_mi < v_zv / 3
    # The same from an independent simulation of the plant with the frequency error.
    unshaped = simulate_mode([Shaper([1.0], [0.0])], plant)
    assert simulate_mode([mi["u1"], mi["u2"]], plant) / unshaped == pytest.approx(v_mi, abs=1e-8)
    assert simulate_mode([mi["u1"]], plant) / unshaped == pytest.approx(v_zv, abs=1e-8)
    assert simulate_mode([mi["u1"], mi["u2"]], w) / simulate_mode([Shaper([1.0], [0.0])], w) < 1e-9


# --------------------------------------------------------------------------- scaling details


def test_scaling_modal_dc_gain_on_the_unity_magnitude_diagram():
    # Seed Fig. 5: UM-ZV spread over two identical inputs.
    model = two_mass_model()
    t = 2 * math.pi / float(model.frequencies[0])
    seqs = {
        "u1": Shaper([1.0, 1.0], [0.0, t / 3]),
        "u2": Shaper([0.0, -1.0], [0.0, t / 6]),
    }
    modal = scale_by_input_gains(seqs, model, dc_gain="modal")
    np.testing.assert_allclose(modal["u1"].amplitudes, [1.0, 1.0])
    np.testing.assert_allclose(modal["u2"].amplitudes, [0.0, -1.0])
    primary = scale_by_input_gains(seqs, model, dc_gain="primary")
    assert primary["u1"].dc_gain == pytest.approx(1.0)
    for mi in (modal, primary):
        assert multi_input_residual_vibration(mi, model) < 1e-12


def test_scaling_rejects_degenerate_cases():
    model = ModalModel([1.0], [0.0], [[1.0, 0.0]], ["a", "b"])
    with pytest.raises(ValueError, match="zero gain"):
        scale_by_input_gains(
            {"a": Shaper([1.0], [0.0]), "b": Shaper([1.0, -1.0], [0.0, 1.0])}, model
        )
    with pytest.raises(ValueError, match="sum to zero"):
        scale_by_input_gains({"a": Shaper([1.0, -1.0], [0.0, 1.0])}, model)
    with pytest.raises(ValueError, match="dc_gain"):
        scale_by_input_gains({"a": Shaper([1.0], [0.0])}, model, dc_gain="total")  # type: ignore[arg-type]


def test_multi_input_shaper_container():
    mi = MultiInputShaper([Shaper([1.0], [0.0]), Shaper([0.0], [0.0])], ["a", "b"])
    assert mi.n_inputs == len(mi) == 2
    assert mi.used_inputs == ("a",)
    assert mi[1] is mi["b"]
    assert mi.duration == 0.0
    with pytest.raises(ValueError, match="unique"):
        MultiInputShaper([Shaper([1.0], [0.0])] * 2, ["a", "a"])
    with pytest.raises(ValueError, match="entries"):
        MultiInputShaper([Shaper([1.0], [0.0])], ["a", "b"])
    with pytest.raises(ValueError, match="at least one"):
        MultiInputShaper({})
    with pytest.raises(KeyError, match="unknown input"):
        mi["c"]
    with pytest.raises(ValueError, match="zero net modal forcing"):
        multi_input_residual_vibration(
            MultiInputShaper({"a": Shaper([0.0], [0.0]), "b": Shaper([0.0], [0.0])}),
            ModalModel([1.0], [0.0], [[1.0, 1.0]], ["a", "b"]),
        )


# --------------------------------------------------------------------------- general solver


def bench_model():
    return ModalModel([1.0, 2.7], [0.0, 0.05], [[1.0, 0.6], [-0.4, 1.2]], ["trolley", "bridge"])


def check_solution(sol, model, rigid, bounds, derivatives=(0, 0), tol=1e-8):
    """Check every constraint on the returned sequences with independent sums."""
    mi = sol.shaper
    for l_, d_max in enumerate(derivatives):
        w = float(model.frequencies[l_])
        z = float(model.damping_ratios[l_])
        wd = w * math.sqrt(1 - z * z)
        gains = model.input_gains[l_]
        for d in range(d_max + 1):
            c = s = scale = 0.0
            for g, (_, seq) in zip(gains, mi.items(), strict=True):
                for a, t in zip(seq.amplitudes, seq.times, strict=True):
                    weight = (w * t) ** d * math.exp(z * w * t)
                    c += g * a * weight * math.cos(wd * t)
                    s += g * a * weight * math.sin(wd * t)
                    scale += (
                        abs(g * a) * max(1.0, w * mi.duration) ** d * math.exp(z * w * mi.duration)
                    )
            assert abs(c) / scale < tol and abs(s) / scale < tol
    for (name, seq), r, (lo, hi) in zip(mi.items(), rigid, bounds, strict=True):
        assert seq.dc_gain == pytest.approx(r, abs=tol)
        nz = seq.amplitudes[seq.amplitudes != 0.0]
        assert np.all(nz >= lo - tol) and np.all(nz <= hi + tol), name
        assert np.all(np.diff(seq.times) > 0)
    assert sol.max_residual < tol


def test_general_solver_two_inputs_two_modes_with_bounds():
    model = bench_model()
    bounds = [(0.0, 1.0), (-1.0, 1.0)]
    sol = solve_multi_input(model, [3, 2], rigid_body=[1.0, 0.0], amplitude_bounds=bounds)
    check_solution(sol, model, [1.0, 0.0], bounds)
    single = convolve(zv(1.0, 0.0), zv(2.7, 0.05))
    assert sol.duration <= single.duration
    assert sol.n_feasible >= 1 and sol.n_starts == 8
    assert sol.shaper["trolley"].n_impulses <= 3
    # Deterministic for a given seed.
    again = solve_multi_input(model, [3, 2], rigid_body=[1.0, 0.0], amplitude_bounds=bounds)
    np.testing.assert_array_equal(again.shaper["bridge"].times, sol.shaper["bridge"].times)


def test_general_solver_derivative_constraints():
    model = bench_model()
    bounds = [(0.0, 1.0), (-0.5, 0.5)]
    sol = solve_multi_input(
        model, [3, 3], rigid_body=[1.0, 0.0], amplitude_bounds=bounds, derivatives=[1, 0]
    )
    check_solution(sol, model, [1.0, 0.0], bounds, derivatives=(1, 0))
    assert sol.duration <= convolve(zvd(1.0), zv(2.7, 0.05)).duration + 1e-9


def test_general_solver_finds_the_seed_mi_zv():
    model = rotational_model(2.0, 4.0, 1.0)
    sol = solve_multi_input(model, [1, 2], rigid_body=[1.0, 0.0], fixed_start=["x1", "theta"])
    np.testing.assert_allclose(sol.shaper["x1"].amplitudes, [1.0], atol=1e-12)
    np.testing.assert_allclose(sol.shaper["theta"].amplitudes, [0.25, -0.25], atol=1e-10)
    np.testing.assert_allclose(sol.shaper["theta"].times, [0.0, math.pi / 2], atol=1e-9)


def test_general_solver_mi_zv_from_an_amplitude_bound():
    # Posed as a bound instead: secondary impulses limited to 0.5 / L, primary at t = 0.
    length = 2.0
    model = rotational_model(length, 4.0, 1.0)
    bounds = [(-math.inf, math.inf), (-0.5 / length, 0.5 / length)]
    sol = solve_multi_input(
        model, [1, 2], rigid_body=[1.0, 0.0], amplitude_bounds=bounds, fixed_start=["x1"]
    )
    theta = sol.shaper["theta"]
    nonzero = theta.amplitudes != 0.0  # the optimum is flat in time: t_1 is found to ~1e-8 s
    np.testing.assert_allclose(theta.amplitudes[nonzero], [0.25, -0.25], atol=1e-9)
    np.testing.assert_allclose(theta.times[nonzero], [0.0, math.pi / 2], atol=1e-6)


def test_general_solver_leaves_an_input_unused():
    model = bench_model()
    bounds = [(0.0, 1.0), (-1.0, 1.0)]
    sol = solve_multi_input(model, {"trolley": 4}, amplitude_bounds=bounds)
    np.testing.assert_array_equal(sol.shaper["bridge"].amplitudes, [0.0])
    assert sol.shaper.used_inputs == ("trolley",)
    check_solution(sol, model, [1.0, 0.0], bounds)
    # ZV * ZV is a feasible 4-impulse answer, so the optimum is no longer.
    assert sol.duration <= convolve(zv(1.0), zv(2.7, 0.05)).duration + 1e-9


def test_general_solver_ignores_a_mode_no_used_input_excites():
    model = ModalModel([1.0, 2.0], [0.0, 0.0], [[1.0, 0.0], [0.0, 1.0]], ["a", "b"])
    sol = solve_multi_input(model, {"a": 2}, amplitude_bounds=(0.0, 1.0))
    np.testing.assert_allclose(sol.shaper["a"].amplitudes, [0.5, 0.5], atol=1e-9)
    np.testing.assert_allclose(sol.shaper["a"].times, [0.0, math.pi], atol=1e-7)
    assert sol.residuals["mode1/d0/cos"] == 0.0


def test_damped_multi_input_vector_diagram_measures_the_residual():
    model = ModalModel([1.3], [0.08], [[2.0, -0.7]], ["u1", "u2"])
    mi = mi_zvd(model, "u1", "u2")
    assert multi_input_vector_diagram(mi, model).magnitude < 1e-12
    for ratio in (0.8, 1.2):
        d = multi_input_vector_diagram(mi, model, omega=1.3 * ratio)
        expected = multi_input_residual_vibration(mi, model, omega=1.3 * ratio)
        assert d.magnitude == pytest.approx(expected, rel=1e-12)


def test_general_solver_raises_when_infeasible():
    model = bench_model()
    with pytest.raises(InfeasibleShaperError, match="no start"):
        solve_multi_input(model, {"trolley": 1})  # one impulse cannot cancel a mode
    with pytest.raises(InfeasibleShaperError, match="no start"):
        solve_multi_input(model, {"trolley": 2}, amplitude_bounds=(0.0, 1.0), n_starts=3)
    with pytest.raises(InfeasibleShaperError, match="cannot sum"):
        solve_multi_input(model, [2, 2], amplitude_bounds=[(0.0, 0.4), (-1.0, 1.0)])
    with pytest.raises(InfeasibleShaperError, match="no impulses"):
        solve_multi_input(model, [3, 0], rigid_body=[1.0, 0.5])
    assert issubclass(InfeasibleShaperError, ValueError)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_impulses": [3, -1]}, "n_impulses"),
        ({"n_impulses": [3]}, "n_impulses must have 2"),
        ({"n_impulses": [0, 0]}, "at least one"),
        ({"n_impulses": [3, 2], "amplitude_bounds": (1.0, 0.0)}, "lo <= hi"),
        ({"n_impulses": [3, 2], "derivatives": [1]}, "derivatives"),
        ({"n_impulses": [3, 2], "n_starts": 0}, "n_starts"),
        ({"n_impulses": [3, 0], "fixed_start": ["bridge"]}, "fixed_start"),
        ({"n_impulses": [3, 2], "modes": [5]}, "mode"),
        ({"n_impulses": [3, 2], "max_duration": -1.0}, "max_duration"),
    ],
)
def test_general_solver_rejects_bad_arguments(kwargs, match):
    with pytest.raises(ValueError, match=match):
        solve_multi_input(bench_model(), **kwargs)


# --------------------------------------------------------------------------- layering


def test_baselines_imports_no_pymunk_torch_or_matplotlib():
    # gymnasium and crane_envs are allowed: the shaper library's argument checks
    # live in crane_envs.checks (one implementation for every layer).
    code = (
        "import sys, baselines, baselines.shapers, baselines.multi_input, "
        "baselines.reference_commands, baselines.plots, baselines.bench\n"
        "bad = [m for m in ('pymunk', 'torch', 'matplotlib') if m in sys.modules]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.strip()
    assert out == ""


def test_a_zero_gain_error_names_the_modes_both_inputs_drive():
    # mode 0 is driven by input "a" alone, mode 1 by both: the error for mode 0 points to mode 1
    model = ModalModel(
        [1.0, 2.0],
        [0.0, 0.0],
        [[0.0, 1.0, 0.0], [2.0, 1.0, 0.0]],
        input_names=("a", "b", "c"),
        mode_names=("first", "second"),
    )
    with pytest.raises(ValueError, match=r"mode 0 \('first'\).*both inputs drive mode='second'"):
        mi_zv(model, "a", "b")
    assert mi_zv(model, "a", "b", mode="second").n_inputs == 3
    with pytest.raises(ValueError, match="no mode is driven by both inputs"):
        mi_zv(model, "a", "c", mode=1)
