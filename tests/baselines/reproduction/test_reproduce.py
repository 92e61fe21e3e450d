"""The paper reproduction: every required claim holds on the envs.

The reproduction runs once (module fixture) into a temporary folder; the
claims are checked both through its claims table and directly on the
recorded episodes, with the shaper library as the independent reference for
the commands.
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import math
import re
from pathlib import Path

import numpy as np
import pytest

from baselines import reproduction as R
from baselines.reference_commands import shape_samples
from baselines.shapers import Shaper, residual_vibration, zv, zvd

REQUIRED = {
    "fig7.sum",
    "fig7.mi_zv",
    "fig9.unscaled",
    "fig9.scaled",
    "eq9.dc_gain",
    "fig12.ideal.tangential_only",
    "fig12.ideal.tangential_removed",
    "fig12.ideal.radial_small",
    "fig12.ideal.total",
    "fig14.mi_zvd",
    "fig15.robust",
}
FIGURES = {
    "fig01_shaping_process.png",
    "fig02_03_vector_diagrams.png",
    "fig04_mi_zv_vector_diagram.png",
    "fig05_um_mi_zv_vector_diagram.png",
    "fig07_two_mass_mi_zv.png",
    "fig09_beam_scaling.png",
    "fig11_tower_commands.png",
    "fig12_tower_responses.png",
    "fig13_mi_zvd_commands.png",
    "fig14_mi_zvd_design.png",
    "fig15_mi_zvd_error.png",
}


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    pytest.importorskip("matplotlib")
    out = tmp_path_factory.mktemp("reproduction")
    res = R.reproduce(out)
    print(f"reproduction: {res.timings['total']:.1f} s ({res.timings})")
    return res, out


def residual(res, key):
    return float(res.traces[key].metrics["residual_swing"])


def test_every_required_claim_holds_and_the_table_says_so(result):
    res, out = result
    keys = {c.key for c in res.claims if c.required}
    assert keys == REQUIRED
    table = (out / "claims.md").read_text(encoding="utf-8")
    rows = [ln for ln in table.splitlines() if ln.startswith("| ") and not ln.startswith("| #")]
    assert len(rows) == len(res.claims)
    for claim, row in zip(res.claims, rows, strict=True):
        assert claim.holds == (claim.verdict == "holds")
        assert row.rstrip().endswith(f"| {claim.verdict} |") or (
            not claim.holds and row.rstrip().endswith(f"| **{claim.verdict}** |")
        )
        assert f"| {'required' if claim.required else 'tested'} |" in row
        if claim.required:
            assert claim.holds, (claim.key, claim.measured)
            assert row.rstrip().endswith("| holds |"), row
    assert res.required_hold
    assert R.claims_table(res.claims) in table


def test_the_seeds_frequency_claim_is_reported_as_not_holding(result):
    res, _ = result
    c = res.claim("tower.frequency")
    assert not c.holds
    assert c.value == pytest.approx(math.sqrt(9.81 / 1.245) / (2 * math.pi), rel=1e-3)
    assert "0.447" in c.measured


def test_every_figure_is_written(result):
    res, out = result
    names = {p.name for p in res.files}
    assert names == FIGURES | {"claims.md"}
    for name in FIGURES:
        data = (out / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_fig7_mi_zv_removes_the_vibration_and_u1_plus_u2_is_zv(result):
    res, _ = result
    unshaped, mizv = res.traces["two_mass.fig7.unshaped"], res.traces["two_mass.fig7.mi_zv"]
    ratio = residual(res, "two_mass.fig7.mi_zv") / residual(res, "two_mass.fig7.unshaped")
    assert ratio < 0.01
    assert residual(res, "two_mass.fig7.unshaped") > 0.05  # m: significant
    # u1 follows the bang-coast-bang raw reference, unchanged
    np.testing.assert_array_equal(mizv.commands["u1"], unshaped.commands["u1"])
    np.testing.assert_allclose(mizv.commands["u1"], mizv.references[:, 0], atol=1e-6)
    # u1 + u2 is the ZV-shaped command, computed here from the shaper library
    w = 2 * math.pi  # the default two-mass mode: 1 Hz, undamped
    expected = shape_samples(mizv.references[:, 0], mizv.dt, zv(w), extend="zero")
    total = mizv.commands["u1"] + mizv.commands["u2"]
    np.testing.assert_allclose(total, expected[: total.size], rtol=0, atol=2e-6)


def test_fig9_unscaled_excites_more_and_scaled_removes_the_vibration(result):
    res, _ = result
    base = residual(res, "beam.fig9.unshaped")
    assert residual(res, "beam.fig9.unscaled") / base > 1.0
    assert residual(res, "beam.fig9.unscaled") / base == pytest.approx(3.0, rel=0.01)  # 1 + L
    assert residual(res, "beam.fig9.scaled") / base < 0.01
    tr = res.traces["beam.fig9.scaled"]
    # DC gain one: the beam end (the mass's rest position) moves the full x1 move
    assert tr.signals["end"][-1] - tr.signals["end"][0] == pytest.approx(R.BEAM_DISTANCE, abs=1e-9)
    assert abs(tr.signals["theta"][-1]) < 1e-12
    # the scaled theta command is 0.5/L, -0.5/L times the x1 reference (eq. 9)
    ref = tr.references[:, 0]
    expected = shape_samples(ref, tr.dt, Shaper([0.25, -0.25], [0.0, 0.5]), extend="zero")
    np.testing.assert_allclose(tr.commands["theta"], expected[: ref.size], atol=1e-7)


def test_fig12_tower_mi_zv_cancels_the_tangential_swing(result):
    res, _ = result
    for drive in ("ideal", "realistic"):
        u = res.traces[f"tower.{drive}.unshaped"].metrics
        m = res.traces[f"tower.{drive}.mi_zv"].metrics
        assert u["peak_swing_radial"] < 1e-3 * u["residual_swing_tangential"]
        assert u["residual_swing_tangential"] > math.radians(2)
        removed = 1 - m["residual_swing_tangential"] / u["residual_swing_tangential"]
        print(
            f"{drive}: tangential {100 * removed:.2f} % removed, radial residual "
            f"{math.degrees(m['residual_swing_radial']):.4f} deg, total "
            f"{100 * (1 - m['residual_swing'] / u['residual_swing']):.2f} % less"
        )
        assert removed >= 0.95
        assert 0 < m["residual_swing_radial"] < 0.1 * u["residual_swing_tangential"]
        assert m["residual_swing"] <= 0.1 * u["residual_swing"]


def test_figs_14_15_mi_zvd_at_the_design_frequency_and_at_minus_20_percent(result):
    res, _ = result
    assert (
        residual(res, "two_mass.design.mi_zvd") / residual(res, "two_mass.design.unshaped") < 0.01
    )
    ratio = residual(res, "two_mass.error.mi_zvd") / residual(res, "two_mass.error.zv")
    w = 2 * math.pi
    theory = residual_vibration(zvd(w), 0.8 * w) / residual_vibration(zv(w), 0.8 * w)
    assert theory == pytest.approx(0.309, abs=1e-3)
    assert ratio <= 0.4
    assert ratio == pytest.approx(theory, rel=0.02)
    # u1 + u2 is the ZVD-shaped command (Fig. 13)
    td = res.traces["two_mass.design.mi_zvd"]
    expected = shape_samples(td.references[:, 0], td.dt, zvd(w), extend="zero")
    total = td.commands["u1"] + td.commands["u2"]
    np.testing.assert_allclose(total, expected[: total.size], rtol=0, atol=2e-6)


def test_every_time_response_comes_from_a_completed_env_episode(result):
    res, _ = result
    for key, tr in res.traces.items():
        assert not tr.metrics["terminated_early"], key
        assert tr.metrics["move_completed"], key
        assert tr.time[0] == 0.0 and np.all(np.diff(tr.time) > 0), key


def test_the_command_runs_end_to_end_and_prints_the_table_and_its_time(tmp_path, result):
    res, _ = result
    out = tmp_path / "run"
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        status = R.main(["--out", str(out), "--no-plots", "--ideal-only"])
    text = buf.getvalue()
    assert status == 0
    assert (out / "claims.md").exists()
    assert re.search(r"total run time: [0-9.]+ s", text)
    n_req = len(REQUIRED)
    assert f"required claims: {n_req} of {n_req} hold" in text
    # the paper's 0.22 Hz is a tested statement: named as not holding, without failing the run
    assert re.search(r"do not hold on the envs .*row \d+ \(tower\.frequency\)", text)
    # deterministic: the rows this run shares with the full run are identical
    full = {row.split(" | ", 1)[1] for row in R.claims_table(res.claims).splitlines()[2:]}
    rows = [ln for ln in text.splitlines() if ln.startswith("| ") and not ln.startswith("| #")]
    assert len(rows) == len(res.claims) - 4  # no realistic-drive rows
    for line in rows:
        assert line.split(" | ", 1)[1] in full


def test_bad_options_exit_with_status_2():
    with contextlib.redirect_stderr(io.StringIO()), pytest.raises(SystemExit) as exc:
        R.main(["--outt", "x"])
    assert exc.value.code == 2


def test_the_guide_page_reproducing_the_paper_holds_the_commands_claims_table(result):
    res, _ = result
    page = Path(__file__).resolve().parents[3] / "docs" / "guide" / "reproduction.md"
    assert page.is_file(), f"{page} is missing: the guide page of the paper's reproduction"
    text = page.read_text(encoding="utf-8")
    assert text.startswith("# Reproducing the paper\n"), (
        f"{page} does not start with the heading '# Reproducing the paper'"
    )
    assert R.claims_table(res.claims) in text, (
        f"the claims table in {page} is not the one crane-shaping-reproduce writes"
    )


def test_the_command_exits_1_naming_the_row_when_a_required_claim_fails(
    result, monkeypatch, tmp_path
):
    res, _ = result
    broken = [dataclasses.replace(c, holds=c.key != "fig7.mi_zv" and c.holds) for c in res.claims]
    assert sum(c.key == "fig7.mi_zv" and c.required for c in broken) == 1
    monkeypatch.setattr(
        "baselines.reproduction.command.reproduce",
        lambda *a, **k: R.Reproduction(broken, res.traces, [], {"total": 0.0}),
    )
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = R.main(["--out", str(tmp_path), "--no-plots"])
    assert status == 1
    row = 1 + [c.key for c in broken].index("fig7.mi_zv")
    assert f"required claims that do not hold: row {row} (fig7.mi_zv)" in err.getvalue()
    assert f"{len(REQUIRED) - 1} of {len(REQUIRED)} hold" in out.getvalue()
