"""The test suite: one folder per package (tests/crane_envs, tests/baselines, tests/agents)."""
