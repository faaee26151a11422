"""scripts/examples/weighted_bc.py runs on a tiny dataset (it must keep working; no result is
asserted: it is an example, not a benchmark)."""
import subprocess
import sys

from conftest import SOURCE


def test_weighted_bc_example_runs(demo_csv):
    path, _ = demo_csv
    result = subprocess.run(
        [sys.executable, str(SOURCE / "scripts/examples/weighted_bc.py"), "--input", str(path),
         "--epochs", "3", "--horizon", "10"], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert "plain BC: held-out action MSE" in result.stdout
    assert "synergy-weighted BC: held-out action MSE" in result.stdout


def test_weighted_bc_example_names_a_bad_input(workdir):
    missing = workdir / "missing.csv"
    result = subprocess.run(
        [sys.executable, str(SOURCE / "scripts/examples/weighted_bc.py"), "--input", str(missing)],
        capture_output=True, text=True, timeout=300)
    assert result.returncode != 0
    assert result.stderr.startswith("error: ") and "missing.csv" in result.stderr
