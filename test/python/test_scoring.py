"""synil.score against synil_score's file and an independent NumPy reference; input handling."""
import csv
import threading
import tracemalloc

import numpy as np
import pytest

import synil
from conftest import SOURCE, run_tool
from reference import reference_scores


def read_scores_csv(path):
    """synil_score's output: {episode: [(window_start, valid, zeta, sigma, xi)]}."""
    out = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            valid = row["valid"] == "1"
            values = [float(row[k]) if valid else np.nan
                      for k in ("synergy_level", "mean_std", "score")]
            out.setdefault(row["episode"], []).append((int(row["window_start"]), valid, *values))
    return out


def episode_rows(episode):
    return np.hstack([episode["states"], episode["actions"]])


@pytest.mark.parametrize("horizon,stride", [(20, 20), (20, 7), (5, 3)])
def test_scores_equal_synil_score_bit_for_bit(demo_csv, workdir, horizon, stride):
    path, _ = demo_csv
    out = workdir / "scores.csv"
    run_tool("synil_score", "--input", path, "--output", out, "--horizon", horizon, "--stride",
             stride, "--stats-out", workdir / "stats.yaml", "--quiet")
    expected = read_scores_csv(out)
    data = synil.load_dataset(str(path))
    stats = synil.NormalizationStats.fit(data)
    compared = 0
    for episode in data["episodes"]:
        got = synil.score(episode_rows(episode), horizon, stride, 0.05, stats)
        want = expected.get(episode["name"], [])
        assert len(got["score"]) == len(want), episode["name"]
        for i, (start, valid, zeta, sigma, xi) in enumerate(want):
            assert got["window_start"][i] == start
            assert got["valid"][i] == valid
            # Bit for bit: the CSV holds 17 significant digits, an exact round trip.
            for key, value in (("synergy_level", zeta), ("mean_std", sigma), ("score", xi)):
                assert np.array_equal(got[key][i], value, equal_nan=True), (key, episode["name"], i)
            compared += 1
    assert compared > 20


def test_scores_equal_the_reference_file(workdir):
    """The repository's demo data through the tool and the binding with its saved statistics."""
    data_path = SOURCE / "test/data/scoring_demo.csv"
    stats_path = SOURCE / "test/data/scoring_stats.yaml"
    out = workdir / "scores.csv"
    run_tool("synil_score", "--input", data_path, "--output", out, "--stats-in", stats_path,
             "--quiet")
    expected = read_scores_csv(out)
    stats = synil.NormalizationStats.load(str(stats_path))
    for episode in synil.load_dataset(str(data_path))["episodes"]:
        got = synil.score(episode_rows(episode), stats=stats)
        want = np.array([w[4] for w in expected[episode["name"]]])
        assert np.array_equal(got["score"], want, equal_nan=True)


@pytest.mark.parametrize("h,n", [(20, 6), (5, 12), (30, 30), (2, 3)])
def test_matches_numpy_reference_on_random_windows(h, n):
    rng = np.random.default_rng(h * 100 + n)
    windows = rng.normal(size=(300, h, n)) * rng.uniform(0.1, 3.0, size=(300, 1, n))
    windows[7] = 1.5  # a window that never moves: invalid
    windows[8, :, :] = rng.normal(size=(1, n))  # still: every step the same row
    got = synil.score(windows, eta=0.05)
    valid, zeta, sigma, xi = reference_scores(windows, 0.05)
    assert np.array_equal(got["valid"], valid)
    assert not got["valid"][7] and not got["valid"][8]
    np.testing.assert_allclose(got["synergy_level"], zeta, rtol=1e-10, atol=0)
    np.testing.assert_allclose(got["mean_std"], sigma, rtol=1e-10, atol=0)
    np.testing.assert_allclose(got["score"], xi, rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(got["window_start"], np.arange(300))


def test_episode_windows_are_the_strided_blocks():
    rng = np.random.default_rng(3)
    episode = rng.normal(size=(95, 5))
    got = synil.score(episode, horizon=10, stride=4, eta=0.2)
    starts = np.arange(0, 95 - 10 + 1, 4)
    np.testing.assert_array_equal(got["window_start"], starts)
    blocks = np.stack([episode[t:t + 10] for t in starts])
    np.testing.assert_allclose(got["score"], reference_scores(blocks, 0.2)[3], rtol=1e-9)
    assert len(synil.score(episode[:9], horizon=10)["score"]) == 0  # shorter than H: no window


def test_statistics_normalise_like_numpy():
    rng = np.random.default_rng(4)
    raw = rng.normal(size=(200, 6)) * [1, 10, 100, 0.1, 5, 2] + 7.0
    stats = synil.NormalizationStats.fit([(raw[:, :4], raw[:, 4:])])
    np.testing.assert_allclose(stats.mean, raw.mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(stats.std, raw.std(axis=0), rtol=1e-12)
    normalised = (raw - raw.mean(axis=0)) / raw.std(axis=0)
    np.testing.assert_allclose(stats.normalize(raw), normalised, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(synil.score(raw, 20, 10, 0.05, stats)["score"],
                               synil.score(stats.normalize(raw), 20, 10, 0.05)["score"],
                               rtol=1e-12)


def test_float32_and_strided_input_are_converted():
    rng = np.random.default_rng(5)
    windows = rng.normal(size=(50, 20, 12))
    base = synil.score(windows)
    assert base["input_copied"] is False
    as32 = windows.astype(np.float32)
    got32 = synil.score(as32)
    assert got32["input_copied"] is True
    np.testing.assert_array_equal(got32["score"], synil.score(as32.astype(np.float64))["score"])
    strided = windows[:, :, ::2]  # a view: rows are not contiguous
    assert not strided.flags.c_contiguous
    got = synil.score(strided)
    assert got["input_copied"] is True
    np.testing.assert_array_equal(got["score"], synil.score(strided.copy())["score"])
    fortran = np.asfortranarray(rng.normal(size=(100, 6)))
    np.testing.assert_array_equal(synil.score(fortran)["score"],
                                  synil.score(np.ascontiguousarray(fortran))["score"])


def test_contiguous_float64_is_not_copied():
    windows = np.random.default_rng(6).normal(size=(20000, 20, 10))  # 32 MB
    tracemalloc.start()
    try:
        synil.score(windows)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.reset_peak()
        synil.score(windows[:, :, ::2])
        _, strided_peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < windows.nbytes / 10  # only the five result arrays
    assert strided_peak > windows.nbytes / 2 - 1  # the converted copy shows up


@pytest.mark.parametrize("bad,message", [
    (np.zeros((5, 20, 4), dtype=np.int64), "dtype int64"),
    (np.zeros((5, 20, 4), dtype=np.complex128), "dtype complex128"),
    (np.zeros((5, 20, 4), dtype=bool), "dtype bool"),
    (np.zeros(40), "shape (40,) has 1 dimensions"),
    (np.zeros((2, 5, 20, 4)), "shape (2, 5, 20, 4) has 4 dimensions"),
    ([[0.0, 1.0], [2.0, 3.0]], "expected a NumPy array, got list"),
])
def test_wrong_input_is_refused_by_name(bad, message):
    with pytest.raises(synil.InputError, match="synil.score: data") as error:
        synil.score(bad)
    assert message in str(error.value)
    assert isinstance(error.value, ValueError)


def test_nan_is_refused_naming_window_step_and_column():
    windows = np.random.default_rng(7).normal(size=(10, 20, 4))
    windows[6, 13, 2] = np.nan
    with pytest.raises(synil.InputError, match=r"non-finite value nan at window 6, step 13, "
                                               r"column 2"):
        synil.score(windows)
    episode = np.random.default_rng(8).normal(size=(50, 4))
    episode[41, 3] = np.inf
    with pytest.raises(synil.InputError, match="inf at step 41, column 3"):
        synil.score(episode)


def test_parameter_problems_are_input_errors():
    episode = np.random.default_rng(9).normal(size=(50, 4))
    with pytest.raises(synil.InputError, match="horizon"):
        synil.score(episode, horizon=1)
    with pytest.raises(synil.InputError, match="stride"):
        synil.score(episode, horizon=10, stride=0)
    with pytest.raises(synil.InputError, match="eta"):
        synil.score(episode, eta=float("nan"))
    with pytest.raises(synil.InputError, match="horizon=10"):
        synil.score(np.zeros((3, 20, 4)), horizon=10)
    stats = synil.NormalizationStats.fit([(episode[:, :3], episode[:, 3:])])
    with pytest.raises(synil.InputError, match="5 columns, the statistics have 4"):
        synil.score(np.zeros((30, 5)), stats=stats)
    with pytest.raises(synil.InputError, match="stats must be a synil.NormalizationStats"):
        synil.score(episode, stats="stats.yaml")


def test_the_gil_is_released_while_scoring():
    """While a background thread scores a large batch, the main thread keeps running Python."""
    windows = np.random.default_rng(10).normal(size=(50000, 20, 10))
    worker = threading.Thread(target=synil.score, args=(windows,), kwargs={"threads": 1})
    ticks = 0
    worker.start()
    while worker.is_alive():
        ticks += 1
    worker.join()
    # With the GIL held for the whole call the loop would run only between switch intervals.
    assert ticks > 10000
