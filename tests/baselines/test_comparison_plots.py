"""The comparison's figures: one style per policy, legends outside the data, floors on log axes.

Figures are checked on the Agg renderer: the pixel boxes of legends, axes and texts, the
colours of the lines drawn for each policy (their gid is ``policy:<name>``), and what a
logarithmic axis shows.
"""

from __future__ import annotations

import functools
import itertools
import math
from pathlib import Path

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import to_hex, to_rgb  # noqa: E402

from baselines import evaluation as ev  # noqa: E402
from baselines import plots  # noqa: E402
from baselines.cli import main  # noqa: E402
from baselines.policies import make_policy  # noqa: E402

SHIPPED_AGENTS = sorted(
    p.name for p in (Path(__file__).parents[2] / "agents" / "models").iterdir() if p.is_dir()
)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


# ------------------------------------------------------------------ the style registry
def _lab(colour):
    """CIE L*a*b* (D65) of an sRGB colour, written out from the standards' formulas."""
    rgb = np.array(to_rgb(colour))
    linear = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    m = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]])
    xyz = m @ linear / np.array([0.95047, 1.0, 1.08883])
    d = 6 / 29
    f = np.where(xyz > d**3, np.cbrt(xyz), xyz / (3 * d**2) + 4 / 29)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def _default_names(env_id):
    return [*ev.default_policies(env_id), *SHIPPED_AGENTS]


def test_no_two_policies_of_the_default_comparison_share_a_colour():
    names = sorted({n for e in ev.ENVS for n in _default_names(e)})
    assert {"unshaped", "zvd", "mi_zv", "lqr", "planar-ppo-residual"} <= set(names)
    colours = {n: to_hex(plots.policy_style(n).colour) for n in names}
    assert len(set(colours.values())) == len(names), colours
    for env_id in ev.ENVS:  # and on one crane they are far apart (CIE76 colour difference)
        here = _default_names(env_id)
        closest = min(
            float(np.linalg.norm(_lab(colours[a]) - _lab(colours[b])))
            for a, b in itertools.combinations(here, 2)
        )
        assert closest >= 20.0, env_id
        markers = [plots.policy_style(n).marker for n in ev.default_policies(env_id)]
        assert len(set(markers)) == len(markers), env_id


def test_styles_are_deterministic_and_carry_the_family():
    assert plots.policy_style("zvd") == plots.policy_style("zvd")
    assert plots.policy_style("some-new-agent") == plots.policy_style("some-new-agent")
    families = {
        "unshaped": "reference",
        "zv": "single-input shapers",
        "ei3hump": "single-input shapers",
        "mi_zvd": "multi-input shapers",
        "robust_slew": "multi-input shapers",
        "lqr": "feedback",
        "zvd_lqr": "feedback",
        "planar-ppo-residual": "learned",
        "some-new-agent": "learned",
    }
    for name, family in families.items():
        colour, marker, fam = plots.policy_style(name)
        assert fam == family == plots.policy_family(name), name
        assert colour.startswith("#") and marker


def test_family_panels_hold_at_most_six_lines_with_the_reference_in_each():
    names = list(ev.default_policies(ev.PLANAR_ID)) + SHIPPED_AGENTS
    panels = plots.family_panels(names)
    single = sum(plots.policy_family(n) == "single-input shapers" for n in names)
    parts = -(-single // 5)  # five shapers and the reference per panel
    assert parts >= 2
    assert [t for t, _ in panels] == [
        *(f"single-input shapers ({i} of {parts})" for i in range(1, parts + 1)),
        "feedback",
        "learned",
    ]
    for _, members in panels:
        assert members[0] == "unshaped" and len(members) <= 6
        assert len({plots.policy_family(n) for n in members[1:]}) == 1
    shown = [n for _, members in panels for n in members[1:]]
    assert sorted(shown) == sorted(set(names) - {"unshaped"})
    with pytest.raises(ValueError, match="max_lines"):
        plots.family_panels(names, max_lines=1)


# ------------------------------------------------------------------ figure checks
def _boxes_overlap(a, b):
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


def _inside(inner, outer, tol=1.0):
    return (
        inner.x0 >= outer.x0 - tol
        and inner.y0 >= outer.y0 - tol
        and inner.x1 <= outer.x1 + tol
        and inner.y1 <= outer.y1 + tol
    )


def _check_figure(fig):
    """Assert what a reader needs of a figure; return ``{policy: colour}`` of its lines."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    frame = fig.bbox
    axes = [ax for ax in fig.axes if ax.get_visible()]
    legends = [ax.get_legend() for ax in axes if ax.get_legend() is not None] + list(fig.legends)
    assert legends, "a figure of policies has a legend"
    titles = [ax.title for ax in axes if ax.title.get_text()]
    if fig._suptitle is not None:
        titles.append(fig._suptitle)
    for leg in legends:
        box = leg.get_window_extent(renderer)
        assert _inside(box, frame), "legend cut off"
        for ax in axes:  # outside every panel: it covers no data
            assert not _boxes_overlap(box, ax.get_window_extent(renderer)), "legend over a panel"
        for t in titles:
            assert not _boxes_overlap(box, t.get_window_extent(renderer)), "legend over a title"
    for t in titles + [ax.xaxis.label for ax in axes] + [ax.yaxis.label for ax in axes]:
        if t.get_text():
            assert _inside(t.get_window_extent(renderer), frame), f"clipped: {t.get_text()!r}"
    for a, b in itertools.combinations(titles, 2):
        assert not _boxes_overlap(a.get_window_extent(renderer), b.get_window_extent(renderer)), (
            a.get_text(),
            b.get_text(),
        )
    colours: dict[str, str] = {}
    drawn_labels = set()
    for ax in axes:
        log = ax.get_yscale() == "log"
        bottom, top = sorted(ax.get_ylim())
        for line in ax.get_lines():
            gid = line.get_gid() or ""
            kind, _, name = gid.partition(":")
            if kind not in ("policy", "floored", "measured"):
                continue
            y = np.asarray(line.get_ydata(), dtype=float)
            shown = y[~np.isnan(y)]
            assert shown.size, f"{name}: nothing drawn"
            if log:  # a zero or a negative would vanish from a log axis
                assert np.all(shown > 0.0) and np.all(shown >= bottom), name
                assert np.all(shown <= top), name
            colour = to_hex(line.get_color())
            assert colour == to_hex(plots.policy_style(name).colour), name
            assert colours.setdefault(name, colour) == colour
            if kind == "policy":
                drawn_labels.add(line.get_label())
    assert len(set(colours.values())) == len(colours), "a colour used by two policies"
    for leg in legends:  # every policy in a legend has a line in the figure
        for text in leg.get_texts():
            label = text.get_text().split(" (")[0]
            names = [n for n in colours if plots.policy_label(n) == label]
            if names:
                assert any(lab.startswith(label) for lab in drawn_labels), label
    return colours


@pytest.fixture(scope="module")
def comparison():
    names = ("unshaped", "zv", "zvd", "zvdd", "mzv", "ei", "um_zv", "lqr")
    table = ev.planar_policy_specs()
    specs = [table[n] for n in names]
    # a learned agent of the realistic drive only (an open-loop stand-in, named like a plugin)
    specs.append(
        ev.PolicySpec(
            "my-agent",
            functools.partial(make_policy, "ei2hump", vtol=0.005),
            {},
            ev.PLANAR_ID,
            "[open loop, learned] a stand-in",
            drives=("realistic",),
        )
    )
    scenarios = []
    for d in ("ideal", "realistic"):
        kw = ev.DRIVES[d]
        scenarios += ev.nominal_scenarios(ev.PLANAR_ID, 1, env_kwargs=kw)
        scenarios += ev.frequency_scenarios(ev.PLANAR_ID, 1, errors=(-0.2, 0.2), env_kwargs=kw)
    return ev.evaluate(specs, scenarios, progress=False), specs


def test_comparison_figures_are_readable(comparison, monkeypatch, tmp_path):
    result, specs = comparison
    seen: dict[str, dict[str, str]] = {}
    save = plots.save_figure

    def check_then_save(fig, path):
        seen[Path(path).name] = _check_figure(fig)
        return save(fig, path)

    monkeypatch.setattr(plots, "save_figure", check_then_save)
    written = plots.write_comparison_plots(
        result, specs, tmp_path, drives=["ideal", "realistic"], ei_vtol=0.005
    )
    assert [p.name for p in written] == [
        "traces_planar.png",
        "robustness_planar.png",
        "sensitivity_planar.png",
        "pareto_planar.png",
    ]
    # a policy has the same colour in every figure
    merged: dict[str, str] = {}
    for colours in seen.values():
        for name, colour in colours.items():
            assert merged.setdefault(name, colour) == colour
    assert {"unshaped", "zv", "lqr", "my-agent"} <= set(seen["traces_planar.png"])
    assert set(seen["pareto_planar.png"]) == set(result.unique("policy"))
    # one shaper alone (the tower's default) makes a narrow figure: its title still fits
    fig = plots._sensitivity_figure(ev.PLANAR_ID, result, specs, ["zv"], 0.005)
    assert set(_check_figure(fig)) == {"zv"}


def _synthetic(residual_of):
    """Return a robustness table of two policies; ``residual_of(policy, error)`` in rad."""
    rows = []
    for policy in ("unshaped", "lqr"):
        for sset, errors in (("nominal", (0.0,)), ("frequency", (-0.2, 0.2))):
            for e in errors:
                rows.append(
                    {
                        "env_id": ev.PLANAR_ID,
                        "policy": policy,
                        "drive": "ideal",
                        "scenario_set": sset,
                        "scenario": f"{sset} {e}",
                        "seed": 0,
                        "frequency_error": e,
                        "residual_swing": residual_of(policy, e),
                        "move_time": 3.0 if policy == "unshaped" else 5.0,
                        "move_completed": True,
                    }
                )
    return ev.EvaluationResult(rows)


def test_a_zero_on_a_log_axis_is_drawn_on_the_marked_floor():
    result = _synthetic(lambda p, e: 0.2 if p == "unshaped" else (0.0 if e == 0.0 else 1e-3))
    fig = plots._robustness_figure(ev.PLANAR_ID, result, ["ideal"])
    _check_figure(fig)
    (ax,) = fig.axes
    floor_lines = [ln for ln in ax.get_lines() if ln.get_gid() == "log-floor"]
    assert len(floor_lines) == 1
    floor = float(floor_lines[0].get_ydata()[0])
    assert floor == pytest.approx(10 ** math.floor(math.log10(math.degrees(1e-3))))
    (marked,) = [ln for ln in ax.get_lines() if ln.get_gid() == "floored:lqr"]
    assert marked.get_marker() == plots.policy_style("lqr").marker
    assert marked.get_markerfacecolor() in ("white", "w", (1.0, 1.0, 1.0, 1.0))
    np.testing.assert_array_equal(marked.get_xdata(), [0.0])
    np.testing.assert_array_equal(marked.get_ydata(), [floor])
    assert ax.get_ylim()[0] < floor  # the floor is inside the axes, not on its edge
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("drawn on this line" in t for t in labels)


def test_pareto_figure_marks_the_front():
    result = _synthetic(lambda p, e: 0.2 if p == "unshaped" else 1e-3)
    points = ev.pareto_points(result)
    fig = plots._pareto_figure(ev.PLANAR_ID, points, ["unshaped", "lqr"])
    _check_figure(fig)
    ax = fig.axes[0]
    (front,) = [ln for ln in ax.get_lines() if ln.get_gid() == "front"]
    assert front.get_drawstyle() == "steps-post"
    np.testing.assert_allclose(front.get_xdata(), [3.0, 5.0])  # both on the front
    fig = plots._pareto_figure(ev.PLANAR_ID, points, ["unshaped", "lqr"])
    assert "2 of 2 on the front" in fig.axes[0].get_title()


# ------------------------------------------------------------------ the command's output
def test_compare_prints_a_headline_and_ends_with_the_files(tmp_path, capsys):
    out = tmp_path / "run"
    argv = ["compare", "--env", "planar", "--policies", "unshaped,zv,zvd", "--seeds", "1"]
    argv += ["--drive", "ideal", "--no-agents", "--no-plots", "--no-progress", "--out", str(out)]
    assert main(argv) == 0
    printed = capsys.readouterr().out.strip().splitlines()
    assert not any(line.startswith("|") for line in printed)  # no markdown table
    best = [line for line in printed if line.startswith("- PlanarCrane-v0, ")]
    assert [line.split(",")[1].strip() for line in best] == ["nominal", "frequency"]
    assert all("best `" in line and "Pareto front" in line for line in best)
    assert len(printed) <= 8
    assert printed[-1].startswith(f"Full tables in {out}/: results.csv, results.json, summary.md")
    assert "pareto.csv" in printed[-1]
    summary = (out / "summary.md").read_text()
    assert "## Pareto front" in summary and (out / "pareto.csv").is_file()
