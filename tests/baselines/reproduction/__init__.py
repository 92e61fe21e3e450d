"""Tests of baselines.reproduction."""
