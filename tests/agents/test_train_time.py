"""The training-time and seed-study commands, end to end on tiny runs."""

from __future__ import annotations

import csv

import pytest

pytest.importorskip("stable_baselines3")


def test_train_time_prints_the_wall_time_and_the_sweep_beside_the_shipped_agent(tmp_path, capsys):
    from agents.train_time import main

    code = main(
        ["--agents", "planar", "--timesteps", "256", "--seeds", "1", "--out", str(tmp_path)]
    )
    out = capsys.readouterr().out
    # the row of the planar agent: its steps, wall time, target and verdict; the exit
    # code follows the verdict (no assertion on the time itself: tests never time)
    (row,) = [line for line in out.splitlines() if line.startswith("| planar |")]
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert int(cells[1].replace(",", "")) >= 256 and float(cells[2]) > 0 and cells[3] == "60"
    assert cells[4] in ("yes", "no") and code == (0 if cells[4] == "yes" else 1)
    assert (float(cells[2]) <= 60.0) == (cells[4] == "yes")
    # the sweep: the analytical baseline, the retrained and the shipped agent
    for name in ("`zvd`", "`planar-s0`", "`planar-ppo-residual`"):
        assert name in out
    assert (tmp_path / "planar-s0" / "model.zip").is_file()


def test_seed_study_writes_the_iqm_table_scores_and_figures(tmp_path, capsys, monkeypatch):
    import agents.seeds
    from agents.seeds import ERRORS, main

    monkeypatch.setattr(agents.seeds, "EVAL_SEEDS", (9001,))  # one move per plant

    out_dir, runs = tmp_path / "out", tmp_path / "runs"
    argv = ["--out", str(out_dir), "--runs", str(runs), "--variants", "planar-ppo-residual",
            "--seeds", "2", "--timesteps", "256", "--eval-freq", "4096"]  # fmt: skip
    assert main(argv) == 0
    for name in ("iqm.md", "iqm.csv", "scores.csv", "learning_curves.png", "profiles.png"):
        assert (out_dir / name).is_file(), name
    with open(out_dir / "scores.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 * len(ERRORS)
    table = (out_dir / "iqm.md").read_text()
    assert "| `planar-ppo-residual` |" in table and "`zvd`" in table
    # the shipped agent of the same kind, on the same episodes, in the last column
    (row,) = [line for line in table.splitlines() if line.startswith("| `planar-ppo-residual`")]
    shipped = row.strip("|").split("|")[-1].strip()
    assert shipped != "none" and float(shipped.split("/")[0]) > 0
    # a second call finds the trained runs and trains nothing
    capsys.readouterr()
    assert main(argv) == 0
    assert "seed 0:" not in capsys.readouterr().out
