"""What the envs of the paper's two spring models share: the base env and its renderer.

:class:`SpringEnv` is the base of ``TwoMassSpringDamper-v0``
(:mod:`crane_envs.envs.two_mass`) and ``BeamSpringMass-v0``
(:mod:`crane_envs.envs.beam`), on :class:`crane_envs.envs.base.CraneEnv`
(template step, raw reference, metrics) with the pymunk models of
:mod:`crane_envs.physics.two_mass` and :mod:`crane_envs.physics.beam`. Their
swing is a length: the amplitude of the vibration in metres. The renderer is
numpy only (boxes on a line, springs between them, a target mark).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, ClassVar, Protocol

import gymnasium as gym
import numpy as np

from crane_envs.checks import reset_option
from crane_envs.envs.base import CraneEnv, DrivenEnvArgs
from crane_envs.physics.spring import SpringConfig

__all__ = ["SPRING_LIMIT", "SpringEnv"]

SPRING_LIMIT = 0.9
"""Fraction of the rest length the spring may be compressed or stretched by."""


class _SpringModel(Protocol):
    """What :class:`SpringEnv` uses of a spring model."""

    @property
    def deflection(self) -> tuple[float, float]:
        """Spring deflection (m) and its rate (m/s)."""

    def vibration_amplitude(self) -> float:
        """Return the swing the env reports, m."""

    def set_commands(self, commands: Sequence[float]) -> None:
        """Hold the commands over the next substeps."""

    def step(self, n_substeps: int) -> None:
        """Advance ``n_substeps`` physics substeps."""


def _draw(scene: Mapping[str, Any], width: int = 600, height: int = 200) -> np.ndarray:
    """Draw a 1-D scene (numpy only): boxes on a line, springs between, a target mark."""
    img = np.full((height, width, 3), 255, dtype=np.uint8)
    lo, hi = scene["limits"]
    y0 = height // 2

    def px(x: float) -> int:
        return round((x - lo) / (hi - lo) * (width - 1))

    img[y0 + 21 : y0 + 23, :] = (120, 120, 120)  # the line
    tx = px(scene["target"])
    img[y0 + 24 : y0 + 40, max(tx - 1, 0) : tx + 2] = (200, 40, 40)
    for a, b in scene["springs"]:
        xa, xb = sorted((px(a), px(b)))
        img[y0 - 1 : y0 + 2, max(xa, 0) : max(min(xb, width), 0)] = (30, 30, 30)
    for x, half in scene["boxes"]:
        c = px(x)
        w = max(3, int(half / (hi - lo) * width))
        img[y0 - 20 : y0 + 21, max(c - w, 0) : max(min(c + w, width), 0)] = (40, 90, 200)
    for x in scene.get("beams", ()):
        c = px(x)
        img[y0 - 40 : y0 + 21, max(c - 2, 0) : max(min(c + 3, width), 0)] = (60, 160, 60)
    return img


class SpringEnv(CraneEnv):
    """Base of the spring-model envs: swing in metres, spring-limit ending, a numpy renderer.

    A subclass builds ``self.config`` (a spring configuration) and calls
    :meth:`_set_inputs` in its ``__init__``, builds its model in ``_build``
    (``self.model``, ``None`` before the first reset) and says what differs:
    ``_state_values``, ``_limit_reason`` (the ending other than the spring
    limit), ``_position_error``, ``modal_model`` and ``_scene``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 50}  # noqa: RUF012
    SWING_REWARD_SCALE = 1000.0  # the swing reward squares millimetres
    DEFAULTS: ClassVar[DrivenEnvArgs] = {
        "physics_dt": 0.001,
        "control_dt": 0.01,
        "episode_duration": 10.0,
        "settle_tolerance": 0.001,
        "reward_weights": None,
        "render_mode": None,
    }
    """The shared arguments of both spring envs (:class:`~crane_envs.envs.base.EnvArgs`)."""

    RESET_OPTIONS = frozenset(("distance", "deflection"))

    config: SpringConfig
    model: _SpringModel | None
    move_distance: tuple[float, float]

    # ----------------------------------------------------------- subclass parts
    def _limit_reason(self) -> str | None:  # pragma: no cover - abstract
        raise NotImplementedError

    # ----------------------------------------------------------------- reset
    def _move_distance(
        self, options: Mapping[str, Any], limits: tuple[float, float], margin: float, name: str
    ) -> float:
        """Return the signed move distance (m): ``options["distance"]`` or one drawn.

        A given distance must keep ``margin`` (m) plus half of it within
        ``limits`` (the argument ``name``) on either side of the origin; a
        drawn one comes from ``move_distance`` with a random sign.
        """
        if "distance" in options:
            d = reset_option("distance", options["distance"], "m")
            lo, hi = limits
            reach = 0.5 * abs(d) + margin
            if not (lo < -reach and reach < hi):
                raise ValueError(f"options['distance'] must fit within {name}, got {d!r}")
            return d
        rng = self.np_random
        return float(rng.uniform(*self.move_distance)) * (1.0 if rng.random() < 0.5 else -1.0)

    # --------------------------------------------------------------- physics
    def _swing(self) -> float:
        assert self.model is not None
        return self.model.vibration_amplitude()

    def _termination_reason(self) -> str | None:
        assert self.model is not None
        if abs(self.model.deflection[0]) >= SPRING_LIMIT * self.config.rest_length:
            return "spring_limit"
        return self._limit_reason()

    def _step_info(self, info: dict[str, Any]) -> None:
        assert self.model is not None
        info["deflection"] = self.model.deflection[0]

    # ------------------------------------------------------------- rendering
    def _record_trace(self) -> None:
        """Keep nothing: the spring scenes draw no trace."""

    def render(self) -> np.ndarray | None:
        """Return an (H, W, 3) uint8 image of the scene (``rgb_array``; numpy, no pygame)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode= to make()")
            return None
        return _draw(self._scene())

    def close(self) -> None:
        """Nothing to close (the renderer holds no window)."""
