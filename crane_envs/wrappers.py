"""Domain randomization: a crane env whose plant is drawn anew at every reset.

Robust learned shapers are trained on the band of plants the robustness sweep
tests (natural-frequency error by cable length, payload mass, damping). The
wrapper rebuilds its inner env with the drawn parameters at every reset (the
envs rebuild their physics world at reset anyway), so every parameter keeps
its exact meaning and the modal model of the current plant stays available.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from crane_envs.checks import interval

__all__ = ["RANDOMIZABLE", "DomainRandomization"]

RANDOMIZABLE = (
    "frequency_error",
    "cable_length",
    "payload_mass",
    "damping_ratio",
    "wind_speed",
    "wind_direction",
)
"""Parameters the wrapper can draw (``frequency_error`` sets the cable length)."""


class DomainRandomization(gym.Env):
    r"""An env of ``env_id`` whose plant parameters are drawn uniformly at each reset.

    Parameters
    ----------
    env_id : str
        A registered crane env id.
    ranges : mapping of str to (float, float)
        Uniform ranges of the parameters to draw, among :data:`RANDOMIZABLE`:
        ``frequency_error`` (fraction, e.g. ``(-0.2, 0.2)``: the cable length is
        set to :math:`l_0 / (1 + e)^2`, so :math:`\sqrt{g/l}` is
        :math:`(1 + e)` times the nominal), ``cable_length`` (m),
        ``payload_mass`` (kg), ``damping_ratio``, ``wind_speed`` (the mean
        wind, m/s) and ``wind_direction`` (rad; the env's ``turbulence``, if
        any, is drawn per episode about that mean as always).
        ``frequency_error`` and ``cable_length`` exclude each other.
    **env_kwargs
        The nominal configuration (``cable_length`` here is :math:`l_0`).

    Notes
    -----
    ``info["plant"]`` holds the drawn parameters after each reset. The
    observation and action spaces are those of the inner env and do not
    depend on the plant. Randomness comes only from this env's
    ``np_random`` (seeded by ``reset(seed=...)``).
    """

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 50}  # noqa: RUF012

    def __init__(
        self, env_id: str, ranges: Mapping[str, tuple[float, float]], **env_kwargs: Any
    ) -> None:
        super().__init__()
        if not isinstance(env_id, str):
            raise TypeError(f"env_id must be a registered env id (str), got {env_id!r}")
        if env_id not in gym.registry:
            raise ValueError(f"env_id {env_id!r} is not registered (import crane_envs first?)")
        if not isinstance(ranges, Mapping):
            raise TypeError(f"ranges must be a mapping of parameter to (low, high), got {ranges!r}")
        unknown = sorted(set(ranges) - set(RANDOMIZABLE), key=repr)
        if unknown:
            raise ValueError(f"ranges has unknown parameters {unknown}; known: {RANDOMIZABLE}")
        if "frequency_error" in ranges and "cable_length" in ranges:
            raise ValueError("ranges may hold frequency_error or cable_length, not both")
        checked: dict[str, tuple[float, float]] = {}
        for name, bounds in ranges.items():
            lo, hi = interval(f"ranges[{name!r}]", bounds)
            if name == "frequency_error" and lo <= -1.0:
                raise ValueError("ranges['frequency_error'] must stay above -1")
            checked[name] = (lo, hi)
        self.env_id = env_id
        self.ranges = checked
        self.env_kwargs = dict(env_kwargs)
        inner: Any = gym.make(env_id, **self.env_kwargs).unwrapped
        length = getattr(getattr(inner, "config", None), "cable_length", None)
        if length is None:
            raise ValueError(
                f"env_id {env_id!r} is not a crane env (it has no cable_length to randomize)"
            )
        self.env = inner
        self.nominal_cable_length = float(length)
        self._check_ranges()
        self.action_space = self.env.action_space
        self.observation_space = self.env.observation_space
        self.render_mode = self.env.render_mode
        # the inner env's rate (1 / control_dt), not the class default
        self.metadata = {**type(self).metadata, **getattr(self.env, "metadata", {})}
        self.render_label: str | None = None
        self.plant: dict[str, float] = {}

    def _check_ranges(self) -> None:
        """Build the plant at both ends of every range: an invalid end is an error now.

        Every randomized parameter's valid set is an interval (length and mass
        > 0, damping in [0, 1), a hoist's cable-length limits), so a range
        whose ends give valid plants gives valid plants throughout.
        """
        for name, bounds in self.ranges.items():
            for value in bounds:
                if name == "frequency_error":
                    plant = {"cable_length": self.nominal_cable_length / (1.0 + value) ** 2}
                else:
                    plant = {name: value}
                try:
                    gym.make(self.env_id, **{**self.env_kwargs, **plant}).unwrapped.close()
                except (TypeError, ValueError) as exc:
                    raise ValueError(
                        f"ranges[{name!r}] = {bounds} allows an invalid plant: {exc}"
                    ) from exc

    def _draw(self) -> dict[str, float]:
        plant: dict[str, float] = {}
        for name in RANDOMIZABLE:  # fixed order: the draws do not depend on dict order
            if name not in self.ranges:
                continue
            lo, hi = self.ranges[name]
            value = float(self.np_random.uniform(lo, hi))
            if name == "frequency_error":
                plant["frequency_error"] = value
                plant["cable_length"] = self.nominal_cable_length / (1.0 + value) ** 2
            else:
                plant[name] = value
        return plant

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Draw a plant, rebuild the inner env with it, and reset it."""
        super().reset(seed=seed)
        self.plant = self._draw()
        kwargs = {**self.env_kwargs, **{k: v for k, v in self.plant.items() if k in RANDOMIZABLE}}
        kwargs.pop("frequency_error", None)
        self.env.close()
        self.env = gym.make(self.env_id, **kwargs).unwrapped
        if self.render_label is not None:  # the policy name drawn on the frames
            self.env.render_label = self.render_label
        inner_seed = int(self.np_random.integers(2**31 - 1))
        obs, info = self.env.reset(seed=inner_seed, options=options)
        info["plant"] = dict(self.plant)
        return obs, info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Step the inner env."""
        obs, reward, terminated, truncated, info = self.env.step(action)
        return obs, float(reward), terminated, truncated, info

    def render(self) -> Any:
        """Render the inner env."""
        return self.env.render()

    def close(self) -> None:
        """Close the inner env."""
        self.env.close()

    def modal_model(self) -> Any:
        """Modal model of the current plant (the drawn one)."""
        return self.env.modal_model()

    def __getattr__(self, name: str) -> Any:
        """Forward attribute reads (observation_names, input_names, ...) to the inner env."""
        if name.startswith("_") or name == "env":
            raise AttributeError(name)
        return getattr(self.env, name)
