"""scripts/plot_learning_curves.py on both curve layouts: the arm's success rate (in %), a D4RL
run's normalised score per dataset, and the return where a curve has no normalised score; the
seed mean it plots is NumPy's mean over the seeds' points."""
import os
import subprocess
import sys

import numpy as np
import pytest

SCRIPTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts")
sys.path.insert(0, SCRIPTS)
import plot_learning_curves  # noqa: E402

AWR = ",,,,,,"  # the weight-diagnostic columns, empty as for BC


def write(path, header, rows):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(header + "\n")
        for r in rows:
            f.write(r + "\n")


def run_script(run_dir):
    return subprocess.run([sys.executable, os.path.join(SCRIPTS, "plot_learning_curves.py"),
                           run_dir], capture_output=True, text=True)


def test_arm_curve_is_success_in_percent(tmp_path):
    path = str(tmp_path / "curves" / "bc_seed0.csv")
    write(path, "step,success_rate,mean_length,episodes,a,b,c,d,e,f,g,eval_seconds",
          ["10,0.2,400,10" + AWR + ",1.5", "20,0.45,380,10" + AWR + ",1.4"])
    steps, values, what = plot_learning_curves.read_curve(path)
    assert (steps, what) == ([10, 20], "success")
    assert values == pytest.approx([20.0, 45.0])
    result = run_script(str(tmp_path))
    assert result.returncode == 0, result.stderr
    assert os.path.getsize(tmp_path / "learning_curves.png") > 1000


def test_d4rl_curves_one_panel_per_dataset(tmp_path):
    header = "step,normalized_score,mean_return,mean_length,episodes,a,b,c,d,e,f,g,eval_seconds"
    scores = {0: [10.0, 30.0], 1: [14.0, 50.0]}
    for dataset in ("hopper-medium-replay", "hopper-medium-expert"):
        for seed, (s1, s2) in scores.items():
            write(str(tmp_path / "curves" / dataset / f"synil_seed{seed}.csv"), header,
                  [f"100,{s1},{10 * s1},300,5" + AWR + ",0.5",
                   f"200,{s2},{10 * s2},600,5" + AWR + ",0.5"])
    # A decoy beside them: another method's weights file must not count as a seed.
    write(str(tmp_path / "curves" / "hopper-medium-expert" / "synil_seed0_weights.csv"),
          "step,w", ["1,2"])
    curves = plot_learning_curves.method_curves(
        str(tmp_path / "curves" / "hopper-medium-expert"), "synil")
    assert len(curves) == 2
    assert {c[2] for c in curves} == {"normalized"}
    mean = np.mean([c[1] for c in curves], axis=0)
    assert mean == pytest.approx([12.0, 40.0])
    result = run_script(str(tmp_path))
    assert result.returncode == 0, result.stderr
    assert os.path.getsize(tmp_path / "learning_curves.png") > 1000


def test_d4rl_curve_without_reference_plots_the_return(tmp_path):
    path = str(tmp_path / "c.csv")
    write(path, "step,normalized_score,mean_return,mean_length,episodes",
          ["100,,250.5,300,5", "200,,900,700,5"])
    steps, values, what = plot_learning_curves.read_curve(path)
    assert what == "return"
    assert values == pytest.approx([250.5, 900.0])


def test_no_curve_is_a_named_error(tmp_path):
    os.makedirs(tmp_path / "curves")
    result = run_script(str(tmp_path))
    assert result.returncode != 0
    assert "no <method>_seed<N>.csv files" in result.stderr
