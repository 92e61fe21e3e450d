"""Tests of crane_envs."""
