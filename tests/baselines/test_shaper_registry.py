"""The shaper table: what it holds, and a toy shaper registered end to end (CONTRIBUTING.md).

The toy follows the recipe "Add a shaper": a design function of the natural
frequency (rad/s) and the damping ratio, a ``ShaperInfo`` registered with
``register_shaper``; the comparison command then offers it, runs it and
labels it, with no other edit.
"""

from __future__ import annotations

import csv
import math

import pytest

from baselines import evaluation as ev
from baselines import policies as P
from baselines import shapers as S
from baselines.cli import main


def toy_zv(omega: float, zeta: float = 0.0) -> S.Shaper:
    """ZV written from its definition: 1/(1+K), K/(1+K) half a damped period apart."""
    k = math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta**2))
    half_period = math.pi / (omega * math.sqrt(1.0 - zeta**2))
    return S.Shaper([1.0 / (1.0 + k), k / (1.0 + k)], [0.0, half_period])


TOY = S.ShaperInfo("toy", toy_zv, "TOY", "ZV written from its definition (a test shaper)")


@pytest.fixture
def toy():
    S.register_shaper(TOY)
    try:
        yield TOY
    finally:
        S.unregister_shaper("toy")


# ------------------------------------------------------------------ the table
def test_the_table_holds_every_shaper_with_its_metadata():
    names = list(S.SHAPER_TABLE)
    assert names[:3] == ["zv", "zvd", "zvdd"]
    assert {"ei", "ei2hump", "ei3hump", "um_zv", "um_zvd", "si", "mi_zv", "mi_zvd"} <= set(names)
    for info in S.SHAPER_TABLE.values():
        assert info.inputs in S.SHAPER_INPUTS and info.method in S.SHAPER_METHODS
        assert info.label and info.description
    ei = S.shaper_info("EI")
    assert dict(ei.parameters) == {"vtol": S.DEFAULT_EI_VTOL} == {"vtol": 0.005}
    assert ei.parameters_for({"vtol": 0.01}) == {"vtol": 0.01}
    assert S.shaper_info("zv").parameters_for({"vtol": 0.01}) == {}
    assert S.shaper_info("zv").method == "closed form" and S.shaper_info("si").method == "solved"
    # the multi-input designs are imported on first use
    assert S.shaper_info("mi_zv").design_function.__name__ == "mi_zv"
    assert S.shaper_info("robust_slew").inputs == "multi"


def test_shapers_is_the_single_input_view_of_the_table():
    single = [i.name for i in S.shaper_infos(inputs="single")]
    assert list(S.SHAPERS) == single
    assert all(S.SHAPERS[n] is S.SHAPER_TABLE[n].design_function for n in single)
    assert "mi_zv" not in S.SHAPERS
    with pytest.raises(TypeError):
        S.SHAPERS["x"] = S.zv  # type: ignore[index]


def test_the_comparison_is_derived_from_the_table():
    compared = [i.name for i in S.shaper_infos(inputs="single", compared=True)]
    assert "zvdn" not in compared and "si" not in compared
    planar = ev.planar_policy_specs()
    feedback = list(ev.FEEDBACK[ev.PLANAR_ID])
    assert list(planar) == ["unshaped", *compared, *feedback]
    assert ev.DEFAULT_POLICIES[ev.PLANAR_ID] == ("unshaped", *compared, *feedback)
    multi = [i.name for i in S.shaper_infos(inputs="multi", compared=True)]
    benchmark = [i.name for i in S.shaper_infos(inputs="single") if i.benchmark]
    tower_feedback = tuple(ev.FEEDBACK[ev.TOWER_ID])
    assert ev.DEFAULT_POLICIES[ev.TOWER_ID] == ("unshaped", *benchmark, *multi, *tower_feedback)
    # descriptions carry the label and the parameters
    assert planar["ei2hump"].description == (
        "EI2HUMP (vtol = 0.005) shaping of the trolley's motion"
    )
    assert ev.tower_policy_specs()["mi_zv"].description.startswith("MI-ZV: ")


def test_registration_errors():
    with pytest.raises(ValueError, match="registered already"):
        S.register_shaper(S.ShaperInfo("zv", S.zv, "ZV", "again"))
    with pytest.raises(TypeError, match="ShaperInfo"):
        S.register_shaper("toy")  # type: ignore[arg-type]
    with pytest.raises(KeyError, match="known shapers"):
        S.unregister_shaper("nope")
    with pytest.raises(ValueError, match="name"):
        S.ShaperInfo("Toy Shaper", S.zv, "toy", "bad name")
    with pytest.raises(ValueError, match="inputs"):
        S.ShaperInfo("toy", S.zv, "toy", "bad inputs", inputs="double")
    with pytest.raises(ValueError, match="method"):
        S.ShaperInfo("toy", S.zv, "toy", "bad method", method="guessed")
    with pytest.raises(TypeError, match="design"):
        S.ShaperInfo("toy", "no_colon", "toy", "bad design")
    with pytest.raises(ValueError, match="finite"):
        S.ShaperInfo("toy", S.zv, "toy", "bad parameter", parameters={"vtol": math.nan})


# ------------------------------------------------------------------ a toy shaper end to end
def test_a_registered_shaper_joins_the_library_and_the_policies(toy):
    assert S.get_shaper("TOY") is toy_zv and S.SHAPERS["toy"] is toy_zv
    assert "toy" in P.POLICIES
    assert "toy" in ev.planar_policy_specs() and "toy" in ev.tower_policy_specs()
    assert "toy" in ev.DEFAULT_POLICIES[ev.PLANAR_ID]
    assert "toy" not in ev.DEFAULT_POLICIES[ev.TOWER_ID]  # the tower's defaults: ZV and MI
    assert S.residual_vibration(toy_zv(3.0), 3.0) < 1e-12


def test_a_registered_shaper_is_a_choice_of_the_command(toy, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["compare", "--help"])
    assert exc.value.code == 0
    text = " ".join(capsys.readouterr().out.split())
    allowed = text.split("Allowed: ", 1)[1].split(".", 1)[0]
    assert "toy" in [a.strip() for a in allowed.split(",")]


def test_a_registered_shaper_runs_in_the_comparison(toy, tmp_path, capsys):
    out = tmp_path / "cmp"
    argv = ["compare", "--policies", "toy,zv", "--env", "planar", "--seeds", "1"]
    argv += ["--scenarios", "nominal", "--no-plots", "--no-agents", "--no-progress"]
    assert main([*argv, "--out", str(out)]) == 0
    with (out / "results.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    toy_rows = {r["drive"]: r for r in rows if r["policy"] == "toy"}
    zv_rows = {r["drive"]: r for r in rows if r["policy"] == "zv"}
    assert sorted(toy_rows) == ["ideal", "realistic"]
    for drive, row in toy_rows.items():
        # the toy is ZV: the same episode, residual swing for residual swing
        assert float(row["residual_swing"]) == pytest.approx(
            float(zv_rows[drive]["residual_swing"]), rel=1e-9, abs=1e-15
        )
    summary = (out / "summary.md").read_text()
    assert "- `toy`: TOY shaping of the trolley's motion" in summary


def test_after_unregistering_the_shaper_is_gone(capsys, tmp_path):
    S.register_shaper(TOY)
    S.unregister_shaper("toy")
    assert "toy" not in S.SHAPER_TABLE and "toy" not in S.SHAPERS
    assert "toy" not in ev.planar_policy_specs()
    with pytest.raises(SystemExit) as exc:
        main(["compare", "--policies", "toy", "--env", "planar", "--out", str(tmp_path / "x")])
    assert exc.value.code == 2
    assert "unknown policy 'toy'" in capsys.readouterr().err
