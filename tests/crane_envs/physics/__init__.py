"""Tests of crane_envs.physics."""
