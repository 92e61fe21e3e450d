"""Tests of crane_envs.envs."""
