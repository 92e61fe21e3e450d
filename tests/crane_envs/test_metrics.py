"""The episode metrics' definitions (crane_envs.metrics) on hand-built samples and real drives."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import crane_envs  # noqa: F401  (registers the ids)
from crane_envs.metrics import (
    MOVE_POSITION_TOLERANCE,
    MOVE_SPEED_TOLERANCE,
    RESIDUAL_WINDOW,
    move_end,
    residual_statistics,
    residual_swing,
)
from crane_envs.physics.drives import DriveBatch, DriveSpec

DT = 0.02


def samples(n: int) -> np.ndarray:
    return np.arange(n) * DT


def test_the_move_ends_at_the_first_sample_of_the_last_rest():
    rest = np.array([False, True, False, False, True, True, True])
    assert move_end(rest) == 4
    assert move_end(rest[:-1] & False) is None
    assert move_end(np.ones(3, dtype=bool)) == 0


def test_residual_swing_is_the_largest_amplitude_within_the_window_after_the_end():
    n = 1000  # 20 s
    t = samples(n)
    amp = np.full(n, 0.01)
    rest = t >= 4.0
    amp[t < 4.0] = 0.5  # during the move
    end = int(np.flatnonzero(rest)[0])
    amp[end + round(2.0 / DT)] = 0.03  # inside the window: counts
    amp[end + round((RESIDUAL_WINDOW + 1.0) / DT)] = 0.07  # after it: does not
    residual, move_time, completed = residual_swing(t, amp, rest)
    assert residual == 0.03
    assert completed and move_time == pytest.approx(t[end - 1])
    rms, p95 = residual_statistics(t, amp, rest)
    window = amp[end : end + round(RESIDUAL_WINDOW / DT) + 1]
    assert rms == pytest.approx(math.sqrt(np.mean(window**2)))
    assert p95 == pytest.approx(np.percentile(window, 95))


def test_a_move_that_never_ends_is_measured_over_the_last_window():
    n = 1000
    t = samples(n)
    amp = np.linspace(1.0, 0.0, n)  # falling: the window's largest is its first sample
    rest = np.zeros(n, dtype=bool)
    residual, move_time, completed = residual_swing(t, amp, rest)
    first = int(np.searchsorted(t, t[-1] - RESIDUAL_WINDOW - 1e-9))
    assert not completed and move_time == t[-1]
    assert residual == amp[first]
    assert t[-1] - t[first] == pytest.approx(RESIDUAL_WINDOW)


def test_a_free_undamped_swing_after_an_exact_stop_gives_the_amplitude_at_rest():
    """The window's maximum is the figure of the earlier definition (amplitude at the stop)."""
    n = 1000
    t = samples(n)
    amp = np.where(t < 3.0, 0.3, 0.0123)
    rest = t >= 3.0
    old = float(np.max(amp[np.flatnonzero(rest)[0] :]))  # from rest to the end
    assert residual_swing(t, amp, rest)[0] == old


def drive_batch(**spec) -> DriveBatch:
    return DriveBatch([DriveSpec(**spec)], [(-math.inf, math.inf)], 1)


def test_a_drive_counts_as_still_within_the_tolerances_only():
    batch = drive_batch(max_speed=0.5, max_acceleration=1.0)
    d = batch.inputs[0]
    tol = MOVE_SPEED_TOLERANCE * 0.5
    d.velocity[0], d.acceleration[0] = 0.5 * tol, 0.0
    assert batch.still(MOVE_SPEED_TOLERANCE, 1e-3)[0]
    assert not batch.still()[0]  # exact rest only
    d.velocity[0] = 2.0 * tol
    assert not batch.still(MOVE_SPEED_TOLERANCE, 1e-3)[0]
    # slow, but still braking at its limit: not stopped yet
    d.velocity[0], d.acceleration[0] = 0.5 * tol, -1.0
    assert not batch.still(MOVE_SPEED_TOLERANCE, 1e-3)[0]
    # exactly at rest after a last substep of braking: stopped
    d.velocity[0] = 0.0
    assert batch.still(MOVE_SPEED_TOLERANCE, 1e-3)[0]


def test_an_exact_stop_ends_the_move_where_the_drive_stops():
    """The raw reference on the planar crane: the move ends after the drive's last motion."""
    env = gym.make("crane_envs/PlanarCrane-v0")
    env.reset(seed=4)
    last_motion, done = 0.0, False
    while not done:
        action = env.unwrapped.raw_reference_action()
        _, _, terminated, truncated, info = env.step(action)
        drive = env.unwrapped.model._drive_list[0]
        if drive.velocity != 0.0 or env.unwrapped.position_error() > MOVE_POSITION_TOLERANCE:
            last_motion = env.unwrapped.time
        done = terminated or truncated
    metrics = info["episode_metrics"]
    assert metrics["move_completed"]
    assert metrics["move_time"] == pytest.approx(last_motion)
