"""Gymnasium crane environments on pymunk models, with their modal models.

Importing this package registers the environment ids; it has no other side
effect.
"""

from __future__ import annotations

from gymnasium.envs.registration import register

from crane_envs.modal import ModalModel

__all__ = ["ModalModel"]

# The envs truncate themselves after ``episode_duration`` seconds of simulated
# time, so the limit holds whatever ``control_dt`` is; no TimeLimit wrapper.
register(
    id="crane_envs/PlanarCrane-v0",
    entry_point="crane_envs.envs.planar:PlanarCraneEnv",
    vector_entry_point="crane_envs.envs.planar:PlanarCraneVectorEnv",
)
register(
    id="crane_envs/TowerCrane-v0",
    entry_point="crane_envs.envs.tower:TowerCraneEnv",
    vector_entry_point="crane_envs.envs.tower:TowerCraneVectorEnv",
)
register(
    id="crane_envs/TwoMassSpringDamper-v0",
    entry_point="crane_envs.envs.two_mass:TwoMassSpringDamperEnv",
)
register(
    id="crane_envs/BeamSpringMass-v0",
    entry_point="crane_envs.envs.beam:BeamSpringMassEnv",
)
register(
    id="crane_envs/ShaperDesign-v0",
    entry_point="crane_envs.envs.shaper_design:ShaperDesignEnv",
)
