"""Tests of baselines.evaluation."""
