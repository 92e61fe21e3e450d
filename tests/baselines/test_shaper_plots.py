"""Plots of shapers (matplotlib, Agg backend)."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from baselines import plots  # noqa: E402
from baselines.multi_input import mi_zv  # noqa: E402
from baselines.shapers import ei, residual_vibration, um_zv, zv, zvd  # noqa: E402
from crane_envs.modal import ModalModel  # noqa: E402


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_sensitivity_curves_on_one_axis():
    shapers = {"ZV": zv(1.0), "ZVD": zvd(1.0), "EI": ei(1.0)}
    ax = plots.plot_sensitivity_curves(shapers, 1.0, vtol=0.05, n_points=101)
    lines = [ln for ln in ax.get_lines() if ln.get_label() in shapers]
    assert [ln.get_label() for ln in lines] == ["ZV", "ZVD", "EI"]
    x, y = lines[1].get_data()
    np.testing.assert_allclose(y, 100 * residual_vibration(zvd(1.0), np.asarray(x)), atol=1e-12)
    assert any(ln.get_label() == "tolerance" for ln in ax.get_lines())


def test_vector_diagram_draws_negative_impulses_dashed():
    ax = plots.plot_vector_diagram(um_zv(1.0), 1.0)
    impulses = [ln for ln in ax.get_lines() if ln.get_gid() in ("impulse", "impulse-negative")]
    assert len(impulses) == 3
    styles = [ln.get_linestyle() for ln in impulses]
    assert styles == ["-", "--", "-"]
    negative = impulses[1]
    xs, ys = negative.get_data()
    # A negative impulse points toward the origin: the segment ends at (0, 0).
    assert (xs[-1], ys[-1]) == (0.0, 0.0)
    assert math.hypot(xs[0], ys[0]) == pytest.approx(1.0)
    resultant = next(ln for ln in ax.get_lines() if ln.get_gid() == "resultant")
    rx, ry = resultant.get_data()
    assert math.hypot(rx[-1], ry[-1]) < 1e-12


def test_multi_input_vector_diagram_labels():
    model = ModalModel([2.0], [0.0], [[4.0, -8.0]], ["x1", "theta"])
    _, ax = plt.subplots()
    out = plots.plot_multi_input_vector_diagram(mi_zv(model, "x1", "theta"), model, ax=ax)
    assert out is ax
    texts = [t.get_text() for t in ax.texts if t.get_text()]  # arrows are empty annotations
    assert texts == ["${}_{1}A_{1}$", "${}_{2}A_{1}$", "${}_{2}A_{2}$"]
    styles = [
        ln.get_linestyle() for ln in ax.get_lines() if ln.get_gid() and "impulse" in ln.get_gid()
    ]
    assert styles == ["-", "--", "-"]


def test_missing_matplotlib_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    with pytest.raises(ImportError, match=r"crane-shaping\[plot\]"):
        plots.plot_vector_diagram(zv(1.0), 1.0)


def test_comparison_plots_label_the_shapers_from_the_table(monkeypatch, tmp_path):
    from baselines import evaluation as ev
    from baselines.shapers import SHAPER_TABLE

    specs = [ev.planar_policy_specs()[n] for n in ("unshaped", "zv", "ei2hump")]
    ideal = {"ideal_drive": True}
    scenarios = ev.nominal_scenarios(ev.PLANAR_ID, 1, env_kwargs=ideal)
    scenarios += ev.frequency_scenarios(ev.PLANAR_ID, 1, errors=(-0.2, 0.2), env_kwargs=ideal)
    result = ev.evaluate(specs, scenarios, progress=False)
    legends = {}
    save = plots.save_figure

    def record(fig, path):
        boxes = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        legends[path.name] = [{t.get_text() for t in b.get_texts()} for b in boxes + fig.legends]
        return save(fig, path)

    monkeypatch.setattr(plots, "save_figure", record)
    written = plots.write_comparison_plots(result, specs, tmp_path, drives=["ideal"], ei_vtol=0.005)
    assert [p.name for p in written] == [
        "traces_planar.png",
        "robustness_planar.png",
        "sensitivity_planar.png",
        "pareto_planar.png",
    ]
    labels = {"unshaped", SHAPER_TABLE["zv"].label, SHAPER_TABLE["ei2hump"].label}
    assert plots.policy_label("ei2hump") == "EI2HUMP" and plots.policy_label("agent") == "agent"
    # one panel of single-input shapers with the reference: one legend, beside it the
    # note on the log axis' floor (the traces reach it)
    (traces,) = legends["traces_planar.png"]
    assert traces - labels == {"under 0.001°: drawn on this line"}
    assert legends["robustness_planar.png"] == [labels]
    (sensitivity,) = legends["sensitivity_planar.png"]
    assert {"ZV", "EI2HUMP", "EI tolerance 0.5 %", "plants tested: -20, +20 %"} <= sensitivity
    assert "simulated, ideal drive (shaper's marker)" in sensitivity
    (pareto,) = legends["pareto_planar.png"]
    assert labels <= pareto and "open: dominated" in pareto
    for path in written:
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
