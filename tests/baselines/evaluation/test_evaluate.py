"""Evaluation harness and the comparison command, checked against independent facts."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from baselines import evaluation as ev
from baselines.cli import main
from baselines.shapers import residual_vibration, zv, zvd

G = 9.81
DT = 0.02  # control step of both envs (s)
PNG = b"\x89PNG\r\n\x1a\n"

REDUCED = [
    "compare",
    "--env",
    "planar",
    "--env",
    "tower",
    "--policies",
    "unshaped,zv,zvd",
    "--policies",
    "mi_zv",
    "--scenarios",
    "nominal,frequency",
    "--seeds",
    "1",
    "--drive",
    "ideal",
    "--no-progress",
]


def _run(tmp_path, name, *extra):
    out = tmp_path / name
    assert main([*REDUCED, "--out", str(out), *extra]) == 0
    return out


@pytest.fixture(scope="module")
def reduced(tmp_path_factory):
    """Run the reduced comparison twice through the CLI, without plots."""
    tmp = tmp_path_factory.mktemp("compare")
    first = _run(tmp, "first", "--no-plots")
    second = _run(tmp, "second", "--no-plots")
    return first, second


def _rows(folder):
    with (folder / "results.csv").open(newline="") as f:
        return list(csv.DictReader(f))


def _select(rows, **kw):
    return [r for r in rows if all(r[k] == v for k, v in kw.items())]


def _value(rows, column, **kw):
    (row,) = _select(rows, **kw)
    return float(row[column])


# ------------------------------------------------------------------ the command
def test_reduced_comparison_writes_the_files_and_the_expected_rows(reduced, capsys):
    first, _ = reduced
    for name in ("results.csv", "results.json", "summary.md"):
        assert (first / name).stat().st_size > 0
    assert not list(first.glob("*.png"))
    all_rows = _rows(first)
    # the shipped learned agents join (with the train extra): on the ideal drive only the
    # ShaperDesign agent's open-loop shaper, the residual agents train on the realistic one
    learned = {r["policy"] for r in all_rows} - {"unshaped", "zv", "zvd", "mi_zv"}
    try:
        import stable_baselines3  # noqa: F401
    except ImportError:
        assert learned == set()
    else:
        assert learned == {"shaper-design-ppo"}
        assert len([r for r in all_rows if r["policy"] in learned]) == 2 * 5
    rows = [r for r in all_rows if r["policy"] not in learned]
    # mi_zv exists on the tower only: planar 3 policies, tower 4; 5 scenarios, 1 seed each
    assert len(rows) == (3 + 4) * 5
    planar = _select(rows, env_id=ev.PLANAR_ID)
    tower = _select(rows, env_id=ev.TOWER_ID)
    assert sorted({r["policy"] for r in planar}) == ["unshaped", "zv", "zvd"]
    assert sorted({r["policy"] for r in tower}) == ["mi_zv", "unshaped", "zv", "zvd"]
    assert {r["scenario"] for r in rows} == {
        "nominal",
        "frequency -20%",
        "frequency -10%",
        "frequency +10%",
        "frequency +20%",
    }
    assert {r["seed"] for r in rows} == {"0"}
    assert {r["drive"] for r in rows} == {"ideal"}
    for env_rows in (planar, tower):
        keys = [(r["policy"], r["scenario"]) for r in env_rows]
        assert len(keys) == len(set(keys))
    # the tower's rows carry the per-mode residuals, the planar ones leave them empty
    assert all(r["residual_swing_tangential"] for r in tower)
    assert not any(r["residual_swing_tangential"] for r in planar)
    doc = json.loads((first / "results.json").read_text())
    assert len(doc["rows"]) == len(all_rows)
    assert doc["units"]["residual_swing"].startswith("rad ")
    assert "base alone" in doc["policies"][ev.TOWER_ID]["unshaped"]
    summary = (first / "summary.md").read_text()
    assert "## PlanarCrane-v0" in summary and "## TowerCrane-v0" in summary
    assert "tangential residual (deg)" in summary
    assert "vtol = 0.005" in summary


def test_same_command_twice_gives_identical_files(reduced):
    first, second = reduced
    for name in ("results.csv", "results.json", "summary.md"):
        assert (first / name).read_bytes() == (second / name).read_bytes()


def test_comparison_prints_a_headline_the_folder_and_the_run_time(tmp_path, capsys):
    out = _run(tmp_path, "printed", "--no-plots")
    printed = capsys.readouterr().out
    # the headline, one line per crane, scenario set and drive; the tables stay in the files
    assert "| policy |" not in printed
    assert "| policy |" in (out / "summary.md").read_text()
    headline = [ln for ln in printed.splitlines() if ln.startswith("- PlanarCrane-v0, ")]
    assert headline and all("best `" in ln for ln in headline)
    assert len(printed.splitlines()) < 40
    assert printed.rstrip().splitlines()[-1].startswith(f"Full tables in {out}/")
    assert "total run time:" in printed


def test_comparison_writes_the_plots(tmp_path):
    out = tmp_path / "plots"
    argv = ["compare", "--env", "planar", "--policies", "unshaped,zv", "--seeds", "1"]
    assert main([*argv, "--drive", "ideal", "--no-progress", "--out", str(out)]) == 0
    for name in ("traces_planar.png", "robustness_planar.png", "sensitivity_planar.png"):
        assert (out / name).read_bytes()[:8] == PNG


def test_orderings_on_the_reduced_comparison(reduced):
    rows = _rows(reduced[0])
    planar = _select(rows, env_id=ev.PLANAR_ID)
    un = _value(planar, "residual_swing", policy="unshaped", scenario="nominal")
    zv_res = _value(planar, "residual_swing", policy="zv", scenario="nominal")
    zvd_res = _value(planar, "residual_swing", policy="zvd", scenario="nominal")
    assert zv_res < 0.01 * un and zvd_res < 0.01 * un
    for e in ("-20%", "+20%"):
        s = f"frequency {e}"
        # ZVD is the more robust shaper; both beat the unshaped command
        res = {p: _value(planar, "residual_swing", policy=p, scenario=s) for p in ("zv", "zvd")}
        assert (
            res["zvd"] < res["zv"] < _value(planar, "residual_swing", policy="unshaped", scenario=s)
        )
    # ZV adds half a period to the move, ZVD a whole one (to the control step)
    moves = {
        p: _value(planar, "move_time", policy=p, scenario="nominal")
        for p in ("unshaped", "zv", "zvd")
    }
    half = math.pi / math.sqrt(G / 1.0)
    assert moves["zv"] - moves["unshaped"] == pytest.approx(half, abs=DT)
    assert moves["zvd"] - moves["unshaped"] == pytest.approx(2 * half, abs=DT)
    tower = _select(rows, env_id=ev.TOWER_ID, scenario="nominal")
    base = _value(tower, "residual_swing_tangential", policy="unshaped")
    assert _value(tower, "residual_swing_radial", policy="unshaped") < 1e-6 * base
    for p in ("zv", "mi_zv"):
        assert _value(tower, "residual_swing_tangential", policy=p) < 0.05 * base


def test_shaped_over_unshaped_residual_follows_the_sensitivity_curve(reduced):
    # ideal drive: shaped / unshaped residual on the same plant = V(omega_plant) of the
    # shaper designed at the nominal frequency (linear theory; impulses split on 20 ms)
    rows = _select(_rows(reduced[0]), env_id=ev.PLANAR_ID)
    w0 = math.sqrt(G / 1.0)
    for s in {r["scenario"] for r in rows}:
        un = _value(rows, "residual_swing", policy="unshaped", scenario=s)
        w = _value(rows, "plant_frequency", policy="unshaped", scenario=s)
        for name, shaper in (("zv", zv(w0)), ("zvd", zvd(w0))):
            ratio = _value(rows, "residual_swing", policy=name, scenario=s) / un
            assert ratio == pytest.approx(residual_vibration(shaper, w), abs=0.01), (name, s)


# ---------------------------------------------------------------- bad options
@pytest.mark.parametrize(
    ("argv", "allowed"),
    [
        (["--env", "gantry"], ["planar", "tower", "crane_envs/PlanarCrane-v0"]),
        (["--policies", "zv,bogus"], ["unshaped", "zvd", "mi_zv", "solver"]),
        (["--env", "planar", "--policies", "mi_zv"], ["unshaped", "zv", "um_zv"]),
        (["--scenarios", "nominal,gale"], ["nominal", "frequency", "wind", "wide", "campaign"]),
        (["--drive", "fast"], ["ideal", "realistic", "both"]),
        (["--seeds", "0"], [">= 1"]),
    ],
)
def test_bad_options_exit_with_status_2_and_name_the_allowed_values(
    argv, allowed, capsys, tmp_path
):
    with pytest.raises(SystemExit) as exc:
        main(["compare", *argv, "--out", str(tmp_path / "never")])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    for value in allowed:
        assert value in err
    assert not (tmp_path / "never").exists()


def test_module_entry_point_help_explains_each_option():
    out = subprocess.run(
        [sys.executable, "-m", "baselines.cli", "compare", "--help"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    for option in (
        "--env",
        "--policies",
        "--scenarios",
        "--seeds",
        "--drive",
        "--out",
        "--no-plots",
    ):
        assert option in out


def test_evaluation_and_cli_import_no_pymunk_matplotlib_or_torch():
    # gymnasium and crane_envs are allowed: the argument checks live in crane_envs.checks
    code = (
        "import sys, baselines.evaluation, baselines.cli\n"
        "bad = [m for m in ('pymunk', 'torch', 'stable_baselines3', 'matplotlib') "
        "if m in sys.modules]\n"
        "print(','.join(bad))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""


# ------------------------------------------------------------------ scenarios
@pytest.mark.parametrize(("env_id", "l0"), [(ev.PLANAR_ID, 1.0), (ev.TOWER_ID, 1.245)])
def test_frequency_scenarios_give_the_intended_frequency_errors(env_id, l0):
    errors = (-0.2, -0.1, 0.1, 0.2)
    nominal = ev.make_env(env_id)
    w0 = float(nominal.unwrapped.modal_model().frequencies[0])
    assert w0 == pytest.approx(math.sqrt(G / l0), rel=1e-9)
    scenarios = ev.frequency_scenarios(env_id, 2, errors=errors)
    assert len(scenarios) == len(errors) * 2
    for sc in scenarios:
        assert sc.scenario_set == "frequency"
        env = ev.make_env(env_id, **sc.plant_env_kwargs())
        env.reset(seed=sc.seed)
        length = sc.plant_env_kwargs()["cable_length"]
        freqs = env.unwrapped.modal_model().frequencies
        for w in freqs:  # every mode (the tower's radial and tangential)
            assert w == pytest.approx((1 + sc.frequency_error) * w0, rel=1e-9)
            assert w == pytest.approx(math.sqrt(G / length), rel=1e-9)
        env.close()
    nominal.close()


def test_plant_error_sets_set_what_they_say():
    mass = ev.mass_scenarios(ev.PLANAR_ID, 1)
    assert [sc.plant_env_kwargs()["payload_mass"] for sc in mass] == [0.5, 2.0]
    damping = ev.damping_scenarios(ev.TOWER_ID, 1, env_kwargs={"ideal_drive": True})
    assert [sc.plant_env_kwargs()["damping_ratio"] for sc in damping] == [0.0, 0.02, 0.05]
    assert all(sc.nominal_env_kwargs() == {"ideal_drive": True} for sc in damping)
    assert all(sc.drive == "ideal" for sc in damping)
    names = [sc.scenario_set for sc in ev.build_scenarios(list(ev.SCENARIO_SETS), ev.PLANAR_ID, 1)]
    assert list(dict.fromkeys(names)) == list(ev.SCENARIO_SETS)
    with pytest.raises(ValueError, match="nominal"):
        ev.build_scenarios(["gale"], ev.PLANAR_ID, 1)


@pytest.mark.parametrize("env_id", [ev.PLANAR_ID, ev.TOWER_ID])
def test_disturbance_starts_from_the_intended_swing(env_id):
    # released at rest at angle A, the energy-equivalent amplitude is A
    angle = math.radians(5.0)
    (sc,) = ev.disturbance_scenarios(env_id, 1, angles=(angle,))
    env = ev.make_env(env_id)
    policy = ev.planar_policy_specs()["unshaped"].build(env)
    result = ev.rollout(env, policy, sc.seed, sc.reset_options())
    assert result.initial_swing_amplitude == pytest.approx(angle, rel=1e-6)
    assert result.metrics["peak_swing"] >= angle * (1 - 1e-6)
    env.close()


def test_unshaped_residual_matches_the_closed_form():
    # a velocity pulse v over T on an ideal drive leaves 2 v / (l w) |sin(w T / 2)|
    distance = 0.5  # 50 steps of 20 ms at 0.5 m/s: T = 1 s, away from w T / 2 = k pi
    errors = (-0.2, 0.0, 0.2)
    kwargs = {"ideal_drive": True}
    scenarios = [
        *ev.nominal_scenarios(ev.PLANAR_ID, 1, env_kwargs=kwargs, options={"distance": distance}),
        *ev.frequency_scenarios(
            ev.PLANAR_ID, 1, errors=(-0.2, 0.2), env_kwargs=kwargs, options={"distance": distance}
        ),
    ]
    specs = ev.planar_policy_specs()
    result = ev.evaluate([specs["unshaped"]], scenarios, progress=False)
    assert len(result) == len(errors)
    v, duration = 0.5, 1.0
    for row in result.rows:
        length = row["cable_length"]
        w = math.sqrt(G / length)
        expected = 2 * v / (length * w) * abs(math.sin(w * duration / 2))
        assert row["residual_swing"] == pytest.approx(expected, rel=0.02)
        assert row["reference_duration"] == pytest.approx(duration)


def test_policy_is_built_once_on_the_nominal_env():
    built = []

    def build(env):
        built.append(env.unwrapped.config.cable_length)
        return ev.planar_policy_specs()["zv"].build(env)

    spec = ev.PolicySpec("probe", build, {}, ev.PLANAR_ID)
    scenarios = ev.frequency_scenarios(ev.PLANAR_ID, 2, errors=(-0.2, 0.2))
    result = ev.evaluate([spec], scenarios, progress=False)
    assert built == [1.0]
    assert sorted({round(r["cable_length"], 6) for r in result.rows}) == [
        round(1 / 1.2**2, 6),
        round(1 / 0.8**2, 6),
    ]
    assert {r["model_frequency"] for r in result.rows} == {math.sqrt(G)}


def test_rollout_trace_is_consistent_with_the_metrics():
    spec = ev.tower_policy_specs()["unshaped"]
    env = ev.make_env(ev.TOWER_ID, **dict(spec.env_kwargs))
    r = ev.rollout(env, spec.build(env), 3, record_trace=True)
    assert r.time is not None and r.swing_amplitude is not None and r.actions is not None
    assert r.time.shape == r.swing_amplitude.shape == (r.steps,)
    assert r.time[-1] == pytest.approx(20.0)
    assert sorted(r.mode_swings) == ["radial", "tangential"]
    peak = max(r.initial_swing_amplitude, float(r.swing_amplitude.max()))
    assert r.metrics["peak_swing"] == pytest.approx(peak)
    np.testing.assert_allclose(
        r.swing_amplitude, np.maximum(r.mode_swings["radial"], r.mode_swings["tangential"])
    )
    env.close()


def test_progress_counter_without_tqdm(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "tqdm", None)
    scenarios = ev.nominal_scenarios(ev.PLANAR_ID, 2)
    ev.evaluate([ev.planar_policy_specs()["unshaped"]], scenarios, progress=True)
    assert "2/2 episodes" in capsys.readouterr().err


# ---------------------------------------------------------- paired comparison
def test_paired_comparison_is_paired_reproducible_and_contains_the_mean(reduced):
    result = ev.read_json(reduced[0] / "results.json").select(env_id=ev.PLANAR_ID)
    c = ev.paired_comparison(result, "zv", "unshaped", n_boot=500, seed=3)
    again = ev.paired_comparison(result, "zv", "unshaped", n_boot=500, seed=3)
    assert c == again
    a = {r["scenario"]: r["residual_swing"] for r in result.rows if r["policy"] == "zv"}
    b = {r["scenario"]: r["residual_swing"] for r in result.rows if r["policy"] == "unshaped"}
    diffs = [a[s] - b[s] for s in a]
    assert c.n_pairs == 5
    assert c.mean_difference == pytest.approx(np.mean(diffs), rel=1e-12)
    assert c.ratio == pytest.approx(np.mean(list(a.values())) / np.mean(list(b.values())))
    assert c.ci_low <= c.mean_difference <= c.ci_high
    assert min(diffs) <= c.ci_low and c.ci_high <= max(diffs)
    assert c.ratio_ci_low <= c.ratio <= c.ratio_ci_high
    # the bootstrap of identical policies collapses onto zero
    same = ev.paired_comparison(result, "zv", "zv")
    assert (same.ci_low, same.mean_difference, same.ci_high) == (0.0, 0.0, 0.0)


def test_paired_comparison_errors():
    rows = [
        {"env_id": "e", "policy": p, "drive": "ideal", "scenario_set": "s", "scenario": "x",
         "seed": 0, "residual_swing": v}
        for p, v in (("a", 1.0), ("b", 2.0))
    ]  # fmt: skip
    result = ev.EvaluationResult(rows)
    with pytest.raises(ValueError, match="share no scenario"):
        ev.paired_comparison(result, "a", "c")
    with pytest.raises(ValueError, match="two rows"):
        ev.paired_comparison(ev.EvaluationResult(rows + rows), "a", "b")
    with pytest.raises(ValueError, match="unknown metric"):
        ev.paired_comparison(result, "a", "b", metric="speed")


def test_json_round_trip(reduced, tmp_path):
    result = ev.read_json(reduced[0] / "results.json")
    ev.write_json(result, tmp_path / "again.json")
    assert (tmp_path / "again.json").read_bytes() == (reduced[0] / "results.json").read_bytes()


def test_the_command_alone_prints_its_help(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "usage: crane-shaping" in out and "compare" in out
