"""scripts/compare_d4rl_tables.py: each run's cell lands in its own column, the paper's numbers come
along, and a dataset one run lacks is an error naming that file."""
import os
import subprocess
import sys

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "compare_d4rl_tables.py")

CORR = ("| dataset | windows | SSRR Pearson | SSRR Spearman | ξ | SSRR fit R² (held-out) "
        "| paper (D4RL v2 dataset) |\n|---|---|---|---|---|---|---|\n")
RET = ("| dataset | BC | SynIL | IQL (true reward) | paper BC | paper SynIL | paper IQL (true reward) "
       "|\n|---|---|---|---|---|---|---|\n")


def table(path, rows):
    corr = "".join(f"| {d} | {w} | {r} | 0.1 | {xi} | {fit} | 0.8718 (hopper-medium-expert-v2) |\n"
                   for d, w, r, xi, fit, _ in rows)
    ret = "".join(f"| {d} | 50.0 ± 1.0 | {s} | 60.0 ± 2.0 | 51.4 ± 1.8 | 80.9 ± 8.0 | 2.2 ± 0.0 |\n"
                  for d, _, _, _, _, s in rows)
    with open(path, "w") as f:
        f.write("# a run\n\n" + CORR + corr + "\ntext\n\n" + RET + ret)


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def test_cells_side_by_side(tmp_path):
    a, b = str(tmp_path / "a.md"), str(tmp_path / "b.md")
    table(a, [("hopper-medium-expert", 1508, "0.6098", "0.597", "0.982", "85.8 ± 5.1"),
              ("walker2d-medium", 0, "n/a", "n/a", "n/a", "n/a")])
    table(b, [("hopper-medium-expert", 1700, "0.8100", "0.650", "0.900", "70.1 ± 3.3"),
              ("walker2d-medium", 12, "0.2", "0.3", "0.5", "40.0 ± 1.0")])
    result = run(a, b, "--labels", "ARS,SAC")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].startswith("| dataset | windows ARS | windows SAC | SSRR r ARS | SSRR r SAC |")
    assert ("| hopper-medium-expert | 1508 | 1700 | 0.6098 | 0.8100 | 0.597 | 0.650 | 0.982 "
            "| 0.900 | 0.8718 |") in lines
    assert "| walker2d-medium | 0 | 12 | n/a | 0.2 | n/a | 0.3 | n/a | 0.5 | 0.8718 |" in lines
    assert ("| hopper-medium-expert | 50.0 ± 1.0 | 50.0 ± 1.0 | 85.8 ± 5.1 | 70.1 ± 3.3 "
            "| 60.0 ± 2.0 | 60.0 ± 2.0 | 51.4 / 80.9 / 2.2 |") in lines


def test_missing_dataset_is_named(tmp_path):
    a, b = str(tmp_path / "a.md"), str(tmp_path / "b.md")
    table(a, [("hopper-medium-expert", 1, "0.1", "0.1", "0.1", "1.0 ± 0.0"),
              ("hopper-medium", 1, "0.1", "0.1", "0.1", "1.0 ± 0.0")])
    table(b, [("hopper-medium-expert", 1, "0.1", "0.1", "0.1", "1.0 ± 0.0")])
    result = run(a, b)
    assert result.returncode != 0
    assert f"{b}: no row for hopper-medium" in result.stderr


def test_not_a_d4rl_table_is_named(tmp_path):
    a = str(tmp_path / "a.md")
    with open(a, "w") as f:
        f.write("| method | success % |\n|---|---|\n| BC | 30 |\n")
    result = run(a, a)
    assert result.returncode != 0
    assert f"{a}: no table starting '| dataset | windows | SSRR Pearson |'" in result.stderr


def test_a_test_split_table_beside_a_held_out_one(tmp_path):
    # Tables since the SSRR test split name the fit column "(test)"; older ones "(held-out)".
    a, b = str(tmp_path / "a.md"), str(tmp_path / "b.md")
    table(a, [("hopper-medium-expert", 1508, "0.6098", "0.597", "0.982", "85.8 ± 5.1")])
    table(b, [("hopper-medium-expert", 1700, "0.8100", "0.650", "0.900", "70.1 ± 3.3")])
    with open(b) as f:
        text = f.read().replace("SSRR fit R² (held-out)", "SSRR fit R² (test)")
    with open(b, "w") as f:
        f.write(text)
    result = run(a, b)
    assert result.returncode == 0, result.stderr
    assert "| 0.982 | 0.900 |" in result.stdout
