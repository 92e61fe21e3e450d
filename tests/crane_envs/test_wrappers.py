"""crane_envs.wrappers.DomainRandomization: rendering follows the inner env."""

from __future__ import annotations

import numpy as np
import pytest


def test_domain_randomization_renders_at_the_inner_envs_rate_with_its_label():
    pytest.importorskip("pygame")
    import os

    os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
    from crane_envs.wrappers import DomainRandomization

    env = DomainRandomization(
        "crane_envs/PlanarCrane-v0",
        {"frequency_error": (-0.2, 0.2)},
        control_dt=0.04,
        render_mode="rgb_array",
    )
    assert env.metadata["render_fps"] == 25  # 1 / control_dt, not the class default of 50
    env.render_label = "ZVD"
    env.reset(seed=0)
    assert env.env.render_label == "ZVD"  # kept across the rebuilt inner env
    labelled = env.render()
    env.render_label = None
    env.env.render_label = None
    assert not np.array_equal(labelled, env.render())
    env.close()
