"""Tests of crane_envs.bench."""
