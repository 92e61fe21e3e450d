"""The compiled still-drive test of a drive batch against the rule written out in Python."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from crane_envs.physics.drives import DriveBatch, DriveSpec


def _still_reference(batch, specs, speed_tol, acc_tol):
    out = []
    for i in range(batch.n):
        ok = True
        for j, spec in enumerate(specs):
            d = batch.inputs[j]
            v, a, jump = float(d.velocity[i]), float(d.acceleration[i]), float(d.pending_jump[i])
            if jump != 0.0:
                ok = False
            elif v == 0.0:
                continue
            elif speed_tol == 0.0 or abs(v) > speed_tol * spec.max_speed:
                ok = False
            elif not spec.ideal and abs(a) > acc_tol * spec.max_acceleration:
                ok = False
        out.append(ok)
    return np.array(out)


@pytest.mark.parametrize(("speed_tol", "acc_tol"), [(0.0, 0.0), (1e-4, 1e-3), (0.1, 0.5)])
def test_still_follows_the_rule_for_every_crane(speed_tol, acc_tol):
    specs = [
        DriveSpec(max_speed=0.5, max_acceleration=1.0),
        DriveSpec(max_speed=0.2, max_acceleration=0.3, ideal=True),
        DriveSpec(max_speed=1.0, max_acceleration=2.0),
    ]
    n = 400
    batch = DriveBatch(specs, [(-10.0, 10.0)] * 3, n)
    rng = np.random.default_rng(1)
    choices = [0.0, 1e-6, 4e-5, 1e-3, 0.05, -2e-5, -0.3]
    for d in batch.inputs:
        d.velocity[:] = rng.choice(choices, n)
        d.acceleration[:] = rng.choice(choices, n)
        d.pending_jump[:] = np.where(rng.random(n) < 0.05, 0.01, 0.0)
    expected = _still_reference(batch, specs, speed_tol, acc_tol)
    got = batch.still(speed_tol, acc_tol)
    assert got.dtype == bool and got.shape == (n,)
    np.testing.assert_array_equal(got, expected)
    assert 0 < expected.sum() < n  # both outcomes are exercised


def test_the_edges_of_the_tolerances():
    spec = DriveSpec(max_speed=0.5, max_acceleration=1.0)
    batch = DriveBatch([spec], [(-1.0, 1.0)], 4)
    d = batch.inputs[0]
    d.velocity[:] = [5e-5, 5e-5 * (1 + 1e-9), 5e-5, 0.0]
    d.acceleration[:] = [1e-3, 0.0, 1e-3 * (1 + 1e-9), 0.5]
    np.testing.assert_array_equal(batch.still(1e-4, 1e-3), [True, False, False, True])
    for tol in itertools.product([0.0], [0.0, 1e-3]):
        np.testing.assert_array_equal(batch.still(*tol), [False, False, False, True])
