"""The pymunk tower crane against the exact 3-D pendulum and closed forms."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

from crane_envs.physics import reference as ref
from crane_envs.physics.drives import DriveSpec
from crane_envs.physics.tower import TowerCraneConfig, TowerCraneModel
from crane_envs.physics.validate import COMBINED_MOVE, Pulse, compare_tower, initial_swing

G = 9.81


def report(name, res, bound=0.03):
    print(
        f"{name}: peak radial {math.degrees(res.peak_radial):.3f} deg, tangential "
        f"{math.degrees(res.peak_tangential):.3f} deg, "
        f"largest error {100 * res.error:.3f} % of peak"
    )
    assert res.error < bound


def test_base_travel_perpendicular_to_the_jib_excites_tangential_swing_only():
    # jib along +x (slew 0), base along +y: perpendicular
    res = compare_tower({"base_y": Pulse(0.5, 0.0, 2.0)})
    report("base move perpendicular to the jib", res)
    assert res.peak_tangential > math.radians(5)
    assert res.peak_radial < 0.01 * res.peak_tangential
    sim_radial = np.max(np.abs(res.simulated[0]))
    assert sim_radial < 0.01 * np.max(np.abs(res.simulated[1]))


def test_slewing_alone_excites_both_directions_through_centripetal_effects():
    res = compare_tower({"slew": Pulse(0.5, 0.0, 2.5)})
    report("slew move", res)
    # radial swing comes only from the centripetal acceleration r psi_dot^2
    assert res.peak_radial > 0.1 * res.peak_tangential
    assert np.max(np.abs(res.simulated[0])) > 0.1 * np.max(np.abs(res.simulated[1]))
    assert res.error_radial < 0.03 * res.peak


@pytest.mark.parametrize("damping", [0.0, 0.05])
def test_combined_move_with_trolley_and_hoist_matches_reference(damping):
    cfg = TowerCraneConfig(damping_ratio=damping)
    res = compare_tower(COMBINED_MOVE, config=cfg)
    report(f"combined move, zeta = {damping}", res)


@pytest.mark.parametrize("amplitude_deg", [20.0, 30.0])
def test_large_swings_stay_close_to_reference(amplitude_deg):
    res = compare_tower(COMBINED_MOVE, swing=initial_swing(math.radians(amplitude_deg)))
    report(f"combined move from a {amplitude_deg:g} deg swing", res)


def test_error_is_second_order_in_the_physics_step():
    errors = [
        compare_tower(COMBINED_MOVE, config=TowerCraneConfig(physics_dt=dt)).error
        for dt in (0.02, 0.01)
    ]
    print(f"error at 20 and 10 ms: {100 * errors[0]:.3f} %, {100 * errors[1]:.3f} %")
    assert 0.15 < errors[1] / errors[0] < 0.35


def test_free_swing_frequency_is_sqrt_g_over_l_in_both_directions():
    for swing in ((0.01, 0.0, 0.0, 0.0), (0.0, 0.01, 0.0, 0.0)):
        model = TowerCraneModel(TowerCraneConfig(), swing=swing)
        xs = []
        for _ in range(1500):
            model.step(1)
            dx, dy, *_ = model.relative_state()
            xs.append(dx if swing[0] else dy)
        x = np.array(xs)
        t = np.arange(1, len(x) + 1) * 0.02
        i = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
        tc = t[i] - x[i] * 0.02 / (x[i + 1] - x[i])
        omega = 2 * math.pi / np.mean(np.diff(tc))
        assert omega == pytest.approx(math.sqrt(G / 1.245), rel=5e-4)


def test_conical_pendulum_keeps_its_radius_and_rate():
    """A circular orbit at half-angle alpha turns at sqrt(g / (l cos alpha))."""
    ln, alpha = 1.245, math.radians(25)
    rho = ln * math.sin(alpha)
    w = math.sqrt(G / (ln * math.cos(alpha)))
    model = TowerCraneModel(TowerCraneConfig(), swing=(rho, 0.0, 0.0, rho * w))
    for _ in range(500):  # 10 s
        model.step(1)
    dx, dy, *_ = model.relative_state()
    assert math.hypot(dx, dy) == pytest.approx(rho, rel=1e-3)
    # after 10 s (4.6 turns) the orbit's phase matches the exact rate to 3 % of
    # its radius (the acceptance bound on swing error)
    assert math.atan2(dy, dx) == pytest.approx(math.remainder(w * 10.0, 2 * math.pi), abs=0.03)


def test_energy_of_a_free_spherical_swing_is_conserved():
    model = TowerCraneModel(TowerCraneConfig(), swing=(0.3, 0.1, 0.2, -0.4))
    e0 = model.swing_energy()
    worst = 0.0
    for _ in range(3000):  # 60 s
        model.step(1)
        worst = max(worst, abs(model.swing_energy() - e0) / e0)
    print(f"largest energy error of a free spherical swing over 60 s: {100 * worst:.4f} %")
    assert worst < 1e-3


def test_modal_model_frequencies_and_slew_to_base_gain_ratio():
    cfg = TowerCraneConfig(slew_angle=0.3, trolley_radius=0.8)
    mm = TowerCraneModel(cfg).modal_model()
    np.testing.assert_allclose(mm.frequencies, math.sqrt(G / 1.245), rtol=1e-12)
    tangential = mm.mode_names.index("tangential")
    e_t = np.array([-math.sin(0.3), math.cos(0.3)])
    # base acceleration along e_t (perpendicular to the jib), per m/s^2
    base_gain = mm.input_gains[tangential, :2] @ e_t
    slew_gain = mm.input_gains[tangential, mm.input_index("slew")]
    assert slew_gain / base_gain == pytest.approx(0.8, rel=1e-9)
    assert mm.input_gains[mm.mode_names.index("radial"), mm.input_index("slew")] == 0.0


def test_modal_gains_predict_the_simulated_velocity_step_response():
    """An ideal velocity step dv gives angle(t) = b dv sin(w t) / w in each jib-frame direction."""
    ideal = DriveSpec(0.5, 1.0, ideal=True)
    cfg = TowerCraneConfig(
        slew_angle=0.4, base=ideal, slew=ideal, trolley=DriveSpec(0.3, 0.6, ideal=True)
    )
    dv = 0.02
    for j, name in enumerate(("base_x", "base_y", "slew", "trolley")):
        model = TowerCraneModel(cfg)
        mm = model.modal_model()
        cmd = [0.0] * 5
        cmd[j] = dv
        model.set_commands(cmd)
        t, angles = [], []
        for k in range(250):
            model.step(1)
            t.append((k + 1) * 0.02)
            angles.append(model.jib_frame_swing()[:2])
        t_arr, a = np.array(t), np.array(angles)
        w = mm.frequencies[0]
        for mode in range(2):
            predicted = mm.input_gains[mode, j] * dv * np.sin(w * t_arr) / w
            scale = max(np.max(np.abs(predicted)), 1e-12)
            if name in ("slew", "trolley") and mm.input_gains[mode, j] == 0.0:
                # second-order (centripetal) effects only
                assert np.max(np.abs(a[:4, mode])) < 1e-3 * np.max(np.abs(a))
                continue
            assert np.max(np.abs(a[:, mode] - predicted)) < 0.02 * scale, (name, mode)


def test_reference_agrees_on_a_conical_slew_steady_state():
    """Independent check of the reference setup: constant slew, damped, hangs outward."""
    cfg = TowerCraneConfig(damping_ratio=0.3, slew=DriveSpec(0.5, 1.0))
    res = compare_tower({"slew": Pulse(0.5, 0.0, 60.0)}, duration=30.0, config=cfg)
    assert res.error < 0.01
    alpha = res.exact[0, -1]
    r, ln, w = 0.8, 1.245, 0.5
    assert math.tan(alpha) == pytest.approx((r + ln * math.sin(alpha)) * w * w / G, rel=0.02)


def test_swing_past_the_limit_stops_integrating_without_nan():
    model = TowerCraneModel(TowerCraneConfig(), swing=(1.2, 0.0, 4.0, 0.0))
    for _ in range(200):
        model.step(1)
        angles = model.jib_frame_swing()
        assert all(math.isfinite(v) for v in angles)
    assert model.out_of_reach


def test_pickled_tower_continues_exactly():
    model = TowerCraneModel(TowerCraneConfig(damping_ratio=0.02), swing=(0.1, 0.0, 0.0, 0.0))
    model.set_commands([0.3, 0.1, 0.2, 0.0, 0.0])
    model.step(7)
    clone = pickle.loads(pickle.dumps(model))
    for m in (model, clone):
        m.set_commands([-0.2, 0.0, 0.4, 0.1, -0.1])
        m.step(30)
    assert clone.jib_frame_swing() == model.jib_frame_swing()


def test_reference_conical_orbit_sanity():
    """The reference itself: a conical orbit turns at sqrt(g / (l cos alpha))."""
    ln, alpha = 1.245, math.radians(25)
    rho = ln * math.sin(alpha)
    w = math.sqrt(G / (ln * math.cos(alpha)))
    sol = ref.simulate_spherical_pendulum((0.0, 10.0), (rho, 0.0, 0.0, rho * w), cable_length=ln)
    assert math.atan2(sol.y[-1], sol.x[-1]) == pytest.approx(
        math.remainder(w * 10.0, 2 * math.pi), abs=1e-6
    )
