"""Fixtures of the binding's tests: the built tools, a fresh temporary directory, small datasets."""
import os
import pathlib
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

SOURCE = pathlib.Path(__file__).resolve().parents[2]


def tool(name):
    """A built synil tool: SYNIL_BIN_DIR (set by the pytest target), else the devel space."""
    directory = os.environ.get("SYNIL_BIN_DIR", str(SOURCE / "build/ws/devel/lib/synil"))
    path = pathlib.Path(directory) / name
    if not path.exists():
        pytest.fail(f"{path} is not built (SYNIL_BIN_DIR={directory})")
    return str(path)


def run_tool(name, *args):
    result = subprocess.run([tool(name), *map(str, args)], capture_output=True, text=True)
    assert result.returncode == 0, f"{name} failed:\n{result.stdout}\n{result.stderr}"
    return result


@pytest.fixture
def workdir():
    """A fresh directory, removed afterwards (pytest's tmp_path would keep the last few)."""
    path = tempfile.mkdtemp(prefix="synil_pytest_")
    yield pathlib.Path(path)
    shutil.rmtree(path)


def write_demo_csv(path, episodes, state_dim=4, action_dim=2, seed=0):
    """Random-walk demonstrations (episodes: list of step counts) in synil_score's CSV format,
    values written with repr so that the file holds exactly the doubles returned."""
    rng = np.random.default_rng(seed)
    data = []
    with open(path, "w") as out:
        header = [f"s_{i}" for i in range(state_dim)] + [f"a_{i}" for i in range(action_dim)]
        out.write("episode," + ",".join(header) + "\n")
        for e, steps in enumerate(episodes):
            mixing = rng.normal(size=(3, state_dim + action_dim))
            rows = np.cumsum(rng.normal(size=(steps, 3)) @ mixing, axis=0) * 0.1 \
                + 0.05 * rng.normal(size=(steps, state_dim + action_dim))
            for row in rows:
                out.write(f"ep{e}," + ",".join(repr(float(v)) for v in row) + "\n")
            data.append(rows)
    return data


@pytest.fixture
def demo_csv(workdir):
    """Ten episodes of 4 + 2 dimensions, 60..240 steps, one shorter than the horizon."""
    path = workdir / "demo.csv"
    rows = write_demo_csv(path, [60, 240, 120, 15, 200, 90, 180, 75, 130, 220])
    return path, rows
