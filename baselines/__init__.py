"""Analytical input shapers, multi-input shapers and shaped-command baselines.

Import the submodules: :mod:`baselines.shapers`, :mod:`baselines.multi_input`,
:mod:`baselines.reference_commands` (the operator's reference commands and their
shaping), :mod:`baselines.policies`, :mod:`baselines.evaluation` (the evaluation
harness), :mod:`baselines.reproduction` (the paper), :mod:`baselines.plots` (needs
matplotlib).
"""
